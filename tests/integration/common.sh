# Sourced by the CLI tests. CTest sets BINSYNTH (the binary), SRC (source tree), WORK (scratch).
set -euo pipefail
: "${BINSYNTH:?}" "${SRC:?}" "${WORK:?}"
# Debian's interpreter (numpy, pypng), not whatever python3 comes first on PATH.
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
T="$WORK/$(basename "$0" .sh)"
rm -rf "$T"
mkdir -p "$T"
fail() { echo "FAIL: $*" >&2; exit 1; }
# expect_error EXPECTED_CODE "message fragment" -- command...
expect_error() {
  local code=$1 frag=$2
  shift 3
  set +e
  "$@" >"$T/stdout" 2>"$T/stderr"
  local rc=$?
  set -e
  [ "$rc" -eq "$code" ] || fail "expected exit $code, got $rc from: $* ($(cat "$T/stderr"))"
  grep -qF -- "$frag" "$T/stderr" || fail "stderr of '$*' lacks '$frag': $(cat "$T/stderr")"
  [ "$(grep -c 'error' "$T/stderr")" -eq 1 ] || fail "expected one error line: $(cat "$T/stderr")"
}
