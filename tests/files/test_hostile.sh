#!/bin/bash
# The programs and their files under careless or hostile input (issue 13):
# one check per case the issue lists, each named after it.  The input policy
# (sim/ms_textfile.h) and the output policy (sim/ms_atomic_file.h,
# sim/ms_outdir.h) are tested in their own unit tests; this checks that every
# program and every reader goes through them.
#   MS_BUILD   directory of the programs (default build)
set -u
B=${MS_BUILD:-build}
SS=$B/steersim SO=$B/steeropt SD=$B/steerd SP=$B/steerplant
T=$(mktemp -d) || exit 2
trap 'rm -rf "$T"' EXIT
pass() { echo "PASS hostile_$1"; }
fail() { echo "FAIL hostile_$1: $2"; }
for p in "$SS" "$SO" "$SD" "$SP"; do [ -x "$p" ] || { fail built "$p missing"; exit 1; }; done
short_turn="--duration 3 --window 1 --ramp 1 --allow-unsteady"
cp data/ref8x8.tir "$T/ref8x8.tir"   # the vehicle files copied here name it
errof() { head -c 300 "$1" | tr '\n' ' '; }

# ---- every file reader refuses a FIFO at once (it used to block for ever) ----
mkfifo "$T/fifo"
mkdir -p "$T/fifodir" && mkfifo "$T/fifodir/checkpoint.txt"
readers=(
  "steersim_turn_vehicle|$SS turn --vehicle $T/fifo"
  "steersim_turn_tire|$SS turn --tire $T/fifo"
  "steersim_turn_config|$SS turn --config $T/fifo"
  "steersim_dlc_vehicle|$SS dlc --vehicle $T/fifo"
  "steersim_dlc_tire|$SS dlc --tire $T/fifo"
  "steeropt_vehicle|$SO turn --vehicle $T/fifo --out $T/o_fifo1"
  "steeropt_dlc_config|$SO dlc --config $T/fifo --out $T/o_fifo2"
  "steeropt_resume|$SO sphere --resume $T/fifodir"
  "steerd_config|$SD --can mem --cycles 1 --config $T/fifo"
  "steerd_node_config|$SD --can mem --cycles 1 --node-config $T/fifo"
  "steerplant_vehicle|$SP turn --mode local --vehicle $T/fifo"
  "steerplant_config|$SP turn --mode local --config $T/fifo"
)
for r in "${readers[@]}"; do
  n=${r%%|*} cmd=${r#*|}
  timeout 10 $cmd > "$T/out" 2> "$T/err"; rc=$?
  if [ $rc -eq 124 ]; then fail "fifo_$n" "blocked on the FIFO (killed after 10 s)"
  elif [ $rc -ne 0 ] && grep -q 'FIFO' "$T/err" && grep -q "$T/fifo" "$T/err"; then pass "fifo_$n"
  else fail "fifo_$n" "exit $rc: $(errof "$T/err")"; fi
done

# ---- steerd --node-config /dev/zero (spun for ever) and a directory (accepted) ----
timeout 10 $SD --can mem --cycles 1 --node-config /dev/zero > "$T/out" 2> "$T/err"; rc=$?
if [ $rc -ne 0 ] && [ $rc -ne 124 ] && grep -q 'character device' "$T/err"; then pass steerd_node_config_dev_zero
else fail steerd_node_config_dev_zero "exit $rc: $(errof "$T/err")"; fi
timeout 10 $SD --can mem --cycles 1 --node-config "$T" > "$T/out" 2> "$T/err"; rc=$?
if [ $rc -ne 0 ] && grep -q 'directory' "$T/err"; then pass steerd_node_config_directory
else fail steerd_node_config_directory "exit $rc: $(errof "$T/err")"; fi

# ---- outputs: a symbolic link or a device at the path is never replaced ----
echo keep > "$T/target.txt"
ln -s "$T/target.txt" "$T/link.csv"
$SS turn $short_turn --csv "$T/link.csv" > "$T/out" 2> "$T/err"; rc=$?
if [ $rc -ne 0 ] && [ -L "$T/link.csv" ] && [ "$(cat "$T/target.txt")" = keep ] && grep -q 'symbolic link' "$T/err"; then
  pass output_symlink_refused
else fail output_symlink_refused "exit $rc, link kept: $([ -L "$T/link.csv" ] && echo yes || echo no): $(errof "$T/err")"; fi
mkfifo "$T/out.svg"
timeout 60 $SS turn $short_turn --svg "$T/out.svg" > "$T/out" 2> "$T/err"; rc=$?
if [ $rc -ne 0 ] && [ $rc -ne 124 ] && [ -p "$T/out.svg" ] && grep -q 'FIFO' "$T/err"; then pass output_fifo_refused
else fail output_fifo_refused "exit $rc: $(errof "$T/err")"; fi
# a device: never replaced.  The case of the issue is --csv /dev/null run as root (the
# old rename replaced /dev/null with a regular file); tested on a private node with
# /dev/null's numbers, so a program that still replaces it breaks nothing outside $T
if mknod "$T/null" c 1 3 2> /dev/null; then
  $SS turn $short_turn --csv "$T/null" > "$T/out" 2> "$T/err"; rc=$?
  if [ $rc -ne 0 ] && [ -c "$T/null" ] && grep -q 'character device' "$T/err"; then pass output_device_refused
  else fail output_device_refused "exit $rc, still a device: $([ -c "$T/null" ] && echo yes || echo no): $(errof "$T/err")"; fi
else
  echo "SKIPPED hostile_output_device_refused: mknod not permitted (needs root, as CI runs)"
fi
# ... and refused before the simulation, not after it (nothing is computed for nothing)
$SS dlc --csv "$T/link.csv" > "$T/out" 2> "$T/err"; rc=$?
if [ $rc -ne 0 ] && ! grep -q '^cost_mm=' "$T/out" && ! grep -q 'simulating' "$T/err"; then pass output_checked_before_the_run
else fail output_checked_before_the_run "exit $rc, ran: $(grep -c . "$T/out") lines: $(errof "$T/err")"; fi

# ---- two steeropt --out SAME at once: the second fails at once, the first is whole ----
SPH="sphere --pop 8 --stall-gen 0 --seed 4 --threads 1 --quiet"
$SO $SPH --max-gen 25 --eval-delay-us 20000 --out "$T/same" > "$T/first.txt" 2> "$T/first.err" &
first=$!
for _ in $(seq 1 100); do [ -f "$T/same/checkpoint.txt" ] && break; sleep 0.05; done
$SO $SPH --max-gen 3 --out "$T/same" > "$T/second.txt" 2> "$T/second.err"; rc2=$?
wait $first; rc1=$?
if [ $rc2 -ne 0 ] && grep -q 'in use by another run (process' "$T/second.err" && [ $rc1 -eq 0 ] \
   && grep -q '^max_gen 25$' "$T/same/checkpoint.txt" && [ "$(grep -c '^25,' "$T/same/generations.csv")" -eq 8 ] \
   && [ "$(tail -n +2 "$T/same/generations.csv" | wc -l)" -eq 208 ]; then
  pass concurrent_out_refused
else fail concurrent_out_refused "second exit $rc2 ($(errof "$T/second.err")), first exit $rc1"; fi
# the lock of a killed run is no lock: the next run there starts
$SO $SPH --max-gen 200 --eval-delay-us 20000 --out "$T/killed" > /dev/null 2>&1 &
pid=$!
for _ in $(seq 1 100); do [ -f "$T/killed/checkpoint.txt" ] && break; sleep 0.05; done
kill -9 $pid; wait $pid 2> /dev/null
if $SO $SPH --max-gen 2 --out "$T/killed" > /dev/null 2> "$T/err"; then pass lock_of_killed_run_released
else fail lock_of_killed_run_released "$(errof "$T/err")"; fi

# ---- temp files of killed writers are removed by the next run in the directory ----
mkdir -p "$T/stale" && echo x > "$T/stale/checkpoint.txt.tmp.99999999.0" && echo x > "$T/stale/notes.tmp.txt"
$SO $SPH --max-gen 2 --out "$T/stale" > /dev/null 2>&1
if [ ! -e "$T/stale/checkpoint.txt.tmp.99999999.0" ] && [ -e "$T/stale/notes.tmp.txt" ]; then pass stale_temp_files_removed
else fail stale_temp_files_removed "$(ls "$T/stale" | tr '\n' ' ')"; fi

# ---- a checkpoint is not believed when edited (even with the checksum made right) ----
$SO $SPH --max-gen 3 --out "$T/ck" > /dev/null 2>&1
$SO turn --pop 4 --max-gen 1 --early-stop --seed 3 --threads 1 --quiet --out "$T/ckt" > /dev/null 2>&1
reseal() { # FILE: recompute the end line's FNV-1a 64 as docs/optimiser.md describes it
  /usr/bin/python3 - "$1" <<'PY'
import sys
p = sys.argv[1]; t = open(p, 'rb').read()
i = t.rfind(b'\nend ') + 1
if i == 0:
    sys.exit(0)   # a format without a checksum: nothing to reseal
h = 1469598103934665603
for c in t[:i]:
    h = ((h ^ c) * 1099511628211) & 0xffffffffffffffff
open(p, 'wb').write(t[:i] + b'end %016x\n' % h)
PY
}
ck_case() { # NAME SED-EXPR RESEAL(0/1) PROBLEM EXPECT
  local d="$T/ck_$1" src="$T/ck"
  [ "$4" = turn ] && src="$T/ckt"
  rm -rf "$d"; cp -r "$src" "$d"; rm -f "$d/generations.csv"; cp "$src/generations.csv" "$d/generations.csv.part"
  sed -i "$2" "$d/checkpoint.txt"
  [ "$3" = 1 ] && reseal "$d/checkpoint.txt"
  $SO "$4" --resume "$d" --quiet --threads 1 > "$T/out" 2> "$T/err"; local rc=$?
  if [ $rc -ne 0 ] && ! grep -q '^best_fitness=' "$T/out" && grep -q -- "$5" "$T/err"; then pass "checkpoint_$1"
  else fail "checkpoint_$1" "exit $rc, $(grep '^best_fitness=' "$T/out"): $(errof "$T/err")"; fi
}
ck_case fitness_1e300 's/^\(ind 0 \)[^ ]*/\10x1.7e43c8800759cp+996/' 1 sphere "bad record 'ind'"
ck_case fitness_edit_without_checksum 's/^\(ind 0 \)[^ ]*/\1-0x1p-20/' 0 sphere 'checksum mismatch'
ck_case extra_without_value 's/^extra bias .*/extra bias/' 1 turn "bad record 'extra'"
ck_case nan_gene 's/^\(ind 2 [^ ]* [^ ]* \)[^ ]*/\1nan/' 1 sphere 'gene 0 = nan'
ck_case bias_7 's/^extra bias .*/extra bias 7/' 1 turn "extra bias = '7' (allowed: a number in 0 .. 1)"

# ---- the studies' own files (sim/ms_front_checks, ms_sweep_runs, ms_sweep_csv): a FIFO refused at
# once, a damaged record named by its field and value (behind a valid checksum), nothing run ----
$SO front --pop 4 --max-gen 1 --seed 2 --dlc-budget 200 --threads 1 --quiet --out "$T/fc" > /dev/null 2>&1
fc_case() { # NAME SED-EXPR EXPECT: front --resume on a copy whose front_checks.txt is edited and resealed
  rm -rf "$T/fc_$1"; cp -r "$T/fc" "$T/fc_$1"
  sed -i "$2" "$T/fc_$1/front_checks.txt"; reseal "$T/fc_$1/front_checks.txt"
  $SO front --resume "$T/fc_$1" --quiet > "$T/out" 2> "$T/err"; local rc=$?
  if [ $rc -ne 0 ] && ! grep -q '^front_points=' "$T/out" && grep -q -- "$3" "$T/err"; then pass "front_checks_$1"
  else fail "front_checks_$1" "exit $rc: $(errof "$T/err")"; fi
}
if [ -s "$T/fc/front_checks.txt" ]; then
  fc_case over_budget 's/^\(check 1 [01] [^ ]*\) [0-9]*/\1 300/' "evaluations = '300' is not allowed (allowed: 0 .. 200"
  fc_case decimal_cost 's/^\(check 1 [01]\) [^ ]*/\1 0.5/' "cost_mm = '0.5' is not allowed (allowed: a hex float >= 0)"
  fc_case point_out_of_range 's/^check 1 /check 99 /' "check point = '99' is not allowed (allowed: a point 1 .. "
  fc_case unknown_record 's/^points /pointz /' "record = 'pointz' is not allowed"
  rm -rf "$T/fc_fifo"; cp -r "$T/fc" "$T/fc_fifo"; rm "$T/fc_fifo/front_checks.txt"; mkfifo "$T/fc_fifo/front_checks.txt"
  timeout 20 $SO front --resume "$T/fc_fifo" --quiet > "$T/out" 2> "$T/err"; rc=$?
  if [ $rc -ne 0 ] && [ $rc -ne 124 ] && grep -q 'FIFO' "$T/err"; then pass front_checks_fifo
  else fail front_checks_fifo "exit $rc: $(errof "$T/err")"; fi
else
  fail front_checks_cases "the front run for them wrote no front_checks.txt"
fi
for i in 1 2; do
  $SO sweep --b1 0.4,0.7 --pop 4 --max-gen 1 --shard $i/2 --threads 1 --quiet --out "$T/sw$i" > /dev/null 2>&1
done
sr_case() { # NAME SHARD SED-EXPR EXPECT: merge with shard SHARD's sweep_runs.txt edited (1: the settings' source)
  rm -rf "$T/sr_$1" "$T/srm_$1"; cp -r "$T/sw$2" "$T/sr_$1"; sed -i "$3" "$T/sr_$1/sweep_runs.txt"
  local d1="$T/sw1" d2="$T/sr_$1"
  [ "$2" = 1 ] && d1="$T/sr_$1" d2="$T/sw2"
  $SO merge "$d1" "$d2" --quiet --out "$T/srm_$1" > "$T/out" 2> "$T/err"; local rc=$?
  if [ $rc -ne 0 ] && [ ! -e "$T/srm_$1/sweep.csv" ] && grep -q -- "$4" "$T/err"; then pass "sweep_runs_$1"
  else fail "sweep_runs_$1" "exit $rc: $(errof "$T/err")"; fi
}
if [ -s "$T/sw2/sweep_runs.txt" ]; then
  sr_case decimal_radius 2 's/^\(run 2\) [^ ]*/\1 8371.169/' "radius_mm = '8371.169' is not allowed (allowed: a finite hex float)"
  sr_case other_shards_bias 2 's/^run 2 /run 1 /' "run bias = '1' is not allowed (allowed: a bias of shard 2/2)"
  sr_case lane_basis 1 's/^lane_basis width/lane_basis body/' "lane_basis = 'body' is not allowed (allowed: width, track)"
  sr_case no_end 2 '/^end$/d' "truncated (no 'end' record)"
  rm -rf "$T/sr_fifo" "$T/srm_fifo"; cp -r "$T/sw2" "$T/sr_fifo"; rm "$T/sr_fifo/sweep_runs.txt"; mkfifo "$T/sr_fifo/sweep_runs.txt"
  timeout 20 $SO merge "$T/sw1" "$T/sr_fifo" --quiet --out "$T/srm_fifo" > "$T/out" 2> "$T/err"; rc=$?
  if [ $rc -ne 0 ] && [ $rc -ne 124 ] && grep -q 'FIFO' "$T/err"; then pass sweep_runs_fifo
  else fail sweep_runs_fifo "exit $rc: $(errof "$T/err")"; fi
else
  fail sweep_runs_cases "the sweep shards for them wrote no sweep_runs.txt"
fi
# a vehicle path with a space is a path, not a path and a stray word: the shards of a sweep on it merge
# into the one-process sweep's file, byte for byte (the earlier reader cut the path at the space)
mkdir -p "$T/veh dir"; cp data/ref8x8.veh data/ref8x8.tir "$T/veh dir/"
for i in 0 1 2; do
  sh="--shard $i/2"; [ $i = 0 ] && sh=
  $SO sweep --vehicle "$T/veh dir/ref8x8.veh" --b1 0.4,0.7 --pop 4 --max-gen 1 $sh --threads 1 --quiet \
    --out "$T/swv$i" > /dev/null 2>&1
done
$SO merge "$T/swv1" "$T/swv2" --quiet --out "$T/swvm" > "$T/out" 2> "$T/err"; rc=$?
if [ $rc -eq 0 ] && [ -s "$T/swv0/sweep.csv" ] && cmp -s "$T/swv0/sweep.csv" "$T/swvm/sweep.csv" \
   && grep -q "^vehicle $T/veh dir/ref8x8.veh\$" "$T/swv1/sweep_runs.txt"; then pass sweep_runs_vehicle_path_with_space
else fail sweep_runs_vehicle_path_with_space "exit $rc: $(errof "$T/err")"; fi
printf 'b1,radius_mm,max_slip_deg,fitness,dlc_cost_mm,dlc_passed,L1,L2,L3,L4,R1,R2,R3,R4\n0.400,8371.169,2.3315,-0.347904,916.602,0,-23.3,-7.8,10.2,26.6,-19.5,-6.1,6.4,19.8\n' > "$T/sw.csv"
sc_case() { # NAME FILE EXPECT: steeropt front --sweep FILE refused before the run
  timeout 20 $SO front --pop 4 --max-gen 1 --dlc-budget 0 --sweep "$2" --quiet --out "$T/sc_$1" > "$T/out" 2> "$T/err"; local rc=$?
  if [ $rc -eq 2 ] && ! grep -q '^front_points=' "$T/out" && grep -q -- "$3" "$T/err"; then pass "sweep_csv_$1"
  else fail "sweep_csv_$1" "exit $rc: $(errof "$T/err")"; fi
}
sed 's/,916.602,/,nan,/' "$T/sw.csv" > "$T/sw_nan.csv"
sed 's/,-23.3,/,-23.35,/' "$T/sw.csv" > "$T/sw_grid.csv"
sed 's/,19.8$/,19.8,1/' "$T/sw.csv" > "$T/sw_15.csv"
{ cat "$T/sw.csv"; printf '0.5,1,2,3,4,0,-23.3,-7.8,10.2,26.6,-19.5,-6.1,6.4,19.8\0\n'; } > "$T/sw_nul.csv"
mkfifo "$T/sw_fifo.csv"
sc_case nan_column "$T/sw_nan.csv" "dlc_cost_mm = 'nan' is not a number (allowed: a decimal number)"
sc_case off_grid_angle "$T/sw_grid.csv" 'L1 = -23.35 is not allowed (allowed: -30 .. -20 on the 0.1 deg grid)'
sc_case fifteen_columns "$T/sw_15.csv" 'more than 14 values (allowed: the 14 columns b1,'
sc_case nul_byte "$T/sw_nul.csv" 'NUL byte'
sc_case fifo "$T/sw_fifo.csv" 'FIFO'

# ---- no silent cut: long arguments and lines are read whole or refused ----
long_r4="-29,-16,13.7,27,-26.5,-13.6,8.39,$(printf '0%.0s' $(seq 1 250))23"   # R4 = 23 after 250 zeros
$SO dlc --angles "$long_r4" --pop 4 --max-gen 1 --seed 2 --threads 1 --quiet --out "$T/dl" > "$T/out" 2> "$T/err"; rc=$?
if grep -q '^angles_deg=-29.000,-16.000,13.700,27.000,-26.500,-13.600,8.390,23.000$' "$T/out"; then pass dlc_angles_read_whole
else fail dlc_angles_read_whole "exit $rc: $(grep '^angles_deg=' "$T/out") $(errof "$T/err")"; fi
long_b1="0.5,0$(printf '0%.0s' $(seq 1 520)).7"   # 0.5 and 0.7 (a leading zero run of 520)
$SO sweep --b1 "$long_b1" --pop 4 --max-gen 1 --threads 1 --quiet --out "$T/sw" > "$T/out" 2> "$T/err"; rc=$?
if grep -q '^b1_0.70_radius_mm=' "$T/out" && grep -q '^b1_0.50_radius_mm=' "$T/out"; then pass sweep_b1_read_whole
else fail sweep_b1_read_whole "exit $rc: $(grep -c '^b1_' "$T/out") b1 lines: $(errof "$T/err")"; fi
{ printf '# %s' "$(printf 'x%.0s' $(seq 1 1030))"; printf 'max_delta = 3\n'; } > "$T/long.node"
$SD --can mem --cycles 1 --node-config "$T/long.node" > "$T/out" 2> "$T/err"; rc=$?
if [ $rc -ne 0 ] && grep -q 'longer than' "$T/err"; then pass node_config_long_line_refused
else fail node_config_long_line_refused "exit $rc: $(errof "$T/err")"; fi
# a .cfg with a NUL byte: what follows it used to be ignored
printf 'format = multisteer-maxangles 1\naxles = 4\nL1 = -27\nL2 = -13.7\nL3 = 13.7\nL4 = 27\nR1 = -23\nR2 = -8.39\nR3 = 8.39\nR4 = 23\n\0L1 = -5\n' > "$T/nul.cfg"
$SS turn --config "$T/nul.cfg" $short_turn > "$T/out" 2> "$T/err"; rc=$?
if [ $rc -eq 2 ] && grep -q 'NUL byte' "$T/err"; then pass cfg_nul_byte_refused
else fail cfg_nul_byte_refused "exit $rc: $(errof "$T/err")"; fi
# --out longer than 1023 characters: created (up to the path limit) or refused clearly
lo="$T/$(printf 'd%.0s' $(seq 1 200))/$(printf 'e%.0s' $(seq 1 200))/$(printf 'f%.0s' $(seq 1 200))/$(printf 'g%.0s' $(seq 1 200))/$(printf 'h%.0s' $(seq 1 200))/x"
$SO $SPH --max-gen 1 --out "$lo" > "$T/out" 2> "$T/err"; rc=$?
if [ $rc -eq 0 ] && [ -f "$lo/generations.csv" ]; then pass long_out_works
else fail long_out_works "exit $rc: $(errof "$T/err")"; fi
lo2="$lo$(printf '/%s' $(seq 1000 1800))"
$SO $SPH --max-gen 1 --out "$lo2" > "$T/out" 2> "$T/err"; rc=$?
if [ $rc -ne 0 ] && grep -q 'too long' "$T/err" && ! grep -q 'Success' "$T/err"; then pass too_long_out_named
else fail too_long_out_named "exit $rc: $(errof "$T/err" | tail -c 200)"; fi

# ---- one number grammar: no hex anywhere ----
$SS turn --speed 0x10 > "$T/out" 2> "$T/err"; rc=$?
if [ $rc -eq 2 ] && grep -q 'speed' "$T/err"; then pass hex_option_refused
else fail hex_option_refused "exit $rc: $(errof "$T/err")"; fi
sed 's/^mass_kg = 24500/mass_kg = 0x5fb4/' data/ref8x8.veh > "$T/hex.veh"
$SS turn --vehicle "$T/hex.veh" $short_turn > "$T/out" 2> "$T/err"; rc=$?
if [ $rc -eq 2 ] && grep -q "mass_kg = '0x5fb4' is not a number" "$T/err"; then pass hex_in_vehicle_file_refused
else fail hex_in_vehicle_file_refused "exit $rc: $(errof "$T/err")"; fi
$SO turn --bias 0x1p-1 --pop 4 --max-gen 1 --early-stop --threads 1 --quiet --out "$T/hexb" > "$T/out" 2> "$T/err"; rc=$?
if [ $rc -eq 2 ] && grep -q "bias = '0x1p-1'" "$T/err" && ! grep -q '^bias=' "$T/out"; then pass hex_float_steeropt_refused
else fail hex_float_steeropt_refused "exit $rc: $(grep '^bias=' "$T/out") $(errof "$T/err")"; fi
$SD --can mem --cycles 1 --period-us 0x2710 > "$T/out" 2> "$T/err"; rc=$?
if [ $rc -eq 2 ]; then pass hex_steerd_option_refused; else fail hex_steerd_option_refused "exit $rc"; fi

# ---- duplicate keys, NaN/inf coefficients, absurd geometry, the 4 MiB limit ----
sed 's/^file = \(.*\)/file = \1\nfile = \1/' data/ref8x8.veh > "$T/dupfile.veh"
$SS turn --vehicle "$T/dupfile.veh" $short_turn > "$T/out" 2> "$T/err"; rc=$?
if [ $rc -eq 2 ] && grep -q 'given twice' "$T/err"; then pass duplicate_key_vehicle_refused
else fail duplicate_key_vehicle_refused "exit $rc: $(errof "$T/err")"; fi
awk '{print} /^FILE_TYPE/{print}' data/ref8x8.tir > "$T/dup.tir"
$SS turn --tire "$T/dup.tir" $short_turn > "$T/out" 2> "$T/err"; rc=$?
if [ $rc -eq 2 ] && grep -q 'FILE_TYPE given twice' "$T/err"; then pass duplicate_key_tire_refused
else fail duplicate_key_tire_refused "exit $rc: $(errof "$T/err")"; fi
sed 's/^PDY1 .*/PDY1 = inf/' data/ref8x8.tir > "$T/inf.tir"
$SS turn --tire "$T/inf.tir" $short_turn > "$T/out" 2> "$T/err"; rc=$?
if [ $rc -eq 2 ] && grep -q "PDY1 = 'inf' is not a number" "$T/err"; then pass inf_coefficient_named
else fail inf_coefficient_named "exit $rc: $(errof "$T/err")"; fi
sed 's/^LKY .*/LKY = nan/' data/ref8x8.tir > "$T/nan.tir"
$SS turn --tire "$T/nan.tir" $short_turn > "$T/out" 2> "$T/err"; rc=$?
if [ $rc -eq 2 ] && grep -q "LKY = 'nan' is not a number" "$T/err"; then pass nan_coefficient_named
else fail nan_coefficient_named "exit $rc: $(errof "$T/err")"; fi
sed 's/^body_width_m = 2.5/body_width_m = 1e-300/' data/ref8x8.veh > "$T/bw.veh"
$SS dlc --vehicle "$T/bw.veh" > "$T/out" 2> "$T/err"; rc=$?
if [ $rc -eq 2 ] && grep -q 'body_width_m = 1e-300 is out of range (allowed: 0.3 .. 6)' "$T/err" && ! grep -q '^passed=1' "$T/out"; then
  pass absurd_body_width_refused
else fail absurd_body_width_refused "exit $rc, $(grep '^passed=' "$T/out"): $(errof "$T/err")"; fi
sed 's/^body_front_m = 4.0/body_front_m = 1e300/' data/ref8x8.veh > "$T/bf.veh"
$SS dlc --vehicle "$T/bf.veh" > "$T/out" 2> "$T/err"; rc=$?
if [ $rc -eq 2 ] && grep -q 'body_front_m = 1e300 is out of range' "$T/err"; then pass absurd_body_front_refused
else fail absurd_body_front_refused "exit $rc: $(errof "$T/err")"; fi
big() { # FILE BYTES: data/ref8x8.veh padded with comment lines to exactly BYTES bytes
  local f=$1 want=$2
  cp data/ref8x8.veh "$f"
  local have; have=$(stat -c %s "$f")
  /usr/bin/python3 -c "
import sys
n = $want - $have
with open('$f', 'a') as o:
    while n > 0:
        k = min(n, 100)
        o.write('#' * (k - 1) + '\n' if k > 1 else '\n')
        n -= k
"
}
big "$T/exact.veh" 4194304
big "$T/over.veh" 4194305
$SS turn --vehicle "$T/exact.veh" $short_turn > "$T/out" 2> "$T/err"; rc=$?
$SS turn --vehicle "$T/over.veh" $short_turn > "$T/out2" 2> "$T/err2"; rc2=$?
if [ "$(stat -c %s "$T/exact.veh")" -eq 4194304 ] && { [ $rc -eq 0 ] || [ $rc -eq 3 ]; } && [ $rc2 -eq 2 ] \
   && grep -q 'at most 4194304 bytes' "$T/err2"; then
  pass size_limit_4mib
else fail size_limit_4mib "exactly 4 MiB: exit $rc ($(errof "$T/err")); one byte more: exit $rc2"; fi

# ---- escape bytes are never echoed raw ----
esc=$'\e'
$SS turn --vehicle "$T/x${esc}[31mred" > "$T/out" 2> "$T/err"
$SS turn --speed "1${esc}[2J" >> "$T/out" 2>> "$T/err"
printf '[vehicle]\nn_axles = 4\nmass_kg = 1\033[2J\n' > "$T/esc.veh"
$SS turn --vehicle "$T/esc.veh" >> "$T/out" 2>> "$T/err"
if ! grep -q "$esc" "$T/err" && [ "$(grep -c '\\x1b' "$T/err")" -ge 2 ]; then pass escapes_not_echoed
else fail escapes_not_echoed "$(grep -c "$esc" "$T/err") lines carry a raw ESC: $(sed "s/$esc/<ESC>/g" "$T/err" | head -c 300)"; fi

# ---- validated before the expensive part (sweep: --mutation-rate 8 fits the turn's 8 genes, not the
# 7 of a lane change with b1 fixed) ----
bad_cfg="-16,-29,13.7,27,-26.5,-13.6,8.39,23"   # L1 and L2 swapped: axle 2 steers more than axle 1
timeout 120 $SO dlc --angles "$bad_cfg" --pop 4 --max-gen 2 --threads 1 --quiet --out "$T/late" > "$T/out" 2> "$T/err"; rc=$?
if [ $rc -eq 2 ] && ! grep -q '^best_fitness=' "$T/out" && grep -q 'steering configuration' "$T/err"; then
  pass dlc_config_checked_first
else fail dlc_config_checked_first "exit $rc, $(grep -E '^(best_fitness|cost_mm)=' "$T/out" | tr '\n' ' '): $(errof "$T/err")"; fi
timeout 120 $SO sweep --b1 0.5 --dlc-gens 2 --dlc-b1 3.25 --mutation-rate 8 --pop 4 --max-gen 1 --threads 1 --out "$T/late2" > "$T/out" 2> "$T/err"; rc=$?
if [ $rc -eq 2 ] && ! grep -q '^b1=' "$T/err" && grep -q 'lane-change GA' "$T/err"; then pass sweep_checked_first
else fail sweep_checked_first "exit $rc: $(errof "$T/err")"; fi

# ---- the turn at speed: the documented bounds, and a spin-out reported as such ----
for v in 1.8 20 162; do
  $SS turn --speed $v > "$T/out" 2> "$T/err"; rc=$?
  if [ $rc -eq 3 ] && grep -q '^steady=0$' "$T/out" && grep -q '^lost_at_s=' "$T/out" && grep -q '^lost_reason=' "$T/out"; then
    pass "turn_at_${v}_kmh_reported_not_steady"
  else fail "turn_at_${v}_kmh_reported_not_steady" "exit $rc: $(grep -E '^(steady|lost_.*)=' "$T/out" | tr '\n' ' ') $(errof "$T/err")"; fi
done
# the recalibrated reference 8x8 (CoG 1.60 m) tips over at full lock before it spins; the first
# calibration's lower, softer vehicle (CoG 1.1751 m, 608 400 N m/rad, LKY 0.9203) spins out
$SS turn --speed 25 > "$T/out" 2> "$T/err"
if grep -q '^lost_reason=rollover' "$T/out"; then pass turn_rollover_named
else fail turn_rollover_named "$(grep -E '^lost_.*=' "$T/out" | tr '\n' ' ') $(errof "$T/err")"; fi
mkdir -p "$T/low"
sed -e 's/^cog_height_m = .*/cog_height_m = 1.1751/' -e 's/^roll_stiffness_nm_per_rad = .*/roll_stiffness_nm_per_rad = 608400/' \
  data/ref8x8.veh > "$T/low/low.veh"
sed 's/^LKY *= *[0-9.]*/LKY = 0.9203/' data/ref8x8.tir > "$T/low/ref8x8.tir"
$SS turn --vehicle "$T/low/low.veh" --speed 25 > "$T/out" 2> "$T/err"
if grep -q '^lost_reason=spin-out' "$T/out"; then pass turn_spin_out_named
else fail turn_spin_out_named "$(grep -E '^lost_.*=' "$T/out" | tr '\n' ' ') $(errof "$T/err")"; fi
