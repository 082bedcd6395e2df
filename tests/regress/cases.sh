# tests/regress/cases.sh - the recorded cases (sourced by regress.sh; see there).
# One `run` line per case: NAME, extra lines to drop (ERE or -), files to
# checksum (or -), --, the command.  @D is the case's output directory.
# Cases: the README's commands (steersim turn / bicycle / dlc / slc, the six
# Table 4.4 runs of steeropt, the main job), short runs of every other
# steeropt subcommand, the HIL plant's figures (steerplant --mode local: the
# in-process twin that the vcan HIL test requires the lockstep loop to equal
# byte for byte), steerd on the in-memory bus, and every program's --help.

S=$B/steersim
O=$B/steeropt
P=$B/steerplant
SD=$B/steerd
ORIG=-27,-13.7,13.7,27,-23,-8.39,8.39,23
README_DLC=3.033092,2.686204,3.219372,3.141237,3.105708,4.736632,3.321432,5.189547

# ---- --help of every program and subcommand
run help_steersim - - -- $S --help
for c in turn dlc slc; do run help_steersim_$c - - -- $S $c --help; done
run help_steeropt - - -- $O --help
for c in turn dlc calibrate sweep strategies front merge sphere axles; do run help_steeropt_$c - - -- $O $c --help; done
run help_steerd - - -- $SD --help
run help_steerplant - - -- $P --help
run help_ms_dbcgen - - -- $B/ms_dbcgen --help

# ---- steersim (README "Using the tools", "Vehicle models and the steady turn")
run steersim_turn - - -- $S turn
run steersim_turn_files - '@D/turn.csv @D/turn.svg' -- $S turn --angles $ORIG --svg @D/turn.svg --csv @D/turn.csv
run steersim_turn_bicycle - - -- $S turn --model bicycle
run steersim_turn_early_stop - - -- $S turn --early-stop
run steersim_turn_dt - - -- $S turn --dt 0.002 --steer-period-ms 7 --speed 12 --duration 40 --window 20
run steersim_turn_config - - -- $S turn --config tests/regress/run1_best.cfg
run steersim_dlc - - -- $S dlc
run steersim_dlc_readme - '@D/dlc.csv @D/dlc.svg' -- $S dlc --params $README_DLC --svg @D/dlc.svg --csv @D/dlc.csv --csv-interval 0.05
run steersim_dlc_track_bicycle - - -- $S dlc --lane-basis track --model bicycle --angles -29,-16,13.7,27,-26.5,-13.6,8.39,23
run steersim_slc - '@D/slc.csv' -- $S slc --csv @D/slc.csv --csv-interval 0.1
run steersim_dlc_short - - -- $S dlc --duration 3 --speed 60 --dt 0.002 --steer-period-ms 4 --start 30

# ---- steeropt: the six runs of Table 4.4 (the main job `make run` is run 5)
OPT_FILES='@D/best.cfg @D/checkpoint.txt @D/generations.csv @D/fitness.svg @D/turn.svg @D/turn.csv'
for r in 1 2 3 4 5 6; do
  run steeropt_turn_run$r - "$OPT_FILES" -- $O turn --run $r --seed 1 --threads 2 --quiet --out @D
done
# the other subcommands, short
run steeropt_turn_penalty - '@D/best.cfg @D/generations.csv' -- $O turn --fitness penalty --pop 8 --max-gen 3 --early-stop --threads 2 --quiet --out @D
run steeropt_dlc - '@D/best_params.txt @D/checkpoint.txt @D/generations.csv @D/dlc.svg' -- $O dlc --max-gen 3 --seed 2 --polish 0 --threads 2 --quiet --out @D
run steeropt_dlc_free - '@D/best_params.txt @D/polished_params.txt @D/generations.csv' -- $O dlc --free-b1 --gene-ranges wide --lane-basis track --polish 30 --pop 8 --max-gen 2 --config original --threads 2 --quiet --out @D
run steeropt_dlc_fixed_b1 - '@D/best_params.txt @D/checkpoint.txt' -- $O dlc --b1 3.25 --polish 0 --pop 8 --max-gen 2 --threads 2 --quiet --out @D
# (the checkpoint and vehicle= hold the vehicle file's absolute path: not recorded)
run steeropt_dlc_6x6_model '^vehicle=' '@D/best_params.txt @D/generations.csv' -- $O dlc --vehicle data/example6x6.veh --angles -27,-8,20,-23,-6,16 --start-from-model --speed 50 --pop 6 --max-gen 3 --polish 0 --seed 3 --threads 2 --quiet --out @D
# the thesis's three lane-change studies with default settings (README "The lane-change study")
DLC_FILES='@D/best_params.txt @D/polished_params.txt @D/checkpoint.txt @D/generations.csv @D/dlc.svg'
run steeropt_dlc_study_original - "$DLC_FILES" -- $O dlc --config original --threads 2 --quiet --out @D
run steeropt_dlc_study_run1 - "$DLC_FILES" -- $O dlc --config tests/regress/run1_best.cfg --threads 2 --quiet --out @D
run steeropt_dlc_study_run6 - "$DLC_FILES" -- $O dlc --config tests/regress/run6_best.cfg --threads 2 --quiet --out @D
run steeropt_calibrate - '@D/calibrated.txt @D/generations.csv' -- $O calibrate --pop 8 --max-gen 2 --polish 12 --threads 2 --quiet --out @D
run steeropt_sweep - '@D/sweep.csv @D/tradeoff.svg' -- $O sweep --b1 0.4,0.7 --pop 8 --max-gen 3 --threads 2 --quiet --out @D
run steeropt_sweep_dlcga - '@D/sweep.csv' -- $O sweep --b1 0.5 --pop 6 --max-gen 2 --dlc-gens 2 --threads 2 --quiet --out @D
run steeropt_strategies_given - '@D/strategies.csv' -- $O strategies --params $README_DLC --threads 2 --quiet --out @D
run steeropt_strategies_ga - '@D/strategies.csv' -- $O strategies --strategies fade-high,phase --pop 6 --max-gen 2 --polish 20 --threads 2 --quiet --out @D
run steersim_dlc_phase - - -- $S dlc --strategy phase
run steersim_dlc_auto - - -- $S dlc --params auto
run steersim_dlc_auto_50 - - -- $S dlc --params auto --speed 50
run steeropt_dlc_from_model - '@D/best_params.txt @D/generations.csv' -- $O dlc --start-from-model --pop 6 --max-gen 2 --polish 20 --threads 2 --quiet --out @D
run steerplant_dlc_local_phase - - -- $P dlc --mode local --strategy phase --config tests/regress/dlc_angles.cfg
run steeropt_axles - '@D/axles.csv @D/axles.svg @D/checkpoint.txt @D/generations.csv' -- $O axles --pop 6 --max-gen 2 --seed 2 --dlc-budget 200 --sens-points 3 --threads 2 --quiet --out @D
FRONT_FILES='@D/front.csv @D/front_checks.txt @D/generations.csv @D/checkpoint.txt @D/front.svg @D/hypervolume.svg @D/front_1/best.cfg @D/report.html'
run steeropt_front - "$FRONT_FILES" -- $O front --pop 8 --max-gen 3 --seed 2 --dlc-budget 200 --threads 2 --quiet --out @D --html @D/report.html
run steeropt_front_no_dlc - '@D/front.csv @D/generations.csv' -- $O front --pop 10 --max-gen 6 --seed 4 --dlc-budget 0 --threads 2 --quiet --out @D
front_merge() { # D front-options...: the study in three shards, then steeropt merge into D (its stdout)
  local d=$1 i; shift
  for i in 1 2 3; do $O front "$@" --shard $i/3 --out "$d/s$i" > /dev/null 2>&1 || return 1; done
  $O merge "$d/s3" "$d/s1" "$d/s2" --out "$d/m" --threads 2 --quiet
}
run steeropt_merge_front - '@D/m/front.csv @D/m/front_checks.txt @D/m/front_1/best.cfg' -- front_merge @D --pop 8 --max-gen 3 --seed 2 --dlc-budget 200 --threads 2 --quiet
run steeropt_sphere - '@D/generations.csv @D/checkpoint.txt' -- $O sphere --max-gen 40 --pop 12 --seed 7 --threads 2 --quiet --out @D

# ---- the HIL plant's figures (README "HIL bench on SocketCAN"; tests/hil/hil_guest.sh
# requires the lockstep loop over vcan to print exactly what --mode local prints)
run steerplant_turn_local - - -- $P turn --mode local
run steerplant_dlc_local - - -- $P dlc --mode local --config tests/regress/dlc_angles.cfg
run steerplant_slc_local - - -- $P slc --mode local --params 2.907,2.674,3.824,3.316 --speed 70
run steerplant_turn_local_angles - - -- $P turn --mode local --angles $ORIG --steer-period-ms 20 --duration 30 --window 15

# ---- steerd on the in-memory bus (--can mem): the node's counters and every
# wheel command it sent (the log without its wall-clock time stamps).  Rx
# trigger: one step per demand frame, so the run does not depend on the
# machine's timing; the lockstep node settings of the HIL test (timeouts far
# beyond any scheduling hiccup).  Heartbeats and overruns follow the wall
# clock, so tx_frames, overruns and stimulus_rx_frames are not recorded.
steerd_mem() { # LOG args...: run steerd, then drop the log's wall-clock times
  local log=$1; shift
  "$@" --log "$log"
  local rc=$?
  [ -f "$log" ] && sed -i 's/ t_us=[0-9]*//' "$log"
  return $rc
}
SD_DROP='^(tx_frames|overruns|stimulus_rx_frames)=|^  steps '
run steerd_mem_rx "$SD_DROP" '@D/cmd.log' -- steerd_mem @D/cmd.log $SD --can mem --trigger rx --no-rt --cycles 600 --node-config tests/regress/lockstep_node.cfg
run steerd_mem_rx_angles "$SD_DROP" '@D/cmd.log' -- steerd_mem @D/cmd.log $SD --can mem --trigger rx --no-rt --cycles 300 --node-config tests/regress/lockstep_node.cfg --config tests/regress/dlc_angles.cfg --period-us 5000
