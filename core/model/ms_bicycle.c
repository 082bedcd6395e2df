/* ms_bicycle.c - linear multi-axle bicycle model, see ms_bicycle.h. */
#include "ms_bicycle.h"

#include <stddef.h>

#include "ms_rmath.h"

static ms_veh_status bfail(ms_vehicle_error *err, ms_veh_status code, const char *field)
{
    if (err) {
        err->code = code;
        err->field = field;
    }
    return code;
}

ms_veh_status ms_bicycle_reset(ms_bicycle *b, const ms_vehicle_init_opts *ic, ms_vehicle_error *err)
{
    const ms_veh_status st = ms_vehicle_init_opts_check(ic, err);
    if (st != MS_VEH_OK)
        return st;
    b->dt = ic->dt_s;
    ms_pose_reset(&b->pose, ic->x_m, ic->y_m, ic->yaw_rad);
    b->u = ic->speed_mps;
    b->v = 0;
    b->r = 0;
    b->ay_prev = 0;
    return MS_VEH_OK;
}

ms_veh_status ms_bicycle_init(ms_bicycle *b, const ms_vehicle_params *p,
                              const ms_vehicle_init_opts *ic, ms_vehicle_error *err)
{
    /* the nonlinear model's init validates the parameters and distributes the
     * static loads; the bicycle takes its cornering stiffnesses from them */
    ms_vehicle tmp;
    ms_veh_status st = ms_vehicle_init(&tmp, p, ic, err);
    if (st != MS_VEH_OK)
        return st;
    b->p = *p;
    b->n_axles = p->n_axles;
    b->m = p->mass_kg;
    b->iz = p->yaw_inertia_kgm2;
    for (unsigned a = 0; a < p->n_axles; a++)
        b->c_axle[a] = ms_tire_cornering_stiffness(&p->tire, tmp.fz_static[2 * a]) +
                       ms_tire_cornering_stiffness(&p->tire, tmp.fz_static[2 * a + 1]);
    for (unsigned a = 0; a < 2u * p->n_axles; a++)
        b->fz_static[a] = tmp.fz_static[a];
    return ms_bicycle_reset(b, ic, err);
}

ms_real ms_bicycle_axle_stiffness(const ms_bicycle *b, unsigned a)
{
    return a < b->n_axles ? b->c_axle[a] : MS_R(0.0);
}

ms_veh_status ms_bicycle_step(ms_bicycle *b, const ms_real *steer_rad, ms_real target_speed_mps,
                              ms_vehicle_out *out, ms_vehicle_error *err)
{
    const ms_vehicle_params *p = &b->p;
    const unsigned nw = 2u * b->n_axles;
    if (!ms_isfinite(target_speed_mps) || target_speed_mps < MS_VEH_MIN_SPEED_MPS ||
        target_speed_mps > MS_VEH_MAX_SPEED_MPS)
        return bfail(err, MS_VEH_E_SPEED_RANGE, "target_speed_mps");
    if (!steer_rad)
        return bfail(err, MS_VEH_E_STEER_RANGE, "steer_rad");
    for (unsigned i = 0; i < nw; i++)
        if (!ms_isfinite(steer_rad[i]) || ms_fabs(steer_rad[i]) > MS_VEH_MAX_STEER_RAD)
            return bfail(err, MS_VEH_E_STEER_RANGE, "steer_rad");

    const ms_real dt = b->dt;
    b->u = target_speed_mps;    /* constant forward speed (METHOD.md 2.1) */
    ms_real sfy = 0, smz = 0;
    for (unsigned a = 0; a < b->n_axles; a++) {
        ms_real delta = MS_R(0.5) * (steer_rad[2 * a] + steer_rad[2 * a + 1]);
        ms_real alpha = delta - (b->v + p->axle[a].x_m * b->r) / b->u;  /* METHOD.md sign */
        ms_real fy = b->c_axle[a] * alpha;
        sfy += fy;
        smz += p->axle[a].x_m * fy;
        for (unsigned s = 0; s < 2; s++) {
            unsigned i = 2 * a + s;
            out->steer_rad[i] = steer_rad[i];
            out->slip_rad[i] = -alpha;          /* tire sign of ms_tire.h */
            out->kappa[i] = 0;
            out->fx_n[i] = 0;
            out->fy_n[i] = MS_R(0.5) * fy;
            out->fz_n[i] = b->fz_static[i];
        }
    }
    ms_real ay = sfy / b->m;
    ms_real r0 = b->r;
    b->v += dt * (ay - b->u * r0);
    b->r += dt * smz / b->iz;
    ms_real cpsi, spsi;   /* heading at the end of the step */
    ms_pose_step(&b->pose, dt, b->u, b->v, b->r, &cpsi, &spsi);
    b->ay_prev = ay;
    if (!ms_isfinite(b->v) || !ms_isfinite(b->r) || !ms_isfinite(b->pose.x) || !ms_isfinite(b->pose.y))
        return bfail(err, MS_VEH_E_NONFINITE, "state");

    out->t_s = b->pose.t;
    out->x_m = b->pose.x;
    out->y_m = b->pose.y;
    out->yaw_rad = b->pose.psi;
    const ms_real sd[2] = { ms_sin(steer_rad[0]), ms_sin(steer_rad[1]) };
    const ms_real cd[2] = { ms_cos(steer_rad[0]), ms_cos(steer_rad[1]) };
    ms_vehicle_out_markers(p, cpsi, spsi, sd, cd, out);
    out->u_mps = b->u;
    out->v_mps = b->v;
    out->speed_mps = ms_sqrt(b->u * b->u + b->v * b->v);
    out->yaw_rate_radps = b->r;
    out->roll_rad = 0;
    out->roll_rate_radps = 0;
    out->lat_acc_cog_mps2 = ay;
    out->lat_acc_body_mps2 = ay;
    out->lon_acc_mps2 = 0;
    out->throttle = 0;
    out->brake = 0;
    out->lifted = 0;
    out->on_stop = 0;
    out->n_axles = b->n_axles;
    for (unsigned i = nw; i < MS_MAX_WHEELS; i++) {
        out->steer_rad[i] = out->slip_rad[i] = out->kappa[i] = 0;
        out->fx_n[i] = out->fy_n[i] = out->fz_n[i] = 0;
    }
    return MS_VEH_OK;
}

ms_veh_status ms_bicycle_steady_state(const ms_bicycle *b, const ms_real *steer_rad, ms_real u_mps,
                                      ms_bicycle_steady *ss)
{
    const ms_vehicle_params *p = &b->p;
    if (!ms_isfinite(u_mps) || u_mps < MS_VEH_MIN_SPEED_MPS || u_mps > MS_VEH_MAX_SPEED_MPS)
        return MS_VEH_E_SPEED_RANGE;
    ms_real c0 = 0, c1 = 0, c2 = 0, d0 = 0, d1 = 0;
    for (unsigned a = 0; a < b->n_axles; a++) {
        ms_real c = b->c_axle[a], x = p->axle[a].x_m;
        ms_real delta = MS_R(0.5) * (steer_rad[2 * a] + steer_rad[2 * a + 1]);
        c0 += c;
        c1 += c * x;
        c2 += c * x * x;
        d0 += c * delta;
        d1 += c * x * delta;
    }
    /* [c0, c1/u + m u; c1, c2/u] [v/u; r] = [d0; d1] */
    ms_real u = u_mps;
    ms_real a12 = c1 / u + b->m * u, a22 = c2 / u;
    ms_real det = c0 * a22 - a12 * c1;
    if (!(ms_fabs(det) > MS_R(1e-9) * (ms_fabs(c0 * a22) + ms_fabs(a12 * c1))))
        return MS_VEH_E_PARAM;
    ms_real vu = (d0 * a22 - a12 * d1) / det;
    ms_real r = (c0 * d1 - c1 * d0) / det;
    ss->yaw_rate_radps = r;
    ss->v_mps = vu * u;
    ss->side_slip_rad = vu;
    ss->radius_cog_m = (r != MS_R(0.0)) ? u / r : MS_R(0.0);
    ss->lat_acc_mps2 = u * r;
    /* curvature r/u = k0 / (1 - c1 m u^2 / (c0 c2 - c1^2)), i.e. k0 = k + K' a_y with
     * K' = -c1 m / (c0 c2 - c1^2); K = L K' with L = first-to-last axle distance is the
     * classical Wf/Cf - Wr/Cr for two axles (positive = understeer) */
    ms_real dd = c0 * c2 - c1 * c1;
    ms_real l = p->axle[0].x_m - p->axle[b->n_axles - 1].x_m;
    ss->understeer_gradient_rad_per_mps2 = (dd != MS_R(0.0)) ? -c1 * b->m / dd * l : MS_R(0.0);
    for (unsigned a = 0; a < b->n_axles; a++) {
        ms_real delta = MS_R(0.5) * (steer_rad[2 * a] + steer_rad[2 * a + 1]);
        ss->axle_slip_rad[a] = -(delta - vu - p->axle[a].x_m * r / u);
    }
    for (unsigned a = b->n_axles; a < MS_MAX_AXLES; a++)
        ss->axle_slip_rad[a] = 0;
    return MS_VEH_OK;
}
