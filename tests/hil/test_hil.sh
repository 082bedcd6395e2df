#!/bin/bash
# test_hil.sh - the HIL tests (make hil, and part of make test).
#
# Runs tests/hil/hil_guest.sh once where vcan0 exists: natively when the host
# kernel has vcan, else inside the throwaway QEMU guest of vcan_vm.sh (one boot
# for every check, to keep make test quick).  Where neither is possible every
# HIL check is printed as SKIPPED with the reason, never as passed.
cd "$(dirname "$0")/../.." || exit 2

# Every check hil_guest.sh reports (so that a skip names each one).
checks=$(bash tests/hil/hil_guest.sh --list)

err=$(mktemp) || exit 2
trap 'rm -f "$err"' EXIT
tests/hil/vcan_vm.sh --mode "${MS_HIL_FORCE_MODE:-auto}" --timeout "${MS_HIL_TIMEOUT:-600}" --boot-timeout 90 --env MS_HIL_ONLY \
  -- bash tests/hil/hil_guest.sh 2> "$err"
rc=$?
case $rc in
  77)
    why=$(sed -n 's/^SKIP-REASON: //p' "$err" | head -n1)
    for c in $checks; do echo "SKIPPED $c: $why"; done
    exit 0 ;;
  125)
    sed 's/^/  /' "$err"
    echo "FAIL hil_guest: $(grep '^vcan_vm: ' "$err" | tail -n1)"
    exit 1 ;;
  *)
    grep -v '^vcan_vm: ' "$err" | sed 's/^/  /'
    exit $rc ;;
esac
