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
# Same bytes whichever variant of the C library's maths the CPU selects (glibc picks FMA, AVX or
# SSE2 versions of sin, cos, acos, exp by CPU): here the SSE2 ones are forced, as on a CPU
# without AVX, and the denoiser runs too.
{ grep -v '^render:' "$scene"; echo "render: {spp: 3, denoise: true}"; } > "$T/denoised.yaml"
grep -q "denoise: true" "$T/denoised.yaml" || fail "could not switch the denoiser on"
"$BINSYNTH" render "$T/denoised.yaml" --out "$T/d1" 2>/dev/null
GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2_Usable,-FMA_Usable,-AVX2,-FMA,-FMA4,-AVX,-AVX_Usable \
  "$BINSYNTH" render "$T/denoised.yaml" --out "$T/d2" 2>/dev/null
m=0
for f in $(cd "$T/d1" && find . -type f | sort); do
  cmp -s "$T/d1/$f" "$T/d2/$f" || fail "$f differs with the C library's SSE2 maths"
  m=$((m + 1))
done
[ "$m" -ge 10 ] || fail "expected at least 10 denoised output files, got $m"
echo "determinism: $n files identical"
