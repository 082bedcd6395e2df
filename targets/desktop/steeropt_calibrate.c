/* steeropt_calibrate.c - `steeropt calibrate`: fit the reference vehicle's
 * unknown parameters to the eight published figures of METHOD.md 1.1 and 1.2
 * (the original configuration and run 1 together; GA, then a Nelder-Mead
 * polish). */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ms_atomic_file.h"
#include "ms_prob_calib.h"
#include "ms_report.h"
#include "ms_turn.h"
#include "steeropt.h"

typedef struct {
    ms_prob_calib cal;
    unsigned polish;
} calib_app;

static int calib_report(app *a, const ms_ga *ga, const char *dir)
{
    calib_app *ca = a->ctx;
    double x[MS_CALIB_GENES], f0, f1, cur[MS_CALIB_GENES];
    const double *g = ms_ga_genes(ga, 0);
    memcpy(x, g, sizeof x);
    double fig[MS_CALIB_FIGURES];
    ms_prob_calib_figures(&ca->cal, x, fig, &f0);
    f1 = f0;
    if (ca->polish > 0) {
        f1 = ms_prob_calib_polish(&ca->cal, g, ca->polish, x);
        if (!(f1 > f0)) {
            memcpy(x, g, sizeof x);
            f1 = f0;
        }
    }
    /* the reported figures come from full 50 s turns (the search may use the early stop) */
    ms_turn_opts full = ca->cal.opts;
    full.early_stop = false;
    ms_calib_eval ev, evc;
    ms_prob_calib_current(&ca->cal, cur);
    if (ms_prob_calib_eval(&ca->cal, x, &full, &ev) != MS_TURN_OK ||
        ms_prob_calib_eval(&ca->cal, cur, &full, &evc) != MS_TURN_OK) {
        fprintf(stderr, "steeropt calibrate: a turn of the calibrated or the built-in vehicle failed\n");
        return -1;
    }
    printf("ga_fitness=%.6g\npolished_fitness=%.6g\nfitness=%.6g\nbuiltin_fitness=%.6g\n", f0, f1, ev.fitness,
           evc.fitness);
    for (unsigned k = 0; k < MS_CALIB_GENES; k++)
        printf("calibrated_%s=%.6g\nlo_%s=%.6g\nhi_%s=%.6g\nbuiltin_%s=%.6g\n", ms_calib_gene_name(k), x[k],
               ms_calib_gene_name(k), ca->cal.lo[k], ms_calib_gene_name(k), ca->cal.hi[k], ms_calib_gene_name(k),
               cur[k]);
    for (unsigned i = 0; i < MS_CALIB_FIGURES; i++)
        printf("%s=%.10g\nresidual_%s=%.6g\nbuiltin_%s=%.10g\nbuiltin_residual_%s=%.6g\n", ms_calib_figure_name(i),
               ev.figures[i], ms_calib_figure_name(i), ev.figures[i] - ms_calib_target[i], ms_calib_figure_name(i),
               evc.figures[i], ms_calib_figure_name(i), evc.figures[i] - ms_calib_target[i]);
    char w1[8], w2[8];
    for (unsigned k = 0; k < MS_CALIB_CONFIGS; k++)
        printf("%s_max_slip_wheel=%s\nbuiltin_%s_max_slip_wheel=%s\n%s_max_compliance_steer_deg=%.4f\n",
               ms_calib_config_name(k), ms_report_wheel_name(ev.max_slip_wheel[k], w1, sizeof w1), ms_calib_config_name(k),
               ms_report_wheel_name(evc.max_slip_wheel[k], w2, sizeof w2), ms_calib_config_name(k),
               ev.max_compliance_steer_deg[k]);
    for (unsigned k = 0; k < MS_CALIB_CONFIGS; k++) {
        ms_turn_status st;
        const double b = ms_prob_calib_slip_bound(&ca->cal, x, &full, k, &st);
        if (st != MS_TURN_OK) {
            fprintf(stderr, "steeropt calibrate: the slip-bound turn of %s failed\n", ms_calib_config_name(k));
            return -1;
        }
        printf("%s_max_slip_lower_bound_deg=%.4f\n", ms_calib_config_name(k), b);
    }
    /* the thesis: 0.1 deg on one wheel moves the radius by about 1 mm (METHOD.md 3) */
    double sens[8];
    for (unsigned w = 0; w < 8; w++) {
        ms_turn_status st;
        sens[w] = ms_prob_calib_radius_sensitivity(&ca->cal, x, &full, w, &st);
        if (st != MS_TURN_OK) {
            fprintf(stderr, "steeropt calibrate: the sensitivity turn of wheel %s failed\n", ms_report_wheel_name((int)w, w1, sizeof w1));
            return -1;
        }
        printf("radius_sensitivity_%s_mm_per_0.1deg=%.3f\n", ms_report_wheel_name((int)w, w1, sizeof w1), sens[w]);
    }
    printf("\n%-24s %10s %12s %10s %12s %10s\n", "figure", "published", "calibrated", "residual", "built-in",
           "residual");
    for (unsigned i = 0; i < MS_CALIB_FIGURES; i++)
        printf("%-24s %10.4f %12.4f %+10.4f %12.4f %+10.4f\n", ms_calib_figure_name(i), ms_calib_target[i],
               ev.figures[i], ev.figures[i] - ms_calib_target[i], evc.figures[i], evc.figures[i] - ms_calib_target[i]);
    for (unsigned k = 0; k < MS_CALIB_CONFIGS; k++)
        printf("max slip at (%s): %s (built-in %s)\n", ms_calib_config_name(k),
               ms_report_wheel_name(ev.max_slip_wheel[k], w1, sizeof w1), ms_report_wheel_name(evc.max_slip_wheel[k], w2, sizeof w2));
    printf("radius change for 0.1 deg more lock (mm):");
    for (unsigned w = 0; w < 8; w++)
        printf(" %s %+.2f", ms_report_wheel_name((int)w, w1, sizeof w1), sens[w]);
    printf("\n%-36s %12s %12s %12s\n", "parameter", "calibrated", "bounds", "built-in");
    for (unsigned k = 0; k < MS_CALIB_GENES; k++) {
        char bounds[40];
        snprintf(bounds, sizeof bounds, "%g..%g", ca->cal.lo[k], ca->cal.hi[k]);
        printf("%-36s %12.6g %12s %12.6g\n", ms_calib_gene_name(k), x[k], bounds, cur[k]);
    }
    char path[PATH_CAP];
    if (path_in(path, sizeof path, dir, "calibrated.txt"))
        return -1;
    ms_atomic_file af; /* temp + fsync + rename: a reader never sees half a file */
    if (ms_atomic_open(&af, path) != 0) {
        fprintf(stderr, "steeropt calibrate: %s: cannot create: %s\n", path, ms_atomic_strerror(errno));
        return -1;
    }
    fprintf(af.f, "# steeropt calibrate: fitted parameters of the reference 8x8 (METHOD.md 1.1 and 1.2)\n");
    for (unsigned k = 0; k < MS_CALIB_GENES; k++)
        fprintf(af.f, "%s = %.6g\n", ms_calib_gene_name(k), x[k]);
    for (unsigned i = 0; i < MS_CALIB_FIGURES; i++)
        fprintf(af.f, "# %s = %.6g (target %.6g, residual %.3g)\n", ms_calib_figure_name(i), ev.figures[i],
                ms_calib_target[i], ev.figures[i] - ms_calib_target[i]);
    if (ms_atomic_commit(&af) != 0) {
        fprintf(stderr, "steeropt calibrate: %s: write failed: %s\n", path, ms_atomic_strerror(errno));
        return -1;
    }
    printf("calibrated_file=%s\n", path);
    return 0;
}

static const char calib_help[] =
    "usage: steeropt calibrate [--polish N] [options]\n"
    "Fit the reference vehicle's unknown parameters (tire cornering-stiffness scale, CoG\n"
    "height, roll stiffness, kingpin inclination, caster, scrub radius, caster trail, and\n"
    "front/rear steering and lateral-force compliance steer), each inside its plausible\n"
    "range (docs/model.md), so that the original configuration and the thesis's run 1\n"
    "reproduce their published figures together: METHOD.md 1.1 (7432.84 mm, 4.6 deg,\n"
    "0.202 g, 3.658 deg) and 1.2 (7621.46 mm, 1.38 deg, 0.194 g, 3.491 deg).  Prints\n"
    "every residual, each configuration's max-slip wheel and the radius change for\n"
    "0.1 deg more lock on each wheel.  Defaults: tournament, sbx, polynomial, population\n"
    "60, 100 generations (turns with the early stop), then N (default 1500) Nelder-Mead\n"
    "evaluations from the GA's best; reported figures from full 50 s turns.\n";

int cmd_calibrate(int argc, char **argv)
{
    common_opts c;
    common_defaults(&c);
    c.set.use_avg_target = false;
    c.set.use_best_target = false;
    c.set.selection = MS_GA_SEL_TOURNAMENT;
    c.set.mating = MS_GA_MATE_SBX;
    c.set.mutation = MS_GA_MUT_POLYNOMIAL;
    c.set.pop = 60;
    c.set.max_gen = 100;
    c.set.stall_gen = 50;
    calib_app ca;
    ca.polish = 1500;
    const ms_opt opts[] = {
        {.name = "--polish", .kind = MS_OPT_UINT, .dst = &ca.polish, .ulo = 0, .uhi = 100000},
    };
    ms_ckpt_header h;
    const int r = parse_cmdline(argc, argv, "calibrate", calib_help, opts, ARRAY_LEN(opts), &c, &h);
    if (r)
        return r == PARSED_HELP ? 0 : r;
    ms_turn_opts to;
    ms_turn_opts_default(&to);
    to.early_stop = true;   /* within 0.1 mm / 0.001 deg of the full turn (tested), 2.8 times faster */
    if (setup_vehicle(&c))
        return USAGE_ERR;
    if (!ms_prob_calib_init(&ca.cal, c.vehicle, &to))
        return need_4_axles();
    ms_ga_problem p;
    ms_prob_calib_problem(&ca.cal, &p);
    app a;
    if (app_init(&a, "calibrate", &c, &p, ms_calib_gene_name, calib_report, &ca))
        return 1;
    a.files[0] = "calibrated.txt";
    return run_ga(&a, &c, "build/steeropt-calibrate");
}

