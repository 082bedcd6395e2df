# make run: the README's main job.  Build, then the thesis's run 5 (Table 4.4:
# roulette selection, weighted-random pairing, single station, gauss) on the
# built-in reference 8x8 with a fixed seed; steeropt prints the result beside
# the original configuration and where the plots are.
RUN_DIR ?= build/run
run: programs
	@echo "== steeropt turn --run 5 --seed 1 (Table 4.4 run 5, built-in reference 8x8) =="
	@$(BUILD)/steeropt turn --run 5 --seed 1 --out $(RUN_DIR) --quiet > $(RUN_DIR).txt || { cat $(RUN_DIR).txt; exit 1; }
	@grep -E '^(termination|generations|evaluations|best_fitness|radius_mm|max_slip_deg|original_radius_mm|original_max_slip_deg|change_radius_pct|change_max_slip_pct)=' $(RUN_DIR).txt
	@sed -n '/^$$/,$$p' $(RUN_DIR).txt
	@echo "all key=value lines: $(RUN_DIR).txt; per-generation CSV: $(RUN_DIR)/generations.csv"
