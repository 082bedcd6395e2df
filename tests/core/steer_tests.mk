# tests/core/steer_tests.mk - tests, golden vectors, float-free check and
# benchmark of the fixed-point steering path (core/steer.mk).
STEER_TEST_BINS := $(BUILD)/tests/test_fixed $(BUILD)/tests/test_config \
                   $(BUILD)/tests/test_steer
TESTS += $(STEER_TEST_BINS)
TESTS_M32 += $(STEER_TEST_BINS)

$(BUILD)/tests/test_fixed: $(call obj,tests/core/test_fixed.c) $(LIBCORE)
	$(LINK)
$(BUILD)/tests/test_config: $(call obj,tests/core/test_config.c) $(LIBCORE)
	$(LINK)
$(BUILD)/tests/test_steer: $(call obj,tests/core/test_steer.c) $(LIBCORE)
	$(LINK)
