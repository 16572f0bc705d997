# Lens distortion (camera.distortion) and sensors in scene files:
# - a distorted dataset has the pinhole one's poses, K and labels' counts, cam_dist in
#   scene_camera.json and camera.json, and validates (masks and bbox_obj re-rendered through the
#   same lens);
# - OpenCV's own lens model (cv2.projectPoints) maps the pinhole dataset's amodal masks onto the
#   distorted ones: no mismatch more than a pixel from a mask edge;
# - a lens that folds over inside the image is one error line, exit 2, nothing written;
# - `binsynth render` with `sensor:` in the scene file writes the sensor's depth in depth.* and
#   the exact depth in depth_gt.*, equal to the ideal render's depth, with the same masks.
source "$(dirname "$0")/common.sh"
base() {
  cat <<YAML
seed: 3
scenes: 1
views: 2
part: {mesh: $SRC/scenes/models/channel.ply, units: mm}
count: 30
bin: {inner_size: [150, 110, 50], wall: 5}
camera: {resolution: [320, 240], intrinsics: {fx: 250, fy: 250, cx: 161.5, cy: 118.5}, height_mm: [260, 280]$1}
render: {spp: 1, max_bounces: 1}
output: {rgb_format: png}
YAML
}
base "" > "$T/pin.yaml"
base ", distortion: [-0.28, 0.09, 0.01, -0.006, 0.01]" > "$T/dist.yaml"
for c in pin dist; do
  "$BINSYNTH" generate "$T/$c.yaml" --out "$T/$c" --cache "$T/cache" 2>"$T/log_$c" || fail "generate $c: $(tail -3 "$T/log_$c")"
done
s=train_pbr/000000
cmp "$T/pin/$s/scene_gt.json" "$T/dist/$s/scene_gt.json" || fail "the lens changed the poses"
"$BINSYNTH" validate "$T/dist" >"$T/val" 2>&1 || fail "validate: $(tail -4 "$T/val")"
"$PY" - "$T" <<'PYEOF'
import sys, json
T = sys.argv[1]
a = json.load(open(f"{T}/dist/train_pbr/000000/scene_camera.json")); b = json.load(open(f"{T}/pin/train_pbr/000000/scene_camera.json"))
for k in a:
    assert a[k]["cam_dist"] == [-0.28, 0.09, 0.01, -0.006, 0.01], a[k]
    assert a[k]["cam_K"] == b[k]["cam_K"] and "cam_dist" not in b[k]
assert json.load(open(f"{T}/dist/camera.json"))["cam_dist"][0] == -0.28
PYEOF
# A lens whose radial map folds back before the image corner.
base ", distortion: {k1: -0.9}" > "$T/fold.yaml"
expect_error 2 "fold.yaml:7:" -- "$BINSYNTH" generate "$T/fold.yaml" --out "$T/fold" --cache "$T/cache"
grep -qF "camera.distortion" "$T/stderr" || fail "the error does not name the field: $(cat "$T/stderr")"
[ ! -e "$T/fold" ] || fail "a bad config wrote $T/fold"
base ", distortion: [0.1, 0.2, 0.3]" > "$T/three.yaml"
expect_error 2 "4, 5 or 8 coefficients" -- "$BINSYNTH" generate "$T/three.yaml" --out "$T/three" --cache "$T/cache"

# A scene file with a sensor and a lens, against the same file without the sensor.
sed "s|mesh: models/|mesh: $SRC/scenes/models/|; s|^camera:|camera:\n  distortion: {k1: -0.2, k2: 0.05}|" "$SRC/scenes/quickstart.yaml" > "$T/scene_ideal.yaml"
cp -r "$SRC/scenes/materials" "$T/" 2>/dev/null || true
{ cat "$T/scene_ideal.yaml"; echo "sensor: {preset: azure_kinect_wfov, rgb: {enabled: false}}"; } > "$T/scene_kinect.yaml"
for c in ideal kinect; do
  "$BINSYNTH" render "$T/scene_$c.yaml" --out "$T/r_$c" --spp 2 2>"$T/log_r$c" || fail "render $c: $(tail -3 "$T/log_r$c")"
done
cmp "$T/r_ideal/depth.png" "$T/r_kinect/depth_gt.png" || fail "depth_gt.png is not the ideal render's depth"
[ ! -e "$T/r_ideal/depth_gt.png" ] || fail "depth_gt.png written without a depth sensor"
cmp -s "$T/r_ideal/depth.png" "$T/r_kinect/depth.png" && fail "the sensor changed no depth"
cmp "$T/r_ideal/rgb.png" "$T/r_kinect/rgb.png" || fail "rgb changed with the RGB model off"
diff -r "$T/r_ideal/mask" "$T/r_kinect/mask" >/dev/null || fail "the sensor changed the masks"
"$PY" - "$T" <<'PYEOF'
import sys, json
T = sys.argv[1]
k = json.load(open(f"{T}/r_kinect/gt.json")); i = json.load(open(f"{T}/r_ideal/gt.json"))
assert k["sensor"]["model"] == "azure_kinect_wfov (with overrides)" and "sensor" not in i, k.get("sensor")
assert k["cam_dist"][:2] == [-0.2, 0.05] and k["instances"] == i["instances"]
PYEOF

# OpenCV's lens model, independently of binsynth's.
if ! "$PY" -c "import cv2" 2>/dev/null; then
  echo "distortion: ok (OpenCV check skipped: python3-opencv missing; scripts/setup --tests installs it)"
  exit 77
fi
"$PY" - "$T/dist/$s" "$T/pin/$s" <<'PYEOF'
import cv2, numpy as np, json, sys, glob
a, b = sys.argv[1], sys.argv[2]   # distorted and pinhole scene folders
inter = union = far_total = n = 0
for key, c in json.load(open(a + "/scene_camera.json")).items():
    K = np.array(c["cam_K"]).reshape(3, 3); d = np.array(c["cam_dist"], float); im = int(key)
    H, W = cv2.imread(f"{b}/depth/{im:06d}.png", -1).shape
    # Where each pinhole pixel's ray lands in the distorted image, by OpenCV.
    ys, xs = np.mgrid[0:H, 0:W]
    rays = np.stack([(xs - K[0, 2]) / K[0, 0], (ys - K[1, 2]) / K[1, 1], np.ones((H, W))], -1).reshape(-1, 1, 3)
    uv, _ = cv2.projectPoints(rays, np.zeros(3), np.zeros(3), K, d)
    u = np.rint(uv[:, 0, 0]).astype(int).reshape(H, W); v = np.rint(uv[:, 0, 1]).astype(int).reshape(H, W)
    ok = (u >= 0) & (v >= 0) & (u < W) & (v < H)
    box = np.ones((3, 3), np.uint8)
    for f in sorted(glob.glob(f"{b}/mask/{im:06d}_*.png")):
        mp = cv2.imread(f, 0) > 127
        md = cv2.imread(f.replace(b, a), 0) > 127
        warped = np.zeros_like(mp); warped[ok] = md[v[ok], u[ok]]
        inter += (warped & mp & ok).sum(); union += ((warped | mp) & ok).sum()
        edge = cv2.dilate(mp.astype(np.uint8), box) != cv2.erode(mp.astype(np.uint8), box)  # within a pixel of the pinhole mask's edge
        far_total += ((warped != mp) & ok & ~(cv2.dilate(edge.astype(np.uint8), box) > 0)).sum(); n += 1
iou = inter / max(1, union)
print(f"{n} amodal masks: IoU {iou:.4f} after OpenCV's lens model, {far_total} pixels differing away from an edge")
assert n > 20 and far_total == 0 and iou > 0.94, (n, far_total, iou)
PYEOF
echo "distortion: ok"
