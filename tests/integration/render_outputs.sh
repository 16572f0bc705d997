# `binsynth render` writes what it promises; checked with independent readers (pypng, json).
source "$(dirname "$0")/common.sh"
cat > "$T/plane.yaml" <<YAML
camera:
  resolution: [80, 60]
  intrinsics: {fx: 70, fy: 72, cx: 39.5, cy: 29.5}
  pose: {cam_R_w2c: [1, 0, 0, 0, -1, 0, 0, 0, -1], cam_t_w2c: [0, 0, 412.3]}
objects:
  - {name: floor, primitive: {type: plane, size: [5000, 5000]}, annotate: true, obj_id: 7}
YAML
"$BINSYNTH" render "$T/plane.yaml" --out "$T/out" 2>/dev/null
for f in rgb.png depth.png depth.exr normals.exr normals.png instances.png gt.json mask/000000.png mask_visib/000000.png; do
  [ -s "$T/out/$f" ] || fail "missing $f"
done
[ -z "$(find "$T/out" -name '.*partial')" ] || fail "temporary files left behind"
"$PY" - "$T/out" <<'PYEOF'
import json, sys, png
out = sys.argv[1]
gt = json.load(open(out + "/gt.json"))
assert gt["cam_K"] == [70, 0, 39.5, 0, 72, 29.5, 0, 0, 1], gt["cam_K"]
assert gt["depth_scale"] == 0.1
w, h, rows, info = png.Reader(out + "/depth.png").read()
assert info["bitdepth"] == 16 and info["greyscale"] and (w, h) == (80, 60), info
vals = {v for r in rows for v in r}
assert vals == {4123}, vals           # 412.3 mm / 0.1
w, h, rows, info = png.Reader(out + "/mask/000000.png").read()
assert info["bitdepth"] == 8 and info["greyscale"]
assert {v for r in rows for v in r} == {255}
inst = gt["instances"][0]
assert inst["obj_id"] == 7 and inst["px_count_visib"] == 80 * 60 and inst["visib_fract"] < 1.0  # plane exceeds the image
assert inst["bbox_obj"][0] < 0 and inst["bbox_visib"] == [0, 0, 79, 59], inst
t = inst["cam_t_m2c"]; assert abs(t[2] - 412.3) < 1e-9, t
print("render outputs: ok")
PYEOF
