#!/bin/bash
# steersim dlc / slc / turn --svg from the command line: usage errors, the
# report keys, the CSV, the SVG (well-formed, rendered by librsvg and, when
# installed, by a real browser: headless chromium).  Run from the repo root.
S=build/steersim
T=$(mktemp -d) || exit 2
trap 'rm -rf "$T"' EXIT

pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }
skip() { echo "SKIPPED $1: $2"; }

if [ ! -x "$S" ]; then fail steersim_built "$S missing (make programs)"; exit 1; fi

# --help
if "$S" dlc --help > "$T/h" 2>&1 && grep -q -- '--params a1,b1,c1,d1,a2,b2,c2,d2' "$T/h" \
   && "$S" slc --help | grep -q -- '--params a1,b1,c1,d1$'; then
  pass dlc_help
else fail dlc_help "--help missing or incomplete"; fi

# usage errors: exit 2 and a message naming the field and the range
"$S" dlc --params 1,2,3 > /dev/null 2> "$T/e1"; rc1=$?
"$S" dlc --params 3,3.25,4,3.0,3,5,4,6 > /dev/null 2> "$T/e2"; rc2=$?
"$S" dlc --speed 500 > /dev/null 2> "$T/e3"; rc3=$?
"$S" dlc --lane-basis wide > /dev/null 2> "$T/e4"; rc4=$?
"$S" dlc --dt 0.003 > /dev/null 2> "$T/e5"; rc5=$?
if [ $rc1 -eq 2 ] && [ $rc2 -eq 2 ] && [ $rc3 -eq 2 ] && [ $rc4 -eq 2 ] && [ $rc5 -eq 2 ] \
   && grep -q 'd1 = 3: d1 must be >= b1' "$T/e2" && grep -q "\-\-speed = '500' is not allowed (allowed: 1.8 .. 120" "$T/e3" \
   && grep -q 'allowed: width, track' "$T/e4" && grep -q 'dt.*dividing 0.01' "$T/e5"; then
  pass dlc_usage_errors
else fail dlc_usage_errors "rc $rc1 $rc2 $rc3 $rc4 $rc5: $(cat "$T"/e[1-5] | tr '\n' ' ')"; fi

# a full run with every output
if "$S" dlc --csv "$T/dlc.csv" --svg "$T/dlc.svg" > "$T/out" 2> "$T/err"; then
  missing=""
  for k in cost passed max_steer_pct min_speed_kmh max_throttle_pct max_lat_acc_g max_yaw_rate_dps \
           max_roll_deg min_fz_n min_fz_wheel max_slip_deg lift_off lift_off_wheel lift_off_t_s \
           min_clearance_mm min_clearance_corner course_entry_t_s lane_basis course_B_m; do
    grep -q "^$k=" "$T/out" || missing="$missing $k"
  done
  if [ -z "$missing" ]; then pass dlc_report_keys; else fail dlc_report_keys "missing:$missing"; fi
  # the default (the built-in example on the overall-width course) is a clean pass with a
  # non-negative margin, and it lifts a wheel: the keys say which and when
  if grep -qx 'cost=0.0' "$T/out" && grep -qx 'passed=1' "$T/out" && grep -qx 'lane_basis=width' "$T/out" \
     && grep -qx 'course_B_m=2.9000' "$T/out" && grep -qE '^min_clearance_mm=[0-9]' "$T/out" \
     && grep -qx 'lift_off=1' "$T/out" && grep -qE '^lift_off_wheel=[LR][1-4]$' "$T/out" \
     && grep -qE '^lift_off_t_s=[0-9]+\.[0-9]{3}$' "$T/out"; then
    pass dlc_default_passes
  else fail dlc_default_passes "$(grep -E '^(cost|passed|lane_basis|course_B_m|min_clearance_mm|lift_off|lift_off_wheel|lift_off_t_s)=' "$T/out" | tr '\n' ' ')"; fi
  # the steering core holds the rear axles at 0 at 80 km/h
  if grep -q '^max_rear_steer_deg=0.000000$' "$T/out" && grep -q '^rear_authority_max=0.0000$' "$T/out"; then
    pass dlc_rear_axles_zero
  else fail dlc_rear_axles_zero "$(grep -E 'rear' "$T/out" | tr '\n' ' ')"; fi
  rows=$(($(wc -l < "$T/dlc.csv") - 1))
  if head -1 "$T/dlc.csv" | grep -q '^t_s,' && head -1 "$T/dlc.csv" | grep -q 'slip_L1_deg' \
     && [ "$rows" -eq 2001 ]; then
    pass dlc_csv
  else fail dlc_csv "header $(head -c 80 "$T/dlc.csv"), $rows rows (expected 2001: the first step, then one per 10 ms for 20 s)"; fi
  if ls "$T"/*.tmp > /dev/null 2>&1; then fail dlc_no_temp_files "temp files left: $(ls "$T")"
  else pass dlc_no_temp_files; fi
else
  fail dlc_run "exit $?: $(cat "$T/err")"
fi

if "$S" slc --csv "$T/slc.csv" --svg "$T/slc.svg" > "$T/out2" 2> "$T/err2" \
   && grep -q '^maneuver=single_lane_change$' "$T/out2" && ! grep -q '^cost_exit=' "$T/out2"; then
  pass slc_run
else fail slc_run "$(cat "$T/err2")"; fi

if "$S" turn --duration 30 --window 15 --svg "$T/turn.svg" > "$T/out3" 2> "$T/err3"; then
  pass turn_svg_run
else fail turn_svg_run "$(cat "$T/err3")"; fi

# the plots parse and render
for f in dlc slc turn; do
  [ -f "$T/$f.svg" ] || { fail "svg_${f}_parses" "no $f.svg"; continue; }
  if command -v xmllint > /dev/null; then
    if xmllint --noout "$T/$f.svg" 2> "$T/x"; then pass "svg_${f}_well_formed"
    else fail "svg_${f}_well_formed" "$(head -3 "$T/x")"; fi
  else skip "svg_${f}_well_formed" "xmllint not installed (libxml2-utils)"; fi
  if command -v rsvg-convert > /dev/null; then
    if rsvg-convert -o "$T/$f.png" "$T/$f.svg" 2> "$T/x" && [ "$(stat -c %s "$T/$f.png")" -gt 50000 ]; then
      pass "svg_${f}_renders_librsvg"
    else fail "svg_${f}_renders_librsvg" "$(head -3 "$T/x")"; fi
  else skip "svg_${f}_renders_librsvg" "rsvg-convert not installed (librsvg2-bin)"; fi
done

# a real browser: headless chromium screenshot of the lane-change plot
if command -v chromium > /dev/null; then
  prof=$(mktemp -d)
  timeout 180 nice chromium --headless --no-sandbox --disable-gpu --disable-background-networking \
    --disable-component-update --disable-sync --no-first-run --user-data-dir="$prof" \
    --screenshot="$T/chrome.png" --window-size=1200,1700 "file://$T/dlc.svg" > "$T/c" 2>&1
  rm -rf "$prof"
  # a blank 1200x1700 screenshot compresses to a few kB; the plot is > 100 kB
  if [ -f "$T/chrome.png" ] && [ "$(stat -c %s "$T/chrome.png")" -gt 100000 ]; then
    pass svg_dlc_renders_chromium
  else fail svg_dlc_renders_chromium "no or blank screenshot: $(tail -2 "$T/c")"; fi
else
  skip svg_dlc_renders_chromium "chromium not installed (apt-get install chromium)"
fi

# --params auto: eq. 5.1 estimated from the vehicle and the course (sim/ms_lane_estimate.h): the
# est_* lines, the run uses est_params (the report's params= line), the solve converged, and it is
# the same estimate for the same vehicle file; the single lane change drives the first bracket only.
"$S" dlc --params auto > "$T/auto.txt" 2> "$T/auto.err"; rc=$?
kv() { grep "^$1=" "$2" | head -1 | cut -d= -f2-; }
est=$(kv est_params "$T/auto.txt")
"$S" dlc --params "$est" > "$T/auto2.txt" 2>/dev/null
"$S" dlc --params auto --vehicle data/ref8x8.veh > "$T/auto3.txt" 2>/dev/null
"$S" slc --params auto > "$T/auto_slc.txt" 2>/dev/null; rc_slc=$?
if [ $rc -le 1 ] && [ -n "$est" ] && [ "$(kv est_solved "$T/auto.txt")" = 1 ] \
   && [ "$(kv cost "$T/auto.txt")" = "$(kv cost "$T/auto2.txt")" ] && [ -n "$(kv cost "$T/auto.txt")" ] \
   && [ "$(kv est_params "$T/auto3.txt")" = "$est" ] && [ -n "$(kv est_lat_acc_gain_mps2_per_deg "$T/auto.txt")" ] \
   && [ $rc_slc -le 1 ] && [ -n "$(kv est_params "$T/auto_slc.txt")" ]; then
  pass dlc_params_auto
else
  fail dlc_params_auto "rc $rc/$rc_slc est '$est' cost $(kv cost "$T/auto.txt") vs $(kv cost "$T/auto2.txt"): $(head -2 "$T/auto.err")"
fi
"$S" dlc --params auto --angles 0,0,0,0,0,0,0,0 > /dev/null 2> "$T/auto_bad.err"; rc=$?
if [ $rc -ne 0 ] && grep -q "steersim dlc: " "$T/auto_bad.err"; then pass dlc_params_auto_refused; else
  fail dlc_params_auto_refused "rc $rc: $(cat "$T/auto_bad.err")"; fi

# The example vehicles (data/example6x6.veh, data/example12x12.veh): valid vehicle files that
# turn steadily at 10 km/h and run the lane change; the estimate alone passes it at 40 km/h on
# them as on the reference 8x8 and fails at 80 km/h (docs/maneuvers.md, "Where it works").
A6=-27,-8,20,-23,-6,16
A12=-27,-18,-9,9,18,27,-23,-15,-7.5,7.5,15,23
for case in "example6x6 $A6" "example12x12 $A12" "ref8x8 -29,-16,13.7,27,-26.5,-13.6,8.39,23"; do
  set -- $case
  "$S" turn --vehicle data/$1.veh --angles $2 > "$T/$1.turn" 2>&1; rt=$?
  "$S" dlc --vehicle data/$1.veh --angles $2 --params auto --speed 40 > "$T/$1.40" 2>&1; r40=$?
  "$S" dlc --vehicle data/$1.veh --angles $2 --params auto > "$T/$1.80" 2>&1; r80=$?
  if [ $rt = 0 ] && [ "$(kv steady "$T/$1.turn")" = 1 ] && [ $r40 = 0 ] && [ "$(kv passed "$T/$1.40")" = 1 ] \
     && [ "$(kv est_solved "$T/$1.40")" = 1 ] && [ $r80 = 0 ] && [ "$(kv passed "$T/$1.80")" = 0 ] \
     && [ "$(kv status "$T/$1.80")" = ok ]; then
    pass vehicle_${1}_turns_and_estimate_passes_at_40
  else
    fail vehicle_${1}_turns_and_estimate_passes_at_40 "turn rc $rt steady=$(kv steady "$T/$1.turn"); 40 km/h rc $r40 passed=$(kv passed "$T/$1.40"); 80 km/h rc $r80 passed=$(kv passed "$T/$1.80")"
  fi
done
