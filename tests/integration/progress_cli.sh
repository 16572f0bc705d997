# The progress bar on a real terminal (a pty from `script`) of 40, 80 and 200 columns: every
# redraw fits its line; the job names itself before the first image.
source "$(dirname "$0")/common.sh"
command -v script >/dev/null || { echo "progress cli: SKIPPED (no 'script' for a pty)"; exit 0; }
cat > "$T/ds.yaml" <<YAML
seed: 2
scenes: 2
views: 3
part: {mesh: $SRC/scenes/models/channel.ply, units: mm}
count: 6
bin: {inner_size: [120, 100, 50], wall: 5}
camera: {resolution: [80, 60], intrinsics: {fx: 75, fy: 75, cx: 39.5, cy: 29.5}}
render: {spp: 1, max_bounces: 1}
YAML
for cols in 40 80 200; do
  script -qec "stty cols $cols rows 24; '$BINSYNTH' generate '$T/ds.yaml' --out '$T/out_$cols' --cache '$T/cache' --progress bar" /dev/null > "$T/tty_$cols.txt" 2>&1 \
    || fail "generate under a pty failed: $(cat "$T/tty_$cols.txt")"
  "$PY" - "$T/tty_$cols.txt" "$cols" <<'PYEOF'
import re, sys
text = open(sys.argv[1], "rb").read().decode("utf-8", "replace")
cols = int(sys.argv[2])
text = re.sub(r"\x1b\[[0-9;]*[A-Za-z]", "", text)   # colours, erase-line
bars = [seg for line in text.split("\n") for seg in line.split("\r") if seg.startswith("[") and " img" in seg]
# Redraws come at most 10 times a second, plus one per finished scene: at least the first image
# and the two scenes here.
assert len(bars) >= 3, (cols, bars)
for b in bars:
    assert len(b) < cols, (cols, len(b), b)
assert any("6/6 img" in b for b in bars), bars
assert "ETA" in bars[-1], bars[-1]
start = text.index("generate ")
assert start < text.index(bars[0]), "no start-up line before the first image"
print(cols, "columns:", len(bars), "redraws fit")
PYEOF
done
echo "progress cli: ok"
