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
echo "options cli: ok"
