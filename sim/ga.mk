# sim/ga.mk: the genetic algorithm (RNG, engine, thread pool, checkpoints, problems).
SIM_SRCS += sim/ms_rng.c sim/ms_ga.c sim/ms_ga_pool.c sim/ms_ckpt.c sim/ms_nsga2.c sim/ms_nsga2_ckpt.c

GA_CORE_OBJS := $(call obj,sim/ms_rng.c sim/ms_ga.c sim/ms_ga_pool.c sim/ms_ckpt.c sim/ms_atomic_file.c sim/ms_textfile.c)
TESTS += $(BUILD)/tests/test_ga
$(BUILD)/tests/test_ga: $(call obj,tests/ga/test_ga.c) $(GA_CORE_OBJS)
	$(LINK)
SIM_SRCS += sim/ms_cfgfile.c sim/ms_prob_turn.c sim/ms_prob_dlc.c sim/ms_prob_calib.c sim/ms_prob_front.c sim/ms_dlc_search.c sim/ms_shard.c
SIM_SRCS += sim/ms_prob_axles.c

# The problems need the maneuvers: linked against the libraries.
TESTS += $(BUILD)/tests/test_ga_problems
$(BUILD)/tests/test_ga_problems: $(call obj,tests/ga/test_ga_problems.c) $(LIBSIM) $(LIBCORE)
	$(LINK)

TEST_SCRIPTS += tests/ga/test_steeropt.sh tests/ga/test_steeropt_axles.sh tests/ga/test_kill_resume.sh tests/ga/test_front.sh tests/ga/test_front_html.sh
BENCHES += tests/ga/bench_ga.sh

# NSGA-II on its own (ZDT1/ZDT2, hand-checked sets, thread counts).
TESTS += $(BUILD)/tests/test_nsga2
$(BUILD)/tests/test_nsga2: $(call obj,tests/ga/test_nsga2.c sim/ms_nsga2.c sim/ms_nsga2_ckpt.c) $(GA_CORE_OBJS)
	$(LINK)

# The axle-position problem (bounds, repair, the reference layout, what follows a layout).
TESTS += $(BUILD)/tests/test_prob_axles
$(BUILD)/tests/test_prob_axles: $(call obj,tests/ga/test_prob_axles.c) $(LIBSIM) $(LIBCORE)
	$(LINK)
