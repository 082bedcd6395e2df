#!/bin/bash
# hil_guest.sh - every HIL check, run where vcan0 ($MS_VCAN) is a real SocketCAN
# interface (natively or in the vcan_vm.sh guest).  Prints the test protocol's
# PASS/FAIL lines.  Writes only below $MS_HIL_TMP.  `--list` prints the names.
#
# steerd and steerplant run as separate processes on the bus; an independent
# monitor (busmon) and candump -L record every frame of each scenario.
set -u
list="sockcan_open_bind sockcan_1000_frames_in_order sockcan_no_own_echo sockcan_exact_filter
sockcan_extended_id hil_can_utils_roundtrip
hil_turn_lockstep_runs hil_turn_lockstep_equals_local hil_turn_matches_steersim hil_turn_bus_monitor
hil_turn_candump_dbc_equals_steerd_log
hil_dlc_lockstep_equals_local hil_dlc_completes_as_steersim hil_dlc_bus_monitor
hil_faults_lockstep_counted hil_faults_bus_monitor
hil_silence_safe_state hil_silence_recovery hil_delay_detected hil_realtime_bus_monitor
hil_cansend_accepted_rejected hil_cansend_documented_session
hil_pycan_client_lockstep hil_pycan_faults_as_documented hil_canmatrix_decodes_every_frame
hil_canmatrix_equals_steerd_log"
if [ "${1:-}" = --list ]; then echo $list | tr ' ' '\n'; exit 0; fi

B=${MS_BUILD:-build}
IF=${MS_VCAN:-vcan0}
T=${MS_HIL_TMP:?MS_HIL_TMP not set: run through tests/hil/vcan_vm.sh}
STEERD=${MS_STEERD:-$B/steerd}
PLANT=$B/steerplant
SIM=$B/steersim
MON=$B/tests/hil/busmon
DEC=$B/tests/hil/dbcdecode
MK=$B/tests/hil/mkframe
DBC=data/multisteer.dbc
# Protocol timing (core/can/ms_proto.c, ms_steer_params_default): demand timeout
# 50 ms, node period 10 ms.  "Safe within two periods of the timeout" means at
# most timeout/period + 2 node cycles after the last valid demand.
TIMEOUT_MS=50
PERIOD_MS=10
MAX_SAFE_CYCLES=$((TIMEOUT_MS / PERIOD_MS + 2))
# Lockstep benches: the plant's time is virtual, so wall-clock supervision is
# set far beyond any scheduling hiccup of the (emulated) machine; otherwise
# steerd's rx-mode watchdog could insert steps of its own and the loop would
# no longer be deterministic.  The real-time scenario keeps the 50 ms defaults.
# These are the node's own settings (steerd --node-config).
cat > "$T/lockstep_node.cfg" <<EOC
demand_timeout_us = 5000000
speed_timeout_us = 5000000
EOC
# The lane change's maximum angles as a bench user deploys them: a steering-
# configuration file as steeropt writes it (best.cfg, sim/ms_cfgfile.h), given
# to steerd and steerplant alike with --config (the values of ms_dlc_default_angles_mdeg).
cat > "$T/dlc_angles.cfg" <<EOC
format = multisteer-maxangles 1
axles = 4
L1 = -29.0
L2 = -16.0
L3 = 13.7
L4 = 27.0
R1 = -26.5
R2 = -13.6
R3 = 8.39
R4 = 23.0
x_source = hil_guest.sh
EOC

nfail=0
pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; nfail=$((nfail + 1)); }
check() { # name, why-if-false, test...
  local n=$1 w=$2; shift 2
  if "$@"; then pass "$n"; else fail "$n" "$w"; fi
}
kv() { sed -n "s/^$2=//p" "$1" | head -n1; }   # file key -> value
echo "hil: mode=${MS_HIL_MODE:-?} interface=$IF kernel=$(uname -r)"

# Number of CAN receive-list entries on our interface: grows when a process binds.
rx_entries() { cat /proc/net/can/rcvlist_* 2>/dev/null | grep -c " $IF " ; }
wait_bound() { # previous count; waits up to 10 s for a new socket on the interface
  local i=0
  while [ "$(rx_entries)" -le "$1" ] && [ $i -lt 100 ]; do sleep 0.1; i=$((i + 1)); done
}

# Scenario capture: candump -L and the monitor around one steerd run.
# candump writes to a local tmpfs: in the guest $T is on 9p, too slow to keep
# up with a lockstep run (the socket would overflow and frames go missing).
FAST=$T
if mkdir -p "/dev/shm/ms-hil.$$" 2> /dev/null; then FAST=/dev/shm/ms-hil.$$; fi
trap '[ "$FAST" != "$T" ] && rm -rf "$FAST"' EXIT
cap_start() { # tag [busmon args]
  local tag=$1; shift
  local n0
  cap_tag=$tag
  n0=$(rx_entries)
  candump -L -r 8388608 "$IF" > "$FAST/$tag.candump" 2> /dev/null &
  cd_pid=$!
  "$MON" --if "$IF" "$@" > "$T/$tag.mon" 2>&1 &
  mon_pid=$!
  wait_bound $((n0 + 1))
}
# Stop a background process with SIGINT (its clean exit prints its summary);
# one that does not end within 5 s is killed and its status is 137.
stop_proc() { # pid name
  local i=0
  kill -INT "$1" 2> /dev/null
  while kill -0 "$1" 2> /dev/null && [ $i -lt 50 ]; do sleep 0.1; i=$((i + 1)); done
  if kill -0 "$1" 2> /dev/null; then
    echo "hil: $2 did not stop within 5 s of SIGINT: killed"
    kill -KILL "$1" 2> /dev/null
  fi
  wait "$1" 2> /dev/null
}
cap_stop() {
  sleep 0.2
  stop_proc "$mon_pid" busmon; mon_rc=$?
  stop_proc "$cd_pid" candump
  [ "$FAST" = "$T" ] || mv "$FAST/$cap_tag.candump" "$T/$cap_tag.candump"
}
steerd_start() { # tag args...
  local tag=$1; shift
  local n0
  n0=$(rx_entries)
  "$STEERD" --can "$IF" --no-rt "$@" > "$T/$tag.steerd" 2> "$T/$tag.steerd.err" &
  sd_pid=$!
  wait_bound "$n0"
}
steerd_stop() {
  stop_proc "$sd_pid" steerd; sd_rc=$?
}
mon_ok() { # tag: no violation, every frame of steerd decoded, none missed by the monitor
  [ "$mon_rc" -eq 0 ] && [ "$(kv "$T/$1.mon" busmon_limit_violations)" = 0 ] &&
    [ "$(kv "$T/$1.mon" busmon_slew_violations)" = 0 ] && [ "$(kv "$T/$1.mon" busmon_wheel)" -gt 0 ] &&
    [ "$(kv "$T/$1.mon" busmon_wheel_bad_counter)" = 0 ]
}
mon_why() { echo "busmon rc=$mon_rc: $(grep -E 'violations|bad|first_violation|busmon_wheel=' "$T/$1.mon" | tr '\n' ' ')"; }
same_kv() { # file1 file2 key: identical printed value
  local a b
  a=$(kv "$1" "$3"); b=$(kv "$2" "$3")
  [ -n "$a" ] && [ "$a" = "$b" ]
}
# |a - b| <= tol (awk: the shell has no floating point)
near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(a != "" && b != "" && d <= t) }'; }

# ---------------------------------------------------------------------------
# 1. the raw socket layer itself
"$B/tests/hil/sockcan_smoke" "$IF" || true

# 2. can-utils see each other on this interface
candump -L "$IF" > "$T/roundtrip.log" 2>&1 &
dpid=$!
sleep 0.3
cansend "$IF" 123#DEADBEEF && cansend "$IF" 7FF#
sleep 0.3
kill $dpid 2> /dev/null; wait $dpid 2> /dev/null
check hil_can_utils_roundtrip "candump did not show the cansend frames: $(tr '\n' ' ' < "$T/roundtrip.log")" \
  eval 'grep -q " $IF 123#DEADBEEF\$" "$T/roundtrip.log" && grep -q " $IF 7FF#\$" "$T/roundtrip.log"'

for p in "$STEERD" "$PLANT" "$SIM" "$MON" "$DEC" "$MK"; do
  if [ ! -x "$p" ]; then
    for c in $(echo $list | tr ' ' '\n' | grep '^hil_' | grep -v roundtrip); do fail "$c" "$p is not built"; done
    exit 1
  fi
done

# ---------------------------------------------------------------------------
# 3. steady turn, lockstep closed loop over vcan
"$SIM" turn > "$T/turn.sim" 2> "$T/turn.sim.err"
"$PLANT" turn --mode local > "$T/turn.local" 2> "$T/turn.local.err"
cap_start turn
steerd_start turn --trigger rx --node-config "$T/lockstep_node.cfg" --log "$T/turn.steerd.log"
"$PLANT" turn --can "$IF" --mode lockstep --wait-ms 10000 > "$T/turn.plant" 2> "$T/turn.plant.err"
prc=$?
steerd_stop
cap_stop
calls=$(kv "$T/turn.plant" plant_provider_calls)
SD=$T/turn.steerd
check hil_turn_lockstep_runs "plant rc=$prc, $(tail -n 2 "$T/turn.plant.err" | tr '\n' ' ') answers=$(kv "$T/turn.plant" plant_answers)/$calls mismatches=$(kv "$T/turn.plant" plant_answer_mismatch); steerd rc=$sd_rc steps=$(kv "$SD" steps) demand_ok=$(kv "$SD" demand_ok) watchdog_steps=$(kv "$SD" watchdog_steps)" \
  eval '[ "$prc" = 0 ] && [ "${calls:-0}" -gt 0 ] && [ "$(kv "$T/turn.plant" plant_answers)" = "$calls" ] &&
        [ "$(kv "$T/turn.plant" plant_answer_mismatch)" = 0 ] && [ "$sd_rc" = 0 ] && [ "$(kv "$SD" steps)" = "$calls" ] &&
        [ "$(kv "$SD" demand_ok)" = "$calls" ] && [ "$(kv "$SD" watchdog_steps)" = 0 ]'
# The whole report, bit for bit: the CAN loop equals the in-process core with
# the bus encoding applied (determinism of lockstep).
sed -n '/^plant_mode=/q;p' "$T/turn.plant" > "$T/turn.plant.report"
sed -n '/^plant_mode=/q;p' "$T/turn.local" > "$T/turn.local.report"
check hil_turn_lockstep_equals_local "reports differ: $(diff "$T/turn.local.report" "$T/turn.plant.report" | head -n 6 | tr '\n' ' ')" \
  cmp -s "$T/turn.local.report" "$T/turn.plant.report"
# Against steersim (no bus in the loop): the only difference is the wheel
# angle's 2^-22 rad bus resolution (<= 1.2e-7 rad of rounding per wheel).  The
# radius scales with the angles: 7.3 m * 1.2e-7 / 0.47 rad ~ 0.002 mm, slip
# moves by the same 1.2e-7 rad = 7e-6 deg; tolerances 0.01 mm and 0.0001 deg
# (one unit of the last printed digit: a true difference of 1e-5 deg can still
# flip a rounded last digit) cover that.  Printed equal is reported as such.
r_sim=$(kv "$T/turn.sim" radius_mm); r_can=$(kv "$T/turn.plant" radius_mm)
s_sim=$(kv "$T/turn.sim" max_slip_deg); s_can=$(kv "$T/turn.plant" max_slip_deg)
if [ -n "$r_sim" ] && [ "$r_sim" = "$r_can" ] && [ "$s_sim" = "$s_can" ]; then
  echo "hil: turn radius_mm=$r_can max_slip_deg=$s_can: equal to steersim to the last printed digit"
fi
check hil_turn_matches_steersim "steersim radius_mm=$r_sim max_slip_deg=$s_sim, over CAN $r_can $s_can" \
  eval 'near "$r_sim" "$r_can" 0.0101 && near "$s_sim" "$s_can" 0.000101'
check hil_turn_bus_monitor "$(mon_why turn)" \
  eval 'mon_ok turn && [ "$(kv "$T/turn.mon" busmon_wheel)" = $((4 * calls)) ] && [ "$(kv "$T/turn.mon" busmon_status)" = "$calls" ]'

# candump's record, decoded with nothing but the DBC, equals steerd's log of sent commands.
"$DEC" "$DBC" "$T/turn.candump" 2> "$T/turn.dec.err" |
  awk '$2 ~ /^MS_WheelCmdAxle/ { ax = substr($2, 16); l = r = "";
         for (i = 3; i <= NF; i++) { split($i, kv, "="); if (kv[1] == "AngleLeft") l = kv[2]; if (kv[1] == "AngleRight") r = kv[2] }
         n[ax]++; printf "%d %s %.9g %.9g\n", n[ax], ax, l, r }' > "$T/turn.dbc.wheels"
bash tests/hil/steerd_log_wheels.sh "$T/turn.steerd.log" > "$T/turn.log.wheels" 2> "$T/turn.log.err"
nw=$(wc -l < "$T/turn.dbc.wheels")
check hil_turn_candump_dbc_equals_steerd_log "candump/DBC gives $nw wheel frames, steerd's log $(wc -l < "$T/turn.log.wheels"): $(diff "$T/turn.log.wheels" "$T/turn.dbc.wheels" | head -n 4 | tr '\n' ' ') $(head -c 300 "$T/turn.log.err")" \
  eval '[ "$nw" -gt 0 ] && cmp -s "$T/turn.log.wheels" "$T/turn.dbc.wheels"'

# ---------------------------------------------------------------------------
# 4. lane change, lockstep
"$SIM" dlc > "$T/dlc.sim" 2> /dev/null
"$PLANT" dlc --mode local --config "$T/dlc_angles.cfg" > "$T/dlc.local" 2> /dev/null
cap_start dlc
steerd_start dlc --trigger rx --node-config "$T/lockstep_node.cfg" --config "$T/dlc_angles.cfg"
"$PLANT" dlc --can "$IF" --mode lockstep --wait-ms 10000 --config "$T/dlc_angles.cfg" > "$T/dlc.plant" 2> "$T/dlc.plant.err"
prc=$?
steerd_stop
cap_stop
sed -n '/^plant_mode=/q;p' "$T/dlc.plant" > "$T/dlc.plant.report"
sed -n '/^plant_mode=/q;p' "$T/dlc.local" > "$T/dlc.local.report"
check hil_dlc_lockstep_equals_local "plant rc=$prc $(tail -n 2 "$T/dlc.plant.err" | tr '\n' ' '); $(diff "$T/dlc.local.report" "$T/dlc.plant.report" | head -n 6 | tr '\n' ' ')" \
  eval '[ "$prc" = 0 ] && cmp -s "$T/dlc.local.report" "$T/dlc.plant.report"'
# "Completes the course as in simulation": same verdict, the whole run simulated,
# same cost within 0.1 % + 1 mm (the cost sums 4 corners x 2000 samples of
# violations; the bus resolution moves each by micrometres).
c_sim=$(kv "$T/dlc.sim" cost); c_can=$(kv "$T/dlc.plant" cost)
tol=$(awk -v c="$c_sim" 'BEGIN { print (c < 0 ? -c : c) * 0.001 + 1 }')
check hil_dlc_completes_as_steersim "steersim passed=$(kv "$T/dlc.sim" passed) cost=$c_sim simulated_s=$(kv "$T/dlc.sim" simulated_s); over CAN passed=$(kv "$T/dlc.plant" passed) cost=$c_can simulated_s=$(kv "$T/dlc.plant" simulated_s)" \
  eval 'same_kv "$T/dlc.sim" "$T/dlc.plant" passed && same_kv "$T/dlc.sim" "$T/dlc.plant" simulated_s && near "$c_sim" "$c_can" "$tol"'
check hil_dlc_bus_monitor "$(mon_why dlc)" mon_ok dlc

# ---------------------------------------------------------------------------
# 5. every E2E fault, lockstep (deterministic counts): 8 s of the turn with 4 %
# of each fault kind on demand and speed frames.
cap_start faults
steerd_start faults --trigger rx --node-config "$T/lockstep_node.cfg"
"$PLANT" turn --can "$IF" --mode lockstep --wait-ms 10000 --duration 8 --window 4 --ramp 2 --allow-unsteady --fault-speed \
  --drop-share 0.04 --corrupt-share 0.04 --repeat-share 0.04 --skip-share 0.04 --seed 7 \
  > "$T/faults.plant" 2> "$T/faults.plant.err"
prc=$?
steerd_stop
cap_stop
P=$T/faults.plant S=$T/faults.steerd
ok=1; why="plant rc=$prc steerd rc=$sd_rc"
for s in demand speed; do
  inj_drop=$(kv "$P" inj_${s}_dropped); inj_crc=$(kv "$P" inj_${s}_corrupted)
  inj_rep=$(kv "$P" inj_${s}_repeated); inj_skip=$(kv "$P" inj_${s}_skipped)
  got_crc=$(kv "$S" ${s}_wrong_crc); got_rep=$(kv "$S" ${s}_repeated)
  got_seq=$(kv "$S" ${s}_wrong_sequence); got_lost=$(kv "$S" ${s}_lost_frames)
  # A dropped or corrupted frame consumes a counter value: the next clean
  # frame shows a gap of one (E2E OK_SOME_LOST).  A repeat is REPEATED; a skip
  # by 5 (> max_delta 2) is WRONG_SEQUENCE.
  # The last frame's gap is only seen with a next frame (gap_pending).
  want_lost=$((inj_drop + inj_crc - $(kv "$P" inj_${s}_gap_pending)))
  why="$why; $s injected drop=$inj_drop crc=$inj_crc repeat=$inj_rep skip=$inj_skip, steerd counted wrong_crc=$got_crc repeated=$got_rep wrong_sequence=$got_seq lost_frames=$got_lost"
  if ! [ "$inj_drop" -gt 0 ] || ! [ "$inj_crc" -gt 0 ] || ! [ "$inj_rep" -gt 0 ] || ! [ "$inj_skip" -gt 0 ] ||
     [ "$got_crc" != "$inj_crc" ] || [ "$got_rep" != "$inj_rep" ] || [ "$got_seq" != "$inj_skip" ] ||
     [ "$got_lost" != "$want_lost" ]; then ok=0; fi
done
# exit 3: the shortened turn is not steady (figures printed with --allow-unsteady)
echo "hil: faults: $why"
check hil_faults_lockstep_counted "$why" eval '[ $ok = 1 ] && { [ "$prc" = 0 ] || [ "$prc" = 3 ]; }'
check hil_faults_bus_monitor "$(mon_why faults)" mon_ok faults

# ---------------------------------------------------------------------------
# 6. real time: steerd on its fixed period, the plant on the wall clock; 300 ms
# of silence at t = 1 s, then from t = 2.5 s every frame 150 ms late (> timeout).
cap_start rt
steerd_start rt --period-us $((PERIOD_MS * 1000))
"$PLANT" turn --can "$IF" --mode realtime --duration 4 --window 3 --ramp 1 --allow-unsteady \
  --silence-at 1.0 --silence-ms 300 --delay-at 2.5 --delay-ms 150 > "$T/rt.plant" 2> "$T/rt.plant.err"
prc=$?
sleep 0.3
steerd_stop
cap_stop
M=$T/rt.mon
entries=$(kv "$M" busmon_safe_entries); exits=$(kv "$M" busmon_safe_exits); cyc=$(kv "$M" busmon_cycles_to_safe_max)
stale=$(kv "$T/rt.steerd" demand_stale_events)
check hil_silence_safe_state "busmon safe_entries=$entries cycles_to_safe_max=$cyc (allowed <= $MAX_SAFE_CYCLES) plant rc=$prc $(tail -n 1 "$T/rt.plant.err")" \
  eval '[ "${entries:-0}" -ge 2 ] && [ "${cyc:-99}" -le $MAX_SAFE_CYCLES ]'
# Seen by the plant while it ran (the monitor also sees the final silence after it ends):
# every safe entry (start-up, silence, delay) left again, the node active at the end.
pe=$(kv "$T/rt.plant" plant_safe_entries); px=$(kv "$T/rt.plant" plant_safe_exits)
check hil_silence_recovery "plant saw safe_entries=$pe safe_exits=$px, final node state $(kv "$T/rt.plant" plant_final_state) (1 = active)" \
  eval '[ "${px:-0}" -ge 2 ] && [ "$px" = "$pe" ] && [ "$(kv "$T/rt.plant" plant_final_state)" = 1 ]'
check hil_delay_detected "steerd demand_stale_events=$stale (want >= 2: the silence and the delay); plant delayed $(kv "$T/rt.plant" inj_demand_delayed) frames" \
  eval '[ "${stale:-0}" -ge 2 ] && [ "$(kv "$T/rt.plant" inj_demand_delayed)" -gt 0 ] && [ "$(kv "$T/rt.plant" inj_demand_silent)" -gt 0 ]'
check hil_realtime_bus_monitor "$(mon_why rt)" mon_ok rt
echo "hil: real time: safe state after at most $cyc node cycles (allowed $MAX_SAFE_CYCLES), monitor saw $entries safe entries, plant $pe entries/$px exits, steerd $stale stale events"
# Heartbeat intervals of that run, from candump's timestamps: emulated (TCG)
# timing, reported, not judged (the grid logic is checked by test_node).
awk '$3 ~ /^701#/ { t = substr($1, 2, length($1) - 2) * 1000; if (n++) print t - p; p = t }' "$T/rt.candump" |
  sort -n | awk '{ v[NR] = $1 } END { if (NR) printf "hil: heartbeat intervals in the emulated guest (TCG timing, not a measurement): n=%d min=%.1f median=%.1f max=%.1f ms (nominal 100 ms, node period 10 ms)\n", NR, v[1], v[int((NR + 1) / 2)], v[NR] }'

# ---------------------------------------------------------------------------
# 7. cansend: frames made by hand are accepted or rejected as the protocol says.
cap_start cs
steerd_start cs --trigger rx --node-config "$T/lockstep_node.cfg"
send() { cansend "$IF" "$1"; sleep 0.2; }
send "$("$MK" speed 2.7778 0)"
send "$("$MK" demand 0.5 0)"            # accepted (first frame: E2E initial)
send "$("$MK" speed 2.7778 1)"
send "$("$MK" demand 0.5 1 bad-crc)"    # wrong CRC: rejected
send "100#00"                           # wrong length: rejected
send "$("$MK" demand 0.5 1)"            # next counter: accepted
send "$("$MK" demand 0.5 1)"            # same counter again: repeated, rejected
steerd_stop
cap_stop
S=$T/cs.steerd
got="demand ok=$(kv "$S" demand_ok) wrong_crc=$(kv "$S" demand_wrong_crc) wrong_length=$(kv "$S" demand_wrong_length) repeated=$(kv "$S" demand_repeated); speed ok=$(kv "$S" speed_ok)"
check hil_cansend_accepted_rejected "$got (want ok=2 wrong_crc=1 wrong_length=1 repeated=1; speed ok=2); $(mon_why cs)" \
  eval '[ "$got" = "demand ok=2 wrong_crc=1 wrong_length=1 repeated=1; speed ok=2" ] && mon_ok cs'

# ---------------------------------------------------------------------------
# 8. The manual session of docs/can.md section 6, its lines as written (the
# node configuration, the valid frames, then the rejected ones).
doc_block() { # name -> the block's lines
  awk -v b="<!-- BEGIN $1 -->" -v e="<!-- END $1 -->" '$0 == b { on = 1; next } $0 == e { on = 0 } on' docs/can.md
}
doc_cansends() { # name -> its cansend commands, one per line, on our interface
  doc_block "$1" | sed 's/ # .*//' | tr ';' '\n' |
    sed -n "s/^ *cansend vcan0 \([0-9A-Fa-f]*#[0-9A-Fa-f]*\) *\$/cansend $IF \1/p"
}
cfgline=$(doc_block "manual cansend session" | grep '^ *printf ')
(cd "$T" && eval "$cfgline")
doc_cansends "manual cansend session" > "$T/doc.session"
doc_cansends "rejected cansend frames" > "$T/doc.rejected"
cap_start doc
steerd_start doc --node-config "$T/by_hand.cfg"
while read -r c; do $c; done < "$T/doc.session"
sleep 0.3
while read -r c; do $c; done < "$T/doc.rejected"
sleep 0.3
steerd_stop
cap_stop
S=$T/doc.steerd
got="demand ok=$(kv "$S" demand_ok) repeated=$(kv "$S" demand_repeated) wrong_crc=$(kv "$S" demand_wrong_crc) out_of_range=$(kv "$S" demand_out_of_range) wrong_length=$(kv "$S" demand_wrong_length); speed ok=$(kv "$S" speed_ok)"
# NodeState over the session: Active from the first pair on, never Safe
# again up to the last (rejected) demand frame.
"$DEC" "$DBC" "$T/doc.candump" 2> /dev/null > "$T/doc.dec"
states=$(awk '$2 == "MS_DriverDemand" { last = $1 } { l[NR] = $0 } END { for (i = 1; i <= NR; i++) { split(l[i], f, " "); if (f[2] == "MS_Status" && f[1] <= last) { for (j = 3; j in f; j++) if (f[j] ~ /^NodeState=/) { s = substr(f[j], 11); if (s == 1) act = 1; if (act && s != 1) bad++ } } } printf "active=%d safe_after_active=%d", act, bad }' "$T/doc.dec")
echo "hil: documented session: $(wc -l < "$T/doc.session") + $(wc -l < "$T/doc.rejected") cansend frames; steerd $got; $states"
check hil_cansend_documented_session "$got (want demand ok=3 repeated=1 wrong_crc=1 out_of_range=1 wrong_length=1; speed ok=3); $states (want active=1 safe_after_active=0); steerd rc=$sd_rc" \
  eval '[ "$got" = "demand ok=3 repeated=1 wrong_crc=1 out_of_range=1 wrong_length=1; speed ok=3" ] && [ "$states" = "active=1 safe_after_active=0" ] && [ "$sd_rc" = 0 ]'

# ---------------------------------------------------------------------------
# 9. A third-party client: Debian's python-can drives steerd (frames encoded by
# tests/can/msbus.py from docs/can.md), Debian's canmatrix decodes the capture
# with the DBC and it is compared with steerd's log.
PY=${MS_PYTHON:-/usr/bin/python3}
pyc="hil_pycan_client_lockstep hil_pycan_faults_as_documented hil_canmatrix_decodes_every_frame hil_canmatrix_equals_steerd_log"
# find_spec looks the modules up without importing them (an import costs ~20 s in the guest).
if ! "$PY" -c 'import importlib.util as u, sys; sys.exit(0 if u.find_spec("can") and u.find_spec("canmatrix") else 1)' 2> /dev/null; then
  for c in $pyc; do echo "SKIPPED $c: $PY cannot import can and canmatrix (apt-get install python3-can python3-canmatrix)"; done
else
  STEPS=500
  rm -f "$T/py.ready" "$T/py.go"
  "$PY" tests/hil/pyclient.py --if "$IF" --steps $STEPS --ready-file "$T/py.ready" --go-file "$T/py.go" \
    > "$T/py.client" 2> "$T/py.client.err" &
  py_pid=$!
  i=0
  while [ ! -e "$T/py.ready" ] && kill -0 $py_pid 2> /dev/null && [ $i -lt 3000 ]; do sleep 0.1; i=$((i + 1)); done
  echo "hil: python-can client ready after $((i / 10)) s (python start-up in the emulated guest)"
  cap_start py
  steerd_start py --trigger rx --node-config "$T/lockstep_node.cfg" --log "$T/py.steerd.log"
  touch "$T/py.go"
  wait $py_pid
  prc=$?
  steerd_stop
  cap_stop
  C=$T/py.client S=$T/py.steerd
  echo "hil: python-can client: $(tr '\n' ' ' < "$C")"
  check hil_pycan_client_lockstep "client rc=$prc $(tail -n 3 "$T/py.client.err" | tr '\n' ' ') $(grep -E '^pyclient_(steps|status|wheel|bad_e2e|echo_mismatch|seq_mismatch|timeouts|stale_frames)=' "$C" | tr '\n' ' '); steerd rc=$sd_rc steps=$(kv "$S" steps) watchdog_steps=$(kv "$S" watchdog_steps)" \
    eval '[ "$prc" = 0 ] && [ "$(kv "$C" pyclient_steps)" = $STEPS ] && [ "$(kv "$C" pyclient_status)" = $STEPS ] &&
          [ "$(kv "$C" pyclient_wheel)" = $((4 * STEPS)) ] && [ "$(kv "$C" pyclient_bad_e2e)" = 0 ] &&
          [ "$(kv "$C" pyclient_echo_mismatch)" = 0 ] && [ "$(kv "$C" pyclient_seq_mismatch)" = 0 ] &&
          [ "$(kv "$C" pyclient_stale_frames)" = 0 ] && [ "$(kv "$C" pyclient_timeouts)" = 0 ] &&
          [ "$sd_rc" = 0 ] && [ "$(kv "$S" steps)" = $STEPS ] && [ "$(kv "$S" watchdog_steps)" = 0 ]'
  # What docs/can.md section 3 says for each injected frame, seen by the
  # client on the bus (NodeState, FaultBits) and in steerd's counters.
  got="demand ok=$(kv "$S" demand_ok) wrong_crc=$(kv "$S" demand_wrong_crc) repeated=$(kv "$S" demand_repeated) out_of_range=$(kv "$S" demand_out_of_range) lost=$(kv "$S" demand_lost_frames) wrong_sequence=$(kv "$S" demand_wrong_sequence); speed ok=$(kv "$S" speed_ok) out_of_range=$(kv "$S" speed_out_of_range)"
  want="demand ok=$((STEPS - 4)) wrong_crc=1 repeated=1 out_of_range=2 lost=0 wrong_sequence=0; speed ok=$((STEPS - 1)) out_of_range=1"
  # FaultBits 0x400 (Overrun: a cycle missed its deadline) is a timing event of
  # the emulated guest, not a verdict on the injected frame; a slow host sets it
  # at random. It is masked here and its count printed, so this check judges only
  # the documented frame faults (the overrun path has its own unit tests).
  fb() { v=$(kv "$C" "$1"); case $v in 0x[0-9a-fA-F]*) printf '0x%03X' $((v & ~0x400)) ;; *) printf '%s' "$v" ;; esac; }
  seen="crc $(kv "$C" pyclient_demand_bad_crc_state)/$(fb pyclient_demand_bad_crc_faults) repeated $(kv "$C" pyclient_demand_repeated_state)/$(fb pyclient_demand_repeated_faults) fraction1.5 $(kv "$C" pyclient_demand_fraction_1.5_state)/$(fb pyclient_demand_fraction_1.5_faults) angle0.6 $(kv "$C" pyclient_demand_angle_0.6_state)/$(fb pyclient_demand_angle_0.6_faults) speed40 $(kv "$C" pyclient_speed_40_state)/$(fb pyclient_speed_40_faults)/$(kv "$C" pyclient_speed_40_supervision) next $(kv "$C" pyclient_after_speed_40_state)/$(fb pyclient_after_speed_40_faults)"
  # NodeState 1 Active, 2 Safe; FaultBits 0x001 DemandCrc, 0x002 DemandSequence,
  # 0x008 DemandInvalid, 0x080 SpeedInvalid; CoreStatus supervision 0x011 Safe + SpeedRange.
  seen_want="crc 1/0x001 repeated 1/0x002 fraction1.5 1/0x008 angle0.6 1/0x008 speed40 2/0x080/0x011 next 1/0x000"
  check hil_pycan_faults_as_documented "steerd $got (want $want); client saw $seen (want $seen_want; Overrun masked, steerd overruns=$(kv "$S" overruns))" \
    eval '[ "$got" = "$want" ] && [ "$seen" = "$seen_want" ]'
  "$PY" tests/hil/candump_canmatrix.py "$DBC" "$T/py.candump" "$T/py.steerd.log" > "$T/py.cm" 2> "$T/py.cm.err"
  crc=$?
  M=$T/py.cm
  echo "hil: canmatrix: $(tr '\n' ' ' < "$M")"
  check hil_canmatrix_decodes_every_frame "rc=$crc $(head -c 300 "$T/py.cm.err") $(grep -E '^cm_(frames|decoded|unknown_id|decode_errors|unparsed|bad_crc|first_decode_error|msg_MS_DriverDemand_bad_crc)=' "$M" | tr '\n' ' ')" \
    eval '[ "$crc" = 0 ] && [ "$(kv "$M" cm_frames)" -ge $((6 * STEPS)) ] && [ "$(kv "$M" cm_decoded)" = "$(kv "$M" cm_frames)" ] &&
          [ "$(kv "$M" cm_unknown_id)" = 0 ] && [ "$(kv "$M" cm_decode_errors)" = 0 ] && [ "$(kv "$M" cm_unparsed)" = 0 ] &&
          [ "$(kv "$M" cm_bad_crc)" = 1 ] && [ "$(kv "$M" cm_msg_MS_DriverDemand_bad_crc)" = 1 ]'
  check hil_canmatrix_equals_steerd_log "$(grep -E '^cm_wheel|^cm_first_mismatch' "$M" | tr '\n' ' ')" \
    eval '[ "$(kv "$M" cm_wheel_frames_log)" = $((4 * STEPS)) ] && [ "$(kv "$M" cm_wheel_frames_candump)" = $((4 * STEPS)) ] &&
          [ "$(kv "$M" cm_wheel_mismatches)" = 0 ]'
fi

[ $nfail -eq 0 ]
