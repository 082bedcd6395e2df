/* steeropt_strategies.c - `steeropt strategies`: the steering core's
 * strategies for the rear axles (sim/ms_aws.h) compared on the NATO double
 * lane change (clearance, yaw-rate overshoot, lift-off) and the steady turn
 * (radius, slip), with one set of maximum angles.
 *
 * Every strategy gets its own lane-change function: the lane-change GA of
 * `steeropt dlc` (the run's GA settings, ending at the first clean pass) and,
 * when it ends without one, the same bounded refinement (--polish).  With
 * --params every strategy drives the one given function instead (the same
 * open-loop input). */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ms_atomic_file.h"
#include "ms_cfgfile.h"
#include "ms_aws.h"
#include "ms_dlc.h"
#include "ms_prob_dlc.h"
#include "ms_steercfg.h"
#include "ms_trace.h"
#include "ms_turn.h"
#include "ms_yawref.h"
#include "steeropt.h"

#define STRAT_MAX 8

typedef struct {
    char names[STRAT_MAX][16];
    int n;
} strat_list;

/* --strategies LIST: 1 .. STRAT_MAX distinct names of sim/ms_aws.h. */
static int opt_strategies(const char *prog, const char *opt, const char *val, void *dst)
{
    strat_list *l = dst;
    char buf[256], allowed[160];
    snprintf(allowed, sizeof allowed, "a comma-separated list of distinct strategies: %s", ms_aws_preset_names());
    if (!val || strlen(val) >= sizeof buf)
        return ms_cli_bad_value(prog, opt, val ? val : "", allowed);
    strcpy(buf, val);
    l->n = 0;
    char *save = NULL;
    for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        ms_steer_params p = ms_steer_params_default;
        if (l->n >= STRAT_MAX || ms_aws_preset(tok, &p) != 0)
            return ms_cli_bad_value(prog, opt, val, allowed);
        for (int k = 0; k < l->n; k++)
            if (!strcmp(l->names[k], tok))
                return ms_cli_bad_value(prog, opt, val, allowed);
        snprintf(l->names[l->n++], sizeof l->names[0], "%s", tok);
    }
    return l->n ? 0 : ms_cli_bad_value(prog, opt, val, allowed);
}

typedef struct {
    ms_lane_params lp;
    int lp_given;
} params_opt;

/* --params a1,b1,c1,d1,a2,b2,c2,d2: one lane-change function for every strategy. */
static int opt_params(const char *prog, const char *opt, const char *val, void *dst)
{
    params_opt *po = dst;
    double p[MS_LANE_N_PARAMS + 1];
    ms_lane_check why;
    if (ms_cli_numbers(val, p, MS_LANE_N_PARAMS + 1) != MS_LANE_N_PARAMS)
        return ms_cli_bad_value(prog, opt, val, "8 comma-separated numbers a1,b1,c1,d1,a2,b2,c2,d2");
    ms_lane_params_from_array(&po->lp, p);
    if (!ms_lane_params_validate(&po->lp, false, &why)) {
        char allowed[200];
        snprintf(allowed, sizeof allowed, "%s: %s", ms_lane_param_name(why.param), why.rule);
        return ms_cli_bad_value(prog, opt, val, allowed);
    }
    po->lp_given = 1;
    return 0;
}

/* One strategy's figures. */
typedef struct {
    ms_steer_params par;
    double genes[MS_DLC_GENES_MAX];
    ms_lane_params lp;
    uint64_t ga_evals;
    unsigned polish_evals;
    int refined;
    ms_dlc_result dlc;
    ms_yaw_overshoot yaw;
    int yaw_ok;
    ms_turn_result turn;
    int turn_ok;
} strat_fig;

typedef struct {
    common_opts c;
    strat_list sl;
    params_opt po;
    int32_t mdeg[8];
    uint64_t polish;
    double turn_kmh;
    ms_ga_pool pool;
    strat_fig f[STRAT_MAX];
} strat_run;

/* "fade-low" -> "fade_low" (key=value names). */
static void key_of(const char *name, char *buf, size_t n)
{
    snprintf(buf, n, "%s", name);
    for (char *p = buf; *p; p++)
        if (*p == '-')
            *p = '_';
}

/* The lane change and the turn of strategy k; 0 or 1. */
static int run_strategy(strat_run *s, int k)
{
    strat_fig *f = &s->f[k];
    f->par = ms_steer_params_default;
    (void)ms_aws_preset(s->sl.names[k], &f->par);
    ms_dlc_opts o;
    ms_dlc_opts_default(&o);
    o.steer_params = &f->par;
    ms_prob_dlc d;
    double blo, bhi;
    ms_prob_dlc_b1_range(&o, &blo, &bhi);
    if (!ms_prob_dlc_init_ex(&d, s->c.vehicle, &o, s->mdeg, MS_LANE_B1_FIXED_S, true, blo, bhi, NULL))
        return need_4_axles();
    if (s->po.lp_given) {
        f->lp = s->po.lp;
    } else {
        d.opts.stop_after_course = true;   /* the cost is complete once every corner has left the course */
        ms_ga_problem p;
        ms_prob_dlc_problem(&d, &p);
        ms_ga_settings set = s->c.set;
        quiet_run run;
        if (run_quiet(&set, &p, &s->pool, &run))
            return 1;
        f->ga_evals = run.evaluations;
        /* a pass is the replay's of the parameters as strategies.csv holds them (ms_prob_dlc_conclude) */
        ms_dlc_replay rep;
        bool refined;
        f->polish_evals = ms_prob_dlc_conclude(&d, run.genes, run.best.fitness, (unsigned)s->polish, &rep, &refined);
        f->refined = refined;
        memcpy(f->genes, rep.genes, sizeof f->genes);
        ms_prob_dlc_params(&d, f->genes, &f->lp);
    }
    /* the whole run, recorded for the yaw-rate reference */
    const size_t cap = (size_t)(o.duration_s / 0.01) + 8u;
    ms_trace_sample *buf = malloc(cap * sizeof *buf);
    if (!buf)
        return 1;
    ms_trace tr;
    ms_trace_init(&tr, buf, cap, 0.01, 4);
    (void)ms_dlc_run_local(s->c.vehicle, &o, &f->lp, s->mdeg, &tr, &f->dlc);
    f->yaw_ok = ms_yaw_overshoot_of(s->c.vehicle, &tr, &f->yaw) == 0;
    free(buf);
    ms_turn_opts to;
    ms_turn_opts_default(&to);
    to.speed_mps = s->turn_kmh / 3.6;
    to.steer_params = &f->par;
    f->turn_ok = ms_turn_run_local(s->c.vehicle, &to, s->mdeg, NULL, &f->turn) == MS_TURN_OK;
    if (!s->c.quiet)
        fprintf(stderr, "%s: lane change cost %.1f mm (%s), turn radius %.1f mm\n", s->sl.names[k],
                f->dlc.cost_mm, f->dlc.passed ? "clean pass" : "not clean", f->turn.radius_mm);
    return 0;
}

static double clearance(const strat_fig *f)
{
    return f->dlc.cost.have_clearance ? f->dlc.cost.min_clearance_mm : NAN;
}

/* strategies.csv (temp + rename): one row per strategy. */
static int write_csv(const strat_run *s, const char *path)
{
    ms_atomic_file af;
    if (ms_atomic_open(&af, path) != 0)
        return 1;
    fprintf(af.f, "strategy,dlc_passed,dlc_cost_mm,min_clearance_mm,max_yaw_rate_dps,ss_yaw_rate_dps,"
                  "yaw_overshoot_pct,lift_off,min_fz_n,lift_off_total_s,max_lat_acc_g,max_rear_steer_deg,"
                  "turn_radius_mm,turn_max_slip_deg,turn_steady,a1,b1,c1,d1,a2,b2,c2,d2\n");
    for (int k = 0; k < s->sl.n; k++) {
        const strat_fig *f = &s->f[k];
        double a[MS_LANE_N_PARAMS];
        ms_lane_params_to_array(&f->lp, a);
        fprintf(af.f, "%s,%d,%.3f,%.1f,%.3f,%.3f,%.1f,%d,%.1f,%.3f,%.4f,%.4f,%.3f,%.4f,%d", s->sl.names[k],
                f->dlc.passed, f->dlc.cost_mm, clearance(f), f->dlc.max_yaw_rate_dps, f->yaw.ref_peak_dps,
                f->yaw_ok ? f->yaw.overshoot_pct : NAN, f->dlc.lift_off, f->dlc.min_fz_n, f->dlc.lift_off_total_s,
                f->dlc.max_lat_acc_g, f->dlc.max_rear_steer_deg, f->turn_ok ? f->turn.radius_mm : NAN,
                f->turn_ok ? f->turn.max_slip_deg : NAN, f->turn_ok && f->turn.steady);
        for (int i = 0; i < MS_LANE_N_PARAMS; i++)
            fprintf(af.f, ",%.6f", a[i]);
        fputc('\n', af.f);
    }
    return ms_atomic_commit(&af) ? 1 : 0;
}

static const char strategies_help[] =
    "usage: steeropt strategies [--strategies LIST] [--angles L1,..,R4 | --config original|FILE] [options]\n"
    "Compare the steering core's strategies for the rear axles (sim/ms_aws.h; the steerd, steerplant\n"
    "and ECU strategy) with one set of maximum angles (default: the lane-change study's) on the NATO\n"
    "double lane change at 80 km/h (clean pass, min clearance, yaw-rate overshoot against the\n"
    "bicycle model's steady state, lift-off) and the steady turn (radius, slip).  Every strategy\n"
    "gets its own lane-change function: the lane-change GA of `steeropt dlc` with the GA settings\n"
    "below (it ends at the first clean pass), then, without one, the refinement.\n"
    "  --strategies LIST    default fade,fade-low,fade-high,phase,locked\n"
    "  --angles L1,..,R4    maximum angles (deg, thesis signs)\n"
    "  --config original|FILE  maximum angles from METHOD.md 1.1 or a steeropt best.cfg\n"
    "  --params P           no GA: every strategy drives this one eq. 5.1 function\n"
    "                       (a1,b1,c1,d1,a2,b2,c2,d2; the same open-loop input)\n"
    "  --polish N           refinement budget per strategy (lane changes; default 5000; 0 = off)\n"
    "  --turn-speed KMH     the steady turn's speed (default 10; allowed 1.8 .. 60)\n"
    "Files in --out DIR (default build/steeropt-strategies): strategies.csv.  --resume is not\n"
    "supported here.\n";

static strat_run g_run;   /* large (per-strategy figures): one per process */

int cmd_strategies(int argc, char **argv)
{
    strat_run *s = &g_run;
    memset(s, 0, sizeof *s);
    common_defaults(&s->c);
    /* the lane-change GA settings of METHOD.md 5, as steeropt dlc */
    s->c.set.use_avg_target = false;
    s->c.set.use_best_target = true;
    s->c.set.best_target = 0.0;
    memcpy(s->mdeg, ms_dlc_default_angles_mdeg, sizeof s->mdeg);
    s->polish = MS_DLC_POLISH_DEFAULT;
    s->turn_kmh = 10.0;
    const ms_opt opts[] = {
        {.name = "--strategies", .kind = MS_OPT_CUSTOM, .dst = &s->sl, .parse = opt_strategies},
        {.name = "--angles", .kind = MS_OPT_CUSTOM, .dst = s->mdeg, .parse = so_opt_angles},
        {.name = "--config", .kind = MS_OPT_CUSTOM, .dst = s->mdeg, .parse = so_opt_config},
        {.name = "--params", .kind = MS_OPT_CUSTOM, .dst = &s->po, .parse = opt_params},
        {.name = "--polish", .kind = MS_OPT_U64, .dst = &s->polish, .ulo = 0, .uhi = 10000000},
        {.name = "--turn-speed", .kind = MS_OPT_DOUBLE, .dst = &s->turn_kmh, .lo = 1.8, .hi = 60.0,
         .allowed = "1.8 .. 60 km/h"},
    };
    const int r = parse_cmdline(argc, argv, "strategies", strategies_help, opts, ARRAY_LEN(opts), &s->c, NULL);
    if (r)
        return r == PARSED_HELP ? 0 : r;
    if (s->sl.n == 0) {
        const char *all[] = { "fade", "fade-low", "fade-high", "phase", "locked" };
        for (s->sl.n = 0; s->sl.n < 5; s->sl.n++)
            snprintf(s->sl.names[s->sl.n], sizeof s->sl.names[0], "%s", all[s->sl.n]);
    }
    if (setup_vehicle(&s->c))
        return USAGE_ERR;
    if (s->c.vehicle->n_axles != 4)
        return need_4_axles();
    if (!s->po.lp_given) {
        /* the GA settings against the lane-change problem before any run */
        ms_dlc_opts o;
        ms_dlc_opts_default(&o);
        ms_prob_dlc d;
        double blo, bhi;
        ms_prob_dlc_b1_range(&o, &blo, &bhi);
        if (!ms_prob_dlc_init_ex(&d, s->c.vehicle, &o, s->mdeg, MS_LANE_B1_FIXED_S, true, blo, bhi, NULL))
            return need_4_axles();
        ms_ga_problem p;
        ms_prob_dlc_problem(&d, &p);
        const char *field;
        if (ms_ga_check(&s->c.set, &p, &field) != MS_GA_OK) {
            fprintf(stderr, "steeropt: setting %s is not allowed for the lane-change GA (%u genes)\n", field,
                    p.n_genes);
            return USAGE_ERR;
        }
    }
    const char *dir = s->c.out_dir ? s->c.out_dir : "build/steeropt-strategies";
    ms_outdir od;
    if (open_out_dir(&od, "--out", dir, s->c.quiet))
        return 1;
    const unsigned threads = s->c.threads ? s->c.threads : ms_ga_pool_cores();
    if (ms_ga_pool_start(&s->pool, threads)) {
        ms_outdir_close(&od);
        return 1;
    }
    stop_on_signals();
    int rc = 0;
    const double t0 = now_s();
    for (int k = 0; k < s->sl.n && rc == 0; k++)
        rc = run_strategy(s, k);
    ms_ga_pool_stop(&s->pool);
    if (rc) {
        ms_outdir_close(&od);
        return stop_requested() ? 130 : rc;
    }
    const ms_ga_settings *set = &s->c.set;
    printf("problem=strategies\nsettings=pop %u, max_gen %u, %s, %s, %s, %s, seed %" PRIu64 "\nthreads=%u\n"
           "wall_s=%.3f\n",
           set->pop, set->max_gen, ms_ga_selection_name(set->selection), ms_ga_pairing_name(set->pairing),
           ms_ga_mating_name(set->mating), ms_ga_mutation_name(set->mutation), set->seed, threads, now_s() - t0);
    const int32_t *m = s->mdeg;
    printf("angles_deg=%g,%g,%g,%g,%g,%g,%g,%g\n", m[0] / 1000.0, m[1] / 1000.0, m[2] / 1000.0, m[3] / 1000.0,
           m[4] / 1000.0, m[5] / 1000.0, m[6] / 1000.0, m[7] / 1000.0);
    printf("lane_function=%s\nturn_speed_kmh=%.3f\n", s->po.lp_given ? "given" : "tuned per strategy", s->turn_kmh);
    for (int k = 0; k < s->sl.n; k++) {
        const strat_fig *f = &s->f[k];
        char key[24], desc[300];
        key_of(s->sl.names[k], key, sizeof key);
        ms_aws_describe(&f->par, desc, sizeof desc);
        double a[MS_LANE_N_PARAMS];
        ms_lane_params_to_array(&f->lp, a);
        printf("%s_schedule=%s\n", key, desc);
        if (!s->po.lp_given)
            printf("%s_ga_evaluations=%" PRIu64 "\n%s_polish_evaluations=%u\n%s_refined=%d\n", key, f->ga_evals, key,
                   f->polish_evals, key, f->refined);
        printf("%s_params=%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", key, a[0], a[1], a[2], a[3], a[4], a[5], a[6],
               a[7]);
        printf("%s_dlc_status=%s\n%s_dlc_passed=%d\n%s_dlc_cost_mm=%.3f\n%s_min_clearance_mm=%.1f\n", key,
               ms_dlc_status_name(f->dlc.status), key, f->dlc.passed, key, f->dlc.cost_mm, key, clearance(f));
        printf("%s_max_yaw_rate_dps=%.3f\n%s_ss_yaw_rate_dps=%.3f\n%s_yaw_overshoot_pct=%.1f\n", key,
               f->dlc.max_yaw_rate_dps, key, f->yaw.ref_peak_dps, key, f->yaw_ok ? f->yaw.overshoot_pct : NAN);
        printf("%s_lift_off=%d\n%s_min_fz_n=%.1f\n%s_lift_off_total_s=%.3f\n%s_max_lat_acc_g=%.4f\n"
               "%s_max_rear_steer_deg=%.4f\n",
               key, f->dlc.lift_off, key, f->dlc.min_fz_n, key, f->dlc.lift_off_total_s, key, f->dlc.max_lat_acc_g,
               key, f->dlc.max_rear_steer_deg);
        printf("%s_turn_not_steady=%u\n", key, f->turn.not_steady);
    printf("%s_turn_radius_mm=%.3f\n%s_turn_max_slip_deg=%.4f\n%s_turn_steady=%d\n", key,
               f->turn_ok ? f->turn.radius_mm : NAN, key, f->turn_ok ? f->turn.max_slip_deg : NAN, key,
               f->turn_ok && f->turn.steady);
    }
    char path[PATH_CAP];
    if (path_in(path, sizeof path, dir, "strategies.csv")) {
        ms_outdir_close(&od);
        return 1;
    }
    if (write_csv(s, path)) {
        fprintf(stderr, "steeropt: %s: %s\n", path, ms_atomic_strerror(errno));
        rc = 1;
    }
    printf("strategies_csv=%s\n", path);
    printf("\n%-10s %6s %10s %11s %9s %10s %9s %12s %10s\n", "strategy", "DLC", "cost (mm)", "clear. (mm)",
           "yaw (d/s)", "overshoot", "lift-off", "radius (mm)", "slip (deg)");
    for (int k = 0; k < s->sl.n; k++) {
        const strat_fig *f = &s->f[k];
        printf("%-10s %6s %10.1f %11.1f %9.2f %9.1f%% %9s %12.1f %10.3f\n", s->sl.names[k],
               f->dlc.passed ? "pass" : "fail", f->dlc.cost_mm, clearance(f), f->dlc.max_yaw_rate_dps,
               f->yaw_ok ? f->yaw.overshoot_pct : NAN, f->dlc.lift_off ? "yes" : "no",
               f->turn_ok ? f->turn.radius_mm : NAN, f->turn_ok ? f->turn.max_slip_deg : NAN);
    }
    ms_outdir_close(&od);
    return rc;
}
