# build/steerd: the real-time steering node (targets -> hal, core; the log's
# temp + rename writer from sim/ms_atomic_file.c).
PROGRAMS += $(BUILD)/steerd
$(BUILD)/steerd: $(call obj,targets/linux/steerd.c sim/ms_atomic_file.c) $(LIBHAL) $(LIBCORE)
	$(LINK)
