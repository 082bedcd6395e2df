# A steering strategy end to end: node-configuration file (sim/ms_nodecfg) ->
# node runner (targets/node) -> in-memory bus -> decoded wheel commands.
TESTS += $(BUILD)/tests/can/test_strategy_bus
$(BUILD)/tests/can/test_strategy_bus: $(call obj,tests/can/test_strategy_bus.c targets/node/ms_node_runner.c \
                                       hal/mem/ms_hal_mem.c) $(LIBSIM) $(LIBCORE)
	$(LINK)
$(BUILD)/obj/tests/can/test_strategy_bus.o: CFLAGS += -Itargets/node
