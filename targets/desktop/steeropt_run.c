/* steeropt_run.c - the run harness of steeropt's GA subcommands (steeropt.h):
 * the GA with progress lines, generations.csv, checkpoint.txt and --resume,
 * fitness.svg, the key=value summary; the quiet run of the sweep. */
/* realpath() is XSI */
#define _XOPEN_SOURCE 700

#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ms_atomic_file.h"
#include "ms_svg.h"
#include "steeropt.h"

static void add_vehicle_extra(app *a, const common_opts *c);

/* The run's app: its checkpoint problem name and the vehicle extra every problem records. */
void app_init(app *a, const char *name, const common_opts *c, const ms_ga_problem *prob,
              const char *(*gene_name)(unsigned k), int (*report)(app *a, const ms_ga *ga, const char *dir),
              void *ctx)
{
    memset(a, 0, sizeof *a);
    a->name = name;
    a->prob = *prob;
    a->gene_name = gene_name;
    a->report = report;
    a->ctx = ctx;
    add_vehicle_extra(a, c);
}

void add_extra(app *a, const char *key, const char *fmt, ...)
{
    if (a->n_extra >= MS_CKPT_MAX_EXTRA)
        return;
    ms_ckpt_kv *kv = &a->extra[a->n_extra++];
    snprintf(kv->key, sizeof kv->key, "%s", key);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(kv->value, sizeof kv->value, fmt, ap);
    va_end(ap);
}

/* The vehicle file as an absolute path, so a resume from another directory finds it. */
static void add_vehicle_extra(app *a, const common_opts *c)
{
    char abs[4096];
    if (!c->vehicle_path)
        add_extra(a, "vehicle", "builtin");
    else
        add_extra(a, "vehicle", "%s", realpath(c->vehicle_path, abs) ? abs : c->vehicle_path);
}

static void csv_header(FILE *f, const app *a)
{
    fprintf(f, "generation,evaluations,best,average,rank,fitness,violation");
    for (unsigned k = 0; k < a->prob.n_genes; k++)
        fprintf(f, ",%s", a->gene_name(k));
    fputc('\n', f);
}

static void csv_generation(FILE *f, const ms_ga *ga)
{
    const ms_ga_gen_stats *h = &ga->hist[ga->generation];
    for (uint32_t i = 0; i < ga->set.pop; i++) {
        fprintf(f, "%" PRIu32 ",%" PRIu64 ",%.17g,%.17g,%" PRIu32 ",%.17g,%.17g", ga->generation,
                h->evaluations, h->best, h->average, i, ga->res[i].fitness, ga->res[i].violation);
        const double *g = ms_ga_genes(ga, i);
        for (uint32_t k = 0; k < ga->prob.n_genes; k++)
            fprintf(f, ",%.10g", g[k]);
        fputc('\n', f);
    }
}

/* Keep the header and the rows of generations <= gen (a resume drops what the
 * checkpoint does not cover); temp + rename (ms_atomic_file). */
int csv_truncate(const char *path, uint32_t gen)
{
    FILE *in = fopen(path, "r");
    if (!in)
        return -1;
    ms_atomic_file out;
    if (ms_atomic_open(&out, path) != 0) {
        fclose(in);
        return -1;
    }
    char line[16384];
    int first = 1;
    while (fgets(line, sizeof line, in)) {
        if (first) {
            fputs(line, out.f);
            first = 0;
            continue;
        }
        char *end;
        const unsigned long g = strtoul(line, &end, 10);
        if (end != line && *end == ',' && g <= gen && strchr(line, '\n'))
            fputs(line, out.f);
    }
    const int bad = ferror(in);
    fclose(in);
    if (bad) {
        ms_atomic_abort(&out);
        return -1;
    }
    return ms_atomic_commit(&out);
}

/* Best and average fitness per generation (the thesis's figures 4.9-4.14). */
static int fitness_svg(const char *path, const ms_ga *ga, const char *title)
{
    const uint32_t G = ga->generation + 1u;
    double *x = malloc(sizeof(double) * G), *best = malloc(sizeof(double) * G), *avg = malloc(sizeof(double) * G);
    if (!x || !best || !avg) {
        free(x);
        free(best);
        free(avg);
        return -1;
    }
    double blo = INFINITY, bhi = -INFINITY;
    for (uint32_t g = 0; g < G; g++) {
        x[g] = g;
        best[g] = ga->hist[g].best;
        if (isfinite(best[g])) {
            blo = fmin(blo, best[g]);
            bhi = fmax(bhi, best[g]);
        }
    }
    /* an average dragged down by a failed run (-1e9) would flatten the plot: such
     * averages are clipped out (NaN breaks the line) */
    const double spread = (bhi > blo ? bhi - blo : fabs(bhi) + 0.1);
    double lo = blo, hi = bhi;
    for (uint32_t g = 0; g < G; g++) {
        avg[g] = ga->hist[g].average;
        if (!isfinite(avg[g]) || avg[g] < blo - 10.0 * spread)
            avg[g] = NAN;
        else
            lo = fmin(lo, avg[g]);
    }
    double x0 = 0, x1 = G > 1 ? (double)(G - 1u) : 1.0;
    ms_svg_nice_range(&x0, &x1);
    ms_svg_nice_range(&lo, &hi);
    ms_svg s;
    int rc = -1;
    if (ms_svg_open(&s, path, 800, 500, title)) {
        ms_svg_panel(&s, 80, 50, 680, 380, x0, x1, lo, hi, title, "generation", "fitness");
        ms_svg_line(&s, x, 1, best, 1, G, "#1f77b4", 2.0, NULL, "best");
        ms_svg_line(&s, x, 1, avg, 1, G, "#ff7f0e", 1.5, "6,3", "average");
        ms_svg_legend(&s, 1);
        rc = ms_svg_close(&s) ? 0 : -1;
    }
    free(x);
    free(best);
    free(avg);
    return rc;
}

int run_ga(app *a, common_opts *c, const char *default_dir)
{
    const char *dir = c->resume_dir ? c->resume_dir : (c->out_dir ? c->out_dir : default_dir);
    char ckpt[1100], csv[1100], tmp[1100];
    path_in(ckpt, sizeof ckpt, dir, "checkpoint.txt");
    path_in(csv, sizeof csv, dir, "generations.csv.part");
    if (make_out_dir(dir))
        return 1;
    const char *field = NULL;
    const ms_ga_status chk = ms_ga_check(&c->set, &a->prob, &field);
    if (chk != MS_GA_OK) {
        fprintf(stderr, "steeropt: setting %s is not allowed for this problem (%s)\n", field ? field : "?",
                ms_ga_status_name(chk));
        return USAGE_ERR;
    }
    const size_t mem_size = ms_ga_mem_size(&c->set, &a->prob);
    void *mem = malloc(mem_size);
    ms_ga ga;
    ms_ga_pool pool;
    const unsigned threads = c->threads ? c->threads : ms_ga_pool_cores();
    if (!mem || ms_ga_pool_start(&pool, threads)) {
        fprintf(stderr, "steeropt: out of memory or cannot start %u threads\n", threads);
        free(mem);
        return 1;
    }
    int rc = 0;
    FILE *fcsv = NULL;
    if (ms_ga_init(&ga, &c->set, &a->prob, ms_ga_pool_batch, &pool, mem, mem_size) != MS_GA_OK) {
        fprintf(stderr, "steeropt: GA initialisation failed\n");
        rc = 1;
        goto out;
    }
    stop_on_signals();

    const double t0 = now_s();
    uint64_t evals0 = 0;
    if (c->resume_dir) {
        char err[512];
        if (ms_ckpt_read_state(ckpt, &ga, err, sizeof err)) {
            fprintf(stderr, "steeropt: --resume %s: %s\n", dir, err);
            rc = 1;
            goto out;
        }
        if (ga.term != MS_GA_RUNNING && access(csv, F_OK) != 0) {
            fprintf(stderr, "steeropt: --resume %s: the run there is complete (termination=%s); nothing to resume\n",
                    dir, ms_ga_termination_name(ga.term));
            rc = 1;
            goto out;
        }
        if (csv_truncate(csv, ga.generation)) {
            fprintf(stderr, "steeropt: --resume %s: cannot read %s: %s\n", dir, csv, strerror(errno));
            rc = 1;
            goto out;
        }
        fcsv = fopen(csv, "a");
        evals0 = ga.evaluations;
        if (!c->quiet)
            fprintf(stderr, "resumed %s at generation %u (%" PRIu64 " evaluations)\n", dir, ga.generation,
                    ga.evaluations);
    } else {
        fcsv = fopen(csv, "w");
        if (fcsv)
            csv_header(fcsv, a);
        if (ms_ga_start(&ga) != MS_GA_OK) {
            fprintf(stderr, "steeropt: evaluation of generation 0 failed\n");
            rc = 1;
            goto out;
        }
    }
    if (!fcsv) {
        fprintf(stderr, "steeropt: %s: %s\n", csv, strerror(errno));
        rc = 1;
        goto out;
    }
    int first = !c->resume_dir;
    ms_ga_termination term = ga.term;
    for (;;) {
        if (first) {
            /* generation 0 */
            csv_generation(fcsv, &ga);
            first = 0;
        }
        /* CSV rows first, then the checkpoint: a kill between the two leaves rows the
         * resume drops, never a checkpoint ahead of the CSV. */
        if (fflush(fcsv) || ms_ckpt_write(ckpt, &ga, a->name, a->extra, a->n_extra)) {
            fprintf(stderr, "steeropt: writing %s: %s\n", ckpt, strerror(errno));
            rc = 1;
            goto out;
        }
        if (!c->quiet) {
            const ms_ga_gen_stats *h = &ga.hist[ga.generation];
            const double dt = now_s() - t0;
            fprintf(stderr, "gen %4u best=%.6g avg=%.6g evals=%" PRIu64 " rate=%.1f/s\n", ga.generation,
                    h->best, h->average, h->evaluations,
                    dt > 0 ? (double)(ga.evaluations - evals0) / dt : 0.0);
        }
        if (term != MS_GA_RUNNING || stop_requested())
            break;
        if (ms_ga_step(&ga, &term) != MS_GA_OK) {
            fprintf(stderr, "steeropt: evaluation failed in generation %u\n", ga.generation + 1u);
            rc = 1;
            goto out;
        }
        csv_generation(fcsv, &ga);
    }
    fclose(fcsv);
    fcsv = NULL;
    const double wall = now_s() - t0;
    const int interrupted = term == MS_GA_RUNNING;
    printf("problem=%s\n", a->name);
    printf("settings=pop %u, %s, %s, %s, %s, rate %u, elite %u, seed %" PRIu64 "\n", ga.set.pop,
           ms_ga_selection_name(ga.set.selection), ms_ga_pairing_name(ga.set.pairing),
           ms_ga_mating_name(ga.set.mating), ms_ga_mutation_name(ga.set.mutation), ga.set.mutation_rate,
           ga.set.n_elite, ga.set.seed);
    for (uint32_t i = 0; i < a->n_extra; i++)
        printf("%s=%s\n", a->extra[i].key, a->extra[i].value);
    printf("best_fitness=%.10g\n", ga.res[0].fitness);
    printf("best_violation=%.10g\n", ga.res[0].violation);
    printf("generations=%u\n", ga.generation);
    printf("evaluations=%" PRIu64 "\n", ga.evaluations);
    printf("evaluations_formula=%" PRIu64 "\n",
           (uint64_t)ga.set.pop + (uint64_t)(ga.set.pop - ga.set.n_elite) * ga.generation);
    printf("termination=%s\n", interrupted ? "interrupted" : ms_ga_termination_name(term));
    printf("threads=%u\n", threads);
    printf("wall_s=%.3f\n", wall);
    printf("evals_per_s=%.2f\n", wall > 0 ? (double)(ga.evaluations - evals0) / wall : 0.0);
    for (unsigned k = 0; k < a->prob.n_genes; k++)
        printf("best_%s=%.10g\n", a->gene_name(k), ms_ga_genes(&ga, 0)[k]);
    if (interrupted) {
        printf("resume=steeropt %s --resume %s\n", a->name, dir);
        fprintf(stderr, "steeropt: stopped after generation %u; continue with: steeropt %s --resume %s\n",
                ga.generation, a->name, dir);
        rc = 130;
        goto out;
    }
    /* final files */
    path_in(tmp, sizeof tmp, dir, "generations.csv");
    if (rename(csv, tmp)) {
        fprintf(stderr, "steeropt: %s: %s\n", tmp, strerror(errno));
        rc = 1;
    }
    printf("csv=%s\n", tmp);
    path_in(tmp, sizeof tmp, dir, "fitness.svg");
    char title[160];
    snprintf(title, sizeof title, "%s: best and average fitness per generation", a->name);
    if (fitness_svg(tmp, &ga, title)) {
        fprintf(stderr, "steeropt: %s: cannot write\n", tmp);
        rc = 1;
    }
    printf("fitness_svg=%s\n", tmp);
    if (a->report && a->report(a, &ga, dir))
        rc = 1;
out:
    if (fcsv)
        fclose(fcsv);
    ms_ga_pool_stop(&pool);
    free(mem);
    return rc;
}

int run_quiet(const ms_ga_settings *set, const ms_ga_problem *prob, ms_ga_pool *pool, quiet_run *out)
{
    const size_t sz = ms_ga_mem_size(set, prob);
    void *mem = malloc(sz);
    ms_ga ga;
    if (!mem || ms_ga_init(&ga, set, prob, ms_ga_pool_batch, pool, mem, sz) != MS_GA_OK ||
        ms_ga_start(&ga) != MS_GA_OK) {
        free(mem);
        return -1;
    }
    ms_ga_termination t = ga.term;
    while (t == MS_GA_RUNNING && !stop_requested())
        if (ms_ga_step(&ga, &t) != MS_GA_OK) {
            free(mem);
            return -1;
        }
    memcpy(out->genes, ms_ga_genes(&ga, 0), prob->n_genes * sizeof(double));
    out->best = ga.res[0];
    out->generations = ga.generation;
    out->evaluations = ga.evaluations;
    out->term = t;
    free(mem);
    return stop_requested() ? -1 : 0;
}
