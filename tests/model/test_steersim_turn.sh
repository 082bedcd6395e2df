#!/bin/sh
# Command-line tests of `build/steersim turn`: output keys, files, errors.
S=build/steersim
T=$(mktemp -d) || exit 2
trap 'rm -rf "$T"' EXIT
pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }

if [ ! -x "$S" ]; then fail steersim_turn_built "$S missing"; exit 1; fi

# Help exits 0 and names the options.
if $S turn --help > "$T/h" 2>&1 && grep -q -- '--angles' "$T/h" && grep -q -- '--csv' "$T/h"; then
  pass steersim_turn_help; else fail steersim_turn_help "no usage text"; fi

# Default run (built-in vehicle, no files): every figure as key=value, steady.
if $S turn > "$T/o" 2> "$T/e"; then
  missing=""
  for k in radius_mm radius_lsq_mm radius_cog_mm max_slip_deg max_slip_wheel lat_acc_cog_g \
           lat_acc_body_g roll_deg yaw_rate_dps min_fz_n steady; do
    grep -q "^$k=" "$T/o" || missing="$missing $k"
  done
  if [ -z "$missing" ] && grep -q '^steady=1$' "$T/o"; then pass steersim_turn_default_keys
  else fail steersim_turn_default_keys "missing:$missing"; fi
else fail steersim_turn_default_keys "exit status $?: $(cat "$T/e")"; fi

# The shipped files give exactly the built-in vehicle's figures.
$S turn --vehicle data/ref8x8.veh > "$T/f" 2>&1
if diff -q "$T/o" "$T/f" > /dev/null; then pass steersim_turn_files_equal_builtin
else fail steersim_turn_files_equal_builtin "$(diff "$T/o" "$T/f" | head -4 | tr '\n' ' ')"; fi

# Explicit original angles equal the default; other angles change the radius.
$S turn --angles -27,-13.7,13.7,27,-23,-8.39,8.39,23 > "$T/a" 2>&1
$S turn --angles -28,-13.7,13.7,27,-23,-8.39,8.39,23 > "$T/b" 2>&1
ra=$(grep '^radius_mm=' "$T/a"); rb=$(grep '^radius_mm=' "$T/b"); r0=$(grep '^radius_mm=' "$T/o")
if [ "$ra" = "$r0" ] && [ -n "$rb" ] && [ "$rb" != "$ra" ]; then pass steersim_turn_angles
else fail steersim_turn_angles "default $r0, explicit $ra, changed $rb"; fi

# Bicycle model runs and has no roll.
if $S turn --model bicycle > "$T/bi" 2>&1 && grep -q '^roll_deg=0.0000$' "$T/bi" && grep -q '^model=bicycle$' "$T/bi"; then
  pass steersim_turn_bicycle; else fail steersim_turn_bicycle "$(head -3 "$T/bi" | tr '\n' ' ')"; fi

# CSV: written via temp + rename, header with units, one row per 0.05 s.
if $S turn --csv "$T/t.csv" > /dev/null 2>&1 && head -1 "$T/t.csv" | grep -q '^t_s,x_m,y_m' &&
   [ "$(wc -l < "$T/t.csv")" -ge 1000 ] && [ -z "$(ls "$T" | grep tmp)" ]; then
  pass steersim_turn_csv; else fail steersim_turn_csv "bad or missing CSV"; fi

# Bad inputs: exit 2 and a message naming the option and the allowed range.
check_err() { # name, expected text, args...
  name=$1; want=$2; shift 2
  $S turn "$@" > /dev/null 2> "$T/err"; rc=$?
  if [ $rc -eq 2 ] && grep -q -- "$want" "$T/err"; then pass "$name"
  else fail "$name" "exit $rc, stderr: $(head -2 "$T/err" | tr '\n' ' ')"; fi
}
check_err steersim_turn_bad_speed "--speed = '500' is not allowed (allowed" --speed 500
check_err steersim_turn_bad_model "allowed: nonlinear, bicycle" --model multibody
check_err steersim_turn_bad_angle_count "has 3 values, the vehicle needs 8" --angles 1,2,3
check_err steersim_turn_bad_angle_text "--angles = " --angles -27,x,13.7,27,-23,-8.39,8.39,23
check_err steersim_turn_outer_gt_inner "outer maximum larger" --angles -27,-13.7,13.7,27,-29,-8.39,8.39,23
check_err steersim_turn_bad_dt "--dt = '0.5' is not allowed" --dt 0.5
check_err steersim_turn_unknown_option "unknown option '--frobnicate'" --frobnicate 1
check_err steersim_turn_missing_vehicle "cannot open" --vehicle "$T/nope.veh"
printf '[vehicle]\nn_axles = 4\n' > "$T/bad.veh"
check_err steersim_turn_incomplete_vehicle "missing key" --vehicle "$T/bad.veh"

# An unsteady window is reported, not printed as a radius (exit 3).
$S turn --window 2 --duration 12 > "$T/u" 2>&1; rc=$?
if [ $rc -eq 3 ] && grep -q '^steady=0$' "$T/u" && grep -q '^not_steady=' "$T/u" && ! grep -q '^radius_mm=' "$T/u"; then
  pass steersim_turn_unsteady_withheld; else fail steersim_turn_unsteady_withheld "exit $rc"; fi

# Early stop: figures within 0.1 mm of the full run, less simulated time.
$S turn --early-stop > "$T/es" 2>&1
re=$(sed -n 's/^radius_mm=//p' "$T/es"); rf=$(sed -n 's/^radius_mm=//p' "$T/o")
se=$(sed -n 's/^simulated_s=//p' "$T/es")
if awk -v a="$re" -v b="$rf" -v s="$se" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 0.1 && s < 50) }'; then
  pass steersim_turn_early_stop; else fail steersim_turn_early_stop "radius $re vs $rf, simulated $se s"; fi
