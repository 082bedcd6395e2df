/* ms_pose.c - the planar pose integrator, see ms_pose.h. */
#include "ms_pose.h"

#include "ms_rmath.h"

void ms_pose_reset(ms_pose *p, ms_real x_m, ms_real y_m, ms_real yaw_rad)
{
    p->t = 0;
    p->x = x_m;
    p->y = y_m;
    p->psi = yaw_rad;
    p->ct = p->cx = p->cy = p->cpsi = 0;
}

void ms_pose_step(ms_pose *p, ms_real dt, ms_real u, ms_real v, ms_real r, ms_real *cpsi, ms_real *spsi)
{
    /* exact chord of a circular arc over the step: heading at mid-step, length * sinc */
    const ms_real half = MS_R(0.5) * dt * r;
    const ms_real pm = p->psi + half;
    const ms_real cp = ms_cos(pm), sp = ms_sin(pm), k = dt * ms_sinc_small(half);
    ms_kahan_add(&p->x, &p->cx, k * (u * cp - v * sp));
    ms_kahan_add(&p->y, &p->cy, k * (u * sp + v * cp));
    ms_kahan_add(&p->psi, &p->cpsi, dt * r);
    ms_kahan_add(&p->t, &p->ct, dt);
    /* the heading at the end of the step: the mid-step one rotated by half */
    const ms_real ch = MS_R(1.0) - half * half * MS_R(0.5), shh = half * ms_sinc_small(half);
    *cpsi = cp * ch - sp * shh;
    *spsi = sp * ch + cp * shh;
}
