# HIL tests on real SocketCAN (tests/hil/, docs/hil.md).
#
# `make hil` runs tests/hil/test_hil.sh, which runs every HIL check in one
# vcan_vm.sh session: on the host where it has vcan, else in a QEMU guest.
# The same script is in TEST_SCRIPTS, so `make test` runs it too.
# The monitor and smoke programs are in PROGRAMS so `make test` builds them;
# they only run on a CAN interface (inside test_hil.sh).
HIL_BINS := $(BUILD)/tests/hil/sockcan_smoke $(BUILD)/tests/hil/busmon $(BUILD)/tests/hil/dbcdecode \
  $(BUILD)/tests/hil/mkframe
PROGRAMS += $(HIL_BINS)
TEST_SCRIPTS += tests/hil/test_hil.sh
# The monitor's checks themselves, natively (no CAN needed).
TESTS += $(BUILD)/tests/hil/test_busmon

$(BUILD)/tests/hil/sockcan_smoke: $(call obj,tests/hil/sockcan_smoke.c)
	$(LINK)
$(BUILD)/tests/hil/busmon: $(call obj,tests/hil/busmon.c tests/hil/busmon_check.c) $(LIBCORE)
	$(LINK)
$(BUILD)/tests/hil/dbcdecode: $(call obj,tests/hil/dbcdecode.c)
	$(LINK)
$(BUILD)/tests/hil/mkframe: $(call obj,tests/hil/mkframe.c) $(LIBCORE)
	$(LINK)
$(BUILD)/tests/hil/test_busmon: $(call obj,tests/hil/test_busmon.c tests/hil/busmon_check.c) $(LIBCORE)
	$(LINK)

HIL_NEEDS := $(HIL_BINS) $(BUILD)/steerplant $(BUILD)/steersim $(BUILD)/steerd
hil: $(HIL_NEEDS)
	@MS_TESTS= MS_TESTS_M32= MS_TEST_SCRIPTS=tests/hil/test_hil.sh tests/run_tests.sh

# make bench: wake-up latency at 1 kHz (native), and on vcan in the guest
# (emulated timing, labelled hil_guest_tcg_*), lockstep throughput, steerd RSS.
BENCHES += tests/hil/bench_hil.sh
