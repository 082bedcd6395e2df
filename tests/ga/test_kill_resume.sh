#!/bin/bash
# A run killed at any instant is either finished by --resume or --resume says
# exactly what is there (issue 13, docs/optimiser.md "Checkpoint and resume").
#
# tests/ga/kill_shim.c (LD_PRELOAD) kills steeropt with SIGKILL just before and
# just after each of the calls that change its files (create, fopen for
# writing, fflush, fsync, rename, unlink, mkdir): every state a kill can leave.
# The run is a short real turn (4 individuals, 2 generations) with its final
# files; the last kill point is after the final rename, i.e. after the last
# line is printed.  After each kill:
#   - no checkpoint yet: --resume refuses, names the missing checkpoint and says the
#     run must be started again (a temp file left there goes with the next run);
#   - else --resume ends with exit 0, stdout results and every file byte-identical
#     to an uninterrupted run, or (killed after the end) exit 1 saying the run
#     is complete and listing its files, which are the uninterrupted run's;
#   - no temp file is left behind after the resume.
set -u
B=${MS_BUILD:-build}
SO=$B/steeropt
T=$(mktemp -d) || exit 2
trap 'rm -rf "$T"' EXIT
name=kill_at_every_file_event_then_resume
if ! cc -std=c11 -Wall -Wextra -Werror -O1 -fPIC -shared -o "$T/shim.so" tests/ga/kill_shim.c -ldl 2>"$T/cc.log"; then
  echo "FAIL $name: cannot build the kill shim: $(head -c 300 "$T/cc.log")"; exit 1
fi
RUN="turn --pop 4 --max-gen 2 --early-stop --seed 3 --threads 1 --quiet"
FILES="generations.csv checkpoint.txt fitness.svg best.cfg turn.svg turn.csv"
results() { grep -Ev '^(wall_s|evals_per_s)=' "$1" | sed "s|$2|OUT|g"; }   # FILE DIR
$SO $RUN --out "$T/ref" > "$T/ref.txt" 2> "$T/ref.err" || { echo "FAIL $name: reference run failed: $(head -3 "$T/ref.err")"; exit 1; }
MS_KILL_COUNT="$T/count" LD_PRELOAD="$T/shim.so" $SO $RUN --out "$T/cnt" > /dev/null 2>&1
n=$(cat "$T/count" 2>/dev/null)
if [ -z "$n" ] || [ "$n" -lt 20 ]; then echo "FAIL $name: the shim saw '$n' file events (expected 20 or more)"; exit 1; fi
fails=0 finished=0 complete=0 nockpt=0
for k in $(seq 1 "$n"); do
  for mode in BEFORE AFTER; do
    d="$T/k_${mode}_$k"
    { env MS_KILL_$mode=$k LD_PRELOAD="$T/shim.so" $SO $RUN --out "$d" > "$d.killed" 2>&1; } 2>/dev/null
    krc=$?
    if [ $krc -ne 137 ]; then
      echo "FAIL $name: kill $mode event $k: exit $krc, not killed"; fails=$((fails + 1)); continue
    fi
    $SO turn --resume "$d" --quiet --threads 1 > "$d.out" 2> "$d.err"; rc=$?
    why=""
    if [ ! -f "$d/checkpoint.txt" ]; then
      if [ $rc -ne 0 ] && grep -q 'checkpoint.txt.*start it again' "$d.err"; then
        nockpt=$((nockpt + 1))
      else
        why="no checkpoint, exit $rc: $(head -c 200 "$d.err")"
      fi
    elif [ $rc -eq 0 ]; then
      if ! diff <(results "$T/ref.txt" "$T/ref") <(results "$d.out" "$d") > /dev/null; then
        why="stdout differs: $(diff <(results "$T/ref.txt" "$T/ref") <(results "$d.out" "$d") | head -3 | tr '\n' ' ')"
      fi
      finished=$((finished + 1))
    elif [ $rc -eq 1 ] && grep -q 'the run there is complete' "$d.err" && grep -q 'its files: generations.csv, fitness.svg, checkpoint.txt, best.cfg, turn.svg, turn.csv; nothing' "$d.err"; then
      complete=$((complete + 1))
    else
      why="resume exit $rc: $(head -c 300 "$d.err")"
    fi
    if [ -z "$why" ] && [ -f "$d/checkpoint.txt" ]; then
      for f in $FILES; do
        cmp -s "$T/ref/$f" "$d/$f" || { why="$f differs from the uninterrupted run's"; break; }
      done
    fi
    if [ -z "$why" ] && [ -f "$d/checkpoint.txt" ] && ls "$d" | grep -q '\.tmp\.'; then
      why="temp files left: $(ls "$d" | grep '\.tmp\.' | tr '\n' ' ')"
    fi
    if [ -n "$why" ]; then echo "FAIL $name: kill $mode event $k: $why"; fails=$((fails + 1)); fi
    rm -rf "$d" "$d".*
  done
done
echo "kill_points=$((2 * n))"
echo "kill_resumed_to_the_end=$finished"
echo "kill_found_complete=$complete"
echo "kill_before_first_checkpoint=$nockpt"
if [ $fails -eq 0 ] && [ $finished -gt 0 ] && [ $complete -gt 0 ] && [ $nockpt -gt 0 ]; then
  echo "PASS $name: $((2 * n)) kill points: $finished finished by --resume, $complete found complete, $nockpt before the first checkpoint"
elif [ $fails -eq 0 ]; then
  echo "FAIL $name: not every kind of kill point reached ($finished finished, $complete complete, $nockpt without checkpoint)"
fi
