# parts_from: a BOP models folder (written here: models_info.json with a symmetry, three PLY
# models in mm, one of them with vertex colours) as the part types. sample: 2 draws two types
# per scene; the symmetries reach models_info.json; vertex colours render and reach models/
# (file_colors: ignore drops them).
source "$(dirname "$0")/common.sh"
M="$T/bop/models"
mkdir -p "$M"
cp "$SRC/scenes/models/plate.ply" "$M/obj_000001.ply"
cp "$SRC/scenes/models/channel.ply" "$M/obj_000003.ply"
cp "$SRC/scenes/models/ring.ply" "$M/obj_000005.ply"
"$PY" - "$M" <<'PYEOF'
import json, sys
m = sys.argv[1]
# A 20 mm cube with vertex colours (as BOP's household sets ship them).
v = [(x, y, z) for x in (-10, 10) for y in (-10, 10) for z in (-10, 10)]
f = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
with open(m + "/obj_000009.ply", "w") as out:
    out.write("ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
              "property uchar red\nproperty uchar green\nproperty uchar blue\nelement face 12\nproperty list uchar int vertex_indices\nend_header\n")
    for p in v: out.write("%d %d %d 200 30 30\n" % p)
    for a, b, c, d in f: out.write("3 %d %d %d\n3 %d %d %d\n" % (a, b, c, a, c, d))
flip_x = [1, 0, 0, 0, 0, -1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1]
info = {"1": {"diameter": 41.2, "symmetries_discrete": [flip_x]}, "3": {"diameter": 32.2}, "5": {"diameter": 30.4,
        "symmetries_continuous": [{"axis": [0, 0, 1], "offset": [0, 0, 0]}]}, "9": {"diameter": 34.6}}
json.dump(info, open(m + "/models_info.json", "w"))
PYEOF
cfg() {  # name, parts_from mapping
  cat > "$T/$1.yaml" <<YAML
seed: 4
scenes: 4
views: 1
name: from_bop
parts_from: $2
count: [6, 9]
bin: {inner_size: [160, 120, 60], wall: 5}
camera: {resolution: [96, 72], intrinsics: {fx: 90, fy: 90, cx: 47.5, cy: 35.5}, cap_angle_deg: 20, height_mm: [270, 330]}
render: {spp: 1, max_bounces: 1}
YAML
}
cfg from "{bop_models: bop/models, obj_ids: [1, 3, 5], sample: 2, material: grey_abs}"
"$BINSYNTH" generate "$T/from.yaml" --out "$T/ds" --cache "$T/cache" 2>"$T/log" || fail "$(tail -3 "$T/log")"
"$BINSYNTH" validate "$T/ds" > "$T/valid.txt" || fail "$(cat "$T/valid.txt")"
"$PY" - "$T/ds" <<'PYEOF'
import json, sys
root = sys.argv[1]
info = json.load(open(root + "/models/models_info.json"))
assert sorted(info) == ["1", "3", "5"], info.keys()
assert info["1"]["symmetries_discrete"][0] == [1, 0, 0, 0, 0, -1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1], info["1"]
assert info["5"]["symmetries_continuous"][0]["axis"] == [0, 0, 1]
types = set()
for s in range(4):
    per = json.load(open(root + "/train_pbr/%06d/scene_physics.json" % s))["parts_per_type"]
    asked = {t["obj_id"]: t["asked"] for t in per if t["asked"] > 0}
    assert 1 <= len(asked) <= 2 and 6 <= sum(asked.values()) <= 9, per
    types.update(asked)
assert len(types) == 3, types   # over 4 scenes every type was drawn at least once
cats = [c["name"] for c in json.load(open(root + "/coco_annotations.json"))["categories"]]
assert cats == ["obj_000001", "obj_000003", "obj_000005"], cats
print("parts_from: ok")
PYEOF
cfg colours "{bop_models: bop/models, obj_ids: [9]}"
"$BINSYNTH" generate "$T/colours.yaml" --out "$T/out_c" --cache "$T/cache" 2>/dev/null || fail "a vertex-coloured model"
grep -q "property uchar red" "$T/out_c/models/obj_000009.ply" || fail "models/ lost the vertex colours"
cfg colours_ignored "{bop_models: bop/models, obj_ids: [9], file_colors: ignore}"
"$BINSYNTH" generate "$T/colours_ignored.yaml" --out "$T/out_ci" --cache "$T/cache" 2>/dev/null || fail "file_colors: ignore"
grep -q "property uchar red" "$T/out_ci/models/obj_000009.ply" && fail "file_colors: ignore kept the colours in models/"
cfg colours_bad "{bop_models: bop/models, obj_ids: [9], file_colors: reject}"
expect_error 2 "parts_from.file_colors: file_colors must be use" -- "$BINSYNTH" generate "$T/colours_bad.yaml" --out "$T/out_cb" --cache "$T/cache"
[ ! -e "$T/out_cb" ] || fail "output written for a rejected config"
cfg missing_id "{bop_models: bop/models, obj_ids: [1, 4]}"
expect_error 2 "obj_id 4 is not in" -- "$BINSYNTH" generate "$T/missing_id.yaml" --out "$T/out_m" --cache "$T/cache"
cfg no_folder "{bop_models: nowhere/models}"
expect_error 2 "holds no models_info.json" -- "$BINSYNTH" generate "$T/no_folder.yaml" --out "$T/out_n" --cache "$T/cache"
cfg too_many "{bop_models: bop/models, obj_ids: [1, 3], sample: 3}"
expect_error 2 "parts_from.sample" -- "$BINSYNTH" generate "$T/too_many.yaml" --out "$T/out_t" --cache "$T/cache"
cfg twice "{bop_models: bop/models, obj_ids: [1, 1]}"
expect_error 2 "obj_id 1 is listed twice" -- "$BINSYNTH" generate "$T/twice.yaml" --out "$T/out_2" --cache "$T/cache"
[ ! -e "$T/out_2" ] || fail "output written for a rejected config"
mkdir -p "$T/listbop/models"; echo '[{"diameter": 41.2}]' > "$T/listbop/models/models_info.json"
cfg list_info "{bop_models: listbop/models}"
expect_error 2 "must be a JSON object keyed by obj_id" -- "$BINSYNTH" generate "$T/list_info.yaml" --out "$T/out_l" --cache "$T/cache"
# Two part types of one name would be two COCO categories of that name.
sed "s#^parts_from: .*#parts:\n  - {name: plate, mesh: $SRC/scenes/models/plate.ply, obj_id: 1}\n  - {name: plate, mesh: $SRC/scenes/models/channel.ply, obj_id: 2}#" "$T/twice.yaml" > "$T/names.yaml"
expect_error 2 "name 'plate' is already used" -- "$BINSYNTH" generate "$T/names.yaml" --out "$T/out_names" --cache "$T/cache"
[ ! -e "$T/out_names" ] || fail "output written for a rejected config"
cfg velvet "{bop_models: bop/models, obj_ids: [1], material: velvet}"
expect_error 2 "velvet.yaml:5:" -- "$BINSYNTH" generate "$T/velvet.yaml" --out "$T/out_v" --cache "$T/cache"
grep -qF "parts_from.material: unknown material 'velvet'" "$T/stderr" || fail "$(cat "$T/stderr")"
echo "parts_from: ok"
