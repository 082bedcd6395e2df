/* steeropt_dlc.c - `steeropt dlc`: tune eq. 5.1 until the vehicle passes the
 * NATO double lane change (METHOD.md 5) with given maximum angles; the
 * report and the files of the best individual, the refinement (--polish). */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ms_atomic_file.h"
#include "ms_cfgfile.h"
#include "ms_dlc.h"
#include "ms_lane_estimate.h"
#include "ms_plots.h"
#include "ms_prob_dlc.h"
#include "ms_report.h"
#include "ms_steercfg.h"
#include "ms_trace.h"
#include "steeropt.h"

/* 2 * n_axles maximum angles (deg, thesis signs) by the policy of sim/ms_steercfg.h. */
static int parse_angles(const char *opt, const char *s, unsigned n_axles, int32_t *mdeg)
{
    char err[600];
    (void)opt;
    if (ms_steercfg_parse_deg(s, n_axles, mdeg, err, sizeof err) != 0) {
        fprintf(stderr, "steeropt: %s\n", err);
        return USAGE_ERR;
    }
    return 0;
}

typedef struct {
    ms_prob_dlc d;
    unsigned polish; /* --polish N: Nelder-Mead lane changes after the GA (0 = off) */
    const char *vehicle_path; /* --vehicle FILE (NULL: the built-in 8x8), for the replay line */
} dlc_app;

/* The 2 * n_axles angles (mdeg) as degrees with `fmt` ("%.3f" or "%g"), comma-separated, into buf. */
static const char *angles_text(char *buf, size_t n, const int32_t *mdeg, unsigned n_axles, const char *fmt)
{
    size_t used = 0;
    buf[0] = '\0';
    for (unsigned k = 0; k < 2u * n_axles && used < n; k++) {
        if (k)
            buf[used++] = ',';
        if (used >= n)
            break;
        const int w = snprintf(buf + used, n - used, fmt, mdeg[k] / 1000.0);
        if (w < 0)
            break;
        used += (size_t)w;
    }
    if (used >= n)
        buf[n - 1] = '\0';
    return buf;
}

/* The shortest decimal form of v that reads back as exactly v (a checkpoint value a human can read). */
static const char *shortest_g(char *buf, size_t n, double v)
{
    for (int dec = 0; dec <= 9; dec++) {
        snprintf(buf, n, "%.*f", dec, v);
        if (strtod(buf, NULL) == v)
            return buf;
    }
    snprintf(buf, n, "%.17g", v);
    return buf;
}

/* Write the eq. 5.1 parameters (8 values, `decimals` decimals) with a comment line to path (temp + rename). */
static int write_params_file(const char *path, const char *comment, const double *v, int decimals)
{
    ms_atomic_file af; /* temp + fsync + rename: a reader never sees half a file */
    if (ms_atomic_open(&af, path))
        return -1;
    fprintf(af.f, "# %s\n", comment);
    for (int k = 0; k < MS_LANE_N_PARAMS; k++)
        fprintf(af.f, "%.*f%s", decimals, v[k], k + 1 < MS_LANE_N_PARAMS ? "," : "\n");
    return ms_atomic_commit(&af) ? -1 : 0;
}

static void print_params(const char *key, const double *v, int decimals)
{
    printf("%s=", key);
    for (int k = 0; k < MS_LANE_N_PARAMS; k++)
        printf("%.*f%s", decimals, v[k], k + 1 < MS_LANE_N_PARAMS ? "," : "\n");
}

static int dlc_report(app *a, const ms_ga *ga, const char *dir)
{
    dlc_app *da = a->ctx;
    const double *ga_best = ms_ga_genes(ga, 0);
    const double ga_cost = -ga->res[0].fitness;
    ms_lane_params lp;
    double arr[MS_LANE_N_PARAMS];
    ms_prob_dlc_params(&da->d, ga_best, &lp);
    ms_lane_params_to_array(&lp, arr);
    /* Passed means the parameters as printed and saved pass when replayed (ms_prob_dlc_conclude): a GA
     * pass is replayed first.  The GA (the thesis's, on its 0.01 grid, reset mutation) has no small
     * steps; the pass region of the open loop is thinner than its grid.  A run it ends without a clean
     * pass goes on from its best with the bounded Nelder-Mead refinement, which also ends at the first
     * clean pass of its replay (docs/optimiser.md). */
    ms_dlc_replay rep;
    bool refined_b;
    const unsigned pe = ms_prob_dlc_conclude(&da->d, ga_best, ga->res[0].fitness, da->polish, &rep, &refined_b);
    const int refined = refined_b ? 1 : 0;
    /* the GA's best as printed, replayed: only when the GA called it a clean pass */
    int ga_passed = 0;
    double ga_clear = -1e6;
    if (ga->res[0].fitness >= 0.0) {
        ms_dlc_replay ga_rep;
        if (refined)
            (void)ms_prob_dlc_replay(&da->d, ga_best, MS_DLC_GRID_DECIMALS, NULL, &ga_rep);
        else
            ga_rep = rep;
        ga_passed = ga_rep.status == MS_DLC_OK && ga_rep.res.passed;
        if (ga_rep.res.cost.have_clearance)
            ga_clear = ga_rep.res.cost.min_clearance_mm;
    }
    printf("ga_cost_mm=%.3f\nga_passed=%d\n", ga_cost, ga_passed);
    print_params("ga_best_params", arr, 2);
    if (ga_passed && da->d.margin_mm > 0.0)
        printf("ga_min_clearance_mm=%.1f\n", ga_clear);
    double final_genes[MS_DLC_GENES_MAX];
    memcpy(final_genes, rep.genes, da->d.n_genes * sizeof final_genes[0]);
    int rc = 0;
    char path[PATH_CAP], err[256];
    if (refined) {
        const double pc = rep.res.cost_mm; /* of the part simulated when the run broke off */
        ms_lane_params pl;
        ms_prob_dlc_params(&da->d, final_genes, &pl);
        double pa[MS_LANE_N_PARAMS];
        ms_lane_params_to_array(&pl, pa);
        printf("polish_evaluations=%u\npolished_cost_mm=%.3f\npolished_passed=%d\n", pe, pc, rep.passed ? 1 : 0);
        print_params("polished_params", pa, 6);
        if (path_in(path, sizeof path, dir, "polished_params.txt"))
            return -1;
        char cm[160];
        snprintf(cm, sizeof cm, "eq. 5.1 parameters a1,b1,c1,d1,a2,b2,c2,d2 after the refinement (steersim dlc "
                                "--params); cost %.3f mm", pc);
        if (write_params_file(path, cm, pa, 6))
            rc = -1;
        printf("polished_params_file=%s\n", path);
    }
    const int dec = refined ? MS_DLC_POLISH_DECIMALS : MS_DLC_GRID_DECIMALS;
    ms_prob_dlc_params(&da->d, final_genes, &lp);
    ms_lane_params_to_array(&lp, arr);
    printf("refined=%d\n", refined);
    print_params("best_params", arr, dec);
    printf("b1_mode=%s\nb1_s=%.*f\n", da->d.free_b1 ? "free" : "fixed", dec, lp.b1);
    char atext[2 * MS_MAX_AXLES * 24];
    angles_text(atext, sizeof atext, da->d.angles_mdeg, da->d.vp->n_axles, "%g");
    char speed_opt[48] = "";   /* the default 80 km/h needs none */
    if (fabs(da->d.opts.speed_mps * 3.6 - 80.0) > 1e-9)
        snprintf(speed_opt, sizeof speed_opt, " --speed %.17g", da->d.opts.speed_mps * 3.6);
    /* the vehicle file too: without it steersim runs the built-in 8x8 */
    printf("replay=steersim dlc%s%s --angles %s --params %.*f,%.*f,%.*f,%.*f,%.*f,%.*f,%.*f,%.*f%s%s\n",
           da->vehicle_path ? " --vehicle " : "", da->vehicle_path ? da->vehicle_path : "", atext, dec, arr[0], dec, arr[1], dec, arr[2], dec, arr[3], dec, arr[4], dec, arr[5], dec, arr[6],
           dec, arr[7], da->d.opts.lane_basis == MS_DLC_BASIS_TRACK ? " --lane-basis track" : "", speed_opt);

    /* the final parameters' lane-change report, as steersim dlc prints it (cost=, passed=, ...) */
    const size_t cap = (size_t)(da->d.opts.duration_s / 0.01) + 8u;
    ms_trace_sample *buf = malloc(cap * sizeof *buf);
    if (!buf)
        return -1;
    ms_trace tr;
    ms_trace_init(&tr, buf, cap, 0.01, da->d.vp->n_axles);
    ms_dlc_replay shown; /* the verdict's run again, with its trace: the whole run of the saved genes */
    (void)ms_prob_dlc_replay(&da->d, final_genes, dec, &tr, &shown);
    const ms_dlc_result r = shown.res;
    printf("dlc_status=%s\ncost_mm=%.3f\n", ms_dlc_status_name(shown.status), r.cost_mm);
    ms_dlc_opts ro = da->d.opts;
    ro.stop_after_course = false; /* the report shows the whole run */
    ms_report_dlc(stdout, &ro, &lp, &r);
    printf("\n");
    if (path_in(path, sizeof path, dir, "best_params.txt")) {
        free(buf);
        return -1;
    }
    if (write_params_file(path, "eq. 5.1 parameters a1,b1,c1,d1,a2,b2,c2,d2 (steersim dlc --params)", arr, dec))
        rc = -1;
    printf("best_params_file=%s\n", path);
    if (path_in(path, sizeof path, dir, "dlc.svg")) {
        free(buf);
        return -1;
    }
    if (ms_plot_dlc_svg(path, &tr, &r, da->d.vp, "best individual: double lane change", err, sizeof err)) {
        fprintf(stderr, "steeropt: %s: %s\n", path, err);
        rc = -1;
    }
    printf("dlc_svg=%s\n", path);
    printf("\nlane change at %.0f km/h: cost %.1f mm (%s%s), b1 %.2f s (CoG at the course at %.2f s), min "
           "clearance %.1f mm, max steering %.1f %%, max lat. acc. %.3f g, min Fz %.0f N%s\n"
           "plots: %s/fitness.svg %s/dlc.svg\n",
           da->d.opts.speed_mps * 3.6, r.cost_mm, r.passed ? "clean pass" : "not clean",
           refined ? ", after the refinement" : "", lp.b1, r.course_entry_t_s,
           r.cost.have_clearance ? r.cost.min_clearance_mm : NAN, r.max_steer_pct, r.max_lat_acc_g, r.min_fz_n,
           r.lift_off ? " (lift-off)" : "", dir, dir);
    free(buf);
    return rc;
}

/* "LO,HI" for --b1-range: both in [0.5, 10] s, LO <= HI. */
static int parse_b1_range(const char *opt, const char *s, double *lo, double *hi)
{
    char buf[128];
    if (!s || strlen(s) >= sizeof buf || !strchr(s, ','))
        return ms_cli_bad_value("steeropt", opt, s, "LO,HI with 0.5 <= LO <= HI <= 10 (s)");
    strcpy(buf, s);
    char *comma = strchr(buf, ',');
    *comma = '\0';
    double l, h;
    if (parse_f(opt, buf, 0.5, 10.0, &l) || parse_f(opt, comma + 1, 0.5, 10.0, &h))
        return USAGE_ERR;
    if (l > h)
        return ms_cli_bad_value("steeropt", opt, s, "LO <= HI");
    *lo = l;
    *hi = h;
    return 0;
}

/* --angles / --config as given (the last one wins): read once the vehicle, so its axle count, is known. */
typedef struct {
    const char *text;
    int is_config;
} angles_arg;

static int opt_angles(const char *prog, const char *opt, const char *val, void *dst)
{
    (void)prog;
    (void)opt;
    angles_arg *aa = dst;
    aa->text = val;
    aa->is_config = 0;
    return 0;
}

static int opt_config(const char *prog, const char *opt, const char *val, void *dst)
{
    (void)prog;
    angles_arg *aa = dst;
    if (!val) {
        fprintf(stderr, "steeropt: %s: missing value\n", opt);
        return USAGE_ERR;
    }
    aa->text = val;
    aa->is_config = 1;
    return 0;
}

/* The maximum angles for vp: --angles (2n values), --config original (4 axles: METHOD.md 1.1) or
 * FILE (a steeropt best.cfg of n axles), or the lane-change study's default (4 axles only: no guessed
 * angles for another vehicle).  0, or USAGE_ERR after a message. */
static int resolve_angles(const angles_arg *aa, const ms_vehicle_params *vp, const char *vehicle_path,
                          int32_t *mdeg)
{
    const unsigned n = vp->n_axles;
    if (!aa->text) {
        if (n == 4) {
            memcpy(mdeg, ms_dlc_default_angles_mdeg, 8 * sizeof *mdeg);
            return 0;
        }
        fprintf(stderr, "steeropt dlc: --vehicle %s has %u axles: give its maximum angles with --angles "
                        "L1,..,L%u,R1,..,R%u (%u values, deg, thesis signs) or --config FILE (a best.cfg of "
                        "%u axles); the default angles are the 4-axle reference's only\n",
                vehicle_path ? vehicle_path : "?", n, n, n, 2 * n, n);
        return USAGE_ERR;
    }
    if (!aa->is_config)
        return parse_angles("--angles", aa->text, n, mdeg);
    if (!strcmp(aa->text, "original")) {
        if (n != 4) {
            fprintf(stderr, "steeropt dlc: --config original: the thesis's angles (METHOD.md 1.1) are for 4 "
                            "axles, the vehicle has %u (allowed: --config FILE or --angles with %u values)\n",
                    n, 2 * n);
            return USAGE_ERR;
        }
        memcpy(mdeg, ms_maxangles_original.thesis_mdeg, 8 * sizeof *mdeg);
        return 0;
    }
    char err[800];
    if (ms_steercfg_from_args(NULL, aa->text, n, NULL, mdeg, err, sizeof err) != 0) {
        fprintf(stderr, "steeropt: %s\n", err);
        return USAGE_ERR;
    }
    return 0;
}

static int opt_b1_range(const char *prog, const char *opt, const char *val, void *dst)
{
    (void)prog;
    double *range = dst;
    return parse_b1_range(opt, val, &range[0], &range[1]);
}

static const char dlc_help[] =
    "usage: steeropt dlc [--angles L1,..,Rn | --config original|FILE] [options]\n"
    "Tune eq. 5.1 until the vehicle passes the NATO double lane change at 80 km/h (--speed) cleanly (the run\n"
    "ends at the first clean pass, cost 0) with the given maximum angles (default: the thesis's\n"
    "lane-change angles L1 29, R1 26.5, L2 16, R2 13.6 deg; a vehicle of another axle count, 2 .. 6,\n"
    "needs its own).  Fitness = -cost (mm).  8 genes: b1 is free in a range around the time the CoG\n"
    "reaches the course (METHOD.md 5).\n"
    "  --angles L1,..,Rn    the vehicle's 2n maximum angles (deg, thesis signs)\n"
    "  --config original|FILE  maximum angles from METHOD.md 1.1 (4 axles) or a steeropt best.cfg\n"
    "  --b1 S               fix the first-peak time instead (7 genes; the thesis's literal setting\n"
    "                       is 3.25 s); the construction rules of d1, b2, d2 are relative to it\n"
    "  --b1-range LO,HI     the free b1's range (default: course entry - 0.5 s .. + 1.5 s,\n"
    "                       1.39,3.39 at 80 km/h and 42 m; allowed 0.5 .. 10)\n"
    "  --free-b1            accepted for older scripts: b1 is free by default\n"
    "  --lane-basis NAME    width (default: B of the lane widths is the vehicle's overall width,\n"
    "                       as the standard sizes them) or track (B = the widest track, the\n"
    "                       thesis code's; not the standard's)\n"
    "Beyond the thesis (docs/optimiser.md, lane-change study):\n"
    "  --gene-ranges NAME   thesis (default: a U(3, 4.2), c-a U(0, 1), d1-b1 U(0.15, 0.95),\n"
    "                       b2-d1 U(1.25, 1.75), d2-b2 U(0.4, 1.0)) or wide (a U(1.5, 8),\n"
    "                       c-a U(-1, 2), d1-b1 U(0.15, 1.5), b2-d1 U(0.5, 2.5), d2-b2 U(0.2, 1.5))\n"
    "  --polish N           when the GA ends without a clean pass: at most N Nelder-Mead lane\n"
    "                       changes from its best, off the 0.01 grid, until the first clean pass\n"
    "                       (polished_params=, polished_params.txt; default 5000; 0 = the GA alone)\n"
    "  --speed KMH          the lane change's speed (default 80, the thesis's; allowed 20 .. 120)\n"
    "  --start-from-model   the first population around eq. 5.1 estimated from the vehicle and the\n"
    "                       course (steersim dlc --params auto; est_* lines; docs/maneuvers.md)\n"
    "  --margin MM          the refinement's pass also needs every corner at least MM inside its\n"
    "                       lane (min_clearance_mm >= MM; default 0 = the thesis's clean pass)\n";

int cmd_dlc(int argc, char **argv)
{
    common_opts c;
    common_defaults(&c);
    /* lane-change GA settings of METHOD.md 5 */
    c.set.use_avg_target = false;
    c.set.use_best_target = true;
    c.set.best_target = 0.0;
    int32_t mdeg[2 * MS_MAX_AXLES] = {0};
    angles_arg aa = {NULL, 0};
    double b1 = MS_LANE_B1_FIXED_S;
    int lane_track = 0;
    int free_b1_flag = 0, wide = 0, b1_given = 0, range_given = 0, from_model = 0;
    uint64_t polish = MS_DLC_POLISH_DEFAULT;
    double margin = 0.0, speed_kmh = 80.0;
    double b1_range[2] = {0.0, 0.0};
    const ms_opt opts[] = {
        {.name = "--b1", .kind = MS_OPT_DOUBLE, .dst = &b1, .lo = 0.5, .hi = 10.0, .flags = SO_PROBLEM,
         .given = &b1_given},
        {.name = "--polish", .kind = MS_OPT_U64, .dst = &polish, .ulo = 0, .uhi = 10000000, .flags = SO_PROBLEM},
        {.name = "--margin", .kind = MS_OPT_DOUBLE, .dst = &margin, .lo = 0.0, .hi = 1000.0, .flags = SO_PROBLEM},
        {.name = "--free-b1", .kind = MS_OPT_FLAG, .dst = &free_b1_flag, .flags = SO_PROBLEM},
        {.name = "--start-from-model", .kind = MS_OPT_FLAG, .dst = &from_model, .flags = SO_PROBLEM},
        {.name = "--speed", .kind = MS_OPT_DOUBLE, .dst = &speed_kmh, .lo = 20.0, .hi = 120.0,
         .allowed = "20 .. 120 km/h", .flags = SO_PROBLEM},
        {.name = "--b1-range", .kind = MS_OPT_CUSTOM, .dst = b1_range, .parse = opt_b1_range, .flags = SO_PROBLEM,
         .given = &range_given},
        {.name = "--gene-ranges", .kind = MS_OPT_CHOICE, .dst = &wide, .allowed = "thesis, wide", .flags = SO_PROBLEM},
        {.name = "--lane-basis", .kind = MS_OPT_CHOICE, .dst = &lane_track, .allowed = "width, track", .flags = SO_PROBLEM},
        {.name = "--angles", .kind = MS_OPT_CUSTOM, .dst = &aa, .parse = opt_angles, .flags = SO_PROBLEM},
        {.name = "--config", .kind = MS_OPT_CUSTOM, .dst = &aa, .parse = opt_config, .flags = SO_PROBLEM},
    };
    ms_ckpt_header h;
    const int r = parse_cmdline(argc, argv, "dlc", dlc_help, opts, ARRAY_LEN(opts), &c, &h);
    if (r)
        return r == PARSED_HELP ? 0 : r;
    if (b1_given && from_model) {
        fprintf(stderr, "steeropt dlc: --start-from-model estimates b1; it cannot be combined with --b1\n");
        return USAGE_ERR;
    }
    if (b1_given && (free_b1_flag || range_given)) {
        fprintf(stderr, "steeropt dlc: --b1 fixes b1; it cannot be combined with %s\n",
                free_b1_flag ? "--free-b1" : "--b1-range");
        return USAGE_ERR;
    }
    int free_b1 = !b1_given;
    if (c.resume_dir) {
        /* the problem's settings from the checkpoint, each range-checked: never guessed */
        char err[300] = "";
        const char *s;   /* angles_deg is read with the vehicle (below) */
        uint64_t fb = 0;   /* absent in checkpoints of a fixed b1 written before b1 became free by default */
        if (ms_ckpt_extra_uint(&h, "free_b1", 0, 1, &fb, err, sizeof err) < 0) {
            fprintf(stderr, "steeropt: --resume %s: %s\n", c.resume_dir, err);
            return 1;
        }
        free_b1 = fb != 0;
        if (!free_b1 && ms_ckpt_extra_number(&h, "b1", 0.5, 10.0, &b1, err, sizeof err) != 0) {
            fprintf(stderr, "steeropt: --resume %s: %s\n", c.resume_dir, err[0] ? err : "checkpoint lacks extra b1");
            return 1;
        }
        if ((s = ms_ckpt_extra(&h, "lane_basis"))) {
            if (strcmp(s, "width") && strcmp(s, "track")) {
                fprintf(stderr, "steeropt: checkpoint lane_basis '%s' (allowed: width, track; the body basis "
                                "of older versions is gone)\n", s);
                return 1;
            }
            lane_track = !strcmp(s, "track");
        }
        if ((s = ms_ckpt_extra(&h, "b1_range"))) {
            if (parse_b1_range("checkpoint b1_range", s, &b1_range[0], &b1_range[1]))
                return 1;
            range_given = 1;
        }
        if ((s = ms_ckpt_extra(&h, "gene_ranges"))) {
            if (strcmp(s, "thesis") && strcmp(s, "wide")) {
                fprintf(stderr, "steeropt: checkpoint gene_ranges '%s' (allowed: thesis, wide)\n", s);
                return 1;
            }
            wide = !strcmp(s, "wide");
        }
        /* absent (checkpoints written before the refinement was on by default): no refinement, no margin */
        polish = 0;
        uint64_t pol = 0;
        if (ms_ckpt_extra_uint(&h, "polish", 0, 10000000, &pol, err, sizeof err) < 0 ||
            ms_ckpt_extra_number(&h, "margin_mm", 0.0, 1000.0, &margin, err, sizeof err) < 0) {
            fprintf(stderr, "steeropt: --resume %s: %s\n", c.resume_dir, err);
            return 1;
        }
        polish = pol;
        uint64_t fm = 0;   /* absent: the construction rule's population */
        if (ms_ckpt_extra_uint(&h, "start_from_model", 0, 1, &fm, err, sizeof err) < 0) {
            fprintf(stderr, "steeropt: --resume %s: %s\n", c.resume_dir, err);
            return 1;
        }
        from_model = fm != 0;
        speed_kmh = 80.0;   /* absent: checkpoints written before --speed, all at 80 km/h */
        if (ms_ckpt_extra_number(&h, "speed_kmh", 20.0, 120.0, &speed_kmh, err, sizeof err) < 0) {
            fprintf(stderr, "steeropt: --resume %s: %s\n", c.resume_dir, err);
            return 1;
        }
    }
    dlc_app da;
    ms_dlc_opts o;
    ms_dlc_opts_default(&o);
    o.stop_after_course = true; /* the cost is complete once every corner has left the course */
    o.speed_mps = speed_kmh / 3.6;
    o.lane_basis = lane_track ? MS_DLC_BASIS_TRACK : MS_DLC_BASIS_WIDTH;
    if (free_b1 && !range_given)
        ms_prob_dlc_b1_range(&o, &b1_range[0], &b1_range[1]);
    c.any_axles = 1;   /* the lane change runs on any axle count; the angles say how many */
    if (setup_vehicle(&c))
        return USAGE_ERR;
    if (c.resume_dir) {
        const char *s = ms_ckpt_extra(&h, "angles_deg");
        if (!s || parse_angles("checkpoint angles_deg", s, c.vehicle->n_axles, mdeg))
            return 1;
    } else if (resolve_angles(&aa, c.vehicle, c.vehicle_path, mdeg)) {
        return USAGE_ERR;
    }
    const ms_dlc_ranges ranges = wide ? ms_dlc_ranges_wide() : ms_dlc_ranges_thesis();
    if (!ms_prob_dlc_init_ex(&da.d, c.vehicle, &o, mdeg, b1, free_b1 != 0, b1_range[0], b1_range[1], &ranges))
        return need_4_axles();
    /* the steering configuration is checked before the GA: with a refused one every
     * evaluation would fail and the run report a meaningless best */
    {
        ms_steer_cfg cfg;
        ms_cfg_result cres;
        if (ms_steercfg_for_vehicle(c.vehicle, mdeg, &cfg, &cres) != MS_CFG_OK) {
            char why[400];
            ms_steercfg_error_text(&cfg, &cres, why, sizeof why);
            char at[2 * MS_MAX_AXLES * 24];
            fprintf(stderr, "steeropt dlc: the maximum angles %s are not a valid steering configuration: %s\n",
                    angles_text(at, sizeof at, mdeg, c.vehicle->n_axles, "%.3f"), why);
            return USAGE_ERR;
        }
    }
    if (from_model) {
        /* eq. 5.1 from the vehicle and the course: the first population around it (on --resume the
         * same estimate again, for the gene bounds it widened) */
        ms_lane_estimate est;
        const char *why = NULL;
        const double t0 = now_s();
        if (ms_lane_estimate_run(c.vehicle, mdeg, &o, true, &est, &why) != 0) {
            fprintf(stderr, "steeropt dlc: --start-from-model: no estimate: %s\n", why);
            return 1;
        }
        if (!ms_prob_dlc_seed(&da.d, &est.lp)) {
            fprintf(stderr, "steeropt dlc: --start-from-model: the estimate is not a valid eq. 5.1 function\n");
            return 1;
        }
        ms_lane_estimate_print(stdout, "est_", &est);
        printf("est_wall_s=%.3f\n", now_s() - t0);
    }
    ms_ga_problem p;
    ms_prob_dlc_problem(&da.d, &p);
    app a;
    if (app_init(&a, "dlc", &c, &p, free_b1 ? ms_dlc_gene_name_free_b1 : ms_dlc_gene_name, dlc_report, &da))
        return 1;
    a.files[0] = "best_params.txt";
    a.files[1] = "dlc.svg";   /* polished_params.txt only when the refinement ran: not listed */
    {
        char at[2 * MS_MAX_AXLES * 24];
        add_extra(&a, "angles_deg", "%s", angles_text(at, sizeof at, mdeg, c.vehicle->n_axles, "%.3f"));
    }
    add_extra(&a, "free_b1", "%d", free_b1 ? 1 : 0);
    char g1[32], g2[32];
    if (free_b1)
        add_extra(&a, "b1_range", "%s,%s", shortest_g(g1, sizeof g1, b1_range[0]),
                  shortest_g(g2, sizeof g2, b1_range[1]));
    else
        add_extra(&a, "b1", "%s", shortest_g(g1, sizeof g1, b1));
    add_extra(&a, "lane_basis", "%s", lane_track ? "track" : "width");
    if (wide)
        add_extra(&a, "gene_ranges", "wide");
    add_extra(&a, "polish", "%" PRIu64, polish);
    add_extra(&a, "margin_mm", "%s", shortest_g(g1, sizeof g1, margin));
    if (from_model)
        add_extra(&a, "start_from_model", "1");
    if (speed_kmh != 80.0)
        add_extra(&a, "speed_kmh", "%s", shortest_g(g1, sizeof g1, speed_kmh));
    da.polish = (unsigned)polish;
    da.vehicle_path = c.vehicle_path;
    da.d.margin_mm = margin;
    return run_ga(&a, &c, "build/steeropt-dlc");
}
