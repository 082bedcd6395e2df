#!/bin/bash
# bench_hil.sh - HIL figures for make bench (key=value lines).
#   hil_native_*     : measured on this host.  The real-time loop's wake-up
#                      latency at 1 kHz is steerd's own period loop (absolute
#                      clock_nanosleep deadlines) on the in-memory bus: the
#                      timing is the host kernel's, no kernel CAN needed.
#   hil_guest_tcg_*  : measured inside the vcan_vm.sh QEMU guest on real vcan;
#                      TCG is software emulation, so these times are EMULATED
#                      (correctness figures only, not the machine's real-time
#                      behaviour).  With native vcan the prefix is hil_native_vcan_.
set -u
cd "$(dirname "$0")/../.." || exit 2
B=${MS_BUILD:-build}
CYCLES=${MS_BENCH_CYCLES:-5000}
tmp=$(mktemp -d) || exit 2
trap 'rm -rf "$tmp"' EXIT
kv() { sed -n "s/^$2=//p" "$1" | head -n1; }

"$B/steerd" --can mem --period-us 1000 --cycles "$CYCLES" > "$tmp/n" 2> /dev/null || { echo "bench_hil: steerd --can mem failed" >&2; exit 1; }
echo "hil_native_rt_wakeup_1khz_cycles=$CYCLES"
echo "hil_native_rt_wakeup_1khz_median_us=$(kv "$tmp/n" latency_median_us)"
echo "hil_native_rt_wakeup_1khz_p99_us=$(kv "$tmp/n" latency_p99_us)"
echo "hil_native_rt_wakeup_1khz_max_us=$(kv "$tmp/n" latency_max_us)"
echo "hil_native_rt_wakeup_1khz_overruns=$(kv "$tmp/n" overruns)"
echo "hil_native_rt_sched_fifo=$(kv "$tmp/n" rt_sched_fifo)"

MS_HIL_QUIET=1 tests/hil/vcan_vm.sh --timeout 600 --env MS_BENCH_CYCLES -- bash tests/hil/bench_guest.sh > "$tmp/g" 2> "$tmp/g.err"
rc=$?
if [ $rc -eq 77 ]; then
  echo "# bench_hil: guest figures SKIPPED: $(sed -n 's/^SKIP-REASON: //p' "$tmp/g.err")"
  exit 0
fi
if [ $rc -ne 0 ]; then cat "$tmp/g.err" >&2; echo "bench_hil: the guest bench failed (status $rc)" >&2; exit 1; fi
cat "$tmp/g"
