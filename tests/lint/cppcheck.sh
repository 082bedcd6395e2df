#!/bin/sh
# cppcheck over every C directory, with the Makefile's own command (`make
# cppcheck`), so CI enforces what developers run.  One line: PASS cppcheck,
# FAIL cppcheck: <findings>, or SKIPPED when cppcheck is not installed.
if ! command -v cppcheck > /dev/null 2>&1; then
  echo "SKIPPED cppcheck: cppcheck not installed (apt-get install cppcheck)"
  exit 0
fi
out=$(make --no-print-directory -s cppcheck 2>&1)
rc=$?
# cppcheck --quiet prints only findings; "file:line:col: severity: text [id]" heads each.
findings=$(printf '%s\n' "$out" | grep -E '^[^ ]+:[0-9]+:[0-9]+: [a-z]+: ')
if [ "$rc" -eq 0 ] && [ -z "$findings" ]; then
  echo "PASS cppcheck"
else
  [ -n "$findings" ] || findings=$(printf '%s\n' "$out" | tail -5)
  n=$(printf '%s\n' "$findings" | grep -c .)
  echo "FAIL cppcheck: $n finding(s), rc=$rc: $(printf '%s\n' "$findings" | head -10 | tr '\n' ';')"
fi
