# build/steerd: the real-time steering node (targets -> sim, hal, core: the log's
# temp + rename writer, the steering-configuration file of sim/ms_cfgfile.h and
# the configuration builder steersim uses, ms_turn_steer_cfg).
PROGRAMS += $(BUILD)/steerd
$(BUILD)/steerd: $(call obj,targets/linux/steerd.c) $(LIBSIM) $(LIBHAL) $(LIBCORE)
	$(LINK)
