/* ms_turn.c - the low-speed steady turn of METHOD.md section 3, see ms_turn.h. */
#include "ms_turn.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "ms_circle.h"
#include "ms_fixed.h"
#include "ms_fxbridge.h"
#include "ms_maneuver.h"
#include "ms_steercfg.h"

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
static void lose(ms_turn_result *res, ms_turn_lost why, uint64_t t_us, const ms_sample *last)
{
    res->lost = why;
    res->lost_at_s = (double)t_us * 1e-6;
    res->lost_speed_mps = last->speed_mps;
    res->lost_body_slip_deg = atan2(last->v_mps, last->u_mps) * R2D;
    res->lost_yaw_rate_dps = last->yaw_rate_radps * R2D;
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

/* Figures of the current state if it were the steady state: for constant
 * body velocities and yaw rate every body point runs on a circle about the
 * centre (-v/r, u/r) (body frame), which is what the integrated path traces
 * (the model's position update is the exact chord of that circle). */
typedef struct {
    double r_curb_mm, r_cog_mm, max_slip_deg, ay_g, ayb_g, roll_deg, yaw_dps, min_fz, speed;
    int wheel;
} inst_fig;

static void instant_figures(const ms_sample *o, unsigned nw, int outer, inst_fig *f)
{
    double u = o->u_mps, v = o->v_mps, r = o->yaw_rate_radps;
    double c = cos(o->yaw_rad), sn = sin(o->yaw_rad);
    double bx = -v / r, by = u / r;   /* caller ensures |r| > 0 */
    double cx = o->x_m + bx * c - by * sn, cy = o->y_m + bx * sn + by * c;
    f->r_curb_mm = hypot(o->curb_x_m[outer] - cx, o->curb_y_m[outer] - cy) * 1000.0;
    f->r_cog_mm = hypot(u, v) / fabs(r) * 1000.0;
    f->max_slip_deg = 0;
    f->wheel = 0;
    f->min_fz = INFINITY;
    for (unsigned i = 0; i < nw; i++) {
        double a = fabs(o->slip_rad[i]) * R2D;
        if (a > f->max_slip_deg) {
            f->max_slip_deg = a;
            f->wheel = (int)i;
        }
        if (o->fz_n[i] < f->min_fz)
            f->min_fz = o->fz_n[i];
    }
    f->ay_g = o->lat_acc_cog_mps2 / G0;
    f->ayb_g = o->lat_acc_body_mps2 / G0;
    f->roll_deg = o->roll_rad * R2D;
    f->yaw_dps = r * R2D;
    f->speed = o->speed_mps;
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

/* The turn's demand (the cubic STEP of the fraction, linear mapping) and its
 * observer (the window statistics, the three points, the early stop). */
typedef struct {
    const ms_turn_opts *o;
    ms_turn_result *res;
    unsigned nw;
    uint64_t dt_us, win_us, end_us, mid_us;
    double demand;                /* the fraction of the current steering period */
    win_stats w;
    int outer;                    /* decided at the window start from the yaw rate */
    uint64_t tri_us[3];
    double tri_x[3], tri_y[3];
    int tri_n;
    bool in_window;
    inst_fig es_prev;
    int es_ok, es_have;
    uint64_t es_next_us;
    bool stopped_early;
    uint64_t stop_us;
} turn_run;

static void turn_input(void *ctx, uint64_t t_us, ms_steer_input *in)
{
    turn_run *t = ctx;
    /* one steering period: demand fraction STEP(t, 0, 0, ramp, 1), linear mapping */
    t->demand = ms_step_cubic((double)t_us * 1e-6, 0.0, 0.0, t->o->ramp_s, 1.0);
    in->demand_kind = MS_DEMAND_FRACTION;
    in->demand = ms_q29_from_double(t->demand);
    in->mapping = MS_MAP_LINEAR;
}

static double turn_steer_pct(void *ctx, const ms_sample *s)
{
    (void)s;
    return ((const turn_run *)ctx)->demand * 100.0;
}

static bool turn_on_sample(void *ctx, const ms_sample *out)
{
    turn_run *t = ctx;
    const ms_turn_opts *o = t->o;
    win_stats *w = &t->w;
    const uint64_t te_us = out->t_us;   /* time at the end of this step */
    if (fabs(atan2(out->v_mps, out->u_mps)) * R2D > MS_TURN_SPIN_OUT_DEG) {
        lose(t->res, MS_TURN_LOST_SPIN_OUT, te_us, out);
        return true;
    }
    if (o->early_stop && te_us >= t->es_next_us && fabs(out->yaw_rate_radps) > 1e-6) {
        t->es_next_us += ES_CHECK_US;
        inst_fig f;
        instant_figures(out, t->nw, out->yaw_rate_radps >= 0 ? MS_RIGHT : MS_LEFT, &f);
        int ok = t->es_have && settled(&f, &t->es_prev) && out->lifted == 0 &&
                 fabs(f.speed - o->speed_mps) < 0.5 * o->steady_speed_tol * o->speed_mps;
        t->es_ok = ok ? t->es_ok + 1 : 0;
        t->es_prev = f;
        t->es_have = 1;
        if (t->es_ok >= 2) {
            t->stopped_early = true;
            t->stop_us = te_us;
            return true;
        }
    }
    if (te_us < t->win_us)
        return false;
    if (!t->in_window) {
        t->in_window = true;
        t->outer = out->yaw_rate_radps >= 0 ? MS_RIGHT : MS_LEFT;
        t->res->left_turn = out->yaw_rate_radps >= 0;
        /* three points a third of a revolution apart (best conditioned),
         * or as far apart as the window allows */
        double rr = fabs(out->yaw_rate_radps);
        double span = (double)(t->end_us - te_us) * 1e-6 / 2.0;
        double third = rr > 1e-9 ? (2.0 * 3.14159265358979323846 / 3.0) / rr : span;
        double gap = third < span ? third : span;
        uint64_t gap_us = (uint64_t)llround(gap * 1e6 / (double)t->dt_us) * t->dt_us;
        t->tri_us[0] = te_us;
        t->tri_us[1] = te_us + gap_us;
        t->tri_us[2] = te_us + 2 * gap_us;
    }
    double cx = out->curb_x_m[t->outer], cy = out->curb_y_m[t->outer];
    if (t->tri_n < 3 && te_us == t->tri_us[t->tri_n]) {
        t->tri_x[t->tri_n] = cx;
        t->tri_y[t->tri_n] = cy;
        t->tri_n++;
    }
    ms_circle_fit_add(&w->curb, cx, cy);
    ms_circle_fit_add(&w->cog, out->x_m, out->y_m);
    int h = te_us < t->mid_us ? 0 : 1;
    ms_circle_fit_add(&w->half[h], cx, cy);
    for (unsigned i = 0; i < t->nw; i++) {
        double a = fabs(out->slip_rad[i]);
        if (a > w->max_slip) {
            w->max_slip = a;
            w->max_wheel = (int)i;
        }
        if (a > w->half_slip[h])
            w->half_slip[h] = a;
        if (out->fz_n[i] < w->min_fz)
            w->min_fz = out->fz_n[i];
    }
    w->sum_ay += out->lat_acc_cog_mps2;
    w->sum_ayb += out->lat_acc_body_mps2;
    w->sum_roll += out->roll_rad;
    w->sum_r += out->yaw_rate_radps;
    w->sum_speed += out->speed_mps;
    double dev = fabs(out->speed_mps - o->speed_mps);
    if (dev > w->max_dev)
        w->max_dev = dev;
    w->lifted |= out->lifted;
    w->n += 1.0;
    return false;
}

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

    const ms_maneuver_opts mo = { .model = o->model, .speed_mps = o->speed_mps, .dt_s = o->dt_s,
                                  .duration_s = o->duration_s, .steer_period_us = o->steer_period_us };
    static const turn_run zero_run;
    turn_run t = zero_run;
    uint64_t n_steps = 0;
    const char *field = NULL;
    if (ms_maneuver_grid(&mo, &t.dt_us, &n_steps, &field) != MS_MAN_DONE)
        return opt_fail(res, field);
    t.o = o;
    t.res = res;
    t.nw = 2u * vp->n_axles;
    t.win_us = (uint64_t)llround(o->window_start_s * 1e6);
    t.end_us = n_steps * t.dt_us;
    t.mid_us = t.win_us + (t.end_us - t.win_us) / 2;
    ms_circle_fit_reset(&t.w.curb);
    ms_circle_fit_reset(&t.w.cog);
    ms_circle_fit_reset(&t.w.half[0]);
    ms_circle_fit_reset(&t.w.half[1]);
    t.w.min_fz = INFINITY;
    t.outer = MS_RIGHT;
    t.es_next_us = (uint64_t)llround(o->ramp_s * 1e6) + 1000000u;
    res->n_axles = vp->n_axles;

    const ms_maneuver_demand dem = { .input = turn_input, .steer_pct = turn_steer_pct, .ctx = &t };
    const ms_maneuver_observer obs[2] = {
        ms_trace_observer(trace),
        { .on_command = NULL, .on_sample = turn_on_sample, .ctx = &t },
    };
    ms_maneuver_result mr;
    const ms_maneuver_end end = ms_maneuver_run(vp, &mo, &dem, provider, ctx, obs, 2, &mr);
    if (end == MS_MAN_E_OPTS)
        return opt_fail(res, mr.field);
    if (end == MS_MAN_E_MODEL &&
        (mr.model_err.code == MS_VEH_E_SPEED_RANGE || mr.model_err.code == MS_VEH_E_NONFINITE)) {
        /* the target was checked above: a speed or state error is the vehicle's own */
        const ms_turn_lost why = mr.model_err.code == MS_VEH_E_NONFINITE ? MS_TURN_LOST_NOT_FINITE
                                 : mr.last.speed_mps < o->speed_mps    ? MS_TURN_LOST_SPEED_LOW
                                                                       : MS_TURN_LOST_SPEED_HIGH;
        lose(res, why, mr.steps * mr.dt_us, &mr.last);
    } else if (end == MS_MAN_E_MODEL || end == MS_MAN_E_PROVIDER) {
        /* the turn's figures need the whole run: none after a failure */
        res->model_err = mr.model_err;
        res->provider_rc = mr.provider_rc;
        res->status = end == MS_MAN_E_MODEL ? MS_TURN_E_MODEL : MS_TURN_E_PROVIDER;
        res->field = end == MS_MAN_E_MODEL ? res->model_err.field : "provider";
        return res->status;
    }
    const ms_sample *out = &mr.last;
    if (t.stopped_early) {
        /* the settled state is the steady circle: report its figures */
        inst_fig f;
        int outer_w = out->yaw_rate_radps >= 0 ? MS_RIGHT : MS_LEFT;
        instant_figures(out, t.nw, outer_w, &f);
        res->simulated_s = (double)t.stop_us * 1e-6;
        res->left_turn = out->yaw_rate_radps >= 0;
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
    res->simulated_s = res->lost ? res->lost_at_s : (double)t.end_us * 1e-6;

    /* figures */
    const win_stats *w = &t.w;
    double rad = 0.0;
    unsigned ns = 0;
    if (t.tri_n == 3 && ms_circle_3pt(t.tri_x[0], t.tri_y[0], t.tri_x[1], t.tri_y[1], t.tri_x[2], t.tri_y[2],
                                      &rad, NULL, NULL) == MS_CIRCLE_OK)
        res->radius_mm = rad * 1000.0;
    else
        ns |= MS_TURN_NS_NO_CIRCLE;
    if (ms_circle_fit_solve(&w->curb, &rad, NULL, NULL) == MS_CIRCLE_OK)
        res->radius_lsq_mm = rad * 1000.0;
    else
        ns |= MS_TURN_NS_NO_CIRCLE;
    if (ms_circle_fit_solve(&w->cog, &rad, NULL, NULL) == MS_CIRCLE_OK)
        res->radius_cog_mm = rad * 1000.0;
    else
        ns |= MS_TURN_NS_NO_CIRCLE;
    if (ms_circle_fit_solve(&w->half[0], &rad, NULL, NULL) == MS_CIRCLE_OK)
        res->radius_half1_mm = rad * 1000.0;
    else
        ns |= MS_TURN_NS_NO_CIRCLE;
    if (ms_circle_fit_solve(&w->half[1], &rad, NULL, NULL) == MS_CIRCLE_OK)
        res->radius_half2_mm = rad * 1000.0;
    else
        ns |= MS_TURN_NS_NO_CIRCLE;
    res->max_slip_deg = w->max_slip * R2D;
    res->max_slip_wheel = w->max_wheel;
    if (w->n > 0.0) {
        res->lat_acc_cog_g = w->sum_ay / w->n / G0;
        res->lat_acc_body_g = w->sum_ayb / w->n / G0;
        res->roll_deg = w->sum_roll / w->n * R2D;
        res->yaw_rate_dps = w->sum_r / w->n * R2D;
        res->mean_speed_mps = w->sum_speed / w->n;
    }
    res->min_fz_n = w->min_fz;
    res->max_speed_dev_mps = w->max_dev;

    /* steady check: a window that is not a steady circle gives figures that mean nothing */
    if (!(ns & MS_TURN_NS_NO_CIRCLE) &&
        fabs(res->radius_half1_mm - res->radius_half2_mm) > o->steady_radius_tol_mm)
        ns |= MS_TURN_NS_RADIUS_DRIFT;
    if (w->max_dev > o->steady_speed_tol * o->speed_mps)
        ns |= MS_TURN_NS_SPEED;
    if (fabs(w->half_slip[0] - w->half_slip[1]) * R2D > 0.01)
        ns |= MS_TURN_NS_SLIP_DRIFT;
    if (w->lifted)
        ns |= MS_TURN_NS_LIFTOFF;
    if (res->lost) {
        ns |= MS_TURN_NS_LOST;
        if (w->n == 0.0) {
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

ms_turn_status ms_turn_run_local(const ms_vehicle_params *vp, const ms_turn_opts *o,
                                 const int32_t *thesis_mdeg, ms_trace *trace, ms_turn_result *res)
{
    ms_steer_cfg cfg;
    ms_cfg_result cres;
    ms_steer core;
    ms_steer_init_result crc;
    memset(res, 0, sizeof *res);
    if (!vp || !o || !thesis_mdeg)
        return opt_fail(res, "vehicle params / opts / angles");
    if (ms_steercfg_local_core(vp, thesis_mdeg, o->steer_period_us, &cfg, &cres, &core, &crc) != MS_CFG_OK)
        return opt_fail(res, cres.field ? cres.field : "steering configuration");
    if (crc != MS_STEER_OK)
        return opt_fail(res, "steer_period_us (steering core refused the parameters)");
    return ms_turn_run(vp, o, ms_steer_provider_core, &core, trace, res);
}
