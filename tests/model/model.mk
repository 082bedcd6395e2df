# tests/model/: physics, file, circle and turn tests of the vehicle models.
MODEL_TEST_BINS := $(BUILD)/tests/test_vehicle
TESTS += $(MODEL_TEST_BINS)

$(BUILD)/tests/test_vehicle: $(call obj,tests/model/test_vehicle.c) $(LIBSIM) $(LIBCORE)
	$(LINK)
MODEL_TEST_BINS += $(BUILD)/tests/test_turn
TESTS += $(BUILD)/tests/test_turn
$(BUILD)/tests/test_turn: $(call obj,tests/model/test_turn.c) $(LIBSIM) $(LIBCORE)
	$(LINK)
MODEL_TEST_BINS += $(BUILD)/tests/test_files
TESTS += $(BUILD)/tests/test_files
$(BUILD)/tests/test_files: $(call obj,tests/model/test_files.c) $(LIBSIM) $(LIBCORE)
	$(LINK)

# make bench: sim_realtime_factor=, sim_step_instructions= (callgrind), bicycle and early-stop figures.
BENCHES += $(BUILD)/tests/bench_model
$(BUILD)/tests/bench_model: $(call obj,tests/model/bench_model.c) $(LIBSIM) $(LIBCORE)
	$(LINK)

# The vehicle model in single precision (-DMS_REAL_FLOAT): its own objects,
# linked with $(LIBSTEER) alone (the steering core has no ms_real).
MODEL_FLOAT_SRCS := $(MODEL_SRCS) sim/ms_circle.c sim/ms_trace.c sim/ms_atomic_file.c sim/ms_steer_provider.c sim/ms_turn.c sim/ms_maneuver.c sim/ms_fxbridge.c \
                    sim/ms_steercfg.c sim/ms_cfgfile.c sim/ms_textfile.c \
                    tests/model/test_vehicle_float.c
$(BUILD)/obj/float/%.o: %.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -DMS_REAL_FLOAT -c -o $@ $<
TESTS += $(BUILD)/tests/test_vehicle_float
$(BUILD)/tests/test_vehicle_float: $(patsubst %.c,$(BUILD)/obj/float/%.o,$(MODEL_FLOAT_SRCS)) $(LIBSTEER)
	$(LINK)

# Command-line tests of build/steersim turn.
TEST_SCRIPTS += tests/model/test_steersim_turn.sh

# Suspension travel, stops and wheel lift-off (docs/model.md).
MODEL_TEST_BINS += $(BUILD)/tests/test_suspension
TESTS += $(BUILD)/tests/test_suspension
$(BUILD)/tests/test_suspension: $(call obj,tests/model/test_suspension.c) $(LIBCORE)
	$(LINK)
