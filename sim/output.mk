# Output helpers shared by the sim writers and the programs:
# sim/ms_atomic_file.c (temp file + fsync + rename), sim/ms_report.c (the
# turn and lane-change reports of steersim and steerplant).
SIM_SRCS += sim/ms_atomic_file.c sim/ms_report.c
