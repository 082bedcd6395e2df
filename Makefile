# multisteer top-level build.
#
# Every directory contributes a fragment (*/module.mk) that appends to the
# variables below; this file only holds the generic rules.  Variants are built
# by re-invoking make with another BUILD directory and extra flags:
#   build/        plain -O2 build (programs, tests, benchmarks)
#   build/asan/   the same tests under AddressSanitizer + UndefinedBehaviorSanitizer
#   build/m32/    the integer core's tests in a 32-bit build (ECUs are 32-bit)

BUILD    ?= build
CC       ?= cc
VARIANT  ?= plain

WARN     := -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Werror
CSTD     := -std=c11 -D_POSIX_C_SOURCE=200809L
# core/ is three folders with one archive each (core/steer, core/can,
# core/model); #include lines name headers by their base name.
CORE_INCLUDES := -Icore/steer -Icore/can -Icore/model
INCLUDES := $(CORE_INCLUDES) -Ihal -Isim -Itests
OPT      ?= -O2 -g
CFLAGS   := $(CSTD) $(WARN) $(OPT) $(INCLUDES) -MMD -MP $(EXTRA_CFLAGS)
LDFLAGS  := $(EXTRA_LDFLAGS)
LDLIBS   := -lm -lpthread

# Filled by the fragments.
STEER_SRCS :=       # core/steer/: fixed-point steering path (libmssteer.a)
CAN_SRCS  :=        # core/can/: frame codec, E2E, node logic (libmscan.a; needs steer)
MODEL_SRCS :=       # core/model/: vehicle models, ms_real (libmsmodel.a; steer's headers only)
HAL_SRCS  :=        # hal/: platform code (libmshal.a)
SIM_SRCS  :=        # sim/: maneuvers, metrics, files, GA (libmssim.a)
PROGRAMS  :=        # host programs in $(BUILD)/
TESTS     :=        # test binaries run in the plain and the asan variant
TESTS_M32 :=        # test binaries also run in the -m32 variant
TEST_SCRIPTS :=     # shell tests run once (plain variant), same output protocol
BENCHES   :=        # benchmark commands (print key=value lines)
CHECKS    :=        # build-time checks (phony targets) run by `make check`

obj = $(patsubst %.c,$(BUILD)/obj/%.o,$(1))

LIBSTEER := $(BUILD)/libmssteer.a
LIBCAN   := $(BUILD)/libmscan.a
LIBMODEL := $(BUILD)/libmsmodel.a
# All of core/, in link order (a library before the ones it needs).
LIBCORE := $(LIBCAN) $(LIBMODEL) $(LIBSTEER)
LIBHAL  := $(BUILD)/libmshal.a
LIBSIM  := $(BUILD)/libmssim.a

.PHONY: all test bench run check clean hil ecu tests-bin m32-bin cppcheck
all: programs

include $(sort $(wildcard */*.mk */*/*.mk))

.PHONY: programs
programs: $(PROGRAMS)

$(LIBSTEER): $(call obj,$(STEER_SRCS))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(LIBCAN): $(call obj,$(CAN_SRCS))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(LIBMODEL): $(call obj,$(MODEL_SRCS))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(LIBHAL): $(call obj,$(HAL_SRCS))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(LIBSIM): $(call obj,$(SIM_SRCS))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^

$(BUILD)/obj/%.o: %.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -c -o $@ $<

# Link rule used by the fragments: objects and archives in dependency order.
LINK = @mkdir -p $(@D) && $(CC) $(CFLAGS) $(LDFLAGS) -o $@ $(filter %.o %.a,$^) $(LDLIBS)

# The benchmark programs are built too (make test then catches one that no longer compiles).
tests-bin: $(TESTS) $(PROGRAMS) $(filter $(BUILD)/%,$(BENCHES))
m32-bin: $(TESTS_M32)

# make test: plain, sanitizers, 32-bit, then the script tests; one summary line.
test:
	@$(MAKE) --no-print-directory programs tests-bin
	@$(MAKE) --no-print-directory BUILD=build/asan VARIANT=asan OPT="-O1 -g" \
	  EXTRA_CFLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all" \
	  EXTRA_LDFLAGS="-fsanitize=address,undefined" tests-bin
	@if tests/have_m32.sh; then \
	  $(MAKE) --no-print-directory BUILD=build/m32 VARIANT=m32 EXTRA_CFLAGS=-m32 EXTRA_LDFLAGS=-m32 m32-bin; fi
	@MS_TESTS="$(TESTS)" MS_TESTS_M32="$(TESTS_M32)" MS_TEST_SCRIPTS="$(TEST_SCRIPTS)" \
	  tests/run_tests.sh

bench: programs $(BENCHES)
	@for b in $(BENCHES); do $$b || exit 1; done

check: $(CHECKS)

# Every C directory (product, programs, tools and tests); false positives are
# suppressed inline, next to the code, with the reason.
CPPCHECK_DIRS := core hal sim targets tools tests
CPPCHECK_CMD := cppcheck --quiet --error-exitcode=1 --enable=warning,performance,portability \
  --std=c11 --inline-suppr \
  $(CORE_INCLUDES) -Ihal -Isim -Itests -Itools -Itargets/ecu -Itargets/node $(CPPCHECK_DIRS)
cppcheck:
	$(CPPCHECK_CMD)

clean:
	rm -rf build

-include $(shell find $(BUILD)/obj -name '*.d' 2>/dev/null)
