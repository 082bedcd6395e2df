#!/bin/bash
# steeropt axles end to end on short runs: the report's keys and a valid layout, the reference
# layout's turn equal to steersim's, the CSV and the SVG (well-formed, three sensitivity panels
# and the layout drawing), the same result on 1 and 2 threads, --resume raising --max-gen equal
# to the longer run, the angles held, the bounds from the vehicle file's [layout], the lane-change
# constraint, bad options with clear errors.
# Output protocol: PASS/FAIL/SKIPPED lines (tests/run_tests.sh).
SO=build/steeropt
T=$(mktemp -d /tmp/ms_axles.XXXXXX) || exit 2
trap 'rm -rf "$T"' EXIT

pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }
key() { grep "^$2=" "$1" | head -1 | cut -d= -f2-; }
# everything but timing and paths
results() { grep -vE '^(threads|wall_s|evals_per_s|csv|fitness_svg|axles_csv|axles_svg)=|^plots:' "$1"; }

if [ ! -x "$SO" ]; then
  echo "FAIL axles_built: $SO missing (make programs)"; exit 1
fi

SHORT=(--pop 6 --max-gen 2 --seed 3 --dlc-budget 200 --sens-points 3 --quiet)

# 1. a short run on 1 and 2 threads: identical results and files
$SO axles "${SHORT[@]}" --threads 1 --out "$T/a1" > "$T/a1.txt" 2> "$T/a1.err"; r1=$?
$SO axles "${SHORT[@]}" --threads 2 --out "$T/a2" > "$T/a2.txt" 2> "$T/a2.err"; r2=$?
if [ $r1 -ne 0 ] || [ $r2 -ne 0 ]; then
  fail axles_threads_identical "exit $r1/$r2: $(head -3 "$T/a1.err" "$T/a2.err")"
elif cmp -s "$T/a1/axles.csv" "$T/a2/axles.csv" && cmp -s "$T/a1/checkpoint.txt" "$T/a2/checkpoint.txt" \
     && cmp -s "$T/a1/axles.svg" "$T/a2/axles.svg" && diff <(results "$T/a1.txt") <(results "$T/a2.txt") > /dev/null; then
  pass axles_threads_identical
else
  fail axles_threads_identical "1-thread and 2-thread runs differ"
fi

# 2. the report's keys, and the optimised layout inside its bounds, ordered and spaced
missing=
for k in problem best_L1 best_x1_m best_x4_m bound_front_m bound_rear_m min_spacing_m x1_bounds_m ref_inside_bounds \
         opt_x1_m opt_x4_m opt_radius_mm opt_max_slip_deg opt_J opt_dlc_passed opt_min_clearance_mm opt_lift_off \
         ref_radius_mm ref_max_slip_deg ref_J ref_dlc_passed ref_min_clearance_mm change_radius_mm change_J \
         change_min_clearance_mm x1_p1 x4_p3 x1_range_m x2_dradius_dx_mm_per_m x3_dslip_dx_deg_per_m \
         x4_dclearance_dx_mm_per_m x1_dJ_dx_per_m axles_csv axles_svg; do
  [ -n "$(key "$T/a1.txt" $k)" ] || missing="$missing $k"
done
lay=$(awk -F= -v f="$(key "$T/a1.txt" bound_front_m)" -v r="$(key "$T/a1.txt" bound_rear_m)" \
      -v s="$(key "$T/a1.txt" min_spacing_m)" '
  /^opt_x[1-4]_m=/ { n++; x[n] = $2 }
  END { ok = (n == 4 && x[1] <= f + 1e-9 && x[4] >= r - 1e-9 && x[1] > 0 && x[4] < 0)
        for (i = 2; i <= 4; i++) if (x[i-1] - x[i] < s - 1e-9) ok = 0
        print ok }' "$T/a1.txt")
if [ -z "$missing" ] && [ "$lay" = 1 ] && [ "$(key "$T/a1.txt" problem)" = axles ] \
   && [ "$(key "$T/a1.txt" ref_inside_bounds)" = 1 ] && [ "$(key "$T/a1.txt" min_spacing_m)" = 1.460 ]; then
  pass axles_report_keys_and_layout
else
  fail axles_report_keys_and_layout "missing:${missing:- none}; layout valid: $lay"
fi

# 3. the reference layout with the original angles is steersim's turn of the built-in vehicle
build/steersim turn --angles -27,-13.7,13.7,27,-23,-8.39,8.39,23 > "$T/ss.txt" 2>&1
a=$(key "$T/ss.txt" radius_mm); b=$(key "$T/a1.txt" ref_radius_mm)
c=$(key "$T/ss.txt" max_slip_deg); d=$(key "$T/a1.txt" ref_max_slip_deg)
if [ -n "$a" ] && [ "$a" = "$b" ] && [ -n "$c" ] && [ "$c" = "$d" ]; then
  pass axles_reference_is_steersim_turn
else
  fail axles_reference_is_steersim_turn "steersim radius $a slip $c, axles ref $b / $d"
fi

# 4. the CSV (one row per point) and the SVG (well-formed, three panels and the layout drawing)
rows=$(($(wc -l < "$T/a1/axles.csv") - 1))
if [ "$rows" = 12 ] && head -1 "$T/a1/axles.csv" | grep -q '^axle,dx_m,x_m,radius_mm,max_slip_deg,J,'; then
  pass axles_csv_rows
else
  fail axles_csv_rows "rows $rows (want 4 axles x 3 points)"
fi
svg="$T/a1/axles.svg"
if ! command -v xmllint > /dev/null; then
  echo "SKIPPED axles_svg_well_formed: xmllint not installed"
elif xmllint --noout "$svg" 2> "$T/xml.err" && grep -q 'turning radius' "$svg" && grep -q 'maximum tire slip' "$svg" \
     && grep -q 'lane-change clearance' "$svg" && grep -q 'layout (top view' "$svg" \
     && [ "$(grep -c '>axle [1-4]<' "$svg")" -ge 12 ]; then
  pass axles_svg_well_formed
else
  fail axles_svg_well_formed "$(head -2 "$T/xml.err") or a panel / legend missing"
fi

# 5. --resume raising --max-gen ends equal to the longer run
$SO axles --pop 6 --max-gen 1 --seed 5 --dlc-budget 0 --sens-points 2 --quiet --threads 2 --out "$T/r" > /dev/null 2>&1
$SO axles --resume "$T/r" --max-gen 2 --quiet --threads 2 > "$T/r.txt" 2> "$T/r.err"; rr=$?
$SO axles --pop 6 --max-gen 2 --seed 5 --dlc-budget 0 --sens-points 2 --quiet --threads 2 --out "$T/f" > "$T/f.txt" 2>&1
if [ $rr = 0 ] && cmp -s "$T/r/axles.csv" "$T/f/axles.csv" && cmp -s "$T/r/checkpoint.txt" "$T/f/checkpoint.txt" \
   && diff <(results "$T/r.txt") <(results "$T/f.txt") > /dev/null; then
  pass axles_resume_equals_longer_run
else
  fail axles_resume_equals_longer_run "exit $rr: $(head -2 "$T/r.err")"
fi

# 6. the angles held: 4 genes, the held set reported for both layouts
$SO axles --config original --pop 6 --max-gen 1 --dlc-budget 0 --sens-points 2 --quiet --threads 2 \
  --out "$T/h" > "$T/h.txt" 2> "$T/h.err"; rh=$?
if [ $rh = 0 ] && [ -z "$(key "$T/h.txt" best_L1)" ] && [ -n "$(key "$T/h.txt" best_x1_m)" ] \
   && [ "$(key "$T/h.txt" angles)" = -27000,-13700,13700,27000,-23000,-8390,8390,23000 ] \
   && [ "$(key "$T/h.txt" angles_deg)" = "$(key "$T/h.txt" ref_angles_deg)" ]; then
  pass axles_angles_held
else
  fail axles_angles_held "exit $rh: $(head -2 "$T/h.err")"
fi

# 7. the bounds from the vehicle file's [layout] section, an option over it, the defaults without
mkdir -p "$T/veh" && cp data/ref8x8.tir "$T/veh/" && { cat data/ref8x8.veh; printf '\n[layout]\nwheel_gap_m = 0.3\noverhang_front_m = 0.7\n'; } > "$T/veh/v.veh"
NOGA=(--pop 4 --max-gen 1 --dlc-budget 0 --sens-points 2 --quiet --threads 2)
$SO axles "${NOGA[@]}" --vehicle "$T/veh/v.veh" --out "$T/l1" > "$T/l1.txt" 2> "$T/l1.err"; l1=$?
$SO axles "${NOGA[@]}" --vehicle "$T/veh/v.veh" --wheel-gap 0.25 --out "$T/l2" > "$T/l2.txt" 2> "$T/l2.err"; l2=$?
if [ $l1 = 0 ] && [ $l2 = 0 ] && [ "$(key "$T/l1.txt" min_spacing_m)" = 1.560 ] && [ "$(key "$T/l1.txt" bound_front_m)" = 2.670 ] \
   && [ "$(key "$T/l1.txt" bound_rear_m)" = -2.870 ] \
   && [ "$(key "$T/l1.txt" bounds_from)" = "overhang_front_m vehicle file, overhang_rear_m default, wheel_gap_m vehicle file" ] \
   && [ "$(key "$T/l2.txt" min_spacing_m)" = 1.510 ] && [ "$(key "$T/l2.txt" bound_front_m)" = 2.670 ] \
   && [ "$(key "$T/l2.txt" bounds_from)" = "overhang_front_m vehicle file, overhang_rear_m default, wheel_gap_m option" ] \
   && [ "$(key "$T/a1.txt" bounds_from)" = "overhang_front_m default, overhang_rear_m default, wheel_gap_m default" ]; then
  pass axles_bounds_from_vehicle_file
else
  fail axles_bounds_from_vehicle_file "exit $l1/$l2: $(head -2 "$T/l1.err" "$T/l2.err"); $(key "$T/l1.txt" bounds_from)"
fi
{ cat data/ref8x8.veh; printf '\n[layout]\nwheel_gap_m = 12\n'; } > "$T/veh/bad.veh"

# 8. --dlc-constraint: the reference layout's tuned function held as a constraint; the optimum passes with it
$SO axles --dlc-constraint --pop 4 --max-gen 1 --seed 3 --dlc-budget 1000 --sens-points 2 --quiet --threads 2 \
  --out "$T/c" > "$T/c.txt" 2> "$T/c.err"; rc=$?
if [ $rc = 0 ] && [ "$(key "$T/c.txt" dlc_constraint)" = 1 ] && [ "$(key "$T/c.txt" best_violation)" = 0 ] \
   && [ "$(key "$T/c.txt" ref_dlc_passed)" = 1 ] && [ "$(key "$T/c.txt" opt_constraint_dlc_passed)" = 1 ] \
   && [ "$(key "$T/c.txt" constraint_dlc_params)" = "$(key "$T/c.txt" ref_dlc_params)" ] \
   && [ "$(awk -F'[_=]' '/^x1_p[0-9]+=dx_m 0.0000 /{p=$2} /^x1_p[0-9]+_constraint=/{c[$2]=$0} END{print (p != "" && c[p] ~ /=dlc_passed 1 /)}' "$T/c.txt")" = 1 ]; then
  pass axles_dlc_constraint
else
  fail axles_dlc_constraint "exit $rc: $(head -2 "$T/c.err")"
fi

# 9. bad options: clear errors, exit 2, nothing run
bad() { # name needle args...
  local name=$1 needle=$2; shift 2
  $SO axles "$@" --quiet --out "$T/bad_$name" > "$T/bad.txt" 2> "$T/bad.err"; local r=$?
  if [ $r = 2 ] && grep -q -- "$needle" "$T/bad.err" && [ ! -e "$T/bad_$name/generations.csv" ]; then
    pass "axles_bad_$name"
  else
    fail "axles_bad_$name" "exit $r (want 2), stderr: $(head -2 "$T/bad.err")"
  fi
}
bad spacing_too_large 'wheel_gap_m = 2, overhang_front_m = 0.5, overhang_rear_m = 0.5: the 4 axles need' --wheel-gap 2
bad overhang_too_long 'overhang_front_m 3' --overhang-front 3
bad three_axles '3 axles (allowed: 4' --vehicle data/example6x6.veh
bad dlc_budget 'allowed: 0 = no lane change, or 200' --dlc-budget 100
bad angles_and_config 'cannot both be given' --angles -27,-13.7,13.7,27,-23,-8.39,8.39,23 --config original
bad sens_points "--sens-points" --sens-points 1
bad constraint_without_search 'dlc-constraint needs a lane-change search' --dlc-constraint --dlc-budget 0
bad layout_key 'layout.wheel_gap_m = 12 is out of range (allowed: 0 .. 10)' --vehicle "$T/veh/bad.veh"
