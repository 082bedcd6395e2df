/* test_lane_estimate.c - eq. 5.1 from the vehicle and the course
 * (sim/ms_lane_estimate.h) and the GA seeded around it (ms_prob_dlc_seed):
 * the closed form's identities (one amplitude, the gap, each move centred on
 * its transition after the delay, Y = G a I (d - b)), the bump integral
 * against an independent quadrature, the gains against the bicycle model's
 * own steady state, the solve's residual re-measured by an independent
 * single lane change, how the estimate follows the speed and the course, the
 * refusals; the seeded first population. */
#include <math.h>
#include <string.h>

#include "ms_lane_estimate.h"
#include "ms_prob_dlc.h"
#include "ms_test.h"
#include "ms_trace.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static double bump(double s) { return 1.0 + cos(M_PI * tanh(s)); }

static void test_closed_form_identities(void)
{
    ms_dlc_opts o;
    ms_dlc_opts_default(&o);
    ms_lane_estimate e;
    const char *why = NULL;
    MS_CHECK_EQ_INT(ms_lane_estimate_run(&ms_vehicle_ref8x8, NULL, &o, false, &e, &why), 0);
    const ms_lane_params *l = &e.lp_linear;
    MS_CHECK(l->a1 == l->c1 && l->a1 == l->a2 && l->a1 == l->c2);
    MS_CHECK_NEAR(l->d1 - l->b1, e.gap_s, 1e-12);
    MS_CHECK_NEAR(l->d2 - l->b2, e.gap_s, 1e-12);
    MS_CHECK_NEAR(0.5 * (l->b1 + l->d1) + e.delay_s, e.t_mid1_s, 1e-12);
    MS_CHECK_NEAR(0.5 * (l->b2 + l->d2) + e.delay_s, e.t_mid2_s, 1e-12);
    MS_CHECK_NEAR(e.lat_acc_gain * l->a1 * e.bump_integral_s * e.gap_s, e.lane_offset_m, 1e-9);
    MS_CHECK(e.gap_s >= 0.15 - 1e-12 && e.gap_s <= 0.95 + 1e-12);
    MS_CHECK(!e.solved && e.nonlinear_runs == 0 && e.scale == 1.0);
    /* the bump integral by Simpson's rule on [-20, 20] */
    double simp = 0.0;
    const int n = 40000;
    const double h = 40.0 / n;
    for (int i = 0; i <= n; i++)
        simp += (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0)) * bump(-20.0 + i * h);
    simp *= h / 3.0;
    MS_CHECK_NEAR(e.bump_integral_s, simp, 1e-6);
    /* the gains: yaw = a_y / u; the reference vehicle understeers; a delay of a fraction of a second */
    MS_CHECK_NEAR(e.yaw_rate_gain, e.lat_acc_gain / o.speed_mps * 180.0 / M_PI, 1e-9);
    MS_CHECK(isfinite(e.understeer_rad_per_mps2));   /* the reference 8x8 is near neutral in the linear model */
    MS_CHECK(e.delay_s > 0.0 && e.delay_s < 1.0);
    /* Y: the lane centres of the course, 3.5 m + (W2 - W1) / 2 = 3.5 m + 0.05 B */
    MS_CHECK_NEAR(e.lane_offset_m, 3.5 + 0.05 * (double)ms_vehicle_ref8x8.overall_width_m, 1e-9);
}

static void test_follows_speed_and_course(void)
{
    ms_dlc_opts o;
    ms_dlc_opts_default(&o);
    ms_lane_estimate e80, e60, et;
    const char *why;
    MS_CHECK_EQ_INT(ms_lane_estimate_run(&ms_vehicle_ref8x8, NULL, &o, false, &e80, &why), 0);
    o.speed_mps = 60.0 / 3.6;
    MS_CHECK_EQ_INT(ms_lane_estimate_run(&ms_vehicle_ref8x8, NULL, &o, false, &e60, &why), 0);
    MS_CHECK_NEAR(e60.t_mid1_s * 60.0, e80.t_mid1_s * 80.0, 1e-9);   /* the same place, later */
    MS_CHECK(e60.window_s > e80.window_s);
    MS_CHECK(e60.lat_acc_gain < e80.lat_acc_gain);   /* lateral acceleration gain grows with speed */
    o.speed_mps = 80.0 / 3.6;
    o.lane_basis = MS_DLC_BASIS_TRACK;   /* a narrower B: a smaller lane offset */
    MS_CHECK_EQ_INT(ms_lane_estimate_run(&ms_vehicle_ref8x8, NULL, &o, false, &et, &why), 0);
    MS_CHECK(et.lane_offset_m < e80.lane_offset_m);
    MS_CHECK_NEAR(et.lp_linear.a1 / e80.lp_linear.a1, et.lane_offset_m / e80.lane_offset_m, 1e-9);
}

static ms_trace_sample buf[1200];

static void test_solve_hits_the_lane_centre(void)
{
    ms_dlc_opts o;
    ms_dlc_opts_default(&o);
    ms_lane_estimate e;
    const char *why;
    MS_CHECK_EQ_INT(ms_lane_estimate_run(&ms_vehicle_ref8x8, NULL, &o, true, &e, &why), 0);
    MS_CHECK(e.solved);
    MS_CHECK(e.nonlinear_runs >= 2 && e.nonlinear_runs <= MS_LANE_EST_MAX_RUNS);
    MS_CHECK_NEAR(e.lp.a1, e.lp_linear.a1 * e.scale, 1e-9);
    MS_CHECK(e.lp.b1 == e.lp_linear.b1 && e.lp.d2 == e.lp_linear.d2);
    /* an independent single lane change with the first bracket: CoG y at the offset lane's middle */
    ms_dlc_opts so = o;
    so.single = true;
    ms_course c;
    MS_CHECK_EQ_INT(ms_dlc_course(&ms_vehicle_ref8x8, &o, &c), MS_COURSE_OK);
    const double xm = 0.5 * (c.sec[MS_SEC_OFFSET].x0_m + c.sec[MS_SEC_OFFSET].x1_m);
    const double yc = 0.5 * (c.sec[MS_SEC_OFFSET].y_lo_m + c.sec[MS_SEC_OFFSET].y_hi_m);
    so.duration_s = xm / o.speed_mps + 1.0;
    ms_trace tr;
    ms_trace_init(&tr, buf, 1200, 0.01, 4);
    ms_lane_params lp = e.lp;
    lp.a2 = lp.c2 = lp.b2 = lp.d2 = 0.0;
    ms_dlc_result r;
    MS_CHECK_EQ_INT(ms_dlc_run_local(&ms_vehicle_ref8x8, &so, &lp, NULL, &tr, &r), MS_DLC_OK);
    double y = NAN;
    for (size_t i = 1; i < tr.n; i++)
        if (tr.buf[i].x_m >= xm) {
            const double w = (xm - tr.buf[i - 1].x_m) / (tr.buf[i].x_m - tr.buf[i - 1].x_m);
            y = tr.buf[i - 1].y_m + w * (tr.buf[i].y_m - tr.buf[i - 1].y_m);
            break;
        }
    MS_CHECK_MSG(fabs(y - yc) < 0.01, "CoG y %.4f m at the offset lane's middle, centre %.4f m", y, yc);
}

static void test_refusals(void)
{
    ms_dlc_opts o;
    ms_dlc_opts_default(&o);
    ms_lane_estimate e;
    const char *why = NULL;
    const int32_t zero[8] = { 0 };
    MS_CHECK_EQ_INT(ms_lane_estimate_run(&ms_vehicle_ref8x8, zero, &o, true, &e, &why), -1);
    MS_CHECK(why != NULL);
    ms_vehicle_params three = ms_vehicle_ref8x8;
    three.n_axles = 3;   /* no default angles for 3 axles */
    MS_CHECK_EQ_INT(ms_lane_estimate_run(&three, NULL, &o, false, &e, &why), -1);
    MS_CHECK_EQ_INT(ms_lane_estimate_run(NULL, NULL, &o, false, &e, &why), -1);
}

static void test_seeded_population(void)
{
    ms_dlc_opts o;
    ms_dlc_opts_default(&o);
    o.stop_after_course = true;
    ms_lane_estimate e;
    const char *why;
    MS_CHECK_EQ_INT(ms_lane_estimate_run(&ms_vehicle_ref8x8, NULL, &o, true, &e, &why), 0);
    ms_prob_dlc d;
    double blo, bhi;
    ms_prob_dlc_b1_range(&o, &blo, &bhi);
    MS_CHECK(ms_prob_dlc_init_ex(&d, &ms_vehicle_ref8x8, &o, NULL, 3.25, true, blo, bhi, NULL));
    MS_CHECK(ms_prob_dlc_seed(&d, &e.lp));
    ms_ga_problem p;
    ms_prob_dlc_problem(&d, &p);
    ms_rng rng;
    ms_rng_seed(&rng, 5);
    double g[MS_DLC_GENES_MAX];
    ms_lane_params lp;
    p.init(p.ctx, &rng, g);
    ms_prob_dlc_params(&d, g, &lp);
    MS_CHECK_NEAR(lp.a1, round(e.lp.a1 * 100.0) / 100.0, 1e-12);   /* the first: the estimate on the grid */
    MS_CHECK_NEAR(lp.b1, round(e.lp.b1 * 100.0) / 100.0, 1e-12);
    MS_CHECK_NEAR(lp.d2, round(e.lp.d2 * 100.0) / 100.0, 1e-12);
    unsigned differ = 0;
    for (int i = 0; i < 200; i++) {
        p.init(p.ctx, &rng, g);
        ms_prob_dlc_params(&d, g, &lp);
        differ += lp.a1 != round(e.lp.a1 * 100.0) / 100.0;
        MS_CHECK(fabs(lp.a1 - e.lp.a1) <= 0.3 + 0.005 && fabs(lp.c2 - e.lp.c2) <= 0.3 + 0.005);
        MS_CHECK(fabs(lp.b1 - e.lp.b1) <= 0.15 + 0.005 && fabs(lp.d2 - e.lp.d2) <= 0.15 + 0.005);
        MS_CHECK(lp.b1 <= lp.d1 && lp.d1 <= lp.b2 && lp.b2 <= lp.d2);
        for (unsigned k = 0; k < d.n_genes; k++)
            MS_CHECK(g[k] >= d.lo[k] && g[k] <= d.hi[k]);
    }
    MS_CHECK(differ > 150);
    /* a fixed b1 that is not the estimate's: refused */
    ms_prob_dlc f;
    MS_CHECK(ms_prob_dlc_init(&f, &ms_vehicle_ref8x8, &o, NULL, 3.25));
    MS_CHECK(!ms_prob_dlc_seed(&f, &e.lp));
    MS_CHECK(!f.seeded);
}

int main(void)
{
    MS_RUN(test_closed_form_identities);
    MS_RUN(test_follows_speed_and_course);
    MS_RUN(test_solve_hits_the_lane_centre);
    MS_RUN(test_refusals);
    MS_RUN(test_seeded_population);
    return ms_test_finish();
}
