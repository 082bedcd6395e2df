/* test_prob_axles.c - the axle-position problem (sim/ms_prob_axles.h): its bounds
 * from the hull and the tire, the order-and-spacing repair and the GA hooks, the
 * reference layout giving the turn problem's fitness bit for bit, and what follows
 * a layout (static axle loads, yaw inertia, the steering configuration). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ms_cfgfile.h"
#include "ms_prob_axles.h"
#include "ms_prob_turn.h"
#include "ms_steercfg.h"
#include "ms_test.h"

static const ms_axles_bounds dflt = {MS_AXLES_DEFAULT_OVERHANG_M, MS_AXLES_DEFAULT_OVERHANG_M,
                                     MS_AXLES_DEFAULT_WHEEL_GAP_M};

static void setup(ms_prob_axles *x, const int32_t *fixed)
{
    ms_turn_opts o;
    ms_turn_opts_default(&o);
    char err[800];
    const int rc = ms_prob_axles_init(x, &ms_vehicle_ref8x8, &o, 0.5, fixed, &dflt, err, sizeof err);
    MS_CHECK_MSG(rc == 0, "init: %s", err);
}

/* Ordered front to rear, spaced, inside the bounds, on the 1 mm grid; 1 if so. */
static int layout_valid(const ms_prob_axles *x, const double *pos, char *why, size_t n)
{
    const double s = (double)x->spacing_mm / 1000.0;
    for (unsigned k = 0; k < MS_AXLES_N; k++) {
        if (!(pos[k] >= (double)x->lo_mm[k] / 1000.0 - 1e-9 && pos[k] <= (double)x->hi_mm[k] / 1000.0 + 1e-9)) {
            snprintf(why, n, "x%u = %.17g outside [%lld, %lld] mm", k + 1u, pos[k], (long long)x->lo_mm[k],
                     (long long)x->hi_mm[k]);
            return 0;
        }
        if (fabs(pos[k] * 1000.0 - round(pos[k] * 1000.0)) > 1e-6) {
            snprintf(why, n, "x%u = %.17g off the 1 mm grid", k + 1u, pos[k]);
            return 0;
        }
        if (k > 0 && !(pos[k - 1] - pos[k] >= s - 1e-9)) {
            snprintf(why, n, "axles %u-%u %.4f m apart (min %.3f)", k, k + 1u, pos[k - 1] - pos[k], s);
            return 0;
        }
    }
    return 1;
}

static void test_axles_bounds_from_hull_and_tire(void)
{
    ms_prob_axles x;
    setup(&x, NULL);
    /* built-in 8x8: hull 4.0 m either side, tire radius 0.63 m, overhang 0.5 m, gap 0.2 m */
    MS_CHECK_EQ_INT((int)x.front_mm, 2870);
    MS_CHECK_EQ_INT((int)x.rear_mm, -2870);
    MS_CHECK_EQ_INT((int)x.spacing_mm, 1460);
    MS_CHECK_EQ_INT((int)x.n_genes, 12);
    MS_CHECK_EQ_INT((int)x.pos0, 8);
    const long long lo[4] = {1510, 50, -1410, -2870}, hi[4] = {2870, 1410, -50, -1510};
    for (unsigned k = 0; k < 4; k++) {
        MS_CHECK_MSG(x.lo_mm[k] == lo[k] && x.hi_mm[k] == hi[k], "axle %u: [%lld, %lld] mm", k + 1u,
                     (long long)x.lo_mm[k], (long long)x.hi_mm[k]);
        MS_CHECK_NEAR(x.lo[8 + k], (double)lo[k] / 1000.0, 1e-12);
        MS_CHECK_NEAR(x.hi[8 + k], (double)hi[k] / 1000.0, 1e-12);
    }
    /* the reference layout is inside */
    double ref[4];
    char why[200];
    for (unsigned k = 0; k < 4; k++)
        ref[k] = round((double)ms_vehicle_ref8x8.axle[k].x_m * 1000.0) / 1000.0;
    MS_CHECK_MSG(layout_valid(&x, ref, why, sizeof why), "reference: %s", why);
    /* the angles held: positions only */
    ms_prob_axles xf;
    setup(&xf, ms_maxangles_original.thesis_mdeg);
    MS_CHECK_EQ_INT((int)xf.n_genes, 4);
    MS_CHECK_EQ_INT((int)xf.pos0, 0);
    /* bad setups: a spacing the hull cannot hold, another axle count, a negative overhang */
    ms_turn_opts o;
    ms_turn_opts_default(&o);
    char err[800];
    ms_axles_bounds wide = dflt;
    wide.wheel_gap_m = 1.0; /* 3 x 2.26 m = 6.78 m > 5.74 m */
    MS_CHECK(ms_prob_axles_init(&x, &ms_vehicle_ref8x8, &o, 0.5, NULL, &wide, err, sizeof err) != 0 &&
             strstr(err, "wheel_gap_m = 1,") && strstr(err, "6.780 m") && strstr(err, "2.870 m"));
    ms_vehicle_params v3 = ms_vehicle_ref8x8;
    v3.n_axles = 3;
    MS_CHECK(ms_prob_axles_init(&x, &v3, &o, 0.5, NULL, &dflt, err, sizeof err) != 0 && strstr(err, "n_axles = 3") &&
             strstr(err, "allowed: 4"));
    ms_axles_bounds neg = dflt;
    neg.overhang_rear_m = -0.1;
    MS_CHECK(ms_prob_axles_init(&x, &ms_vehicle_ref8x8, &o, 0.5, NULL, &neg, err, sizeof err) != 0 &&
             strstr(err, "overhang_rear_m = -0.1"));
    MS_CHECK(ms_prob_axles_init(&x, &ms_vehicle_ref8x8, &o, 1.5, NULL, &dflt, err, sizeof err) != 0 &&
             strstr(err, "b1"));
}

static void test_axles_repair_and_hooks_keep_rules(void)
{
    ms_prob_axles x;
    setup(&x, NULL);
    ms_ga_problem p;
    ms_prob_axles_problem(&x, &p);
    MS_CHECK(p.n_genes == 12 && p.n_cut_points == 5 && p.cut_points[3] == 8);
    ms_rng r;
    ms_rng_seed(&r, 11);
    char why[200];
    int bad = 0;
    double seen_lo[4] = {1e9, 1e9, 1e9, 1e9}, seen_hi[4] = {-1e9, -1e9, -1e9, -1e9};
    for (int n = 0; n < 20000; n++) {
        /* repair of anything: out of order, beyond the hull, NaN */
        double pos[4];
        for (unsigned k = 0; k < 4; k++)
            pos[k] = (ms_rng_uniform(&r) - 0.5) * 12.0;
        if (n % 97 == 0)
            pos[n % 4] = NAN;
        ms_prob_axles_repair_positions(&x, pos);
        if (!layout_valid(&x, pos, why, sizeof why) && bad++ == 0)
            MS_CHECK_MSG(0, "repair: %s", why);
        double again[4];
        memcpy(again, pos, sizeof again);
        ms_prob_axles_repair_positions(&x, again);
        if (memcmp(again, pos, sizeof pos) && bad++ == 0)
            MS_CHECK_MSG(0, "repair of a valid layout changed it");
        /* the hooks: init, reset of any gene, gauss + the engine's snap + repair */
        double g[12];
        p.init(p.ctx, &r, g);
        if (!layout_valid(&x, g + 8, why, sizeof why) && bad++ == 0)
            MS_CHECK_MSG(0, "init: %s", why);
        for (unsigned k = 0; k < 4; k++) {
            seen_lo[k] = fmin(seen_lo[k], g[8 + k]);
            seen_hi[k] = fmax(seen_hi[k], g[8 + k]);
        }
        const uint32_t k = 8u + (uint32_t)ms_rng_below(&r, 4);
        double before[12];
        memcpy(before, g, sizeof before);
        p.reset_gene(p.ctx, &r, g, k);
        for (unsigned j = 0; j < 12; j++)
            if (j != k && g[j] != before[j] && bad++ == 0)
                MS_CHECK_MSG(0, "reset of gene %u changed gene %u", k, j);
        if (!layout_valid(&x, g + 8, why, sizeof why) && bad++ == 0)
            MS_CHECK_MSG(0, "reset: %s", why);
        p.gauss_gene(p.ctx, &r, g, k);
        for (uint32_t j = 0; j < 12; j++)
            g[j] = ms_ga_snap(&p, j, g[j]);
        p.repair(p.ctx, &r, g);
        if (!layout_valid(&x, g + 8, why, sizeof why) && bad++ == 0)
            MS_CHECK_MSG(0, "gauss + repair: %s", why);
        /* the angle genes keep the turn problem's rule (outer below inner) */
        for (unsigned a = 0; a < 4; a++)
            if (!(fabs(g[a + 4]) < fabs(g[a])) && bad++ == 0)
                MS_CHECK_MSG(0, "axle %u: |outer| %g not below |inner| %g", a + 1u, g[a + 4], g[a]);
    }
    MS_CHECK_EQ_INT(bad, 0);
    /* the first draws come near both ends of every axle's bounds (the sort makes the inner ends rare) */
    for (unsigned k = 0; k < 4; k++) {
        MS_CHECK_MSG(seen_lo[k] <= x.lo[8 + k] + 0.15 && seen_hi[k] >= x.hi[8 + k] - 0.15,
                     "axle %u: drawn %.3f .. %.3f of %.3f .. %.3f", k + 1u, seen_lo[k], seen_hi[k], x.lo[8 + k],
                     x.hi[8 + k]);
    }
    /* a hand-checked case: all four at the same place -> spaced behind axle 1 */
    double same[4] = {1.0, 1.0, 1.0, 1.0};
    ms_prob_axles_repair_positions(&x, same);
    MS_CHECK(same[0] == 1.51 && same[1] == 0.05 && same[2] == -1.41 && same[3] == -2.87);
    /* the range one axle may move with the others held */
    const double pos[4] = {2.6, 1.0, -1.0, -2.6};
    double lo, hi;
    ms_prob_axles_range(&x, pos, 1, &lo, &hi);
    MS_CHECK_NEAR(lo, -1.0 + 1.46, 1e-12);
    MS_CHECK_NEAR(hi, 2.6 - 1.46, 1e-12);
    ms_prob_axles_range(&x, pos, 0, &lo, &hi);
    MS_CHECK_NEAR(lo, 2.46, 1e-12);
    MS_CHECK_NEAR(hi, 2.87, 1e-12);
    /* an axle at the end of its range (the GA's grid values mm * 0.001): the end is its position,
     * exactly (the sensitivities' one-sided differences rely on it) */
    const double tight[4] = {2600 * 0.001, 1140 * 0.001, -1409 * 0.001, -2869 * 0.001};
    ms_prob_axles_range(&x, tight, 1, &lo, &hi);
    MS_CHECK(hi == tight[1]);
    ms_prob_axles_range(&x, tight, 2, &lo, &hi);
    MS_CHECK(lo == tight[2]);
    ms_prob_axles_range(&x, tight, 3, &lo, &hi);
    MS_CHECK(hi == tight[3] && lo == -2870 * 0.001);
}

static void test_axles_reference_layout_is_the_turn_problem(void)
{
    ms_turn_opts o;
    ms_turn_opts_default(&o);
    ms_prob_turn t;
    MS_CHECK(ms_prob_turn_init(&t, &ms_vehicle_ref8x8, &o, MS_TURN_FIT_BIASED, 0.5));
    ms_ga_problem pt;
    ms_prob_turn_problem(&t, &pt);
    const double angles[8] = {-27.0, -13.7, 13.7, 27.0, -23.0, -8.4, 8.4, 23.0};
    ms_ga_eval et, ea, ef;
    MS_CHECK(pt.eval(pt.ctx, angles, 0, &et) == 0 && et.violation == 0.0);
    double ref[4];
    for (unsigned k = 0; k < 4; k++)
        ref[k] = (double)ms_vehicle_ref8x8.axle[k].x_m;
    /* angles as genes */
    ms_prob_axles x;
    setup(&x, NULL);
    ms_ga_problem pa;
    ms_prob_axles_problem(&x, &pa);
    double g[12];
    ms_prob_axles_genes(&x, ref, angles, g);
    MS_CHECK(pa.eval(pa.ctx, g, 0, &ea) == 0);
    MS_CHECK_MSG(ea.fitness == et.fitness && ea.violation == 0.0, "J %.17g vs the turn problem's %.17g", ea.fitness,
                 et.fitness);
    /* angles held */
    int32_t mdeg[8];
    ms_prob_turn_mdeg(angles, mdeg);
    ms_prob_axles xf;
    setup(&xf, mdeg);
    ms_ga_problem pf;
    ms_prob_axles_problem(&xf, &pf);
    MS_CHECK(pf.eval(pf.ctx, ref, 0, &ef) == 0);
    MS_CHECK_MSG(ef.fitness == et.fitness, "J %.17g vs %.17g", ef.fitness, et.fitness);
    /* the reference layout's vehicle is the base vehicle, bit for bit */
    ms_vehicle_params vp;
    ms_prob_axles_vehicle(&x, ref, &vp);
    MS_CHECK(memcmp(&vp, &ms_vehicle_ref8x8, sizeof vp) == 0);
    /* another layout gives another turn (the layout is what the problem varies) */
    double moved[12];
    memcpy(moved, g, sizeof moved);
    moved[8] = 2.8;
    MS_CHECK(pa.eval(pa.ctx, moved, 0, &ea) == 0 && ea.violation == 0.0 && ea.fitness != et.fitness);
}

static void test_axles_what_follows_a_layout(void)
{
    ms_prob_axles x;
    setup(&x, NULL);
    const double pos[4] = {2.8, 1.2, -0.4, -2.1};
    ms_vehicle_params vp;
    ms_prob_axles_vehicle(&x, pos, &vp);
    for (unsigned k = 0; k < 4; k++)
        MS_CHECK(vp.axle[k].x_m == pos[k]);
    /* static loads: they carry the weight and balance about the CoG (the lever rule of a 4-axle
     * body on springs), and moving axle 1 forward unloads it */
    ms_vehicle v;
    ms_vehicle_init_opts ic = {.dt_s = 0.005, .speed_mps = 2.0};
    ms_vehicle_error ve;
    MS_CHECK(ms_vehicle_init(&v, &vp, &ic, &ve) == MS_VEH_OK);
    double sum = 0.0, mom = 0.0, fz1 = 0.0;
    for (unsigned w = 0; w < 8; w++) {
        const double fz = (double)ms_vehicle_static_fz(&v, w);
        sum += fz;
        mom += fz * pos[w / 2];
        if (w / 2 == 0)
            fz1 += fz;
    }
    const double weight = (double)vp.mass_kg * 9.80665;
    MS_CHECK_MSG(fabs(sum - weight) < 1e-6 * weight, "sum %.3f N vs weight %.3f N", sum, weight);
    MS_CHECK_MSG(fabs(mom) < 1e-6 * weight, "moment about the CoG %.6f N m", mom);
    ms_vehicle_params vp2;
    double pos2[4];
    memcpy(pos2, pos, sizeof pos2);
    pos2[0] = 2.87;
    ms_prob_axles_vehicle(&x, pos2, &vp2);
    ms_vehicle v2;
    MS_CHECK(ms_vehicle_init(&v2, &vp2, &ic, &ve) == MS_VEH_OK);
    const double fz1b = (double)(ms_vehicle_static_fz(&v2, 0) + ms_vehicle_static_fz(&v2, 1));
    MS_CHECK_MSG(fz1b < fz1, "axle 1 load %.1f N after moving it forward, %.1f N before", fz1b, fz1);
    /* yaw inertia: the parallel-axis terms of the unsprung masses and of the sprung mass kept
     * where the CoG stays at the origin */
    double mu = 0.0, s0 = 0.0, s1 = 0.0, d = 0.0;
    for (unsigned k = 0; k < 4; k++) {
        const double m = (double)ms_vehicle_ref8x8.axle[k].unsprung_mass_kg, x0 = (double)ms_vehicle_ref8x8.axle[k].x_m;
        mu += m;
        s0 += m * x0;
        s1 += m * pos[k];
        d += m * (pos[k] * pos[k] - x0 * x0);
    }
    const double msp = (double)ms_vehicle_ref8x8.mass_kg - mu;
    d += (s1 * s1 - s0 * s0) / msp;
    MS_CHECK_NEAR((double)vp.yaw_inertia_kgm2, (double)ms_vehicle_ref8x8.yaw_inertia_kgm2 + d, 1e-6);
    const double spread[4] = {2.87, 1.41, -1.41, -2.87};
    ms_prob_axles_vehicle(&x, spread, &vp2);
    MS_CHECK(vp2.yaw_inertia_kgm2 > ms_vehicle_ref8x8.yaw_inertia_kgm2);
    /* the steering configuration (turning centre, Ackermann geometry) is built on the layout */
    ms_steer_cfg cfg;
    ms_cfg_result cres;
    MS_CHECK(ms_steercfg_for_vehicle(&vp, ms_maxangles_original.thesis_mdeg, &cfg, &cres) == MS_CFG_OK);
    for (unsigned k = 0; k < 4; k++)
        MS_CHECK_EQ_INT(cfg.axle[k].x_mm, (int)lround(pos[k] * 1000.0));
    /* a layout the model refuses (the CoG ahead of axle 1) is infeasible, not an error */
    ms_ga_problem p;
    ms_prob_axles_problem(&x, &p);
    double g[12] = {-27.0, -13.7, 13.7, 27.0, -23.0, -8.4, 8.4, 23.0, -0.5, -1.0, -1.5, -2.0};
    ms_ga_eval e;
    MS_CHECK(p.eval(p.ctx, g, 0, &e) == 0 && e.violation > 0.0);
}

/* The lane-change constraint: the reference layout passes with a function that passes on it
 * (steersim dlc's README function, the lane-change study's angles); a layout that fails with it
 * is infeasible by its course cost in metres. */
static void test_axles_dlc_constraint(void)
{
    ms_prob_axles x;
    setup(&x, ms_dlc_default_angles_mdeg);
    const double a[MS_LANE_N_PARAMS] = {3.033092, 2.686204, 3.219372, 3.141237, 3.105708, 4.736632, 3.321432, 5.189547};
    ms_lane_params lp;
    ms_lane_params_from_array(&lp, a);
    ms_dlc_opts o;
    ms_dlc_opts_default(&o);
    o.stop_after_course = true;
    ms_prob_axles_set_dlc_check(&x, &lp, &o);
    ms_ga_problem p;
    ms_prob_axles_problem(&x, &p);
    double ref[4];
    for (unsigned k = 0; k < 4; k++)
        ref[k] = (double)ms_vehicle_ref8x8.axle[k].x_m;
    ms_dlc_result r;
    MS_CHECK(ms_dlc_run_local(&ms_vehicle_ref8x8, &o, &lp, ms_dlc_default_angles_mdeg, NULL, &r) == MS_DLC_OK &&
             r.cost_mm == 0.0);
    ms_ga_eval e;
    MS_CHECK(p.eval(p.ctx, ref, 0, &e) == 0);
    MS_CHECK_MSG(e.violation == 0.0, "reference layout: violation %g", e.violation);
    /* moved layouts: each one's violation is its own lane change's cost (m); one of them fails */
    const double moved[3][4] = {{2.2, 0.6, -0.9, -2.6}, {2.87, 1.2, -1.2, -2.87}, {1.9, 0.43, -1.1, -2.6}};
    int failed = 0;
    for (int i = 0; i < 3; i++) {
        ms_vehicle_params vp;
        ms_prob_axles_vehicle(&x, moved[i], &vp);
        const int ok = ms_dlc_run_local(&vp, &o, &lp, ms_dlc_default_angles_mdeg, NULL, &r) == MS_DLC_OK;
        MS_CHECK(p.eval(p.ctx, moved[i], 0, &e) == 0);
        const double want = !ok ? 10.0 : r.cost_mm > 0.0 ? r.cost_mm / 1000.0 : 0.0;
        MS_CHECK_MSG(e.violation == want, "layout %d: violation %.17g, lane change %s cost %.3f mm", i, e.violation,
                     ok ? "ok" : "error", r.cost_mm);
        failed += e.violation > 0.0;
    }
    MS_CHECK_MSG(failed >= 1, "no moved layout fails the lane change with the reference's function");
}

int main(void)
{
    MS_RUN(test_axles_bounds_from_hull_and_tire);
    MS_RUN(test_axles_repair_and_hooks_keep_rules);
    MS_RUN(test_axles_reference_layout_is_the_turn_problem);
    MS_RUN(test_axles_what_follows_a_layout);
    MS_RUN(test_axles_dlc_constraint);
    return ms_test_finish();
}
