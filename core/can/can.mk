# CAN protocol (core/can/: ms_proto, ms_e2e, ms_node -> $(LIBCAN), on top of
# $(LIBSTEER)), its tools and tests (docs/can.md).
CAN_SRCS += core/can/ms_e2e.c core/can/ms_proto.c core/can/ms_node.c
CAN_LIBS := $(LIBCAN) $(LIBSTEER)

# The DBC generator (host tool) and its library part shared with the tests.
PROGRAMS += $(BUILD)/ms_dbcgen
$(BUILD)/ms_dbcgen: $(call obj,tools/ms_dbcgen.c tools/ms_dbc.c sim/ms_atomic_file.c sim/ms_textfile.c) $(CAN_LIBS)
	$(LINK)

CAN_TESTS := $(BUILD)/tests/can/test_e2e $(BUILD)/tests/can/test_proto $(BUILD)/tests/can/test_dbc
TESTS += $(CAN_TESTS)
TESTS_M32 += $(BUILD)/tests/can/test_e2e $(BUILD)/tests/can/test_proto

$(BUILD)/tests/can/test_e2e: $(call obj,tests/can/test_e2e.c) $(CAN_LIBS)
	$(LINK)
$(BUILD)/tests/can/test_proto: $(call obj,tests/can/test_proto.c) $(CAN_LIBS)
	$(LINK)
$(BUILD)/tests/can/test_dbc: $(call obj,tests/can/test_dbc.c tools/ms_dbc.c) $(CAN_LIBS)
	$(LINK)

# The DBC read by third-party-style readers: an independent parser written in
# the tests from the DBC grammar (tests/can/dbc_parse.py) and Debian's
# python3-canmatrix, both decoding the codec's frames (build/tests/can/dbc_frames).
PROGRAMS += $(BUILD)/tests/can/dbc_frames
$(BUILD)/tests/can/dbc_frames: $(call obj,tests/can/dbc_frames.c tools/ms_dbc.c) $(CAN_LIBS)
	$(LINK)
TEST_SCRIPTS += tests/can/test_dbc_tools.sh

# The in-memory bus HAL (hal/mem) and the node logic over it.
TESTS += $(BUILD)/tests/can/test_mem
TESTS_M32 += $(BUILD)/tests/can/test_mem
$(BUILD)/tests/can/test_mem: $(call obj,tests/can/test_mem.c hal/mem/ms_hal_mem.c) $(CAN_LIBS)
	$(LINK)
TESTS += $(BUILD)/tests/can/test_node
TESTS_M32 += $(BUILD)/tests/can/test_node
$(BUILD)/tests/can/test_node: $(call obj,tests/can/test_node.c hal/mem/ms_hal_mem.c) $(CAN_LIBS)
	$(LINK)
# docs/can.md's behaviour table, generated from the node (--print) and checked.
TESTS += $(BUILD)/tests/can/test_node_table
TESTS_M32 += $(BUILD)/tests/can/test_node_table
$(BUILD)/tests/can/test_node_table: $(call obj,tests/can/test_node_table.c) $(CAN_LIBS)
	$(LINK)

# Golden vectors of the codec (also run by the ECU engineer on the Cortex-M).
TESTS += $(BUILD)/tests/golden/test_golden_codec
TESTS_M32 += $(BUILD)/tests/golden/test_golden_codec
$(BUILD)/tests/golden/test_golden_codec: $(call obj,tests/golden/test_golden_codec.c tests/golden/golden_codec.c) $(CAN_LIBS)
	$(LINK)

# The fuzz target: replayed on the committed corpus as a test here, fuzzed for
# a bounded time with clang's libFuzzer by tests/can/fuzz.sh.
TESTS += $(BUILD)/tests/can/fuzz_replay
TESTS_M32 += $(BUILD)/tests/can/fuzz_replay
TEST_SCRIPTS += tests/can/fuzz.sh
$(BUILD)/tests/can/fuzz_replay: $(call obj,tests/can/fuzz_replay.c tests/can/fuzz_can.c) $(CAN_LIBS)
	$(LINK)

# steerd end to end without kernel CAN (--can mem).
TEST_SCRIPTS += tests/can/test_steerd.sh

# Benchmarks: one node cycle on the in-memory HAL; steerd's RSS and lockstep rate.
BENCHES += $(BUILD)/bench/bench_can_node tests/can/bench_steerd.sh
$(BUILD)/bench/bench_can_node: $(call obj,tests/can/bench_node.c hal/mem/ms_hal_mem.c) $(CAN_LIBS)
	$(LINK)

# The codec/E2E/node/golden objects are freestanding and float-free (x86-64 and Cortex-M3).
TEST_SCRIPTS += tests/can/check_freestanding.sh

# The node runner steerd and the ECU image share (targets/node), over the in-memory bus.
TESTS += $(BUILD)/tests/can/test_runner
TESTS_M32 += $(BUILD)/tests/can/test_runner
$(BUILD)/tests/can/test_runner: $(call obj,tests/can/test_runner.c targets/node/ms_node_runner.c hal/mem/ms_hal_mem.c) $(CAN_LIBS)
	$(LINK)
$(BUILD)/obj/tests/can/test_runner.o: CFLAGS += -Itargets/node
