# Global options (--seed, --threads, --log-level) work before and after the subcommand, and every
# subcommand's --help lists them.
source "$(dirname "$0")/common.sh"
for cmd in render diff drop codebook generate validate; do
  "$BINSYNTH" $cmd --help > "$T/help_$cmd.txt"
  for opt in --seed --threads --log-level; do
    grep -q -- "$opt" "$T/help_$cmd.txt" || fail "$cmd --help does not list $opt"
  done
done
cat > "$T/drop.yaml" <<YAML
seed: 3
part: {mesh: $SRC/scenes/models/channel.ply, units: mm}
count: 12
bin: {inner_size: [160, 120, 60], wall: 5}
YAML
d() { "$BINSYNTH" "$@" --no-cache --no-render 2>/dev/null; }
d --seed 4 --threads 1 drop "$T/drop.yaml" --out "$T/before"
d drop "$T/drop.yaml" --out "$T/after" --seed 4 --threads 1
d drop "$T/drop.yaml" --out "$T/config_seed"
cmp -s "$T/before/poses.json" "$T/after/poses.json" || fail "--seed after the subcommand differs from --seed before it"
cmp -s "$T/before/poses.json" "$T/config_seed/poses.json" && fail "--seed after the subcommand was ignored"
"$BINSYNTH" drop "$T/drop.yaml" --out "$T/quiet" --no-cache --no-render --log-level error 2> "$T/quiet.log"
[ ! -s "$T/quiet.log" ] || fail "--log-level error after the subcommand still logged: $(cat "$T/quiet.log")"
expect_error 2 "threads" -- "$BINSYNTH" drop "$T/drop.yaml" --out "$T/bad" --threads -1
# The opening log line states what is in force: the --threads limit (before or after the
# subcommand), the samples with the denoiser's extra ones and whether it is on.
cat > "$T/gen.yaml" <<YAML
scenes: 1
views: 1
part: {mesh: $SRC/scenes/models/channel.ply, units: mm}
count: 3
bin: {inner_size: [120, 100, 60], wall: 5}
camera: {resolution: [64, 48], intrinsics: {fx: 60, fy: 60, cx: 31.5, cy: 23.5}, height_mm: [300, 300]}
render: {spp: 2, denoise: true}
YAML
"$BINSYNTH" --threads 1 generate "$T/gen.yaml" --out "$T/gen1" 2> "$T/gen1.log"
grep -q "2 spp (instance edges, texture edges and thin rims x8), denoiser on, .* 1 thread;" "$T/gen1.log" || fail "generate's first line: $(head -1 "$T/gen1.log")"
"$BINSYNTH" generate "$T/gen.yaml" --out "$T/gen2" --threads 2 2> "$T/gen2.log"
grep -q " 2 threads;" "$T/gen2.log" || fail "--threads 2 after the subcommand: $(head -1 "$T/gen2.log")"
echo "options cli: ok"
