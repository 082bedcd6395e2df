#!/bin/sh
# Runs every test binary and script and prints one summary line.
#
# Output protocol of every test (binary or script): one line per check,
#   PASS <name>
#   FAIL <name>: <why>
#   SKIPPED <name>: <why>
# anything else is passed through as commentary.  A test program that exits
# non-zero without printing a FAIL line (a crash, a sanitizer report) counts as
# one failure, so nothing can fail silently.
#
# Inputs (from the Makefile): MS_TESTS, MS_TESTS_M32 (paths under build/),
# MS_TEST_SCRIPTS (shell scripts run from the repository root).

pass=0; fail=0; skip=0
log=$(mktemp) || exit 2
trap 'rm -f "$log"' EXIT

run_one() { # label, command...
  label=$1; shift
  "$@" > "$log" 2>&1
  rc=$?
  p=$(grep -c '^PASS ' "$log"); f=$(grep -c '^FAIL ' "$log"); s=$(grep -c '^SKIPPED ' "$log")
  sed "s|^|[$label] |" "$log"
  if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
    echo "FAIL [$label] $*: exited with status $rc and printed no FAIL line"
    f=1
  fi
  if [ "$p" -eq 0 ] && [ "$f" -eq 0 ] && [ "$s" -eq 0 ]; then
    echo "FAIL [$label] $*: ran no check"
    f=1
  fi
  pass=$((pass + p)); fail=$((fail + f)); skip=$((skip + s))
}

for t in $MS_TESTS; do run_one plain "$t"; done
for t in $MS_TESTS; do
  a=$(echo "$t" | sed 's|^build/|build/asan/|')
  run_one asan env ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 "$a"
done
if tests/have_m32.sh; then
  for t in $MS_TESTS_M32; do
    m=$(echo "$t" | sed 's|^build/|build/m32/|')
    run_one m32 "$m"
  done
else
  for t in $MS_TESTS_M32; do
    echo "SKIPPED [m32] $t: no 32-bit toolchain (install gcc-multilib)"; skip=$((skip + 1))
  done
fi
for s in $MS_TEST_SCRIPTS; do run_one script bash "$s"; done

echo "$pass passed, $fail failed, $skip skipped"
[ "$fail" -eq 0 ]
