# build/steeropt: the GA optimiser (targets -> sim -> core).
PROGRAMS += $(BUILD)/steeropt
# One file per subcommand (steeropt_<command>.c) over the shared layer of
# steeropt.h (steeropt_cli.c: options, vehicle, files; steeropt_run.c: the GA harness).
STEEROPT_SRCS := $(sort $(wildcard targets/desktop/steeropt*.c))
$(BUILD)/steeropt: $(call obj,$(STEEROPT_SRCS)) $(LIBSIM) $(LIBCORE)
	$(LINK)
