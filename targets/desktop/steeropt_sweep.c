/* steeropt_sweep.c - `steeropt sweep` (METHOD.md 6: many optimisations with
 * different biases): one turning optimisation per radius bias b1, every
 * optimised configuration tested in the double lane change, the trade-off. */
/* realpath() is XSI */
#define _XOPEN_SOURCE 700

#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ms_atomic_file.h"
#include "ms_cfgfile.h"
#include "ms_dlc.h"
#include "ms_prob_dlc.h"
#include "ms_prob_turn.h"
#include "ms_shard.h"
#include "ms_svg.h"
#include "ms_sweep_runs.h"
#include "ms_textfile.h"
#include "ms_turn.h"
#include "steeropt.h"

#define SWEEP_MAX 32
_Static_assert(SWEEP_MAX == MS_SWEEP_MAX_BIASES, "sweep_runs.txt holds every bias of a sweep");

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
    "given). --resume is not supported here.\n"
    "  --shard I/N          run only the biases k (0-based, in --b1's order) with k mod N = I-1\n"
    "                       (1 <= I <= N); steeropt merge joins the N shards into this run's result\n";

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
    int done[SWEEP_MAX];
    ms_shard shard;
    const char *dir;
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
        /* a pass is its replay's: the GA's best on its grid over the whole run (ms_prob_dlc_replay) */
        ms_dlc_replay rep;
        s->passed[b] = run.best.fitness >= 0.0 && ms_prob_dlc_replay(&d, run.genes, MS_DLC_GRID_DECIMALS, NULL, &rep);
    }
    s->done[b] = 1;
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

/* The settings that make the sweep, as sweep_runs.txt's header lines (every shard's must match). */
static void runs_header(const sweep *s, FILE *f)
{
    const ms_ga_settings *g = &s->c.set;
    char abs[4096];
    const char *veh = s->c.vehicle_path ? (realpath(s->c.vehicle_path, abs) ? abs : s->c.vehicle_path) : "builtin";
    fprintf(f, "multisteer-sweep-runs 1\nvehicle %s\n", veh);
    fprintf(f, "ga %u %s %s %s %s %u %u %u %u %u %d %a %d %a %a %a %" PRIu64 "\n", g->pop,
            ms_ga_selection_name(g->selection), ms_ga_pairing_name(g->pairing), ms_ga_mating_name(g->mating),
            ms_ga_mutation_name(g->mutation), g->mutation_rate, g->n_elite, g->tournament_size, g->max_gen,
            g->stall_gen, g->use_avg_target ? 1 : 0, g->avg_target, g->use_best_target ? 1 : 0, g->best_target,
            g->sbx_eta, g->pm_eta, g->seed);
    fprintf(f, "seeds %" PRIu64 "\nlane_basis %s\ndlc_gens %" PRIu64 "\ndlc_b1 %d %a\nbiases %d", s->n_seeds,
            s->dlc_track ? "track" : "width", s->dlc_gens, s->dlc_b1_given, s->dlc_b1, s->bl.n);
    for (int b = 0; b < s->bl.n; b++)
        fprintf(f, " %a", s->bl.b1[b]);
    fputc('\n', f);
}

/* sweep_runs.txt (temp + rename): the header, the shard, every bias run so far. */
static int runs_write(const sweep *s, const char *dir, const ms_shard *sh)
{
    char path[1100];
    path_in(path, sizeof path, dir, SWEEP_RUNS_FILE);
    ms_atomic_file af;
    if (ms_atomic_open(&af, path))
        return -1;
    runs_header(s, af.f);
    fprintf(af.f, "shard %u/%u\n", sh->index, sh->count);
    for (int b = 0; b < s->bl.n; b++) {
        if (!s->done[b])
            continue;
        fprintf(af.f, "run %d %a %a %a %a %d", b + 1, s->rad[b], s->slip[b], s->J[b], s->cost[b], s->passed[b]);
        for (int k = 0; k < 8; k++)
            fprintf(af.f, " %a", s->genes[b][k]);
        fputc('\n', af.f);
    }
    fprintf(af.f, "end\n");
    return ms_atomic_commit(&af);
}

/* The report of a complete sweep into dir: key=value lines, sweep.csv, tradeoff.svg, the table. */
static int sweep_report(sweep *s, const char *dir, double wall_s)
{
    int rc = 0;
    const ms_ga_settings *set = &s->c.set;
    printf("problem=sweep\nsettings=pop %u, %s, %s, %s, %s, seed %" PRIu64 "\nthreads=%u\nwall_s=%.3f\n",
           set->pop, ms_ga_selection_name(set->selection), ms_ga_pairing_name(set->pairing),
           ms_ga_mating_name(set->mating), ms_ga_mutation_name(set->mutation), set->seed, s->threads, wall_s);
    printf("seeds_per_bias=%" PRIu64 "\nlane_basis=%s\n", s->n_seeds, s->dlc_track ? "track" : "width");
    printf("dlc_test=%s\n", s->dlc_gens ? "lane-change GA per configuration" : "hand-picked lane-change function");
    for (int b = 0; b < s->bl.n; b++) {
        const double b1 = s->bl.b1[b];
        printf("b1_%.2f_radius_mm=%.3f\nb1_%.2f_max_slip_deg=%.4f\nb1_%.2f_fitness=%.6f\nb1_%.2f_dlc_cost_mm=%.3f\n"
               "b1_%.2f_dlc_passed=%d\n",
               b1, s->rad[b], b1, s->slip[b], b1, s->J[b], b1, s->cost[b], b1, s->passed[b]);
    }
    char path[PATH_CAP];
    if (path_in(path, sizeof path, dir, "sweep.csv"))
        return 1;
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
    if (path_in(path, sizeof path, dir, "tradeoff.svg"))
        return 1;
    rc |= sweep_svg(s, path, ox, oy);
    printf("tradeoff_svg=%s\n", path);
    printf("\n%6s %12s %12s %10s %14s\n", "b1", "radius (mm)", "slip (deg)", "J", "DLC cost (mm)");
    for (int b = 0; b < s->bl.n; b++)
        printf("%6.2f %12.1f %12.3f %10.4f %14.1f%s\n", s->bl.b1[b], s->rad[b], s->slip[b], s->J[b], s->cost[b],
               s->passed[b] ? "  pass" : "");
    return rc;
}

static sweep g_sweep;   /* large (per-bias arrays, the options): one per process */

static int opt_shard(const char *prog, const char *opt, const char *val, void *dst)
{
    if (ms_shard_parse(val, dst))
        return ms_cli_bad_value(prog, opt, val, "I/N with 1 <= I <= N <= 4096");
    return 0;
}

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
    s->shard = (ms_shard){ 1, 1 };
    const ms_opt opts[] = {
        {.name = "--b1", .kind = MS_OPT_CUSTOM, .dst = &s->bl, .parse = opt_bias_list},
        {.name = "--seeds", .kind = MS_OPT_U64, .dst = &s->n_seeds, .ulo = 1, .uhi = 100},
        {.name = "--lane-basis", .kind = MS_OPT_CHOICE, .dst = &s->dlc_track, .allowed = "width, track"},
        {.name = "--dlc-b1", .kind = MS_OPT_DOUBLE, .dst = &s->dlc_b1, .lo = 0.5, .hi = 10.0,
         .given = &s->dlc_b1_given},
        {.name = "--dlc-gens", .kind = MS_OPT_U64, .dst = &s->dlc_gens, .ulo = 0, .uhi = 1000},
        {.name = "--shard", .kind = MS_OPT_CUSTOM, .dst = &s->shard, .parse = opt_shard},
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
    for (int b = 0; b < s->bl.n && rc == 0; b++) {
        if (!ms_shard_owns(&s->shard, (uint32_t)b))
            continue;
        rc = sweep_bias(s, b);
        if (rc == 0 && runs_write(s, dir, &s->shard)) {
            fprintf(stderr, "steeropt sweep: %s/%s: %s\n", dir, SWEEP_RUNS_FILE, strerror(errno));
            rc = 1;
        }
    }
    ms_ga_pool_stop(&s->pool);
    if (rc) {
        ms_outdir_close(&od);
        return stop_requested() ? 130 : rc;
    }
    if (s->shard.count > 1) {
        int mine = 0;
        for (int b = 0; b < s->bl.n; b++)
            mine += s->done[b];
        printf("problem=sweep\nshard=%u/%u\nbiases=%d\nshard_biases=%d\nthreads=%u\nwall_s=%.3f\n"
               "merge=steeropt merge DIR1 .. DIR%u --out DIR\n", s->shard.index, s->shard.count, s->bl.n, mine,
               s->threads, now_s() - t0, s->shard.count);
        ms_outdir_close(&od);
        return 0;
    }
    rc = sweep_report(s, dir, now_s() - t0);
    ms_outdir_close(&od);
    return rc;
}

/* ---- merge ------------------------------------------------------------------------------ */

/* Read dir's sweep_runs.txt (sim/ms_sweep_runs.h): its header lines into hdr (compared between
 * shards), the shard, and (unless header_only) the runs. */
static int runs_read(sweep *s, const char *dir, int header_only, char *hdr, size_t hdr_cap, ms_shard *sh, char *err,
                     size_t en)
{
    char path[1100];
    path_in(path, sizeof path, dir, SWEEP_RUNS_FILE);
    ms_sweep_run runs[SWEEP_MAX];
    int done[SWEEP_MAX];
    memcpy(done, s->done, sizeof done);
    if (ms_sweep_runs_read(path, header_only, hdr, hdr_cap, sh, s->bl.n, runs, done, err, en))
        return -1;
    for (int b = 0; b < s->bl.n; b++)
        if (done[b] && !s->done[b]) {
            s->rad[b] = runs[b].radius_mm;
            s->slip[b] = runs[b].max_slip_deg;
            s->J[b] = runs[b].fitness;
            s->cost[b] = runs[b].dlc_cost_mm;
            s->passed[b] = runs[b].dlc_passed;
            memcpy(s->genes[b], runs[b].genes, sizeof s->genes[b]);
            s->done[b] = 1;
        }
    return 0;
}

/* The sweep's settings from the first shard's header (sim/ms_sweep_runs.h). */
static int runs_settings(sweep *s, const char *hdr, const char *dir)
{
    ms_sweep_settings st;
    char path[1100], err[800];
    path_in(path, sizeof path, dir, SWEEP_RUNS_FILE);
    if (ms_sweep_runs_settings(hdr, path, &st, err, sizeof err)) {
        fprintf(stderr, "steeropt merge: %s\n", err);
        return 1;
    }
    ms_ga_settings *g = &s->c.set;
    g->pop = st.ga.pop;
    g->selection = st.ga.selection;
    g->pairing = st.ga.pairing;
    g->mating = st.ga.mating;
    g->mutation = st.ga.mutation;
    g->mutation_rate = st.ga.mutation_rate;
    g->n_elite = st.ga.n_elite;
    g->tournament_size = st.ga.tournament_size;
    g->max_gen = st.ga.max_gen;
    g->stall_gen = st.ga.stall_gen;
    g->use_avg_target = st.ga.use_avg_target;
    g->avg_target = st.ga.avg_target;
    g->use_best_target = st.ga.use_best_target;
    g->best_target = st.ga.best_target;
    g->sbx_eta = st.ga.sbx_eta;
    g->pm_eta = st.ga.pm_eta;
    g->seed = st.ga.seed;
    s->n_seeds = st.seeds;
    s->dlc_track = st.lane_track;
    s->dlc_gens = st.dlc_gens;
    s->dlc_b1_given = st.dlc_b1_given;
    s->dlc_b1 = st.dlc_b1;
    s->bl.n = st.n_biases;
    memcpy(s->bl.b1, st.b1, sizeof s->bl.b1);
    if (strcmp(st.vehicle, "builtin")) {
        const size_t len = strlen(st.vehicle);
        if (len >= sizeof s->c.vehicle_path_buf) {
            fprintf(stderr, "steeropt merge: %s/%s: the vehicle path is longer than %zu bytes\n", dir,
                    SWEEP_RUNS_FILE, sizeof s->c.vehicle_path_buf - 1);
            return 1;
        }
        memcpy(s->c.vehicle_path_buf, st.vehicle, len + 1);
        s->c.vehicle_path = s->c.vehicle_path_buf;
    }
    return 0;
}

int sweep_merge(const char *const *dirs, uint32_t n, const char *out_dir, unsigned threads, int quiet)
{
    sweep *s = &g_sweep;
    memset(s, 0, sizeof *s);
    common_defaults(&s->c);
    s->c.quiet = quiet;
    const double t0 = now_s();
    static char hdr0[8192], hdr[8192];
    char err[1200];
    /* the first shard's header gives the settings and the biases, so every shard's runs can be placed */
    ms_shard sh;
    if (runs_read(s, dirs[0], 1, hdr0, sizeof hdr0, &sh, err, sizeof err)) {
        fprintf(stderr, "steeropt merge: %s\n", err);
        return 1;
    }
    if (runs_settings(s, hdr0, dirs[0]))
        return 1;
    unsigned char seen[MS_SHARD_MAX + 1] = { 0 };
    for (uint32_t d = 0; d < n; d++) {
        err[0] = '\0';
        if (runs_read(s, dirs[d], 0, hdr, sizeof hdr, &sh, err, sizeof err)) {
            fprintf(stderr, "steeropt merge: %s\n", err);
            return 1;
        }
        if (strcmp(hdr, hdr0)) {
            fprintf(stderr, "steeropt merge: %s: its sweep settings differ from %s's (not shards of one sweep)\n",
                    dirs[d], dirs[0]);
            return 1;
        }
        if (sh.count != n || seen[sh.index]) {
            fprintf(stderr, "steeropt merge: %s is shard %u/%u: the merge needs shards 1..%u of %u, each once\n",
                    dirs[d], sh.index, sh.count, n, n);
            return USAGE_ERR;
        }
        seen[sh.index] = 1;
    }
    for (int b = 0; b < s->bl.n; b++)
        if (!s->done[b]) {
            fprintf(stderr, "steeropt merge: bias %d (b1 %.2f) was not run by shard %u/%u (is it complete?)\n", b + 1,
                    s->bl.b1[b], (unsigned)b % n + 1u, n);
            return 1;
        }
    if (setup_vehicle(&s->c))
        return USAGE_ERR;
    ms_outdir od;
    if (open_out_dir(&od, "--out", out_dir, quiet))
        return 1;
    const ms_shard whole = { 1, 1 };
    if (runs_write(s, out_dir, &whole)) {
        fprintf(stderr, "steeropt merge: %s/%s: %s\n", out_dir, SWEEP_RUNS_FILE, ms_atomic_strerror(errno));
        ms_outdir_close(&od);
        return 1;
    }
    s->threads = threads ? threads : ms_ga_pool_cores();
    ms_turn_opts_default(&s->to);
    const int rc = sweep_report(s, out_dir, now_s() - t0);
    ms_outdir_close(&od);
    return rc;
}
