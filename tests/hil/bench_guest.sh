#!/bin/bash
# bench_guest.sh - the on-vcan half of bench_hil.sh (run through vcan_vm.sh).
set -u
B=${MS_BUILD:-build}
IF=${MS_VCAN:-vcan0}
T=${MS_HIL_TMP:?run through tests/hil/vcan_vm.sh}
CYCLES=${MS_BENCH_CYCLES:-5000}
kv() { sed -n "s/^$2=//p" "$1" | head -n1; }
if [ "${MS_HIL_MODE:-vm}" = vm ]; then P=hil_guest_tcg; else P=hil_native_vcan; fi
rx_entries() { cat /proc/net/can/rcvlist_* 2>/dev/null | grep -c " $IF " ; }

# 1. steerd's real-time loop at 1 kHz on vcan (nothing else on the bus).
"$B/steerd" --can "$IF" --period-us 1000 --cycles "$CYCLES" > "$T/rt" 2> /dev/null || exit 1
echo "${P}_rt_wakeup_1khz_cycles=$CYCLES"
echo "${P}_rt_wakeup_1khz_median_us=$(kv "$T/rt" latency_median_us)"
echo "${P}_rt_wakeup_1khz_p99_us=$(kv "$T/rt" latency_p99_us)"
echo "${P}_rt_wakeup_1khz_max_us=$(kv "$T/rt" latency_max_us)"
echo "${P}_rt_wakeup_1khz_overruns=$(kv "$T/rt" overruns)"

# 2. lockstep closed loop over vcan: the 50 s steady turn (5000 model steps of
# 10 ms steering), steerd and steerplant as separate processes; median of 3.
printf 'demand_timeout_us = 5000000\nspeed_timeout_us = 5000000\n' > "$T/ls.cfg"
rates=()
for i in 1 2 3; do
  n0=$(rx_entries)
  "$B/steerd" --can "$IF" --trigger rx --node-config "$T/ls.cfg" > "$T/sd$i" 2> /dev/null &
  sd=$!
  k=0; while [ "$(rx_entries)" -le "$n0" ] && [ $k -lt 100 ]; do sleep 0.1; k=$((k + 1)); done
  "$B/steerplant" turn --can "$IF" --mode lockstep > "$T/pl$i" 2> /dev/null || { kill $sd; exit 1; }
  kill -INT $sd; wait $sd
  rates+=( "$(kv "$T/pl$i" plant_steps_per_s)" )
done
med=$(printf '%s\n' "${rates[@]}" | sort -n | sed -n 2p)
echo "${P}_lockstep_steps_per_s_median=$med"
echo "${P}_lockstep_steps_per_s_runs=$(IFS=,; echo "${rates[*]}")"
echo "${P}_steerd_rss_kb=$(kv "$T/sd2" rss_kb)"
echo "${P}_steerd_rss_peak_kb=$(kv "$T/sd2" rss_peak_kb)"
echo "# ${P}: 1 kHz wake-up latency median $(kv "$T/rt" latency_median_us) us, p99 $(kv "$T/rt" latency_p99_us) us, max $(kv "$T/rt" latency_max_us) us over $CYCLES cycles; lockstep $med steps/s; steerd RSS $(kv "$T/sd2" rss_kb) kB$([ "$P" = hil_guest_tcg ] && echo ' (TCG: emulated timing)')"
