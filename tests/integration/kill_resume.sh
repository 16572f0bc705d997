# SIGKILL at 5 random points of a job (and at 3 of a two-sensor rig job, BOP's multi-sensor
# layout), then the same command again: the result equals an uninterrupted run byte for byte,
# with no temporary or lock file left. The points are drawn from KILL_SEED (printed, to replay a
# failure).
source "$(dirname "$0")/common.sh"
cfg="$T/ds.yaml"
cat > "$cfg" <<YAML
seed: 11
scenes: 4
views: 2
name: t
part: {mesh: $SRC/scenes/models/channel.ply, units: mm, obj_id: 1}
count: [10, 14]
bin: {inner_size: [160, 120, 60], wall: 5}
camera: {resolution: [192, 144], intrinsics: {fx: 180, fy: 180, cx: 95.5, cy: 71.5}, cap_angle_deg: 20, height_mm: [270, 330]}
render: {spp: 16, max_bounces: 2}
YAML
rig="$T/rig.yaml"
sed 's/^camera: .*/camera:\n  cap_angle_deg: 20\n  height_mm: [270, 330]\n  rig:\n    - {name: main, resolution: [192, 144], intrinsics: {fx: 180, fy: 180, cx: 95.5, cy: 71.5}}\n    - {name: mono, resolution: [160, 120], fov_deg: 45, modalities: [gray, depth], formats: {gray: tif, depth: tif}, rig_from_sensor: {t: [40, 0, 0]}}/' "$cfg" > "$rig"
listing() { (cd "$1" && find . -type f | sort | xargs sha256sum); }
"$BINSYNTH" generate "$cfg" --out "$T/warm" --cache "$T/cache" 2>/dev/null  # fills the collision cache
seed=${KILL_SEED:-$(( $(date +%s) % 100000 ))}
RANDOM=$seed
killed_runs() {  # config, name, kill points
  local cfg=$1 name=$2 points=$3 start ms at out
  start=$(date +%s%N)
  "$BINSYNTH" --threads 2 generate "$cfg" --out "$T/alone_$name" --cache "$T/cache" 2>/dev/null
  ms=$(( ($(date +%s%N) - start) / 1000000 ))
  listing "$T/alone_$name" > "$T/alone.sha"
  echo "$name: uninterrupted run: $ms ms; kill points from KILL_SEED=$seed"
  for i in $(seq 1 "$points"); do
  at=$(( ms * (5 + RANDOM % 90) / 100 ))
  out="$T/killed_${name}_$i"
  "$BINSYNTH" --threads 2 generate "$cfg" --out "$out" --cache "$T/cache" 2>/dev/null & pid=$!
  sleep "$(awk -v m="$at" 'BEGIN { printf "%.3f", m / 1000 }')"
  kill -9 $pid 2>/dev/null || true
  wait $pid 2>/dev/null || true
  "$BINSYNTH" --threads 2 generate "$cfg" --out "$out" --cache "$T/cache" 2>"$T/resume_$i.log" || fail "resume $i: $(tail -2 "$T/resume_$i.log")"
  listing "$out" > "$T/got.sha"
  diff "$T/alone.sha" "$T/got.sha" > "$T/diff.txt" || fail "killed at $at ms (KILL_SEED=$seed): other bytes after resuming: $(head -5 "$T/diff.txt")"
  [ -z "$(find "$out" -name '.*partial' -o -name '.*.lock')" ] || fail "killed at $at ms: temporary or lock files left: $(find "$out" -name '.*partial' -o -name '.*.lock' | head -3)"
  echo "killed at $at ms: resumed byte-identical ($(grep -o '[0-9]* complete scenes skipped' "$T/resume_$i.log"))"
  done
}
killed_runs "$cfg" single 5
killed_runs "$rig" rig 3
[ -f "$T/alone_rig/train_pbr/000000/scene_gt_coco_mono.json" ] && [ -f "$T/alone_rig/train_pbr/000000/gray_mono/000001.tif" ] || fail "the rig job did not write the multi-sensor layout"
echo "kill and resume: ok"
