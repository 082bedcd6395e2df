# build/steersim: the desktop simulator (targets -> sim -> core).
STEERSIM_SRCS := $(sort $(wildcard targets/desktop/steersim*.c))
PROGRAMS += $(BUILD)/steersim
$(BUILD)/steersim: $(call obj,$(STEERSIM_SRCS)) $(LIBSIM) $(LIBCORE)
	$(LINK)
