/* ms_dlc.c - the lane-change maneuvers and their report (see ms_dlc.h). */
#include "ms_dlc.h"

#include <math.h>
#include <string.h>

#include "ms_fxbridge.h"
#include "ms_maneuver.h"
#include "ms_steercfg.h"


#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define G_MPS2 9.80665
#define RAD2DEG (180.0 / M_PI)

const int32_t ms_dlc_default_angles_mdeg[8] = {
    -29000, -16000, 13700, 27000,   /* L1 L2 L3 L4 */
    -26500, -13600, 8390, 23000     /* R1 R2 R3 R4 */
};

void ms_dlc_opts_default(ms_dlc_opts *o)
{
    o->model = MS_MODEL_NONLINEAR;
    o->lane_basis = MS_DLC_BASIS_WIDTH;
    o->single = false;
    o->speed_mps = MS_DLC_SPEED_KMH / 3.6;
    o->duration_s = 20.0;
    o->course_start_m = MS_COURSE_START_M;
    o->dt_s = MS_DLC_DEFAULT_DT_S;
    o->steer_period_us = 10000;
    o->stop_after_course = false;
    o->steer_params = NULL;
}

const char *ms_dlc_status_name(ms_dlc_status s)
{
    switch (s) {
    case MS_DLC_OK: return "ok";
    case MS_DLC_E_OPTS: return "option out of range";
    case MS_DLC_E_PARAMS: return "invalid eq. 5.1 parameters";
    case MS_DLC_E_COURSE: return "no course for this vehicle";
    case MS_DLC_E_CONFIG: return "invalid steering configuration";
    case MS_DLC_E_MODEL: return "vehicle model error";
    case MS_DLC_E_PROVIDER: return "steering provider error";
    }
    return "unknown";
}

const char *ms_dlc_lane_basis_name(ms_dlc_lane_basis b)
{
    return b == MS_DLC_BASIS_TRACK ? "track" : b == MS_DLC_BASIS_WIDTH ? "width" : "?";
}

double ms_dlc_course_entry_time_s(const ms_dlc_opts *o)
{
    return o->course_start_m / o->speed_mps;
}

ms_course_status ms_dlc_course(const ms_vehicle_params *vp, const ms_dlc_opts *o, ms_course *c)
{
    unsigned n = vp->n_axles;
    if (n < 2 || n > MS_MAX_AXLES)
        return MS_COURSE_E_SPAN;
    double b = (double)vp->overall_width_m;
    if (o->lane_basis == MS_DLC_BASIS_TRACK) {
        b = 0.0;
        for (unsigned a = 0; a < n; a++)
            if ((double)vp->axle[a].track_m > b)
                b = (double)vp->axle[a].track_m;
    }
    double span = (double)vp->axle[0].x_m - (double)vp->axle[n - 1].x_m;
    return ms_course_init(c, b, span, o->course_start_m, o->single);
}

static ms_dlc_status fail(ms_dlc_result *res, ms_dlc_status st, const char *field, const char *rule)
{
    res->status = st;
    res->field = field;
    res->rule = rule;
    res->passed = false;
    return st;
}

static ms_dlc_status check_opts(const ms_dlc_opts *o, ms_dlc_result *res)
{
    if (o->model != MS_MODEL_NONLINEAR && o->model != MS_MODEL_BICYCLE)
        return fail(res, MS_DLC_E_OPTS, "model", "nonlinear or bicycle");
    if (o->lane_basis != MS_DLC_BASIS_WIDTH && o->lane_basis != MS_DLC_BASIS_TRACK)
        return fail(res, MS_DLC_E_OPTS, "lane_basis", "width or track");
    if (!isfinite(o->speed_mps) || o->speed_mps < (double)MS_VEH_MIN_SPEED_MPS ||
        o->speed_mps > (double)MS_VEH_MAX_SPEED_MPS)
        return fail(res, MS_DLC_E_OPTS, "speed", "within the model's speed range 0.5 .. 45 m/s (1.8 .. 162 km/h)");
    if (!isfinite(o->duration_s) || o->duration_s <= 0.0 || o->duration_s > 600.0)
        return fail(res, MS_DLC_E_OPTS, "duration", "in (0, 600] s");
    if (!isfinite(o->dt_s) || o->dt_s <= 0.0 || o->dt_s > 0.01)
        return fail(res, MS_DLC_E_OPTS, "dt", "in (0, 0.01] s and dividing 0.01 s");
    double k = MS_DLC_COST_DT_S / o->dt_s;
    if (fabs(k - floor(k + 0.5)) > 1e-6)
        return fail(res, MS_DLC_E_OPTS, "dt", "in (0, 0.01] s and dividing 0.01 s");
    if (o->steer_period_us == 0 || o->steer_period_us > 100000)
        return fail(res, MS_DLC_E_OPTS, "steer_period_us", "in 1 .. 100000 us");
    double per = (double)o->steer_period_us * 1e-6 / o->dt_s;
    if (fabs(per - floor(per + 0.5)) > 1e-6)
        return fail(res, MS_DLC_E_OPTS, "steer_period_us", "a whole multiple of dt");
    return MS_DLC_OK;
}

static void init_result(ms_dlc_result *res)
{
    memset(res, 0, sizeof *res);
    res->field = "";
    res->rule = "";
    res->min_speed_kmh = INFINITY;
    res->max_speed_kmh = -INFINITY;
    res->min_fz_n = INFINITY;
    res->min_fz_wheel = -1;
    res->max_slip_wheel = -1;
    res->min_rear_authority = INFINITY;
    res->max_rear_authority = -INFINITY;
    res->lift_off_wheel = -1;
    res->course_entry_t_s = -1.0;
}

/* Fold one model output into the report (dt: the model step, for the airborne time). */
static void observe(ms_dlc_result *res, const ms_sample *out, double dt)
{
    unsigned nw = 2u * out->n_axles;
    double sp = fabs(out->steer_pct);
    if (sp > res->max_steer_pct)
        res->max_steer_pct = sp;
    double kmh = out->speed_mps * 3.6;
    if (kmh < res->min_speed_kmh)
        res->min_speed_kmh = kmh;
    if (kmh > res->max_speed_kmh)
        res->max_speed_kmh = kmh;
    double th = 100.0 * out->throttle, br = 100.0 * out->brake;
    if (th > res->max_throttle_pct)
        res->max_throttle_pct = th;
    if (br > res->max_brake_pct)
        res->max_brake_pct = br;
    double ay = fabs(out->lat_acc_cog_mps2) / G_MPS2;
    double ayb = fabs(out->lat_acc_body_mps2) / G_MPS2;
    if (ay > res->max_lat_acc_g)
        res->max_lat_acc_g = ay;
    if (ayb > res->max_lat_acc_body_g)
        res->max_lat_acc_body_g = ayb;
    double r = fabs(out->yaw_rate_radps) * RAD2DEG;
    if (r > res->max_yaw_rate_dps)
        res->max_yaw_rate_dps = r;
    double roll = fabs(out->roll_rad) * RAD2DEG;
    if (roll > res->max_roll_deg)
        res->max_roll_deg = roll;
    for (unsigned w = 0; w < nw; w++) {
        double fz = out->fz_n[w];
        if (fz < res->min_fz_n) {
            res->min_fz_n = fz;
            res->min_fz_wheel = (int)w;
        }
        double sl = fabs(out->slip_rad[w]) * RAD2DEG;
        if (sl > res->max_slip_deg) {
            res->max_slip_deg = sl;
            res->max_slip_wheel = (int)w;
        }
    }
    res->lifted_mask = (uint16_t)(res->lifted_mask | out->lifted);
    res->on_stop_mask = (uint16_t)(res->on_stop_mask | out->on_stop);
    if (out->lifted) {
        if (!res->lift_off) {
            /* the first wheel to leave the ground (the lowest index if several leave together) */
            res->lift_off = true;
            res->lift_off_t_s = (double)out->t_s;
            for (unsigned w = 0; w < nw && res->lift_off_wheel < 0; w++)
                if (((unsigned)out->lifted >> w) & 1u)
                    res->lift_off_wheel = (int)w;
        }
        int n_off = 0;
        for (unsigned w = 0; w < nw; w++)
            if (((unsigned)out->lifted >> w) & 1u) {
                res->lift_off_total_s += dt;
                n_off++;
            }
        if (n_off > res->max_lifted_wheels)
            res->max_lifted_wheels = n_off;
    }
    if (res->course_entry_t_s < 0.0 && (double)out->x_m >= res->course.start_x_m)
        res->course_entry_t_s = (double)out->t_s;
}

static void observe_command(ms_dlc_result *res, const ms_steer_cfg *cfg, const ms_steer_output *cmd)
{
    for (unsigned side = 0; side < 2; side++) {
        double d = fabs(ms_q29_to_double(cmd->angle_rad[0][side])) * RAD2DEG;
        if (d > res->max_front_steer_deg[side])
            res->max_front_steer_deg[side] = d;
    }
    for (unsigned a = 0; a < cfg->n_axles; a++) {
        if (!cfg->axle[a].low_speed_only)
            continue;
        for (unsigned side = 0; side < 2; side++) {
            double d = fabs(ms_q29_to_double(cmd->angle_rad[a][side])) * RAD2DEG;
            if (d > res->max_rear_steer_deg)
                res->max_rear_steer_deg = d;
        }
    }
    res->core_status |= cmd->status;
    if (cmd->status & MS_ST_SAFE)
        res->core_safe_steps++;
    double ra = ms_q29_to_double(cmd->rear_authority);
    if (ra < res->min_rear_authority)
        res->min_rear_authority = ra;
    if (ra > res->max_rear_authority)
        res->max_rear_authority = ra;
}

/* The lane change's demand (eq. 5.1, axle 1's reference wheel, Ackermann) and
 * its observer (the report, the course cost every MS_DLC_COST_DT_S). */
typedef struct {
    const ms_dlc_opts *o;
    const ms_lane_params *lp;
    const ms_steer_cfg *cfg;
    ms_dlc_result *res;
    double max_fl_rad;            /* axle 1's left maximum: the steering percentage's 100 % */
    uint64_t cost_us;             /* cost sampling interval on the grid */
    bool beyond;                  /* every corner past the course end at the last cost sample */
} dlc_run;

static void dlc_input(void *ctx, uint64_t t_us, ms_steer_input *in)
{
    const dlc_run *d = ctx;
    const double t = (double)t_us * 1e-6;
    const double d_deg = d->o->single ? ms_lanefn_single_deg(d->lp, t) : ms_lanefn_double_deg(d->lp, t);
    in->demand_kind = MS_DEMAND_ANGLE;
    in->demand = ms_q29_from_double(d_deg / RAD2DEG);
    in->mapping = MS_MAP_ACKERMANN;
}

static double dlc_steer_pct(void *ctx, const ms_sample *s)
{
    const dlc_run *d = ctx;
    return d->max_fl_rad > 0.0 ? 100.0 * s->steer_rad[0] / d->max_fl_rad : 0.0;
}

static void dlc_on_command(void *ctx, uint64_t t_us, const ms_steer_output *cmd)
{
    (void)t_us;
    const dlc_run *d = ctx;
    observe_command(d->res, d->cfg, cmd);
}

static bool dlc_on_sample(void *ctx, const ms_sample *out)
{
    dlc_run *d = ctx;
    ms_dlc_result *res = d->res;
    observe(res, out, d->o->dt_s);
    res->simulated_s = out->t_s;
    if (out->t_us % d->cost_us != 0)
        return false;
    double rear_x = INFINITY;
    for (int c = 0; c < MS_COURSE_CORNERS; c++)
        if (out->corner_x_m[c] < rear_x)
            rear_x = out->corner_x_m[c];
    ms_course_cost_add(&res->course, &res->cost, out->corner_x_m, out->corner_y_m);
    d->beyond = rear_x >= res->course.end_x_m;
    return d->o->stop_after_course && d->beyond;
}

ms_dlc_status ms_dlc_run(const ms_vehicle_params *vp, const ms_dlc_opts *o, const ms_lane_params *lp,
                         const ms_steer_cfg *cfg, ms_steer_provider provider, void *ctx, ms_trace *trace,
                         ms_dlc_result *res)
{
    init_result(res);
    if (check_opts(o, res) != MS_DLC_OK)
        return res->status;
    ms_lane_check why;
    if (!ms_lane_params_validate(lp, o->single, &why))
        return fail(res, MS_DLC_E_PARAMS, ms_lane_param_name(why.param), why.rule);
    ms_course_status cst = ms_dlc_course(vp, o, &res->course);
    if (cst != MS_COURSE_OK)
        return fail(res, MS_DLC_E_COURSE, cst == MS_COURSE_E_TRACK ? "track_m" : "axle x_m",
                    ms_course_status_text(cst));
    if (ms_config_validate(cfg, &res->cfg_res) != MS_CFG_OK)
        return fail(res, MS_DLC_E_CONFIG, res->cfg_res.field, ms_config_error_name(res->cfg_res.code));
    res->n_axles = vp->n_axles;
    ms_course_cost_reset(&res->cost);

    const ms_maneuver_opts mo = { .model = o->model, .speed_mps = o->speed_mps, .dt_s = o->dt_s,
                                  .duration_s = o->duration_s, .steer_period_us = o->steer_period_us };
    dlc_run d = { .o = o, .lp = lp, .cfg = cfg, .res = res,
                  .max_fl_rad = fabs(ms_q29_to_double(cfg->axle[0].max_inner_rad)),
                  .cost_us = (uint64_t)llround(MS_DLC_COST_DT_S * 1e6), .beyond = false };
    const ms_maneuver_demand dem = { .input = dlc_input, .steer_pct = dlc_steer_pct, .ctx = &d };
    const ms_maneuver_observer obs[2] = {
        { .on_command = dlc_on_command, .on_sample = dlc_on_sample, .ctx = &d },
        ms_trace_observer(trace),
    };
    ms_maneuver_result mr;
    const ms_maneuver_end end = ms_maneuver_run(vp, &mo, &dem, provider, ctx, obs, 2, &mr);
    if (end == MS_MAN_E_OPTS)
        return fail(res, MS_DLC_E_OPTS, mr.field, "the limit of the maneuver grid");
    /* after a model or provider error the figures cover the part simulated */
    res->model_err = mr.model_err;
    res->provider_rc = mr.provider_rc;
    if (end == MS_MAN_E_MODEL)
        fail(res, MS_DLC_E_MODEL, res->model_err.field, ms_vehicle_status_name(res->model_err.code));
    else if (end == MS_MAN_E_PROVIDER)
        fail(res, MS_DLC_E_PROVIDER, "provider", "the steering provider returned an error");
    res->cost_mm = res->cost.cost_mm;
    /* cost samples are taken at t = 0.01, 0.02, ... s: sample k at (k + 1) MS_DLC_COST_DT_S */
    res->min_clearance_t_s = (double)(res->cost.min_clearance_sample + 1) * MS_DLC_COST_DT_S;
    res->final_y_m = mr.last.y_m;
    res->final_yaw_deg = mr.last.yaw_rad * RAD2DEG;
    if (res->status != MS_DLC_OK)
        return res->status;
    /* A run that never took the vehicle through the whole course is no pass. */
    res->passed = d.beyond && res->cost_mm == 0.0;
    return MS_DLC_OK;
}

ms_dlc_status ms_dlc_run_local(const ms_vehicle_params *vp, const ms_dlc_opts *o, const ms_lane_params *lp,
                               const int32_t *thesis_mdeg, ms_trace *trace, ms_dlc_result *res)
{
    ms_steer_cfg cfg;
    ms_cfg_result cres;
    if (!thesis_mdeg && vp->n_axles != 4) {
        init_result(res);
        return fail(res, MS_DLC_E_CONFIG, "angles", "the default angles are for 4 axles: give 2 x n_axles angles");
    }
    /* the steady turn's construction: ms_cfg_original on this vehicle's axles,
     * the rear half of the axles low-speed-only */
    ms_steer core;
    ms_steer_init_result crc;
    if (ms_steercfg_local_core_with(vp, thesis_mdeg ? thesis_mdeg : ms_dlc_default_angles_mdeg, o->steer_period_us,
                                    o->steer_params, &cfg, &cres, &core, &crc) != MS_CFG_OK) {
        init_result(res);
        res->cfg_res = cres;
        return fail(res, MS_DLC_E_CONFIG, cres.field, ms_config_error_name(cres.code));
    }
    if (crc != MS_STEER_OK) {
        init_result(res);
        return fail(res, MS_DLC_E_CONFIG, "steer_params", "the steering core refused its parameters");
    }
    return ms_dlc_run(vp, o, lp, &cfg, ms_steer_provider_core, &core, trace, res);
}
