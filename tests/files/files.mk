# tests/files: the shared file helpers of sim/ (atomic temp + rename writer,
# text-file line parsing).
TESTS += $(BUILD)/tests/test_atomic_file $(BUILD)/tests/test_textfile
$(BUILD)/tests/test_atomic_file: $(call obj,tests/files/test_atomic_file.c sim/ms_atomic_file.c)
	$(LINK)
$(BUILD)/tests/test_textfile: $(call obj,tests/files/test_textfile.c sim/ms_textfile.c)
	$(LINK)
# The steering configuration from maximum angles (sim/ms_steercfg) and the node settings file.
TESTS += $(BUILD)/tests/test_steercfg
$(BUILD)/tests/test_steercfg: $(call obj,tests/files/test_steercfg.c) $(LIBSIM) $(LIBCORE)
	$(LINK)
