# Sensor models in `generate`: labels (masks, scene_gt, scene_gt_info, COCO) are byte-identical
# with the ideal sensor and with a noisy preset; depth_gt/ (output.depth: both) and
# output.depth: clean equal the ideal depth; the same seed gives the same bytes; the datasets
# validate; the model is recorded; a bad preset is one line.
source "$(dirname "$0")/common.sh"
base() {
  cat <<YAML
seed: 6
scenes: 1
views: 2
part: {mesh: $SRC/scenes/models/channel.ply, units: mm}
count: 14
bin: {inner_size: [120, 100, 50], wall: 5}
camera: {resolution: [160, 120], intrinsics: {fx: 150, fy: 150, cx: 79.5, cy: 59.5}}
render: {spp: 2, max_bounces: 1}
YAML
}
base > "$T/ideal.yaml"
{ base; echo "sensor: azure_kinect_wfov"; echo "output: {depth: both}"; } > "$T/kinect.yaml"
{ base; echo "sensor: {preset: realsense_d435, depth: {lateral_sigma_px: 1.0}}"; } > "$T/d435.yaml"
{ base; echo "sensor: azure_kinect_wfov"; echo "output: {depth: clean}"; } > "$T/clean.yaml"
for c in ideal kinect d435 clean; do
  "$BINSYNTH" generate "$T/$c.yaml" --out "$T/$c" --cache "$T/cache" 2>"$T/log_$c" || fail "generate $c: $(tail -3 "$T/log_$c")"
done
"$BINSYNTH" generate "$T/kinect.yaml" --out "$T/kinect2" --cache "$T/cache" 2>/dev/null
diff -r "$T/kinect" "$T/kinect2" > /dev/null || fail "the same seed gave other bytes"
s=train_pbr/000000
for c in kinect d435 clean; do
  for f in scene_gt.json scene_gt_info.json scene_gt_coco.json scene_camera.json; do cmp "$T/ideal/$s/$f" "$T/$c/$s/$f" || fail "$c: $f differs from ideal"; done
  diff -r "$T/ideal/$s/mask" "$T/$c/$s/mask" >/dev/null && diff -r "$T/ideal/$s/mask_visib" "$T/$c/$s/mask_visib" >/dev/null || fail "$c: masks differ from ideal"
done
diff -r "$T/ideal/$s/depth" "$T/kinect/$s/depth_gt" >/dev/null || fail "depth_gt/ is not the ideal depth"
diff -r "$T/ideal/$s/depth" "$T/clean/$s/depth" >/dev/null || fail "output.depth: clean is not the ideal depth"
[ ! -e "$T/ideal/$s/depth_gt" ] || fail "depth_gt/ written without output.depth: both"
cmp -s "$T/ideal/$s/depth/000000.png" "$T/kinect/$s/depth/000000.png" && fail "the sensor changed no depth"
cmp -s "$T/ideal/$s/rgb/000000.jpg" "$T/kinect/$s/rgb/000000.jpg" && fail "the sensor changed no RGB"
"$PY" - "$T" <<'PYEOF'
import sys, json, png, numpy as np
T = sys.argv[1]
def read(f):
    r = png.Reader(filename=f); w, h, rows, _ = r.read(); return np.array(list(rows), dtype=np.int64).reshape(h, w)
ideal = read(f"{T}/ideal/train_pbr/000000/depth/000000.png"); noisy = read(f"{T}/kinect/train_pbr/000000/depth/000000.png")
both = (ideal > 0) & (noisy > 0)
err = (noisy[both] - ideal[both]) * 0.1   # depth_scale 0.1 mm
assert both.sum() > 0.5 * (ideal > 0).sum(), "most pixels lost"
assert 0.5 < err.std() < 20, err.std()
assert (noisy[noisy > 0] % 10 == 0).all(), "the Kinect preset writes whole millimetres"
rec = json.load(open(f"{T}/kinect/binsynth_dataset.json"))
assert rec["depth_images"] == "both", rec.get("depth_images")
assert rec["jobs"][0]["sensor"]["model"] == "azure_kinect_wfov"
assert "sensor" not in json.load(open(f"{T}/ideal/binsynth_dataset.json"))["jobs"][0]
d435 = json.load(open(f"{T}/d435/binsynth_dataset.json"))["jobs"][0]["sensor"]
assert d435["depth"]["lateral_sigma_px"] == 1.0 and d435["depth"]["projector_shadow"] is True, d435
PYEOF
for c in kinect d435 clean; do "$BINSYNTH" validate "$T/$c" >"$T/val" 2>&1 || fail "validate $c: $(tail -4 "$T/val")"; done
{ base; echo "sensor: kinect_v9"; } > "$T/bad.yaml"
expect_error 2 "bad.yaml:" -- "$BINSYNTH" generate "$T/bad.yaml" --out "$T/bad" --cache "$T/cache"
grep -qF "azure_kinect_nfov" "$T/stderr" || fail "the error does not list the presets"
[ ! -e "$T/bad" ] || fail "a bad config wrote $T/bad"
echo "sensor cli: ok"
