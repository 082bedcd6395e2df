/* test_turn.c - circle fits, trace recorder and the steady-turn maneuver. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ms_circle.h"
#include "ms_steer_provider.h"
#include "ms_steercfg.h"
#include "ms_test.h"
#include "ms_test_files.h"
#include "ms_trace.h"
#include "ms_turn.h"

static const int32_t original_mdeg[8] = { -27000, -13700, 13700, 27000, -23000, -8390, 8390, 23000 };

static uint64_t rs = 0x243F6A8885A308D3ull;
static double urand(void)
{
    rs ^= rs << 13;
    rs ^= rs >> 7;
    rs ^= rs << 17;
    return (double)(rs >> 11) * (1.0 / 9007199254740992.0);
}

/* The three-point radius of any three distinct points on an exact circle is that circle's radius. */
static void test_three_point_exact_circle(void)
{
    int worst = 0;
    double worst_err = 0;
    for (int k = 0; k < 20000; k++) {
        double r = 0.5 + urand() * 50.0, cx = (urand() - 0.5) * 2000.0, cy = (urand() - 0.5) * 2000.0;
        double a[3];
        for (int i = 0; i < 3; i++)
            a[i] = urand() * 6.283185307179586;
        /* distinct points (closer than 1e-3 rad the test itself becomes ill-posed) */
        if (fabs(a[0] - a[1]) < 1e-3 || fabs(a[1] - a[2]) < 1e-3 || fabs(a[0] - a[2]) < 1e-3)
            continue;
        double rr, ox, oy;
        ms_circle_status st = ms_circle_3pt(cx + r * cos(a[0]), cy + r * sin(a[0]), cx + r * cos(a[1]),
                                            cy + r * sin(a[1]), cx + r * cos(a[2]), cy + r * sin(a[2]), &rr, &ox, &oy);
        MS_CHECK(st == MS_CIRCLE_OK);
        double e = fabs(rr / r - 1.0);
        if (e > worst_err) {
            worst_err = e;
            worst = k;
        }
        MS_CHECK_NEAR(ox, cx, 1e-6 * (r + 1000.0));
        MS_CHECK_NEAR(oy, cy, 1e-6 * (r + 1000.0));
    }
    MS_CHECK_MSG(worst_err < 1e-6, "worst relative radius error %.3g (case %d)", worst_err, worst);
    double rr;
    MS_CHECK(ms_circle_3pt(0, 0, 1, 1, 2, 2, &rr, NULL, NULL) == MS_CIRCLE_E_DEGENERATE);   /* collinear */
    MS_CHECK(ms_circle_3pt(1, 1, 1, 1, 3, 0, &rr, NULL, NULL) == MS_CIRCLE_E_DEGENERATE);   /* coincident */
}

/* The least-squares circle is exact on points of a circle (arc or many turns), and sensible with noise. */
static void test_lsq_circle(void)
{
    const double spans[3] = { 0.5, 3.0, 20.0 };
    for (int s = 0; s < 3; s++) {
        ms_circle_fit f;
        ms_circle_fit_reset(&f);
        double r = 7.43284, cx = 100.0, cy = -50.0;
        for (int i = 0; i < 5000; i++) {
            double a = spans[s] * i / 4999.0;
            ms_circle_fit_add(&f, cx + r * cos(a), cy + r * sin(a));
        }
        double rr, ox, oy;
        MS_CHECK(ms_circle_fit_solve(&f, &rr, &ox, &oy) == MS_CIRCLE_OK);
        MS_CHECK_NEAR(rr, r, 1e-7);
        MS_CHECK_NEAR(ox, cx, 1e-6);
        MS_CHECK_NEAR(oy, cy, 1e-6);
    }
    ms_circle_fit f;
    ms_circle_fit_reset(&f);
    for (int i = 0; i < 100; i++)
        ms_circle_fit_add(&f, i, 2.0 * i);   /* a line: no circle */
    double rr;
    MS_CHECK(ms_circle_fit_solve(&f, &rr, NULL, NULL) == MS_CIRCLE_E_DEGENERATE);
}

/* The recorder samples on its interval grid, counts what did not fit, and the
 * CSV has a header with units and one row per sample (temp file renamed away). */
static void test_trace_csv(void)
{
    ms_trace_sample buf[30];
    ms_trace tr;
    ms_trace_init(&tr, buf, 30, 0.1, 4);
    ms_vehicle_out o;
    memset(&o, 0, sizeof o);
    for (int k = 1; k <= 1000; k++) {
        o.t_s = k * 0.005;
        o.x_m = k;
        ms_sample smp;
        memset(&smp, 0, sizeof smp);
        ms_sample_from_out(&o, (uint64_t)k * 5000u, &smp);
        smp.steer_pct = 50.0;
        ms_trace_record(&tr, &smp);
    }
    /* 5 s at 0.1 s: the first call, then 0.1, 0.2, .. 5.0: 51 samples due, 30 fit */
    MS_CHECK_EQ_INT(tr.n, 30);
    MS_CHECK_EQ_INT(tr.dropped, 21);
    MS_CHECK_NEAR(buf[0].t_s, 0.005, 1e-9);
    MS_CHECK_NEAR(buf[2].t_s - buf[1].t_s, 0.1, 1e-9);
    char path[256], err[256];
    snprintf(path, sizeof path, "build/test_trace_%ld.csv", (long)getpid());
    MS_CHECK(ms_trace_write_csv(&tr, path, err, sizeof err) == 0);
    FILE *f = fopen(path, "r");
    MS_CHECK(f != NULL);
    if (f) {
        char line[8192];
        int rows = 0;
        MS_CHECK(fgets(line, sizeof line, f) != NULL);
        MS_CHECK(strstr(line, "t_s,x_m,y_m") == line);
        MS_CHECK(strstr(line, "slip_L1_deg") && strstr(line, "fz_R4_n") && !strstr(line, "L5"));
        while (fgets(line, sizeof line, f))
            rows++;
        fclose(f);
        MS_CHECK_EQ_INT(rows, 30);
    }
    MS_CHECK_EQ_INT(ms_test_temp_files(path), 0);
    remove(path);
    MS_CHECK(ms_trace_write_csv(&tr, "/nonexistent-dir/x.csv", err, sizeof err) == -1);
    MS_CHECK(strstr(err, "nonexistent") != NULL);
}

/* The steady turn of the original configuration is steady in its window, the
 * two radius estimates agree, and the reported figures are consistent. */
static void test_original_turn_steady(void)
{
    ms_turn_opts o;
    ms_turn_opts_default(&o);
    for (int kind = 0; kind < 2; kind++) {
        o.model = (ms_model_kind)kind;
        ms_turn_result r;
        MS_CHECK(ms_turn_run_local(&ms_vehicle_ref8x8, &o, original_mdeg, NULL, &r) == MS_TURN_OK);
        MS_CHECK_MSG(r.steady, "model %d not steady: 0x%x (halves %.3f / %.3f mm)", kind, r.not_steady,
                     r.radius_half1_mm, r.radius_half2_mm);
        MS_CHECK(r.left_turn);
        MS_CHECK_NEAR(r.radius_mm, r.radius_lsq_mm, 0.5);
        /* curb point is outside the front wheel, well outside the CoG path */
        MS_CHECK(r.radius_mm > r.radius_cog_mm + 1000.0);
        /* v = r R at the CoG */
        MS_CHECK_NEAR(r.yaw_rate_dps * 3.14159265358979 / 180.0 * r.radius_cog_mm / 1000.0, o.speed_mps,
                      1e-3 * o.speed_mps);
        MS_CHECK(r.max_slip_deg > 0.5 && r.max_slip_deg < 15.0);
        MS_CHECK(r.max_slip_wheel >= 0 && r.max_slip_wheel < 8);
        if (kind == MS_MODEL_NONLINEAR) {
            MS_CHECK(r.roll_deg > 0.5);
            /* the accelerometer also reads g sin(roll) */
            MS_CHECK_NEAR(r.lat_acc_body_g, r.lat_acc_cog_g * cos(r.roll_deg / 57.2958) + sin(r.roll_deg / 57.2958),
                          1e-4);
        }
    }
}

/* A window that is not steady is reported as such (the window here starts
 * during the steering ramp), instead of yielding a radius. */
static void test_unsteady_window_reported(void)
{
    ms_turn_opts o;
    ms_turn_opts_default(&o);
    o.window_start_s = 2.0;
    o.duration_s = 12.0;
    ms_turn_result r;
    MS_CHECK(ms_turn_run_local(&ms_vehicle_ref8x8, &o, original_mdeg, NULL, &r) == MS_TURN_OK);
    MS_CHECK(!r.steady);
    MS_CHECK(r.not_steady & (MS_TURN_NS_RADIUS_DRIFT | MS_TURN_NS_SLIP_DRIFT));
}

/* The turn at speed (issue 13): a vehicle that spins out or leaves the model's
 * range is a turn that is not steady, reported with the reason and the time,
 * not an error; the documented speed bounds (0.5 and 45 m/s) run. */
static void test_lost_turn_reported(void)
{
    static const struct {
        double kmh;
        ms_turn_lost why;
    } cases[] = {
        {1.8, MS_TURN_LOST_SPEED_LOW},   /* the speed loop dips under the model's 0.5 m/s */
        {20.0, MS_TURN_LOST_SPIN_OUT},   /* full lock at 20 km/h: the reference 8x8 spins */
        {162.0, MS_TURN_LOST_SPEED_HIGH},
        {10.0, MS_TURN_LOST_NONE},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ms_turn_opts o;
        ms_turn_opts_default(&o);
        o.speed_mps = cases[i].kmh / 3.6;
        ms_turn_result r;
        const ms_turn_status st = ms_turn_run_local(&ms_vehicle_ref8x8, &o, original_mdeg, NULL, &r);
        MS_CHECK_MSG(st == MS_TURN_OK, "%g km/h: %s (%s)", cases[i].kmh, ms_turn_status_name(st),
                     r.field ? r.field : "-");
        MS_CHECK_MSG(r.lost == cases[i].why, "%g km/h: lost %s, expected %s", cases[i].kmh,
                     ms_turn_lost_name(r.lost), ms_turn_lost_name(cases[i].why));
        if (cases[i].why == MS_TURN_LOST_NONE) {
            MS_CHECK(r.steady && !(r.not_steady & MS_TURN_NS_LOST));
            continue;
        }
        MS_CHECK(!r.steady && (r.not_steady & MS_TURN_NS_LOST));
        MS_CHECK(r.lost_at_s > 0.0 && r.lost_at_s < o.duration_s);
        MS_CHECK_NEAR(r.simulated_s, r.lost_at_s, 1e-9);
        if (cases[i].why == MS_TURN_LOST_SPIN_OUT)
            MS_CHECK(fabs(r.lost_body_slip_deg) > MS_TURN_SPIN_OUT_DEG && r.lost_at_s > o.ramp_s * 0.5);
        else
            MS_CHECK(fabs(r.lost_body_slip_deg) < 5.0);
    }
}

/* Steering from a custom provider: the maneuver does not depend on the in-process core. */
typedef struct {
    ms_steer core;
    int calls;
    int fail_at;
} counting_provider;

static int counting(void *ctx, const ms_steer_input *in, uint32_t now_us, ms_steer_output *out)
{
    counting_provider *c = ctx;
    if (++c->calls == c->fail_at)
        return 7;
    return ms_steer_provider_core(&c->core, in, now_us, out);
}

static void test_provider_and_period(void)
{
    ms_turn_opts o;
    ms_turn_opts_default(&o);
    ms_steer_cfg cfg;
    ms_cfg_result cres;
    MS_CHECK(ms_steercfg_for_vehicle(&ms_vehicle_ref8x8, original_mdeg, &cfg, &cres) == MS_CFG_OK);
    counting_provider c = { .calls = 0, .fail_at = -1 };
    MS_CHECK(ms_steer_init(&c.core, &cfg, &ms_steer_params_default) == MS_STEER_OK);
    ms_turn_result r, rl;
    MS_CHECK(ms_turn_run(&ms_vehicle_ref8x8, &o, counting, &c, NULL, &r) == MS_TURN_OK);
    MS_CHECK_EQ_INT(c.calls, 5000);   /* 50 s at the 10 ms steering period */
    MS_CHECK(ms_turn_run_local(&ms_vehicle_ref8x8, &o, original_mdeg, NULL, &rl) == MS_TURN_OK);
    MS_CHECK(r.radius_mm == rl.radius_mm && r.max_slip_deg == rl.max_slip_deg);
    c.calls = 0;
    c.fail_at = 100;
    ms_steer_reset(&c.core);
    MS_CHECK(ms_turn_run(&ms_vehicle_ref8x8, &o, counting, &c, NULL, &r) == MS_TURN_E_PROVIDER);
    MS_CHECK_EQ_INT(r.provider_rc, 7);
    /* bad options are named */
    o.dt_s = 0.5;
    MS_CHECK(ms_turn_run_local(&ms_vehicle_ref8x8, &o, original_mdeg, NULL, &r) == MS_TURN_E_OPTS);
    MS_CHECK(r.field && strstr(r.field, "dt_s"));
    ms_turn_opts_default(&o);
    o.window_start_s = 60;
    MS_CHECK(ms_turn_run_local(&ms_vehicle_ref8x8, &o, original_mdeg, NULL, &r) == MS_TURN_E_OPTS);
    /* an outer angle larger than the inner is refused by the configuration check */
    int32_t bad[8];
    memcpy(bad, original_mdeg, sizeof bad);
    bad[4] = -29000;
    ms_turn_opts_default(&o);
    MS_CHECK(ms_turn_run_local(&ms_vehicle_ref8x8, &o, bad, NULL, &r) == MS_TURN_E_OPTS);
}

/* The cubic STEP of METHOD.md section 3. */
/* The in-process core's parameters (shared by the turn, the lane change and
 * steerplant's local mode): step = period, timeouts at least 5 periods. */
static void test_provider_params(void)
{
    const ms_steer_params d = ms_steer_params_default;
    ms_steer_params p = ms_steer_provider_params(d.step_us);
    MS_CHECK_EQ_INT(p.step_us, d.step_us);
    MS_CHECK_EQ_INT(p.demand_timeout_us, d.demand_timeout_us > 5u * d.step_us ? d.demand_timeout_us : 5u * d.step_us);
    p = ms_steer_provider_params(100000u);
    MS_CHECK_EQ_INT(p.step_us, 100000u);
    MS_CHECK_EQ_INT(p.demand_timeout_us, 500000u);
    MS_CHECK_EQ_INT(p.speed_timeout_us, 500000u);
    MS_CHECK_EQ_INT(p.speed_max_mps, d.speed_max_mps);
    MS_CHECK_EQ_INT(p.aws_fade_end_mps, d.aws_fade_end_mps);
}

static void test_step_cubic(void)
{
    MS_CHECK(ms_step_cubic(-1, 0, 0, 10, 1) == 0.0);
    MS_CHECK(ms_step_cubic(11, 0, 0, 10, 1) == 1.0);
    MS_CHECK_NEAR(ms_step_cubic(5, 0, 0, 10, 1), 0.5, 1e-15);
    MS_CHECK_NEAR(ms_step_cubic(2.5, 0, 0, 10, 27), 27 * 0.0625 * 2.5, 1e-12);   /* s^2 (3 - 2 s) */
}

/* A 0.1 deg change of one wheel's angle moves the radius by about 1 mm (METHOD.md 3): same order here. */
static void test_radius_sensitivity(void)
{
    ms_turn_opts o;
    ms_turn_opts_default(&o);
    ms_turn_result r0, r1;
    int32_t a[8];
    memcpy(a, original_mdeg, sizeof a);
    MS_CHECK(ms_turn_run_local(&ms_vehicle_ref8x8, &o, a, NULL, &r0) == MS_TURN_OK);
    a[0] -= 100;   /* L1 0.1 deg more lock */
    MS_CHECK(ms_turn_run_local(&ms_vehicle_ref8x8, &o, a, NULL, &r1) == MS_TURN_OK);
    double d = r0.radius_mm - r1.radius_mm;
    printf("# L1 +0.1 deg lock: radius %.3f -> %.3f mm (%.2f mm)\n", r0.radius_mm, r1.radius_mm, d);
    MS_CHECK_MSG(d > 0.1 && d < 20.0, "radius change %.3f mm for 0.1 deg more lock", d);
}

/* Early stop changes no reported figure by more than 0.1 mm or 0.001 deg, on
 * the original configuration and on random configurations inside the GA's
 * gene limits (METHOD.md Table 4.2), and really stops early. */
static void test_early_stop_equivalence(void)
{
    /* Table 4.2: L1..L4, R1..R4 limits (deg, thesis signs) */
    static const double lo[8] = { -30, -15, 5, 20, -28, -13, 3, 18 };
    static const double hi[8] = { -20, -5, 15, 30, -18, -3, 13, 28 };
    for (int k = 0; k < 6; k++) {
        int32_t a[8];
        if (k == 0) {
            memcpy(a, original_mdeg, sizeof a);
        } else {
            for (int ax = 0; ax < 4; ax++) {
                double in = lo[ax] + urand() * (hi[ax] - lo[ax]);
                double out;
                do   /* outer smaller in magnitude than inner (METHOD.md 4) */
                    out = lo[4 + ax] + urand() * (hi[4 + ax] - lo[4 + ax]);
                while (fabs(out) >= fabs(in));
                a[ax] = (int32_t)lround(in * 10) * 100;
                a[4 + ax] = (int32_t)lround(out * 10) * 100;
            }
        }
        for (int kind = 0; kind < 2; kind++) {
            ms_turn_opts o;
            ms_turn_opts_default(&o);
            o.model = (ms_model_kind)kind;
            ms_turn_result f, e;
            MS_CHECK(ms_turn_run_local(&ms_vehicle_ref8x8, &o, a, NULL, &f) == MS_TURN_OK);
            o.early_stop = true;
            MS_CHECK(ms_turn_run_local(&ms_vehicle_ref8x8, &o, a, NULL, &e) == MS_TURN_OK);
            MS_CHECK(f.steady && e.steady);
            MS_CHECK_MSG(e.stopped_early && e.simulated_s < 0.8 * f.simulated_s, "case %d: stopped at %.2f s", k,
                         e.simulated_s);
            MS_CHECK_NEAR(e.radius_mm, f.radius_mm, 0.1);
            MS_CHECK_NEAR(e.radius_lsq_mm, f.radius_lsq_mm, 0.1);
            MS_CHECK_NEAR(e.radius_cog_mm, f.radius_cog_mm, 0.1);
            MS_CHECK_NEAR(e.max_slip_deg, f.max_slip_deg, 0.001);
            MS_CHECK_EQ_INT(e.max_slip_wheel, f.max_slip_wheel);
            MS_CHECK_NEAR(e.roll_deg, f.roll_deg, 0.001);
            MS_CHECK_NEAR(e.yaw_rate_dps, f.yaw_rate_dps, 0.001);
            MS_CHECK_NEAR(e.lat_acc_cog_g, f.lat_acc_cog_g, 1e-4);
            MS_CHECK_NEAR(e.lat_acc_body_g, f.lat_acc_body_g, 1e-4);
            MS_CHECK_NEAR(e.min_fz_n, f.min_fz_n, 1.0);
        }
    }
}

/* 2 to 6 axles: a generic vehicle of each size turns steadily, to the left,
 * with the curb point outside the CoG path. */
static void test_axle_counts(void)
{
    for (unsigned n = 2; n <= MS_MAX_AXLES; n++) {
        ms_vehicle_params p = ms_vehicle_ref8x8;
        p.n_axles = (uint8_t)n;
        int32_t mdeg[2 * MS_MAX_AXLES];
        double span = 4.8, gap = span / (double)(n - 1);   /* first to last axle 4.8 m */
        for (unsigned a = 0; a < n; a++) {
            p.axle[a] = ms_vehicle_ref8x8.axle[0];
            p.axle[a].x_m = (ms_real)(span / 2.0 - gap * (double)a);
            p.axle[a].roll_stiffness_share = (ms_real)(1.0 / n);
            p.axle[a].drive_share = (ms_real)(1.0 / n);
            /* Ackermann maxima about a centre 8 m to the left of the CoG (thesis signs: front negative) */
            double x = (double)p.axle[a].x_m, h = 0.5 * (double)p.axle[a].track_m;
            double in = atan(x / (8.0 - h)) * 57.29577951308232, out = atan(x / (8.0 + h)) * 57.29577951308232;
            mdeg[a] = -(int32_t)lround(in * 1000.0);
            mdeg[n + a] = -(int32_t)lround(out * 1000.0);
        }
        p.yaw_inertia_kgm2 = (ms_real)(p.mass_kg * (span * span + 8.0) / 12.0);
        if (n % 2 == 1) {   /* an axle at the CoG does not steer */
            mdeg[n / 2] = 0;
            mdeg[n + n / 2] = 0;
        }
        ms_turn_opts o;
        ms_turn_opts_default(&o);
        o.speed_mps = 3.0 / 3.6;   /* walking pace: little slip needed for the centripetal force */
        ms_turn_result r;
        ms_turn_status st = ms_turn_run_local(&p, &o, mdeg, NULL, &r);
        MS_CHECK_MSG(st == MS_TURN_OK, "%u axles: %s (%s)", n, ms_turn_status_name(st), r.field ? r.field : "?");
        MS_CHECK_MSG(r.steady, "%u axles: not steady 0x%x", n, r.not_steady);
        MS_CHECK(r.left_turn);
        MS_CHECK(r.radius_mm > r.radius_cog_mm);
        /* Ackermann maxima: the CoG runs on the 8 m circle and slips stay small (the
         * tire's conicity/ply-steer offsets account for most of what is left) */
        MS_CHECK_MSG(fabs(r.radius_cog_mm - 8000.0) < 40.0, "%u axles: CoG radius %.1f mm", n, r.radius_cog_mm);
        MS_CHECK_MSG(r.max_slip_deg < 0.5, "%u axles: max slip %.3f deg", n, r.max_slip_deg);
        printf("# %u axles: CoG radius %.1f mm, curb %.1f mm, max slip %.3f deg\n", n, r.radius_cog_mm, r.radius_mm, r.max_slip_deg);
    }
}

int main(void)
{
    MS_RUN(test_three_point_exact_circle);
    MS_RUN(test_lsq_circle);
    MS_RUN(test_trace_csv);
    MS_RUN(test_step_cubic);
    MS_RUN(test_provider_params);
    MS_RUN(test_original_turn_steady);
    MS_RUN(test_unsteady_window_reported);
    MS_RUN(test_lost_turn_reported);
    MS_RUN(test_provider_and_period);
    MS_RUN(test_radius_sensitivity);
    MS_RUN(test_early_stop_equivalence);
    MS_RUN(test_axle_counts);
    return ms_test_finish();
}
