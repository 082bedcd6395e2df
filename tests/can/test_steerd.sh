#!/bin/bash
# build/steerd end to end without kernel CAN: options, errors, the in-memory
# bus mode (--can mem), the log, the summary, a clean stop on SIGTERM, and the
# steering-configuration file (--config, shared with steersim and steerplant).
# Real SocketCAN runs are in the HIL tests (tests/hil/).
set -u
SD=${SD:-build/steerd}
tmp=$(mktemp -d) || exit 2
trap 'rm -rf "$tmp"' EXIT
pass() { echo "PASS steerd_$1"; }
fail() { echo "FAIL steerd_$1: $2"; }
kv() { sed -n "s/^$1=//p" "$2" | head -1; }

if [ ! -x "$SD" ]; then echo "FAIL steerd_built: $SD missing (make build/steerd)"; exit 1; fi

"$SD" --help > "$tmp/help" 2>&1; rc=$?
if [ $rc -eq 0 ] && grep -q -- '--can IFACE' "$tmp/help" && grep -q -- '--trigger' "$tmp/help"; then pass help
else fail help "rc=$rc"; fi

usage_case() { # name, expected text, args...
  n=$1; want=$2; shift 2
  "$SD" "$@" > "$tmp/u.out" 2> "$tmp/u.err"; rc=$?
  if [ $rc -eq 2 ] && grep -q -- "$want" "$tmp/u.err"; then pass "usage_$n"
  else fail "usage_$n" "rc=$rc, stderr: $(head -c 200 "$tmp/u.err")"; fi
}
usage_case period "--period-us = '999' is not allowed (allowed: an integer in 1000 .. 1000000)" --can mem --period-us 999
usage_case trigger "--trigger = 'sometimes' is not allowed (allowed: period, rx)" --can mem --trigger sometimes
usage_case no_can "--can IFACE is required"
usage_case unknown "unknown option '--frobnicate'" --can mem --frobnicate 1

# An interface that cannot be opened: no AF_CAN in this kernel, or no such
# device where there is one.  Either way: a message naming it, exit 1.
timeout 20 "$SD" --can msnosuch0 --cycles 1 --no-rt > "$tmp/o" 2> "$tmp/e"; rc=$?
if [ $rc -eq 1 ] && grep -q "cannot open CAN interface 'msnosuch0'" "$tmp/e"; then pass open_error
else fail open_error "rc=$rc, stderr: $(head -c 300 "$tmp/e")"; fi

# Period mode on the in-memory bus: counts and the log.
"$SD" --can mem --cycles 50 --no-rt --period-us 2000 --log "$tmp/cmd.log" > "$tmp/p.out" 2> "$tmp/p.err"; rc=$?
steps=$(kv steps "$tmp/p.out"); dok=$(kv demand_ok "$tmp/p.out"); tx=$(kv tx_frames "$tmp/p.out")
hb=$(( (50 * 2000 + 99999) / 100000 ))
if [ $rc -eq 0 ] && [ "$steps" = 50 ] && [ "$dok" = 50 ] && [ "$(kv demand_wrong_crc "$tmp/p.out")" = 0 ] \
   && [ "$tx" -ge $((50 * 5 + 1)) ] && [ "$tx" -le $((50 * 5 + hb + 1)) ]; then pass period_mem
else fail period_mem "rc=$rc steps=$steps demand_ok=$dok tx_frames=$tx"; fi
for k in rx_frames tx_frames tx_failed demand_wrong_crc demand_repeated demand_lost_frames demand_wrong_sequence \
         demand_stale_events speed_wrong_crc overruns latency_median_us latency_p99_us latency_max_us rss_kb; do
  grep -q "^$k=" "$tmp/p.out" || { fail summary_keys "no $k= line"; k=; break; }
done
[ -n "$k" ] && pass summary_keys

# Log: one line per wheel command (4 axles x 50 steps); every frame's bytes
# carry the logged raw angles (bytes 2-4 little-endian, 24-bit signed).
lines=$(wc -l < "$tmp/cmd.log" 2>/dev/null || echo 0)
bad=0
while read -r line; do
  raw=$(echo "$line" | sed -n 's/.* left_raw=\(-\{0,1\}[0-9]*\) .*/\1/p')
  hex=$(echo "$line" | sed -n 's/.*frame=[0-9A-F]*#\([0-9A-F]*\)$/\1/p')
  v=$(( 16#${hex:8:2}${hex:6:2}${hex:4:2} )); [ $v -ge 8388608 ] && v=$((v - 16777216))
  [ "$v" = "$raw" ] || bad=$((bad + 1))
done < "$tmp/cmd.log"
if [ "$lines" = 200 ] && [ $bad -eq 0 ] && ! ls "$tmp"/cmd.log.tmp* > /dev/null 2>&1; then pass log
else fail log "lines=$lines (want 200), mismatching frames=$bad"; fi

# Lockstep mode: one step per demand frame, no watchdog steps while fed.
"$SD" --can mem --trigger rx --cycles 300 --no-rt > "$tmp/r.out" 2>&1; rc=$?
if [ $rc -eq 0 ] && [ "$(kv steps "$tmp/r.out")" = 300 ] && [ "$(kv demand_ok "$tmp/r.out")" = 300 ] \
   && [ "$(kv watchdog_steps "$tmp/r.out")" = 0 ]; then pass rx_mem
else fail rx_mem "rc=$rc $(grep -E '^(steps|demand_ok|watchdog_steps)=' "$tmp/r.out" | tr '\n' ' ')"; fi

# SIGTERM: clean stop, summary, log renamed into place.
"$SD" --can mem --no-rt --log "$tmp/t.log" > "$tmp/t.out" 2>&1 &
pid=$!
for _ in $(seq 50); do ls "$tmp"/t.log.tmp* > /dev/null 2>&1 && break; sleep 0.1; done
sleep 0.3
kill -TERM $pid; wait $pid; rc=$?
if [ $rc -eq 0 ] && [ "$(kv steps "$tmp/t.out")" -gt 0 ] 2>/dev/null && [ -s "$tmp/t.log" ] && ! ls "$tmp"/t.log.tmp* > /dev/null 2>&1; then
  pass sigterm
else fail sigterm "rc=$rc steps=$(kv steps "$tmp/t.out")"; fi

# steerd links the steering configuration, not a maneuver or a vehicle model.
if command -v nm > /dev/null 2>&1; then
  syms=$(nm "$SD" | grep -E ' [TtDdRrBb] (ms_turn|ms_dlc|ms_maneuver|ms_model|ms_vehicle|ms_bicycle|ms_tire|ms_trace|ms_course|ms_lanefn)' | awk '{print $3}' | tr '\n' ' ')
  if [ -z "$syms" ] && nm "$SD" | grep -q ' T ms_steercfg_apply$'; then pass links_no_maneuver
  else fail links_no_maneuver "maneuver or model symbols in $SD: $syms"; fi
else
  echo "SKIPPED steerd_links_no_maneuver: nm (binutils) not installed"
fi

# Node configuration files (--node-config: the node's own key = value settings).
printf 'max_angles_mdeg = -27000,-13700,13700,27000, -23000,-8390,8390,23000\ndemand_timeout_us = 80000 # ms\n' > "$tmp/ok.cfg"
"$SD" --can mem --cycles 5 --no-rt --node-config "$tmp/ok.cfg" > "$tmp/c.out" 2>&1; rc=$?
if [ $rc -eq 0 ] && [ "$(kv steps "$tmp/c.out")" = 5 ]; then pass node_config_ok; else fail node_config_ok "rc=$rc"; fi
printf '# comment\nspeed_timeout_us = 50000\nmax_detla = 3\n' > "$tmp/bad.cfg"
usage_case node_config_key "bad.cfg:3: max_detla: unknown key" --can mem --node-config "$tmp/bad.cfg"
printf 'max_delta = 16\n' > "$tmp/bad2.cfg"
usage_case node_config_range "bad2.cfg:1: max_delta: '16' is not an integer in \[1, 15\]" --can mem --node-config "$tmp/bad2.cfg"
printf 'max_angles_mdeg = -27000,-13700,13700,27000\n' > "$tmp/bad3.cfg"
usage_case node_config_count "4 values given, 8 expected" --can mem --node-config "$tmp/bad3.cfg"
printf 'max_angles_mdeg = -85000,-13700,13700,27000, -23000,-8390,8390,23000\n' > "$tmp/bad4.cfg"
usage_case node_config_mech "axle\[0\].max_inner_rad: .*85.000 deg" --can mem --node-config "$tmp/bad4.cfg"
usage_case node_config_missing "--node-config: $tmp/nosuch.cfg: cannot open" --can mem --node-config "$tmp/nosuch.cfg"
# The steering strategy: by name (--strategy) or in the node settings (aws_* keys); the summary names it.
"$SD" --can mem --cycles 5 --no-rt --strategy phase > "$tmp/s.out" 2>&1; rc=$?
if [ $rc -eq 0 ] && [ "$(kv aws_strategy "$tmp/s.out")" = phase ] && [ "$(kv aws_inphase_gain "$tmp/s.out")" = 0.250000 ]; then
  pass strategy_option; else fail strategy_option "rc=$rc $(grep aws_ "$tmp/s.out" | tr '\n' ' ')"; fi
"$SD" --can mem --cycles 5 --no-rt > "$tmp/s0.out" 2>&1
[ "$(kv aws_strategy "$tmp/s0.out")" = fade ] && pass strategy_default || fail strategy_default "$(grep aws_ "$tmp/s0.out" | tr '\n' ' ')"
printf 'aws_strategy = fade\naws_fade_start_kmh = 10\naws_fade_end_kmh = 25.5\n' > "$tmp/aws.cfg"
"$SD" --can mem --cycles 5 --no-rt --node-config "$tmp/aws.cfg" > "$tmp/s1.out" 2>&1; rc=$?
if [ $rc -eq 0 ] && [ "$(kv aws_strategy "$tmp/s1.out")" = custom ] && [ "$(kv aws_fade_end_kmh "$tmp/s1.out")" = 25.500 ]; then
  pass strategy_node_config; else fail strategy_node_config "rc=$rc $(grep aws_ "$tmp/s1.out" | tr '\n' ' ')"; fi
usage_case strategy_name "--strategy = 'sideways' is not allowed (allowed: fade, fade-low, fade-high, phase, locked)" \
  --can mem --strategy sideways
usage_case strategy_and_node_config "give --strategy or --node-config, not both" --can mem --strategy locked \
  --node-config "$tmp/aws.cfg"
printf 'aws_strategy = phase\naws_inphase_start_kmh = 30\n' > "$tmp/aws_bad.cfg"
usage_case strategy_node_config_bad "aws_bad.cfg:2: aws_inphase_start_kmh: the schedule is not allowed" \
  --can mem --node-config "$tmp/aws_bad.cfg"

# Steering-configuration files (--config: the multisteer-maxangles file that
# steeropt writes as best.cfg and steersim/steerplant read).  The stimulus of
# --can mem reaches a full-lock left demand (100 %, Ackermann map, 10 km/h) at
# seq 200; with --trigger rx the core's step is 10 ms, so the rate limit lets
# the wheels reach the file's angles by then: at that step every wheel's
# command must equal its maximum angle (ISO signs: the thesis sign negated).
cat > "$tmp/best.cfg" <<EOC
# as steeropt turn --out writes it
format = multisteer-maxangles 1
axles = 4
L1 = -25.5
L2 = -12.25
L3 = 11.0
L4 = 24.0
R1 = -21.0
R2 = -9.5
R3 = 7.75
R4 = 20.0
x_fitness = 1.0
EOC
full_lock() { # log -> "axle left_deg right_deg" of the full-lock step, one line per axle
  sed -n 's/.* seq=200 axle=\([0-9]\) .* left_rad=\([-0-9.]*\) right_rad=\([-0-9.]*\) .*/\1 \2 \3/p' "$1" |
    head -4 | awk '{ printf "%d %.4f %.4f\n", $1, $2 * 57.29577951308232, $3 * 57.29577951308232 }'
}
want_lock() { # cfg -> the same lines from the file's L/R values
  awk -F' *= *' '$1 ~ /^[LR][1-4]$/ { v[$1] = $2 }
       END { for (k = 1; k <= 4; k++) printf "%d %.4f %.4f\n", k, -v["L" k], -v["R" k] }' "$1"
}
"$SD" --can mem --trigger rx --cycles 250 --no-rt --config "$tmp/best.cfg" --log "$tmp/cfg.log" > "$tmp/cfg.out" 2> "$tmp/cfg.err"; rc=$?
got=$(full_lock "$tmp/cfg.log"); want=$(want_lock "$tmp/best.cfg")
if [ $rc -eq 0 ] && [ "$(kv steps "$tmp/cfg.out")" = 250 ] && [ "$(kv safe_steps "$tmp/cfg.out")" = 0 ] \
   && [ "$(echo "$got" | wc -l)" = 4 ] && [ "$got" = "$want" ]; then pass config_full_lock
else fail config_full_lock "rc=$rc, full-lock commands '$(echo $got)', file '$(echo $want)', $(head -c 200 "$tmp/cfg.err")"; fi
# The default (original) configuration gives other angles at that step: the file was used.
"$SD" --can mem --trigger rx --cycles 250 --no-rt --log "$tmp/orig.log" > /dev/null 2>&1
if [ -n "$(full_lock "$tmp/orig.log")" ] && [ "$(full_lock "$tmp/orig.log")" != "$got" ]; then pass config_differs_from_default
else fail config_differs_from_default "the default run commands the same full lock: '$(echo $got)'"; fi
# --angles (deg, thesis signs) and max_angles_mdeg in --node-config give the
# same commands as the file, step for step.
"$SD" --can mem --trigger rx --cycles 250 --no-rt --angles -25.5,-12.25,11,24,-21,-9.5,7.75,20 --log "$tmp/ang.log" > /dev/null 2>&1; r1=$?
printf 'max_angles_mdeg = -25500,-12250,11000,24000,-21000,-9500,7750,20000\n' > "$tmp/mdeg.cfg"
"$SD" --can mem --trigger rx --cycles 250 --no-rt --node-config "$tmp/mdeg.cfg" --log "$tmp/mdeg.log" > /dev/null 2>&1; r2=$?
strip() { sed 's/ t_us=[0-9]*//' "$1"; }
if [ $r1 -eq 0 ] && [ $r2 -eq 0 ] && [ -s "$tmp/cfg.log" ] && [ "$(strip "$tmp/cfg.log")" = "$(strip "$tmp/ang.log")" ] \
   && [ "$(strip "$tmp/cfg.log")" = "$(strip "$tmp/mdeg.log")" ]; then pass config_angles_node_config_agree
else fail config_angles_node_config_agree "rc=$r1/$r2, the logs of --config, --angles and --node-config max_angles_mdeg differ"; fi
# Node settings and the angles file together: both apply.
printf 'demand_timeout_us = 80000\n' > "$tmp/node.cfg"
"$SD" --can mem --trigger rx --cycles 250 --no-rt --node-config "$tmp/node.cfg" --config "$tmp/best.cfg" --log "$tmp/both.log" > "$tmp/both.out" 2>&1; rc=$?
if [ $rc -eq 0 ] && [ "$(full_lock "$tmp/both.log")" = "$want" ]; then pass config_with_node_config
else fail config_with_node_config "rc=$rc $(head -c 200 "$tmp/both.out")"; fi
# Errors: exit 2 and a message naming the option, line, key and value (as steersim's).
usage_case config_and_node_angles "--config and max_angles_mdeg in --node-config $tmp/mdeg.cfg" \
  --can mem --config "$tmp/best.cfg" --node-config "$tmp/mdeg.cfg"
usage_case angles_and_node_angles "--angles and max_angles_mdeg in --node-config" \
  --can mem --angles -25.5,-12.25,11,24,-21,-9.5,7.75,20 --node-config "$tmp/mdeg.cfg"
usage_case config_and_angles "give --angles or --config, not both" \
  --can mem --config "$tmp/best.cfg" --angles -25.5,-12.25,11,24,-21,-9.5,7.75,20
usage_case config_old_format "--config: .*ok.cfg:1: unknown key 'max_angles_mdeg'" --can mem --config "$tmp/ok.cfg"
grep -q -- "--node-config" "$tmp/u.err" && pass config_old_format_hint || fail config_old_format_hint "no pointer to --node-config"
sed 's/^R3 = 7.75/R3 = 7.75.1/' "$tmp/best.cfg" > "$tmp/badval.cfg"
usage_case config_value "--config: .*badval.cfg:10: R3 = .7.75.1" --can mem --config "$tmp/badval.cfg"
usage_case config_missing "--config: .*nosuch.cfg" --can mem --config "$tmp/nosuch.cfg"
sed 's/^L1 = -25.5/L1 = -85.0/' "$tmp/best.cfg" > "$tmp/mech.cfg"
usage_case config_mech "axle\[0\].max_inner_rad: .*85.000 deg" --can mem --config "$tmp/mech.cfg"
usage_case angles_count "--angles has 2 values, the vehicle needs 8" --can mem --angles 1,2
usage_case angles_value "--angles = '1,2,x'" --can mem --angles 1,2,x

# steerplant reads the same file: --config gives the same run as --angles with its values.
SP=${SP:-build/steerplant}
if [ -x "$SP" ]; then
  popt="turn --mode local --duration 12 --window 8 --ramp 4"
  "$SP" $popt --config "$tmp/best.cfg" > "$tmp/pc.out" 2> "$tmp/pc.err"; r1=$?
  "$SP" $popt --angles -25.5,-12.25,11,24,-21,-9.5,7.75,20 > "$tmp/pa.out" 2>&1; r2=$?
  "$SP" $popt > "$tmp/po.out" 2>&1
  nowall() { grep -v -e '^plant_wall' -e '^plant_steps_per_s' "$1"; }
  if [ $r1 -eq 0 ] && [ $r2 -eq 0 ] && [ -n "$(kv radius_mm "$tmp/pc.out")" ] \
     && [ "$(nowall "$tmp/pc.out")" = "$(nowall "$tmp/pa.out")" ] \
     && [ "$(kv radius_mm "$tmp/pc.out")" != "$(kv radius_mm "$tmp/po.out")" ]; then pass steerplant_config
  else fail steerplant_config "rc=$r1/$r2 radius_mm config=$(kv radius_mm "$tmp/pc.out") angles=$(kv radius_mm "$tmp/pa.out") default=$(kv radius_mm "$tmp/po.out") $(head -c 200 "$tmp/pc.err")"; fi
  "$SP" turn --mode local --config "$tmp/best.cfg" --angles 1,2,3,4,5,6,7,8 > /dev/null 2> "$tmp/pe.err"; rc=$?
  if [ $rc -eq 2 ] && grep -q "give --angles or --config, not both" "$tmp/pe.err"; then pass steerplant_config_and_angles
  else fail steerplant_config_and_angles "rc=$rc $(head -c 200 "$tmp/pe.err")"; fi
  "$SP" turn --mode local --config "$tmp/ok.cfg" > /dev/null 2> "$tmp/pe.err"; rc=$?
  if [ $rc -eq 2 ] && grep -q "steerplant: --config: .*ok.cfg:1: unknown key 'max_angles_mdeg'" "$tmp/pe.err"; then pass steerplant_config_error
  else fail steerplant_config_error "rc=$rc $(head -c 200 "$tmp/pe.err")"; fi
else
  echo "SKIPPED steerd_steerplant_config: $SP not built (make build/steerplant)"
fi

# The same loop under ASan + UBSan, when `make test` has built that variant.
A=build/asan/steerd
if [ -x "$A" ] && [ "$SD" != "$A" ]; then
  ASAN_OPTIONS=detect_leaks=1 "$A" --can mem --trigger rx --cycles 300 --no-rt > "$tmp/a1" 2>&1; r1=$?
  ASAN_OPTIONS=detect_leaks=1 "$A" --can mem --cycles 20 --period-us 1000 --no-rt --log "$tmp/a.log" > "$tmp/a2" 2>&1; r2=$?
  if [ $r1 -eq 0 ] && [ $r2 -eq 0 ] && [ "$(kv steps "$tmp/a1")" = 300 ]; then pass asan_run
  else fail asan_run "rc=$r1/$r2: $(grep -m3 -E 'ERROR|runtime error' "$tmp/a1" "$tmp/a2")"; fi
else
  echo "SKIPPED steerd_asan_run: $A not built (make test builds it)"
fi
exit 0
