/* ms_lane_estimate.c - eq. 5.1 from the vehicle and the course, see ms_lane_estimate.h. */
#include "ms_lane_estimate.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ms_bicycle.h"
#include "ms_course.h"
#include "ms_fxbridge.h"
#include "ms_steercfg.h"
#include "ms_trace.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define REF_DEG 1.0          /* the small reference angle of steps 1-2 */
#define GAP_MIN_S 0.15       /* the thesis's d1 - b1 range (MS_LANE_D1_GAP_*) */
#define GAP_MAX_S 0.95
#define SHAPE_DT 0.001       /* quadrature step of the bump's shape (s) */
#define SHAPE_HALF_S 8.0     /* f(8) < 1e-13: the bump is gone */

static double bump(double s) { return 1.0 + cos(M_PI * tanh(s)); }

/* Step 1: every wheel's angle per radian of the reference wheel (axle 1 left), as the
 * core steers a REF_DEG demand at speed v once settled (slew limits, the strategy's authority). */
static int wheel_ratios(const ms_vehicle_params *vp, const int32_t *mdeg, const ms_dlc_opts *o, double v,
                        double *ratio)
{
    ms_steer_cfg cfg;
    ms_cfg_result cres;
    ms_steer core;
    ms_steer_init_result crc;
    if (ms_steercfg_local_core_with(vp, mdeg, o->steer_period_us, o->steer_params, &cfg, &cres, &core, &crc) !=
            MS_CFG_OK ||
        crc != MS_STEER_OK)
        return -1;
    const double ref_rad = REF_DEG * M_PI / 180.0;
    ms_steer_output out;
    memset(&out, 0, sizeof out);
    for (uint32_t k = 1; k <= 500u; k++) {   /* 5 s at 10 ms: every slew has ended */
        const uint32_t now = k * o->steer_period_us;
        const ms_steer_input in = { .demand_kind = MS_DEMAND_ANGLE, .demand = ms_q29_from_double(ref_rad),
                                    .demand_time_us = now, .speed_valid = true,
                                    .speed_mps = ms_q16_from_double(v), .speed_time_us = now,
                                    .mapping = MS_MAP_ACKERMANN };
        (void)ms_steer_step(&core, &in, now, &out);
    }
    const double got = ms_q29_to_double(out.angle_rad[0][0]);
    if (!(got > 0.0))
        return -1;
    for (unsigned a = 0; a < vp->n_axles; a++)
        for (unsigned side = 0; side < 2; side++)
            ratio[ms_wheel_index(a, side)] = ms_q29_to_double(out.angle_rad[a][side]) / got;
    return 0;
}

/* Step 2: the bicycle model's gains and the mean delay of a_y after a step. */
static int bicycle_figures(const ms_vehicle_params *vp, const double *ratio, double v, ms_lane_estimate *e)
{
    ms_bicycle b;
    ms_vehicle_error err;
    const ms_real dt = MS_R(0.002);
    const ms_vehicle_init_opts ic = { .dt_s = dt, .speed_mps = (ms_real)v, .x_m = MS_R(0.0), .y_m = MS_R(0.0),
                                      .yaw_rad = MS_R(0.0) };
    if (ms_bicycle_init(&b, vp, &ic, &err) != MS_VEH_OK)
        return -1;
    ms_real steer[MS_MAX_WHEELS] = { 0 };
    const double ref_rad = REF_DEG * M_PI / 180.0;
    for (unsigned w = 0; w < 2u * vp->n_axles; w++)
        steer[w] = (ms_real)(ratio[w] * ref_rad);
    ms_bicycle_steady ss;
    if (ms_bicycle_steady_state(&b, steer, (ms_real)v, &ss) != MS_VEH_OK)
        return -1;
    const double ay_ss = (double)ss.lat_acc_mps2;
    if (!(ay_ss > 1e-6))
        return -1;   /* the steering gives no (or a negative) lateral acceleration */
    e->lat_acc_gain = ay_ss / REF_DEG;
    e->yaw_rate_gain = (double)ss.yaw_rate_radps * 180.0 / M_PI / REF_DEG;
    e->understeer_rad_per_mps2 = (double)ss.understeer_gradient_rad_per_mps2;
    double delay = 0.0;
    ms_vehicle_out out;
    for (unsigned k = 0; k < 10000u; k++) {   /* 20 s: the step response has settled */
        if (ms_bicycle_step(&b, steer, (ms_real)v, &out, &err) != MS_VEH_OK)
            return -1;
        delay += (1.0 - (double)out.lat_acc_cog_mps2 / ay_ss) * (double)dt;
    }
    e->delay_s = delay;
    return 0;
}

/* The quasi-steady lateral path of a bracket with c = a and gap g, normalised to 0..1: the
 * integral of F(s) - F(s - g), F the running integral of the bump, over the bump integral I and g.
 * Its 5-95 % rise (s). */
static double rise_of_gap(double g, double bump_i)
{
    /* y'(t) = (F(t) - F(t - g)) / (I g) integrates to 0..1 */
    const int n = (int)(2.0 * SHAPE_HALF_S / SHAPE_DT);
    double y = 0.0, t05 = NAN, t95 = NAN, f_run = 0.0;
    double *fcum = malloc((size_t)(n + 1) * sizeof *fcum);
    if (!fcum)
        return NAN;
    for (int i = 0; i <= n; i++) {
        const double t = -SHAPE_HALF_S + i * SHAPE_DT;
        f_run += bump(t) * SHAPE_DT;
        fcum[i] = f_run;
    }
    const int lag = (int)lround(g / SHAPE_DT);
    for (int i = 0; i <= n; i++) {
        const double dy = (fcum[i] - (i >= lag ? fcum[i - lag] : 0.0)) / (bump_i * g) * SHAPE_DT;
        y += dy;
        const double t = -SHAPE_HALF_S + i * SHAPE_DT;
        if (isnan(t05) && y >= 0.05)
            t05 = t;
        if (isnan(t95) && y >= 0.95)
            t95 = t;
    }
    free(fcum);
    return t95 - t05;
}

/* Build the parameters of amplitude amp (all four) from the timing of e. */
static void params_of(const ms_lane_estimate *e, double amp, ms_lane_params *lp)
{
    const double g = e->gap_s;
    lp->a1 = lp->c1 = lp->a2 = lp->c2 = amp;
    lp->b1 = e->t_mid1_s - e->delay_s - 0.5 * g;
    lp->d1 = lp->b1 + g;
    lp->b2 = e->t_mid2_s - e->delay_s - 0.5 * g;
    lp->d2 = lp->b2 + g;
}

/* Step 4's residual: the CoG's lateral position at the offset lane's middle minus its centre. */
static int slc_error(const ms_vehicle_params *vp, const int32_t *mdeg, const ms_dlc_opts *o, const ms_course *c,
                     const ms_lane_params *lp, double *err_m)
{
    ms_dlc_opts so = *o;
    so.single = true;
    so.stop_after_course = false;
    const double x_mid = 0.5 * (c->sec[MS_SEC_OFFSET].x0_m + c->sec[MS_SEC_OFFSET].x1_m);
    so.duration_s = x_mid / o->speed_mps + 1.0;
    const size_t cap = (size_t)(so.duration_s / 0.01) + 8u;
    ms_trace_sample *buf = malloc(cap * sizeof *buf);
    if (!buf)
        return -1;
    ms_trace tr;
    ms_trace_init(&tr, buf, cap, 0.01, vp->n_axles);
    ms_dlc_result r;
    const ms_dlc_status st = ms_dlc_run_local(vp, &so, lp, mdeg, &tr, &r);
    int rc = -1;
    if (st == MS_DLC_OK)
        for (size_t i = 1; i < tr.n; i++)
            if (tr.buf[i].x_m >= x_mid) {
                const ms_sample *p = &tr.buf[i - 1], *q = &tr.buf[i];
                const double w = (x_mid - p->x_m) / (q->x_m - p->x_m);
                const double y = p->y_m + w * (q->y_m - p->y_m);
                *err_m = y - 0.5 * (c->sec[MS_SEC_OFFSET].y_lo_m + c->sec[MS_SEC_OFFSET].y_hi_m);
                rc = 0;
                break;
            }
    free(buf);
    return rc;
}

int ms_lane_estimate_run(const ms_vehicle_params *vp, const int32_t *mdeg, const ms_dlc_opts *o, bool solve,
                         ms_lane_estimate *e, const char **why)
{
    memset(e, 0, sizeof *e);
    *why = NULL;
    if (!vp || !o || vp->n_axles < 2 || vp->n_axles > MS_MAX_AXLES) {
        *why = "vehicle / options";
        return -1;
    }
    if (!mdeg && vp->n_axles == 4)
        mdeg = ms_dlc_default_angles_mdeg;
    const double v = o->speed_mps;
    e->speed_mps = v;
    double ratio[MS_MAX_WHEELS] = { 0 };
    if (!mdeg || wheel_ratios(vp, mdeg, o, v, ratio) != 0) {
        *why = "the steering configuration (maximum angles or strategy) is refused or does not steer axle 1";
        return -1;
    }
    if (bicycle_figures(vp, ratio, v, e) != 0) {
        *why = "the bicycle model refuses the vehicle at this speed or the steering gives no lateral acceleration";
        return -1;
    }
    ms_course c;
    if (ms_dlc_course(vp, o, &c) != MS_COURSE_OK) {
        *why = "the course cannot be built for this vehicle";
        return -1;
    }
    e->lane_offset_m = 0.5 * (c.sec[MS_SEC_OFFSET].y_lo_m + c.sec[MS_SEC_OFFSET].y_hi_m) -
                       0.5 * (c.sec[MS_SEC_ENTRY].y_lo_m + c.sec[MS_SEC_ENTRY].y_hi_m);
    /* the body's centre, not the CoG, is centred on each transition */
    const double front = (double)vp->body_front_m, rear = (double)vp->body_rear_m;
    const double shift = 0.5 * (front - rear);
    const double x1 = 0.5 * (c.sec[MS_SEC_TRANS1].x0_m + c.sec[MS_SEC_TRANS1].x1_m) - shift;
    const double x2 = 0.5 * (c.sec[MS_SEC_TRANS2].x0_m + c.sec[MS_SEC_TRANS2].x1_m) - shift;
    e->t_mid1_s = x1 / v;
    e->t_mid2_s = x2 / v;
    const double win_m = (c.sec[MS_SEC_TRANS1].x1_m - c.sec[MS_SEC_TRANS1].x0_m) - (front + rear);
    e->window_s = win_m > 0.0 ? win_m / v : 0.0;
    double bi = 0.0;
    for (double s = -SHAPE_HALF_S; s < SHAPE_HALF_S; s += SHAPE_DT)
        bi += bump(s + 0.5 * SHAPE_DT) * SHAPE_DT;
    e->bump_integral_s = bi;
    /* the gap whose rise best fits the window (the rise grows with the gap) */
    double best_g = GAP_MIN_S, best_d = INFINITY;
    for (double g = GAP_MIN_S; g <= GAP_MAX_S + 1e-9; g += 0.01) {
        const double r = rise_of_gap(g, bi);
        if (fabs(r - e->window_s) < best_d) {
            best_d = fabs(r - e->window_s);
            best_g = g;
        }
    }
    e->gap_s = round(best_g * 100.0) / 100.0;
    e->rise_s = rise_of_gap(e->gap_s, bi);
    const double amp = e->lane_offset_m / (e->lat_acc_gain * bi * e->gap_s);
    params_of(e, amp, &e->lp_linear);
    e->lp = e->lp_linear;
    e->scale = 1.0;
    ms_lane_check chk;
    if (!ms_lane_params_validate(&e->lp_linear, false, &chk)) {
        *why = "the closed form's parameters are outside eq. 5.1's limits (amplitude or times)";
        return -1;
    }
    if (!solve)
        return 0;
    /* step 4: secant on k, the amplitude scale */
    double k0 = 1.0, k1 = 0.8, f0, f1;
    ms_lane_params lp;
    params_of(e, amp * k0, &lp);
    if (slc_error(vp, mdeg, o, &c, &lp, &f0) != 0)
        return 0;   /* the closed form stands */
    e->nonlinear_runs = 1;
    for (;;) {
        params_of(e, amp * k1, &lp);
        if (!ms_lane_params_validate(&lp, false, &chk) || slc_error(vp, mdeg, o, &c, &lp, &f1) != 0)
            return 0;
        e->nonlinear_runs++;
        if (fabs(f1) < 0.01) {
            e->lp = lp;
            e->scale = k1;
            e->solved = true;
            return 0;
        }
        if (e->nonlinear_runs >= MS_LANE_EST_MAX_RUNS || f1 == f0)
            return 0;
        double k2 = k1 - f1 * (k1 - k0) / (f1 - f0);
        if (!(k2 > 0.05))
            k2 = 0.05;
        if (k2 > 4.0)
            k2 = 4.0;
        k0 = k1;
        f0 = f1;
        k1 = k2;
    }
}

static void print_lp(FILE *f, const char *prefix, const char *key, const ms_lane_params *lp)
{
    double a[MS_LANE_N_PARAMS];
    ms_lane_params_to_array(lp, a);
    fprintf(f, "%s%s=%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", prefix, key, a[0], a[1], a[2], a[3], a[4], a[5], a[6],
            a[7]);
}

void ms_lane_estimate_print(FILE *f, const char *prefix, const ms_lane_estimate *e)
{
    print_lp(f, prefix, "params", &e->lp);
    print_lp(f, prefix, "params_linear", &e->lp_linear);
    fprintf(f, "%slat_acc_gain_mps2_per_deg=%.5f\n%syaw_rate_gain_dps_per_deg=%.5f\n", prefix, e->lat_acc_gain, prefix,
            e->yaw_rate_gain);
    fprintf(f, "%sundersteer_gradient_deg_per_g=%.4f\n%sdelay_s=%.4f\n%sbump_integral_s=%.5f\n", prefix,
            e->understeer_rad_per_mps2 * 180.0 / M_PI * 9.80665, prefix, e->delay_s, prefix, e->bump_integral_s);
    fprintf(f, "%slane_offset_m=%.4f\n%swindow_s=%.4f\n%sgap_s=%.2f\n%srise_s=%.4f\n", prefix, e->lane_offset_m,
            prefix, e->window_s, prefix, e->gap_s, prefix, e->rise_s);
    fprintf(f, "%st_mid1_s=%.4f\n%st_mid2_s=%.4f\n%sscale=%.5f\n%snonlinear_runs=%u\n%ssolved=%d\n", prefix,
            e->t_mid1_s, prefix, e->t_mid2_s, prefix, e->scale, prefix, e->nonlinear_runs, prefix, e->solved ? 1 : 0);
}
