#!/bin/bash
# steerd figures that need no kernel CAN (the HIL engineer measures wake-up
# latency and lockstep throughput on vcan): resident memory after a run with
# mlockall, and lockstep steps per second on the in-memory bus (median of 3).
set -u
SD=build/steerd
tmp=$(mktemp -d) || exit 2
trap 'rm -rf "$tmp"' EXIT
"$SD" --can mem --cycles 200 --period-us 1000 > "$tmp/p" 2>/dev/null || { echo "bench_steerd: steerd failed" >&2; exit 1; }
echo "steerd_rss_kb=$(sed -n 's/^rss_kb=//p' "$tmp/p")"
echo "steerd_rss_peak_kb=$(sed -n 's/^rss_peak_kb=//p' "$tmp/p")"
echo "steerd_mlockall=$(sed -n 's/^rt_mlockall=//p' "$tmp/p")"
echo "steerd_period_1khz_latency_median_us=$(sed -n 's/^latency_median_us=//p' "$tmp/p")"
echo "steerd_period_1khz_overruns=$(sed -n 's/^overruns=//p' "$tmp/p")"
rates=()
for i in 1 2 3; do
  s=$(date +%s%N)
  "$SD" --can mem --trigger rx --cycles 20000 --no-rt > "$tmp/r" 2>/dev/null || exit 1
  e=$(date +%s%N)
  rates+=( $(( 20000 * 1000000000 / (e - s) )) )
done
med=$(printf '%s\n' "${rates[@]}" | sort -n | sed -n 2p)
echo "steerd_mem_lockstep_steps_per_s_median=$med"
echo "# steerd: RSS $(sed -n 's/^rss_kb=//p' "$tmp/p") kB with mlockall; in-memory lockstep ${med} steps/s (whole process incl. start-up, median of 3 x 20000)"
