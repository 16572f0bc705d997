# Several jobs, one dataset: two configs with other part types and first_scene ranges merge
# into one folder that validates (models_info and COCO hold both); overlapping ranges and an
# obj_id reused for another mesh are refused; a changed config is refused naming what changed,
# and --overwrite replaces that job's scenes with exactly what a fresh run writes.
source "$(dirname "$0")/common.sh"
job() {  # file, part mesh, obj_id, first_scene, spp
  cat > "$T/$1.yaml" <<YAML
seed: 8
scenes: 2
views: 1
name: merged
first_scene: $4
part: {mesh: $SRC/scenes/models/$2.ply, units: mm, obj_id: $3, name: $2}
count: [5, 7]
bin: {inner_size: [160, 120, 60], wall: 5}
camera: {resolution: [96, 72], intrinsics: {fx: 90, fy: 90, cx: 47.5, cy: 35.5}, cap_angle_deg: 20, height_mm: [270, 330]}
render: {spp: $5, max_bounces: 1}
YAML
}
job a plate 1 0 1
job b channel 2 2 1
"$BINSYNTH" generate "$T/a.yaml" --out "$T/ds" --cache "$T/cache" 2>/dev/null
"$BINSYNTH" generate "$T/b.yaml" --out "$T/ds" --cache "$T/cache" 2>"$T/b.log"
grep -q "all scenes complete" "$T/b.log" || fail "the second job did not complete the dataset: $(tail -2 "$T/b.log")"
"$BINSYNTH" validate "$T/ds" > "$T/valid.txt" || fail "$(cat "$T/valid.txt")"
grep -q "^4 scenes" "$T/valid.txt" || fail "$(cat "$T/valid.txt")"
"$PY" - "$T/ds" <<'PYEOF'
import json, sys
root = sys.argv[1]
info = json.load(open(root + "/models/models_info.json"))
assert sorted(info) == ["1", "2"], info.keys()
meta = json.load(open(root + "/binsynth_dataset.json"))
assert [(j["first_scene"], j["scenes"]) for j in meta["jobs"]] == [(0, 2), (2, 2)] and meta["scenes"] == 4, meta
coco = json.load(open(root + "/coco_annotations.json"))
assert sorted({i["id"] // 1000 for i in coco["images"]}) == [0, 1, 2, 3], coco["images"]
assert {a["category_id"] for a in coco["annotations"]} == {1, 2}
for s, obj in ((0, 1), (1, 1), (2, 2), (3, 2)):
    gt = json.load(open(root + "/train_pbr/%06d/scene_gt.json" % s))
    assert {g["obj_id"] for g in gt["0"]} == {obj}, (s, gt["0"][0])
print("merged dataset: ok")
PYEOF
# The second job alone in its own folder makes the same scene bytes (seeds follow the scene id).
"$BINSYNTH" generate "$T/b.yaml" --out "$T/b_alone" --cache "$T/cache" 2>/dev/null
diff <(cd "$T/ds/train_pbr/000002" && find . -type f | sort | xargs sha256sum) <(cd "$T/b_alone/train_pbr/000002" && find . -type f | sort | xargs sha256sum) \
  || fail "scene 2 differs between the merged dataset and its job alone"
# Refused, with nothing changed.
before=$(cd "$T/ds" && find . -type f | sort | xargs sha256sum)
job c channel 3 1 1
expect_error 2 "scenes 1-2 overlap another job's scenes 0-1" -- "$BINSYNTH" generate "$T/c.yaml" --out "$T/ds" --cache "$T/cache"
job d channel 1 4 1
expect_error 2 "obj_id 1 is already another part" -- "$BINSYNTH" generate "$T/d.yaml" --out "$T/ds" --cache "$T/cache"
job a2 plate 1 0 2
expect_error 2 "scenes 0-1 were made with another config (render.spp 1 -> 2); use a new --out, or --overwrite" -- \
  "$BINSYNTH" generate "$T/a2.yaml" --out "$T/ds" --cache "$T/cache"
[ "$before" = "$(cd "$T/ds" && find . -type f | sort | xargs sha256sum)" ] || fail "a refused job changed the dataset"
# --overwrite: job a's scenes replaced; they equal a fresh run of the changed config.
"$BINSYNTH" generate "$T/a2.yaml" --out "$T/ds" --cache "$T/cache" --overwrite 2>/dev/null
"$BINSYNTH" generate "$T/a2.yaml" --out "$T/a2_fresh" --cache "$T/cache" 2>/dev/null
for s in 000000 000001; do
  diff <(cd "$T/ds/train_pbr/$s" && find . -type f | sort | xargs sha256sum) <(cd "$T/a2_fresh/train_pbr/$s" && find . -type f | sort | xargs sha256sum) \
    || fail "scene $s after --overwrite differs from a fresh run"
done
"$BINSYNTH" validate "$T/ds" > "$T/valid2.txt" || fail "after --overwrite: $(cat "$T/valid2.txt")"
# --first-scene overrides the file.
"$BINSYNTH" generate "$T/a.yaml" --out "$T/shifted" --cache "$T/cache" --first-scene 10 2>/dev/null
[ -d "$T/shifted/train_pbr/000010" ] && [ -d "$T/shifted/train_pbr/000011" ] && [ ! -e "$T/shifted/train_pbr/000000" ] || fail "--first-scene 10"
# A folder from a binsynth without job records: refused, or replaced whole with --overwrite.
"$BINSYNTH" generate "$T/a.yaml" --out "$T/old" --cache "$T/cache" 2>/dev/null
"$PY" -c "import json,sys; json.dump({'generator': 'binsynth 0.0.9', 'scenes': 3, 'views': 1}, open(sys.argv[1], 'w'))" "$T/old/binsynth_dataset.json"
mkdir -p "$T/old/train_pbr/000002" && touch "$T/old/train_pbr/000002/scene_gt.json"
expect_error 2 "written by an older binsynth (no job records); use a new --out, or --overwrite" -- "$BINSYNTH" generate "$T/a.yaml" --out "$T/old" --cache "$T/cache"
"$BINSYNTH" generate "$T/a.yaml" --out "$T/old" --cache "$T/cache" --overwrite 2>/dev/null
[ ! -e "$T/old/train_pbr/000002" ] || fail "--overwrite kept a scene of the old dataset"
"$BINSYNTH" validate "$T/old" > "$T/valid3.txt" || fail "after replacing an old dataset: $(cat "$T/valid3.txt")"
echo "dataset jobs: ok"
