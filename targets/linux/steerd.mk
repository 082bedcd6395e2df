# build/steerd: the real-time steering node (targets -> sim, hal, core: the log's
# temp + rename writer, the steering configuration of sim/ms_steercfg.h and the
# node settings file of sim/ms_nodecfg.h; no maneuver, no vehicle model).
PROGRAMS += $(BUILD)/steerd
STEERD_SRCS := $(sort $(wildcard targets/linux/steerd*.c))
$(BUILD)/steerd: $(call obj,$(STEERD_SRCS) targets/node/ms_node_runner.c) $(LIBSIM) $(LIBHAL) $(LIBCORE)
	$(LINK)
$(call obj,$(STEERD_SRCS)): CFLAGS += -Itargets/node
