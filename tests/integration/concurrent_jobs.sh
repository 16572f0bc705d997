# Many processes, one dataset: shards 0..3 of 4 started at once on one --out (10 trials) and two
# identical jobs at once (2 trials). Every time the whole folder (root files, scenes and the
# dataset-level COCO written by whichever process finished last) equals the unsharded run byte
# for byte, with no lock or temporary file left. One shard's share alone does not pass
# validate; finalize names what is missing, then writes the COCO once the rest is made. A folder
# holding another config's dataset is refused before anything is written.
source "$(dirname "$0")/common.sh"
cfg="$T/ds.yaml"
cat > "$cfg" <<YAML
seed: 5
scenes: 4
views: 1
name: t
part: {mesh: $SRC/scenes/models/channel.ply, units: mm, obj_id: 1}
count: [6, 8]
bin: {inner_size: [160, 120, 60], wall: 5}
camera: {resolution: [96, 72], intrinsics: {fx: 90, fy: 90, cx: 47.5, cy: 35.5}, cap_angle_deg: 20, height_mm: [270, 330]}
render: {spp: 1, max_bounces: 1}
YAML
listing() { (cd "$1" && find . -type f | sort | xargs sha256sum); }
"$BINSYNTH" generate "$cfg" --out "$T/alone" --cache "$T/cache" 2>/dev/null  # the reference; fills the collision cache
[ -f "$T/alone/coco_annotations.json" ] || fail "the unsharded run wrote no coco_annotations.json"
listing "$T/alone" > "$T/alone.sha"
same_as_alone() {  # DIR WHAT
  listing "$1" > "$T/got.sha"
  diff "$T/alone.sha" "$T/got.sha" > "$T/diff.txt" || fail "$2: other files or bytes than one job alone: $(head -5 "$T/diff.txt")"
  [ -z "$(find "$1" -name '.*partial' -o -name '.*.lock')" ] || fail "$2: temporary or lock files left behind"
}
for trial in $(seq 1 10); do
  out="$T/shards_$trial"
  pids=()
  for i in 0 1 2 3; do
    "$BINSYNTH" generate "$cfg" --out "$out" --cache "$T/cache" --shard "$i/4" 2>"$T/shard_${trial}_$i.log" &
    pids+=($!)
  done
  for i in 0 1 2 3; do wait "${pids[$i]}" || fail "trial $trial: shard $i/4 failed: $(tail -2 "$T/shard_${trial}_$i.log")"; done
  same_as_alone "$out" "trial $trial"
  [ "$(cat "$T"/shard_${trial}_*.log | grep -c 'wrote .*coco_annotations.json')" -ge 1 ] || fail "trial $trial: no shard wrote the COCO file"
done
"$BINSYNTH" validate "$T/shards_1" > "$T/valid.txt" || fail "$(cat "$T/valid.txt")"
grep -q "4 scenes" "$T/valid.txt" || fail "$(cat "$T/valid.txt")"
for trial in 1 2; do
  out="$T/twins_$trial"
  "$BINSYNTH" generate "$cfg" --out "$out" --cache "$T/cache" 2>"$T/twin_a.log" & a=$!
  "$BINSYNTH" generate "$cfg" --out "$out" --cache "$T/cache" 2>"$T/twin_b.log" & b=$!
  wait $a || fail "twin a failed: $(tail -2 "$T/twin_a.log")"
  wait $b || fail "twin b failed: $(tail -2 "$T/twin_b.log")"
  same_as_alone "$out" "twins $trial"
done
# A scene whose lock another live process holds is left to it; once that process is killed
# (SIGKILL: its lock dies with it), a re-run makes the scene.
mkdir -p "$T/held/train_pbr"
(exec 9>"$T/held/train_pbr/.000002.lock"; flock -n 9; exec sleep 60) & holder=$!
sleep 0.3
"$BINSYNTH" generate "$cfg" --out "$T/held" --cache "$T/cache" 2>"$T/held.log"
grep -q "1 scenes were being made by another process" "$T/held.log" || fail "held lock ignored: $(cat "$T/held.log")"
[ ! -e "$T/held/train_pbr/000002" ] && [ ! -e "$T/held/coco_annotations.json" ] || fail "a held scene was made, or the COCO written"
kill -9 $holder
wait $holder 2>/dev/null || true
"$BINSYNTH" generate "$cfg" --out "$T/held" --cache "$T/cache" 2>/dev/null
same_as_alone "$T/held" "after a lock holder was killed"
# One shard's share alone: validate and finalize name what is missing; no COCO file yet.
"$BINSYNTH" generate "$cfg" --out "$T/half" --cache "$T/cache" --shard 0/2 2>"$T/half.log"
grep -q "2 scenes of the dataset not complete yet (000001, 000003)" "$T/half.log" || fail "$(tail -2 "$T/half.log")"
[ ! -e "$T/half/coco_annotations.json" ] || fail "one shard's share wrote a dataset-level COCO file"
set +e
"$BINSYNTH" validate "$T/half" > "$T/half.txt" 2>&1
rc=$?
set -e
[ "$rc" -eq 1 ] || fail "validate passed one shard's share: $(cat "$T/half.txt")"
grep -q "2 of 4 scenes are missing or incomplete (000001, 000003)" "$T/half.txt" || fail "$(cat "$T/half.txt")"
expect_error 1 "2 of 4 scenes are missing or incomplete (000001, 000003)" -- "$BINSYNTH" finalize "$T/half"
# The other shard completes the dataset and writes the COCO file; finalize (what a dependent
# Slurm job runs) writes the same bytes again.
"$BINSYNTH" generate "$cfg" --out "$T/half" --cache "$T/cache" --shard 1/2 2>/dev/null
rm "$T/half/coco_annotations.json"
"$BINSYNTH" finalize "$T/half" > "$T/fin.txt" || fail "finalize: $(cat "$T/fin.txt")"
grep -q "4 scenes complete" "$T/fin.txt" || fail "$(cat "$T/fin.txt")"
same_as_alone "$T/half" "two shards one after the other, then finalize"
expect_error 2 "binsynth_dataset.json: missing" -- "$BINSYNTH" finalize "$T"
# Another config into the same folder: refused, nothing changed.
sed 's/seed: 5/seed: 6/' "$cfg" > "$T/other.yaml"
expect_error 2 "scenes 0-3 were made with another config (seed 5 -> 6); use a new --out, or --overwrite" -- "$BINSYNTH" generate "$T/other.yaml" --out "$T/alone" --cache "$T/cache"
same_as_alone "$T/alone" "after a refused job of another config"
echo "concurrent jobs: ok"
