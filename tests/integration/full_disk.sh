# A full disk: a job that clearly cannot fit one scene is refused before writing anything; one
# that runs out of space midway stops with one clear line, removes the scene it was making, and
# leaves no file under its final name that is not complete (every PNG/JPEG/JSON left decodes
# with an independent reader), and no temporary file. Needs a small tmpfs (root); without one the test is skipped (exit 77).
source "$(dirname "$0")/common.sh"
mnt="$T/tiny"
mkdir -p "$mnt"
if ! mount -t tmpfs -o size=300k tmpfs "$mnt" 2>/dev/null; then echo "cannot mount a tmpfs here: skipped"; exit 77; fi
trap 'umount "$mnt" 2>/dev/null || true' EXIT
cfg="$T/ds.yaml"
cat > "$cfg" <<YAML
seed: 3
scenes: 3
views: 3
name: t
part: {mesh: $SRC/scenes/models/channel.ply, units: mm, obj_id: 1}
count: [20, 25]
bin: {inner_size: [160, 120, 60], wall: 5}
camera: {resolution: [320, 240], intrinsics: {fx: 300, fy: 300, cx: 159.5, cy: 119.5}, cap_angle_deg: 20, height_mm: [270, 330]}
render: {spp: 1, max_bounces: 1}
output: {rgb_format: png}
YAML
# Clearly too little space for one scene (1280 x 960 views): refused before anything is written.
sed 's/resolution: \[320, 240\], intrinsics: {fx: 300, fy: 300, cx: 159.5, cy: 119.5}/resolution: [1280, 960], intrinsics: {fx: 1200, fy: 1200, cx: 639.5, cy: 479.5}/' "$cfg" > "$T/big.yaml"
grep -q 1280 "$T/big.yaml" || fail "sed did not change the resolution"
expect_error 1 "needs at least" -- "$BINSYNTH" generate "$T/big.yaml" --out "$mnt/big" --cache "$T/cache"
[ ! -e "$mnt/big" ] || fail "a refused job wrote $(find "$mnt/big" | head -3)"
set +e
"$BINSYNTH" generate "$cfg" --out "$mnt/ds" --cache "$T/cache" > "$T/out.txt" 2> "$T/err.txt"
rc=$?
set -e
[ "$rc" -ne 0 ] || fail "a full disk went unnoticed"
grep -q "No space left on device\|disk full" "$T/err.txt" || fail "no disk-full message: $(tail -3 "$T/err.txt")"
[ "$(grep -c 'error' "$T/err.txt")" -eq 1 ] || fail "expected one error line: $(cat "$T/err.txt")"
[ -z "$(find "$mnt" -name '.*partial')" ] || fail "temporary files left: $(find "$mnt" -name '.*partial' | head -3)"
[ -z "$(find "$mnt" -type f -size 0)" ] || fail "empty files under final names: $(find "$mnt" -type f -size 0 | head -3)"
"$PY" - "$mnt/ds" <<'PYEOF'
import json, os, sys
import png
split = os.path.join(sys.argv[1], "train_pbr")
for s in os.listdir(split):  # the scene that failed was removed whole
    assert s.startswith(".") or os.path.exists(os.path.join(split, s, "scene_gt_coco.json")), "incomplete scene left: " + s
n = 0
for d, _, files in os.walk(sys.argv[1]):
    for f in files:
        p = os.path.join(d, f)
        if f.endswith(".png"):
            w, h, rows, _ = png.Reader(filename=p).read()
            assert sum(1 for _ in rows) == h, p  # every row decodes
        elif f.endswith(".json"):
            json.load(open(p))
        n += 1
assert n > 0
print("full disk: %d files left, all complete" % n)
PYEOF
echo "full disk: ok"
