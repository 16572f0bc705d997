# Many processes, one dataset: shards started together on one --out, and two identical jobs at
# once, all finish (each writer has its own temporary names) and the result validates; one
# shard's share alone does not pass as the whole dataset.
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
"$BINSYNTH" generate "$cfg" --out "$T/warm" --cache "$T/cache" 2>/dev/null  # fills the collision cache
for trial in 1 2 3; do
  out="$T/shards_$trial"
  pids=()
  for i in 0 1 2 3; do
    "$BINSYNTH" generate "$cfg" --out "$out" --cache "$T/cache" --shard "$i/4" 2>"$T/shard_${trial}_$i.log" &
    pids+=($!)
  done
  for i in 0 1 2 3; do wait "${pids[$i]}" || fail "trial $trial: shard $i/4 failed: $(tail -2 "$T/shard_${trial}_$i.log")"; done
  "$BINSYNTH" validate "$out" > "$T/valid_$trial.txt" || fail "trial $trial: $(cat "$T/valid_$trial.txt")"
  grep -q "4 scenes" "$T/valid_$trial.txt" || fail "trial $trial: $(cat "$T/valid_$trial.txt")"
  [ -z "$(find "$out" -name '.*partial')" ] || fail "trial $trial: temporary files left behind"
done
for trial in 1 2; do
  out="$T/twins_$trial"
  "$BINSYNTH" generate "$cfg" --out "$out" --cache "$T/cache" 2>"$T/twin_a.log" & a=$!
  "$BINSYNTH" generate "$cfg" --out "$out" --cache "$T/cache" 2>"$T/twin_b.log" & b=$!
  wait $a || fail "twin a failed: $(tail -2 "$T/twin_a.log")"
  wait $b || fail "twin b failed: $(tail -2 "$T/twin_b.log")"
  "$BINSYNTH" validate "$out" > "$T/twins.txt" || fail "twins: $(cat "$T/twins.txt")"
  diff <(cd "$T/warm/train_pbr" && find . -type f | sort | xargs sha256sum) <(cd "$out/train_pbr" && find . -type f | sort | xargs sha256sum) \
    || fail "two jobs at once wrote other bytes than one job alone"
done
# One shard's share alone: validate names what is missing.
"$BINSYNTH" generate "$cfg" --out "$T/half" --cache "$T/cache" --shard 0/2 2>/dev/null
set +e
"$BINSYNTH" validate "$T/half" > "$T/half.txt" 2>&1
rc=$?
set -e
[ "$rc" -eq 1 ] || fail "validate passed one shard's share: $(cat "$T/half.txt")"
grep -q "2 of 4 scenes are missing or incomplete (000001, 000003)" "$T/half.txt" || fail "$(cat "$T/half.txt")"
echo "concurrent jobs: ok"
