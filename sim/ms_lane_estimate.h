/* ms_lane_estimate.h - eq. 5.1's eight parameters estimated from the vehicle
 * and the course, without the GA (docs/maneuvers.md, "The lane change from the
 * vehicle": the derivation).
 *
 * 1. The steering's wheel-angle ratios at the speed: the in-process core
 *    (the run's maximum angles and steering strategy) steers a small
 *    reference angle until it has settled; every wheel's angle / the
 *    reference's.
 * 2. The linear bicycle model (core/model/ms_bicycle, METHOD.md 2.1) at the
 *    speed with those ratios: lateral-acceleration gain G (m/s^2 per degree of
 *    the reference wheel), yaw-rate gain, understeer gradient, and the mean
 *    delay T of the lateral acceleration after a step of steer,
 *    T = integral (1 - a_y(t) / a_y,ss) dt (the time shift of the CoG's
 *    lateral path behind the quasi-steady one, exact for a linear model).
 * 3. eq. 5.1's bracket a f(t - b) - c f(t - d), f(s) = 1 + cos(pi tanh s), with
 *    c = a moves the CoG, in the quasi-steady linear model, by
 *    Y = G a I (d - b), I = integral f = 2.2 s (computed), and leaves it
 *    heading straight again.  Y is the distance between the lane centres of the
 *    course; the move is centred (after the delay T) on the middle of each
 *    transition section, corrected for where the CoG sits in the body; the gap
 *    d - b is the one whose 5-95 % rise of the CoG's lateral path best fits the
 *    transition length less the body length, inside the thesis's gene range
 *    [0.15, 0.95] s.  So a1 = c1 = a2 = c2 = Y / (G I (d - b)).
 * 4. The one cheap solve (optional, the default of `--params auto`): the
 *    amplitudes scaled by k so that the nonlinear model's single lane change
 *    puts the CoG on the offset lane's centre line at that lane's middle;
 *    k by the secant method, at most MS_LANE_EST_MAX_RUNS single lane changes.
 */
#ifndef MS_LANE_ESTIMATE_H
#define MS_LANE_ESTIMATE_H

#include <stdbool.h>
#include <stdio.h>

#include "ms_dlc.h"
#include "ms_lanefn.h"
#include "ms_vehicle.h"

#define MS_LANE_EST_MAX_RUNS 8

typedef struct {
    ms_lane_params lp;           /* the estimate (the solve's, when it ran and converged) */
    ms_lane_params lp_linear;    /* the closed form alone (step 3) */
    double speed_mps;
    double lat_acc_gain;         /* G: m/s^2 per degree of the reference wheel (steady state) */
    double yaw_rate_gain;        /* deg/s per degree */
    double understeer_rad_per_mps2;
    double delay_s;              /* T */
    double bump_integral_s;      /* I */
    double lane_offset_m;        /* Y */
    double window_s;             /* transition length less the body, as time at the speed */
    double gap_s;                /* d - b */
    double rise_s;               /* 5-95 % rise of the quasi-steady lateral path with that gap */
    double t_mid1_s, t_mid2_s;   /* when the CoG (corrected) is at the middle of each transition */
    double scale;                /* k of the solve (1 without it) */
    unsigned nonlinear_runs;     /* single lane changes the solve ran */
    bool solved;                 /* the solve ran and converged (|y error| < 1 cm) */
} ms_lane_estimate;

/* The estimate for vehicle vp (n_axles steered by the thesis-sign maximum
 * angles mdeg, NULL = ms_dlc_default_angles_mdeg for 4 axles) on the course of
 * o (speed, course start, lane basis, steering strategy); solve: run step 4.
 * 0, or -1 with a reason in *why (static text): the core or the bicycle model
 * refused the vehicle, the steering gives no lateral acceleration, the
 * course could not be built, or the amplitude is outside eq. 5.1's limits. */
int ms_lane_estimate_run(const ms_vehicle_params *vp, const int32_t *mdeg, const ms_dlc_opts *o, bool solve,
                         ms_lane_estimate *e, const char **why);

/* key=value lines of the estimate: <prefix>params=, <prefix>lat_acc_gain=, ... */
void ms_lane_estimate_print(FILE *f, const char *prefix, const ms_lane_estimate *e);

#endif
