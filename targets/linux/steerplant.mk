# build/steerplant: the vehicle model on a CAN bus (HIL bench; docs/hil.md).
STEERPLANT_SRCS := $(sort $(wildcard targets/linux/steerplant*.c))
PROGRAMS += $(BUILD)/steerplant
$(BUILD)/steerplant: $(call obj,$(STEERPLANT_SRCS)) $(LIBSIM) $(LIBHAL) $(LIBCORE)
	$(LINK)
