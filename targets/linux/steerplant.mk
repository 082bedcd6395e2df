# build/steerplant: the vehicle model on a CAN bus (HIL bench; docs/hil.md).
# Not yet in PROGRAMS: it links against sim/ms_turn.c, which is still landing
# (a link failure would break `make` for everyone).  `make hil` builds it.
STEERPLANT_SRCS := targets/linux/steerplant.c targets/linux/steerplant_report.c
$(BUILD)/steerplant: $(call obj,$(STEERPLANT_SRCS)) $(LIBSIM) $(LIBCORE)
	$(LINK)
