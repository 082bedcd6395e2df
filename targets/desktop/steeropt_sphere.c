/* steeropt_sphere.c - `steeropt sphere`: a synthetic 8-gene problem for the
 * tests and the engine benchmark (the GA without a simulation). */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "steeropt.h"

typedef struct {
    unsigned delay_us;
    double lo[8], hi[8], grid[8];
} sphere_app;

static const char *sphere_gene_name(unsigned k)
{
    static const char *const n[8] = {"x1", "x2", "x3", "x4", "x5", "x6", "x7", "x8"};
    return k < 8 ? n[k] : "?";
}

static int sphere_eval(void *ctx, const double *g, uint64_t seed, ms_ga_eval *out)
{
    (void)seed;
    const sphere_app *s = ctx;
    double f = 0.0;
    for (int k = 0; k < 8; k++)
        f -= (g[k] - 1.0 - 0.5 * k) * (g[k] - 1.0 - 0.5 * k);
    if (s->delay_us) {
        struct timespec ts = {(time_t)(s->delay_us / 1000000u), (long)(s->delay_us % 1000000u) * 1000L};
        nanosleep(&ts, NULL);
    }
    out->fitness = f;
    out->violation = 0.0;
    return 0;
}

static const char sphere_help[] =
    "usage: steeropt sphere [--eval-delay-us N] [options]\n"
    "A synthetic 8-gene problem (maximise -sum (x_k - 1 - k/2)^2 on [-5, 5], 0.01 grid)\n"
    "for tests and engine benchmarks; --eval-delay-us makes each evaluation sleep.\n";

int cmd_sphere(int argc, char **argv)
{
    common_opts c;
    common_defaults(&c);
    c.set.use_avg_target = false;
    c.set.use_best_target = false;
    sphere_app sa;
    memset(&sa, 0, sizeof sa);
    const ms_opt opts[] = {
        {.name = "--eval-delay-us", .kind = MS_OPT_UINT, .dst = &sa.delay_us, .ulo = 0, .uhi = 10000000},
    };
    ms_ckpt_header h;
    const int r = parse_cmdline(argc, argv, "sphere", sphere_help, opts, ARRAY_LEN(opts), &c, &h);
    if (r)
        return r == PARSED_HELP ? 0 : r;
    if (c.resume_dir) {
        char err[300];
        uint64_t d = 0;
        if (ms_ckpt_extra_uint(&h, "eval_delay_us", 0, 10000000, &d, err, sizeof err) < 0) {
            fprintf(stderr, "steeropt: --resume %s: %s\n", c.resume_dir, err);
            return 1;
        }
        sa.delay_us = (unsigned)d;
    }
    for (int k = 0; k < 8; k++) {
        sa.lo[k] = -5.0;
        sa.hi[k] = 5.0;
        sa.grid[k] = 0.01;
    }
    const ms_ga_problem p = { .n_genes = 8, .lo = sa.lo, .hi = sa.hi, .grid = sa.grid, .eval = sphere_eval,
                              .ctx = &sa };
    app a;
    if (app_init(&a, "sphere", &c, &p, sphere_gene_name, NULL, &sa))
        return 1;
    add_extra(&a, "eval_delay_us", "%u", sa.delay_us);
    return run_ga(&a, &c, "build/steeropt-sphere");
}


