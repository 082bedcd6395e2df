#!/bin/bash
# steeropt end to end: determinism across thread counts, resume after SIGKILL and
# after Ctrl-C (bit-identical to an uninterrupted run), the six presets and the
# lane change (shortened), the configuration file, usage errors.
# Output protocol: PASS/FAIL/SKIPPED lines (tests/run_tests.sh).
SO=build/steeropt
T=$(mktemp -d /tmp/ms_steeropt.XXXXXX) || exit 2
trap 'rm -rf "$T"' EXIT

pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }

if [ ! -x "$SO" ]; then
  echo "FAIL steeropt_built: $SO missing (make programs)"; exit 1
fi

key() { grep "^$2=" "$1" | head -1 | cut -d= -f2-; }

# Lines that must match between two runs of the same seed (everything but timing).
results() { grep -vE '^(threads|wall_s|evals_per_s|csv|fitness_svg|best_config|turn_svg|turn_csv|dlc_svg|best_params_file|calibrated_file|polished_params_file)=|^plots:' "$1"; }

# 1. same seed, 1 thread vs 2 threads: identical CSV, checkpoint and results (real turn)
$SO turn --pop 6 --max-gen 3 --seed 11 --threads 1 --quiet --out "$T/t1" > "$T/t1.txt" 2> "$T/t1.err"
r1=$?
$SO turn --pop 6 --max-gen 3 --seed 11 --threads 2 --quiet --out "$T/t2" > "$T/t2.txt" 2> "$T/t2.err"
r2=$?
if [ $r1 -ne 0 ] || [ $r2 -ne 0 ]; then
  fail turn_threads_bit_identical "exit $r1/$r2: $(cat "$T/t1.err" "$T/t2.err" | head -3)"
elif cmp -s "$T/t1/generations.csv" "$T/t2/generations.csv" && cmp -s "$T/t1/checkpoint.txt" "$T/t2/checkpoint.txt" \
     && diff <(results "$T/t1.txt") <(results "$T/t2.txt") > /dev/null; then
  pass turn_threads_bit_identical
else
  fail turn_threads_bit_identical "1-thread and 2-thread runs differ"
fi

# 2. evaluation count n = P + (P-1) G and the reported fields
ev=$(key "$T/t1.txt" evaluations); g=$(key "$T/t1.txt" generations)
if [ "$ev" = "$((6 + 5 * g))" ] && [ "$g" = 3 ] && [ "$(key "$T/t1.txt" termination)" = max-gen ] \
   && [ -n "$(key "$T/t1.txt" radius_mm)" ] && [ -n "$(key "$T/t1.txt" best_L1)" ] \
   && [ -n "$(key "$T/t1.txt" original_radius_mm)" ]; then
  pass turn_evaluation_count_and_report
else
  fail turn_evaluation_count_and_report "evaluations=$ev generations=$g"
fi
rows=$(($(wc -l < "$T/t1/generations.csv") - 1))
if [ "$rows" = $((6 * 4)) ] && grep -q '<svg' "$T/t1/fitness.svg" && grep -q '<svg' "$T/t1/turn.svg"; then
  pass turn_output_files
else
  fail turn_output_files "csv rows $rows (want 24) or SVG missing"
fi

# 3. best.cfg holds the best genes (0.1 deg grid, thesis signs)
ok=1
for k in L1 L2 L3 L4 R1 R2 R3 R4; do
  want=$(key "$T/t1.txt" best_$k)
  got=$(sed -n "s/^$k = //p" "$T/t1/best.cfg")
  awk -v a="$want" -v b="$got" 'BEGIN{exit !(a - b < 1e-9 && b - a < 1e-9)}' || ok=0
done
if [ $ok = 1 ] && grep -q '^format = multisteer-maxangles 1' "$T/t1/best.cfg"; then
  pass best_cfg_matches_best_genes
else
  fail best_cfg_matches_best_genes "best.cfg differs from best_* lines"
fi
if build/steersim turn --help 2>/dev/null | grep -q -- '--config'; then
  if build/steersim turn --config "$T/t1/best.cfg" > "$T/ss.txt" 2>&1; then
    a=$(key "$T/ss.txt" radius_mm); b=$(key "$T/t1.txt" radius_mm)
    if awk -v a="$a" -v b="$b" 'BEGIN{exit !(a - b < 0.01 && b - a < 0.01)}'; then
      pass steersim_reads_best_cfg
    else
      fail steersim_reads_best_cfg "steersim radius $a, steeropt $b"
    fi
  else
    fail steersim_reads_best_cfg "steersim turn --config failed: $(head -2 "$T/ss.txt")"
  fi
else
  echo "SKIPPED steersim_reads_best_cfg: steersim turn has no --config option yet"
fi

# 4. resume after SIGKILL ends bit-identical to an uninterrupted run (synthetic problem,
#    slowed so the kill lands part-way)
SPH="sphere --pop 12 --max-gen 40 --stall-gen 0 --seed 5 --selection roulette --mutation gauss --eval-delay-us 3000 --threads 2 --quiet"
$SO $SPH --out "$T/full" > "$T/full.txt" 2>/dev/null
$SO $SPH --out "$T/kill" > /dev/null 2>&1 &
pid=$!
for _ in $(seq 1 200); do
  gen=$(sed -n 's/^generation //p' "$T/kill/checkpoint.txt" 2>/dev/null)
  [ -n "$gen" ] && [ "$gen" -ge 8 ] && break
  sleep 0.05
done
kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
gen=$(sed -n 's/^generation //p' "$T/kill/checkpoint.txt" 2>/dev/null)
if [ -z "$gen" ] || [ "$gen" -ge 40 ]; then
  fail resume_after_sigkill "the kill did not land part-way (generation '$gen')"
else
  $SO sphere --resume "$T/kill" --quiet --threads 1 > "$T/kill.txt" 2> "$T/kill.err"
  if cmp -s "$T/full/generations.csv" "$T/kill/generations.csv" && cmp -s "$T/full/checkpoint.txt" "$T/kill/checkpoint.txt" \
     && diff <(results "$T/full.txt") <(results "$T/kill.txt") > /dev/null; then
    pass "resume_after_sigkill (killed at generation $gen)"
  else
    fail resume_after_sigkill "resumed run (killed at generation $gen) differs: $(diff <(results "$T/full.txt") <(results "$T/kill.txt") | head -3 | tr '\n' ' ')"
  fi
fi

# 5. Ctrl-C stops cleanly after the current generation; the resume completes identically
$SO $SPH --out "$T/int" > "$T/int1.txt" 2>/dev/null &
pid=$!
for _ in $(seq 1 200); do
  gen=$(sed -n 's/^generation //p' "$T/int/checkpoint.txt" 2>/dev/null)
  [ -n "$gen" ] && [ "$gen" -ge 5 ] && break
  sleep 0.05
done
kill -INT $pid; wait $pid; rc=$?
if [ $rc -eq 130 ] && [ "$(key "$T/int1.txt" termination)" = interrupted ] \
   && [ "$(key "$T/int1.txt" generations)" = "$(sed -n 's/^generation //p' "$T/int/checkpoint.txt")" ]; then
  $SO sphere --resume "$T/int" --quiet > "$T/int2.txt" 2>/dev/null
  if cmp -s "$T/full/generations.csv" "$T/int/generations.csv" && diff <(results "$T/full.txt") <(results "$T/int2.txt") > /dev/null; then
    pass sigint_stops_cleanly_and_resumes
  else
    fail sigint_stops_cleanly_and_resumes "resumed run differs from the uninterrupted one"
  fi
else
  fail sigint_stops_cleanly_and_resumes "exit $rc, termination=$(key "$T/int1.txt" termination)"
fi

# 6. the six presets of Table 4.4 (shortened to 2 generations)
want=( "" "pop 20, fittest-half, random, single-point, reset" "pop 40, fittest-half, random, single-point, reset"
       "pop 20, fittest-half, random, single-point, reset" "pop 20, fittest-half, random, single-point, reset"
       "pop 20, roulette, weighted-random, single-station, gauss" "pop 20, roulette, weighted-random, single-station, gauss" )
bias=( "" 0.5 0.5 0.6 0.7 0.5 0.7 )
for n in 1 2 3 4 5 6; do
  $SO turn --run $n --max-gen 2 --seed 3 --quiet --out "$T/run$n" > "$T/run$n.txt" 2> "$T/run$n.err"
  rc=$?
  s=$(key "$T/run$n.txt" settings); b=$(key "$T/run$n.txt" bias)
  p=$(echo "$s" | sed 's/^pop \([0-9]*\).*/\1/')
  if [ $rc -eq 0 ] && [[ "$s" == "${want[$n]}"* ]] && awk -v a="$b" -v w="${bias[$n]}" 'BEGIN{exit !(a == w)}' \
     && [ "$(key "$T/run$n.txt" evaluations)" = "$((p + (p - 1) * 2))" ]; then
    pass "preset_run_$n"
  else
    fail "preset_run_$n" "exit $rc, settings '$s', bias '$b': $(head -2 "$T/run$n.err")"
  fi
done

# 7. the lane change study runs end to end (shortened; --polish 0: the GA alone)
$SO dlc --pop 4 --max-gen 1 --polish 0 --quiet --out "$T/dlc" > "$T/dlc.txt" 2> "$T/dlc.err"
rc=$?
if [ $rc -eq 0 ] && [ "$(key "$T/dlc.txt" evaluations)" = 7 ] && [ -n "$(key "$T/dlc.txt" cost_mm)" ] \
   && [ "$(key "$T/dlc.txt" cost_mm)" = "$(key "$T/dlc.txt" ga_cost_mm)" ] && [ "$(key "$T/dlc.txt" refined)" = 0 ] \
   && [ -n "$(key "$T/dlc.txt" max_steer_pct)" ] && [ -n "$(key "$T/dlc.txt" min_clearance_mm)" ] \
   && [ "$(key "$T/dlc.txt" b1_mode)" = free ] && [ "$(key "$T/dlc.txt" b1_range)" = 1.39,3.39 ] \
   && [ -n "$(key "$T/dlc.txt" course_entry_t_s)" ] && grep -q '<svg' "$T/dlc/dlc.svg"; then
  c=$(key "$T/dlc.txt" cost_mm); f=$(key "$T/dlc.txt" best_fitness)
  if awk -v c="$c" -v f="$f" 'BEGIN{d = c + f; exit !(d < 0.01 && d > -0.01)}'; then
    pass dlc_runs_fitness_is_minus_cost
  else
    fail dlc_runs_fitness_is_minus_cost "cost $c but best fitness $f"
  fi
else
  fail dlc_runs_fitness_is_minus_cost "exit $rc: $(head -2 "$T/dlc.err")"
fi
$SO dlc --config "$T/t1/best.cfg" --pop 4 --max-gen 1 --polish 0 --quiet --out "$T/dlc2" > "$T/dlc2.txt" 2>&1
a=$(key "$T/dlc2.txt" angles_deg | cut -d, -f1); b=$(key "$T/t1.txt" best_L1)
if awk -v a="$a" -v b="$b" 'BEGIN{exit !(a - b < 1e-9 && b - a < 1e-9)}'; then
  pass dlc_reads_config_file
else
  fail dlc_reads_config_file "angles_deg L1 '$a', best.cfg L1 '$b'"
fi

# 7b. b1 free (the default; --free-b1 is accepted as a no-op) in --b1-range, and --gene-ranges
# wide; same seed, same result on 1 and 2 threads; the checkpoint records them and a resume
# continues identically; --b1 fixes b1 (7 genes) and the checkpoint says so
DO="--free-b1 --b1-range 2.0,3.0 --gene-ranges wide --pop 6 --seed 5 --polish 0 --quiet"
$SO dlc $DO --max-gen 3 --threads 1 --out "$T/fb1" > "$T/fb1.txt" 2> "$T/fb1.err"; r1=$?
$SO dlc $DO --max-gen 3 --threads 2 --out "$T/fb2" > "$T/fb2.txt" 2> "$T/fb2.err"; r2=$?
b1=$(key "$T/fb1.txt" best_b1); pb1=$(key "$T/fb1.txt" best_params | cut -d, -f2)
if [ $r1 -ne 0 ] || [ $r2 -ne 0 ]; then
  fail dlc_free_b1_wide_runs "exit $r1/$r2: $(cat "$T/fb1.err" "$T/fb2.err" | head -3)"
elif ! cmp -s "$T/fb1/generations.csv" "$T/fb2/generations.csv" || ! cmp -s "$T/fb1/checkpoint.txt" "$T/fb2/checkpoint.txt" \
     || ! diff <(results "$T/fb1.txt") <(results "$T/fb2.txt") > /dev/null; then
  fail dlc_free_b1_wide_runs "1-thread and 2-thread runs differ"
elif [ "$(key "$T/fb1.txt" evaluations)" != $((6 + 5 * 3)) ] || ! head -1 "$T/fb1/generations.csv" | grep -q ',b1,a1,' \
     || ! grep -qx 'n_genes 8' "$T/fb1/checkpoint.txt" || ! grep -qx 'extra gene_ranges wide' "$T/fb1/checkpoint.txt" \
     || ! grep -qx 'extra free_b1 1' "$T/fb1/checkpoint.txt" \
     || ! awk -v b="$b1" -v p="$pb1" 'BEGIN{exit !(b >= 2.0 && b <= 3.0 && p - b < 0.006 && b - p < 0.006)}'; then
  fail dlc_free_b1_wide_runs "evaluations $(key "$T/fb1.txt" evaluations), best_b1 '$b1' (range 2..3), best_params b1 '$pb1', header $(head -1 "$T/fb1/generations.csv" | cut -c1-60)"
elif ! $SO dlc --b1 3.25 --pop 4 --max-gen 1 --polish 0 --quiet --out "$T/fix" > "$T/fix.txt" 2>&1 \
     || ! grep -qx 'n_genes 7' "$T/fix/checkpoint.txt" || ! grep -qx 'extra free_b1 0' "$T/fix/checkpoint.txt" \
     || ! grep -qx 'extra b1 3.25' "$T/fix/checkpoint.txt" || [ "$(key "$T/fix.txt" b1_mode)" != fixed ] \
     || [ "$(key "$T/fix.txt" b1_s)" != 3.25 ]; then
  fail dlc_free_b1_wide_runs "--b1 3.25: $(grep -E '^(n_genes|extra)' "$T/fix/checkpoint.txt" | tr '\n' ' ')"
elif $SO dlc --b1 3.25 --free-b1 --out "$T/x" > /dev/null 2>&1; then
  fail dlc_free_b1_wide_runs "--b1 with --free-b1 accepted"
else
  pass dlc_free_b1_wide_runs
fi
# resume: a run of 1 generation continued to 3 (--resume --max-gen raises the limit): same as the
# 3-generation run
$SO dlc $DO --max-gen 1 --threads 2 --out "$T/fbr" > /dev/null 2>&1
$SO dlc --resume "$T/fbr" --max-gen 3 --quiet --threads 2 > "$T/fbr.txt" 2> "$T/fbr.err"; rc=$?
if [ $rc -eq 0 ] && cmp -s "$T/fb1/generations.csv" "$T/fbr/generations.csv" \
   && diff <(results "$T/fb1.txt") <(results "$T/fbr.txt") > /dev/null; then
  pass dlc_free_b1_wide_resumes
else
  fail dlc_free_b1_wide_resumes "exit $rc: $(head -2 "$T/fbr.err"); $(diff <(results "$T/fb1.txt") <(results "$T/fbr.txt") | head -3 | tr '\n' ' ')"
fi
# --polish: Nelder-Mead after a GA that ends without a pass, within its budget, never worse than the
# GA's best; the report is that of the polished parameters; steersim reproduces its cost from them
$SO dlc --pop 4 --max-gen 1 --seed 3 --polish 40 --quiet --out "$T/pol" > "$T/pol.txt" 2> "$T/pol.err"; rc=$?
pe=$(key "$T/pol.txt" polish_evaluations); pc=$(key "$T/pol.txt" polished_cost_mm); gc=$(key "$T/pol.txt" ga_cost_mm)
pp=$(key "$T/pol.txt" polished_params)
sc=""
[ -n "$pp" ] && [ -x build/steersim ] && sc=$(build/steersim dlc --params "$pp" 2>/dev/null | grep '^cost=' | cut -d= -f2)
if [ $rc -ne 0 ] || [ -z "$pe" ] || [ -z "$pc" ] || [ ! -s "$T/pol/polished_params.txt" ]; then
  fail dlc_polish "exit $rc: $(head -2 "$T/pol.err"), polish_evaluations '$pe'"
elif ! awk -v e="$pe" -v p="$pc" -v g="$gc" 'BEGIN{exit !(e >= 1 && e <= 40 && p <= g + 0.001)}'; then
  fail dlc_polish "evaluations $pe (budget 40), polished cost $pc vs GA best $gc"
elif [ -z "$sc" ] || ! awk -v s="$sc" -v p="$pc" 'BEGIN{exit !(s - p < 0.1 && p - s < 0.1)}'; then
  fail dlc_polish "steersim dlc --params $pp gives cost '$sc', steeropt printed $pc"
elif [ "$(key "$T/pol.txt" best_params)" != "$pp" ] || [ "$(key "$T/pol.txt" refined)" != 1 ]; then
  fail dlc_polish "best_params '$(key "$T/pol.txt" best_params)' is not the polished '$pp'"
else
  pass dlc_polish
fi

# the thesis's first study with default settings (METHOD.md 1.1's configuration): it ends on a
# clean pass, and the printed replay command gives the same clean pass in steersim
$SO dlc --config original --quiet --out "$T/orig" > "$T/orig.txt" 2> "$T/orig.err"; rc=$?
rp=$(key "$T/orig.txt" replay)
if [ $rc -ne 0 ] || [ "$(key "$T/orig.txt" passed)" != 1 ] || [ "$(key "$T/orig.txt" cost)" != 0.0 ] || [ -z "$rp" ]; then
  fail dlc_original_passes "exit $rc: $(grep -E '^(ga_cost_mm|polish_evaluations|cost|passed)=' "$T/orig.txt" | tr '\n' ' ')"
elif ! (${rp/steersim/build\/steersim} 2>/dev/null | grep -qx 'passed=1'); then
  fail dlc_original_passes "the replay '$rp' does not pass"
else
  pass dlc_original_passes
fi
$SO dlc --b1-range 3,2 --out "$T/x" > /dev/null 2> "$T/e7"; rc=$?
$SO dlc --gene-ranges huge --out "$T/x" > /dev/null 2> "$T/e8"; rc2=$?
if [ $rc -eq 2 ] && [ $rc2 -eq 2 ] && grep -q -- "--b1-range = '3,2'" "$T/e7" && grep -q 'thesis, wide' "$T/e8"; then
  pass dlc_new_options_usage_errors
else
  fail dlc_new_options_usage_errors "exit $rc/$rc2: $(cat "$T/e7" "$T/e8" | head -2)"
fi

# 8. usage errors name the option, the value and what is allowed; exit 2
$SO turn --selection best --out "$T/x" > /dev/null 2> "$T/e1"; rc=$?
if [ $rc -eq 2 ] && grep -q -- "--selection = 'best'" "$T/e1" && grep -q 'roulette' "$T/e1"; then
  pass usage_error_names_option
else
  fail usage_error_names_option "exit $rc: $(cat "$T/e1")"
fi
$SO turn --run 7 > /dev/null 2> "$T/e2"; rc=$?
if [ $rc -eq 2 ] && grep -q '1 .. 6' "$T/e2"; then pass usage_error_run_range; else fail usage_error_run_range "exit $rc"; fi
$SO sphere --resume "$T/t1" > /dev/null 2> "$T/e3"; rc=$?
if [ $rc -ne 0 ] && grep -q "problem 'turn'" "$T/e3"; then pass resume_checks_problem; else fail resume_checks_problem "exit $rc: $(cat "$T/e3")"; fi

# 9. sweep over the bias (METHOD.md 6): one optimisation per b1, each tested in the lane change
$SO sweep --b1 0.4,0.7 --pop 6 --max-gen 2 --quiet --out "$T/sw" > "$T/sw.txt" 2> "$T/sw.err"
rc=$?
if [ $rc -eq 0 ] && [ -n "$(key "$T/sw.txt" b1_0.40_radius_mm)" ] && [ -n "$(key "$T/sw.txt" b1_0.70_dlc_cost_mm)" ] \
   && [ "$(($(wc -l < "$T/sw/sweep.csv") - 1))" = 2 ] && grep -q '<svg' "$T/sw/tradeoff.svg"; then
  pass sweep_runs_each_bias_and_lane_change
else
  fail sweep_runs_each_bias_and_lane_change "exit $rc: $(head -2 "$T/sw.err")"
fi

# 10. --vehicle FILE: the shipped data/ref8x8.veh is the built-in vehicle, so the run is identical
$SO turn --vehicle data/ref8x8.veh --pop 6 --max-gen 3 --seed 11 --threads 2 --quiet --out "$T/v" > "$T/v.txt" 2> "$T/v.err"
rc=$?
if [ $rc -eq 0 ] && cmp -s "$T/v/generations.csv" "$T/t1/generations.csv" && grep -q '^vehicle=/.*data/ref8x8.veh$' "$T/v.txt"; then
  pass vehicle_file_run_matches_builtin
else
  fail vehicle_file_run_matches_builtin "exit $rc: $(head -2 "$T/v.err")"
fi
$SO turn --resume "$T/v" > /dev/null 2> "$T/e4"; rc=$?
if [ $rc -ne 0 ] && grep -q 'complete' "$T/e4"; then pass resume_of_finished_run_refused; else fail resume_of_finished_run_refused "exit $rc"; fi

# 11. eq. 4.6 (penalty form): 0 < F <= 1 / (0.92 r) for the best individual's radius r
$SO turn --fitness penalty --pop 6 --max-gen 2 --quiet --out "$T/pen" > "$T/pen.txt" 2> "$T/pen.err"
rc=$?
f=$(key "$T/pen.txt" best_fitness); r=$(key "$T/pen.txt" radius_mm)
if [ $rc -eq 0 ] && [ "$(key "$T/pen.txt" fitness)" = penalty ] && \
   awk -v f="$f" -v r="$r" 'BEGIN{exit !(f > 0 && f <= 1 / (0.92 * r) * (1 + 1e-9))}'; then
  pass turn_penalty_fitness_eq_4_6
else
  fail turn_penalty_fitness_eq_4_6 "exit $rc, best_fitness $f, radius $r"
fi

# 12. calibrate (a tiny budget): both configurations' eight figures and residuals, the
#     max-slip wheels, the slip bounds and the one-wheel radius sensitivities; the
#     reported built-in figures are those steersim turn prints for the built-in vehicle
$SO calibrate --pop 4 --max-gen 1 --polish 2 --threads 2 --quiet --out "$T/cal" > "$T/cal.txt" 2> "$T/cal.err"
rc=$?
missing=""
for k in original_radius_mm original_max_slip_deg original_lat_acc_body_g original_roll_deg \
         run1_radius_mm run1_max_slip_deg run1_lat_acc_body_g run1_roll_deg; do
  for p in "" residual_ builtin_ builtin_residual_; do [ -n "$(key "$T/cal.txt" "$p$k")" ] || missing="$missing $p$k"; done
done
for k in original_max_slip_wheel run1_max_slip_wheel original_max_slip_lower_bound_deg run1_max_slip_lower_bound_deg \
         radius_sensitivity_L1_mm_per_0.1deg radius_sensitivity_R4_mm_per_0.1deg calibrated_caster_deg; do
  [ -n "$(key "$T/cal.txt" "$k")" ] || missing="$missing $k"
done
st=$(build/steersim turn 2>/dev/null)
r_sim=$(echo "$st" | grep '^radius_mm=' | cut -d= -f2); w_sim=$(echo "$st" | grep '^max_slip_wheel=' | cut -d= -f2)
r_cal=$(key "$T/cal.txt" builtin_original_radius_mm)
if [ $rc -eq 0 ] && [ -z "$missing" ] && [ -f "$T/cal/calibrated.txt" ] && [ -z "$(ls "$T/cal" | grep '\.tmp')" ] \
   && awk -v a="$r_sim" -v b="$r_cal" 'BEGIN{exit !(a - b < 0.001 && b - a < 0.001)}' \
   && [ "$(key "$T/cal.txt" builtin_original_max_slip_wheel)" = "$w_sim" ]; then
  pass calibrate_reports_both_configurations
else
  fail calibrate_reports_both_configurations "exit $rc, missing:$missing, radius steersim $r_sim vs $r_cal: $(head -2 "$T/cal.err")"
fi

# 13. steeropt strategies: the rear-axle strategies on the lane change and the turn.
# One given lane-change function (the example's, a clean pass with the default fade): at
# 80 km/h the fade, fade-low and locked strategies steer no rear axle, so their lane
# changes are the same run; fade-high (still counter-phase) and phase (in phase) steer
# the rear axles and change it; at 10 km/h the less rear authority, the larger the radius.
P=3.033092,2.686204,3.219372,3.141237,3.105708,4.736632,3.321432,5.189547
$SO strategies --params $P --quiet --out "$T/st" > "$T/st.txt" 2> "$T/st.err"; rc=$?
k() { key "$T/st.txt" "$1"; }
gt() { awk -v a="$1" -v b="$2" 'BEGIN{exit !(a > b)}'; }
same_dlc=1
for s in fade_low locked; do
  for f in dlc_cost_mm min_clearance_mm max_yaw_rate_dps yaw_overshoot_pct lift_off_total_s; do
    [ "$(k ${s}_$f)" = "$(k fade_$f)" ] || same_dlc=0
  done
done
if [ $rc -eq 0 ] && [ "$(k fade_dlc_passed)" = 1 ] && [ $same_dlc = 1 ] && [ "$(k fade_max_rear_steer_deg)" = 0.0000 ] \
   && gt "$(k fade_high_max_rear_steer_deg)" 0 && gt "$(k phase_max_rear_steer_deg)" 0 \
   && gt "$(k fade_high_max_yaw_rate_dps)" "$(k fade_max_yaw_rate_dps)" \
   && gt "$(k fade_max_yaw_rate_dps)" "$(k phase_max_yaw_rate_dps)" \
   && [ "$(k phase_lift_off)" = 0 ] && [ "$(k fade_lift_off)" = 1 ] \
   && gt "$(k locked_turn_radius_mm)" "$(k fade_low_turn_radius_mm)" \
   && gt "$(k fade_low_turn_radius_mm)" "$(k fade_turn_radius_mm)" \
   && [ "$(k fade_turn_radius_mm)" = "$(k phase_turn_radius_mm)" ] \
   && [ "$(($(wc -l < "$T/st/strategies.csv") - 1))" = 5 ] && [ "$(k lane_function)" = given ]; then
  pass strategies_given_function_orders_the_schedules
else
  fail strategies_given_function_orders_the_schedules "exit $rc: $(grep -E '_(dlc_cost_mm|max_rear_steer_deg|max_yaw_rate_dps|turn_radius_mm)=' "$T/st.txt" | tr '\n' ' ') $(head -2 "$T/st.err")"
fi
# the fade's figures are steersim's for the same input
build/steersim dlc --params $P > "$T/st_sim.txt" 2>/dev/null
if [ "$(key "$T/st_sim.txt" min_clearance_mm)" = "$(k fade_min_clearance_mm)" ] \
   && [ "$(key "$T/st_sim.txt" max_yaw_rate_dps)" = "$(k fade_max_yaw_rate_dps)" ]; then
  pass strategies_fade_is_steersim_dlc
else
  fail strategies_fade_is_steersim_dlc "steersim $(key "$T/st_sim.txt" min_clearance_mm) / $(key "$T/st_sim.txt" max_yaw_rate_dps)"
fi
# a lane-change GA per strategy (short): the same on 1 and 2 threads, its evaluations counted
for th in 1 2; do
  $SO strategies --strategies phase,locked --pop 6 --max-gen 2 --polish 20 --seed 3 --threads $th --quiet \
    --out "$T/sg$th" > "$T/sg$th.txt" 2> "$T/sg$th.err"
done
ev=$(key "$T/sg1.txt" phase_ga_evaluations)
if cmp -s "$T/sg1/strategies.csv" "$T/sg2/strategies.csv" \
   && diff <(grep -vE '^(threads|wall_s|strategies_csv)=' "$T/sg1.txt") <(grep -vE '^(threads|wall_s|strategies_csv)=' "$T/sg2.txt") > /dev/null \
   && [ "$(key "$T/sg1.txt" lane_function)" = "tuned per strategy" ] && [ -n "$ev" ] && [ "$ev" -ge 6 ] && [ "$ev" -le 16 ] \
   && [ -n "$(key "$T/sg1.txt" locked_turn_radius_mm)" ]; then
  pass strategies_ga_per_strategy_thread_independent
else
  fail strategies_ga_per_strategy_thread_independent "phase_ga_evaluations=$ev $(head -2 "$T/sg1.err" "$T/sg2.err")"
fi
$SO strategies --strategies fade,sideways > /dev/null 2> "$T/e5"; rc=$?
$SO strategies --strategies fade,fade > /dev/null 2> "$T/e6"; rc2=$?
if [ $rc = 2 ] && grep -q "^steeropt strategies: --strategies = 'fade,sideways' is not allowed (allowed: .*fade, fade-low, fade-high, phase, locked)" "$T/e5" \
   && [ $rc2 = 2 ] && grep -q "distinct" "$T/e6"; then
  pass strategies_bad_list_named
else
  fail strategies_bad_list_named "exit $rc/$rc2: $(cat "$T/e5" "$T/e6")"
fi

# 14. steeropt dlc --start-from-model: the estimate of eq. 5.1 from the vehicle and the course
# (sim/ms_lane_estimate.h) seeds the first population (its first individual is the estimate on the
# 0.01 grid); at 50 km/h (--speed) the estimate passes by itself, so the run ends after generation 0.
$SO dlc --speed 50 --start-from-model --pop 6 --max-gen 3 --polish 0 --seed 3 --threads 2 --quiet \
  --out "$T/sm" > "$T/sm.txt" 2> "$T/sm.err"; rc=$?
est=$(key "$T/sm.txt" est_params)
row=$(sed -n 2p "$T/sm/generations.csv" | cut -d, -f8-)
want=$(echo "$est" | awk -F, '{printf "%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f", $2, $1, $3, $4, $5, $6, $7, $8}')
got=$(echo "$row" | awk -F, '{printf "%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f", $1, $2, $3, $4, $5, $6, $7, $8}')
if [ $rc -eq 0 ] && [ -n "$est" ] && [ "$got" = "$want" ] && [ "$(key "$T/sm.txt" generations)" = 0 ] \
   && [ "$(key "$T/sm.txt" ga_passed)" = 1 ] && key "$T/sm.txt" replay | grep -q -- '--speed 50$' \
   && grep -q '^extra start_from_model 1$' "$T/sm/checkpoint.txt" && grep -q '^extra speed_kmh 50$' "$T/sm/checkpoint.txt"; then
  pass dlc_start_from_model_seeds_the_estimate
else
  fail dlc_start_from_model_seeds_the_estimate "exit $rc est '$est' first '$got' want '$want' $(head -2 "$T/sm.err")"
fi
# the same seed on 1 and 2 threads; resume refuses the problem option; --b1 with it is refused
$SO dlc --start-from-model --pop 6 --max-gen 2 --polish 0 --seed 4 --threads 1 --quiet --out "$T/sm1" > "$T/sm1.txt" 2>&1
$SO dlc --start-from-model --pop 6 --max-gen 2 --polish 0 --seed 4 --threads 2 --quiet --out "$T/sm2" > "$T/sm2.txt" 2>&1
$SO dlc --start-from-model --b1 3.25 --quiet --out "$T/sm3" > /dev/null 2> "$T/sm3.err"; rc3=$?
if cmp -s "$T/sm1/generations.csv" "$T/sm2/generations.csv" && [ -n "$(key "$T/sm1.txt" est_params)" ] \
   && [ $rc3 = 2 ] && grep -q 'cannot be combined with --b1' "$T/sm3.err"; then
  pass dlc_start_from_model_threads_and_usage
else
  fail dlc_start_from_model_threads_and_usage "exit $rc3: $(cat "$T/sm3.err")"
fi

# 15. steeropt dlc on vehicles other than 4 axles: the 3-axle example with its documented angles
# (docs/maneuvers.md) at 50 km/h, where the estimate passes by itself: the run ends after generation 0
# as on the 8x8, the checkpoint keeps the 6 angles and the replay line (with --vehicle) passes in
# steersim dlc; without angles, or with 4-axle ones, the vehicle is refused with the option named.
V6=data/example6x6.veh
A6=-27,-8,20,-23,-6,16
$SO dlc --vehicle $V6 --angles $A6 --start-from-model --speed 50 --pop 6 --max-gen 3 --polish 0 --seed 3 \
  --threads 2 --quiet --out "$T/x6" > "$T/x6.txt" 2> "$T/x6.err"; rc=$?
est=$(key "$T/x6.txt" est_params)
row=$(sed -n 2p "$T/x6/generations.csv" | cut -d, -f8-)
want=$(echo "$est" | awk -F, '{printf "%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f", $2, $1, $3, $4, $5, $6, $7, $8}')
got=$(echo "$row" | awk -F, '{printf "%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f", $1, $2, $3, $4, $5, $6, $7, $8}')
rp=$(key "$T/x6.txt" replay)
best=$(key "$T/x6.txt" best_params)
ss_ok=0
if [ "$rp" = "steersim dlc --vehicle $V6 --angles $A6 --params $best --speed 50" ]; then
  build/steersim dlc --vehicle $V6 --angles $A6 --params "$best" --speed 50 > "$T/x6ss.txt" 2>&1 \
    && [ "$(key "$T/x6ss.txt" passed)" = 1 ] && [ "$(key "$T/x6ss.txt" cost)" = 0.0 ] && ss_ok=1
fi
if [ $rc -eq 0 ] && [ -n "$est" ] && [ "$got" = "$want" ] && [ "$(key "$T/x6.txt" generations)" = 0 ] \
   && [ "$(key "$T/x6.txt" evaluations)" = 6 ] && [ "$(key "$T/x6.txt" ga_passed)" = 1 ] \
   && [ "$(key "$T/x6.txt" refined)" = 0 ] && [ "$(key "$T/x6.txt" passed)" = 1 ] \
   && [ "$(key "$T/x6.txt" cost_mm)" = 0.000 ] && [ $ss_ok = 1 ] \
   && grep -q '^extra angles_deg -27.000,-8.000,20.000,-23.000,-6.000,16.000$' "$T/x6/checkpoint.txt"; then
  pass dlc_3_axles_start_from_model
else
  fail dlc_3_axles_start_from_model "exit $rc est '$est' first '$got' want '$want' replay '$rp' steersim $ss_ok $(head -2 "$T/x6.err")"
fi
# resume on the 3-axle vehicle: the checkpoint's 6 angles and vehicle, bit-identical to one run
$SO dlc --vehicle $V6 --angles $A6 --speed 50 --pop 6 --max-gen 1 --polish 0 --seed 5 --threads 1 --quiet \
  --out "$T/x6r" > /dev/null 2>&1
$SO dlc --resume "$T/x6r" --max-gen 2 --threads 2 --quiet > "$T/x6r.txt" 2> "$T/x6r.err"; rr=$?
$SO dlc --vehicle $V6 --angles $A6 --speed 50 --pop 6 --max-gen 2 --polish 0 --seed 5 --threads 1 --quiet \
  --out "$T/x6u" > /dev/null 2>&1
if [ $rr -eq 0 ] && cmp -s "$T/x6r/generations.csv" "$T/x6u/generations.csv" \
   && [ "$(key "$T/x6r.txt" generations)" = 2 ]; then
  pass dlc_3_axles_resume
else
  fail dlc_3_axles_resume "exit $rr $(head -2 "$T/x6r.err")"
fi
$SO dlc --vehicle $V6 --quiet --out "$T/x6n" > /dev/null 2> "$T/x6n.err"; r1=$?
$SO dlc --vehicle $V6 --config original --quiet --out "$T/x6n" > /dev/null 2> "$T/x6o.err"; r2=$?
$SO dlc --vehicle data/example12x12.veh --angles -29,-16,13.7,27,-26.5,-13.6,8.39,23 --quiet \
  --out "$T/x6n" > /dev/null 2> "$T/x12.err"; r3=$?
if [ $r1 = 2 ] && grep -q "^steeropt dlc: --vehicle $V6 has 3 axles: give its maximum angles with --angles L1,..,L3,R1,..,R3 (6 values, deg, thesis signs) or --config FILE" "$T/x6n.err" \
   && [ $r2 = 2 ] && grep -q -- '--config original: .* for 4 axles, the vehicle has 3' "$T/x6o.err" \
   && [ $r3 = 2 ] && grep -q -- '--angles has 8 values, the vehicle needs 12' "$T/x12.err" && [ ! -e "$T/x6n" ]; then
  pass dlc_other_axles_need_their_angles
else
  fail dlc_other_axles_need_their_angles "exit $r1/$r2/$r3: $(cat "$T/x6n.err" "$T/x6o.err" "$T/x12.err")"
fi
