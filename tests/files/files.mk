# tests/files: the shared file helpers of sim/ (atomic temp + rename writer,
# text-file line parsing).
TESTS += $(BUILD)/tests/test_atomic_file $(BUILD)/tests/test_textfile
$(BUILD)/tests/test_atomic_file: $(call obj,tests/files/test_atomic_file.c sim/ms_atomic_file.c)
	$(LINK)
$(BUILD)/tests/test_textfile: $(call obj,tests/files/test_textfile.c sim/ms_textfile.c sim/ms_atomic_file.c)
	$(LINK)

# The file-reader fuzz targets (one per reader): replayed on the committed
# corpus here (tests/files/corpus/<reader>/), fuzzed for a bounded time with
# clang's libFuzzer by tests/files/fuzz_files.sh.
FUZZ_FILES_SRCS := tests/files/fuzz_veh.c tests/files/fuzz_tir.c tests/files/fuzz_cfg.c tests/files/fuzz_ckpt.c \
                   tests/files/fuzz_nodecfg.c tests/files/fuzz_nsga2ckpt.c tests/files/fuzz_frontchecks.c \
                   tests/files/fuzz_sweepruns.c tests/files/fuzz_sweepcsv.c
TESTS += $(BUILD)/tests/files/fuzz_files_replay
TEST_SCRIPTS += tests/files/fuzz_files.sh tests/files/test_hostile.sh
$(BUILD)/tests/files/fuzz_files_replay: $(call obj,tests/files/fuzz_files_replay.c $(FUZZ_FILES_SRCS)) $(LIBSIM) $(LIBCORE)
	$(LINK)

TESTS += $(BUILD)/tests/test_nodecfg
$(BUILD)/tests/test_nodecfg: $(call obj,tests/files/test_nodecfg.c) $(LIBSIM) $(LIBCORE)
	$(LINK)
# The steering configuration from maximum angles (sim/ms_steercfg) and the node settings file.
TESTS += $(BUILD)/tests/test_steercfg
$(BUILD)/tests/test_steercfg: $(call obj,tests/files/test_steercfg.c) $(LIBSIM) $(LIBCORE)
	$(LINK)
