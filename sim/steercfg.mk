# sim/: the steering configuration every program builds from maximum angles
# (ms_steercfg: --angles, --config, vehicle -> ms_steer_cfg, one range policy)
# and steerd's node settings file (ms_nodecfg).
SIM_SRCS += sim/ms_steercfg.c sim/ms_nodecfg.c
