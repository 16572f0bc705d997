# Same scene: same bytes on 1 and 2 threads and from run to run.
source "$(dirname "$0")/common.sh"
scene="$SRC/scenes/quickstart.yaml"
"$BINSYNTH" --threads 1 render "$scene" --out "$T/t1" --spp 4 2>/dev/null
"$BINSYNTH" --threads 2 render "$scene" --out "$T/t2" --spp 4 2>/dev/null
"$BINSYNTH" --threads 2 render "$scene" --out "$T/t2b" --spp 4 2>/dev/null
n=0
for f in $(cd "$T/t1" && find . -type f | sort); do
  cmp -s "$T/t1/$f" "$T/t2/$f" || fail "$f differs between 1 and 2 threads"
  cmp -s "$T/t2/$f" "$T/t2b/$f" || fail "$f differs between two runs"
  n=$((n + 1))
done
[ "$n" -ge 10 ] || fail "expected at least 10 output files, got $n"
echo "determinism: $n files identical"
