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

# render.denoise: the same lit plane at 8 spp, raw and denoised; the denoised one is smoother
# (pixel-to-pixel differences, read back with pypng) and keeps the mean.
for mode in false true; do
  cat > "$T/lit_$mode.yaml" <<YAML
camera:
  resolution: [64, 48]
  intrinsics: {fx: 200, fy: 200, cx: 31.5, cy: 23.5}
  pose: {look_at: {eye: [0, -40, 200], target: [0, 0, 0], up: [0, 1, 0]}}
objects:
  - {name: floor, primitive: {type: plane, size: [1000, 1000]}, material: matte_floor}
lights:
  - {type: rect, position: [40, 20, 250], target: [40, 20, 0], size: [200, 200], intensity: 4}
  - {type: environment, intensity: 0.2}
render: {spp: 8, denoise: $mode}
YAML
  "$BINSYNTH" render "$T/lit_$mode.yaml" --out "$T/lit_$mode" 2>/dev/null
done
"$PY" - "$T/lit_false/rgb.png" "$T/lit_true/rgb.png" <<'PYEOF'
import sys
import numpy as np, png
def load(p):
    w, h, rows, _ = png.Reader(filename=p).read()
    return np.array([list(r) for r in rows], dtype=float)
raw, den = load(sys.argv[1]), load(sys.argv[2])
rough = lambda a: np.abs(np.diff(a, axis=1)).mean()
assert rough(den) < 0.5 * rough(raw), (rough(raw), rough(den))
assert abs(den.mean() - raw.mean()) < 0.02 * raw.mean(), (raw.mean(), den.mean())
print("denoise: roughness %.2f -> %.2f" % (rough(raw), rough(den)))
PYEOF
