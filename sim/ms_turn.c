/* ms_turn.c - the low-speed steady turn of METHOD.md section 3, see ms_turn.h. */
#include "ms_turn.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "ms_circle.h"
#include "ms_fixed.h"

#define R2D 57.29577951308232
#define G0 9.80665

double ms_step_cubic(double t, double t0, double h0, double t1, double h1)
{
    if (!(t1 > t0))
        return t >= t1 ? h1 : h0;
    double s = (t - t0) / (t1 - t0);
    if (s <= 0.0)
        return h0;
    if (s >= 1.0)
        return h1;
    return h0 + (h1 - h0) * s * s * (3.0 - 2.0 * s);
}

const char *ms_turn_status_name(ms_turn_status s)
{
    switch (s) {
    case MS_TURN_OK: return "ok";
    case MS_TURN_E_OPTS: return "option out of range";
    case MS_TURN_E_MODEL: return "vehicle model error";
    case MS_TURN_E_PROVIDER: return "steering provider error";
    }
    return "unknown";
}

const char *ms_turn_lost_name(ms_turn_lost l)
{
    switch (l) {
    case MS_TURN_LOST_NONE: return "none";
    case MS_TURN_LOST_SPIN_OUT: return "spin-out";
    case MS_TURN_LOST_SPEED_LOW: return "speed-below-model-range";
    case MS_TURN_LOST_SPEED_HIGH: return "speed-above-model-range";
    case MS_TURN_LOST_NOT_FINITE: return "state-not-finite";
    }
    return "unknown";
}

/* The run ends here, reported as not steady with what happened (not as an error:
 * spinning out or leaving the model's range is what this vehicle does at this speed). */
static void lose(ms_turn_result *res, ms_turn_lost why, uint64_t t_us, const ms_vehicle_out *last)
{
    res->lost = why;
    res->lost_at_s = (double)t_us * 1e-6;
    res->lost_speed_mps = (double)last->speed_mps;
    res->lost_body_slip_deg = atan2((double)last->v_mps, (double)last->u_mps) * R2D;
    res->lost_yaw_rate_dps = (double)last->yaw_rate_radps * R2D;
}

void ms_turn_opts_default(ms_turn_opts *o)
{
    o->model = MS_MODEL_NONLINEAR;
    o->speed_mps = 10.0 / 3.6;
    o->duration_s = 50.0;
    o->window_start_s = 25.0;
    o->ramp_s = 10.0;
    o->dt_s = MS_TURN_DEFAULT_DT_S;
    o->steer_period_us = 10000u;
    o->early_stop = false;
    o->steady_radius_tol_mm = 0.5;
    o->steady_speed_tol = 0.01;
}

static ms_turn_status opt_fail(ms_turn_result *res, const char *field)
{
    res->status = MS_TURN_E_OPTS;
    res->field = field;
    return MS_TURN_E_OPTS;
}

static ms_q29_t q29(double x)
{
    double q = x * (double)(1 << 29);
    if (q >= 2147483647.0)
        return INT32_MAX;
    if (q <= -2147483648.0)
        return INT32_MIN;
    return (ms_q29_t)lround(q);
}

static ms_q16_t q16(double x)
{
    double q = x * 65536.0;
    if (q >= 2147483647.0)
        return INT32_MAX;
    if (q <= -2147483648.0)
        return INT32_MIN;
    return (ms_q16_t)lround(q);
}

/* Figures of the current state if it were the steady state: for constant
 * body velocities and yaw rate every body point runs on a circle about the
 * centre (-v/r, u/r) (body frame), which is what the integrated path traces
 * (the model's position update is the exact chord of that circle). */
typedef struct {
    double r_curb_mm, r_cog_mm, max_slip_deg, ay_g, ayb_g, roll_deg, yaw_dps, min_fz, speed;
    int wheel;
} inst_fig;

static void instant_figures(const ms_vehicle_out *o, unsigned nw, int outer, inst_fig *f)
{
    double u = (double)o->u_mps, v = (double)o->v_mps, r = (double)o->yaw_rate_radps;
    double c = cos((double)o->yaw_rad), sn = sin((double)o->yaw_rad);
    double bx = -v / r, by = u / r;   /* caller ensures |r| > 0 */
    double cx = (double)o->x_m + bx * c - by * sn, cy = (double)o->y_m + bx * sn + by * c;
    f->r_curb_mm = hypot((double)o->curb_x_m[outer] - cx, (double)o->curb_y_m[outer] - cy) * 1000.0;
    f->r_cog_mm = hypot(u, v) / fabs(r) * 1000.0;
    f->max_slip_deg = 0;
    f->wheel = 0;
    f->min_fz = INFINITY;
    for (unsigned i = 0; i < nw; i++) {
        double a = fabs((double)o->slip_rad[i]) * R2D;
        if (a > f->max_slip_deg) {
            f->max_slip_deg = a;
            f->wheel = (int)i;
        }
        if ((double)o->fz_n[i] < f->min_fz)
            f->min_fz = (double)o->fz_n[i];
    }
    f->ay_g = (double)o->lat_acc_cog_mps2 / G0;
    f->ayb_g = (double)o->lat_acc_body_mps2 / G0;
    f->roll_deg = (double)o->roll_rad * R2D;
    f->yaw_dps = r * R2D;
    f->speed = (double)o->speed_mps;
}

/* Early stop: the state counts as settled when, over each of two consecutive
 * checks half a second apart, no figure moved by more than a twentieth of
 * the tolerance the early stop promises (0.1 mm, 0.001 deg); the slowest mode
 * left (speed loop, time constant under 2 s) then cannot move any figure by
 * the tolerance before the end of the run. */
#define ES_CHECK_US 500000u
static int settled(const inst_fig *a, const inst_fig *b)
{
    return fabs(a->r_curb_mm - b->r_curb_mm) < 0.005 && fabs(a->r_cog_mm - b->r_cog_mm) < 0.005 &&
           fabs(a->max_slip_deg - b->max_slip_deg) < 5e-5 && fabs(a->roll_deg - b->roll_deg) < 5e-5 &&
           fabs(a->yaw_dps - b->yaw_dps) < 5e-5 && fabs(a->ay_g - b->ay_g) < 5e-6 &&
           fabs(a->ayb_g - b->ayb_g) < 5e-6 && a->wheel == b->wheel;
}

/* Window statistics of one run. */
typedef struct {
    ms_circle_fit curb, cog, half[2];
    double sum_ay, sum_ayb, sum_roll, sum_r, sum_speed, n;
    double max_slip, half_slip[2], min_fz, max_dev;
    int max_wheel;
    unsigned lifted;
} win_stats;

ms_turn_status ms_turn_run(const ms_vehicle_params *vp, const ms_turn_opts *o,
                           ms_steer_provider provider, void *ctx, ms_trace *trace,
                           ms_turn_result *res)
{
    memset(res, 0, sizeof *res);
    res->max_slip_wheel = -1;
    if (!vp)
        return opt_fail(res, "vehicle params");
    if (!o)
        return opt_fail(res, "opts");
    if (!provider)
        return opt_fail(res, "provider");
    if (o->model != MS_MODEL_NONLINEAR && o->model != MS_MODEL_BICYCLE)
        return opt_fail(res, "model");
    if (!isfinite(o->dt_s) || o->dt_s < 1e-5 || o->dt_s > 0.02)
        return opt_fail(res, "dt_s (allowed 1e-5..0.02 s)");
    if (!isfinite(o->duration_s) || o->duration_s <= 0.0 || o->duration_s > 3600.0)
        return opt_fail(res, "duration_s (allowed (0, 3600] s)");
    if (!isfinite(o->window_start_s) || o->window_start_s < 0.0 ||
        o->window_start_s > o->duration_s - 1.0)
        return opt_fail(res, "window_start_s (allowed 0..duration_s - 1 s)");
    if (!isfinite(o->ramp_s) || o->ramp_s < 0.0 || o->ramp_s > o->duration_s)
        return opt_fail(res, "ramp_s (allowed 0..duration_s)");
    if (o->steer_period_us == 0 || o->steer_period_us > 1000000u)
        return opt_fail(res, "steer_period_us (allowed 1..1000000)");
    if (!isfinite(o->speed_mps) || o->speed_mps < (double)MS_VEH_MIN_SPEED_MPS ||
        o->speed_mps > (double)MS_VEH_MAX_SPEED_MPS)
        return opt_fail(res, "speed_mps (allowed 0.5..45 m/s)");
    if (!isfinite(o->steady_radius_tol_mm) || o->steady_radius_tol_mm <= 0.0)
        return opt_fail(res, "steady_radius_tol_mm (must be > 0)");
    if (!isfinite(o->steady_speed_tol) || o->steady_speed_tol <= 0.0)
        return opt_fail(res, "steady_speed_tol (must be > 0)");

    /* time on an integer microsecond grid: no drift between model and steering */
    const uint64_t dt_us = (uint64_t)llround(o->dt_s * 1e6);
    const uint64_t n_steps = (uint64_t)llround(o->duration_s * 1e6) / dt_us;
    const uint64_t win_us = (uint64_t)llround(o->window_start_s * 1e6);
    const uint64_t end_us = n_steps * dt_us;
    const uint64_t mid_us = win_us + (end_us - win_us) / 2;

    ms_model m;
    ms_vehicle_init_opts ic = { (ms_real)o->dt_s, (ms_real)o->speed_mps, 0, 0, 0 };
    if (ms_model_init(&m, o->model, vp, &ic, &res->model_err) != MS_VEH_OK) {
        res->status = MS_TURN_E_MODEL;
        res->field = res->model_err.field;
        return res->status;
    }
    const unsigned nw = 2u * vp->n_axles;
    res->n_axles = vp->n_axles;

    ms_real steer[MS_MAX_WHEELS] = { 0 };
    ms_vehicle_out out;
    memset(&out, 0, sizeof out);
    double speed_meas = o->speed_mps;
    uint64_t next_steer_us = 0;
    double demand = 0.0;

    win_stats w;
    memset(&w, 0, sizeof w);
    ms_circle_fit_reset(&w.curb);
    ms_circle_fit_reset(&w.cog);
    ms_circle_fit_reset(&w.half[0]);
    ms_circle_fit_reset(&w.half[1]);
    w.min_fz = INFINITY;
    int outer = MS_RIGHT;                 /* decided at the window start from the yaw rate */
    uint64_t tri_us[3] = { 0, 0, 0 };
    double tri_x[3] = { 0 }, tri_y[3] = { 0 };
    int tri_n = 0;
    bool in_window = false;

    inst_fig es_prev;
    memset(&es_prev, 0, sizeof es_prev);
    int es_ok = 0, es_have = 0;
    uint64_t es_next_us = (uint64_t)llround(o->ramp_s * 1e6) + 1000000u;
    bool stopped_early = false;
    uint64_t stop_us = 0;

    for (uint64_t k = 0; k < n_steps; k++) {
        uint64_t t_us = k * dt_us;
        if (t_us >= next_steer_us) {
            /* one steering period: demand fraction STEP(t, 0, 0, ramp, 1), linear mapping */
            demand = ms_step_cubic((double)t_us * 1e-6, 0.0, 0.0, o->ramp_s, 1.0);
            ms_steer_input in;
            in.demand_kind = MS_DEMAND_FRACTION;
            in.demand = q29(demand);
            in.demand_time_us = (uint32_t)t_us;
            in.speed_valid = true;
            in.speed_mps = q16(speed_meas);
            in.speed_time_us = (uint32_t)t_us;
            in.mapping = MS_MAP_LINEAR;
            ms_steer_output so;
            int rc = provider(ctx, &in, (uint32_t)t_us, &so);
            if (rc != 0) {
                res->status = MS_TURN_E_PROVIDER;
                res->provider_rc = rc;
                res->field = "provider";
                return res->status;
            }
            for (unsigned a = 0; a < vp->n_axles; a++)
                for (unsigned s = 0; s < 2; s++)
                    steer[ms_wheel_index(a, s)] = ms_q29_to_real(so.angle_rad[a][s]);
            next_steer_us += o->steer_period_us;
        }
        if (ms_model_step(&m, steer, (ms_real)o->speed_mps, &out, &res->model_err) != MS_VEH_OK) {
            /* the target was checked above: a speed or state error is the vehicle's own */
            const ms_veh_status code = res->model_err.code;
            if (code == MS_VEH_E_SPEED_RANGE || code == MS_VEH_E_NONFINITE) {
                const ms_turn_lost why = code == MS_VEH_E_NONFINITE ? MS_TURN_LOST_NOT_FINITE
                                         : (double)out.speed_mps < o->speed_mps ? MS_TURN_LOST_SPEED_LOW
                                                                                : MS_TURN_LOST_SPEED_HIGH;
                lose(res, why, t_us, &out);
                memset(&res->model_err, 0, sizeof res->model_err);
                break;
            }
            res->status = MS_TURN_E_MODEL;
            res->field = res->model_err.field;
            return res->status;
        }
        speed_meas = (double)out.speed_mps;
        if (trace)
            ms_trace_record(trace, &out, demand * 100.0);

        uint64_t te_us = (k + 1) * dt_us;   /* time at the end of this step */
        if (fabs(atan2((double)out.v_mps, (double)out.u_mps)) * R2D > MS_TURN_SPIN_OUT_DEG) {
            lose(res, MS_TURN_LOST_SPIN_OUT, te_us, &out);
            break;
        }
        if (o->early_stop && te_us >= es_next_us && fabs((double)out.yaw_rate_radps) > 1e-6) {
            es_next_us += ES_CHECK_US;
            inst_fig f;
            instant_figures(&out, nw, out.yaw_rate_radps >= 0 ? MS_RIGHT : MS_LEFT, &f);
            int ok = es_have && settled(&f, &es_prev) && out.lifted == 0 &&
                     fabs(f.speed - o->speed_mps) < 0.5 * o->steady_speed_tol * o->speed_mps;
            es_ok = ok ? es_ok + 1 : 0;
            es_prev = f;
            es_have = 1;
            if (es_ok >= 2) {
                stopped_early = true;
                stop_us = te_us;
                break;
            }
        }
        if (te_us < win_us)
            continue;
        if (!in_window) {
            in_window = true;
            outer = out.yaw_rate_radps >= 0 ? MS_RIGHT : MS_LEFT;
            res->left_turn = out.yaw_rate_radps >= 0;
            /* three points a third of a revolution apart (best conditioned),
             * or as far apart as the window allows */
            double rr = fabs((double)out.yaw_rate_radps);
            double span = (double)(end_us - te_us) * 1e-6 / 2.0;
            double third = rr > 1e-9 ? (2.0 * 3.14159265358979323846 / 3.0) / rr : span;
            double gap = third < span ? third : span;
            uint64_t gap_us = (uint64_t)llround(gap * 1e6 / (double)dt_us) * dt_us;
            tri_us[0] = te_us;
            tri_us[1] = te_us + gap_us;
            tri_us[2] = te_us + 2 * gap_us;
        }
        double cx = out.curb_x_m[outer], cy = out.curb_y_m[outer];
        if (tri_n < 3 && te_us == tri_us[tri_n]) {
            tri_x[tri_n] = cx;
            tri_y[tri_n] = cy;
            tri_n++;
        }
        ms_circle_fit_add(&w.curb, cx, cy);
        ms_circle_fit_add(&w.cog, out.x_m, out.y_m);
        int h = te_us < mid_us ? 0 : 1;
        ms_circle_fit_add(&w.half[h], cx, cy);
        for (unsigned i = 0; i < nw; i++) {
            double a = fabs((double)out.slip_rad[i]);
            if (a > w.max_slip) {
                w.max_slip = a;
                w.max_wheel = (int)i;
            }
            if (a > w.half_slip[h])
                w.half_slip[h] = a;
            if ((double)out.fz_n[i] < w.min_fz)
                w.min_fz = (double)out.fz_n[i];
        }
        w.sum_ay += (double)out.lat_acc_cog_mps2;
        w.sum_ayb += (double)out.lat_acc_body_mps2;
        w.sum_roll += (double)out.roll_rad;
        w.sum_r += (double)out.yaw_rate_radps;
        w.sum_speed += (double)out.speed_mps;
        double dev = fabs((double)out.speed_mps - o->speed_mps);
        if (dev > w.max_dev)
            w.max_dev = dev;
        w.lifted |= out.lifted;
        w.n += 1.0;
    }
    if (stopped_early) {
        /* the settled state is the steady circle: report its figures */
        inst_fig f;
        int outer_w = out.yaw_rate_radps >= 0 ? MS_RIGHT : MS_LEFT;
        instant_figures(&out, nw, outer_w, &f);
        res->simulated_s = (double)stop_us * 1e-6;
        res->left_turn = out.yaw_rate_radps >= 0;
        res->radius_mm = res->radius_lsq_mm = res->radius_half1_mm = res->radius_half2_mm = f.r_curb_mm;
        res->radius_cog_mm = f.r_cog_mm;
        res->max_slip_deg = f.max_slip_deg;
        res->max_slip_wheel = f.wheel;
        res->lat_acc_cog_g = f.ay_g;
        res->lat_acc_body_g = f.ayb_g;
        res->roll_deg = f.roll_deg;
        res->yaw_rate_dps = f.yaw_dps;
        res->min_fz_n = f.min_fz;
        res->mean_speed_mps = f.speed;
        res->max_speed_dev_mps = fabs(f.speed - o->speed_mps);
        res->steady = true;
        res->not_steady = 0;
        res->stopped_early = true;
        res->status = MS_TURN_OK;
        return MS_TURN_OK;
    }
    res->simulated_s = res->lost ? res->lost_at_s : (double)end_us * 1e-6;

    /* figures */
    double rad = 0.0;
    unsigned ns = 0;
    if (tri_n == 3 && ms_circle_3pt(tri_x[0], tri_y[0], tri_x[1], tri_y[1], tri_x[2], tri_y[2], &rad,
                                    NULL, NULL) == MS_CIRCLE_OK)
        res->radius_mm = rad * 1000.0;
    else
        ns |= MS_TURN_NS_NO_CIRCLE;
    if (ms_circle_fit_solve(&w.curb, &rad, NULL, NULL) == MS_CIRCLE_OK)
        res->radius_lsq_mm = rad * 1000.0;
    else
        ns |= MS_TURN_NS_NO_CIRCLE;
    if (ms_circle_fit_solve(&w.cog, &rad, NULL, NULL) == MS_CIRCLE_OK)
        res->radius_cog_mm = rad * 1000.0;
    else
        ns |= MS_TURN_NS_NO_CIRCLE;
    if (ms_circle_fit_solve(&w.half[0], &rad, NULL, NULL) == MS_CIRCLE_OK)
        res->radius_half1_mm = rad * 1000.0;
    else
        ns |= MS_TURN_NS_NO_CIRCLE;
    if (ms_circle_fit_solve(&w.half[1], &rad, NULL, NULL) == MS_CIRCLE_OK)
        res->radius_half2_mm = rad * 1000.0;
    else
        ns |= MS_TURN_NS_NO_CIRCLE;
    res->max_slip_deg = w.max_slip * R2D;
    res->max_slip_wheel = w.max_wheel;
    if (w.n > 0.0) {
        res->lat_acc_cog_g = w.sum_ay / w.n / G0;
        res->lat_acc_body_g = w.sum_ayb / w.n / G0;
        res->roll_deg = w.sum_roll / w.n * R2D;
        res->yaw_rate_dps = w.sum_r / w.n * R2D;
        res->mean_speed_mps = w.sum_speed / w.n;
    }
    res->min_fz_n = w.min_fz;
    res->max_speed_dev_mps = w.max_dev;

    /* steady check: a window that is not a steady circle gives figures that mean nothing */
    if (!(ns & MS_TURN_NS_NO_CIRCLE) &&
        fabs(res->radius_half1_mm - res->radius_half2_mm) > o->steady_radius_tol_mm)
        ns |= MS_TURN_NS_RADIUS_DRIFT;
    if (w.max_dev > o->steady_speed_tol * o->speed_mps)
        ns |= MS_TURN_NS_SPEED;
    if (fabs(w.half_slip[0] - w.half_slip[1]) * R2D > 0.01)
        ns |= MS_TURN_NS_SLIP_DRIFT;
    if (w.lifted)
        ns |= MS_TURN_NS_LIFTOFF;
    if (res->lost) {
        ns |= MS_TURN_NS_LOST;
        if (w.n == 0.0) {
            /* lost before the window: there are no figures */
            res->radius_mm = res->radius_lsq_mm = res->radius_cog_mm = NAN;
            res->radius_half1_mm = res->radius_half2_mm = res->max_slip_deg = NAN;
            res->lat_acc_cog_g = res->lat_acc_body_g = res->roll_deg = res->yaw_rate_dps = NAN;
            res->min_fz_n = res->mean_speed_mps = res->max_speed_dev_mps = NAN;
            res->max_slip_wheel = -1;
        }
    }
    res->not_steady = ns;
    res->steady = ns == 0;
    res->status = MS_TURN_OK;
    return MS_TURN_OK;
}

ms_cfg_error ms_turn_steer_cfg(const ms_vehicle_params *vp, const int32_t *thesis_mdeg,
                               ms_steer_cfg *cfg, ms_cfg_result *cres)
{
    *cfg = ms_cfg_original;
    unsigned n = vp->n_axles;
    if (n < 1 || n > MS_MAX_AXLES)
        n = 1;     /* validation below reports the count */
    cfg->n_axles = vp->n_axles;
    for (unsigned a = 0; a < n; a++) {
        cfg->axle[a] = ms_cfg_original.axle[a < ms_cfg_original.n_axles ? a : ms_cfg_original.n_axles - 1u];
        cfg->axle[a].x_mm = (int32_t)lround((double)vp->axle[a].x_m * 1000.0);
        cfg->axle[a].track_mm = (int32_t)lround((double)vp->axle[a].track_m * 1000.0);
        cfg->axle[a].steered = true;
        cfg->axle[a].low_speed_only = 2u * a >= n;   /* the rear half fades out at speed */
        if (n != ms_cfg_original.n_axles) {
            /* another axle count: the reference's per-axle stops do not map onto
             * these axles; every wheel gets the reference's largest stop */
            for (unsigned s = 0; s < MS_WHEELS_PER_AXLE; s++)
                cfg->axle[a].wheel[s] = ms_cfg_original.axle[0].wheel[s];
        }
    }
    ms_config_from_thesis_mdeg(cfg, thesis_mdeg);
    for (unsigned a = 0; a < n; a++)
        if (thesis_mdeg[a] == 0 && thesis_mdeg[n + a] == 0)
            cfg->axle[a].steered = false;
    return ms_config_validate(cfg, cres);
}

ms_turn_status ms_turn_run_local(const ms_vehicle_params *vp, const ms_turn_opts *o,
                                 const int32_t *thesis_mdeg, ms_trace *trace, ms_turn_result *res)
{
    ms_steer_cfg cfg;
    ms_cfg_result cres;
    memset(res, 0, sizeof *res);
    if (!vp || !o || !thesis_mdeg)
        return opt_fail(res, "vehicle params / opts / angles");
    if (ms_turn_steer_cfg(vp, thesis_mdeg, &cfg, &cres) != MS_CFG_OK)
        return opt_fail(res, cres.field ? cres.field : "steering configuration");
    const ms_steer_params par = ms_steer_provider_params(o->steer_period_us);
    ms_steer core;
    if (ms_steer_init(&core, &cfg, &par) != MS_STEER_OK)
        return opt_fail(res, "steer_period_us (steering core refused the parameters)");
    return ms_turn_run(vp, o, ms_steer_provider_core, &core, trace, res);
}
