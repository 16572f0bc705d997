# `binsynth diff`: statistics, tolerances, heat map, size mismatch.
source "$(dirname "$0")/common.sh"
g="$SRC/tests/golden"
"$BINSYNTH" diff "$g/golden_boxes_rgb.png" "$g/golden_boxes_rgb.png" --max-abs 0 --heatmap "$T/heat.png" > "$T/same.txt"
grep -q "psnr_db inf" "$T/same.txt" || fail "identical images should have infinite PSNR: $(cat "$T/same.txt")"
grep -q "^PASS" "$T/same.txt" || fail "no PASS line"
[ -s "$T/heat.png" ] || fail "no heat map"
set +e
"$BINSYNTH" diff "$g/golden_boxes_rgb.png" "$g/golden_bin_rgb.png" --min-psnr 30 > "$T/other.txt"; rc=$?
"$BINSYNTH" diff "$g/golden_boxes_rgb.png" "$SRC/tests/golden/golden_boxes_depth.png" > /dev/null 2> "$T/size.txt"; rc2=$?
set -e
[ "$rc" -eq 1 ] || fail "different images passed --min-psnr 30 (exit $rc)"
grep -q "^FAIL PSNR" "$T/other.txt" || fail "no FAIL line: $(cat "$T/other.txt")"
[ "$rc2" -ne 0 ] || fail "channel mismatch not reported"
echo "diff: ok"
