# tests/model/: physics, file, circle and turn tests of the vehicle models.
MODEL_TEST_BINS := $(BUILD)/tests/test_vehicle
TESTS += $(MODEL_TEST_BINS)

$(BUILD)/tests/test_vehicle: $(call obj,tests/model/test_vehicle.c) $(LIBSIM) $(LIBCORE)
	$(LINK)
