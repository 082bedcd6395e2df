# HIL tests on real SocketCAN (tests/hil/, docs/hil.md).
#
# `make hil` runs tests/hil/test_hil.sh, which runs every HIL check in one
# vcan_vm.sh session: on the host where it has vcan, else in a QEMU guest.
# The same script is in TEST_SCRIPTS, so `make test` runs it too.
HIL_BINS := $(BUILD)/tests/hil/sockcan_smoke
PROGRAMS += $(HIL_BINS)
TEST_SCRIPTS += tests/hil/test_hil.sh

$(BUILD)/tests/hil/sockcan_smoke: $(call obj,tests/hil/sockcan_smoke.c)
	$(LINK)

HIL_NEEDS := $(HIL_BINS)
hil: $(HIL_NEEDS)
	@MS_TESTS= MS_TESTS_M32= MS_TEST_SCRIPTS=tests/hil/test_hil.sh tests/run_tests.sh
