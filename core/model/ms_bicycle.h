/* ms_bicycle.h - linear multi-axle bicycle model (METHOD.md 2.1).
 *
 *   m (v_dot + u r) = sum_i Fy_i,  Iz r_dot = sum_i x_i Fy_i,
 *   Fy_i = C_i a_i,  a_i = delta_i - (v + x_i r) / u      (METHOD.md signs)
 *
 * One equivalent tire per axle: delta_i is the mean of the axle's two wheel
 * angles, C_i the sum of both tires' cornering stiffnesses at the static load
 * (ms_tire_cornering_stiffness of the same ms_vehicle_params), so the two
 * models agree at small slip by construction of their inputs, not of their
 * outputs.  u is constant (held exactly), there is no roll and no load
 * transfer.  Reported slip angles use the tire sign of ms_tire.h
 * (slip_rad = -a_i), so both models report the same sign.
 *
 * Integrator: explicit Euler on (v, r) (their fixed point is the exact steady
 * state), positions from the mean heading of the step as in ms_vehicle.
 */
#ifndef MS_BICYCLE_H
#define MS_BICYCLE_H

#include <stdint.h>

#include "ms_vehicle.h"

/* Caller-owned state; fields are private to ms_bicycle.c. */
typedef struct {
    ms_vehicle_params p;
    uint8_t n_axles;
    ms_real dt, m, iz;
    ms_real c_axle[MS_MAX_AXLES];          /* N/rad, both tires */
    ms_real fz_static[MS_MAX_WHEELS];
    ms_pose pose;                          /* time, CoG position, heading */
    ms_real u, v, r, ay_prev;
} ms_bicycle;

/* Closed-form steady state for constant axle angles and speed. */
typedef struct {
    ms_real yaw_rate_radps;
    ms_real side_slip_rad;                 /* beta = atan(v / u) at the CoG (small angle: v/u) */
    ms_real v_mps;
    ms_real radius_cog_m;                  /* u / r */
    ms_real lat_acc_mps2;                  /* u r */
    ms_real understeer_gradient_rad_per_mps2; /* K of delta_eq = L/R + K a_y for the equivalent 2-axle */
    ms_real axle_slip_rad[MS_MAX_AXLES];   /* tire sign */
} ms_bicycle_steady;

/* Check params (same rules as the nonlinear model) and set the initial state. */
ms_veh_status ms_bicycle_init(ms_bicycle *b, const ms_vehicle_params *p,
                              const ms_vehicle_init_opts *ic, ms_vehicle_error *err);

/* Return to the initial condition keeping the parameters. */
ms_veh_status ms_bicycle_reset(ms_bicycle *b, const ms_vehicle_init_opts *ic, ms_vehicle_error *err);

/* One step at constant speed target_speed_mps (the model holds u = target). */
ms_veh_status ms_bicycle_step(ms_bicycle *b, const ms_real *steer_rad, ms_real target_speed_mps,
                              ms_vehicle_out *out, ms_vehicle_error *err);

/* Axle cornering stiffness used by the model (N/rad, both tires of axle a). */
ms_real ms_bicycle_axle_stiffness(const ms_bicycle *b, unsigned a);

/* Steady state for per-wheel angles steer_rad (averaged per axle) at speed u_mps.
 * Returns MS_VEH_E_PARAM when the system is singular (no steady state). */
ms_veh_status ms_bicycle_steady_state(const ms_bicycle *b, const ms_real *steer_rad, ms_real u_mps,
                                      ms_bicycle_steady *ss);

#endif
