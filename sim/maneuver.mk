# Maneuvers (issue 4): DLC/SLC course and cost, eq. 5.1, the lane-change runner,
# the SVG writer and the maneuver plots.  Owned by the maneuver work.
SIM_SRCS += sim/ms_course.c sim/ms_lanefn.c sim/ms_svg.c sim/ms_dlc.c sim/ms_plots.c
# The yaw-rate overshoot against the bicycle steady state (steeropt strategies).
SIM_SRCS += sim/ms_yawref.c
# eq. 5.1 estimated from the vehicle and the course (steersim dlc --params auto, steeropt dlc --start-from-model).
SIM_SRCS += sim/ms_lane_estimate.c

# The pure tests link only the objects they test, so they build while others'
# parts of libmssim are in progress.

TESTS += $(BUILD)/tests/test_course $(BUILD)/tests/test_lanefn $(BUILD)/tests/test_svg
$(BUILD)/tests/test_course: $(call obj,tests/maneuver/test_course.c sim/ms_course.c)
	$(LINK)
$(BUILD)/tests/test_lanefn: $(call obj,tests/maneuver/test_lanefn.c sim/ms_lanefn.c)
	$(LINK)
$(BUILD)/tests/test_svg: $(call obj,tests/maneuver/test_svg.c sim/ms_svg.c sim/ms_atomic_file.c)
	$(LINK)

# The maneuver engine and the fixed-point bridge.
TESTS += $(BUILD)/tests/test_maneuver
$(BUILD)/tests/test_maneuver: $(call obj,tests/maneuver/test_maneuver.c) $(LIBSIM) $(LIBCORE)
	$(LINK)

# The runner tests need the whole model and steering core.
TESTS += $(BUILD)/tests/test_dlc
$(BUILD)/tests/test_dlc: $(call obj,tests/maneuver/test_dlc.c) $(LIBSIM) $(LIBCORE)
	$(LINK)
TESTS += $(BUILD)/tests/test_plots
$(BUILD)/tests/test_plots: $(call obj,tests/maneuver/test_plots.c) $(LIBSIM) $(LIBCORE)
	$(LINK)
TEST_SCRIPTS += tests/maneuver/test_steersim_dlc.sh
BENCHES += $(BUILD)/bench_dlc
$(BUILD)/bench_dlc: $(call obj,tests/maneuver/bench_dlc.c) $(LIBSIM) $(LIBCORE)
	$(LINK)
TESTS += $(BUILD)/tests/test_yawref
$(BUILD)/tests/test_yawref: $(call obj,tests/maneuver/test_yawref.c) $(LIBSIM) $(LIBCORE)
	$(LINK)
TESTS += $(BUILD)/tests/test_lane_estimate
$(BUILD)/tests/test_lane_estimate: $(call obj,tests/maneuver/test_lane_estimate.c) $(LIBSIM) $(LIBCORE)
	$(LINK)
