# tests/files: the shared file helpers of sim/ (atomic temp + rename writer).
TESTS += $(BUILD)/tests/test_atomic_file
$(BUILD)/tests/test_atomic_file: $(call obj,tests/files/test_atomic_file.c sim/ms_atomic_file.c)
	$(LINK)
