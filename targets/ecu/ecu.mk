# targets/ecu/ecu.mk - Cortex-M images of the steering node (docs/ecu.md).
#
# `make ecu` cross-builds with arm-none-eabi-gcc into build/ecu/ (fixed path,
# independent of BUILD/VARIANT):
#   ecu_m3.elf        production image, Cortex-M3 (no FPU), mps2-an385 memory map
#   ecu_m4f.elf       production image, Cortex-M4F (hard-float ABI), mps2-an386 map
#   ecu_stm32f407.elf the M4F production objects linked for the real STM32F407 map
#   golden_m3.elf     golden-vector harness (semihosting), run under QEMU mps2-an385
#   golden_m4f.elf    the same for mps2-an386 (FPU enabled in Reset_Handler)
#   golden_m0.elf     the same for ARMv6-M: Cortex-M0 of QEMU's microbit
# then checks every image (tests/ecu/check_image.sh: no soft-float helper, no
# malloc family, no stdio; production images: no semihosting; M4F: no FP
# instruction) and prints flash/RAM use.  Linking uses -nostdlib + libgcc: no newlib.

ECU_CC      ?= arm-none-eabi-gcc
ECU_BUILD   := build/ecu
# -DMS_NO_TEXT: no DBC names, units, comments or field names in the images
# (core/steer/ms_text.h); the golden images use the same objects.
ECU_CFLAGS  := -std=c11 $(WARN) -O2 -g -ffreestanding -fno-common -ffunction-sections \
               -fdata-sections -fno-tree-loop-distribute-patterns -MMD -MP -DMS_NO_TEXT \
               -Icore/steer -Icore/can -Ihal -Itargets/ecu -Itargets/node
ECU_FLAGS_m3  := -mcpu=cortex-m3 -mthumb -mfloat-abi=soft
ECU_FLAGS_m4f := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
# Our objects must not touch the FPU (no lazy FP stacking in ISRs, integer-only
# steering path): -mgeneral-regs-only makes any FP use a compile error while the
# objects keep the hard-float ABI, so they link with an integrator's FPU code.
ECU_CC_ONLY_m4f := -mgeneral-regs-only
# ARMv6-M (Cortex-M0 of QEMU's microbit, 16 MHz): golden harness only.
ECU_FLAGS_m0  := -mcpu=cortex-m0 -mthumb -mfloat-abi=soft
ECU_CC_ONLY_m0 := -DECU_GOLDEN_CORE_HZ=16000000u
ECU_LDFLAGS := -nostdlib -Wl,--gc-sections -Wl,--no-warn-rwx-segments -Ltargets/ecu

# The steering path: core/steer (the integer core) and core/can (the frame
# codec + E2E, the node logic): the sources of $(LIBSTEER) and $(LIBCAN).
ECU_CORE_SRCS := $(STEER_SRCS) $(CAN_SRCS)
ECU_RT_SRCS   := targets/ecu/ecu_startup.c targets/ecu/ecu_libc.c targets/ecu/ecu_tick.c
ECU_PROD_SRCS := $(ECU_RT_SRCS) targets/ecu/ecu_board.c targets/ecu/ecu_main.c targets/ecu/ecu_app.c \
                 targets/ecu/ecu_config.c targets/node/ms_node_runner.c \
                 targets/ecu/ecu_clock.c targets/ecu/ecu_wdg.c targets/ecu/ecu_fault.c \
                 hal/bxcan/ms_bxcan.c $(ECU_CORE_SRCS)
# The golden-vector harness is test code (tests/ecu/ecu_golden_main.c with the
# emitters of tests/golden/): only its objects see tests/golden.
ECU_GOLD_SRCS := $(ECU_RT_SRCS) targets/ecu/ecu_semihost.c tests/ecu/ecu_golden_main.c \
                 tests/golden/golden_steer.c tests/golden/golden_codec.c $(ECU_CORE_SRCS)

# The bench is test code too (it replays the golden table's inputs).
ECU_BENCH_SRCS := $(ECU_RT_SRCS) targets/ecu/ecu_semihost.c tests/ecu/ecu_bench_main.c \
                  tests/golden/golden_steer.c hal/bxcan/ms_bxcan.c $(ECU_CORE_SRCS)

ecu_obj = $(patsubst %.c,$(ECU_BUILD)/$(1)/obj/%.o,$(2))

# The production images' steering strategy (targets/ecu/ecu_config.h):
# make ecu ECU_STRATEGY=fade|phase|locked.  A stamp file named after it makes
# a change of the choice rebuild the configuration object.
ECU_STRATEGY ?= fade
ECU_STRATEGY_ID := $(if $(filter fade,$(ECU_STRATEGY)),0,$(if $(filter phase,$(ECU_STRATEGY)),1,$(if \
                   $(filter locked,$(ECU_STRATEGY)),2,$(error ECU_STRATEGY = '$(ECU_STRATEGY)' is not allowed \
                   (allowed: fade, phase, locked)))))
$(ECU_BUILD)/strategy.$(ECU_STRATEGY):
	@mkdir -p $(@D) && rm -f $(ECU_BUILD)/strategy.* && touch $@
# (explicit targets: a pattern rule without a recipe adds no prerequisite to the compile rule)
$(foreach c,m3 m4f m0,$(ECU_BUILD)/$(c)/obj/targets/ecu/ecu_config.o): $(ECU_BUILD)/strategy.$(ECU_STRATEGY)
$(ECU_BUILD)/%/obj/targets/ecu/ecu_config.o: ECU_CFLAGS += -DECU_AWS_STRATEGY=$(ECU_STRATEGY_ID)
$(ECU_BUILD)/%/obj/tests/ecu/ecu_golden_main.o: ECU_CFLAGS += -Itests/golden
$(ECU_BUILD)/%/obj/tests/ecu/ecu_bench_main.o: ECU_CFLAGS += -Itests/golden

define ECU_CPU_RULES
$(ECU_BUILD)/$(1)/obj/%.o: %.c
	@mkdir -p $$(@D)
	$$(ECU_CC) $$(ECU_FLAGS_$(1)) $$(ECU_CC_ONLY_$(1)) $$(ECU_CFLAGS) -c -o $$@ $$<
endef
$(eval $(call ECU_CPU_RULES,m3))
$(eval $(call ECU_CPU_RULES,m4f))
$(eval $(call ECU_CPU_RULES,m0))

# $(1) cpu, $(2) linker script; objects and archives from the prerequisites.
ECU_LINK = @mkdir -p $(@D) && $(ECU_CC) $(ECU_FLAGS_$(1)) $(ECU_LDFLAGS) -T $(2) \
           -Wl,-Map=$(@:.elf=.map) -o $@ $(filter %.o,$^) -lgcc

ECU_LDS_DEPS := targets/ecu/ecu_sections.ld
$(ECU_BUILD)/ecu_m3.elf: $(call ecu_obj,m3,$(ECU_PROD_SRCS)) targets/ecu/mem_mps2_an385.ld $(ECU_LDS_DEPS)
	$(call ECU_LINK,m3,mem_mps2_an385.ld)
$(ECU_BUILD)/ecu_m4f.elf: $(call ecu_obj,m4f,$(ECU_PROD_SRCS)) targets/ecu/mem_mps2_an386.ld $(ECU_LDS_DEPS)
	$(call ECU_LINK,m4f,mem_mps2_an386.ld)
$(ECU_BUILD)/ecu_stm32f407.elf: $(call ecu_obj,m4f,$(ECU_PROD_SRCS)) targets/ecu/mem_stm32f407.ld $(ECU_LDS_DEPS)
	$(call ECU_LINK,m4f,mem_stm32f407.ld)
$(ECU_BUILD)/golden_m3.elf: $(call ecu_obj,m3,$(ECU_GOLD_SRCS)) targets/ecu/mem_mps2_an385.ld $(ECU_LDS_DEPS)
	$(call ECU_LINK,m3,mem_mps2_an385.ld)
$(ECU_BUILD)/golden_m4f.elf: $(call ecu_obj,m4f,$(ECU_GOLD_SRCS)) targets/ecu/mem_mps2_an386.ld $(ECU_LDS_DEPS)
	$(call ECU_LINK,m4f,mem_mps2_an386.ld)
$(ECU_BUILD)/golden_m0.elf: $(call ecu_obj,m0,$(ECU_GOLD_SRCS)) targets/ecu/mem_microbit.ld $(ECU_LDS_DEPS)
	$(call ECU_LINK,m0,mem_microbit.ld)

# Emulated instruction counts (tests/ecu/ecu_bench.sh runs them under qemu -icount).
$(ECU_BUILD)/bench_m3.elf: $(call ecu_obj,m3,$(ECU_BENCH_SRCS)) targets/ecu/mem_mps2_an385.ld $(ECU_LDS_DEPS)
	$(call ECU_LINK,m3,mem_mps2_an385.ld)
$(ECU_BUILD)/bench_m4f.elf: $(call ecu_obj,m4f,$(ECU_BENCH_SRCS)) targets/ecu/mem_mps2_an386.ld $(ECU_LDS_DEPS)
	$(call ECU_LINK,m4f,mem_mps2_an386.ld)

ECU_PROD_IMAGES := $(ECU_BUILD)/ecu_m3.elf $(ECU_BUILD)/ecu_m4f.elf $(ECU_BUILD)/ecu_stm32f407.elf
# The harness needs the golden emitters of the core and the codec.
ECU_GOLD_READY := $(and $(wildcard tests/golden/golden_steer.c),$(wildcard tests/golden/golden_codec.c))
ECU_GOLD_IMAGES := $(if $(ECU_GOLD_READY),$(ECU_BUILD)/golden_m3.elf $(ECU_BUILD)/golden_m4f.elf \
                                           $(ECU_BUILD)/golden_m0.elf)
ECU_BENCH_IMAGES := $(ECU_BUILD)/bench_m3.elf $(ECU_BUILD)/bench_m4f.elf

.PHONY: ecu-check-tools ecu-images ecu-golden ecu-bench-images
ecu-check-tools:
	@command -v $(ECU_CC) >/dev/null 2>&1 || { echo "make ecu: $(ECU_CC) not found;" \
	  "install Debian's gcc-arm-none-eabi (apt-get install gcc-arm-none-eabi)" >&2; exit 1; }
ecu-images: ecu-check-tools
	@$(MAKE) --no-print-directory $(ECU_PROD_IMAGES) $(ECU_GOLD_IMAGES)
ecu-golden: ecu-check-tools
	@test -n "$(ECU_GOLD_IMAGES)" || { echo "make ecu-golden: tests/golden/golden_{steer,codec}.c missing" >&2; exit 1; }
	@$(MAKE) --no-print-directory $(ECU_GOLD_IMAGES)

ecu-bench-images: ecu-check-tools
	@$(MAKE) --no-print-directory $(ECU_BENCH_IMAGES)

# `ecu` is declared phony by the top-level Makefile.
ecu: ecu-images
	@test -n "$(ECU_GOLD_IMAGES)" || echo "make ecu: golden harness not built (tests/golden/golden_{steer,codec}.c missing)"
	@for i in $(ECU_PROD_IMAGES); do sh tests/ecu/check_image.sh production $$i || exit 1; done
	@for i in $(ECU_GOLD_IMAGES); do sh tests/ecu/check_image.sh test $$i || exit 1; done
	@arm-none-eabi-size $(ECU_PROD_IMAGES) $(ECU_GOLD_IMAGES)
	@for i in $(ECU_PROD_IMAGES) $(ECU_GOLD_IMAGES); do sh tests/ecu/image_size.sh $$i; done

-include $(shell find $(ECU_BUILD) -name '*.d' 2>/dev/null)

# Host test of the bxCAN driver against the register model: the same driver
# source, with register accesses routed to the model (-DMS_BXCAN_MODEL_IO).
TESTS += $(BUILD)/tests/ecu/test_bxcan
TESTS_M32 += $(BUILD)/tests/ecu/test_bxcan
$(BUILD)/obj/tests/ecu/ms_bxcan_modelio.o: hal/bxcan/ms_bxcan.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -DMS_BXCAN_MODEL_IO -c -o $@ $<
$(BUILD)/tests/ecu/test_bxcan: $(call obj,tests/ecu/test_bxcan.c tests/ecu/bxcan_model.c) \
                               $(BUILD)/obj/tests/ecu/ms_bxcan_modelio.o
	$(LINK)

# The production period loop over the driver on the register model, against a
# reference node (targets/ecu/ecu_app.c is board-independent C).
TESTS += $(BUILD)/tests/ecu/test_ecu_app
TESTS_M32 += $(BUILD)/tests/ecu/test_ecu_app
$(BUILD)/tests/ecu/test_ecu_app: $(call obj,tests/ecu/test_ecu_app.c tests/ecu/bxcan_model.c \
                                 targets/ecu/ecu_app.c targets/ecu/ecu_config.c targets/node/ms_node_runner.c) \
                                 $(BUILD)/obj/tests/ecu/ms_bxcan_modelio.o $(LIBCAN) $(LIBSTEER)
	$(LINK)
$(BUILD)/obj/tests/ecu/test_ecu_app.o $(BUILD)/obj/targets/ecu/ecu_app.o $(BUILD)/obj/targets/ecu/ecu_config.o: \
    CFLAGS += -Itargets/ecu -Itargets/node

# The main loop's wait for the next period (ecu_wait.h) on a model of PRIMASK/WFI.
TESTS += $(BUILD)/tests/ecu/test_ecu_wait
TESTS_M32 += $(BUILD)/tests/ecu/test_ecu_wait
$(BUILD)/tests/ecu/test_ecu_wait: $(call obj,tests/ecu/test_ecu_wait.c)
	$(LINK)
$(BUILD)/obj/tests/ecu/test_ecu_wait.o: CFLAGS += -Itargets/ecu

# Clock tree and watchdog on a register model (-DECU_REGIO_MODEL).
TESTS += $(BUILD)/tests/ecu/test_ecu_clock
TESTS_M32 += $(BUILD)/tests/ecu/test_ecu_clock
$(BUILD)/obj/tests/ecu/%_model.o: targets/ecu/%.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -Itargets/ecu -DECU_REGIO_MODEL -c -o $@ $<
$(BUILD)/tests/ecu/test_ecu_clock: $(call obj,tests/ecu/test_ecu_clock.c) \
                                   $(BUILD)/obj/tests/ecu/ecu_clock_model.o $(BUILD)/obj/tests/ecu/ecu_wdg_model.o
	$(LINK)
$(BUILD)/obj/tests/ecu/test_ecu_clock.o: CFLAGS += -Itargets/ecu

# Cross-build, image checks and QEMU golden-vector runs (SKIPPED without the tools).
TEST_SCRIPTS += tests/ecu/ecu_qemu_test.sh
# The production STM32F407 image booted on QEMU's netduinoplus2 (STM32F405).
TEST_SCRIPTS += tests/ecu/ecu_boot_test.sh
BENCHES += tests/ecu/ecu_bench.sh
