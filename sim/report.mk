# sim/ms_report.c: the turn and lane-change reports shared by steersim and steerplant.
SIM_SRCS += sim/ms_report.c
