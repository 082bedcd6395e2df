/* steeropt - the genetic-algorithm optimiser of the thesis (METHOD.md 4, 5, 6).
 *
 *   steeropt turn  [--run 1..6 | GA flags] [--bias B1] [--fitness biased|penalty]
 *   steeropt dlc   [--angles L1,..,R4 | --config original|FILE] [GA flags]
 *   steeropt calibrate [GA flags] [--polish N]
 *   steeropt sweep --b1 LIST [GA flags]
 *   steeropt sphere [GA flags] [--eval-delay-us N]   (synthetic problem: tests, engine bench)
 *
 * Every run: progress per generation on stderr; key=value lines and a human
 * table on stdout; files in --out DIR (generations.csv, checkpoint.txt, fitness.svg,
 * the best individual's files).  --resume DIR continues from DIR/checkpoint.txt
 * bit-identically; Ctrl-C (SIGINT/SIGTERM) stops after the current generation
 * with a valid checkpoint.
 */
/* realpath() is XSI */
#define _XOPEN_SOURCE 700

#include <errno.h>
#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "ms_atomic_file.h"
#include "ms_cfgfile.h"
#include "ms_ckpt.h"
#include "ms_dlc.h"
#include "ms_ga.h"
#include "ms_ga_pool.h"
#include "ms_plots.h"
#include "ms_prob_calib.h"
#include "ms_prob_dlc.h"
#include "ms_prob_turn.h"
#include "ms_outdir.h"
#include "ms_report.h"
#include "ms_svg.h"
#include "ms_textfile.h"
#include "ms_trace.h"
#include "ms_turn.h"
#include "ms_vehfile.h"
#include "ms_vehicle.h"

static volatile sig_atomic_t g_stop = 0;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

/* Ctrl-C (SIGINT/SIGTERM) sets g_stop: the run ends after the current generation. */
static void stop_on_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- argument parsing ----------------------------------------------------- */

#define USAGE_ERR 2

static int bad_value(const char *opt, const char *val, const char *allowed)
{
    char vis[600];
    fprintf(stderr, "steeropt: %s = '%s' is not allowed (allowed: %s)\n", opt,
            val ? ms_text_visible(val, vis, sizeof vis) : "(missing)", allowed);
    return USAGE_ERR;
}

static int parse_u(const char *opt, const char *s, unsigned long long lo, unsigned long long hi,
                   unsigned long long *v)
{
    char allowed[96];
    snprintf(allowed, sizeof allowed, "integer %llu .. %llu", lo, hi);
    uint64_t x;
    if (ms_text_uint(s, lo, hi, &x))   /* decimal digits only: no sign, no hex */
        return bad_value(opt, s, allowed);
    *v = x;
    return 0;
}

static int parse_f(const char *opt, const char *s, double lo, double hi, double *v)
{
    char allowed[96];
    snprintf(allowed, sizeof allowed, "number %g .. %g", lo, hi);
    double x;
    if (ms_text_number(s, &x) || x < lo || x > hi)   /* the one decimal grammar: no hex, inf or nan */
        return bad_value(opt, s, allowed);
    *v = x;
    return 0;
}

/* Options every subcommand shares. */
typedef struct {
    ms_ga_settings set;
    unsigned threads;
    const char *out_dir;
    const char *resume_dir;
    int ga_flags_given;          /* a GA setting was given (refused with --resume) */
    int max_gen_given;           /* --max-gen N given: with --resume it raises the run's limit */
    uint32_t max_gen;
    const char *vehicle_path;    /* --vehicle FILE (NULL: the built-in reference 8x8) */
    int quiet;
} common_opts;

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

static const char common_help[] =
    "GA settings (defaults: the thesis's basic GA):\n"
    "  --pop N              population, 4..4096 (default 20)\n"
    "  --selection NAME     fittest-half (default), random, roulette, tournament\n"
    "  --pairing NAME       fittest, random (default), weighted-random\n"
    "  --mating NAME        single-point (default), two-point, single-station, sbx\n"
    "  --mutation NAME      reset (default), gauss, polynomial\n"
    "  --mutation-rate N    genes mutated per individual (default 1)\n"
    "  --elite N            individuals passed unchanged (default 1)\n"
    "  --tournament N       tournament size (default 2)\n"
    "  --max-gen N          stop when the generation count reaches N (default 100)\n"
    "  --stall-gen N        stop when the best is unchanged N generations (default 50, 0 = off)\n"
    "  --avg-target X|off   stop when the average fitness >= X (turn default -0.1)\n"
    "  --best-target X|off  stop when the best fitness >= X (default 0)\n"
    "  --seed N             generator seed (default 1)\n"
    "  --threads N          evaluation threads (default: the number of cores)\n"
    "  --out DIR            output directory (default build/steeropt-<command>)\n"
    "  --resume DIR         continue the run checkpointed in DIR (settings from the checkpoint;\n"
    "                       --max-gen N with it raises the run's generation limit)\n"
    "  --vehicle FILE       vehicle parameter file instead of the built-in reference 8x8\n"
    "  --quiet              no progress lines\n";

/* Parse one common option at argv[*i]; returns 0 handled, 1 not a common option, 2 error. */
static int parse_common(int argc, char **argv, int *i, common_opts *c)
{
    const char *o = argv[*i];
    const char *v = *i + 1 < argc ? argv[*i + 1] : NULL;
    unsigned long long u;
    double d;
    int rc = 0, takes = 1, ga = 1;
    if (!strcmp(o, "--pop")) {
        if (!(rc = parse_u(o, v, 4, MS_GA_MAX_POP, &u)))
            c->set.pop = (uint32_t)u;
    } else if (!strcmp(o, "--selection")) {
        if (!ms_ga_selection_parse(v, &c->set.selection))
            rc = bad_value(o, v, ms_ga_selection_names());
    } else if (!strcmp(o, "--pairing")) {
        if (!ms_ga_pairing_parse(v, &c->set.pairing))
            rc = bad_value(o, v, ms_ga_pairing_names());
    } else if (!strcmp(o, "--mating")) {
        if (!ms_ga_mating_parse(v, &c->set.mating))
            rc = bad_value(o, v, ms_ga_mating_names());
    } else if (!strcmp(o, "--mutation")) {
        if (!ms_ga_mutation_parse(v, &c->set.mutation))
            rc = bad_value(o, v, ms_ga_mutation_names());
    } else if (!strcmp(o, "--mutation-rate")) {
        if (!(rc = parse_u(o, v, 0, MS_GA_MAX_GENES, &u)))
            c->set.mutation_rate = (uint32_t)u;
    } else if (!strcmp(o, "--elite")) {
        if (!(rc = parse_u(o, v, 0, MS_GA_MAX_POP, &u)))
            c->set.n_elite = (uint32_t)u;
    } else if (!strcmp(o, "--tournament")) {
        if (!(rc = parse_u(o, v, 2, 64, &u)))
            c->set.tournament_size = (uint32_t)u;
    } else if (!strcmp(o, "--max-gen")) {
        ga = 0;   /* allowed with --resume: raises the checkpoint's limit */
        if (!(rc = parse_u(o, v, 1, 100000, &u))) {
            c->set.max_gen = (uint32_t)u;
            c->max_gen = (uint32_t)u;
            c->max_gen_given = 1;
        }
    } else if (!strcmp(o, "--stall-gen")) {
        if (!(rc = parse_u(o, v, 0, 100000, &u)))
            c->set.stall_gen = (uint32_t)u;
    } else if (!strcmp(o, "--avg-target") || !strcmp(o, "--best-target")) {
        const int avg = o[2] == 'a';
        if (v && !strcmp(v, "off")) {
            if (avg)
                c->set.use_avg_target = false;
            else
                c->set.use_best_target = false;
        } else if (!(rc = parse_f(o, v, -1e300, 1e300, &d))) {
            if (avg) {
                c->set.use_avg_target = true;
                c->set.avg_target = d;
            } else {
                c->set.use_best_target = true;
                c->set.best_target = d;
            }
        }
    } else if (!strcmp(o, "--seed")) {
        if (!(rc = parse_u(o, v, 0, UINT64_MAX, &u)))
            c->set.seed = (uint64_t)u;
    } else if (!strcmp(o, "--threads")) {
        ga = 0;
        if (!(rc = parse_u(o, v, 1, MS_GA_POOL_MAX_THREADS, &u)))
            c->threads = (unsigned)u;
    } else if (!strcmp(o, "--out")) {
        ga = 0;
        if (!v || !*v)
            rc = bad_value(o, v, "a directory path");
        c->out_dir = v;
    } else if (!strcmp(o, "--resume")) {
        ga = 0;
        if (!v || !*v)
            rc = bad_value(o, v, "a directory holding checkpoint.txt");
        c->resume_dir = v;
    } else if (!strcmp(o, "--vehicle")) {
        if (!v || !*v)
            rc = bad_value(o, v, "a vehicle parameter file (data/ref8x8.veh format)");
        c->vehicle_path = v;
    } else if (!strcmp(o, "--quiet")) {
        ga = 0;
        takes = 0;
        c->quiet = 1;
    } else {
        return 1;
    }
    if (rc)
        return 2;
    c->ga_flags_given |= ga;
    *i += takes;
    return 0;
}

/* ---- files ---------------------------------------------------------------- */

/* Room for any output path: ms_outdir_open refuses a directory that leaves less. */
#define PATH_CAP (MS_ATOMIC_PATH_MAX + 64)

/* The --out (or --resume) directory, created, locked for this run and cleaned
 * of killed writers' temp files; or a message naming it. */
static int open_out_dir(ms_outdir *od, const char *opt, const char *dir, int quiet)
{
    char err[1200];
    if (ms_outdir_open(od, dir, err, sizeof err) != 0) {
        fprintf(stderr, "steeropt: %s %s\n", opt, err);
        return -1;
    }
    if (od->stale_removed && !quiet)
        fprintf(stderr, "steeropt: %s: removed %d temp file(s) left by killed runs\n", dir, od->stale_removed);
    return 0;
}

/* dir/name into buf[len]; -1 (message printed) when it does not fit: never cut. */
static int path_in(char *buf, size_t len, const char *dir, const char *name)
{
    const int n = snprintf(buf, len, "%s/%s", dir, name);
    if (n < 0 || (size_t)n >= len) {
        fprintf(stderr, "steeropt: %s/%s: path longer than %zu bytes\n", dir, name, len - 1);
        return -1;
    }
    return 0;
}

/* ---- the run harness ------------------------------------------------------ */

#define MS_MAX_REPORT_FILES 4

typedef struct app app;
struct app {
    const char *name;            /* checkpoint problem name */
    ms_ga_problem prob;
    const char *(*gene_name)(unsigned k);
    ms_ckpt_kv extra[MS_CKPT_MAX_EXTRA];
    uint32_t n_extra;
    /* after the run: print the best individual's figures and write its files */
    int (*report)(app *a, const ms_ga *ga, const char *dir);
    const char *files[MS_MAX_REPORT_FILES + 1];   /* the files report writes (NULL-terminated) */
    void *ctx;
};

/* One problem setting for the checkpoint; -1 (message printed) when it does not
 * fit the format: never cut. */
static int add_extra(app *a, const char *key, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int add_extra(app *a, const char *key, const char *fmt, ...)
{
    if (a->n_extra >= MS_CKPT_MAX_EXTRA || strlen(key) >= sizeof a->extra[0].key)
        return -1;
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
static int csv_truncate(const char *path, uint32_t gen)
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

static int run_ga(app *a, common_opts *c, const char *default_dir)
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
        if (term != MS_GA_RUNNING || g_stop)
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

static const ms_vehicle_params *g_vehicle = &ms_vehicle_ref8x8;
static ms_vehicle_params g_vehicle_buf;
static char g_vehicle_path[sizeof ((ms_ckpt_kv *)0)->value];

/* The vehicle of the run: --vehicle FILE (or the checkpoint's) or the built-in one. */
static int setup_vehicle(const common_opts *c)
{
    if (!c->vehicle_path)
        return 0;
    char err[1024];
    g_vehicle_buf = ms_vehicle_ref8x8; /* the tire stays the built-in one unless the file names a .tir */
    if (ms_vehfile_load(c->vehicle_path, &g_vehicle_buf, err, sizeof err)) {
        fprintf(stderr, "steeropt: --vehicle: %s\n", err);
        return USAGE_ERR;
    }
    ms_vehicle_error ve;
    if (ms_vehicle_check(&g_vehicle_buf, &ve) != MS_VEH_OK) {
        fprintf(stderr, "steeropt: --vehicle %s: parameter %s is invalid (%s)\n", c->vehicle_path,
                ve.field ? ve.field : "?", ms_vehicle_status_name(ve.code));
        return USAGE_ERR;
    }
    if (g_vehicle_buf.n_axles != 4) {
        fprintf(stderr, "steeropt: --vehicle %s: %u axles (allowed: 4, the 8-gene problems)\n", c->vehicle_path,
                (unsigned)g_vehicle_buf.n_axles);
        return USAGE_ERR;
    }
    g_vehicle = &g_vehicle_buf;
    return 0;
}

/* Resume: load the header, check the problem, take its settings. */
static int resume_header(common_opts *c, const char *problem, ms_ckpt_header *h)
{
    if (c->ga_flags_given) {
        fprintf(stderr, "steeropt: --resume takes the GA settings from the checkpoint; only --threads, "
                        "--quiet and --max-gen (raising the limit) may be given with it\n");
        return USAGE_ERR;
    }
    char path[PATH_CAP], err[1200];
    if (path_in(path, sizeof path, c->resume_dir, "checkpoint.txt"))
        return USAGE_ERR;
    if (ms_ckpt_read_header(path, h, err, sizeof err)) {
        struct stat st;
        const int none = stat(path, &st) != 0 && errno == ENOENT;
        fprintf(stderr, "steeropt: --resume %s: %s%s\n", c->resume_dir, err,
                none ? " (no generation was checkpointed there: nothing to resume; start it again)" : "");
        return 1;
    }
    if (strcmp(h->problem, problem)) {
        fprintf(stderr, "steeropt: --resume %s: checkpoint is of problem '%s', not '%s'\n", c->resume_dir,
                h->problem, problem);
        return USAGE_ERR;
    }
    c->set = h->set;
    if (c->max_gen_given) {
        if (c->max_gen < h->set.max_gen) {
            fprintf(stderr, "steeropt: --max-gen %u with --resume %s: the run's limit is %u; it can be raised, not "
                            "lowered\n", c->max_gen, c->resume_dir, h->set.max_gen);
            return USAGE_ERR;
        }
        c->set.max_gen = c->max_gen;
    }
    const char *veh = ms_ckpt_extra(h, "vehicle");
    if (!veh) {
        fprintf(stderr, "steeropt: --resume %s: the checkpoint has no extra 'vehicle'\n", c->resume_dir);
        return 1;
    }
    if (strcmp(veh, "builtin")) {
        snprintf(g_vehicle_path, sizeof g_vehicle_path, "%s", veh);   /* fits: both hold an extra's value */
        c->vehicle_path = g_vehicle_path;
    }
    return 0;
}

static void common_defaults(common_opts *c)
{
    memset(c, 0, sizeof *c);
    ms_ga_settings_default(&c->set);
}

/* ---- subcommand options: one table per command ---------------------------- */

typedef enum {
    OPT_FLAG,   /* no value: *(int *)dst = 1 */
    OPT_ULL,    /* integer ulo .. uhi into unsigned long long */
    OPT_UINT,   /* integer ulo .. uhi into unsigned */
    OPT_F,      /* number lo .. hi into double */
    OPT_CHOICE, /* one of the words of choices ("a, b"): its index into int */
    OPT_CUSTOM, /* parse(opt, value, dst) */
} opt_kind;

typedef struct {
    const char *name;
    opt_kind kind;
    void *dst;
    unsigned long long ulo, uhi;
    double lo, hi;
    const char *choices;
    int (*parse)(const char *opt, const char *val, void *dst);
    int problem; /* part of the problem setup: refused with --resume like a GA setting */
    int not_with_resume;
    int *given; /* optional: set to 1 when the option is given */
} cmd_opt;

#define CMD_MAX_OPTS 16
#define PARSED_HELP (-1)

/* The index of v among the comma-separated words of choices, -1 if none. */
static int choice_index(const char *choices, const char *v)
{
    if (!v)
        return -1;
    const size_t n = strlen(v);
    for (int k = 0;; k++) {
        const char *e = strchr(choices, ',');
        const size_t len = e ? (size_t)(e - choices) : strlen(choices);
        if (len == n && !strncmp(choices, v, n))
            return k;
        if (!e)
            return -1;
        choices = e + 2;
    }
}

static int parse_opt(const cmd_opt *p, const char *o, const char *v)
{
    unsigned long long u;
    int k;
    switch (p->kind) {
    case OPT_FLAG:
        *(int *)p->dst = 1;
        return 0;
    case OPT_ULL:
        return parse_u(o, v, p->ulo, p->uhi, p->dst);
    case OPT_UINT:
        if (parse_u(o, v, p->ulo, p->uhi, &u))
            return USAGE_ERR;
        *(unsigned *)p->dst = (unsigned)u;
        return 0;
    case OPT_F:
        return parse_f(o, v, p->lo, p->hi, p->dst);
    case OPT_CHOICE:
        if ((k = choice_index(p->choices, v)) < 0)
            return bad_value(o, v, p->choices);
        *(int *)p->dst = k;
        return 0;
    case OPT_CUSTOM:
        return p->parse(o, v, p->dst) ? USAGE_ERR : 0;
    }
    return USAGE_ERR;
}

/* The command line of subcommand cmd: the common options, --help (help, then
 * common_help, on stdout), the command's own opts.  With --resume, the checkpoint
 * header into *h and its settings into *c (h NULL: the command cannot resume).
 * Returns 0, PARSED_HELP (exit 0) or the exit code of an error already reported. */
static int parse_cmdline(int argc, char **argv, const char *cmd, const char *help, const cmd_opt *opts,
                         size_t n_opts, common_opts *c, ms_ckpt_header *h)
{
    int seen[CMD_MAX_OPTS] = {0};
    if (n_opts > CMD_MAX_OPTS)
        return 1;
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        const int r = parse_common(argc, argv, &i, c);
        if (r == 2)
            return USAGE_ERR;
        if (r == 0)
            continue;
        if (!strcmp(o, "--help") || !strcmp(o, "-h")) {
            fputs(help, stdout);
            fputs(common_help, stdout);
            return PARSED_HELP;
        }
        size_t k = 0;
        while (k < n_opts && strcmp(o, opts[k].name))
            k++;
        if (k == n_opts) {
            fprintf(stderr, "steeropt %s: unknown option '%s' (see --help)\n", cmd, o);
            return USAGE_ERR;
        }
        if (parse_opt(&opts[k], o, v))
            return USAGE_ERR;
        seen[k] = 1;
        if (opts[k].given)
            *opts[k].given = 1;
        if (opts[k].problem)
            c->ga_flags_given = 1;
        if (opts[k].kind != OPT_FLAG)
            i++;
    }
    if (!c->resume_dir)
        return 0;
    if (!h) {
        fprintf(stderr, "steeropt %s: --resume is not supported (each run is short; rerun)\n", cmd);
        return USAGE_ERR;
    }
    for (size_t k = 0; k < n_opts; k++)
        if (seen[k] && opts[k].not_with_resume) {
            fprintf(stderr, "steeropt: %s cannot be combined with --resume\n", opts[k].name);
            return USAGE_ERR;
        }
    return resume_header(c, cmd, h);
}

#define ARRAY_LEN(a) (sizeof(a) / sizeof((a)[0]))

/* The run's app: its checkpoint problem name and the vehicle extra every problem records. */
static int app_init(app *a, const char *name, const common_opts *c)
{
    memset(a, 0, sizeof *a);
    a->name = name;
    return add_vehicle_extra(a, c);
}

/* A problem refused its set-up: say why (every other input is range-checked before). */
static int need_4_axles(void)
{
    if (g_vehicle->n_axles != 4)
        fprintf(stderr, "steeropt: the vehicle must have 4 axles (it has %u)\n", (unsigned)g_vehicle->n_axles);
    else
        fprintf(stderr, "steeropt: the problem refused its settings (a bias or time outside its range)\n");
    return 1;
}

/* ---- turn ----------------------------------------------------------------- */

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

static int cmd_turn(int argc, char **argv)
{
    common_opts c;
    common_defaults(&c);
    unsigned run = 0;
    int early = 0, bias_given = 0, penalty = 0;
    double b1 = 0.5;
    const cmd_opt opts[] = {
        {.name = "--run", .kind = OPT_UINT, .dst = &run, .ulo = 1, .uhi = 6, .not_with_resume = 1},
        {.name = "--bias", .kind = OPT_F, .dst = &b1, .lo = 0.0, .hi = 1.0, .problem = 1, .given = &bias_given},
        {.name = "--fitness", .kind = OPT_CHOICE, .dst = &penalty, .choices = "biased, penalty", .problem = 1},
        {.name = "--early-stop", .kind = OPT_FLAG, .dst = &early, .problem = 1},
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
    if (!ms_prob_turn_init(&ta.t, g_vehicle, &to, kind, b1))
        return need_4_axles();
    ta.preset = run;
    app a;
    if (app_init(&a, "turn", &c))
        return 1;
    ms_prob_turn_problem(&ta.t, &a.prob);
    a.gene_name = ms_turn_gene_name;
    a.report = turn_report;
    a.files[0] = "best.cfg";
    a.files[1] = "turn.svg";
    a.files[2] = "turn.csv";
    a.ctx = &ta;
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

/* ---- dlc ------------------------------------------------------------------ */

static int parse_angles(const char *opt, const char *s, int32_t mdeg[8])
{
    double d[8];
    const int n = ms_text_numbers(s, d, 8);   /* the whole value, never cut */
    if (n != 8)
        return bad_value(opt, s, "exactly 8 comma-separated degrees L1,L2,L3,L4,R1,R2,R3,R4");
    for (int k = 0; k < 8; k++) {
        if (fabs(d[k]) > 60.0)
            return bad_value(opt, s, "8 comma-separated degrees in [-60, 60], L1..L4,R1..R4 thesis signs");
        mdeg[k] = (int32_t)lround(d[k] * 1000.0);
    }
    return 0;
}

typedef struct {
    ms_prob_dlc d;
    unsigned polish; /* --polish N: Nelder-Mead lane changes after the GA (0 = off) */
} dlc_app;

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
    const int ga_passed = ga->res[0].fitness >= 0.0;
    ms_lane_params lp;
    double arr[MS_LANE_N_PARAMS];
    ms_prob_dlc_params(&da->d, ga_best, &lp);
    ms_lane_params_to_array(&lp, arr);
    printf("ga_cost_mm=%.3f\nga_passed=%d\n", ga_cost, ga_passed);
    print_params("ga_best_params", arr, 2);
    int ga_enough = ga_passed;
    if (ga_passed && da->d.margin_mm > 0.0) {
        /* a clean pass, but with the margin asked for? */
        ms_dlc_result gr;
        const int ok = ms_prob_dlc_simulate(&da->d, ga_best, NULL, &gr) == MS_DLC_OK;
        const double gc = ok && gr.cost.have_clearance ? gr.cost.min_clearance_mm : -1e6;
        printf("ga_min_clearance_mm=%.1f\n", gc);
        ga_enough = gc >= da->d.margin_mm;
    }
    /* The GA (the thesis's, on its 0.01 grid, reset mutation) has no small steps; the pass region of
     * the open loop is thinner than its grid.  A run it ends without a clean pass goes on from its best
     * with the bounded Nelder-Mead refinement, which also ends at the first clean pass (docs/optimiser.md). */
    double final_genes[MS_DLC_GENES_MAX];
    memcpy(final_genes, ga_best, da->d.n_genes * sizeof final_genes[0]);
    int refined = 0, rc = 0;
    char path[PATH_CAP], err[256];
    if (da->polish && !ga_enough) {
        double pc;
        const unsigned pe = ms_prob_dlc_polish(&da->d, ga_best, da->polish, final_genes, &pc);
        ms_lane_params pl;
        ms_prob_dlc_params(&da->d, final_genes, &pl);
        double pa[MS_LANE_N_PARAMS];
        ms_lane_params_to_array(&pl, pa);
        printf("polish_evaluations=%u\npolished_cost_mm=%.3f\npolished_passed=%d\n", pe, pc, pc <= 0.0 ? 1 : 0);
        print_params("polished_params", pa, 6);
        if (path_in(path, sizeof path, dir, "polished_params.txt"))
            return -1;
        char cm[160];
        snprintf(cm, sizeof cm, "eq. 5.1 parameters a1,b1,c1,d1,a2,b2,c2,d2 after the refinement (steersim dlc "
                                "--params); cost %.3f mm", pc);
        if (write_params_file(path, cm, pa, 6))
            rc = -1;
        printf("polished_params_file=%s\n", path);
        refined = 1;
    }
    const int dec = refined ? 6 : 2;
    ms_prob_dlc_params(&da->d, final_genes, &lp);
    ms_lane_params_to_array(&lp, arr);
    printf("refined=%d\n", refined);
    print_params("best_params", arr, dec);
    printf("b1_mode=%s\nb1_s=%.*f\n", da->d.free_b1 ? "free" : "fixed", dec, lp.b1);
    const int32_t *m = da->d.angles_mdeg;
    printf("replay=steersim dlc --angles %g,%g,%g,%g,%g,%g,%g,%g --params %.*f,%.*f,%.*f,%.*f,%.*f,%.*f,%.*f,%.*f%s\n",
           m[0] / 1000.0, m[1] / 1000.0, m[2] / 1000.0, m[3] / 1000.0, m[4] / 1000.0, m[5] / 1000.0, m[6] / 1000.0,
           m[7] / 1000.0, dec, arr[0], dec, arr[1], dec, arr[2], dec, arr[3], dec, arr[4], dec, arr[5], dec, arr[6],
           dec, arr[7], da->d.opts.lane_basis == MS_DLC_BASIS_TRACK ? " --lane-basis track" : "");

    /* the final parameters' lane-change report, as steersim dlc prints it (cost=, passed=, ...) */
    const size_t cap = (size_t)(da->d.opts.duration_s / 0.01) + 8u;
    ms_trace_sample *buf = malloc(cap * sizeof *buf);
    if (!buf)
        return -1;
    ms_trace tr;
    ms_trace_init(&tr, buf, cap, 0.01, 4);
    ms_dlc_result r;
    ms_prob_dlc rep = da->d;
    rep.opts.stop_after_course = false; /* the report shows the whole run */
    const ms_dlc_status st = ms_prob_dlc_simulate(&rep, final_genes, &tr, &r);
    printf("dlc_status=%s\ncost_mm=%.3f\n", ms_dlc_status_name(st), r.cost_mm);
    ms_report_dlc(stdout, &rep.opts, &lp, &r);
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
        return bad_value(opt, s, "LO,HI with 0.5 <= LO <= HI <= 10 (s)");
    strcpy(buf, s);
    char *comma = strchr(buf, ',');
    *comma = '\0';
    double l, h;
    if (parse_f(opt, buf, 0.5, 10.0, &l) || parse_f(opt, comma + 1, 0.5, 10.0, &h))
        return USAGE_ERR;
    if (l > h)
        return bad_value(opt, s, "LO <= HI");
    *lo = l;
    *hi = h;
    return 0;
}

static int opt_angles(const char *opt, const char *val, void *mdeg)
{
    return parse_angles(opt, val, mdeg);
}

/* --config original|FILE: the maximum angles of METHOD.md 1.1 or of a steeropt best.cfg. */
static int opt_config(const char *opt, const char *val, void *dst)
{
    (void)opt;
    int32_t *mdeg = dst;
    if (val && !strcmp(val, "original")) {
        memcpy(mdeg, ms_maxangles_original.thesis_mdeg, 8 * sizeof *mdeg);
        return 0;
    }
    ms_maxangles ma;
    char err[512];
    if (!val || ms_cfgfile_load(val, &ma, err, sizeof err)) {
        fprintf(stderr, "steeropt: --config: %s\n", val ? err : "missing value");
        return USAGE_ERR;
    }
    if (ma.n_axles != 4) {
        fprintf(stderr, "steeropt: --config %s: %u axles (allowed: 4)\n", val, ma.n_axles);
        return USAGE_ERR;
    }
    memcpy(mdeg, ma.thesis_mdeg, 8 * sizeof *mdeg);
    return 0;
}

static int opt_b1_range(const char *opt, const char *val, void *dst)
{
    double *range = dst;
    return parse_b1_range(opt, val, &range[0], &range[1]);
}

static const char dlc_help[] =
    "usage: steeropt dlc [--angles L1,..,R4 | --config original|FILE] [options]\n"
    "Tune eq. 5.1 until the vehicle passes the NATO double lane change at 80 km/h cleanly (the run\n"
    "ends at the first clean pass, cost 0) with the given maximum angles (default: the thesis's\n"
    "lane-change angles L1 29, R1 26.5, L2 16, R2 13.6 deg).  Fitness = -cost (mm).  8 genes:\n"
    "b1 is free in a range around the time the CoG reaches the course (METHOD.md 5).\n"
    "  --angles L1,..,R4    maximum angles (deg, thesis signs)\n"
    "  --config original|FILE  maximum angles from METHOD.md 1.1 or a steeropt best.cfg\n"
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
    "  --margin MM          the refinement's pass also needs every corner at least MM inside its\n"
    "                       lane (min_clearance_mm >= MM; default 0 = the thesis's clean pass)\n";

static int cmd_dlc(int argc, char **argv)
{
    common_opts c;
    common_defaults(&c);
    /* lane-change GA settings of METHOD.md 5 */
    c.set.use_avg_target = false;
    c.set.use_best_target = true;
    c.set.best_target = 0.0;
    int32_t mdeg[8];
    double b1 = MS_LANE_B1_FIXED_S;
    int lane_track = 0;
    int free_b1_flag = 0, wide = 0, b1_given = 0, range_given = 0;
    unsigned long long polish = MS_DLC_POLISH_DEFAULT;
    double margin = 0.0;
    double b1_range[2] = {0.0, 0.0};
    memcpy(mdeg, ms_dlc_default_angles_mdeg, sizeof mdeg);
    const cmd_opt opts[] = {
        {.name = "--b1", .kind = OPT_F, .dst = &b1, .lo = 0.5, .hi = 10.0, .problem = 1, .given = &b1_given},
        {.name = "--polish", .kind = OPT_ULL, .dst = &polish, .ulo = 0, .uhi = 10000000, .problem = 1},
        {.name = "--margin", .kind = OPT_F, .dst = &margin, .lo = 0.0, .hi = 1000.0, .problem = 1},
        {.name = "--free-b1", .kind = OPT_FLAG, .dst = &free_b1_flag, .problem = 1},
        {.name = "--b1-range", .kind = OPT_CUSTOM, .dst = b1_range, .parse = opt_b1_range, .problem = 1,
         .given = &range_given},
        {.name = "--gene-ranges", .kind = OPT_CHOICE, .dst = &wide, .choices = "thesis, wide", .problem = 1},
        {.name = "--lane-basis", .kind = OPT_CHOICE, .dst = &lane_track, .choices = "width, track", .problem = 1},
        {.name = "--angles", .kind = OPT_CUSTOM, .dst = mdeg, .parse = opt_angles, .problem = 1},
        {.name = "--config", .kind = OPT_CUSTOM, .dst = mdeg, .parse = opt_config, .problem = 1},
    };
    ms_ckpt_header h;
    const int r = parse_cmdline(argc, argv, "dlc", dlc_help, opts, ARRAY_LEN(opts), &c, &h);
    if (r)
        return r == PARSED_HELP ? 0 : r;
    if (b1_given && (free_b1_flag || range_given)) {
        fprintf(stderr, "steeropt dlc: --b1 fixes b1; it cannot be combined with %s\n",
                free_b1_flag ? "--free-b1" : "--b1-range");
        return USAGE_ERR;
    }
    int free_b1 = !b1_given;
    if (c.resume_dir) {
        /* the problem's settings from the checkpoint, each range-checked: never guessed */
        char err[300] = "";
        const char *s = ms_ckpt_extra(&h, "angles_deg");
        if (!s || parse_angles("checkpoint angles_deg", s, mdeg))
            return 1;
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
        /* absent: no refinement, no margin */
        uint64_t pol = 0;
        if (ms_ckpt_extra_uint(&h, "polish", 0, 10000000, &pol, err, sizeof err) < 0 ||
            ms_ckpt_extra_number(&h, "margin_mm", 0.0, 1000.0, &margin, err, sizeof err) < 0) {
            fprintf(stderr, "steeropt: --resume %s: %s\n", c.resume_dir, err);
            return 1;
        }
        polish = pol;
    }
    dlc_app da;
    ms_dlc_opts o;
    ms_dlc_opts_default(&o);
    o.stop_after_course = true; /* the cost is complete once every corner has left the course */
    o.lane_basis = lane_track ? MS_DLC_BASIS_TRACK : MS_DLC_BASIS_WIDTH;
    if (free_b1 && !range_given)
        ms_prob_dlc_b1_range(&o, &b1_range[0], &b1_range[1]);
    if (setup_vehicle(&c))
        return USAGE_ERR;
    const ms_dlc_ranges ranges = wide ? ms_dlc_ranges_wide() : ms_dlc_ranges_thesis();
    if (!ms_prob_dlc_init_ex(&da.d, g_vehicle, &o, mdeg, b1, free_b1 != 0, b1_range[0], b1_range[1], &ranges))
        return need_4_axles();
    /* the steering configuration is checked before the GA: with a refused one every
     * evaluation would fail and the run report a meaningless best */
    {
        ms_steer_cfg cfg;
        ms_cfg_result cres;
        if (ms_turn_steer_cfg(g_vehicle, mdeg, &cfg, &cres) != MS_CFG_OK) {
            fprintf(stderr, "steeropt dlc: the maximum angles %.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f are not a valid "
                            "steering configuration: %s (%s)\n",
                    mdeg[0] / 1000.0, mdeg[1] / 1000.0, mdeg[2] / 1000.0, mdeg[3] / 1000.0, mdeg[4] / 1000.0,
                    mdeg[5] / 1000.0, mdeg[6] / 1000.0, mdeg[7] / 1000.0, ms_config_error_name(cres.code),
                    cres.field ? cres.field : "?");
            return USAGE_ERR;
        }
    }
    app a;
    if (app_init(&a, "dlc", &c))
        return 1;
    ms_prob_dlc_problem(&da.d, &a.prob);
    a.gene_name = free_b1 ? ms_dlc_gene_name_free_b1 : ms_dlc_gene_name;
    a.report = dlc_report;
    a.files[0] = "best_params.txt";
    a.files[1] = "dlc.svg";   /* polished_params.txt only when the refinement ran: not listed */
    a.ctx = &da;
    add_extra(&a, "angles_deg", "%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f", mdeg[0] / 1000.0, mdeg[1] / 1000.0,
              mdeg[2] / 1000.0, mdeg[3] / 1000.0, mdeg[4] / 1000.0, mdeg[5] / 1000.0, mdeg[6] / 1000.0,
              mdeg[7] / 1000.0);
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
    add_extra(&a, "polish", "%llu", polish);
    add_extra(&a, "margin_mm", "%s", shortest_g(g1, sizeof g1, margin));
    da.polish = (unsigned)polish;
    da.d.margin_mm = margin;
    return run_ga(&a, &c, "build/steeropt-dlc");
}

/* ---- calibrate ------------------------------------------------------------ */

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
    ms_atomic_file af;
    if (ms_atomic_open(&af, path) != 0) {
        fprintf(stderr, "steeropt: %s: %s\n", path, ms_atomic_strerror(errno));
        return -1;
    }
    fprintf(af.f, "# steeropt calibrate: fitted parameters of the reference 8x8 (METHOD.md 1.1)\n");
    for (unsigned k = 0; k < MS_CALIB_GENES; k++)
        fprintf(af.f, "%s = %.6g\n", ms_calib_gene_name(k), x[k]);
    for (unsigned i = 0; i < MS_CALIB_FIGURES; i++)
        fprintf(af.f, "# %s = %.6g (target %.6g, residual %.3g)\n", ms_calib_figure_name(i), fig[i],
                ms_calib_target[i], fig[i] - ms_calib_target[i]);
    printf("calibrated_file=%s\n", path);
    if (ms_atomic_commit(&af) != 0) {
        fprintf(stderr, "steeropt: %s: %s\n", path, ms_atomic_strerror(errno));
        return -1;
    }
    return 0;
}

static const char calib_help[] =
    "usage: steeropt calibrate [--polish N] [options]\n"
    "Fit the reference vehicle's unknown parameters (track, axle-position scale, tire\n"
    "cornering-stiffness scale, CoG height, roll stiffness) so that the original\n"
    "configuration reproduces\n"
    "METHOD.md 1.1 (7432.84 mm, 4.6 deg, 0.202 g, 3.658 deg).  Defaults: tournament,\n"
    "sbx, polynomial, population 40, 60 generations, then N (default 300) Nelder-Mead\n"
    "turn runs from the GA's best.\n";

static int cmd_calibrate(int argc, char **argv)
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
    const cmd_opt opts[] = {
        {.name = "--polish", .kind = OPT_UINT, .dst = &ca.polish, .ulo = 0, .uhi = 100000},
    };
    ms_ckpt_header h;
    const int r = parse_cmdline(argc, argv, "calibrate", calib_help, opts, ARRAY_LEN(opts), &c, &h);
    if (r)
        return r == PARSED_HELP ? 0 : r;
    ms_turn_opts to;
    ms_turn_opts_default(&to);
    if (setup_vehicle(&c))
        return USAGE_ERR;
    if (!ms_prob_calib_init(&ca.cal, g_vehicle, &to))
        return need_4_axles();
    app a;
    if (app_init(&a, "calibrate", &c))
        return 1;
    ms_prob_calib_problem(&ca.cal, &a.prob);
    a.gene_name = ms_calib_gene_name;
    a.report = calib_report;
    a.files[0] = "calibrated.txt";
    a.ctx = &ca;
    return run_ga(&a, &c, "build/steeropt-calibrate");
}

/* ---- sphere (synthetic) --------------------------------------------------- */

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

static int cmd_sphere(int argc, char **argv)
{
    common_opts c;
    common_defaults(&c);
    c.set.use_avg_target = false;
    c.set.use_best_target = false;
    sphere_app sa;
    memset(&sa, 0, sizeof sa);
    const cmd_opt opts[] = {
        {.name = "--eval-delay-us", .kind = OPT_UINT, .dst = &sa.delay_us, .ulo = 0, .uhi = 10000000},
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
    app a;
    if (app_init(&a, "sphere", &c))
        return 1;
    a.prob.n_genes = 8;
    a.prob.lo = sa.lo;
    a.prob.hi = sa.hi;
    a.prob.grid = sa.grid;
    a.prob.eval = sphere_eval;
    a.prob.ctx = &sa;
    a.gene_name = sphere_gene_name;
    a.ctx = &sa;
    add_extra(&a, "eval_delay_us", "%u", sa.delay_us);
    return run_ga(&a, &c, "build/steeropt-sphere");
}


/* ---- sweep (METHOD.md 6: many optimisations with different biases) ------ */

/* Run one GA to its end without files; best genes to *best, its result to *res. */
static int run_quiet(const ms_ga_settings *set, const ms_ga_problem *prob, ms_ga_pool *pool, double *best,
                     ms_ga_eval *res, uint32_t *gens, uint64_t *evals, ms_ga_termination *term)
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
    while (t == MS_GA_RUNNING && !g_stop)
        if (ms_ga_step(&ga, &t) != MS_GA_OK) {
            free(mem);
            return -1;
        }
    memcpy(best, ms_ga_genes(&ga, 0), prob->n_genes * sizeof(double));
    *res = ga.res[0];
    *gens = ga.generation;
    *evals = ga.evaluations;
    *term = t;
    free(mem);
    return g_stop ? -1 : 0;
}

#define SWEEP_MAX 32

typedef struct {
    double b1[SWEEP_MAX];
    int n;
} bias_list;

/* --b1 LIST: 1 .. SWEEP_MAX comma-separated biases in [0, 1], read whole. */
static int opt_bias_list(const char *opt, const char *val, void *dst)
{
    bias_list *l = dst;
    l->n = ms_text_numbers(val, l->b1, SWEEP_MAX);
    if (l->n < 1) {
        l->n = 0;
        return bad_value(opt, val, "1 to 32 comma-separated biases in [0, 1]");
    }
    for (int i = 0; i < l->n; i++)
        if (!(l->b1[i] >= 0.0 && l->b1[i] <= 1.0))
            return bad_value(opt, val, "1 to 32 comma-separated biases in [0, 1]");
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

static int cmd_sweep(int argc, char **argv)
{
    common_opts c;
    common_defaults(&c);
    /* every bias runs to the generation limit or the stall: a J >= 0 stop would end the
     * low-b1 runs early and make the points of the trade-off incomparable */
    c.set.use_avg_target = false;
    c.set.use_best_target = false;
    bias_list bl;
    bl.n = 0;
    unsigned long long dlc_gens = 0, n_seeds = 1;
    double dlc_b1 = MS_LANE_B1_FIXED_S;
    int dlc_track = 0, dlc_b1_given = 0;
    const cmd_opt opts[] = {
        {.name = "--b1", .kind = OPT_CUSTOM, .dst = &bl, .parse = opt_bias_list},
        {.name = "--seeds", .kind = OPT_ULL, .dst = &n_seeds, .ulo = 1, .uhi = 100},
        {.name = "--lane-basis", .kind = OPT_CHOICE, .dst = &dlc_track, .choices = "width, track"},
        {.name = "--dlc-b1", .kind = OPT_F, .dst = &dlc_b1, .lo = 0.5, .hi = 10.0, .given = &dlc_b1_given},
        {.name = "--dlc-gens", .kind = OPT_ULL, .dst = &dlc_gens, .ulo = 0, .uhi = 1000},
    };
    const int r = parse_cmdline(argc, argv, "sweep", sweep_help, opts, ARRAY_LEN(opts), &c, NULL);
    if (r)
        return r == PARSED_HELP ? 0 : r;
    double *const b1s = bl.b1;
    int nb = bl.n;
    if (nb == 0)
        for (nb = 0; nb < 6; nb++)
            b1s[nb] = 0.3 + 0.1 * nb;
    if (setup_vehicle(&c))
        return USAGE_ERR;
    ms_turn_opts to;
    ms_turn_opts_default(&to);
    /* everything checked before the first of many runs: the settings of both GAs
     * on their problems, the vehicle, the output directory (locked for this run) */
    {
        ms_prob_turn t;
        ms_ga_problem p;
        const char *field = NULL;
        if (!ms_prob_turn_init(&t, g_vehicle, &to, MS_TURN_FIT_BIASED, b1s[0]))
            return need_4_axles();
        ms_prob_turn_problem(&t, &p);
        if (ms_ga_check(&c.set, &p, &field) != MS_GA_OK) {
            fprintf(stderr, "steeropt: setting %s is not allowed for the turning optimisation\n", field);
            return USAGE_ERR;
        }
        if (dlc_gens > 0) {
            ms_prob_dlc d;
            ms_dlc_opts dop;
            ms_dlc_opts_default(&dop);
            ms_ga_settings ds = c.set;
            ds.max_gen = (uint32_t)dlc_gens;
            ds.selection = MS_GA_SEL_FITTEST_HALF;
            ds.pairing = MS_GA_PAIR_RANDOM;
            ds.mating = MS_GA_MATE_SINGLE_POINT;
            ds.mutation = MS_GA_MUT_RESET;
            if (!ms_prob_dlc_init(&d, g_vehicle, &dop, ms_maxangles_original.thesis_mdeg, dlc_b1))
                return need_4_axles();
            ms_prob_dlc_problem(&d, &p);
            if (ms_ga_check(&ds, &p, &field) != MS_GA_OK) {
                fprintf(stderr, "steeropt: setting %s is not allowed for the lane-change GA (--dlc-gens, %u genes)\n",
                        field, p.n_genes);
                return USAGE_ERR;
            }
        }
    }
    const char *dir = c.out_dir ? c.out_dir : "build/steeropt-sweep";
    ms_outdir od;
    if (open_out_dir(&od, "--out", dir, c.quiet))
        return 1;
    const unsigned threads = c.threads ? c.threads : ms_ga_pool_cores();
    ms_ga_pool pool;
    if (ms_ga_pool_start(&pool, threads)) {
        ms_outdir_close(&od);
        return 1;
    }
    stop_on_signals();
    double rad[SWEEP_MAX], slip[SWEEP_MAX], cost[SWEEP_MAX], J[SWEEP_MAX], genes[SWEEP_MAX][8];
    int passed[SWEEP_MAX];
    int rc = 0;
    const double t0 = now_s();
    for (int b = 0; b < nb && rc == 0; b++) {
        ms_prob_turn t;
        ms_prob_turn_init(&t, g_vehicle, &to, MS_TURN_FIT_BIASED, b1s[b]);
        ms_ga_problem p;
        ms_prob_turn_problem(&t, &p);
        const char *field;
        if (ms_ga_check(&c.set, &p, &field) != MS_GA_OK) {
            fprintf(stderr, "steeropt: setting %s is not allowed\n", field);
            rc = USAGE_ERR;
            break;
        }
        ms_ga_eval e = {-INFINITY, INFINITY};
        uint32_t gens = 0;
        uint64_t evals = 0;
        ms_ga_termination term = MS_GA_RUNNING;
        /* several seeds per bias, keep the best: one GA run of P 20 can stop in a local
         * optimum (run 4 of the thesis did), which would bend the trade-off curve */
        for (unsigned long long k = 0; k < n_seeds && rc == 0; k++) {
            ms_ga_settings sk = c.set;
            sk.seed = c.set.seed + k;
            double gk[8];
            ms_ga_eval ek;
            uint32_t gk_gens;
            uint64_t ek_evals;
            ms_ga_termination tk;
            if (run_quiet(&sk, &p, &pool, gk, &ek, &gk_gens, &ek_evals, &tk)) {
                rc = 1;
                break;
            }
            evals += ek_evals;
            if (k == 0 || ek.fitness > e.fitness) {
                e = ek;
                memcpy(genes[b], gk, sizeof gk);
                gens = gk_gens;
                term = tk;
            }
        }
        if (rc)
            break;
        ms_turn_result tr;
        if (ms_prob_turn_simulate(&t, genes[b], NULL, &tr) != MS_TURN_OK) {
            rc = 1;
            break;
        }
        rad[b] = tr.radius_mm;
        slip[b] = tr.max_slip_deg;
        J[b] = e.fitness;
        /* the lane change with this configuration's maximum angles */
        int32_t mdeg[8];
        ms_prob_turn_mdeg(genes[b], mdeg);
        ms_dlc_opts dop;
        ms_dlc_opts_default(&dop);
        dop.lane_basis = dlc_track ? MS_DLC_BASIS_TRACK : MS_DLC_BASIS_WIDTH;
        ms_dlc_result dr;
        if (dlc_gens == 0) {
            const ms_dlc_status ds = ms_dlc_run_local(g_vehicle, &dop, &ms_lane_params_example, mdeg, NULL, &dr);
            cost[b] = ds == MS_DLC_OK ? dr.cost_mm : NAN;
            passed[b] = ds == MS_DLC_OK && dr.passed;
        } else {
            ms_prob_dlc d;
            dop.stop_after_course = true;
            double blo, bhi;
            ms_prob_dlc_b1_range(&dop, &blo, &bhi);
            ms_prob_dlc_init_ex(&d, g_vehicle, &dop, mdeg, dlc_b1, !dlc_b1_given, blo, bhi, NULL);
            ms_ga_problem pd;
            ms_prob_dlc_problem(&d, &pd);
            ms_ga_settings ds = c.set;
            ds.max_gen = (uint32_t)dlc_gens;
            ds.use_avg_target = false;
            ds.use_best_target = true;
            ds.best_target = 0.0;
            ds.selection = MS_GA_SEL_FITTEST_HALF;
            ds.pairing = MS_GA_PAIR_RANDOM;
            ds.mating = MS_GA_MATE_SINGLE_POINT;
            ds.mutation = MS_GA_MUT_RESET;
            double dg[MS_DLC_GENES_MAX];
            ms_ga_eval de;
            uint32_t dgen;
            uint64_t dev;
            ms_ga_termination dterm;
            if (run_quiet(&ds, &pd, &pool, dg, &de, &dgen, &dev, &dterm)) {
                rc = 1;
                break;
            }
            cost[b] = -de.fitness;
            passed[b] = de.fitness >= 0.0;
        }
        if (!c.quiet)
            fprintf(stderr, "b1=%.2f: radius %.1f mm, max slip %.3f deg, J %.4f (best run: %u generations, %s; "
                            "%" PRIu64 " evaluations), lane change cost %.1f mm\n",
                    b1s[b], rad[b], slip[b], J[b], gens, ms_ga_termination_name(term), evals, cost[b]);
    }
    ms_ga_pool_stop(&pool);
    if (rc) {
        ms_outdir_close(&od);
        return g_stop ? 130 : rc;
    }
    printf("problem=sweep\nsettings=pop %u, %s, %s, %s, %s, seed %" PRIu64 "\nthreads=%u\nwall_s=%.3f\n",
           c.set.pop, ms_ga_selection_name(c.set.selection), ms_ga_pairing_name(c.set.pairing),
           ms_ga_mating_name(c.set.mating), ms_ga_mutation_name(c.set.mutation), c.set.seed, threads,
           now_s() - t0);
    printf("seeds_per_bias=%llu\nlane_basis=%s\n", n_seeds, dlc_track ? "track" : "width");
    printf("dlc_test=%s\n", dlc_gens ? "lane-change GA per configuration" : "hand-picked lane-change function");
    for (int b = 0; b < nb; b++)
        printf("b1_%.2f_radius_mm=%.3f\nb1_%.2f_max_slip_deg=%.4f\nb1_%.2f_fitness=%.6f\nb1_%.2f_dlc_cost_mm=%.3f\n"
               "b1_%.2f_dlc_passed=%d\n",
               b1s[b], rad[b], b1s[b], slip[b], b1s[b], J[b], b1s[b], cost[b], b1s[b], passed[b]);
    char path[PATH_CAP];
    if (path_in(path, sizeof path, dir, "sweep.csv")) {
        ms_outdir_close(&od);
        return 1;
    }
    ms_atomic_file af;
    if (ms_atomic_open(&af, path) == 0) {
        FILE *f = af.f;
        fprintf(f, "b1,radius_mm,max_slip_deg,fitness,dlc_cost_mm,dlc_passed,L1,L2,L3,L4,R1,R2,R3,R4\n");
        for (int b = 0; b < nb; b++) {
            fprintf(f, "%.3f,%.3f,%.4f,%.6f,%.3f,%d", b1s[b], rad[b], slip[b], J[b], cost[b], passed[b]);
            for (int k = 0; k < 8; k++)
                fprintf(f, ",%.1f", genes[b][k]);
            fputc('\n', f);
        }
        if (ms_atomic_commit(&af))
            rc = 1;
    } else {
        rc = 1;
    }
    if (rc)
        fprintf(stderr, "steeropt: %s: %s\n", path, ms_atomic_strerror(errno));
    printf("sweep_csv=%s\n", path);
    /* the trade-off: max slip against radius, one point per bias, and the original
     * configuration for reference */
    ms_turn_result orig;
    double ox = NAN, oy = NAN;
    if (ms_turn_run_local(g_vehicle, &to, ms_maxangles_original.thesis_mdeg, NULL, &orig) == MS_TURN_OK) {
        ox = orig.radius_mm;
        oy = orig.max_slip_deg;
        printf("original_radius_mm=%.3f\noriginal_max_slip_deg=%.4f\n", ox, oy);
    }
    double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
    ms_svg_extend_range(&xlo, &xhi, rad, 1, (size_t)nb);
    ms_svg_extend_range(&ylo, &yhi, slip, 1, (size_t)nb);
    ms_svg_extend_range(&xlo, &xhi, &ox, 1, 1);
    ms_svg_extend_range(&ylo, &yhi, &oy, 1, 1);
    ms_svg_nice_range(&xlo, &xhi);
    ms_svg_nice_range(&ylo, &yhi);
    if (path_in(path, sizeof path, dir, "tradeoff.svg")) {
        ms_outdir_close(&od);
        return 1;
    }
    ms_svg sv;
    if (ms_svg_open(&sv, path, 800, 500, "radius / slip trade-off over the bias b1")) {
        ms_svg_panel(&sv, 80, 50, 680, 380, xlo, xhi, ylo, yhi, "optimised configurations by radius bias b1",
                     "curb-to-curb radius (mm)", "max tire slip (deg)");
        ms_svg_line(&sv, rad, 1, slip, 1, (size_t)nb, "#1f77b4", 1.0, "4,3", NULL);
        ms_svg_markers(&sv, rad, 1, slip, 1, (size_t)nb, "#1f77b4", 'o', 6.0, "GA best per b1");
        if (isfinite(ox))
            ms_svg_markers(&sv, &ox, 1, &oy, 1, 1, "#d62728", 'x', 8.0, "original configuration (1.1)");
        for (int b = 0; b < nb; b++) {
            char lab[48];
            snprintf(lab, sizeof lab, "b1 %.2f%s", b1s[b], passed[b] ? " (DLC pass)" : "");
            ms_svg_text(&sv, rad[b], slip[b], "start", lab);
        }
        ms_svg_legend_at(&sv, 95.0, 370.0); /* bottom left: the points run top left to bottom right */
        if (!ms_svg_close(&sv))
            rc = 1;
    } else {
        rc = 1;
    }
    printf("tradeoff_svg=%s\n", path);
    printf("\n%6s %12s %12s %10s %14s\n", "b1", "radius (mm)", "slip (deg)", "J", "DLC cost (mm)");
    for (int b = 0; b < nb; b++)
        printf("%6.2f %12.1f %12.3f %10.4f %14.1f%s\n", b1s[b], rad[b], slip[b], J[b], cost[b],
               passed[b] ? "  pass" : "");
    ms_outdir_close(&od);
    return rc;
}

/* ---- main ----------------------------------------------------------------- */

static void usage(FILE *f)
{
    fprintf(f, "usage: steeropt COMMAND [options]\n"
               "commands:\n"
               "  turn       optimise the 8 maximum angles for the steady turn (--run 1..6: Table 4.4)\n"
               "  dlc        tune the lane-change steering function for given maximum angles\n"
               "  calibrate  fit the reference vehicle's unknowns to METHOD.md 1.1\n"
               "  sweep      one turning optimisation per bias b1: trade-off + lane-change test\n"
               "  sphere     synthetic problem (tests, engine benchmark)\n"
               "run 'steeropt COMMAND --help' for the options of a command\n");
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return USAGE_ERR;
    }
    char aerr[600];
    if (ms_text_args_ok(argc, argv, aerr, sizeof aerr) != 0) {
        fprintf(stderr, "steeropt: %s\n", aerr);
        return USAGE_ERR;
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
        usage(stdout);
        return 0;
    }
    int rc;
    if (!strcmp(argv[1], "turn"))
        rc = cmd_turn(argc - 1, argv + 1);
    else if (!strcmp(argv[1], "dlc"))
        rc = cmd_dlc(argc - 1, argv + 1);
    else if (!strcmp(argv[1], "calibrate"))
        rc = cmd_calibrate(argc - 1, argv + 1);
    else if (!strcmp(argv[1], "sweep"))
        rc = cmd_sweep(argc - 1, argv + 1);
    else if (!strcmp(argv[1], "sphere"))
        rc = cmd_sphere(argc - 1, argv + 1);
    else {
        fprintf(stderr, "steeropt: unknown command '%s' (allowed: turn, dlc, calibrate, sweep, sphere)\n", argv[1]);
        return USAGE_ERR;
    }
    fflush(stdout);
    return rc;
}
