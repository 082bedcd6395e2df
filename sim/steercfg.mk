# sim/: the steering configuration every program builds from maximum angles
# (ms_steercfg: --angles, --config, vehicle -> ms_steer_cfg, one range policy)
# steerd's node settings file (ms_nodecfg) and the steering strategy as text (ms_aws).
SIM_SRCS += sim/ms_steercfg.c sim/ms_nodecfg.c sim/ms_aws.c
