# sim/: the maneuver engine (ms_maneuver) and the real <-> fixed-point bridge
# (ms_fxbridge); steady-turn maneuver, circle fits, trace recorder, parameter files.
SIM_SRCS += sim/ms_fxbridge.c sim/ms_maneuver.c
SIM_SRCS += sim/ms_circle.c sim/ms_trace.c sim/ms_steer_provider.c sim/ms_turn.c sim/ms_tirfile.c sim/ms_vehfile.c
