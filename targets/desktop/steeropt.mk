# build/steeropt: the GA optimiser (targets -> sim -> core).
PROGRAMS += $(BUILD)/steeropt
$(BUILD)/steeropt: $(call obj,targets/desktop/steeropt.c) $(LIBSIM) $(LIBCORE)
	$(LINK)
