# Golden images: every tests/scenes/golden_*.yaml is rendered and compared with tests/golden/
# through `binsynth diff`. Tolerances catch a real change (a moved edge changes a whole pixel by
# far more than 2/255) but not a last-bit rounding difference.
source "$(dirname "$0")/common.sh"
for scene in "$SRC"/tests/scenes/golden_*.yaml; do
  name=$(basename "$scene" .yaml)
  "$BINSYNTH" render "$scene" --out "$T/$name" 2>/dev/null
  for f in rgb normals; do
    "$BINSYNTH" diff "$T/$name/$f.png" "$SRC/tests/golden/${name}_$f.png" --threshold 0.02 --max-fraction 0.002 --min-psnr 40 \
      --heatmap "$T/${name}_${f}_heat.png" || fail "$name $f differs from its golden image (heat map: $T/${name}_${f}_heat.png)"
  done
  # Labels must match exactly: depth to 0.1 mm steps, instance ids bit for bit.
  "$BINSYNTH" diff "$T/$name/depth.png" "$SRC/tests/golden/${name}_depth.png" --threshold 0.0002 --max-fraction 0 || fail "$name depth"
  "$BINSYNTH" diff "$T/$name/instances.png" "$SRC/tests/golden/${name}_instances.png" --max-abs 0 || fail "$name instance ids"
done
# The comparison itself must be able to fail: a golden image against another scene's.
if "$BINSYNTH" diff "$T/golden_boxes/rgb.png" "$SRC/tests/golden/golden_bin_rgb.png" --min-psnr 40 >/dev/null; then
  fail "diff passed two different images"
fi
echo "golden: ok"
