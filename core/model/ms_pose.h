/* ms_pose.h - the planar pose integrator both vehicle models share.
 *
 * Position and heading of the CoG in the ground frame from the body-fixed
 * velocities u, v and the yaw rate r of a step: the CoG moves along the exact
 * chord of the step's circular arc (heading at mid-step, arc length times
 * sinc), every coordinate a compensated (Kahan) sum, so ten thousands of small
 * steps do not drift even in single precision.  Caller-owned, no allocation.
 */
#ifndef MS_POSE_H
#define MS_POSE_H

#include "ms_real.h"

typedef struct {
    ms_real t, x, y, psi;          /* time (s), CoG position (m), heading (rad) */
    ms_real ct, cx, cy, cpsi;      /* their Kahan compensations */
} ms_pose;

/* Time 0 at (x_m, y_m) heading yaw_rad. */
void ms_pose_reset(ms_pose *p, ms_real x_m, ms_real y_m, ms_real yaw_rad);

/* One step of dt with the step's new velocities u, v (m/s, body frame) and
 * yaw rate r (rad/s); *cpsi, *spsi: cos and sin of the heading at the end of
 * the step (the mid-step ones rotated by half the step's yaw). */
void ms_pose_step(ms_pose *p, ms_real dt, ms_real u, ms_real v, ms_real r, ms_real *cpsi, ms_real *spsi);

#endif
