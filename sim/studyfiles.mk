# sim/studyfiles.mk - the readers of the studies' own state files (steeropt front's front_checks.txt,
# steeropt sweep's sweep_runs.txt, a sweep.csv for steeropt front --sweep), under the input policy.
SIM_SRCS += sim/ms_front_checks.c sim/ms_sweep_runs.c sim/ms_sweep_csv.c
