#!/bin/bash
# hil_guest.sh - every HIL check, run where vcan0 ($MS_VCAN) is a real SocketCAN
# interface (natively or in the vcan_vm.sh guest).  Prints the test protocol's
# PASS/FAIL lines.  Writes only below $MS_HIL_TMP.  `--list` prints the names.
set -u
list="sockcan_open_bind sockcan_1000_frames_in_order sockcan_no_own_echo sockcan_exact_filter
sockcan_extended_id hil_can_utils_roundtrip"
if [ "${1:-}" = --list ]; then echo $list | tr ' ' '\n'; exit 0; fi

B=${MS_BUILD:-build}
IF=${MS_VCAN:-vcan0}
T=${MS_HIL_TMP:?MS_HIL_TMP not set: run through tests/hil/vcan_vm.sh}
nfail=0
pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; nfail=$((nfail + 1)); }
echo "hil: mode=${MS_HIL_MODE:-?} interface=$IF kernel=$(uname -r)"

# 1. the raw socket layer itself
"$B/tests/hil/sockcan_smoke" "$IF" || true

# 2. can-utils see each other on this interface
candump -L "$IF" > "$T/roundtrip.log" 2>&1 &
dpid=$!
sleep 0.3
cansend "$IF" 123#DEADBEEF && cansend "$IF" 7FF#
sleep 0.3
kill $dpid 2>/dev/null; wait $dpid 2>/dev/null
if grep -q " $IF 123#DEADBEEF\$" "$T/roundtrip.log" && grep -q " $IF 7FF#\$" "$T/roundtrip.log"; then
  pass hil_can_utils_roundtrip
else
  fail hil_can_utils_roundtrip "candump did not show the cansend frames: $(tr '\n' ' ' < "$T/roundtrip.log")"
fi

[ $nfail -eq 0 ]
