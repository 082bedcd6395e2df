# sim/: steady-turn maneuver, circle fits, trace recorder, parameter files.
SIM_SRCS += sim/ms_circle.c sim/ms_trace.c sim/ms_steer_provider.c sim/ms_turn.c sim/ms_tirfile.c sim/ms_vehfile.c
