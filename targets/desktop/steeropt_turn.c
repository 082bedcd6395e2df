/* steeropt_turn.c - `steeropt turn`: the 8 maximum angles for the 10 km/h
 * steady turn (METHOD.md 3, 4), the six runs of Table 4.4 (--run N), the
 * report of the best individual beside the original configuration. */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ms_cfgfile.h"
#include "ms_plots.h"
#include "ms_prob_turn.h"
#include "ms_trace.h"
#include "ms_turn.h"
#include "steeropt.h"

/* Table 4.4 presets (mating and mutation columns un-swapped, METHOD.md 4). */
typedef struct {
    unsigned pop;
    ms_ga_selection sel;
    ms_ga_pairing pair;
    ms_ga_mating mate;
    ms_ga_mutation mut;
    double b1;
} preset;

static const preset presets[6] = {
    {20, MS_GA_SEL_FITTEST_HALF, MS_GA_PAIR_RANDOM, MS_GA_MATE_SINGLE_POINT, MS_GA_MUT_RESET, 0.5},
    {40, MS_GA_SEL_FITTEST_HALF, MS_GA_PAIR_RANDOM, MS_GA_MATE_SINGLE_POINT, MS_GA_MUT_RESET, 0.5},
    {20, MS_GA_SEL_FITTEST_HALF, MS_GA_PAIR_RANDOM, MS_GA_MATE_SINGLE_POINT, MS_GA_MUT_RESET, 0.6},
    {20, MS_GA_SEL_FITTEST_HALF, MS_GA_PAIR_RANDOM, MS_GA_MATE_SINGLE_POINT, MS_GA_MUT_RESET, 0.7},
    {20, MS_GA_SEL_ROULETTE, MS_GA_PAIR_WEIGHTED, MS_GA_MATE_SINGLE_STATION, MS_GA_MUT_GAUSS, 0.5},
    {20, MS_GA_SEL_ROULETTE, MS_GA_PAIR_WEIGHTED, MS_GA_MATE_SINGLE_STATION, MS_GA_MUT_GAUSS, 0.7},
};

static void apply_preset(ms_ga_settings *s, const preset *p)
{
    s->pop = p->pop;
    s->selection = p->sel;
    s->pairing = p->pair;
    s->mating = p->mate;
    s->mutation = p->mut;
}

typedef struct {
    ms_prob_turn t;
    unsigned preset;
} turn_app;

static void print_turn_figures(const char *prefix, const ms_turn_result *r)
{
    printf("%sradius_mm=%.3f\n", prefix, r->radius_mm);
    printf("%sradius_lsq_mm=%.3f\n", prefix, r->radius_lsq_mm);
    printf("%sradius_cog_mm=%.3f\n", prefix, r->radius_cog_mm);
    printf("%smax_slip_deg=%.4f\n", prefix, r->max_slip_deg);
    printf("%smax_slip_wheel=%c%d\n", prefix, (r->max_slip_wheel % 2) ? 'R' : 'L', r->max_slip_wheel / 2 + 1);
    printf("%slat_acc_cog_g=%.4f\n", prefix, r->lat_acc_cog_g);
    printf("%slat_acc_body_g=%.4f\n", prefix, r->lat_acc_body_g);
    printf("%sroll_deg=%.4f\n", prefix, r->roll_deg);
    printf("%syaw_rate_dps=%.4f\n", prefix, r->yaw_rate_dps);
    printf("%smin_fz_n=%.1f\n", prefix, r->min_fz_n);
    printf("%ssteady=%d\n", prefix, r->steady ? 1 : 0);
}

static int turn_report(app *a, const ms_ga *ga, const char *dir)
{
    turn_app *ta = a->ctx;
    const ms_prob_turn *t = &ta->t;
    const double *best = ms_ga_genes(ga, 0);
    const size_t cap = (size_t)(t->opts.duration_s / 0.05) + 8u;
    ms_trace_sample *buf = malloc(cap * sizeof *buf);
    if (!buf)
        return -1;
    ms_trace tr;
    ms_trace_init(&tr, buf, cap, 0.05, 4);
    ms_turn_result rb, ro;
    int rc = 0;
    if (ms_prob_turn_simulate(t, best, &tr, &rb) != MS_TURN_OK ||
        ms_turn_run_local(t->vp, &t->opts, ms_maxangles_original.thesis_mdeg, NULL, &ro) != MS_TURN_OK) {
        fprintf(stderr, "steeropt: the best individual's turn failed (%s)\n", ms_turn_status_name(rb.status));
        free(buf);
        return -1;
    }
    print_turn_figures("", &rb);
    print_turn_figures("original_", &ro);
    const double dr = 100.0 * (rb.radius_mm - ro.radius_mm) / ro.radius_mm;
    const double ds = 100.0 * (rb.max_slip_deg - ro.max_slip_deg) / ro.max_slip_deg;
    printf("change_radius_pct=%.3f\nchange_max_slip_pct=%.3f\n", dr, ds);
    printf("fitness_of_original=%.6f\n", ms_prob_turn_biased(t->b1, ro.radius_mm, ro.max_slip_deg));
    /* files */
    char path[PATH_CAP], extra[512];
    ms_maxangles ma = {4, {0}};
    ms_prob_turn_mdeg(best, ma.thesis_mdeg);
    snprintf(extra, sizeof extra,
             "x_source = steeropt turn (GA best)\nx_fitness = %.10g\nx_seed = %" PRIu64
             "\nx_radius_mm = %.3f\nx_max_slip_deg = %.4f\n",
             ga->res[0].fitness, ga->set.seed, rb.radius_mm, rb.max_slip_deg);
    if (path_in(path, sizeof path, dir, "best.cfg")) {
        free(buf);
        return -1;
    }
    if (ms_cfgfile_write(path, &ma, extra)) {
        fprintf(stderr, "steeropt: %s: %s\n", path, ms_atomic_strerror(errno));
        rc = -1;
    }
    printf("best_config=%s\n", path);
    char err[256];
    if (path_in(path, sizeof path, dir, "turn.svg")) {
        free(buf);
        return -1;
    }
    if (ms_plot_turn_svg(path, &tr, &rb, t->vp, t->opts.window_start_s, "best individual: steady turn", err,
                         sizeof err)) {
        fprintf(stderr, "steeropt: %s: %s\n", path, err);
        rc = -1;
    }
    printf("turn_svg=%s\n", path);
    if (path_in(path, sizeof path, dir, "turn.csv")) {
        free(buf);
        return -1;
    }
    if (ms_trace_write_csv(&tr, path, err, sizeof err)) {
        fprintf(stderr, "steeropt: %s: %s\n", path, err);
        rc = -1;
    }
    printf("turn_csv=%s\n", path);
    /* human table */
    printf("\n%-22s %12s %12s %9s\n", "", "original", "optimised", "change");
    printf("%-22s %12.2f %12.2f %8.2f%%\n", "radius (mm)", ro.radius_mm, rb.radius_mm, dr);
    printf("%-22s %12.3f %12.3f %8.2f%%\n", "max slip (deg)", ro.max_slip_deg, rb.max_slip_deg, ds);
    printf("%-22s %12.4f %12.4f\n", "lat. acc. body (g)", ro.lat_acc_body_g, rb.lat_acc_body_g);
    printf("%-22s %12.3f %12.3f\n", "roll (deg)", ro.roll_deg, rb.roll_deg);
    printf("%-22s", "angles L1..L4 R1..R4");
    for (int k = 0; k < 8; k++)
        printf(" %.1f", best[k]);
    printf("\nplots: %s/fitness.svg %s/turn.svg; configuration: %s/best.cfg\n", dir, dir, dir);
    free(buf);
    return rc;
}


static const char turn_help[] =
    "usage: steeropt turn [--run 1..6] [options]\n"
    "Optimise the 8 maximum steer angles for the 10 km/h steady turn (METHOD.md 3, 4).\n"
    "  --run N              Table 4.4 preset N (population, operators, biases)\n"
    "  --bias B1            radius bias b1 of eq. 4.10, 0..1 (b2 = 1 - b1; default 0.5)\n"
    "  --fitness NAME       biased (eq. 4.10, default) or penalty (eq. 4.6)\n"
    "  --early-stop         stop each turn once steady (see docs/optimiser.md)\n";

int cmd_turn(int argc, char **argv)
{
    common_opts c;
    common_defaults(&c);
    unsigned run = 0;
    int early = 0, bias_given = 0, penalty = 0;
    double b1 = 0.5;
    const ms_opt opts[] = {
        {.name = "--run", .kind = MS_OPT_UINT, .dst = &run, .ulo = 1, .uhi = 6, .flags = SO_NOT_WITH_RESUME},
        {.name = "--bias", .kind = MS_OPT_DOUBLE, .dst = &b1, .lo = 0.0, .hi = 1.0, .flags = SO_PROBLEM, .given = &bias_given},
        {.name = "--fitness", .kind = MS_OPT_CHOICE, .dst = &penalty, .allowed = "biased, penalty", .flags = SO_PROBLEM},
        {.name = "--early-stop", .kind = MS_OPT_FLAG, .dst = &early, .flags = SO_PROBLEM},
    };
    ms_ckpt_header h;
    const int r = parse_cmdline(argc, argv, "turn", turn_help, opts, ARRAY_LEN(opts), &c, &h);
    if (r)
        return r == PARSED_HELP ? 0 : r;
    if (c.resume_dir) {
        /* the problem's settings from the checkpoint, each range-checked: never guessed */
        char err[300] = "";
        uint64_t es = 0, rn = 0;
        const char *fit = ms_ckpt_extra(&h, "fitness");
        int bad = ms_ckpt_extra_number(&h, "bias", 0.0, 1.0, &b1, err, sizeof err);
        if (bad == 1)
            snprintf(err, sizeof err, "checkpoint lacks extra bias");
        if (!bad && (!fit || (strcmp(fit, "biased") && strcmp(fit, "penalty")))) {
            bad = -1;
            snprintf(err, sizeof err, "checkpoint extra fitness = '%s' (allowed: biased, penalty)",
                     fit ? fit : "(missing)");
        }
        if (!bad)
            bad = ms_ckpt_extra_uint(&h, "early_stop", 0, 1, &es, err, sizeof err) < 0;
        if (!bad)
            bad = ms_ckpt_extra_uint(&h, "run", 0, 6, &rn, err, sizeof err) < 0;
        if (bad) {
            fprintf(stderr, "steeropt: --resume %s: %s\n", c.resume_dir, err);
            return 1;
        }
        penalty = !strcmp(fit, "penalty");
        early = (int)es;
        run = (unsigned)rn;
    } else if (run) {
        /* the preset first, then the command line again over it: explicit flags override it */
        common_opts c2;
        common_defaults(&c2);
        apply_preset(&c2.set, &presets[run - 1]);
        (void)parse_cmdline(argc, argv, "turn", turn_help, opts, ARRAY_LEN(opts), &c2, NULL);
        c.set = c2.set;
        if (!bias_given)
            b1 = presets[run - 1].b1;
    }
    const ms_turn_fitness kind = penalty ? MS_TURN_FIT_PENALTY : MS_TURN_FIT_BIASED;
    turn_app ta;
    ms_turn_opts to;
    ms_turn_opts_default(&to);
    to.early_stop = early != 0;
    if (setup_vehicle(&c))
        return USAGE_ERR;
    if (!ms_prob_turn_init(&ta.t, c.vehicle, &to, kind, b1))
        return need_4_axles();
    ta.preset = run;
    ms_ga_problem p;
    ms_prob_turn_problem(&ta.t, &p);
    app a;
    if (app_init(&a, "turn", &c, &p, ms_turn_gene_name, turn_report, &ta))
        return 1;
    a.files[0] = "best.cfg";
    a.files[1] = "turn.svg";
    a.files[2] = "turn.csv";
    add_extra(&a, "run", "%u", run);
    add_extra(&a, "bias", "%.17g", b1);
    add_extra(&a, "fitness", "%s", kind == MS_TURN_FIT_PENALTY ? "penalty" : "biased");
    add_extra(&a, "early_stop", "%d", early);
    if (kind == MS_TURN_FIT_PENALTY && !c.resume_dir)
        c.set.use_avg_target = c.set.use_best_target = false; /* eq. 4.6 is positive: the J targets do not apply */
    char dflt[64];
    snprintf(dflt, sizeof dflt, "build/steeropt-turn%s%.0u", run ? "-run" : "", run);
    return run_ga(&a, &c, dflt);
}

