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
