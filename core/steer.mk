# core/steer.mk - the fixed-point steering path (integer only): fixed-point
# arithmetic, vehicle steering configuration, the steering core.
# Tests, the golden vectors, the float-free build check and the benchmark are
# in tests/core/steer_tests.mk.
STEER_CORE_SRCS := core/ms_fixed.c core/ms_config.c core/ms_steer.c
CORE_SRCS += $(STEER_CORE_SRCS)
