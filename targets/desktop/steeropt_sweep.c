/* steeropt_sweep.c - `steeropt sweep` (METHOD.md 6: many optimisations with
 * different biases): one turning optimisation per radius bias b1, every
 * optimised configuration tested in the double lane change, the trade-off. */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ms_atomic_file.h"
#include "ms_cfgfile.h"
#include "ms_dlc.h"
#include "ms_prob_dlc.h"
#include "ms_prob_turn.h"
#include "ms_svg.h"
#include "ms_turn.h"
#include "steeropt.h"

#define SWEEP_MAX 32

typedef struct {
    double b1[SWEEP_MAX];
    int n;
} bias_list;

/* --b1 LIST: 1 .. SWEEP_MAX comma-separated biases in [0, 1], read whole. */
static int opt_bias_list(const char *prog, const char *opt, const char *val, void *dst)
{
    bias_list *l = dst;
    l->n = ms_cli_numbers(val, l->b1, SWEEP_MAX);
    int ok = l->n >= 1;
    for (int i = 0; ok && i < l->n; i++)
        ok = l->b1[i] >= 0.0 && l->b1[i] <= 1.0;
    if (!ok) {
        l->n = 0;
        return ms_cli_bad_value(prog, opt, val, "1 to 32 comma-separated biases in [0, 1]");
    }
    return 0;
}

static const char sweep_help[] =
    "usage: steeropt sweep [--b1 LIST] [--seeds K] [--dlc-gens N] [options]\n"
    "Run the turning optimisation once per radius bias b1 (default 0.3,0.4,...,0.8) and show\n"
    "the radius/slip trade-off (--seeds K: K runs per bias, seeds seed..seed+K-1, the best\n"
    "kept); then test every optimised configuration in the double lane\n"
    "change: with --dlc-gens 0 (default) by the hand-picked lane-change function of\n"
    "docs/maneuvers.md, with N > 0 by a lane-change GA of N generations per configuration\n"
    "(b1 free as in dlc; --dlc-b1 S fixes it; --lane-basis width|track as in dlc).\n"
    "Every run goes to the generation limit or the stall (the J targets are off unless\n"
    "given). --resume is not supported here.\n";

/* The sweep's settings and, per bias, what it found. */
typedef struct {
    common_opts c;
    bias_list bl;
    uint64_t dlc_gens, n_seeds;
    double dlc_b1;
    int dlc_track, dlc_b1_given;
    unsigned threads;
    ms_ga_pool pool;
    ms_turn_opts to;
    double rad[SWEEP_MAX], slip[SWEEP_MAX], cost[SWEEP_MAX], J[SWEEP_MAX], genes[SWEEP_MAX][8];
    int passed[SWEEP_MAX];
} sweep;

/* The turning optimisation of bias b (several seeds, the best kept), its
 * turn's figures and its lane-change test; 0, USAGE_ERR or 1. */
static int sweep_bias(sweep *s, int b)
{
    const double b1 = s->bl.b1[b];
    ms_prob_turn t;
    ms_prob_turn_init(&t, s->c.vehicle, &s->to, MS_TURN_FIT_BIASED, b1);
    ms_ga_problem p;
    ms_prob_turn_problem(&t, &p);
    const char *field;
    if (ms_ga_check(&s->c.set, &p, &field) != MS_GA_OK) {
        fprintf(stderr, "steeropt: setting %s is not allowed\n", field);
        return USAGE_ERR;
    }
    quiet_run run, best = { .best = { -INFINITY, INFINITY } };
    uint64_t evals = 0;
    /* several seeds per bias, keep the best: one GA run of P 20 can stop in a local
     * optimum (run 4 of the thesis did), which would bend the trade-off curve */
    for (uint64_t k = 0; k < s->n_seeds; k++) {
        ms_ga_settings sk = s->c.set;
        sk.seed = s->c.set.seed + k;
        if (run_quiet(&sk, &p, &s->pool, &run))
            return 1;
        evals += run.evaluations;
        if (k == 0 || run.best.fitness > best.best.fitness)
            best = run;
    }
    memcpy(s->genes[b], best.genes, sizeof s->genes[b]);
    const ms_ga_eval e = best.best;
    const uint32_t gens = best.generations;
    const ms_ga_termination term = best.term;
    ms_turn_result tr;
    if (ms_prob_turn_simulate(&t, s->genes[b], NULL, &tr) != MS_TURN_OK)
        return 1;
    s->rad[b] = tr.radius_mm;
    s->slip[b] = tr.max_slip_deg;
    s->J[b] = e.fitness;
    /* the lane change with this configuration's maximum angles */
    int32_t mdeg[8];
    ms_prob_turn_mdeg(s->genes[b], mdeg);
    ms_dlc_opts dop;
    ms_dlc_opts_default(&dop);
    dop.lane_basis = s->dlc_track ? MS_DLC_BASIS_TRACK : MS_DLC_BASIS_WIDTH;
    if (s->dlc_gens == 0) {
        ms_dlc_result dr;
        const ms_dlc_status ds = ms_dlc_run_local(s->c.vehicle, &dop, &ms_lane_params_example, mdeg, NULL, &dr);
        s->cost[b] = ds == MS_DLC_OK ? dr.cost_mm : NAN;
        s->passed[b] = ds == MS_DLC_OK && dr.passed;
    } else {
        ms_prob_dlc d;
        dop.stop_after_course = true;
        double blo, bhi;
        ms_prob_dlc_b1_range(&dop, &blo, &bhi);
        ms_prob_dlc_init_ex(&d, s->c.vehicle, &dop, mdeg, s->dlc_b1, !s->dlc_b1_given, blo, bhi, NULL);
        ms_ga_problem pd;
        ms_prob_dlc_problem(&d, &pd);
        ms_ga_settings ds = s->c.set;
        ds.max_gen = (uint32_t)s->dlc_gens;
        ds.use_avg_target = false;
        ds.use_best_target = true;
        ds.best_target = 0.0;
        ds.selection = MS_GA_SEL_FITTEST_HALF;
        ds.pairing = MS_GA_PAIR_RANDOM;
        ds.mating = MS_GA_MATE_SINGLE_POINT;
        ds.mutation = MS_GA_MUT_RESET;
        if (run_quiet(&ds, &pd, &s->pool, &run))
            return 1;
        s->cost[b] = -run.best.fitness;
        s->passed[b] = run.best.fitness >= 0.0;
    }
    if (!s->c.quiet)
        fprintf(stderr, "b1=%.2f: radius %.1f mm, max slip %.3f deg, J %.4f (best run: %u generations, %s; "
                        "%" PRIu64 " evaluations), lane change cost %.1f mm\n",
                b1, s->rad[b], s->slip[b], s->J[b], gens, ms_ga_termination_name(term), evals, s->cost[b]);
    return 0;
}

/* sweep.csv (temp + rename): one row per bias. */
static int sweep_csv(const sweep *s, const char *path)
{
    ms_atomic_file af;
    if (ms_atomic_open(&af, path) != 0)
        return 1;
    fprintf(af.f, "b1,radius_mm,max_slip_deg,fitness,dlc_cost_mm,dlc_passed,L1,L2,L3,L4,R1,R2,R3,R4\n");
    for (int b = 0; b < s->bl.n; b++) {
        fprintf(af.f, "%.3f,%.3f,%.4f,%.6f,%.3f,%d", s->bl.b1[b], s->rad[b], s->slip[b], s->J[b], s->cost[b],
                s->passed[b]);
        for (int k = 0; k < 8; k++)
            fprintf(af.f, ",%.1f", s->genes[b][k]);
        fputc('\n', af.f);
    }
    return ms_atomic_commit(&af) ? 1 : 0;
}

/* The trade-off: max slip against radius, one point per bias, and the
 * original configuration (ox, oy; NaN when its turn failed) for reference. */
static int sweep_svg(const sweep *s, const char *path, double ox, double oy)
{
    const size_t nb = (size_t)s->bl.n;
    double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
    ms_svg_extend_range(&xlo, &xhi, s->rad, 1, nb);
    ms_svg_extend_range(&ylo, &yhi, s->slip, 1, nb);
    ms_svg_extend_range(&xlo, &xhi, &ox, 1, 1);
    ms_svg_extend_range(&ylo, &yhi, &oy, 1, 1);
    ms_svg_nice_range(&xlo, &xhi);
    ms_svg_nice_range(&ylo, &yhi);
    ms_svg sv;
    if (!ms_svg_open(&sv, path, 800, 500, "radius / slip trade-off over the bias b1"))
        return 1;
    ms_svg_panel(&sv, 80, 50, 680, 380, xlo, xhi, ylo, yhi, "optimised configurations by radius bias b1",
                 "curb-to-curb radius (mm)", "max tire slip (deg)");
    ms_svg_line(&sv, s->rad, 1, s->slip, 1, nb, "#1f77b4", 1.0, "4,3", NULL);
    ms_svg_markers(&sv, s->rad, 1, s->slip, 1, nb, "#1f77b4", 'o', 6.0, "GA best per b1");
    if (isfinite(ox))
        ms_svg_markers(&sv, &ox, 1, &oy, 1, 1, "#d62728", 'x', 8.0, "original configuration (1.1)");
    for (int b = 0; b < s->bl.n; b++) {
        char lab[48];
        snprintf(lab, sizeof lab, "b1 %.2f%s", s->bl.b1[b], s->passed[b] ? " (DLC pass)" : "");
        ms_svg_text(&sv, s->rad[b], s->slip[b], "start", lab);
    }
    ms_svg_legend_at(&sv, 95.0, 370.0); /* bottom left: the points run top left to bottom right */
    return ms_svg_close(&sv) ? 0 : 1;
}

static sweep g_sweep;   /* large (per-bias arrays, the options): one per process */

int cmd_sweep(int argc, char **argv)
{
    sweep *s = &g_sweep;
    memset(s, 0, sizeof *s);
    common_defaults(&s->c);
    /* every bias runs to the generation limit or the stall: a J >= 0 stop would end the
     * low-b1 runs early and make the points of the trade-off incomparable */
    s->c.set.use_avg_target = false;
    s->c.set.use_best_target = false;
    s->n_seeds = 1;
    s->dlc_b1 = MS_LANE_B1_FIXED_S;
    const ms_opt opts[] = {
        {.name = "--b1", .kind = MS_OPT_CUSTOM, .dst = &s->bl, .parse = opt_bias_list},
        {.name = "--seeds", .kind = MS_OPT_U64, .dst = &s->n_seeds, .ulo = 1, .uhi = 100},
        {.name = "--lane-basis", .kind = MS_OPT_CHOICE, .dst = &s->dlc_track, .allowed = "width, track"},
        {.name = "--dlc-b1", .kind = MS_OPT_DOUBLE, .dst = &s->dlc_b1, .lo = 0.5, .hi = 10.0,
         .given = &s->dlc_b1_given},
        {.name = "--dlc-gens", .kind = MS_OPT_U64, .dst = &s->dlc_gens, .ulo = 0, .uhi = 1000},
    };
    const int r = parse_cmdline(argc, argv, "sweep", sweep_help, opts, ARRAY_LEN(opts), &s->c, NULL);
    if (r)
        return r == PARSED_HELP ? 0 : r;
    if (s->bl.n == 0)
        for (s->bl.n = 0; s->bl.n < 6; s->bl.n++)
            s->bl.b1[s->bl.n] = 0.3 + 0.1 * s->bl.n;
    if (setup_vehicle(&s->c))
        return USAGE_ERR;
    ms_turn_opts_default(&s->to);
    /* everything checked before the first of many runs: the settings of both GAs
     * on their problems, the vehicle, the output directory (locked for this run) */
    {
        ms_prob_turn t;
        ms_ga_problem p;
        const char *field = NULL;
        if (!ms_prob_turn_init(&t, s->c.vehicle, &s->to, MS_TURN_FIT_BIASED, s->bl.b1[0]))
            return need_4_axles();
        ms_prob_turn_problem(&t, &p);
        if (ms_ga_check(&s->c.set, &p, &field) != MS_GA_OK) {
            fprintf(stderr, "steeropt: setting %s is not allowed for the turning optimisation\n", field);
            return USAGE_ERR;
        }
        if (s->dlc_gens > 0) {
            ms_prob_dlc d;
            ms_dlc_opts dop;
            ms_dlc_opts_default(&dop);
            double blo, bhi;
            ms_prob_dlc_b1_range(&dop, &blo, &bhi);
            ms_ga_settings ds = s->c.set;
            ds.max_gen = (uint32_t)s->dlc_gens;
            ds.selection = MS_GA_SEL_FITTEST_HALF;
            ds.pairing = MS_GA_PAIR_RANDOM;
            ds.mating = MS_GA_MATE_SINGLE_POINT;
            ds.mutation = MS_GA_MUT_RESET;
            if (!ms_prob_dlc_init_ex(&d, s->c.vehicle, &dop, ms_maxangles_original.thesis_mdeg, s->dlc_b1,
                                     !s->dlc_b1_given, blo, bhi, NULL))
                return need_4_axles();
            ms_prob_dlc_problem(&d, &p);
            if (ms_ga_check(&ds, &p, &field) != MS_GA_OK) {
                fprintf(stderr, "steeropt: setting %s is not allowed for the lane-change GA (--dlc-gens, %u genes)\n",
                        field, p.n_genes);
                return USAGE_ERR;
            }
        }
    }
    const char *dir = s->c.out_dir ? s->c.out_dir : "build/steeropt-sweep";
    ms_outdir od;
    if (open_out_dir(&od, "--out", dir, s->c.quiet))
        return 1;
    s->threads = s->c.threads ? s->c.threads : ms_ga_pool_cores();
    if (ms_ga_pool_start(&s->pool, s->threads)) {
        ms_outdir_close(&od);
        return 1;
    }
    stop_on_signals();
    int rc = 0;
    const double t0 = now_s();
    for (int b = 0; b < s->bl.n && rc == 0; b++)
        rc = sweep_bias(s, b);
    ms_ga_pool_stop(&s->pool);
    if (rc) {
        ms_outdir_close(&od);
        return stop_requested() ? 130 : rc;
    }
    const ms_ga_settings *set = &s->c.set;
    printf("problem=sweep\nsettings=pop %u, %s, %s, %s, %s, seed %" PRIu64 "\nthreads=%u\nwall_s=%.3f\n",
           set->pop, ms_ga_selection_name(set->selection), ms_ga_pairing_name(set->pairing),
           ms_ga_mating_name(set->mating), ms_ga_mutation_name(set->mutation), set->seed, s->threads,
           now_s() - t0);
    printf("seeds_per_bias=%" PRIu64 "\nlane_basis=%s\n", s->n_seeds, s->dlc_track ? "track" : "width");
    printf("dlc_test=%s\n", s->dlc_gens ? "lane-change GA per configuration" : "hand-picked lane-change function");
    for (int b = 0; b < s->bl.n; b++) {
        const double b1 = s->bl.b1[b];
        printf("b1_%.2f_radius_mm=%.3f\nb1_%.2f_max_slip_deg=%.4f\nb1_%.2f_fitness=%.6f\nb1_%.2f_dlc_cost_mm=%.3f\n"
               "b1_%.2f_dlc_passed=%d\n",
               b1, s->rad[b], b1, s->slip[b], b1, s->J[b], b1, s->cost[b], b1, s->passed[b]);
    }
    char path[PATH_CAP];
    if (path_in(path, sizeof path, dir, "sweep.csv")) {
        ms_outdir_close(&od);
        return 1;
    }
    if (sweep_csv(s, path)) {
        fprintf(stderr, "steeropt: %s: %s\n", path, ms_atomic_strerror(errno));
        rc = 1;
    }
    printf("sweep_csv=%s\n", path);
    ms_turn_result orig;
    double ox = NAN, oy = NAN;
    if (ms_turn_run_local(s->c.vehicle, &s->to, ms_maxangles_original.thesis_mdeg, NULL, &orig) == MS_TURN_OK) {
        ox = orig.radius_mm;
        oy = orig.max_slip_deg;
        printf("original_radius_mm=%.3f\noriginal_max_slip_deg=%.4f\n", ox, oy);
    }
    if (path_in(path, sizeof path, dir, "tradeoff.svg")) {
        ms_outdir_close(&od);
        return 1;
    }
    rc |= sweep_svg(s, path, ox, oy);
    printf("tradeoff_svg=%s\n", path);
    printf("\n%6s %12s %12s %10s %14s\n", "b1", "radius (mm)", "slip (deg)", "J", "DLC cost (mm)");
    for (int b = 0; b < s->bl.n; b++)
        printf("%6.2f %12.1f %12.3f %10.4f %14.1f%s\n", s->bl.b1[b], s->rad[b], s->slip[b], s->J[b], s->cost[b],
               s->passed[b] ? "  pass" : "");
    ms_outdir_close(&od);
    return rc;
}
