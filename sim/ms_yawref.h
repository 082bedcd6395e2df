/* ms_yawref.h - the yaw-rate overshoot of a maneuver: the vehicle's largest
 * |yaw rate| against the largest |yaw rate| its commanded wheel angles would
 * give in a steady state.
 *
 * For every recorded sample, the linear bicycle model (core/model/ms_bicycle,
 * METHOD.md 2.1) of the same vehicle gives the steady-state yaw rate of the
 * sample's commanded wheel angles (all axles: a steering strategy's rear angles
 * count) at the sample's forward speed.  The overshoot is
 *
 *     overshoot_pct = 100 (max_t |r(t)| / max_t |r_ss(t)| - 1),
 *
 * the step-steer definition of ISO 7401 (peak over steady value) carried to an
 * input that never holds: > 0 when the vehicle's yaw runs ahead of what its
 * steering asks for in a steady state (weak yaw damping), < 0 when it lags.
 */
#ifndef MS_YAWREF_H
#define MS_YAWREF_H

#include "ms_trace.h"
#include "ms_vehicle.h"

typedef struct {
    double peak_dps;          /* max |yaw rate| of the samples */
    double peak_t_s;          /* when */
    double ref_peak_dps;      /* max |steady-state yaw rate| of the samples' wheel angles */
    double ref_peak_t_s;      /* when */
    double overshoot_pct;     /* 100 (peak / ref_peak - 1) */
} ms_yaw_overshoot;

/* The overshoot over the samples of tr (taken at or above the model's minimum
 * speed); 0, or -1 when the vehicle is invalid, no sample qualifies or the
 * steering asks for no yaw at all (ref_peak 0). */
int ms_yaw_overshoot_of(const ms_vehicle_params *vp, const ms_trace *tr, ms_yaw_overshoot *out);

#endif
