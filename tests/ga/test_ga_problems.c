/* test_ga_problems.c - the turning, lane-change and calibration problems' rules
 * (no simulation: hooks, limits, fitness formula) and the configuration file. */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ms_cfgfile.h"
#include "ms_lane_estimate.h"
#include "ms_prob_calib.h"
#include "ms_prob_dlc.h"
#include "ms_prob_turn.h"
#include "ms_test.h"
#include "ms_vehfile.h"

static int on_grid(double x, double step) { return fabs(x / step - round(x / step)) < 1e-6; }

static int turn_valid(const ms_prob_turn *t, const double *g, char *why, size_t len)
{
    for (int k = 0; k < 8; k++) {
        if (g[k] < t->lo[k] - 1e-12 || g[k] > t->hi[k] + 1e-12 || !on_grid(g[k], 0.1)) {
            snprintf(why, len, "%s = %.17g outside Table 4.2 [%g, %g] or off the grid", ms_turn_gene_name((unsigned)k),
                     g[k], t->lo[k], t->hi[k]);
            return 0;
        }
    }
    for (int a = 0; a < 4; a++)
        if (!(fabs(g[a + 4]) < fabs(g[a]))) {
            snprintf(why, len, "axle %d: |outer| %g not below |inner| %g", a + 1, g[a + 4], g[a]);
            return 0;
        }
    return 1;
}

static void test_turn_limits_table_4_2(void)
{
    ms_prob_turn t;
    ms_turn_opts o;
    ms_turn_opts_default(&o);
    MS_CHECK(ms_prob_turn_init(&t, &ms_vehicle_ref8x8, &o, MS_TURN_FIT_BIASED, 0.5));
    static const double lo[8] = {-30, -15, 5, 20, -28, -13, 3, 18}, hi[8] = {-20, -5, 15, 30, -18, -3, 13, 28};
    for (int k = 0; k < 8; k++) {
        MS_CHECK_NEAR(t.lo[k], lo[k], 0);
        MS_CHECK_NEAR(t.hi[k], hi[k], 0);
        MS_CHECK_NEAR(t.grid[k], 0.1, 0);
    }
    MS_CHECK(!ms_prob_turn_init(&t, &ms_vehicle_ref8x8, &o, MS_TURN_FIT_BIASED, 1.5));
    ms_vehicle_params three = ms_vehicle_ref8x8;
    three.n_axles = 3;
    MS_CHECK(!ms_prob_turn_init(&t, &three, &o, MS_TURN_FIT_BIASED, 0.5));
}

static void test_turn_hooks_keep_rules(void)
{
    ms_prob_turn t;
    ms_turn_opts o;
    ms_turn_opts_default(&o);
    ms_prob_turn_init(&t, &ms_vehicle_ref8x8, &o, MS_TURN_FIT_BIASED, 0.5);
    ms_ga_problem p;
    ms_prob_turn_problem(&t, &p);
    MS_CHECK(p.n_genes == 8 && p.n_cut_points == 3 && p.cut_points[0] == 2 && p.cut_points[1] == 4 &&
             p.cut_points[2] == 6 && p.station_stride == 4);
    ms_rng r;
    ms_rng_seed(&r, 5);
    char why[200];
    int bad = 0;
    double min_outer_gap = 1e9;
    double seen_lo[8], seen_hi[8];
    for (int k = 0; k < 8; k++) {
        seen_lo[k] = 1e9;
        seen_hi[k] = -1e9;
    }
    for (int n = 0; n < 20000; n++) {
        double g[8];
        p.init(p.ctx, &r, g);
        if (!turn_valid(&t, g, why, sizeof why) && bad++ == 0)
            MS_CHECK_MSG(0, "init: %s", why);
        for (int k = 0; k < 8; k++) {
            seen_lo[k] = fmin(seen_lo[k], g[k]);
            seen_hi[k] = fmax(seen_hi[k], g[k]);
        }
        /* reset of each gene keeps the rule without touching the partner */
        const uint32_t k = (uint32_t)ms_rng_below(&r, 8);
        const double partner = g[k < 4 ? k + 4 : k - 4];
        p.reset_gene(p.ctx, &r, g, k);
        MS_CHECK(g[k < 4 ? k + 4 : k - 4] == partner);
        if (!turn_valid(&t, g, why, sizeof why) && bad++ == 0)
            MS_CHECK_MSG(0, "reset of %s: %s", ms_turn_gene_name(k), why);
        /* gauss then clamp/snap (the engine's job) then repair */
        p.gauss_gene(p.ctx, &r, g, k);
        MS_CHECK(fabs(g[k]) <= 27.0);
        for (uint32_t j = 0; j < 8; j++)
            g[j] = ms_ga_snap(&p, j, g[j]);
        p.repair(p.ctx, &r, g);
        if (!turn_valid(&t, g, why, sizeof why) && bad++ == 0)
            MS_CHECK_MSG(0, "gauss+repair of %s: %s", ms_turn_gene_name(k), why);
        for (int a = 0; a < 4; a++)
            min_outer_gap = fmin(min_outer_gap, fabs(g[a]) - fabs(g[a + 4]));
        /* an individual broken on purpose is repaired */
        g[0] = -20.0;
        g[4] = -28.0;
        p.repair(p.ctx, &r, g);
        if (!turn_valid(&t, g, why, sizeof why) && bad++ == 0)
            MS_CHECK_MSG(0, "repair: %s", why);
    }
    MS_CHECK_EQ_INT(bad, 0);
    MS_CHECK(min_outer_gap >= 0.1 - 1e-9);
    /* the initial draw covers the limits (inner genes reach both ends) */
    for (int k = 0; k < 4; k++) {
        MS_CHECK_NEAR(seen_lo[k], t.lo[k], 1e-9);
        MS_CHECK_NEAR(seen_hi[k], t.hi[k], 1e-9);
    }
}

static void test_turn_fitness_formula(void)
{
    /* eq. 4.8-4.10: J = 0 at 7000 mm and 3 deg; each term normalised */
    MS_CHECK_NEAR(ms_prob_turn_biased(0.5, 7000.0, 3.0), 0.0, 1e-15);
    MS_CHECK_NEAR(ms_prob_turn_biased(1.0, 6000.0, 9.0), 1.0, 1e-12);
    MS_CHECK_NEAR(ms_prob_turn_biased(0.0, 6000.0, 1.0), 1.0, 1e-12);
    MS_CHECK_NEAR(ms_prob_turn_biased(0.5, 7432.84, 4.6), 0.5 * -0.43284 + 0.5 * -0.8, 1e-12);
    MS_CHECK_NEAR(ms_prob_turn_biased(0.7, 7432.84, 4.6), 0.7 * -0.43284 + 0.3 * -0.8, 1e-12);
    int32_t mdeg[8];
    const double g[8] = {-27.0, -13.7, 13.7, 27.0, -23.0, -8.4, 8.4, 23.0};
    ms_prob_turn_mdeg(g, mdeg);
    MS_CHECK(mdeg[0] == -27000 && mdeg[1] == -13700 && mdeg[5] == -8400 && mdeg[7] == 23000);
}

static void test_dlc_gene_rules(void)
{
    ms_prob_dlc d;
    ms_dlc_opts o;
    ms_dlc_opts_default(&o);
    MS_CHECK(ms_prob_dlc_init(&d, &ms_vehicle_ref8x8, &o, NULL, MS_LANE_B1_FIXED_S));
    ms_prob_dlc d_bad;
    MS_CHECK(!ms_prob_dlc_init(&d_bad, &ms_vehicle_ref8x8, &o, NULL, 0.1));
    ms_ga_problem p;
    ms_prob_dlc_problem(&d, &p);
    MS_CHECK_EQ_INT(p.n_genes, 7);
    ms_rng r;
    ms_rng_seed(&r, 9);
    int bad = 0;
    for (int n = 0; n < 5000; n++) {
        double g[7];
        p.init(p.ctx, &r, g);
        ms_lane_params lp;
        ms_prob_dlc_params(&d, g, &lp);
        ms_lane_check why;
        if (!ms_lane_params_in_gene_range(&lp, &why) && bad++ == 0)
            MS_CHECK_MSG(0, "init gave %s outside the construction rule (%s)", ms_lane_param_name(why.param), why.rule);
        for (int k = 0; k < 7; k++)
            if (!on_grid(g[k], 0.01) && bad++ == 0)
                MS_CHECK_MSG(0, "gene %s = %.17g off the 0.01 grid", ms_dlc_gene_name((unsigned)k), g[k]);
        MS_CHECK_NEAR(lp.b1, 3.25, 0);
        /* reset redraws the gene by its rule from its current predecessor (genes that
         * depend on it keep their values, as in the thesis) */
        const uint32_t k = (uint32_t)ms_rng_below(&r, 7);
        p.reset_gene(p.ctx, &r, g, k);
        static const double rel_lo[7] = {3.0, 0.0, 0.15, 3.0, 1.25, 0.0, 0.4};
        static const double rel_hi[7] = {4.2, 1.0, 0.95, 4.2, 1.75, 1.0, 1.0};
        const double base[7] = {0.0, g[0], 3.25, 0.0, g[2], g[3], g[4]};
        const double rel = g[k] - base[k];
        if (!(rel >= rel_lo[k] - 0.005 && rel <= rel_hi[k] + 0.005) && bad++ == 0)
            MS_CHECK_MSG(0, "reset of %s gave %g from its predecessor (rule [%g, %g])", ms_dlc_gene_name(k), rel,
                         rel_lo[k], rel_hi[k]);
    }
    MS_CHECK_EQ_INT(bad, 0);
}

/* The options beyond the thesis: a free b1 (gene 0) and the "wide" construction ranges. */
static void test_dlc_free_b1_wide_rules(void)
{
    ms_dlc_opts o;
    ms_dlc_opts_default(&o);
    /* the thesis's setup through init_ex is the plain init */
    ms_prob_dlc t1, t2;
    MS_CHECK(ms_prob_dlc_init(&t1, &ms_vehicle_ref8x8, &o, NULL, MS_LANE_B1_FIXED_S));
    MS_CHECK(ms_prob_dlc_init_ex(&t2, &ms_vehicle_ref8x8, &o, NULL, MS_LANE_B1_FIXED_S, false, 0.0, 0.0, NULL));
    MS_CHECK_EQ_INT(t2.n_genes, 7);
    for (int k = 0; k < 7; k++) {
        MS_CHECK_NEAR(t1.lo[k], t2.lo[k], 0);
        MS_CHECK_NEAR(t1.hi[k], t2.hi[k], 0);
    }
    /* refused: reversed b1 range, b1 below 0.5 s, reversed or negative construction ranges */
    const ms_dlc_ranges w = ms_dlc_ranges_wide();
    ms_prob_dlc bad_d;
    MS_CHECK(!ms_prob_dlc_init_ex(&bad_d, &ms_vehicle_ref8x8, &o, NULL, 3.25, true, 3.0, 2.0, &w));
    MS_CHECK(!ms_prob_dlc_init_ex(&bad_d, &ms_vehicle_ref8x8, &o, NULL, 3.25, true, 0.2, 2.0, &w));
    ms_dlc_ranges rr = w;
    rr.a_min = 5.0;
    rr.a_max = 4.0;
    MS_CHECK(!ms_prob_dlc_init_ex(&bad_d, &ms_vehicle_ref8x8, &o, NULL, 3.25, false, 0.0, 0.0, &rr));
    rr = w;
    rr.b2_gap_min = -0.1;
    MS_CHECK(!ms_prob_dlc_init_ex(&bad_d, &ms_vehicle_ref8x8, &o, NULL, 3.25, false, 0.0, 0.0, &rr));
    rr = w;
    rr.a_min = 0.5; /* c = a - 1 would be a negative amplitude */
    MS_CHECK(!ms_prob_dlc_init_ex(&bad_d, &ms_vehicle_ref8x8, &o, NULL, 3.25, false, 0.0, 0.0, &rr));

    ms_prob_dlc d;
    MS_CHECK(ms_prob_dlc_init_ex(&d, &ms_vehicle_ref8x8, &o, NULL, 3.25, true, 1.5, 3.5, &w));
    ms_ga_problem p;
    ms_prob_dlc_problem(&d, &p);
    MS_CHECK_EQ_INT(p.n_genes, 8);
    MS_CHECK(!strcmp(ms_dlc_gene_name_free_b1(0), "b1") && !strcmp(ms_dlc_gene_name_free_b1(7), "d2"));
    ms_rng r;
    ms_rng_seed(&r, 11);
    int bad = 0;
    double b1_min = 10.0, b1_max = 0.0, a_max = 0.0;
    /* relative rules of the wide set, in gene order b1, a1, c1, d1, a2, b2, c2, d2 */
    static const double rel_lo[8] = {1.5, 1.5, -1.0, 0.15, 1.5, 0.5, -1.0, 0.2};
    static const double rel_hi[8] = {3.5, 8.0, 2.0, 1.5, 8.0, 2.5, 2.0, 1.5};
    for (int n = 0; n < 5000; n++) {
        double g[8];
        p.init(p.ctx, &r, g);
        ms_lane_params lp;
        ms_prob_dlc_params(&d, g, &lp);
        MS_CHECK_NEAR(lp.b1, g[0], 0); /* b1 comes from the gene, not d->b1 */
        MS_CHECK_NEAR(lp.d2, g[7], 0);
        b1_min = lp.b1 < b1_min ? lp.b1 : b1_min;
        b1_max = lp.b1 > b1_max ? lp.b1 : b1_max;
        a_max = lp.a1 > a_max ? lp.a1 : a_max;
        ms_lane_check why;
        if (!ms_lane_params_validate(&lp, false, &why) && bad++ == 0)
            MS_CHECK_MSG(0, "init gave %s the maneuver refuses (%s)", ms_lane_param_name(why.param), why.rule);
        for (int k = 0; k < 8; k++) {
            if (!on_grid(g[k], 0.01) && bad++ == 0)
                MS_CHECK_MSG(0, "gene %s = %.17g off the 0.01 grid", ms_dlc_gene_name_free_b1((unsigned)k), g[k]);
            if (!(g[k] >= d.lo[k] && g[k] <= d.hi[k]) && bad++ == 0)
                MS_CHECK_MSG(0, "gene %s = %g outside its bounds", ms_dlc_gene_name_free_b1((unsigned)k), g[k]);
        }
        const uint32_t k = (uint32_t)ms_rng_below(&r, 8);
        p.reset_gene(p.ctx, &r, g, k);
        const double base[8] = {0.0, 0.0, g[1], g[0], 0.0, g[3], g[4], g[5]};
        const double rel = g[k] - base[k];
        if (!(rel >= rel_lo[k] - 0.005 && rel <= rel_hi[k] + 0.005) && bad++ == 0)
            MS_CHECK_MSG(0, "reset of %s gave %g from its predecessor (rule [%g, %g])",
                         ms_dlc_gene_name_free_b1(k), rel, rel_lo[k], rel_hi[k]);
    }
    MS_CHECK_EQ_INT(bad, 0);
    /* the draws cover the ranges (not stuck at the thesis's 3.25 s / 4.2 deg) */
    MS_CHECK(b1_min < 1.6 && b1_max > 3.4 && a_max > 7.5);
}

/* The default free-b1 range lies around the course entry: from 0.5 s before the CoG reaches the
 * course to 1.5 s after, on the 0.01 grid; the thesis's 3.25 s is inside at 80 km/h. */
static void test_dlc_b1_range_from_course(void)
{
    ms_dlc_opts o;
    ms_dlc_opts_default(&o);
    double lo, hi;
    ms_prob_dlc_b1_range(&o, &lo, &hi);
    MS_CHECK_NEAR(lo, 1.39, 1e-12);   /* 42 m / 22.22 m/s = 1.890 s */
    MS_CHECK_NEAR(hi, 3.39, 1e-12);
    MS_CHECK(lo <= MS_LANE_B1_FIXED_S && MS_LANE_B1_FIXED_S <= hi);
    o.speed_mps = 60.0 / 3.6;         /* 2.520 s */
    ms_prob_dlc_b1_range(&o, &lo, &hi);
    MS_CHECK_NEAR(lo, 2.02, 1e-12);
    MS_CHECK_NEAR(hi, 4.02, 1e-12);
    o.course_start_m = 0.0;           /* at the course from the start: clamped to 0.5 s */
    ms_prob_dlc_b1_range(&o, &lo, &hi);
    MS_CHECK_NEAR(lo, 0.5, 0);
    MS_CHECK_NEAR(hi, 1.5, 1e-12);
}

/* The refinement with a margin: from the built-in example (a clean pass) it goes on until every
 * corner is 2 mm further inside than the example's clearance, and reports the course cost of what
 * it returns. */
static void test_dlc_polish_margin(void)
{
    ms_dlc_opts o;
    ms_dlc_opts_default(&o);
    o.stop_after_course = true;
    double lo, hi;
    ms_prob_dlc_b1_range(&o, &lo, &hi);
    ms_prob_dlc d;
    MS_CHECK(ms_prob_dlc_init_ex(&d, &ms_vehicle_ref8x8, &o, NULL, 3.25, true, lo, hi, NULL));
    const ms_lane_params ex = ms_lane_params_example;
    const double start[8] = { ex.b1, ex.a1, ex.c1, ex.d1, ex.a2, ex.b2, ex.c2, ex.d2 };
    ms_dlc_result r;
    MS_CHECK_EQ_INT(ms_prob_dlc_simulate(&d, start, NULL, &r), MS_DLC_OK);
    MS_CHECK(r.passed && r.cost.min_clearance_mm > 0.0);
    const double margin = r.cost.min_clearance_mm + 2.0;
    double out[8], cost = -1.0;
    /* without a margin the start already passes: one evaluation, the start itself */
    MS_CHECK_EQ_INT(ms_prob_dlc_polish(&d, start, 500, out, &cost), 2);
    MS_CHECK_NEAR(cost, 0.0, 0);
    d.margin_mm = margin;
    const unsigned e = ms_prob_dlc_polish(&d, start, 500, out, &cost);
    MS_CHECK_EQ_INT(ms_prob_dlc_simulate(&d, out, NULL, &r), MS_DLC_OK);
    printf("# margin %.1f mm: %u evaluations, cost %.1f, clearance %.2f mm\n", margin, e, cost, r.cost.min_clearance_mm);
    MS_CHECK(e > 2 && e <= 500);
    MS_CHECK_NEAR(cost, r.cost_mm, 0);
    MS_CHECK_MSG(r.passed && r.cost.min_clearance_mm >= margin, "clearance %.2f mm", r.cost.min_clearance_mm);
}

/* A point on the edge of the pass region: from the example (a clean pass) along gene k (sign dir)
 * to the first failing step, then bisected until the two sides are 1e-9 apart; the passing side into
 * x.  false if no failing step within 3 deg / s. */
static bool edge_point(const ms_prob_dlc *d, const double *start, unsigned k, double dir, double *x)
{
    double t_lo = 0.0, t_hi = 0.05;
    ms_dlc_result r;
    memcpy(x, start, d->n_genes * sizeof x[0]);
    for (;; t_hi *= 2.0) {
        if (t_hi > 3.0)
            return false;
        x[k] = start[k] + dir * t_hi;
        if (ms_prob_dlc_simulate(d, x, NULL, &r) != MS_DLC_OK || r.cost_mm > 0.0)
            break;
        t_lo = t_hi;
    }
    while (t_hi - t_lo > 1e-9) {
        const double t = 0.5 * (t_lo + t_hi);
        x[k] = start[k] + dir * t;
        const bool pass = ms_prob_dlc_simulate(d, x, NULL, &r) == MS_DLC_OK && r.cost_mm == 0.0;
        *(pass ? &t_lo : &t_hi) = t;
    }
    x[k] = start[k] + dir * t_lo;
    return true;
}

/* "Passed" is the replay's of the final individual as it is printed and saved: a point whose course
 * cost is 0 but whose genes printed with 6 decimals (polished_params.txt) do not pass is no pass, and
 * the refinement started there goes on until what it prints passes when read back. */
static void test_dlc_pass_is_the_saved_replay(void)
{
    ms_dlc_opts o;
    ms_dlc_opts_default(&o);
    o.stop_after_course = true;
    double lo, hi;
    ms_prob_dlc_b1_range(&o, &lo, &hi);
    ms_prob_dlc d;
    MS_CHECK(ms_prob_dlc_init_ex(&d, &ms_vehicle_ref8x8, &o, NULL, 3.25, true, lo, hi, NULL));
    const ms_lane_params ex = ms_lane_params_example;
    const double start[8] = { ex.b1, ex.a1, ex.c1, ex.d1, ex.a2, ex.b2, ex.c2, ex.d2 };
    /* an edge point whose 6-decimal form falls on the failing side (about one direction in two) */
    double x[8];
    ms_dlc_replay rep;
    unsigned k = 1, found = 0;
    for (; k < 16 && !found; k++)
        found = edge_point(&d, start, k % 8, k < 8 ? 1.0 : -1.0, x) &&
                !ms_prob_dlc_replay(&d, x, MS_DLC_POLISH_DECIMALS, NULL, &rep);
    MS_CHECK_MSG(found, "no edge point whose 6-decimal replay fails");
    if (!found)
        return;
    ms_dlc_result r;
    MS_CHECK_EQ_INT(ms_prob_dlc_simulate(&d, x, NULL, &r), MS_DLC_OK);
    MS_CHECK_NEAR(r.cost_mm, 0.0, 0);   /* unrounded: a clean pass on the search's run */
    printf("# edge point along gene %u: course cost %.3g mm unrounded, %.3g mm as printed (%s)\n", (k - 1) % 8,
           r.cost_mm, rep.res.cost_mm, ms_dlc_status_name(rep.status));
    MS_CHECK(!rep.passed && !(rep.status == MS_DLC_OK && rep.res.passed));
    /* the refinement from it does not stop there: it ends at a point whose printed form passes */
    double out[8], cost = -1.0;
    const unsigned e = ms_prob_dlc_polish(&d, x, 300, out, &cost);
    printf("# refinement from it: %u lane changes, cost %.3f mm\n", e, cost);
    MS_CHECK(e > 2 && e <= 300);
    MS_CHECK_NEAR(cost, 0.0, 0);
    char buf[8][32];
    double back[8];
    for (unsigned i = 0; i < 8; i++) {
        snprintf(buf[i], sizeof buf[i], "%.6f", out[i]);
        back[i] = strtod(buf[i], NULL);
        MS_CHECK(back[i] == out[i]);
    }
    ms_lane_params lp;
    ms_prob_dlc_params(&d, back, &lp);
    ms_dlc_opts whole = o;
    whole.stop_after_course = false;   /* as steersim dlc --params replays it */
    MS_CHECK_EQ_INT(ms_dlc_run_local(&ms_vehicle_ref8x8, &whole, &lp, NULL, NULL, &r), MS_DLC_OK);
    MS_CHECK(r.passed && r.cost_mm == 0.0);
}

/* The lane-change problem on any axle count the core allows: the shipped 3-axle and 6-axle examples with
 * their documented angles (docs/maneuvers.md) at 50 km/h.  Init takes 2n angles (no default for them),
 * they reach the run, and the seeded first individual (the model estimate on the grid) replays as
 * `steersim dlc --vehicle V --angles A --params P --speed 50` runs it, a clean pass as on the 8x8. */
static void test_dlc_any_axle_count(void)
{
    static const struct {
        const char *path;
        unsigned n;
        int32_t mdeg[2 * MS_MAX_AXLES];
    } veh[] = {
        {"data/example6x6.veh", 3, {-27000, -8000, 20000, -23000, -6000, 16000}},
        {"data/example12x12.veh", 6,
         {-27000, -18000, -9000, 9000, 18000, 27000, -23000, -15000, -7500, 7500, 15000, 23000}},
    };
    for (size_t v = 0; v < sizeof veh / sizeof veh[0]; v++) {
        ms_vehicle_params vp = ms_vehicle_ref8x8;
        char err[512];
        const int lrc = ms_vehfile_load(veh[v].path, &vp, err, sizeof err);
        MS_CHECK_MSG(lrc == 0, "%s: %s", veh[v].path, err);
        if (lrc)
            continue;
        MS_CHECK_EQ_INT(vp.n_axles, veh[v].n);
        ms_dlc_opts o;
        ms_dlc_opts_default(&o);
        o.stop_after_course = true;
        o.speed_mps = 50.0 / 3.6;
        double lo, hi;
        ms_prob_dlc_b1_range(&o, &lo, &hi);
        ms_prob_dlc d;
        /* the default angles are the 4-axle study's: none is guessed for another vehicle */
        MS_CHECK(!ms_prob_dlc_init_ex(&d, &vp, &o, NULL, 3.25, true, lo, hi, NULL));
        MS_CHECK(ms_prob_dlc_init_ex(&d, &vp, &o, veh[v].mdeg, 3.25, true, lo, hi, NULL));
        for (unsigned k = 0; k < 2 * MS_MAX_AXLES; k++)
            MS_CHECK_EQ_INT(d.angles_mdeg[k], k < 2 * veh[v].n ? veh[v].mdeg[k] : 0);
        ms_lane_estimate est;
        const char *why = NULL;
        const int erc = ms_lane_estimate_run(&vp, veh[v].mdeg, &o, true, &est, &why);
        MS_CHECK_MSG(erc == 0, "%s: no estimate: %s", veh[v].path, why ? why : "?");
        if (erc)
            continue;
        MS_CHECK(ms_prob_dlc_seed(&d, &est.lp));
        ms_ga_problem p;
        ms_prob_dlc_problem(&d, &p);
        ms_rng r;
        ms_rng_seed(&r, 1);
        double g[MS_DLC_GENES_MAX];
        p.init(p.ctx, &r, g);   /* the first individual: the estimate on the 0.01 grid */
        ms_dlc_replay rep;
        (void)ms_prob_dlc_replay(&d, g, MS_DLC_GRID_DECIMALS, NULL, &rep);
        ms_lane_params lp;
        ms_prob_dlc_params(&d, rep.genes, &lp);
        ms_dlc_opts whole = o;
        whole.stop_after_course = false;   /* as steersim dlc --params replays it */
        ms_dlc_result direct;
        MS_CHECK_EQ_INT(ms_dlc_run_local(&vp, &whole, &lp, veh[v].mdeg, NULL, &direct), MS_DLC_OK);
        MS_CHECK_EQ_INT(rep.status, MS_DLC_OK);
        MS_CHECK(rep.res.cost_mm == direct.cost_mm);
        MS_CHECK(rep.res.max_front_steer_deg[0] == direct.max_front_steer_deg[0]);
        MS_CHECK_MSG(rep.passed && direct.passed && direct.cost_mm == 0.0,
                     "%s: the estimate's first individual: cost %.3f mm", veh[v].path, direct.cost_mm);
        printf("# %s: first individual cost %.3f mm, max L1 %.3f deg\n", veh[v].path, direct.cost_mm,
               direct.max_front_steer_deg[0]);
        /* other angles (axle 2's at half: the core steers it by the ratio of the maxima) give another
         * run: the problem's angles are the ones used */
        int32_t other[2 * MS_MAX_AXLES];
        memcpy(other, veh[v].mdeg, sizeof other);
        other[1] /= 2;
        other[veh[v].n + 1] /= 2;
        ms_prob_dlc d2;
        MS_CHECK(ms_prob_dlc_init_ex(&d2, &vp, &o, other, 3.25, true, lo, hi, NULL));
        ms_dlc_replay rep2;
        (void)ms_prob_dlc_replay(&d2, g, MS_DLC_GRID_DECIMALS, NULL, &rep2);
        MS_CHECK_EQ_INT(rep2.status, MS_DLC_OK);
        MS_CHECK_MSG(rep2.res.max_lat_acc_g != rep.res.max_lat_acc_g,
                     "%s: axle 2 at half gives the same max lat. acc. %.6f g", veh[v].path, rep2.res.max_lat_acc_g);
        printf("# %s: max lat. acc. %.4f g, with axle 2's maxima at half %.4f g\n", veh[v].path,
               rep.res.max_lat_acc_g, rep2.res.max_lat_acc_g);
        /* the axle counts the core cannot take */
        ms_vehicle_params bad = vp;
        bad.n_axles = 1;
        MS_CHECK(!ms_prob_dlc_init_ex(&d2, &bad, &o, veh[v].mdeg, 3.25, true, lo, hi, NULL));
        bad.n_axles = MS_MAX_AXLES + 1;
        MS_CHECK(!ms_prob_dlc_init_ex(&d2, &bad, &o, veh[v].mdeg, 3.25, true, lo, hi, NULL));
    }
}

/* METHOD.md 1.1 and 1.2: the two configurations and their eight published figures. */
static void test_calib_targets_and_apply(void)
{
    static const double published[MS_CALIB_FIGURES] = { 7432.84, 4.6, 0.202, 3.658, 7621.46, 1.38, 0.194, 3.491 };
    static const int32_t orig[8] = { -27000, -13700, 13700, 27000, -23000, -8390, 8390, 23000 };
    static const int32_t run1[8] = { -27600, -9400, 11900, 28800, -20900, -7000, 7900, 22200 };
    for (int i = 0; i < MS_CALIB_FIGURES; i++)
        MS_CHECK_NEAR(ms_calib_target[i], published[i], 0);
    MS_CHECK(!memcmp(ms_calib_config_mdeg[0], orig, sizeof orig));
    MS_CHECK(!memcmp(ms_calib_config_mdeg[1], run1, sizeof run1));
    MS_CHECK(!memcmp(ms_calib_config_mdeg[0], ms_maxangles_original.thesis_mdeg, sizeof orig));
    ms_prob_calib c;
    ms_turn_opts o;
    ms_turn_opts_default(&o);
    MS_CHECK(ms_prob_calib_init(&c, &ms_vehicle_ref8x8, &o));
    double g[MS_CALIB_GENES];
    ms_prob_calib_current(&c, g);
    ms_vehicle_params vp;
    ms_prob_calib_apply(&c, g, &vp);
    MS_CHECK(!memcmp(&vp, &ms_vehicle_ref8x8, sizeof vp)); /* current values reproduce the base */
    for (int k = 0; k < MS_CALIB_GENES; k++)
        MS_CHECK_MSG(g[k] >= c.lo[k] && g[k] <= c.hi[k], "built-in %s = %g outside its fit bounds",
                     ms_calib_gene_name((unsigned)k), g[k]);
    /* front genes go to axles 1-2, rear ones to axles 3-4 */
    for (int k = 0; k < MS_CALIB_GENES; k++)
        g[k] = 0.5 * (c.lo[k] + c.hi[k]);
    g[7] = 0.3;
    g[8] = 1.2;
    ms_prob_calib_apply(&c, g, &vp);
    MS_CHECK(vp.axle[1].compliance_steer_deg_per_knm == (ms_real)0.3 &&
             vp.axle[2].compliance_steer_deg_per_knm == (ms_real)1.2);
    MS_CHECK(vp.axle[3].caster_deg == (ms_real)g[4] && vp.axle[0].scrub_radius_m == (ms_real)g[5]);
}

/* The built-in vehicle is the calibrated one: its eight figures are the ones
 * docs/model.md, docs/optimiser.md and README.md give (to their last digit),
 * and it is a local optimum of the calibration within its bounds (no gene
 * moved by 1 % of its range improves the fitness by more than 0.5 %). */
static void test_builtin_vehicle_is_the_calibration(void)
{
    static const double documented[MS_CALIB_FIGURES] = { 7441.130, 4.1578, 0.202561, 3.6565, 7630.588, 2.1773, 0.194809, 3.5166 };
    static const double tol[MS_CALIB_FIGURES] = { 0.05, 0.0005, 0.00005, 0.0005, 0.05, 0.0005, 0.00005, 0.0005 };
    ms_prob_calib c;
    ms_turn_opts o;
    ms_turn_opts_default(&o);
    ms_prob_calib_init(&c, &ms_vehicle_ref8x8, &o);
    double g[MS_CALIB_GENES];
    ms_prob_calib_current(&c, g);
    ms_calib_eval ev;
    MS_CHECK(ms_prob_calib_eval(&c, g, &o, &ev) == MS_TURN_OK);
    for (int i = 0; i < MS_CALIB_FIGURES; i++)
        MS_CHECK_MSG(fabs(ev.figures[i] - documented[i]) <= tol[i], "%s = %.5f, documented %.5f +- %g",
                     ms_calib_figure_name((unsigned)i), ev.figures[i], documented[i], tol[i]);
    MS_CHECK_EQ_INT(ev.max_slip_wheel[0], 6);   /* L4 */
    MS_CHECK_EQ_INT(ev.max_slip_wheel[1], 4);   /* L3 */
    c.opts.early_stop = true;
    double f0, fig[MS_CALIB_FIGURES];
    MS_CHECK(ms_prob_calib_figures(&c, g, fig, &f0) == MS_TURN_OK);
    for (int k = 0; k < MS_CALIB_GENES; k++)
        for (int sgn = -1; sgn <= 1; sgn += 2) {
            double h[MS_CALIB_GENES], f;
            memcpy(h, g, sizeof h);
            h[k] += sgn * 0.01 * (c.hi[k] - c.lo[k]);
            if (h[k] < c.lo[k] || h[k] > c.hi[k])
                continue;
            MS_CHECK(ms_prob_calib_figures(&c, h, fig, &f) == MS_TURN_OK);
            MS_CHECK_MSG(f <= f0 + 0.005 * fabs(f0), "%s %+g %%: fitness %.2f, built-in %.2f",
                         ms_calib_gene_name((unsigned)k), sgn * 1.0, f, f0);
        }
}

static void test_cfgfile_roundtrip_and_errors(void)
{
    char path[] = "/tmp/ms_cfgXXXXXX";
    const int fd = mkstemp(path);
    if (fd < 0) {
        ms_test_skip("mkstemp failed");
        return;
    }
    close(fd);
    const ms_maxangles a = {4, {-27300, -13700, 13700, 27000, -23001, -8390, 8390, 23000}};
    MS_CHECK(ms_cfgfile_write(path, &a, "x_fitness = 0.5\n# a comment") == 0);
    ms_maxangles b;
    char err[300] = "";
    MS_CHECK_MSG(ms_cfgfile_load(path, &b, err, sizeof err) == 0, "%s", err);
    MS_CHECK(b.n_axles == 4 && !memcmp(a.thesis_mdeg, b.thesis_mdeg, sizeof a.thesis_mdeg));
    unlink(path);
    const char *hdr = "format = multisteer-maxangles 1\naxles = 2\n";
    char text[512];
    snprintf(text, sizeof text, "%sL1 = -27\nL2 = 13.7\nR1 = -23\nR2 = 8.39 # trailing comment\n", hdr);
    MS_CHECK(ms_cfgfile_parse(text, "t", &b, err, sizeof err) == 0 && b.n_axles == 2 && b.thesis_mdeg[3] == 8390);
    struct {
        const char *body, *needle;
    } bad[] = {
        {"L1 = -27\nL2 = 13.7\nR1 = -23\n", "missing R2"},
        {"L1 = -27\nL1 = -26\nL2 = 1\nR1 = -23\nR2 = 1\n", "twice"},
        {"L1 = -27.0001\nL2 = 13.7\nR1 = -23\nR2 = 8\n", "3 decimals"},
        {"L1 = -27\nL2 = 13.7\nR1 = -23\nR2 = 8\nL3 = 4\n", "L3 given"},
        {"L1 = -27\nL2 = abc\nR1 = -23\nR2 = 8\n", "L2 = 'abc'"},
        {"L1 = -27\nL2 = 13.7\nR1 = -23\nR2 = 8\nspeed = 3\n", "unknown key 'speed'"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        snprintf(text, sizeof text, "%s%s", hdr, bad[i].body);
        err[0] = '\0';
        MS_CHECK_MSG(ms_cfgfile_parse(text, "t", &b, err, sizeof err) != 0 && strstr(err, bad[i].needle),
                     "case %zu: error '%s' should mention '%s'", i, err, bad[i].needle);
    }
    MS_CHECK(ms_cfgfile_parse("axles = 4\n", "t", &b, err, sizeof err) != 0 && strstr(err, "format"));
    MS_CHECK(ms_cfgfile_parse("format = multisteer-maxangles 2\n", "t", &b, err, sizeof err) != 0);
}

int main(void)
{
    MS_RUN(test_turn_limits_table_4_2);
    MS_RUN(test_turn_hooks_keep_rules);
    MS_RUN(test_turn_fitness_formula);
    MS_RUN(test_dlc_gene_rules);
    MS_RUN(test_dlc_free_b1_wide_rules);
    MS_RUN(test_dlc_b1_range_from_course);
    MS_RUN(test_dlc_polish_margin);
    MS_RUN(test_dlc_pass_is_the_saved_replay);
    MS_RUN(test_dlc_any_axle_count);
    MS_RUN(test_calib_targets_and_apply);
    MS_RUN(test_builtin_vehicle_is_the_calibration);
    MS_RUN(test_cfgfile_roundtrip_and_errors);
    return ms_test_finish();
}
