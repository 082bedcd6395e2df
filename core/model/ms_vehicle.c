/* ms_vehicle.c - nonlinear multi-axle vehicle model, see ms_vehicle.h. */
#include "ms_vehicle.h"

#include <stddef.h>

#include "ms_rmath.h"


const char *ms_vehicle_status_name(ms_veh_status s)
{
    switch (s) {
    case MS_VEH_OK: return "ok";
    case MS_VEH_E_PARAM: return "parameter out of range";
    case MS_VEH_E_TIRE: return "tire parameter out of range";
    case MS_VEH_E_STEER_RANGE: return "steer angle out of range";
    case MS_VEH_E_SPEED_RANGE: return "speed out of range";
    case MS_VEH_E_DT: return "time step out of range";
    case MS_VEH_E_NONFINITE: return "state not finite";
    case MS_VEH_E_ROLLOVER: return "vehicle rolled over";
    }
    return "unknown";
}

static ms_veh_status fail(ms_vehicle_error *err, ms_veh_status code, const char *field)
{
    if (err) {
        err->code = code;
        err->field = field;
    }
    return code;
}

static int fin_pos(ms_real x) { return ms_isfinite(x) && x > MS_R(0.0); }
static int fin_nonneg(ms_real x) { return ms_isfinite(x) && x >= MS_R(0.0); }

/* Field names for the per-axle messages (static strings, no formatting in core). */
static const char *const axle_field[MS_MAX_AXLES][7] = {
#define AX(n) { "axle" #n ".x_m", "axle" #n ".track_m", "axle" #n ".unsprung_mass_kg", \
                "axle" #n ".spring_rate_n_per_m", "axle" #n ".roll_stiffness_share",   \
                "axle" #n ".roll_centre_height_m", "axle" #n ".drive_share" }
    AX(1), AX(2), AX(3), AX(4), AX(5), AX(6)
#undef AX
};

/* Field names of the suspension-travel keys (bump, rebound travel; bump, rebound stop rate). */
static const char *const axle_travel_field[MS_MAX_AXLES][4] = {
#define AX(n) { "axle" #n ".bump_travel_m", "axle" #n ".rebound_travel_m", \
                "axle" #n ".bump_stop_rate_n_per_m", "axle" #n ".rebound_stop_rate_n_per_m" }
    AX(1), AX(2), AX(3), AX(4), AX(5), AX(6)
#undef AX
};

static const char *const axle_order_field[MS_MAX_AXLES] = {
    "axle1.x_m",
    "axle2.x_m (must be below axle1.x_m: axles are listed front to rear)",
    "axle3.x_m (must be below axle2.x_m: axles are listed front to rear)",
    "axle4.x_m (must be below axle3.x_m: axles are listed front to rear)",
    "axle5.x_m (must be below axle4.x_m: axles are listed front to rear)",
    "axle6.x_m (must be below axle5.x_m: axles are listed front to rear)",
};

/* Axle load change per N m of pitch moment (positive moment = nose down)
 * from the suspension compliance: a rigid body on springs k_i at x_i carries
 * force F and moment M with F_i = k_i (z - theta x_i).  Exact for 2 axles,
 * the compliance solution of the statically indeterminate case for more. */
static void compliance(const ms_vehicle_params *p, ms_real *per_force, ms_real *per_moment, ms_real *det_out)
{
    ms_real k0 = 0, k1 = 0, k2 = 0;
    for (unsigned a = 0; a < p->n_axles; a++) {
        ms_real k = MS_R(2.0) * p->axle[a].spring_rate_n_per_m;
        k0 += k;
        k1 += k * p->axle[a].x_m;
        k2 += k * p->axle[a].x_m * p->axle[a].x_m;
    }
    /* [k0 -k1; k1 -k2] [z; theta] = [F; M] */
    ms_real det = k1 * k1 - k0 * k2;
    *det_out = det;
    for (unsigned a = 0; a < p->n_axles; a++) {
        ms_real k = MS_R(2.0) * p->axle[a].spring_rate_n_per_m;
        ms_real x = p->axle[a].x_m;
        /* z = (-k2 F + k1 M)/det, theta = (k0 M - k1 F)/det */
        per_force[a] = k * ((-k2) - (-k1) * x) / det;    /* dF_i/dF */
        per_moment[a] = k * (k1 - k0 * x) / det;         /* dF_i/dM */
    }
}

ms_veh_status ms_vehicle_check(const ms_vehicle_params *p, ms_vehicle_error *err)
{
    if (!p)
        return fail(err, MS_VEH_E_PARAM, "params");
    if (p->n_axles < 2 || p->n_axles > MS_MAX_AXLES)
        return fail(err, MS_VEH_E_PARAM, "n_axles");
    if (!fin_pos(p->mass_kg) || p->mass_kg > MS_R(1e6))
        return fail(err, MS_VEH_E_PARAM, "mass_kg");
    if (!fin_pos(p->cog_height_m) || p->cog_height_m > MS_R(5.0))
        return fail(err, MS_VEH_E_PARAM, "cog_height_m");
    if (!fin_pos(p->yaw_inertia_kgm2))
        return fail(err, MS_VEH_E_PARAM, "yaw_inertia_kgm2");
    if (!fin_pos(p->roll_inertia_kgm2))
        return fail(err, MS_VEH_E_PARAM, "roll_inertia_kgm2");
    if (!fin_pos(p->roll_stiffness_nm_per_rad))
        return fail(err, MS_VEH_E_PARAM, "roll_stiffness_nm_per_rad");
    if (!fin_nonneg(p->roll_damping_nms_per_rad))
        return fail(err, MS_VEH_E_PARAM, "roll_damping_nms_per_rad");
    if (!fin_pos(p->wheel_inertia_kgm2))
        return fail(err, MS_VEH_E_PARAM, "wheel_inertia_kgm2");
    if (!fin_nonneg(p->drive_torque_max_nm))
        return fail(err, MS_VEH_E_PARAM, "drive_torque_max_nm");
    if (!fin_nonneg(p->brake_torque_max_nm))
        return fail(err, MS_VEH_E_PARAM, "brake_torque_max_nm");
    if (!fin_nonneg(p->drag_area_m2))
        return fail(err, MS_VEH_E_PARAM, "drag_area_m2");
    if (!fin_nonneg(p->air_density_kg_per_m3) || p->air_density_kg_per_m3 > MS_R(2.0))
        return fail(err, MS_VEH_E_PARAM, "air_density_kg_per_m3");
    if (!fin_pos(p->body_front_m))
        return fail(err, MS_VEH_E_PARAM, "body_front_m");
    if (!fin_pos(p->body_rear_m))
        return fail(err, MS_VEH_E_PARAM, "body_rear_m");
    if (!fin_pos(p->body_width_m))
        return fail(err, MS_VEH_E_PARAM, "body_width_m");
    if (!fin_pos(p->overall_width_m) || p->overall_width_m > MS_R(10.0))
        return fail(err, MS_VEH_E_PARAM, "overall_width_m");
    if (p->body_width_m > p->overall_width_m)
        return fail(err, MS_VEH_E_PARAM, "body_width_m (the corner markers cannot be wider than overall_width_m)");
    if (!fin_nonneg(p->speed_kp_per_mps))
        return fail(err, MS_VEH_E_PARAM, "speed_kp_per_mps");
    if (!fin_nonneg(p->speed_ki_per_m))
        return fail(err, MS_VEH_E_PARAM, "speed_ki_per_m");

    const char *tf = NULL;
    if (ms_tire_check(&p->tire, &tf) != MS_TIRE_OK)
        return fail(err, MS_VEH_E_TIRE, tf);

    ms_real roll_sum = 0, drive_sum = 0, mu = 0;
    for (unsigned a = 0; a < p->n_axles; a++) {
        const ms_axle_params *ax = &p->axle[a];
        if (!ms_isfinite(ax->x_m) || ms_fabs(ax->x_m) > MS_R(20.0))
            return fail(err, MS_VEH_E_PARAM, axle_field[a][0]);
        if (a > 0 && !(ax->x_m < p->axle[a - 1].x_m))
            return fail(err, MS_VEH_E_PARAM, axle_order_field[a]);
        if (!fin_pos(ax->track_m) || ax->track_m > MS_R(5.0) || ax->track_m <= p->tire.width_m)
            return fail(err, MS_VEH_E_PARAM, axle_field[a][1]);
        if (!fin_nonneg(ax->unsprung_mass_kg))
            return fail(err, MS_VEH_E_PARAM, axle_field[a][2]);
        if (!fin_pos(ax->spring_rate_n_per_m))
            return fail(err, MS_VEH_E_PARAM, axle_field[a][3]);
        if (!fin_nonneg(ax->roll_stiffness_share) || ax->roll_stiffness_share > MS_R(1.0))
            return fail(err, MS_VEH_E_PARAM, axle_field[a][4]);
        if (!fin_nonneg(ax->roll_centre_height_m) || ax->roll_centre_height_m >= p->cog_height_m)
            return fail(err, MS_VEH_E_PARAM, axle_field[a][5]);
        if (!fin_nonneg(ax->drive_share) || ax->drive_share > MS_R(1.0))
            return fail(err, MS_VEH_E_PARAM, axle_field[a][6]);
        if (!fin_pos(ax->bump_travel_m) || ax->bump_travel_m > MS_R(1.0))
            return fail(err, MS_VEH_E_PARAM, axle_travel_field[a][0]);
        if (!fin_pos(ax->rebound_travel_m) || ax->rebound_travel_m > MS_R(1.0))
            return fail(err, MS_VEH_E_PARAM, axle_travel_field[a][1]);
        if (!fin_pos(ax->bump_stop_rate_n_per_m))
            return fail(err, MS_VEH_E_PARAM, axle_travel_field[a][2]);
        if (!fin_pos(ax->rebound_stop_rate_n_per_m))
            return fail(err, MS_VEH_E_PARAM, axle_travel_field[a][3]);
        if (ax->track_m + p->tire.width_m > p->overall_width_m)
            return fail(err, MS_VEH_E_PARAM, "overall_width_m (narrower than an axle's track + tire width)");
        roll_sum += ax->roll_stiffness_share;
        drive_sum += ax->drive_share;
        mu += ax->unsprung_mass_kg;
    }
    if (ms_fabs(roll_sum - MS_R(1.0)) > MS_R(1e-3))
        return fail(err, MS_VEH_E_PARAM, "axleN.roll_stiffness_share (sum must be 1)");
    if (ms_fabs(drive_sum - MS_R(1.0)) > MS_R(1e-3))
        return fail(err, MS_VEH_E_PARAM, "axleN.drive_share (sum must be 1)");
    if (mu >= MS_R(0.8) * p->mass_kg)
        return fail(err, MS_VEH_E_PARAM, "axleN.unsprung_mass_kg (sum must be < 0.8 mass_kg)");
    if (p->axle[0].x_m <= MS_R(0.0) || p->axle[p->n_axles - 1].x_m >= MS_R(0.0))
        return fail(err, MS_VEH_E_PARAM, "axleN.x_m (the CoG must lie between the first and last axle)");

    /* sprung CoG above the roll axis, static loads positive */
    ms_real ms_ = p->mass_kg - mu;
    ms_real hu = p->tire.unloaded_radius_m;
    ms_real hs = (p->mass_kg * p->cog_height_m - mu * hu) / ms_;
    ms_real pf[MS_MAX_AXLES], pm[MS_MAX_AXLES], det;
    compliance(p, pf, pm, &det);
    ms_real msx = 0;
    for (unsigned a = 0; a < p->n_axles; a++)
        msx += p->axle[a].unsprung_mass_kg * p->axle[a].x_m;
    ms_real ws = ms_ * MS_G_MPS2, mstat = -msx * MS_G_MPS2;
    ms_real hrc = 0;
    for (unsigned a = 0; a < p->n_axles; a++) {
        ms_real fa = pf[a] * ws + pm[a] * mstat;
        if (!(fa > MS_R(0.0)))
            return fail(err, MS_VEH_E_PARAM, "axleN.spring_rate_n_per_m (an axle would carry no sprung load)");
        hrc += fa / ws * p->axle[a].roll_centre_height_m;
    }
    if (!(hs - hrc > MS_R(0.01)))
        return fail(err, MS_VEH_E_PARAM, "cog_height_m (sprung CoG not above the roll axis)");
    if (!(p->roll_stiffness_nm_per_rad > MS_R(1.05) * ms_ * MS_G_MPS2 * (hs - hrc)))
        return fail(err, MS_VEH_E_PARAM, "roll_stiffness_nm_per_rad (below the gravity roll moment: body would capsize)");
    if (err) {
        err->code = MS_VEH_OK;
        err->field = NULL;
    }
    return MS_VEH_OK;
}

ms_veh_status ms_vehicle_init_opts_check(const ms_vehicle_init_opts *ic, ms_vehicle_error *err)
{
    if (!ic)
        return fail(err, MS_VEH_E_PARAM, "init_opts");
    if (!ms_isfinite(ic->dt_s) || ic->dt_s <= MS_R(0.0) || ic->dt_s > MS_VEH_MAX_DT_S)
        return fail(err, MS_VEH_E_DT, "dt_s");
    if (!ms_isfinite(ic->speed_mps) || ic->speed_mps < MS_VEH_MIN_SPEED_MPS ||
        ic->speed_mps > MS_VEH_MAX_SPEED_MPS)
        return fail(err, MS_VEH_E_SPEED_RANGE, "speed_mps");
    if (!ms_isfinite(ic->x_m) || !ms_isfinite(ic->y_m) || !ms_isfinite(ic->yaw_rad))
        return fail(err, MS_VEH_E_PARAM, "x_m/y_m/yaw_rad");
    return MS_VEH_OK;
}

ms_veh_status ms_vehicle_reset(ms_vehicle *v, const ms_vehicle_init_opts *ic, ms_vehicle_error *err)
{
    ms_veh_status st = ms_vehicle_init_opts_check(ic, err);
    if (st != MS_VEH_OK)
        return st;
    const ms_vehicle_params *p = &v->p;
    v->dt = ic->dt_s;
    ms_pose_reset(&v->pose, ic->x_m, ic->y_m, ic->yaw_rad);
    v->u = ic->speed_mps;
    v->v = 0;
    v->r = 0;
    v->phi = 0;
    v->phid = 0;
    v->speed_int = 0;
    v->ax_prev = 0;
    v->ay_prev = 0;
    for (unsigned i = 0; i < 2u * p->n_axles; i++) {
        v->omega[i] = ic->speed_mps / ms_tire_rolling_radius(&p->tire, v->fz_static[i]);
        v->alpha_rel[i] = 0;
        v->delta_last[i] = 0;
        v->cd[i] = 1;
        v->sd[i] = 0;
    }
    /* Start the integral at the steady drive demand of straight running so a
     * constant-speed maneuver does not begin with a speed dip. */
    ms_real frr = 0;
    for (unsigned i = 0; i < 2u * p->n_axles; i++)
        frr += p->tire.qsy1 * v->fz_static[i] * p->tire.unloaded_radius_m /
               ms_tire_rolling_radius(&p->tire, v->fz_static[i]);
    ms_real fdrag = MS_R(0.5) * p->air_density_kg_per_m3 * p->drag_area_m2 * v->u * v->u;
    ms_real rr = ms_tire_rolling_radius(&p->tire, p->mass_kg * MS_G_MPS2 / (ms_real)(2u * p->n_axles));
    if (p->drive_torque_max_nm > MS_R(0.0) && p->speed_ki_per_m > MS_R(0.0))
        v->speed_int = (frr + fdrag) * rr / p->drive_torque_max_nm / p->speed_ki_per_m;
    return MS_VEH_OK;
}

ms_veh_status ms_vehicle_init(ms_vehicle *v, const ms_vehicle_params *p,
                              const ms_vehicle_init_opts *ic, ms_vehicle_error *err)
{
    ms_veh_status st = ms_vehicle_check(p, err);
    if (st != MS_VEH_OK)
        return st;
    st = ms_vehicle_init_opts_check(ic, err);
    if (st != MS_VEH_OK)
        return st;
    v->p = *p;
    ms_real mu = 0, msx = 0;
    for (unsigned a = 0; a < p->n_axles; a++) {
        mu += p->axle[a].unsprung_mass_kg;
        msx += p->axle[a].unsprung_mass_kg * p->axle[a].x_m;
    }
    v->m_s = p->mass_kg - mu;
    ms_real hu = p->tire.unloaded_radius_m;
    v->h_s = (p->mass_kg * p->cog_height_m - mu * hu) / v->m_s;
    ms_real pf[MS_MAX_AXLES], pm[MS_MAX_AXLES], det;
    compliance(p, pf, pm, &det);
    ms_real ws = v->m_s * MS_G_MPS2, mstat = -msx * MS_G_MPS2;
    ms_real hrc = 0;
    for (unsigned a = 0; a < p->n_axles; a++) {
        const ms_axle_params *ax = &p->axle[a];
        ms_real fs = pf[a] * ws + pm[a] * mstat;   /* sprung load of the axle */
        ms_real fa = fs + ax->unsprung_mass_kg * MS_G_MPS2;
        v->fz_static[2 * a] = MS_R(0.5) * fa;
        v->fz_static[2 * a + 1] = MS_R(0.5) * fa;
        v->lon_coef[a] = pm[a];
        hrc += fs / ws * ax->roll_centre_height_m;
        /* load transfer per m/s^2 of lateral acceleration through the roll
         * centre (sprung share) and the unsprung mass, per unit track */
        v->lat_coef[a] = (fs / MS_G_MPS2 * ax->roll_centre_height_m + ax->unsprung_mass_kg * hu) / ax->track_m;
    }
    v->hrc_avg = hrc;
    v->d_roll = v->h_s - hrc;
    v->ixx_eff = p->roll_inertia_kgm2 + v->m_s * v->d_roll * v->d_roll;
    return ms_vehicle_reset(v, ic, err);
}

ms_real ms_vehicle_static_fz(const ms_vehicle *v, unsigned wheel)
{
    return wheel < 2u * v->p.n_axles ? v->fz_static[wheel] : MS_R(0.0);
}

void ms_vehicle_out_markers(const ms_vehicle_params *p, ms_real cpsi, ms_real spsi, const ms_real *sin_steer,
                            const ms_real *cos_steer, ms_vehicle_out *out)
{
    const ms_real x = out->x_m, y = out->y_m;
    const ms_real bxs[4] = { p->body_front_m, p->body_front_m, -p->body_rear_m, -p->body_rear_m };
    const ms_real bys[4] = { MS_R(0.5) * p->body_width_m, MS_R(-0.5) * p->body_width_m,
                             MS_R(0.5) * p->body_width_m, MS_R(-0.5) * p->body_width_m };
    for (unsigned c = 0; c < 4; c++) {
        out->corner_x_m[c] = x + bxs[c] * cpsi - bys[c] * spsi;
        out->corner_y_m[c] = y + bxs[c] * spsi + bys[c] * cpsi;
    }
    /* curb point: outer edge of the front tire's contact patch, on the wheel's lateral axis */
    for (unsigned s = 0; s < 2; s++) {
        ms_real sign = (s == MS_LEFT) ? MS_R(1.0) : MS_R(-1.0);
        ms_real hw = MS_R(0.5) * p->tire.width_m * sign;
        ms_real bx = p->axle[0].x_m - hw * sin_steer[s];
        ms_real by = sign * MS_R(0.5) * p->axle[0].track_m + hw * cos_steer[s];
        out->curb_x_m[s] = x + bx * cpsi - by * spsi;
        out->curb_y_m[s] = y + bx * spsi + by * cpsi;
    }
}

/* Force of the stops at suspension travel c (m from static, + = bump): 0 between
 * the stops, the stop's rate times the penetration beyond one (negative in
 * rebound: the stop pulls the wheel up with the body). */
static ms_real stop_force(const ms_axle_params *ax, ms_real c)
{
    if (c > ax->bump_travel_m)
        return ax->bump_stop_rate_n_per_m * (c - ax->bump_travel_m);
    if (c < -ax->rebound_travel_m)
        return ax->rebound_stop_rate_n_per_m * (c + ax->rebound_travel_m);
    return MS_R(0.0);
}

ms_veh_status ms_vehicle_step(ms_vehicle *v, const ms_real *steer_rad, ms_real target_speed_mps,
                              ms_vehicle_out *out, ms_vehicle_error *err)
{
    const ms_vehicle_params *p = &v->p;
    const unsigned nw = 2u * p->n_axles;
    const ms_real dt = v->dt;

    if (!ms_isfinite(target_speed_mps) || target_speed_mps < MS_VEH_MIN_SPEED_MPS ||
        target_speed_mps > MS_VEH_MAX_SPEED_MPS)
        return fail(err, MS_VEH_E_SPEED_RANGE, "target_speed_mps");
    if (!steer_rad)
        return fail(err, MS_VEH_E_STEER_RANGE, "steer_rad");
    for (unsigned i = 0; i < nw; i++)
        if (!ms_isfinite(steer_rad[i]) || ms_fabs(steer_rad[i]) > MS_VEH_MAX_STEER_RAD)
            return fail(err, MS_VEH_E_STEER_RANGE, "steer_rad");
    if (!(v->u >= MS_VEH_MIN_SPEED_MPS) || !(v->u <= MS_VEH_MAX_SPEED_MPS))
        return fail(err, MS_VEH_E_SPEED_RANGE, "u_mps (vehicle speed left the model's range)");
    if (!(ms_fabs(v->phi) <= MS_VEH_MAX_ROLL_RAD))
        return fail(err, MS_VEH_E_ROLLOVER, "roll_rad (body roll beyond 30 deg)");

    /* velocity controller (PI with clamped integral): one demand in [-1, 1],
     * positive = throttle, negative = brake */
    ms_real e = target_speed_mps - v->u;
    ms_real dem = p->speed_kp_per_mps * e + p->speed_ki_per_m * v->speed_int;
    ms_real throttle = ms_clamp(dem, MS_R(0.0), MS_R(1.0));
    ms_real brake = ms_clamp(-dem, MS_R(0.0), MS_R(1.0));
    /* anti-windup: integrate only while the demand is not saturated in the error's direction */
    if (!((dem >= MS_R(1.0) && e > MS_R(0.0)) || (dem <= MS_R(-1.0) && e < MS_R(0.0))))
        v->speed_int += e * dt;

    /* quasi-static vertical loads from the previous step's accelerations */
    ms_real fz[MS_MAX_WHEELS];
    uint16_t lifted = 0, on_stop = 0;
    ms_real mpitch = -p->mass_kg * v->ax_prev * p->cog_height_m;
    ms_real mroll = p->roll_stiffness_nm_per_rad * v->phi + p->roll_damping_nms_per_rad * v->phid;
    /* roll moment on the body beyond mroll: the stops' force pairs, less what a lifted wheel's
     * axle cannot carry (0 while no wheel touches a stop or leaves the ground) */
    ms_real mroll_extra = 0;
    for (unsigned a = 0; a < p->n_axles; a++) {
        const ms_axle_params *ax = &p->axle[a];
        ms_real dhalf = MS_R(0.5) * v->lon_coef[a] * mpitch;
        ms_real half = v->fz_static[2 * a] + dhalf;
        ms_real dfz = ax->roll_stiffness_share * mroll / ax->track_m + v->lat_coef[a] * v->ay_prev;
        /* suspension travel from static (+ = bump): the pitch deflection, and the roll at half
         * the track (positive roll = right side down); the tire's share of it is neglected */
        ms_real heave = dhalf / ax->spring_rate_n_per_m, hroll = MS_R(0.5) * ax->track_m * v->phi;
        ms_real sl = stop_force(ax, heave - hroll), sr = stop_force(ax, heave + hroll);
        if (sl != MS_R(0.0) || sr != MS_R(0.0)) {
            /* the stops act in the axle's roll mode: their force pair moves load across the axle */
            ms_real dstop = MS_R(0.5) * (sr - sl);
            dfz += dstop;
            mroll_extra += dstop * ax->track_m;
            on_stop |= (uint16_t)((sl != MS_R(0.0) ? 1u : 0u) << (2 * a));
            on_stop |= (uint16_t)((sr != MS_R(0.0) ? 1u : 0u) << (2 * a + 1));
        }
        ms_real fl = half - dfz, fr = half + dfz;
        if (fl < MS_R(0.0) || fr < MS_R(0.0)) {
            /* a wheel leaves the ground: the axle carries its load on the other wheel, and no
             * more roll moment than that; the body's roll equation sees the difference */
            ms_real hp = ms_max(half, MS_R(0.0));
            ms_real d = ms_clamp(dfz, -hp, hp);
            mroll_extra += (d - dfz) * ax->track_m;
            lifted |= (uint16_t)((fl < MS_R(0.0) ? 1u : 0u) << (2 * a));
            lifted |= (uint16_t)((fr < MS_R(0.0) ? 1u : 0u) << (2 * a + 1));
            fl = hp - d;
            fr = hp + d;
        }
        fz[2 * a] = fl;
        fz[2 * a + 1] = fr;
    }

    /* wheels: kinematics, relaxation, forces, spin */
    ms_real sfx = 0, sfy = 0, smz = 0;
    for (unsigned a = 0; a < p->n_axles; a++) {
        const ms_axle_params *ax = &p->axle[a];
        ms_real tdrive = throttle * p->drive_torque_max_nm * ax->drive_share * MS_R(0.5);
        for (unsigned s = 0; s < 2; s++) {
            unsigned i = 2 * a + s;
            ms_real yw = (s == MS_LEFT) ? MS_R(0.5) * ax->track_m : MS_R(-0.5) * ax->track_m;
            if (steer_rad[i] != v->delta_last[i]) {   /* angles change only at the steering period */
                v->delta_last[i] = steer_rad[i];
                v->cd[i] = ms_cos(steer_rad[i]);
                v->sd[i] = ms_sin(steer_rad[i]);
            }
            ms_real c = v->cd[i], sn = v->sd[i];
            ms_real vxb = v->u - v->r * yw, vyb = v->v + v->r * ax->x_m;
            ms_real vx = vxb * c + vyb * sn, vy = -vxb * sn + vyb * c;
            ms_real avx = ms_max(ms_fabs(vx), MS_VEH_MIN_SPEED_MPS * MS_R(0.5));
            ms_real alpha_kin = ms_atan(vy / avx);

            ms_tire_load ld;
            ms_tire_set_load(&p->tire, fz[i], &ld);
            ms_real re = ms_tire_rolling_radius(&p->tire, fz[i]);
            /* lateral relaxation, implicit Euler: stable for any step, same fixed point */
            if (ld.sigma_alpha_m > MS_R(1e-4)) {
                ms_real k = avx * dt / ld.sigma_alpha_m;
                v->alpha_rel[i] = (v->alpha_rel[i] + k * alpha_kin) / (MS_R(1.0) + k);
            } else {
                v->alpha_rel[i] = alpha_kin;
            }
            ms_real kappa = (v->omega[i] * re - vx) / avx;
            /* the right-side tire is the left one mounted mirrored (TYRESIDE):
             * its conicity/ply-steer offsets act mirrored, so the vehicle is symmetric */
            ms_tire_force f;
            if (s == MS_LEFT) {
                ms_tire_force_eval(&p->tire, &ld, kappa, v->alpha_rel[i], &f);
            } else {
                ms_tire_force_eval(&p->tire, &ld, kappa, -v->alpha_rel[i], &f);
                f.fy_n = -f.fy_n;
            }

            /* wheel spin, linearly implicit in the slip stiffness (the stiff mode) */
            ms_real trr = p->tire.qsy1 * fz[i] * p->tire.unloaded_radius_m;
            ms_real tnet = tdrive - brake * p->brake_torque_max_nm - trr - re * f.fx_n;
            ms_real jac = re * re * ld.kx / avx;
            ms_real w = v->omega[i] + dt * tnet / (p->wheel_inertia_kgm2 + dt * jac);
            v->omega[i] = w > MS_R(0.0) ? w : MS_R(0.0);

            ms_real fxb = f.fx_n * c - f.fy_n * sn, fyb = f.fx_n * sn + f.fy_n * c;
            sfx += fxb;
            sfy += fyb;
            smz += ax->x_m * fyb - yw * fxb;
            out->steer_rad[i] = steer_rad[i];
            out->slip_rad[i] = v->alpha_rel[i];
            out->kappa[i] = kappa;
            out->fx_n[i] = f.fx_n;
            out->fy_n[i] = f.fy_n;
            out->fz_n[i] = fz[i];
        }
    }
    ms_real fdrag = MS_R(0.5) * p->air_density_kg_per_m3 * p->drag_area_m2 * v->u * ms_fabs(v->u);
    ms_real ax_ = (sfx - fdrag) / p->mass_kg;   /* u_dot - v r */
    ms_real ay_ = sfy / p->mass_kg;             /* v_dot + u r */
    ms_real rdot = smz / p->yaw_inertia_kgm2;
    ms_real sphi = ms_sin(v->phi), cphi = ms_cos(v->phi);
    ms_real phidd = (v->m_s * v->d_roll * (ay_ * cphi + MS_G_MPS2 * sphi) -
                     p->roll_stiffness_nm_per_rad * v->phi - p->roll_damping_nms_per_rad * v->phid - mroll_extra) /
                    v->ixx_eff;

    /* semi-implicit Euler: velocities, then positions with the new velocities */
    ms_real u0 = v->u, v0 = v->v, r0 = v->r;
    v->u = u0 + dt * (ax_ + v0 * r0);
    v->v = v0 + dt * (ay_ - u0 * r0);
    v->r = r0 + dt * rdot;
    v->phid += dt * phidd;
    v->phi += dt * v->phid;
    ms_real cpsi, spsi;   /* heading at the end of the step */
    ms_pose_step(&v->pose, dt, v->u, v->v, v->r, &cpsi, &spsi);
    v->ax_prev = ax_;
    v->ay_prev = ay_;

    if (!ms_isfinite(v->u) || !ms_isfinite(v->v) || !ms_isfinite(v->r) || !ms_isfinite(v->phi) ||
        !ms_isfinite(v->pose.x) || !ms_isfinite(v->pose.y))
        return fail(err, MS_VEH_E_NONFINITE, "state");

    /* outputs at the end of the step */
    out->t_s = v->pose.t;
    out->x_m = v->pose.x;
    out->y_m = v->pose.y;
    out->yaw_rad = v->pose.psi;
    ms_vehicle_out_markers(p, cpsi, spsi, v->sd, v->cd, out);
    out->u_mps = v->u;
    out->v_mps = v->v;
    out->speed_mps = ms_sqrt(v->u * v->u + v->v * v->v);
    out->yaw_rate_radps = v->r;
    out->roll_rad = v->phi;
    out->roll_rate_radps = v->phid;
    out->lat_acc_cog_mps2 = ay_;
    out->lat_acc_body_mps2 = ay_ * cphi + MS_G_MPS2 * sphi;
    out->lon_acc_mps2 = ax_;
    out->throttle = throttle;
    out->brake = brake;
    out->lifted = lifted;
    out->on_stop = on_stop;
    out->n_axles = p->n_axles;
    for (unsigned i = nw; i < MS_MAX_WHEELS; i++) {
        out->steer_rad[i] = out->slip_rad[i] = out->kappa[i] = 0;
        out->fx_n[i] = out->fy_n[i] = out->fz_n[i] = 0;
    }
    return MS_VEH_OK;
}
