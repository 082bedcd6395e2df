# core/model/: the vehicle models (nonlinear, bicycle, PAC2002 tire, reference
# 8x8) -> $(LIBMODEL); only the axle-count and wheel-side constants of
# core/steer/ms_config.h come from outside.
MODEL_SRCS += core/model/ms_tire.c core/model/ms_pose.c core/model/ms_vehicle.c core/model/ms_vehicle_ref.c \
              core/model/ms_bicycle.c core/model/ms_model.c
