#!/bin/bash
# tests/regress/regress.sh - every program's output for the README's commands,
# pinned byte for byte (docs/DEVELOPING.md, "Recorded outputs").
#
#   tests/regress/regress.sh               run every case, compare with tests/regress/expected/
#   tests/regress/regress.sh --record      run every case and (re)write tests/regress/expected/
#   tests/regress/regress.sh [--record] NAME...   only the cases whose name matches a NAME (grep -E)
#
# A case (tests/regress/cases.sh) is a command line of a program; its record is
# the program's stdout (the key=value lines and the human tables beside them),
# its exit status and a sha256 of every file it writes.  Before the comparison
# the case's output directory is replaced by OUT and the few lines that measure
# this machine (wall time, rates, latency, memory) are removed, nothing else.
# stderr (progress) is not recorded.  One PASS/FAIL line per case; a FAIL shows
# the start of the diff.  Re-record deliberately, in a commit of its own, when a
# behaviour change is intended, and say in the message what changed and why.
set -u
B=${MS_BUILD:-build}
EXP=tests/regress/expected
record=0
pats=()
for a in "$@"; do
  case $a in
    --record) record=1 ;;
    -h|--help) sed -n '2,/^set -u/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) pats+=("$a") ;;
  esac
done
T=$(mktemp -d) || exit 2
trap 'rm -rf "$T"' EXIT
nfail=0
ncase=0

# Lines that measure the machine, not the program (any case).
VOLATILE='^(wall_s|est_wall_s|evals_per_s|plant_wall_s|plant_steps_per_s|rss_kb|rss_peak_kb|rt_mlockall|rt_sched_fifo|latency_[a-z0-9_]*)='

selected() { # name: true when no pattern was given or one matches
  [ ${#pats[@]} -eq 0 ] && return 0
  local p
  for p in "${pats[@]}"; do echo "$1" | grep -Eq -- "$p" && return 0; done
  return 1
}

# finish NAME RECORD-FILE: compare with (or write) the expected record.
finish() {
  local name=$1 got=$2 want=$EXP/$1.txt
  ncase=$((ncase + 1))
  if [ $record -eq 1 ]; then
    cp "$got" "$want" && echo "recorded $want"
    return
  fi
  if [ ! -f "$want" ]; then
    echo "FAIL regress_$name: no record $want (tests/regress/regress.sh --record $name)"
    nfail=$((nfail + 1))
  elif cmp -s "$got" "$want"; then
    echo "PASS regress_$name"
  else
    echo "FAIL regress_$name: output differs from $want (- recorded, + now):"
    diff -u "$want" "$got" | sed -n '3,30p'
    nfail=$((nfail + 1))
  fi
}

# run NAME 'DROP-ERE' FILES -- COMMAND...: one case.  In COMMAND and FILES,
# @D is the case's output directory.  DROP-ERE ('-' for none) removes more
# lines of stdout; FILES ('-' for none) is a space-separated list of files the
# command writes, recorded as "sha256 NAME" lines.
run() {
  local name=$1 drop=$2 files=$3
  shift 4
  selected "$name" || return 0
  local d=$T/$name
  mkdir -p "$d"
  local args=() a
  for a in "$@"; do args+=("${a//@D/$d}"); done
  "${args[@]}" > "$d/.stdout" 2> "$d/.stderr"
  local rc=$?
  {
    echo "# $*"
    grep -Ev "$VOLATILE" "$d/.stdout" | { if [ "$drop" = - ]; then cat; else grep -Ev -- "$drop"; fi; } |
      sed "s|$d|OUT|g"
    echo "# exit=$rc"
    if [ "$files" != - ]; then
      for a in $files; do
        a=${a//@D/$d}
        if [ -f "$a" ]; then echo "# sha256 $(sha256sum < "$a" | cut -c1-64) ${a#"$d"/}"
        else echo "# missing ${a#"$d"/}"; fi
      done
    fi
  } > "$T/$name.rec"
  finish "$name" "$T/$name.rec"
}

for p in steersim steeropt steerd steerplant ms_dbcgen; do
  if [ ! -x "$B/$p" ]; then echo "FAIL regress_built: $B/$p is not built (make programs)"; exit 1; fi
done
. tests/regress/cases.sh

if [ $record -eq 1 ]; then
  echo "recorded $ncase cases into $EXP"
else
  echo "regress: $ncase cases, $nfail differ"
fi
[ $nfail -eq 0 ]
