/* steeropt_run.c - the run harness of steeropt's GA subcommands (steeropt.h):
 * the GA with progress lines, generations.csv, checkpoint.txt and --resume,
 * fitness.svg, the key=value summary; the quiet run of the sweep. */
/* realpath() is XSI */
#define _XOPEN_SOURCE 700

#include <errno.h>
#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ms_atomic_file.h"
#include "ms_svg.h"
#include "steeropt.h"

static int add_vehicle_extra(app *a, const common_opts *c);

/* The run's app: its checkpoint problem name and the vehicle extra every problem records. */
int app_init(app *a, const char *name, const common_opts *c, const ms_ga_problem *prob,
             const char *(*gene_name)(unsigned k), int (*report)(app *a, const ms_ga *ga, const char *dir),
             void *ctx)
{
    memset(a, 0, sizeof *a);
    a->name = name;
    a->prob = *prob;
    a->gene_name = gene_name;
    a->report = report;
    a->ctx = ctx;
    return add_vehicle_extra(a, c);
}

int add_extra(app *a, const char *key, const char *fmt, ...)
{
    if (a->n_extra >= MS_CKPT_MAX_EXTRA || strlen(key) >= sizeof a->extra[0].key) {
        fprintf(stderr, "steeropt: no room for the %s setting in the checkpoint\n", key);
        return -1;
    }
    ms_ckpt_kv *kv = &a->extra[a->n_extra];
    snprintf(kv->key, sizeof kv->key, "%s", key);
    va_list ap;
    va_start(ap, fmt);
    const int n = vsnprintf(kv->value, sizeof kv->value, fmt, ap);
    va_end(ap);
    if (n < 0 || (size_t)n >= sizeof kv->value || strchr(kv->value, '\n')) {
        fprintf(stderr, "steeropt: the %s setting is too long for the checkpoint (allowed: %zu bytes)\n", key,
                sizeof kv->value - 1);
        return -1;
    }
    a->n_extra++;
    return 0;
}

/* The vehicle file as an absolute path, so a resume from another directory finds it. */
static int add_vehicle_extra(app *a, const common_opts *c)
{
    char abs[PATH_MAX];
    if (!c->vehicle_path)
        return add_extra(a, "vehicle", "builtin");
    if (!realpath(c->vehicle_path, abs)) {
        fprintf(stderr, "steeropt: --vehicle %s: %s\n", c->vehicle_path, strerror(errno));
        return -1;
    }
    return add_extra(a, "vehicle", "%s", abs);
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

/* Keep the header and the complete rows of generations <= gen (a resume drops
 * what the checkpoint does not cover, and a row a kill cut short); temp + rename. */
int csv_truncate(const char *path, uint32_t gen)
{
    FILE *in = fopen(path, "r");
    if (!in)
        return -1;
    ms_atomic_file af;
    if (ms_atomic_open(&af, path) != 0) {
        const int e = errno;
        fclose(in);
        errno = e;
        return -1;
    }
    char *line = NULL;
    size_t cap = 0;
    ssize_t len;
    int first = 1;
    while ((len = getline(&line, &cap, in)) > 0) {
        if (line[len - 1] != '\n')
            break;   /* the last row, cut by a kill */
        if (!first) {
            char *end;
            const unsigned long g = strtoul(line, &end, 10);
            if (end == line || *end != ',' || g > gen)
                continue;
        }
        first = 0;
        fputs(line, af.f);
    }
    free(line);
    const int bad = ferror(in);
    fclose(in);
    if (bad) {
        ms_atomic_abort(&af);
        errno = EIO;
        return -1;
    }
    return ms_atomic_commit(&af);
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

/* The files a finished run leaves in dir besides its CSV: what --resume of a
 * complete run reports. */
static void report_complete(const app *a, const char *dir, const ms_ga *ga)
{
    const char *common[] = {"generations.csv", "fitness.svg", "checkpoint.txt"};
    char have[1200] = "", missing[1200] = "", path[PATH_CAP];
    for (size_t i = 0; i < 3 + MS_MAX_REPORT_FILES; i++) {
        const char *f = i < 3 ? common[i] : a->files[i - 3];
        if (!f)
            break;
        if (path_in(path, sizeof path, dir, f))
            return;
        char *list = access(path, F_OK) == 0 ? have : missing;
        const size_t l = strlen(list);
        snprintf(list + l, sizeof have - l, "%s%s", l ? ", " : "", f);
    }
    fprintf(stderr, "steeropt: --resume %s: the run there is complete (termination=%s at generation %u); its "
                    "files: %s%s%s; nothing to resume%s\n",
            dir, ms_ga_termination_name(ga->term), ga->generation, have[0] ? have : "none",
            missing[0] ? "; missing: " : "", missing,
            ga->term == MS_GA_TERM_MAX_GEN ? " (--max-gen N above it continues the run)" : "");
}

/* The end of a run, in an order a kill at any instant leaves resumable: the
 * checkpoint of the last generation is already written; then the figures and
 * every final file (each temp + rename); the CSV's rename from
 * generations.csv.part to generations.csv comes last and marks the run
 * complete.  Killed before it, `--resume` finds the .part and does this again. */
static int finish_run(app *a, const ms_ga *ga, const char *dir, const char *part, unsigned threads, double wall,
                      uint64_t evals0)
{
    int rc = 0;
    printf("problem=%s\n", a->name);
    printf("settings=pop %u, %s, %s, %s, %s, rate %u, elite %u, seed %" PRIu64 "\n", ga->set.pop,
           ms_ga_selection_name(ga->set.selection), ms_ga_pairing_name(ga->set.pairing),
           ms_ga_mating_name(ga->set.mating), ms_ga_mutation_name(ga->set.mutation), ga->set.mutation_rate,
           ga->set.n_elite, ga->set.seed);
    for (uint32_t i = 0; i < a->n_extra; i++)
        printf("%s=%s\n", a->extra[i].key, a->extra[i].value);
    printf("best_fitness=%.10g\n", ga->res[0].fitness);
    printf("best_violation=%.10g\n", ga->res[0].violation);
    printf("generations=%u\n", ga->generation);
    printf("evaluations=%" PRIu64 "\n", ga->evaluations);
    printf("evaluations_formula=%" PRIu64 "\n",
           (uint64_t)ga->set.pop + (uint64_t)(ga->set.pop - ga->set.n_elite) * ga->generation);
    printf("termination=%s\n", ga->term == MS_GA_RUNNING ? "interrupted" : ms_ga_termination_name(ga->term));
    printf("threads=%u\n", threads);
    printf("wall_s=%.3f\n", wall);
    printf("evals_per_s=%.2f\n", wall > 0 ? (double)(ga->evaluations - evals0) / wall : 0.0);
    for (unsigned k = 0; k < a->prob.n_genes; k++)
        printf("best_%s=%.10g\n", a->gene_name(k), ms_ga_genes(ga, 0)[k]);
    if (ga->term == MS_GA_RUNNING) {
        printf("resume=steeropt %s --resume %s\n", a->name, dir);
        fprintf(stderr, "steeropt: stopped after generation %u; continue with: steeropt %s --resume %s\n",
                ga->generation, a->name, dir);
        return 130;
    }
    char csv[PATH_CAP], path[PATH_CAP];
    if (path_in(csv, sizeof csv, dir, "generations.csv") || path_in(path, sizeof path, dir, "fitness.svg"))
        return 1;
    printf("csv=%s\n", csv);
    char title[160];
    snprintf(title, sizeof title, "%s: best and average fitness per generation", a->name);
    if (fitness_svg(path, ga, title)) {
        fprintf(stderr, "steeropt: %s: cannot write: %s\n", path, ms_atomic_strerror(errno));
        rc = 1;
    }
    printf("fitness_svg=%s\n", path);
    if (a->report && a->report(a, ga, dir))
        rc = 1;
    /* stdout first: the figures are out before the run is marked complete */
    if (fflush(stdout) != 0)
        rc = 1;
    if (rc == 0 && rename(part, csv) != 0) {
        fprintf(stderr, "steeropt: %s: %s\n", csv, strerror(errno));
        rc = 1;
    }
    if (rc)
        fprintf(stderr, "steeropt: the run in %s is not marked complete; steeropt %s --resume %s writes its files "
                        "again\n", dir, a->name, dir);
    return rc;
}

int run_ga(app *a, common_opts *c, const char *default_dir)
{
    const char *dir = c->resume_dir ? c->resume_dir : (c->out_dir ? c->out_dir : default_dir);
    char ckpt[PATH_CAP], csv[PATH_CAP], final_csv[PATH_CAP];
    /* one run per directory: the lock comes before anything there is read or written */
    ms_outdir od;
    if (open_out_dir(&od, c->resume_dir ? "--resume" : "--out", dir, c->quiet))
        return 1;
    if (path_in(ckpt, sizeof ckpt, dir, "checkpoint.txt") || path_in(csv, sizeof csv, dir, "generations.csv.part") ||
        path_in(final_csv, sizeof final_csv, dir, "generations.csv")) {
        ms_outdir_close(&od);
        return 1;
    }
    const char *field = NULL;
    const ms_ga_status chk = ms_ga_check(&c->set, &a->prob, &field);
    if (chk != MS_GA_OK) {
        fprintf(stderr, "steeropt: setting %s is not allowed for this problem (%s)\n", field ? field : "?",
                ms_ga_status_name(chk));
        ms_outdir_close(&od);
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
        ms_outdir_close(&od);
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
        char err[1200];
        if (ms_ckpt_read_state(ckpt, &ga, err, sizeof err)) {
            fprintf(stderr, "steeropt: --resume %s: %s\n", dir, err);
            rc = 1;
            goto out;
        }
        const int have_part = access(csv, F_OK) == 0, have_final = access(final_csv, F_OK) == 0;
        if (!have_part && ga.term != MS_GA_RUNNING) {
            report_complete(a, dir, &ga);
            rc = 1;
            goto out;
        }
        if (!have_part && !have_final) {
            fprintf(stderr, "steeropt: --resume %s: neither generations.csv.part nor generations.csv is there: "
                            "the run's CSV is lost; cannot resume\n", dir);
            rc = 1;
            goto out;
        }
        /* a complete run continued beyond its old generation limit: its CSV grows again */
        if (!have_part && rename(final_csv, csv) != 0) {
            fprintf(stderr, "steeropt: --resume %s: %s: %s\n", dir, final_csv, strerror(errno));
            rc = 1;
            goto out;
        }
        if (csv_truncate(csv, ga.generation)) {
            fprintf(stderr, "steeropt: --resume %s: cannot read %s: %s\n", dir, csv, ms_atomic_strerror(errno));
            rc = 1;
            goto out;
        }
        fcsv = fopen(csv, "a");
        evals0 = ga.evaluations;
        if (!c->quiet)
            fprintf(stderr, "resumed %s at generation %u (%" PRIu64 " evaluations)%s\n", dir, ga.generation,
                    ga.evaluations, ga.term != MS_GA_RUNNING ? "; the run had ended: writing its files" : "");
    } else {
        char why[300];
        if (ms_atomic_check_target(csv, why, sizeof why) != 0) {
            fprintf(stderr, "steeropt: %s: %s\n", csv, why);
            rc = 1;
            goto out;
        }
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
        if (fflush(fcsv) || ferror(fcsv)) {
            fprintf(stderr, "steeropt: writing %s: %s\n", csv, strerror(errno));
            rc = 1;
            goto out;
        }
        if (ms_ckpt_write(ckpt, &ga, a->name, a->extra, a->n_extra)) {
            fprintf(stderr, "steeropt: writing %s: %s\n", ckpt, ms_atomic_strerror(errno));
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
    const int closed = fclose(fcsv);
    fcsv = NULL;
    if (closed != 0) {
        fprintf(stderr, "steeropt: writing %s: %s\n", csv, strerror(errno));
        rc = 1;
        goto out;
    }
    rc = finish_run(a, &ga, dir, csv, threads, now_s() - t0, evals0);
out:
    if (fcsv)
        fclose(fcsv);
    ms_ga_pool_stop(&pool);
    free(mem);
    ms_outdir_close(&od);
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
