# Several part types in one bin (`parts:`): per-type counts within their ranges, one model and
# one models_info entry (with its symmetries) per type, every COCO category, a dataset that
# validates; bad part lists refused with one line, exit 2 and nothing written.
source "$(dirname "$0")/common.sh"
P="$WORK/../parts"  # the hard parts, made by scripts/make_parts.py at build time
cfg="$T/mix.yaml"
cat > "$cfg" <<YAML
seed: 3
scenes: 3
views: 2
name: mix
parts:
  - {mesh: $SRC/scenes/models/channel.ply, units: mm, obj_id: 1, name: channel, count: [3, 5],
     symmetry: {discrete: [[-1, 0, 0, 0,  0, -1, 0, 0,  0, 0, 1, 0,  0, 0, 0, 1]]}}
  - {mesh: $SRC/scenes/models/plate.ply, units: mm, obj_id: 2, name: plate, weight: 2, material: brushed_steel,
     symmetry: {discrete: [[1, 0, 0, 0,  0, -1, 0, 0,  0, 0, -1, 0,  0, 0, 0, 1]]}}
  - {mesh: $P/ring.ply, units: mm, obj_id: 7, name: ring, weight: 1,
     symmetry: {continuous: [{axis: [0, 0, 1], offset: [0, 0, 0]}], discrete: [[1, 0, 0, 0,  0, -1, 0, 0,  0, 0, -1, 0,  0, 0, 0, 1]]}}
count: [8, 12]
bin: {inner_size: [160, 120, 60], wall: 5}
camera: {resolution: [160, 120], intrinsics: {fx: 150, fy: 150, cx: 79.5, cy: 59.5}, cap_angle_deg: 20, height_mm: [270, 330]}
render: {spp: 2, max_bounces: 2}
YAML
"$BINSYNTH" generate "$cfg" --out "$T/mix" --cache "$T/cache" 2>"$T/mix.log" || fail "$(tail -3 "$T/mix.log")"
"$BINSYNTH" validate "$T/mix" > "$T/valid.txt" || fail "validate: $(cat "$T/valid.txt")"
"$PY" - "$T/mix" <<'PYEOF'
import json, os, sys, collections
root = sys.argv[1]
info = json.load(open(root + "/models/models_info.json"))
assert sorted(info) == ["1", "2", "7"], info.keys()
for k in info:
    assert os.path.exists(root + "/models/obj_%06d.ply" % int(k)), k
    assert "symmetries_discrete" in info[k] and len(info[k]["symmetries_discrete"][0]) == 16, info[k]
assert info["7"]["symmetries_continuous"] == [{"axis": [0.0, 0.0, 1.0], "offset": [0.0, 0.0, 0.0]}], info["7"]
assert "symmetries_continuous" not in info["1"]
coco = json.load(open(root + "/coco_annotations.json"))
assert [(c["id"], c["name"]) for c in coco["categories"]] == [(1, "channel"), (2, "plate"), (7, "ring")], coco["categories"]
seen = collections.Counter()
for s in range(3):
    d = root + "/train_pbr/%06d" % s
    phys = json.load(open(d + "/scene_physics.json"))
    per = {t["obj_id"]: t for t in phys["parts_per_type"]}
    assert 3 <= per[1]["asked"] <= 5, per
    assert 8 <= per[2]["asked"] + per[7]["asked"] <= 12, per
    gt = json.load(open(d + "/scene_gt.json"))
    ids = collections.Counter(g["obj_id"] for g in gt["0"])
    assert ids == collections.Counter({k: per[k]["placed"] for k in per if per[k]["placed"]}), (ids, per)
    seen.update(ids)
assert all(seen[k] > 0 for k in (1, 2, 7)), seen
ann = collections.Counter(a["category_id"] for a in coco["annotations"])
assert set(ann) <= {1, 2, 7} and len(ann) == 3, ann
print("part types:", dict(seen))
PYEOF
bad() {  # name, yaml (replacing the parts list), fragment
  { sed -n '1,4p' "$cfg"; printf '%s\n' "$2"; sed -n '/^bin:/,$p' "$cfg"; } > "$T/$1.yaml"
  expect_error 2 "$3" -- "$BINSYNTH" generate "$T/$1.yaml" --out "$T/out_$1" --cache "$T/cache"
  [ ! -e "$T/out_$1" ] || fail "$1: output written for a rejected config"
}
bad wrong_symmetry "parts:
  - {mesh: $SRC/scenes/models/plate.ply, symmetry: {discrete: [[-1, 0, 0, 0,  0, -1, 0, 0,  0, 0, 1, 0,  0, 0, 0, 1]]}}
count: 5" "parts[0].symmetry.discrete: discrete symmetry 1 does not map the model onto itself"
bad reflection "parts:
  - {mesh: $SRC/scenes/models/plate.ply, symmetry: {discrete: [[1, 0, 0, 0,  0, -1, 0, 0,  0, 0, 1, 0,  0, 0, 0, 1]]}}
count: 5" "not a rigid transform"
bad same_obj_id "parts:
  - {mesh: $SRC/scenes/models/plate.ply, obj_id: 3}
  - {mesh: $SRC/scenes/models/channel.ply, obj_id: 3}
count: 5" "obj_id 3 is already used by part type 1"
bad both_forms "part: {mesh: $SRC/scenes/models/plate.ply}
parts:
  - {mesh: $SRC/scenes/models/channel.ply}
count: 5" "give one of part (one type), parts (a list) or parts_from"
bad list_under_part "part:
  - {mesh: $SRC/scenes/models/channel.ply}
count: 5" "a list of part types goes under 'parts:'"
bad own_counts_and_count "parts:
  - {mesh: $SRC/scenes/models/channel.ply, count: [1, 2]}
count: 5" "every part type gives its own count"
bad weight_and_count "parts:
  - {mesh: $SRC/scenes/models/channel.ply, count: [1, 2], weight: 3}" "either its own count or a weight"
bad no_count "parts:
  - {mesh: $SRC/scenes/models/channel.ply}
  - {mesh: $SRC/scenes/models/plate.ply, count: 2}" "missing required key 'count'"
bad unknown_material "parts:
  - {mesh: $SRC/scenes/models/channel.ply, material: brushd_steel}
count: 5" "parts[0].material: unknown material 'brushd_steel' (presets: "
grep -q "mix.yaml\|unknown_material.yaml:6:" "$T/stderr" || fail "no file:line for the material: $(cat "$T/stderr")"
echo "part types: ok"
