#!/bin/bash
# steeropt front / merge end to end, on short runs: the front's properties and files, every point's
# lane-change verdict and its replay in steersim, 1 vs 2 threads bit-identical, three shards merged
# equal to the unsharded run byte for byte (front and sweep), the sweep's results dominated by or on
# the front, resume after SIGKILL and after Ctrl-C, the report page's contents, usage errors.
# The page in a real browser: tests/ga/test_front_html.sh.
# Output protocol: PASS/FAIL/SKIPPED lines (tests/run_tests.sh).  Run from the repo root.
SO=build/steeropt
SS=build/steersim
T=$(mktemp -d /tmp/ms_front.XXXXXX) || exit 2
trap 'rm -rf "$T"' EXIT

pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }
key() { grep "^$2=" "$1" | head -1 | cut -d= -f2-; }
# the printed report without the lines that measure the machine, with the output directory as D
norm() { grep -vE '^(threads|wall_s)=' "$1" | sed "s#$2#D#g"; }
# every file of a study directory (relative names, sorted) and its sha256
tree() { (cd "$1" && find . -type f ! -name '*.tmp.*' ! -name .multisteer.lock | sort | xargs sha256sum); }

for p in "$SO" "$SS"; do
  [ -x "$p" ] || { echo "FAIL front_built: $p missing (make programs)"; exit 1; }
done

F="--pop 12 --max-gen 4 --seed 3 --dlc-budget 200 --quiet"

# 1. a short front: the key=value report, the files, the front's shape
$SO front $F --threads 1 --out "$T/a" --html "$T/a/report.html" > "$T/a.txt" 2> "$T/a.err"; rc=$?
n=$(key "$T/a.txt" front_points)
if [ $rc -ne 0 ] || [ -z "$n" ]; then
  fail front_runs "exit $rc: $(head -3 "$T/a.err")"
  exit 1
fi
ok=1; why=
for k in front_points hypervolume hypervolume_ref_radius_mm hypervolume_ref_slip_deg original_radius_mm \
         front_checked front_passed evaluations; do
  [ -n "$(key "$T/a.txt" $k)" ] || { ok=0; why="$why no $k="; }
done
[ "$(key "$T/a.txt" evaluations)" = $((12 * 5)) ] || { ok=0; why="$why evaluations $(key "$T/a.txt" evaluations)"; }
[ "$(key "$T/a.txt" hypervolume_ref_radius_mm)" = 8000.000 ] && [ "$(key "$T/a.txt" hypervolume_ref_slip_deg)" = 6.0000 ] \
  || { ok=0; why="$why reference point"; }
for f in front.csv front.svg hypervolume.svg checkpoint.txt generations.csv front_checks.txt report.html; do
  [ -s "$T/a/$f" ] || { ok=0; why="$why no $f"; }
done
[ "$(($(wc -l < "$T/a/front.csv") - 1))" = "$n" ] || { ok=0; why="$why front.csv rows"; }
for k in $(seq 1 "$n"); do
  for s in radius_mm max_slip_deg angles_deg passed min_clearance_mm lift_off max_steer_pct max_lat_acc_g max_roll_deg \
           min_fz_n dlc_params; do
    [ -n "$(key "$T/a.txt" front_${k}_$s)" ] || { ok=0; why="$why no front_${k}_$s="; }
  done
  grep -q '^format = multisteer-maxangles 1' "$T/a/front_$k/best.cfg" 2> /dev/null || { ok=0; why="$why front_$k/best.cfg"; }
done
[ "$(key "$T/a.txt" front_checked)" = "$n" ] || { ok=0; why="$why not every point checked"; }
[ $ok = 1 ] && pass "front_report_and_files ($n points)" || fail front_report_and_files "$why"

# the front: radius ascending, slip descending, no point dominated by another (front.csv)
if awk -F, 'NR > 1 { r[NR] = $2; s[NR] = $3; n = NR }
            END { for (i = 2; i <= n; i++) for (j = 2; j <= n; j++)
                    if (i != j && r[i] <= r[j] && s[i] <= s[j]) exit 1;
                  for (i = 3; i <= n; i++) if (!(r[i] > r[i-1] && s[i] < s[i-1])) exit 1 }' "$T/a/front.csv"; then
  pass front_non_dominated_staircase
else
  fail front_non_dominated_staircase "front.csv holds a dominated point or is not sorted"
fi

# every point's configuration replays in steersim turn (its radius and slip), and its lane-change
# function in steersim dlc (the same cost and verdict)
ok=1; why=
for k in $(seq 1 "$n"); do
  $SS turn --config "$T/a/front_$k/best.cfg" > "$T/t$k.txt" 2>&1
  [ "$(key "$T/t$k.txt" radius_mm)" = "$(key "$T/a.txt" front_${k}_radius_mm)" ] \
    && [ "$(key "$T/t$k.txt" max_slip_deg)" = "$(key "$T/a.txt" front_${k}_max_slip_deg)" ] \
    || { ok=0; why="$why point $k turn: $(key "$T/t$k.txt" radius_mm) vs $(key "$T/a.txt" front_${k}_radius_mm)"; }
  $SS dlc --config "$T/a/front_$k/best.cfg" --params "$(key "$T/a.txt" front_${k}_dlc_params)" > "$T/d$k.txt" 2>&1
  c=$(key "$T/d$k.txt" cost); w=$(key "$T/a.txt" front_${k}_cost_mm)
  awk -v c="$c" -v w="$w" 'BEGIN{exit !(c != "" && c - w < 0.1 && w - c < 0.1)}' \
    && [ "$(key "$T/d$k.txt" passed)" = "$(key "$T/a.txt" front_${k}_passed)" ] \
    && [ "$(key "$T/d$k.txt" min_clearance_mm)" = "$(key "$T/a.txt" front_${k}_min_clearance_mm)" ] \
    || { ok=0; why="$why point $k dlc: cost '$c' vs '$w'"; }
done
[ $ok = 1 ] && pass front_points_replay_in_steersim || fail front_points_replay_in_steersim "$why"

# the lane-change budget holds for every point
if awk -F, 'NR > 1 && ($27 < 1 || $27 > 200) { exit 1 }' "$T/a/front.csv" \
   && [ "$(grep -c '^check ' "$T/a/front_checks.txt")" = "$n" ]; then
  pass front_dlc_budget_per_point
else
  fail front_dlc_budget_per_point "a point used more than --dlc-budget 200 lane changes, or a check is missing"
fi

# 2. same seed, 2 threads: every file and the report identical
$SO front $F --threads 2 --out "$T/b" --html "$T/b/report.html" > "$T/b.txt" 2> "$T/b.err"; rc=$?
if [ $rc -eq 0 ] && diff <(tree "$T/a") <(tree "$T/b") > /dev/null \
   && diff <(norm "$T/a.txt" "$T/a") <(norm "$T/b.txt" "$T/b") > /dev/null; then
  pass front_threads_bit_identical
else
  fail front_threads_bit_identical "exit $rc: $(diff <(tree "$T/a") <(tree "$T/b") | head -3 | tr '\n' ' ')"
fi

# 3. three shards, merged: every file and the report equal the unsharded run's
ok=1; why=
for i in 1 2 3; do
  $SO front $F --threads 1 --shard $i/3 --out "$T/s$i" > "$T/s$i.txt" 2> "$T/s$i.err" \
    || { ok=0; why="$why shard $i exit $?: $(head -2 "$T/s$i.err")"; }
  [ "$(key "$T/s$i.txt" shard)" = $i/3 ] || { ok=0; why="$why shard $i report"; }
done
$SO merge "$T/s2" "$T/s3" "$T/s1" --out "$T/m" --html "$T/m/report.html" --quiet > "$T/m.txt" 2> "$T/m.err" \
  || { ok=0; why="$why merge exit: $(head -2 "$T/m.err")"; }
if [ $ok = 1 ] && diff <(tree "$T/a") <(tree "$T/m") > /dev/null \
   && diff <(norm "$T/a.txt" "$T/a") <(norm "$T/m.txt" "$T/m") > /dev/null; then
  pass "front_three_shards_merged_byte_identical ($(tree "$T/m" | wc -l) files)"
else
  fail front_three_shards_merged_byte_identical "$why $(diff <(tree "$T/a") <(tree "$T/m") | head -4 | tr '\n' ' ') \
$(diff <(norm "$T/a.txt" "$T/a") <(norm "$T/m.txt" "$T/m") | head -4 | tr '\n' ' ')"
fi
# a merge refuses a missing, repeated or foreign shard
$SO merge "$T/s1" "$T/s2" --out "$T/x1" > /dev/null 2> "$T/e1"; r1=$?
$SO merge "$T/s1" "$T/s1" "$T/s2" --out "$T/x2" > /dev/null 2> "$T/e2"; r2=$?
$SO front --pop 12 --max-gen 4 --seed 4 --dlc-budget 200 --quiet --shard 3/3 --out "$T/o3" > /dev/null 2>&1
$SO merge "$T/s1" "$T/s2" "$T/o3" --out "$T/x3" > /dev/null 2> "$T/e3"; r3=$?
if [ $r1 -ne 0 ] && [ $r2 -ne 0 ] && [ $r3 -ne 0 ] && grep -q 'shards 1..2 of 2' "$T/e1" && grep -q 'each once' "$T/e2" \
   && grep -q 'differs' "$T/e3" && [ ! -e "$T/x1/front.csv" ] && [ ! -e "$T/x3/front.csv" ]; then
  pass merge_refuses_incomplete_or_foreign_shards
else
  fail merge_refuses_incomplete_or_foreign_shards "exit $r1/$r2/$r3: $(cat "$T/e1" "$T/e2" "$T/e3" | head -3 | tr '\n' ' ')"
fi

# 4. the sweep in three shards, merged: equal to the unsharded sweep byte for byte
SW="--b1 0.3,0.5,0.7,0.9 --pop 8 --max-gen 4 --seed 2 --quiet"
$SO sweep $SW --out "$T/w" > "$T/w.txt" 2> "$T/w.err"; rc=$?
for i in 1 2 3; do $SO sweep $SW --shard $i/3 --out "$T/w$i" > "$T/w$i.txt" 2>&1; done
$SO merge "$T/w3" "$T/w1" "$T/w2" --out "$T/wm" > "$T/wm.txt" 2> "$T/wm.err"; rm=$?
if [ $rc -eq 0 ] && [ $rm -eq 0 ] && diff <(tree "$T/w") <(tree "$T/wm") > /dev/null \
   && diff <(norm "$T/w.txt" "$T/w") <(norm "$T/wm.txt" "$T/wm") > /dev/null; then
  pass sweep_three_shards_merged_byte_identical
else
  fail sweep_three_shards_merged_byte_identical "exit $rc/$rm: $(head -2 "$T/wm.err") $(diff <(norm "$T/w.txt" "$T/w") <(norm "$T/wm.txt" "$T/wm") | head -4 | tr '\n' ' ')"
fi

# 5. every sweep result is dominated by the front or lies on it (short runs: the sweep's four GAs of
# 8 x 5 generations, 148 turns in all, against a front of 24 x 13 generations, 336 turns)
$SO front --pop 24 --max-gen 13 --seed 2 --dlc-budget 0 --sweep "$T/w/sweep.csv" --quiet --out "$T/fw" > "$T/fw.txt" 2> "$T/fw.err"
rc=$?
if [ $rc -eq 0 ] && [ "$(key "$T/fw.txt" sweep_points)" = 4 ] && [ "$(key "$T/fw.txt" sweep_beyond_front)" = 0 ] \
   && [ "$(key "$T/fw.txt" sweep_1_radius_mm)" = "$(sed -n 2p "$T/w/sweep.csv" | cut -d, -f2)" ]; then
  pass "sweep_results_dominated_by_or_on_the_front (dominated $(key "$T/fw.txt" sweep_dominated), on it $(key "$T/fw.txt" sweep_on_front))"
else
  fail sweep_results_dominated_by_or_on_the_front "exit $rc: $(grep -E '^sweep_' "$T/fw.txt" | tr '\n' ' ') $(head -2 "$T/fw.err")"
fi

# 6. resume: SIGKILL during the NSGA-II, then --resume: the same files and report as one run
$SO front --pop 12 --max-gen 40 --seed 5 --dlc-budget 0 --threads 2 --quiet --out "$T/full" > "$T/full.txt" 2>&1
$SO front --pop 12 --max-gen 40 --seed 5 --dlc-budget 0 --threads 2 --quiet --out "$T/kill" > /dev/null 2>&1 &
pid=$!
for _ in $(seq 1 400); do
  g=$(sed -n 's/^generation //p' "$T/kill/checkpoint.txt" 2> /dev/null)
  [ -n "$g" ] && [ "$g" -ge 5 ] && break
  sleep 0.05
done
kill -9 $pid 2> /dev/null; wait $pid 2> /dev/null
g=$(sed -n 's/^generation //p' "$T/kill/checkpoint.txt" 2> /dev/null)
if [ -z "$g" ] || [ "$g" -ge 40 ]; then
  fail front_resume_after_sigkill "the kill did not land part-way (generation '$g')"
else
  $SO front --resume "$T/kill" --threads 1 --quiet > "$T/kill.txt" 2> "$T/kill.err"
  if diff <(tree "$T/full") <(tree "$T/kill") > /dev/null && diff <(norm "$T/full.txt" "$T/full") <(norm "$T/kill.txt" "$T/kill") > /dev/null; then
    pass "front_resume_after_sigkill (killed at generation $g)"
  else
    fail front_resume_after_sigkill "killed at $g: $(head -2 "$T/kill.err") $(diff <(tree "$T/full") <(tree "$T/kill") | head -3 | tr '\n' ' ')"
  fi
fi
# Ctrl-C during the lane-change checks stops after the points under way; the resume checks the rest
$SO front $F --threads 1 --out "$T/int" > "$T/int1.txt" 2> /dev/null &
pid=$!
for _ in $(seq 1 600); do
  [ "$(grep -c '^check ' "$T/int/front_checks.txt" 2> /dev/null)" -ge 2 ] 2> /dev/null && break
  sleep 0.05
done
kill -INT $pid; wait $pid; rc=$?
done_then=$(grep -c '^check ' "$T/int/front_checks.txt" 2> /dev/null)
$SO front --resume "$T/int" --threads 2 --html "$T/int/report.html" --quiet > "$T/int2.txt" 2> "$T/int2.err"; rc2=$?
if [ $rc -eq 130 ] && [ "$(key "$T/int1.txt" termination)" = interrupted ] && [ "$done_then" -lt "$n" ] && [ $rc2 -eq 0 ] \
   && diff <(tree "$T/a") <(tree "$T/int") > /dev/null && diff <(norm "$T/a.txt" "$T/a") <(norm "$T/int2.txt" "$T/int") > /dev/null; then
  pass "front_ctrl_c_in_checks_resumes_identically ($done_then of $n checked before)"
else
  fail front_ctrl_c_in_checks_resumes_identically "exit $rc/$rc2, $done_then checked: $(head -2 "$T/int2.err") $(diff <(tree "$T/a") <(tree "$T/int") | head -3 | tr '\n' ' ')"
fi

# a damaged state file is refused before anything in it is used: a flipped byte in the checkpoint
# or in the checks (checksum), and a version-1 checks file
ok=1; why=
for f in checkpoint.txt front_checks.txt; do
  rm -rf "$T/dmg"; cp -r "$T/a" "$T/dmg"
  # one exponent's sign in the first population/check record flipped, the checksum line kept
  sed -i '/^\(ind 0\|check 1\) /s/p+/p-/' "$T/dmg/$f"
  cmp -s "$T/a/$f" "$T/dmg/$f" && { ok=0; why="$why $f not damaged by the test"; continue; }
  $SO front --resume "$T/dmg" --quiet > /dev/null 2> "$T/dmg.err"; r=$?
  [ $r -ne 0 ] && grep -q 'checksum mismatch' "$T/dmg.err" || { ok=0; why="$why $f: exit $r $(head -1 "$T/dmg.err")"; }
done
rm -rf "$T/dmg"; cp -r "$T/a" "$T/dmg"
sed -i '1s/ 2$/ 1/' "$T/dmg/front_checks.txt"
$SO front --resume "$T/dmg" --quiet > /dev/null 2> "$T/dmg.err"; r=$?
[ $r -ne 0 ] && grep -q 'version 1' "$T/dmg.err" || { ok=0; why="$why version 1: exit $r $(head -1 "$T/dmg.err")"; }
[ $ok = 1 ] && pass front_damaged_state_files_refused || fail front_damaged_state_files_refused "$why"

# killed after the last checkpoint, before the rename that marks the CSV complete: the resume
# finishes the rename and writes the same files
rm -rf "$T/dmg"; cp -r "$T/a" "$T/dmg"; mv "$T/dmg/generations.csv" "$T/dmg/generations.csv.part"
$SO front --resume "$T/dmg" --html "$T/dmg/report.html" --quiet > "$T/dmg.txt" 2> "$T/dmg.err"; r=$?
if [ $r -eq 0 ] && [ ! -e "$T/dmg/generations.csv.part" ] && diff <(tree "$T/a") <(tree "$T/dmg") > /dev/null \
   && diff <(norm "$T/a.txt" "$T/a") <(norm "$T/dmg.txt" "$T/dmg") > /dev/null; then
  pass front_resume_after_kill_before_csv_rename
else
  fail front_resume_after_kill_before_csv_rename "exit $r: $(head -2 "$T/dmg.err") $(diff <(tree "$T/a") <(tree "$T/dmg") | head -3 | tr '\n' ' ')"
fi
# an output that is a symbolic link is refused before the run
mkdir -p "$T/sl"; ln -s "$T/nothere" "$T/sl/generations.csv"
$SO front --pop 8 --max-gen 1 --dlc-budget 0 --quiet --out "$T/sl" > /dev/null 2> "$T/sl.err"; r=$?
if [ $r -ne 0 ] && grep -q 'symbolic link' "$T/sl.err" && [ ! -e "$T/nothere" ] && [ ! -e "$T/sl/checkpoint.txt" ]; then
  pass front_refuses_symlink_output
else
  fail front_refuses_symlink_output "exit $r: $(head -1 "$T/sl.err")"
fi

# 7. the report page: one file, no external resource, every point in the front plot and the table,
# a turn plot per point and a lane-change plot per checked point (the browser test runs its script)
H="$T/a/report.html"
ext=$(grep -oE '(src|href)="[^"#][^"]*"|url\([^#)][^)]*\)|@import|https?://[^"<> ]*' "$H" | grep -v '^http://www.w3.org/2000/svg$' | sort -u | head -3)
pts=$(grep -o '<circle class="pt" data-k="[0-9]*"' "$H" | sort -u | wc -l)
rows=$(grep -o '<tr data-k="[0-9]*"' "$H" | sort -u | wc -l)
tt=$(grep -c '^<template id="turn-[0-9]*">' "$H"); td=$(grep -c '^<template id="dlc-[0-9]*">' "$H")
if [ -z "$ext" ] && [ "$pts" = "$n" ] && [ "$rows" = "$n" ] && [ "$tt" = "$n" ] && [ "$td" = "$n" ] \
   && grep -q '<g class="orig">' "$H" && grep -q 'id="selfcheck"' "$H"; then
  pass front_html_self_contained_every_point
else
  fail front_html_self_contained_every_point "external '$ext', points $pts, rows $rows, templates $tt/$td of $n"
fi
if command -v xmllint > /dev/null; then
  if xmllint --noout "$T/a/front.svg" 2> "$T/xl" && xmllint --noout "$T/a/hypervolume.svg" 2>> "$T/xl"; then
    pass front_svg_well_formed
  else fail front_svg_well_formed "$(head -3 "$T/xl")"; fi
else
  echo "SKIPPED front_svg_well_formed: xmllint not installed (libxml2-utils)"
fi

# 8. usage errors: exit 2, the option and what is allowed named
chk_usage() { # name expected-text args...
  local name=$1 want=$2; shift 2
  $SO "$@" --out "$T/u" > /dev/null 2> "$T/u.err"; local r=$?
  if [ $r -eq 2 ] && grep -q -- "$want" "$T/u.err"; then pass "front_usage_$name"; else fail "front_usage_$name" "exit $r: $(head -2 "$T/u.err")"; fi
}
chk_usage odd_pop 'must be even' front --pop 13
chk_usage selection '--selection does not apply' front --selection roulette
chk_usage small_budget "--dlc-budget = '50'" front --dlc-budget 50
chk_usage shard_range "--shard = '4/3'" front --shard 4/3
chk_usage shard_zero "--shard = '0/3'" front --shard 0/3
chk_usage hv_ref "--hv-ref = '8000'" front --hv-ref 8000
chk_usage sweep_file 'not a steeropt sweep.csv' front --sweep "$T/a/front.csv"
chk_usage resume_settings '--resume takes the settings' front --resume "$T/a" --pop 20
chk_usage resume_max_gen '--max-gen cannot be combined with --resume' front --resume "$T/a" --max-gen 20
chk_usage merge_nothing 'no shard directories' merge
chk_usage sweep_shard "--shard = '2/1'" sweep --shard 2/1
