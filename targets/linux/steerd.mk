# build/steerd: the real-time steering node (targets -> hal, core).
PROGRAMS += $(BUILD)/steerd
$(BUILD)/steerd: $(call obj,targets/linux/steerd.c) $(LIBHAL) $(LIBCORE)
	$(LINK)
