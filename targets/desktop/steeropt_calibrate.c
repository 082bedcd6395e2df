/* steeropt_calibrate.c - `steeropt calibrate`: fit the reference vehicle's
 * unknown parameters to the four published figures of METHOD.md 1.1 (GA,
 * then a Nelder-Mead polish). */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ms_atomic_file.h"
#include "ms_prob_calib.h"
#include "ms_turn.h"
#include "steeropt.h"

typedef struct {
    ms_prob_calib cal;
    unsigned polish;
} calib_app;

static int calib_report(app *a, const ms_ga *ga, const char *dir)
{
    calib_app *ca = a->ctx;
    double x[MS_CALIB_GENES], fig[MS_CALIB_FIGURES], f0, f1, cur[MS_CALIB_GENES], figc[MS_CALIB_FIGURES], fc;
    const double *g = ms_ga_genes(ga, 0);
    memcpy(x, g, sizeof x);
    ms_prob_calib_figures(&ca->cal, x, fig, &f0);
    if (ca->polish > 0) {
        f1 = ms_prob_calib_polish(&ca->cal, g, ca->polish, x);
        if (!(f1 > f0))
            memcpy(x, g, sizeof x);
    }
    ms_prob_calib_figures(&ca->cal, x, fig, &f1);
    ms_prob_calib_current(&ca->cal, cur);
    ms_prob_calib_figures(&ca->cal, cur, figc, &fc);
    printf("ga_fitness=%.6g\npolished_fitness=%.6g\nstart_fitness=%.6g\n", f0, f1, fc);
    for (unsigned k = 0; k < MS_CALIB_GENES; k++)
        printf("calibrated_%s=%.6g\nstart_%s=%.6g\n", ms_calib_gene_name(k), x[k], ms_calib_gene_name(k), cur[k]);
    printf("\n%-16s %12s %12s %12s %12s\n", "figure", "target", "calibrated", "residual", "built-in");
    for (unsigned i = 0; i < MS_CALIB_FIGURES; i++) {
        printf("%s=%.6g\nresidual_%s=%.6g\n", ms_calib_figure_name(i), fig[i], ms_calib_figure_name(i),
               fig[i] - ms_calib_target[i]);
    }
    for (unsigned i = 0; i < MS_CALIB_FIGURES; i++)
        printf("builtin_%s=%.6g\nbuiltin_residual_%s=%.6g\n", ms_calib_figure_name(i), figc[i],
               ms_calib_figure_name(i), figc[i] - ms_calib_target[i]);
    for (unsigned i = 0; i < MS_CALIB_FIGURES; i++)
        printf("%-16s %12.4f %12.4f %12.4f %12.4f\n", ms_calib_figure_name(i), ms_calib_target[i], fig[i],
               fig[i] - ms_calib_target[i], figc[i]);
    char path[PATH_CAP];
    if (path_in(path, sizeof path, dir, "calibrated.txt"))
        return -1;
    ms_atomic_file af; /* temp + fsync + rename: a reader never sees half a file */
    if (ms_atomic_open(&af, path) != 0)
        return -1;
    FILE *f = af.f;
    fprintf(f, "# steeropt calibrate: fitted parameters of the reference 8x8 (METHOD.md 1.1)\n");
    for (unsigned k = 0; k < MS_CALIB_GENES; k++)
        fprintf(f, "%s = %.6g\n", ms_calib_gene_name(k), x[k]);
    for (unsigned i = 0; i < MS_CALIB_FIGURES; i++)
        fprintf(f, "# %s = %.6g (target %.6g, residual %.3g)\n", ms_calib_figure_name(i), fig[i],
                ms_calib_target[i], fig[i] - ms_calib_target[i]);
    printf("calibrated_file=%s\n", path);
    return ms_atomic_commit(&af) ? -1 : 0;
}

static const char calib_help[] =
    "usage: steeropt calibrate [--polish N] [options]\n"
    "Fit the reference vehicle's unknown parameters (track, axle-position scale, tire\n"
    "cornering-stiffness scale, CoG height, roll stiffness) so that the original\n"
    "configuration reproduces\n"
    "METHOD.md 1.1 (7432.84 mm, 4.6 deg, 0.202 g, 3.658 deg).  Defaults: tournament,\n"
    "sbx, polynomial, population 40, 60 generations, then N (default 300) Nelder-Mead\n"
    "turn runs from the GA's best.\n";

int cmd_calibrate(int argc, char **argv)
{
    common_opts c;
    common_defaults(&c);
    c.set.use_avg_target = false;
    c.set.use_best_target = false;
    c.set.selection = MS_GA_SEL_TOURNAMENT;
    c.set.mating = MS_GA_MATE_SBX;
    c.set.mutation = MS_GA_MUT_POLYNOMIAL;
    c.set.pop = 40;
    c.set.max_gen = 60;
    c.set.stall_gen = 30;
    calib_app ca;
    ca.polish = 300;
    const ms_opt opts[] = {
        {.name = "--polish", .kind = MS_OPT_UINT, .dst = &ca.polish, .ulo = 0, .uhi = 100000},
    };
    ms_ckpt_header h;
    const int r = parse_cmdline(argc, argv, "calibrate", calib_help, opts, ARRAY_LEN(opts), &c, &h);
    if (r)
        return r == PARSED_HELP ? 0 : r;
    ms_turn_opts to;
    ms_turn_opts_default(&to);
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

