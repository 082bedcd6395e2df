/* steeropt_front.c - `steeropt front`: the whole radius/slip trade-off in one run (METHOD.md 6,
 * the thesis's future work): NSGA-II on the turning study's genes with two objectives (the
 * curb-to-curb radius and the maximum tire slip of the full steady turn), then every point of
 * the front through the double lane change with steeropt dlc's search, bounded by --dlc-budget,
 * points in parallel; the report as key=value lines, front.csv, one best.cfg per point, plots
 * and one self-contained HTML page.  Resumable (checkpoint.txt after every generation,
 * front_checks.txt after every lane-change check); --shard I/N checks one share of the points
 * and `steeropt merge` joins the shards into exactly the unsharded run's files and report. */
/* realpath() is XSI */
#define _XOPEN_SOURCE 700

#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "ms_atomic_file.h"
#include "ms_cfgfile.h"
#include "ms_dlc.h"
#include "ms_dlc_search.h"
#include "ms_front_checks.h"
#include "ms_front_html.h"
#include "ms_nsga2.h"
#include "ms_nsga2_ckpt.h"
#include "ms_prob_dlc.h"
#include "ms_prob_front.h"
#include "ms_prob_turn.h"
#include "ms_report.h"
#include "ms_shard.h"
#include "ms_svg.h"
#include "ms_sweep_csv.h"
#include "ms_textfile.h"
#include "ms_turn.h"
#include "steeropt.h"

/* Defaults: measured on the reference 8x8 (docs/optimiser.md, "The trade-off front"). */
#define FRONT_POP 40u
#define FRONT_GENS 150u
#define FRONT_DLC_BUDGET 1000u
#define FRONT_HV_REF_RADIUS_MM 8000.0
#define FRONT_HV_REF_SLIP_DEG 6.0
#define FRONT_MARKS_MAX 24u

typedef struct {
    double b1, genes[MS_TURN_GENES];
    double radius_mm, max_slip_deg;   /* from its turn (NaN when it failed) */
} sweep_mark;

typedef struct {
    common_opts c;
    uint64_t dlc_budget;
    double margin_mm;
    double hv_ref[2];
    ms_shard shard;
    const char *html_path;
    const char *sweep_path;
    const char *dir;
    uint32_t n_marks;
    sweep_mark marks[FRONT_MARKS_MAX];
    /* the run */
    ms_turn_opts to;
    ms_prob_front pf;
    ms_nsga2_problem np;
    ms_nsga2 a;
    void *mem;
    ms_ga_pool pool;
    int pool_up;
    unsigned threads;
    ms_ckpt_kv extra[MS_CKPT_MAX_EXTRA];
    uint32_t n_extra;
    /* the front and its checks */
    uint32_t n_front;
    uint32_t *slot;                   /* population slots of the points, by radius */
    ms_front_check *chk;
    uint32_t *todo, n_todo, n_done_now;
    uint64_t front_hash;              /* FNV-1a of checkpoint.txt: what the checks were made for */
    pthread_mutex_t mu;
    double t0;
} front_study;

static front_study g_front; /* large; one per process */

static const char front_help[] =
    "usage: steeropt front [options]\n"
    "The whole trade-off between curb-to-curb radius and maximum tire slip of the 10 km/h steady\n"
    "turn in one run (NSGA-II on the 8 maximum angles, Table 4.2 limits, outer below inner), then\n"
    "every point of the front through the NATO double lane change at 80 km/h with the search of\n"
    "steeropt dlc (its GA, then its refinement), points in parallel.\n"
    "  --dlc-budget N       lane changes at most per point (default 1000; 0 = no lane-change checks;\n"
    "                       else at least 200): the GA gets a quarter, the refinement the rest\n"
    "  --margin MM          the refinement's pass also needs every corner MM inside (default 0)\n"
    "  --hv-ref R,S         the hypervolume's reference point: radius (mm), slip (deg)\n"
    "                       (default 8000,6: no useful configuration is worse in either)\n"
    "  --sweep FILE         mark (and check against the front) a steeropt sweep's sweep.csv\n"
    "  --html FILE          write the report page (one self-contained HTML file)\n"
    "  --shard I/N          check only the points k (0-based) with k mod N = I-1 (1 <= I <= N);\n"
    "                       every shard finds the same front; steeropt merge joins the shards\n"
    "NSGA-II settings are the common --pop (even, default 40), --max-gen (default 150), --mating\n"
    "(default single-point), --mutation (default reset), --mutation-rate, --seed; selection is by\n"
    "rank and crowding distance, so --selection, --pairing, --elite, --tournament, --stall-gen and\n"
    "the targets do not apply.  --resume DIR takes every NSGA-II setting from the checkpoint\n"
    "(--max-gen included: a longer run is a new run).\n";

/* ---- small helpers ------------------------------------------------------------------- */

static void add_kv(front_study *fs, const char *key, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void add_kv(front_study *fs, const char *key, const char *fmt, ...)
{
    if (fs->n_extra >= MS_CKPT_MAX_EXTRA)
        return;
    ms_ckpt_kv *kv = &fs->extra[fs->n_extra++];
    snprintf(kv->key, sizeof kv->key, "%s", key);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(kv->value, sizeof kv->value, fmt, ap);
    va_end(ap);
}

static const double *pt_genes(const front_study *fs, uint32_t i) { return ms_nsga2_genes(&fs->a, fs->slot[i]); }
static const double *pt_obj(const front_study *fs, uint32_t i) { return ms_nsga2_obj(&fs->a, fs->slot[i]); }

/* "R,S" for --hv-ref: two finite numbers, R in 1000..100000 mm, S in 0.01..90 deg. */
static int opt_hv_ref(const char *prog, const char *opt, const char *val, void *dst)
{
    double v[3];
    double *ref = dst;
    const int n = val ? ms_cli_numbers(val, v, 3) : -1;
    if (n != 2 || !(v[0] >= 1000.0 && v[0] <= 100000.0) || !(v[1] >= 0.01 && v[1] <= 90.0))
        return ms_cli_bad_value(prog, opt, val, "R,S: radius 1000 .. 100000 mm, slip 0.01 .. 90 deg");
    ref[0] = v[0];
    ref[1] = v[1];
    return 0;
}

static int opt_shard(const char *prog, const char *opt, const char *val, void *dst)
{
    if (ms_shard_parse(val, dst))
        return ms_cli_bad_value(prog, opt, val, "I/N with 1 <= I <= N <= 4096");
    return 0;
}

/* The GA settings NSGA-II has no use for must be left at their defaults. */
static int refuse_ga_only(const ms_ga_settings *s)
{
    ms_ga_settings d;
    ms_ga_settings_default(&d);
    const char *opt = s->selection != d.selection ? "--selection"
                      : s->pairing != d.pairing ? "--pairing"
                      : s->n_elite != d.n_elite ? "--elite"
                      : s->tournament_size != d.tournament_size ? "--tournament"
                      : s->stall_gen != d.stall_gen ? "--stall-gen"
                      : (s->use_avg_target != false) ? "--avg-target"
                      : (s->use_best_target != false) ? "--best-target" : NULL;
    if (!opt)
        return 0;
    fprintf(stderr, "steeropt front: %s does not apply: NSGA-II selects by rank and crowding distance and runs to "
                    "--max-gen\n", opt);
    return USAGE_ERR;
}

/* ---- the sweep's configurations -------------------------------------------------------- */

/* sweep.csv of steeropt sweep: b1 and the eight angles of every row (sim/ms_sweep_csv.h; the figures
 * are recomputed). */
static int load_sweep(front_study *fs, const char *path)
{
    char err[800];
    ms_sweep_config cf[FRONT_MARKS_MAX];
    uint32_t n = 0;
    fs->n_marks = 0;
    if (ms_sweep_csv_read(path, &fs->pf.base, cf, FRONT_MARKS_MAX, &n, err, sizeof err)) {
        fprintf(stderr, "steeropt front: --sweep %s\n", err);
        return USAGE_ERR;
    }
    for (uint32_t i = 0; i < n; i++) {
        fs->marks[i].b1 = cf[i].b1;
        memcpy(fs->marks[i].genes, cf[i].genes, sizeof fs->marks[i].genes);
    }
    fs->n_marks = n;
    return 0;
}

static void mark_figures(front_study *fs)
{
    for (uint32_t i = 0; i < fs->n_marks; i++) {
        sweep_mark *m = &fs->marks[i];
        ms_turn_result r;
        const int ok = ms_prob_turn_simulate(&fs->pf.t, m->genes, NULL, &r) == MS_TURN_OK;
        m->radius_mm = ok ? r.radius_mm : NAN;
        m->max_slip_deg = ok ? r.max_slip_deg : NAN;
    }
}

/* ---- the study's settings in the checkpoint ---------------------------------------------- */

static void study_extras(front_study *fs)
{
    char abs[4096];
    fs->n_extra = 0;
    if (!fs->c.vehicle_path)
        add_kv(fs, "vehicle", "builtin");
    else
        add_kv(fs, "vehicle", "%s", realpath(fs->c.vehicle_path, abs) ? abs : fs->c.vehicle_path);
    add_kv(fs, "dlc_budget", "%" PRIu64, fs->dlc_budget);
    add_kv(fs, "margin_mm", "%.17g", fs->margin_mm);
    add_kv(fs, "hv_ref", "%a,%a", fs->hv_ref[0], fs->hv_ref[1]);
    for (uint32_t i = 0; i < fs->n_marks; i++) {
        const double *g = fs->marks[i].genes;
        char key[32];
        snprintf(key, sizeof key, "sweep_%u", i + 1u);
        add_kv(fs, key, "%a %a %a %a %a %a %a %a %a", fs->marks[i].b1, g[0], g[1], g[2], g[3], g[4], g[5], g[6], g[7]);
    }
}

static int bad_extra(const char *dir, const char *key, const char *val)
{
    fprintf(stderr, "steeropt front: %s/%s: extra %s = '%s' is not allowed\n", dir, FRONT_CKPT_FILE, key,
            val ? val : "(missing)");
    return 1;
}

/* The settings of a checkpoint (resume, merge): the NSGA-II settings and the study's extras. */
static int restore_study(front_study *fs, const char *dir)
{
    char path[1100], err[600];
    path_in(path, sizeof path, dir, FRONT_CKPT_FILE);
    ms_nsga2_ckpt_header h;
    if (ms_nsga2_ckpt_read_header(path, &h, err, sizeof err)) {
        fprintf(stderr, "steeropt front: %s\n", err);
        return 1;
    }
    if (strcmp(h.ga.problem, "front") || h.ga.n_genes != MS_TURN_GENES || h.n_obj != 2) {
        fprintf(stderr, "steeropt front: %s: a checkpoint of problem '%s', not of steeropt front\n", path, h.ga.problem);
        return USAGE_ERR;
    }
    fs->c.set.pop = h.ga.set.pop;
    fs->c.set.max_gen = h.ga.set.max_gen;
    fs->c.set.mating = h.ga.set.mating;
    fs->c.set.mutation = h.ga.set.mutation;
    fs->c.set.mutation_rate = h.ga.set.mutation_rate;
    fs->c.set.sbx_eta = h.ga.set.sbx_eta;
    fs->c.set.pm_eta = h.ga.set.pm_eta;
    fs->c.set.seed = h.ga.set.seed;
    const char *v = ms_ckpt_extra(&h.ga, "vehicle");
    if (!v)
        return bad_extra(dir, "vehicle", v);
    if (strcmp(v, "builtin")) {
        snprintf(fs->c.vehicle_path_buf, sizeof fs->c.vehicle_path_buf, "%s", v);
        fs->c.vehicle_path = fs->c.vehicle_path_buf;
    }
    /* the extras typed and in the ranges the options allow */
    if (ms_ckpt_extra_uint(&h.ga, "dlc_budget", 0, 10000000u, &fs->dlc_budget, err, sizeof err) ||
        ms_ckpt_extra_number(&h.ga, "margin_mm", 0.0, 1000.0, &fs->margin_mm, err, sizeof err)) {
        fprintf(stderr, "steeropt front: %s: %s\n", path, err[0] ? err : "a study setting is missing");
        return 1;
    }
    if (!ms_ckpt_extra(&h.ga, "dlc_budget") || !ms_ckpt_extra(&h.ga, "margin_mm") ||
        (fs->dlc_budget && fs->dlc_budget < MS_DLC_SEARCH_MIN_BUDGET))
        return bad_extra(dir, "dlc_budget", ms_ckpt_extra(&h.ga, "dlc_budget"));
    v = ms_ckpt_extra(&h.ga, "hv_ref");
    char vr[2][64];
    if (!v || sscanf(v, "%63[^,],%63s", vr[0], vr[1]) != 2 || ms_ckpt_hex(vr[0], 0, 0, &fs->hv_ref[0]) ||
        ms_ckpt_hex(vr[1], 0, 0, &fs->hv_ref[1]) || !(fs->hv_ref[0] >= 1000.0 && fs->hv_ref[0] <= 100000.0) ||
        !(fs->hv_ref[1] >= 0.01 && fs->hv_ref[1] <= 90.0))
        return bad_extra(dir, "hv_ref", v);
    fs->n_marks = 0;
    for (uint32_t i = 0; i < FRONT_MARKS_MAX; i++) {
        char key[32];
        snprintf(key, sizeof key, "sweep_%u", i + 1u);
        if (!(v = ms_ckpt_extra(&h.ga, key)))
            break;
        sweep_mark *m = &fs->marks[fs->n_marks++];
        double *g = m->genes;
        if (sscanf(v, "%la %la %la %la %la %la %la %la %la", &m->b1, &g[0], &g[1], &g[2], &g[3], &g[4], &g[5], &g[6],
                   &g[7]) != 9)
            return bad_extra(dir, key, v);
    }
    return 0;
}

/* ---- set-up ---------------------------------------------------------------------------- */

static int study_setup(front_study *fs)
{
    if (setup_vehicle(&fs->c))
        return USAGE_ERR;
    ms_turn_opts_default(&fs->to);
    if (!ms_prob_front_init(&fs->pf, fs->c.vehicle, &fs->to))
        return need_4_axles();
    ms_prob_front_problem(&fs->pf, &fs->np);
    fs->np.hv_ref = fs->hv_ref;
    const char *field = NULL;
    const ms_nsga2_status st = ms_nsga2_check(&fs->c.set, &fs->np, &field);
    if (st != MS_NSGA2_OK) {
        fprintf(stderr, "steeropt front: setting %s is not allowed for NSGA-II on this problem (%s%s)\n",
                field ? field : "?", ms_nsga2_status_name(st),
                field && !strcmp(field, "pop") ? ": --pop must be even, 4 .. 4096" : "");
        return USAGE_ERR;
    }
    fs->threads = fs->c.threads ? fs->c.threads : ms_ga_pool_cores();
    const size_t sz = ms_nsga2_mem_size(&fs->c.set, &fs->np);
    fs->mem = malloc(sz);
    if (!fs->mem || ms_ga_pool_start(&fs->pool, fs->threads)) {
        fprintf(stderr, "steeropt: out of memory or cannot start %u threads\n", fs->threads);
        return 1;
    }
    fs->pool_up = 1;
    if (ms_nsga2_init(&fs->a, &fs->c.set, &fs->np, ms_ga_pool_for, &fs->pool, fs->mem, sz) != MS_NSGA2_OK) {
        fprintf(stderr, "steeropt front: NSGA-II initialisation failed\n");
        return 1;
    }
    pthread_mutex_init(&fs->mu, NULL);
    return 0;
}

static void study_free(front_study *fs)
{
    if (fs->pool_up)
        ms_ga_pool_stop(&fs->pool);
    fs->pool_up = 0;
    free(fs->mem);
    free(fs->slot);
    free(fs->chk);
    free(fs->todo);
    fs->mem = NULL;
    fs->slot = NULL;
    fs->chk = NULL;
    fs->todo = NULL;
}

/* ---- the NSGA-II phase ------------------------------------------------------------------- */

static void csv_header(FILE *f)
{
    fprintf(f, "generation,evaluations,front_size,hypervolume,slot,rank,crowding,violation,radius_mm,max_slip_deg");
    for (unsigned k = 0; k < MS_TURN_GENES; k++)
        fprintf(f, ",%s", ms_turn_gene_name(k));
    fputc('\n', f);
}

static void csv_generation(FILE *f, const ms_nsga2 *a)
{
    const ms_nsga2_gen_stats *h = &a->hist[a->generation];
    for (uint32_t i = 0; i < a->set.pop; i++) {
        const double *o = ms_nsga2_obj(a, i), *g = ms_nsga2_genes(a, i);
        fprintf(f, "%" PRIu32 ",%" PRIu64 ",%" PRIu32 ",%.17g,%" PRIu32 ",%" PRIu32 ",%.17g,%.17g,%.17g,%.17g",
                a->generation, h->evaluations, h->front_size, h->hypervolume, i, a->rank[i], a->crowd[i], a->viol[i],
                o[0], o[1]);
        for (unsigned k = 0; k < MS_TURN_GENES; k++)
            fprintf(f, ",%.10g", g[k]);
        fputc('\n', f);
    }
}

/* Run (or continue) the NSGA-II to max_gen: 0 done, 130 interrupted, else an error status. */
static int evolve(front_study *fs, int resumed)
{
    char ckpt[1100], part[1100], csv[1100];
    path_in(ckpt, sizeof ckpt, fs->dir, FRONT_CKPT_FILE);
    path_in(part, sizeof part, fs->dir, FRONT_CSV_FILE ".part");
    path_in(csv, sizeof csv, fs->dir, FRONT_CSV_FILE);
    ms_nsga2 *a = &fs->a;
    FILE *f = NULL;
    if (resumed) {
        char err[600];
        if (ms_nsga2_ckpt_read_state(ckpt, a, err, sizeof err)) {
            fprintf(stderr, "steeropt front: --resume %s: %s\n", fs->dir, err);
            return 1;
        }
        if (ms_nsga2_done(a)) {
            /* the front is complete; the checks go on.  Killed between the last checkpoint and the
             * rename that marks the CSV complete: finish that rename now */
            if (access(part, F_OK) == 0 && rename(part, csv)) {
                fprintf(stderr, "steeropt front: --resume %s: %s: %s\n", fs->dir, csv, strerror(errno));
                return 1;
            }
            return 0;
        }
        if (csv_truncate(part, a->generation) || !(f = fopen(part, "a"))) {
            fprintf(stderr, "steeropt front: --resume %s: cannot continue %s: %s\n", fs->dir, part, strerror(errno));
            return 1;
        }
        if (!fs->c.quiet)
            fprintf(stderr, "resumed %s at generation %u (%" PRIu64 " turns)\n", fs->dir, a->generation,
                    a->evaluations);
    } else {
        char why[300];
        const char *bad = ms_atomic_check_target(part, why, sizeof why) ? part
                          : ms_atomic_check_target(csv, why, sizeof why) ? csv : NULL;
        if (bad) {
            fprintf(stderr, "steeropt front: %s: %s\n", bad, why);
            return 1;
        }
        if (!(f = fopen(part, "w"))) {
            fprintf(stderr, "steeropt front: %s: %s\n", part, strerror(errno));
            return 1;
        }
        csv_header(f);
        if (ms_nsga2_start(a) != MS_NSGA2_OK) {
            fprintf(stderr, "steeropt front: evaluation of generation 0 failed\n");
            fclose(f);
            return 1;
        }
        csv_generation(f, a);
    }
    const uint64_t e0 = a->evaluations;
    for (;;) {
        /* rows first, then the checkpoint: a kill between the two leaves rows the resume drops */
        if (fflush(f) || ms_nsga2_ckpt_write(ckpt, a, "front", fs->extra, fs->n_extra)) {
            fprintf(stderr, "steeropt front: writing %s: %s\n", ckpt, strerror(errno));
            fclose(f);
            return 1;
        }
        if (!fs->c.quiet) {
            const ms_nsga2_gen_stats *h = &a->hist[a->generation];
            const double dt = now_s() - fs->t0;
            fprintf(stderr, "gen %4u front=%u hypervolume=%.6g turns=%" PRIu64 " rate=%.1f/s\n", a->generation,
                    h->front_size, h->hypervolume, h->evaluations, dt > 0 ? (double)(a->evaluations - e0) / dt : 0.0);
        }
        if (ms_nsga2_done(a) || stop_requested())
            break;
        if (ms_nsga2_step(a) != MS_NSGA2_OK) {
            fprintf(stderr, "steeropt front: evaluation failed in generation %u\n", a->generation + 1u);
            fclose(f);
            return 1;
        }
        csv_generation(f, a);
    }
    if (fclose(f)) {
        fprintf(stderr, "steeropt front: %s: %s\n", part, strerror(errno));
        return 1;
    }
    if (!ms_nsga2_done(a)) {
        printf("termination=interrupted\ngenerations=%u\nresume=steeropt front --resume %s\n", a->generation, fs->dir);
        fprintf(stderr, "steeropt: stopped after generation %u; continue with: steeropt front --resume %s\n",
                a->generation, fs->dir);
        return 130;
    }
    if (rename(part, csv)) {
        fprintf(stderr, "steeropt front: %s: %s\n", csv, strerror(errno));
        return 1;
    }
    return 0;
}

/* The front of the final population, and room for its checks. */
static int collect_front(front_study *fs)
{
    const uint32_t P = fs->a.set.pop;
    fs->slot = malloc(P * sizeof *fs->slot);
    fs->chk = calloc(P, sizeof *fs->chk);
    fs->todo = malloc(P * sizeof *fs->todo);
    if (!fs->slot || !fs->chk || !fs->todo) {
        fprintf(stderr, "steeropt front: out of memory\n");
        return 1;
    }
    fs->n_front = ms_nsga2_front(&fs->a, fs->slot);
    char path[1100], err[600];
    path_in(path, sizeof path, fs->dir, FRONT_CKPT_FILE);
    if (ms_file_fnv1a64(path, &fs->front_hash, err, sizeof err)) {
        fprintf(stderr, "steeropt front: %s\n", err);
        return 1;
    }
    return 0;
}

/* ---- the lane-change checks ----------------------------------------------------------------- */

static int point_dlc(const front_study *fs, uint32_t i, ms_prob_dlc *d)
{
    int32_t mdeg[MS_TURN_GENES];
    ms_prob_turn_mdeg(pt_genes(fs, i), mdeg);
    ms_dlc_opts o;
    ms_dlc_opts_default(&o);
    o.stop_after_course = true; /* the cost is complete once every corner has left the course */
    double lo, hi;
    ms_prob_dlc_b1_range(&o, &lo, &hi);
    if (!ms_prob_dlc_init_ex(d, fs->c.vehicle, &o, mdeg, MS_LANE_B1_FIXED_S, true, lo, hi, NULL))
        return -1;
    d->margin_mm = fs->margin_mm;
    return 0;
}

/* front_checks.txt: the study it belongs to, the shard, every check done (temp + rename), in the
 * checkpoint's framing (ms_ckpt_verify: version line, "end <FNV-1a 64>" last). */
static int checks_write(const front_study *fs, const char *dir, const ms_shard *sh)
{
    char path[1100];
    if (path_in(path, sizeof path, dir, FRONT_CHECKS_FILE))
        return -1;
    ms_atomic_file af;
    if (ms_atomic_open(&af, path))
        return -1;
    ms_ckpt_writer w = { af.f, MS_CKPT_FNV_START, 0 };
    ms_ckpt_put(&w, "%s %d\nfront %016" PRIx64 "\ndlc_budget %" PRIu64 "\nmargin_mm %a\nshard %u/%u\npoints %u\n",
                MS_FRONT_CHECKS_MAGIC, MS_FRONT_CHECKS_VERSION, fs->front_hash, fs->dlc_budget, fs->margin_mm, sh->index,
                sh->count, fs->n_front);
    char line[2048];
    for (uint32_t i = 0; i < fs->n_front; i++) {
        if (!fs->chk[i].done)
            continue;
        const ms_dlc_search_result *r = &fs->chk[i].r;
        size_t o = (size_t)snprintf(line, sizeof line, "check %u %d %a %u %u %u %s %a %d %u 8", i + 1u,
                                    r->passed ? 1 : 0, r->cost_mm, r->evaluations, r->ga_generations,
                                    r->ga_evaluations, ms_ga_termination_name(r->ga_term), r->ga_cost_mm,
                                    r->refined ? 1 : 0, r->polish_evaluations);
        for (unsigned k = 0; k < MS_DLC_GENES_MAX && o < sizeof line; k++)
            o += (size_t)snprintf(line + o, sizeof line - o, " %a", r->genes[k]);
        ms_ckpt_put(&w, "%s\n", line);
    }
    return ms_ckpt_commit(&w, &af);
}

/* Read dir's front_checks.txt into fs->chk (sim/ms_front_checks.h: only records not already there;
 * `owner`, when not NULL, must own every record and the file must name it as its shard).  0 read,
 * 1 absent, -1 with err. */
static int checks_read(front_study *fs, const char *dir, const ms_shard *owner, ms_shard *sh, char *err, size_t en)
{
    char path[1100];
    path_in(path, sizeof path, dir, FRONT_CHECKS_FILE);
    const ms_front_checks_study st = { fs->front_hash, fs->dlc_budget, fs->margin_mm, fs->n_front };
    return ms_front_checks_read(path, &st, owner, sh, fs->chk, err, en);
}

static int check_item(void *ctx, uint32_t j)
{
    front_study *fs = ctx;
    const uint32_t i = fs->todo[j];
    if (stop_requested())
        return 0; /* Ctrl-C: the points not started stay for the resume */
    ms_prob_dlc d;
    ms_ga_settings s;
    ms_dlc_search_result r;
    ms_dlc_search_settings(&s, fs->c.set.seed);
    if (point_dlc(fs, i, &d) || ms_dlc_search(&d, &s, (uint32_t)fs->dlc_budget, &r))
        return -1;
    pthread_mutex_lock(&fs->mu);
    fs->chk[i].r = r;
    fs->chk[i].done = 1;
    fs->n_done_now++;
    const int wr = checks_write(fs, fs->dir, &fs->shard);
    if (!fs->c.quiet)
        fprintf(stderr, "lane change %u/%u: point %u (radius %.1f mm, slip %.3f deg): %s, cost %.1f mm, %u lane "
                        "changes\n", fs->n_done_now, fs->n_todo, i + 1u, pt_obj(fs, i)[0], pt_obj(fs, i)[1],
                r.passed ? "passed" : "FAILED", r.cost_mm, r.evaluations);
    pthread_mutex_unlock(&fs->mu);
    return wr ? -2 : 0;
}

/* Check this shard's points not checked yet: 0, 130 (interrupted) or an error status. */
static int run_checks(front_study *fs)
{
    fs->n_todo = 0;
    for (uint32_t i = 0; i < fs->n_front; i++)
        if (ms_shard_owns(&fs->shard, i) && !fs->chk[i].done)
            fs->todo[fs->n_todo++] = i;
    if (fs->dlc_budget == 0)
        return 0;
    if (checks_write(fs, fs->dir, &fs->shard)) {
        fprintf(stderr, "steeropt front: %s/%s: %s\n", fs->dir, FRONT_CHECKS_FILE, strerror(errno));
        return 1;
    }
    if (fs->n_todo == 0)
        return 0;
    if (!fs->c.quiet)
        fprintf(stderr, "lane-change checks of %u front points (at most %" PRIu64 " lane changes each, %u threads)\n",
                fs->n_todo, fs->dlc_budget, fs->threads);
    const int rc = ms_ga_pool_for(&fs->pool, fs->n_todo, check_item, fs);
    if (rc) {
        fprintf(stderr, "steeropt front: %s\n", rc == -2 ? "cannot write the checks file" : "a lane-change search failed");
        return 1;
    }
    if (stop_requested()) {
        printf("termination=interrupted\nresume=steeropt front --resume %s\n", fs->dir);
        fprintf(stderr, "steeropt: stopped after %u of %u lane-change checks; continue with: steeropt front --resume "
                        "%s\n", fs->n_done_now, fs->n_todo, fs->dir);
        return 130;
    }
    return 0;
}

/* ---- the report ------------------------------------------------------------------------------ */

/* What the report shows of point i, computed on demand (the HTML writer's callback as well). */
typedef struct {
    front_study *fs;
    ms_turn_result turn;
    ms_dlc_result dlc;
    ms_lane_params lp;
    ms_trace turn_tr, dlc_tr;
    ms_trace_sample *turn_buf, *dlc_buf;
    size_t turn_cap, dlc_cap;
} point_view;

static int view_point(void *ctx, uint32_t i, int with_traces, ms_front_html_point *out)
{
    point_view *pv = ctx;
    front_study *fs = pv->fs;
    const double *g = pt_genes(fs, i);
    memset(out, 0, sizeof *out);
    out->radius_mm = pt_obj(fs, i)[0];
    out->max_slip_deg = pt_obj(fs, i)[1];
    for (unsigned k = 0; k < MS_TURN_GENES; k++)
        out->angles_deg[k] = g[k];
    if (with_traces)
        ms_trace_reset(&pv->turn_tr);
    if (ms_prob_turn_simulate(&fs->pf.t, g, with_traces ? &pv->turn_tr : NULL, &pv->turn) != MS_TURN_OK)
        return -1;
    out->turn = &pv->turn;
    out->turn_trace = with_traces ? &pv->turn_tr : NULL;
    if (!fs->chk[i].done)
        return 0;
    const ms_dlc_search_result *r = &fs->chk[i].r;
    ms_prob_dlc d;
    if (point_dlc(fs, i, &d))
        return -1;
    if (with_traces)
        ms_trace_reset(&pv->dlc_tr);
    /* the whole run of the genes as dlc_params.txt holds them (the search's verdict, replayed) */
    const int dec = r->refined ? MS_DLC_POLISH_DECIMALS : MS_DLC_GRID_DECIMALS;
    ms_dlc_replay rep;
    out->dlc_passed = ms_prob_dlc_replay(&d, r->genes, dec, with_traces ? &pv->dlc_tr : NULL, &rep);
    pv->dlc = rep.res;
    ms_prob_dlc_params(&d, rep.genes, &pv->lp);
    out->checked = true;
    out->dlc = &pv->dlc;
    out->dlc_trace = with_traces ? &pv->dlc_tr : NULL;
    out->lp = &pv->lp;
    out->param_decimals = dec;
    out->dlc_evaluations = r->evaluations;
    return 0;
}

/* Dominance of (r, s) by the front: 1 dominated, 0 on it (equal to a point), -1 neither. */
static int against_front(const front_study *fs, double r, double s)
{
    int on = 0;
    for (uint32_t i = 0; i < fs->n_front; i++) {
        const double *o = pt_obj(fs, i);
        if (o[0] == r && o[1] == s)
            on = 1;
        else if (o[0] <= r && o[1] <= s)
            return 1;
    }
    return on ? 0 : -1;
}

static void print_params(const char *key, const ms_lane_params *lp, int dec)
{
    double v[MS_LANE_N_PARAMS];
    ms_lane_params_to_array(lp, v);
    printf("%s=", key);
    for (int k = 0; k < MS_LANE_N_PARAMS; k++)
        printf("%.*f%s", dec, v[k], k + 1 < MS_LANE_N_PARAMS ? "," : "\n");
}

/* The command that makes this study (the settings, not how this process was called). */
static void study_command(const front_study *fs, char *buf, size_t n)
{
    const ms_ga_settings *s = &fs->a.set;
    int w = snprintf(buf, n, "steeropt front --pop %u --max-gen %u --mating %s --mutation %s --mutation-rate %u "
                     "--seed %" PRIu64 " --dlc-budget %" PRIu64, s->pop, s->max_gen, ms_ga_mating_name(s->mating),
                     ms_ga_mutation_name(s->mutation), s->mutation_rate, s->seed, fs->dlc_budget);
    if (w > 0 && (size_t)w < n && fs->margin_mm > 0.0)
        w += snprintf(buf + w, n - (size_t)w, " --margin %g", fs->margin_mm);
    if (w > 0 && (size_t)w < n && (fs->hv_ref[0] != FRONT_HV_REF_RADIUS_MM || fs->hv_ref[1] != FRONT_HV_REF_SLIP_DEG))
        snprintf(buf + w, n - (size_t)w, " --hv-ref %g,%g", fs->hv_ref[0], fs->hv_ref[1]);
}

static int write_point_files(const front_study *fs, uint32_t i, const ms_front_html_point *p, const char *dir)
{
    char sub[1100], path[1200], extra[600];
    snprintf(sub, sizeof sub, "%s/front_%u", dir, i + 1u);
    if (mkdir(sub, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "steeropt front: %s: cannot create: %s\n", sub, strerror(errno));
        return -1;
    }
    ms_maxangles ma = { 4, { 0 } };
    ms_prob_turn_mdeg(pt_genes(fs, i), ma.thesis_mdeg);
    snprintf(extra, sizeof extra,
             "x_source = steeropt front (point %u of %u)\nx_seed = %" PRIu64 "\nx_radius_mm = %.3f\n"
             "x_max_slip_deg = %.4f\n", i + 1u, fs->n_front, fs->a.set.seed, p->radius_mm, p->max_slip_deg);
    path_in(path, sizeof path, sub, "best.cfg");
    if (ms_cfgfile_write(path, &ma, extra))
        return -1;
    if (!p->checked)
        return 0;
    path_in(path, sizeof path, sub, "dlc_params.txt");
    ms_atomic_file af;
    if (ms_atomic_open(&af, path))
        return -1;
    double v[MS_LANE_N_PARAMS];
    ms_lane_params_to_array(p->lp, v);
    fprintf(af.f, "# eq. 5.1 parameters a1,b1,c1,d1,a2,b2,c2,d2 (steersim dlc --params); cost %.3f mm, %s\n",
            p->dlc->cost_mm, p->dlc_passed ? "passed" : "not passed");
    for (int k = 0; k < MS_LANE_N_PARAMS; k++)
        fprintf(af.f, "%.*f%s", p->param_decimals, v[k], k + 1 < MS_LANE_N_PARAMS ? "," : "\n");
    return ms_atomic_commit(&af);
}

static int hypervolume_svg(const front_study *fs, const char *path)
{
    const uint32_t G = fs->a.generation + 1u;
    double *x = malloc(G * sizeof *x), *hv = malloc(G * sizeof *hv), *fsz = malloc(G * sizeof *fsz);
    int rc = -1;
    if (x && hv && fsz) {
        double hlo = INFINITY, hhi = -INFINITY;
        for (uint32_t g = 0; g < G; g++) {
            x[g] = g;
            hv[g] = fs->a.hist[g].hypervolume;
            fsz[g] = fs->a.hist[g].front_size;
        }
        ms_svg_extend_range(&hlo, &hhi, hv, 1, G);
        double x0 = 0, x1 = G > 1 ? (double)(G - 1u) : 1.0, flo = 0, fhi = fs->a.set.pop;
        ms_svg_nice_range(&x0, &x1);
        ms_svg_nice_range(&hlo, &hhi);
        ms_svg_nice_range(&flo, &fhi);
        ms_svg s;
        char t[160];
        snprintf(t, sizeof t, "front: hypervolume per generation (reference %.0f mm, %.2f deg)", fs->hv_ref[0],
                 fs->hv_ref[1]);
        if (ms_svg_open(&s, path, 800, 700, t)) {
            ms_svg_panel(&s, 90, 50, 670, 260, x0, x1, hlo, hhi, t, "generation", "hypervolume (mm deg)");
            ms_svg_line(&s, x, 1, hv, 1, G, "#1f77b4", 2.0, NULL, "hypervolume");
            ms_svg_panel(&s, 90, 380, 670, 260, x0, x1, flo, fhi, "points on the front", "generation", "points");
            ms_svg_line(&s, x, 1, fsz, 1, G, "#ff7f0e", 2.0, NULL, "feasible non-dominated points");
            rc = ms_svg_close(&s) ? 0 : -1;
        }
    }
    free(x);
    free(hv);
    free(fsz);
    return rc;
}

/* The report of a complete study into dir: key=value lines, the human table and every file. */
static int report(front_study *fs, const char *dir)
{
    const ms_nsga2 *a = &fs->a;
    const uint32_t n = fs->n_front;
    int rc = 0;
    char cmd[512], path[1100], err[600];
    study_command(fs, cmd, sizeof cmd);
    mark_figures(fs);
    ms_turn_result orig;
    const int have_orig =
        ms_turn_run_local(fs->c.vehicle, &fs->to, ms_maxangles_original.thesis_mdeg, NULL, &orig) == MS_TURN_OK;
    /* the hypervolume of the final front */
    double *fx = malloc((n + 1u) * sizeof *fx), *fy = malloc((n + 1u) * sizeof *fy);
    uint32_t *ord = malloc((n + 1u) * sizeof *ord);
    point_view *pv = calloc(1, sizeof *pv);
    ms_front_html_point *pts = calloc(n + 1u, sizeof *pts);
    ms_turn_result *turns = calloc(n + 1u, sizeof *turns);
    ms_dlc_result *dlcs = calloc(n + 1u, sizeof *dlcs);
    ms_lane_params *lps = calloc(n + 1u, sizeof *lps);
    if (!fx || !fy || !ord || !pv || !pts || !turns || !dlcs || !lps) {
        fprintf(stderr, "steeropt front: out of memory\n");
        rc = 1;
        goto out;
    }
    for (uint32_t i = 0; i < n; i++) {
        fx[i] = pt_obj(fs, i)[0];
        fy[i] = pt_obj(fs, i)[1];
    }
    const double hv = ms_nsga2_hypervolume2(fx, fy, n, fs->hv_ref[0], fs->hv_ref[1], ord);
    pv->fs = fs;
    /* every point's figures (turn, and the lane change of its searched function) */
    uint32_t n_checked = 0, n_passed = 0;
    for (uint32_t i = 0; i < n; i++) {
        if (view_point(pv, i, 0, &pts[i])) {
            fprintf(stderr, "steeropt front: the turn of front point %u failed\n", i + 1u);
            rc = 1;
            goto out;
        }
        turns[i] = pv->turn;
        pts[i].turn = &turns[i];
        if (pts[i].checked) {
            dlcs[i] = pv->dlc;
            lps[i] = pv->lp;
            pts[i].dlc = &dlcs[i];
            pts[i].lp = &lps[i];
            n_checked++;
            n_passed += pts[i].dlc_passed ? 1u : 0u;
        }
    }
    const ms_ga_settings *s = &a->set;
    printf("problem=front\nsettings=NSGA-II, pop %u, %s, %s, rate %u, seed %" PRIu64 "\ncommand=%s\n", s->pop,
           ms_ga_mating_name(s->mating), ms_ga_mutation_name(s->mutation), s->mutation_rate, s->seed, cmd);
    printf("vehicle=%s\n", fs->extra[0].value);
    printf("generations=%u\nevaluations=%" PRIu64 "\nevaluations_formula=%" PRIu64 "\nthreads=%u\n", a->generation,
           a->evaluations, (uint64_t)s->pop * ((uint64_t)a->generation + 1u), fs->threads);
    printf("front_points=%u\nhypervolume=%.6f\nhypervolume_ref_radius_mm=%.3f\nhypervolume_ref_slip_deg=%.4f\n", n, hv,
           fs->hv_ref[0], fs->hv_ref[1]);
    if (have_orig) {
        const int d = against_front(fs, orig.radius_mm, orig.max_slip_deg);
        printf("original_radius_mm=%.3f\noriginal_max_slip_deg=%.4f\noriginal_dominated=%d\n", orig.radius_mm,
               orig.max_slip_deg, d == 1);
    }
    printf("dlc_budget=%" PRIu64 "\nmargin_mm=%.1f\nfront_checked=%u\nfront_passed=%u\n", fs->dlc_budget, fs->margin_mm,
           n_checked, n_passed);
    ms_front_html_mark *marks = calloc(fs->n_marks + 1u, sizeof *marks);
    uint32_t on = 0, dom = 0, beyond = 0;
    for (uint32_t m = 0; marks && m < fs->n_marks; m++) {
        const sweep_mark *sm = &fs->marks[m];
        const int d = isfinite(sm->radius_mm) ? against_front(fs, sm->radius_mm, sm->max_slip_deg) : 1;
        marks[m] = (ms_front_html_mark){ sm->b1, sm->radius_mm, sm->max_slip_deg, d == 0, d == 1 };
        on += d == 0;
        dom += d == 1;
        beyond += d == -1;
        printf("sweep_%u_b1=%.3f\nsweep_%u_radius_mm=%.3f\nsweep_%u_max_slip_deg=%.4f\nsweep_%u_vs_front=%s\n", m + 1u,
               sm->b1, m + 1u, sm->radius_mm, m + 1u, sm->max_slip_deg, m + 1u,
               d == 1 ? "dominated" : d == 0 ? "on-front" : "beyond");
    }
    if (fs->n_marks)
        printf("sweep_points=%u\nsweep_on_front=%u\nsweep_dominated=%u\nsweep_beyond_front=%u\n", fs->n_marks, on, dom,
               beyond);
    char wl[8];
    for (uint32_t i = 0; i < n; i++) {
        const ms_front_html_point *p = &pts[i];
        const uint32_t k = i + 1u;
        const double *g = p->angles_deg;
        printf("front_%u_radius_mm=%.3f\nfront_%u_max_slip_deg=%.4f\n", k, p->radius_mm, k, p->max_slip_deg);
        printf("front_%u_angles_deg=%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f\n", k, g[0], g[1], g[2], g[3], g[4], g[5],
               g[6], g[7]);
        printf("front_%u_max_slip_wheel=%s\nfront_%u_lat_acc_body_g=%.4f\nfront_%u_roll_deg=%.4f\n", k,
               ms_report_wheel_name(p->turn->max_slip_wheel, wl, sizeof wl), k, p->turn->lat_acc_body_g, k,
               p->turn->roll_deg);
        if (!p->checked)
            continue;
        const ms_dlc_result *r = p->dlc;
        printf("front_%u_passed=%d\nfront_%u_cost_mm=%.3f\nfront_%u_min_clearance_mm=%.1f\n", k, p->dlc_passed ? 1 : 0, k,
               r->cost_mm, k, r->cost.have_clearance ? r->cost.min_clearance_mm : NAN);
        printf("front_%u_lift_off=%d\nfront_%u_lift_off_wheel=%s\n", k, r->lift_off ? 1 : 0, k,
               ms_report_wheel_name(r->lift_off ? r->lift_off_wheel : -1, wl, sizeof wl));
        printf("front_%u_max_steer_pct=%.2f\nfront_%u_max_lat_acc_g=%.4f\nfront_%u_max_yaw_rate_dps=%.3f\n"
               "front_%u_max_roll_deg=%.3f\nfront_%u_min_fz_n=%.1f\nfront_%u_dlc_max_slip_deg=%.3f\n"
               "front_%u_dlc_min_speed_kmh=%.3f\nfront_%u_dlc_max_throttle_pct=%.2f\n",
               k, r->max_steer_pct, k, r->max_lat_acc_g, k, r->max_yaw_rate_dps, k, r->max_roll_deg, k, r->min_fz_n, k,
               r->max_slip_deg, k, r->min_speed_kmh, k, r->max_throttle_pct);
        printf("front_%u_dlc_evaluations=%u\n", k, p->dlc_evaluations);
        char key[48];
        snprintf(key, sizeof key, "front_%u_dlc_params", k);
        print_params(key, p->lp, p->param_decimals);
    }
    /* files */
    path_in(path, sizeof path, dir, "front.csv");
    {
        ms_atomic_file af;
        if (ms_atomic_open(&af, path) == 0) {
            fprintf(af.f, "k,radius_mm,max_slip_deg,L1,L2,L3,L4,R1,R2,R3,R4,max_slip_wheel,lat_acc_body_g,roll_deg,"
                          "dlc_checked,dlc_passed,dlc_cost_mm,min_clearance_mm,lift_off,lift_off_wheel,max_steer_pct,"
                          "max_lat_acc_g,max_yaw_rate_dps,max_roll_deg,min_fz_n,dlc_max_slip_deg,dlc_evaluations,"
                          "a1,b1,c1,d1,a2,b2,c2,d2\n");
            for (uint32_t i = 0; i < n; i++) {
                const ms_front_html_point *p = &pts[i];
                const double *g = p->angles_deg;
                fprintf(af.f, "%u,%.3f,%.4f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%s,%.4f,%.4f", i + 1u, p->radius_mm,
                        p->max_slip_deg, g[0], g[1], g[2], g[3], g[4], g[5], g[6], g[7],
                        ms_report_wheel_name(p->turn->max_slip_wheel, wl, sizeof wl), p->turn->lat_acc_body_g,
                        p->turn->roll_deg);
                if (p->checked) {
                    const ms_dlc_result *r = p->dlc;
                    double v[MS_LANE_N_PARAMS];
                    ms_lane_params_to_array(p->lp, v);
                    fprintf(af.f, ",1,%d,%.3f,%.1f,%d,%s,%.2f,%.4f,%.3f,%.3f,%.1f,%.3f,%u", p->dlc_passed ? 1 : 0, r->cost_mm,
                            r->cost.have_clearance ? r->cost.min_clearance_mm : NAN, r->lift_off ? 1 : 0,
                            ms_report_wheel_name(r->lift_off ? r->lift_off_wheel : -1, wl, sizeof wl), r->max_steer_pct,
                            r->max_lat_acc_g, r->max_yaw_rate_dps, r->max_roll_deg, r->min_fz_n, r->max_slip_deg,
                            p->dlc_evaluations);
                    for (int q = 0; q < MS_LANE_N_PARAMS; q++)
                        fprintf(af.f, ",%.*f", p->param_decimals, v[q]);
                } else {
                    fprintf(af.f, ",0,,,,,,,,,,,,,,,,,,,,");
                }
                fputc('\n', af.f);
            }
            if (ms_atomic_commit(&af))
                rc = 1;
        } else {
            rc = 1;
        }
    }
    printf("front_csv=%s\n", path);
    for (uint32_t i = 0; i < n; i++)
        if (write_point_files(fs, i, &pts[i], dir)) {
            fprintf(stderr, "steeropt front: %s/front_%u: cannot write: %s\n", dir, i + 1u, strerror(errno));
            rc = 1;
        }
    printf("front_configs=%s/front_<k>/best.cfg\n", dir);
    char settings[256];
    snprintf(settings, sizeof settings, "NSGA-II, population %u, %u generations (%" PRIu64 " steady turns), %s, %s, "
             "seed %" PRIu64 "; lane changes: at most %" PRIu64 " per point", s->pop, a->generation, a->evaluations,
             ms_ga_mating_name(s->mating), ms_ga_mutation_name(s->mutation), s->seed, fs->dlc_budget);
    ms_front_html h = {
        .title = "multisteer: radius / slip trade-off front", .settings_text = settings, .command = cmd,
        .n_points = n, .hypervolume = hv, .hv_ref_radius_mm = fs->hv_ref[0], .hv_ref_slip_deg = fs->hv_ref[1],
        .have_original = have_orig != 0, .orig_radius_mm = have_orig ? orig.radius_mm : NAN,
        .orig_slip_deg = have_orig ? orig.max_slip_deg : NAN, .marks = marks, .n_marks = marks ? fs->n_marks : 0,
        .vp = fs->c.vehicle, .turn_window_start_s = fs->to.window_start_s, .point = view_point, .ctx = pv,
    };
    path_in(path, sizeof path, dir, "front.svg");
    if (ms_front_svg_write(path, &h, err, sizeof err)) {
        fprintf(stderr, "steeropt front: %s\n", err);
        rc = 1;
    }
    printf("front_svg=%s\n", path);
    path_in(path, sizeof path, dir, "hypervolume.svg");
    if (hypervolume_svg(fs, path)) {
        fprintf(stderr, "steeropt front: %s: cannot write\n", path);
        rc = 1;
    }
    printf("hypervolume_svg=%s\n", path);
    if (fs->html_path) {
        /* traces for the page's plots (a preview; steersim draws them finer): the turn every 0.5 s,
         * the lane change every 0.1 s (2.2 m at 80 km/h) */
        pv->turn_cap = (size_t)(fs->to.duration_s / 0.5) + 8u;
        pv->dlc_cap = (size_t)(20.0 / 0.1) + 8u;
        pv->turn_buf = malloc(pv->turn_cap * sizeof *pv->turn_buf);
        pv->dlc_buf = malloc(pv->dlc_cap * sizeof *pv->dlc_buf);
        if (!pv->turn_buf || !pv->dlc_buf) {
            rc = 1;
        } else {
            ms_trace_init(&pv->turn_tr, pv->turn_buf, pv->turn_cap, 0.5, 4);
            ms_trace_init(&pv->dlc_tr, pv->dlc_buf, pv->dlc_cap, 0.1, 4);
            if (ms_front_html_write(fs->html_path, &h, err, sizeof err)) {
                fprintf(stderr, "steeropt front: %s\n", err);
                rc = 1;
            }
        }
        printf("html=%s\n", fs->html_path);
    }
    free(marks);
    /* human table */
    printf("\nfront: %u points, hypervolume %.1f mm deg (reference %.0f mm, %.2f deg)", n, hv, fs->hv_ref[0],
           fs->hv_ref[1]);
    if (fs->dlc_budget)
        printf("; lane change passed by %u of %u", n_passed, n_checked);
    printf("\n%3s %10s %9s  %-45s %6s %9s %6s\n", "k", "radius mm", "slip deg", "angles L1..L4 R1..R4 (deg)", "DLC",
           "clear mm", "lift");
    for (uint32_t i = 0; i < n; i++) {
        const ms_front_html_point *p = &pts[i];
        char ang[64];
        snprintf(ang, sizeof ang, "%.1f %.1f %.1f %.1f %.1f %.1f %.1f %.1f", p->angles_deg[0], p->angles_deg[1],
                 p->angles_deg[2], p->angles_deg[3], p->angles_deg[4], p->angles_deg[5], p->angles_deg[6],
                 p->angles_deg[7]);
        printf("%3u %10.1f %9.3f  %-45s", i + 1u, p->radius_mm, p->max_slip_deg, ang);
        if (p->checked)
            printf(" %6s %9.1f %6s\n", p->dlc_passed ? "pass" : "FAIL",
                   p->dlc->cost.have_clearance ? p->dlc->cost.min_clearance_mm : NAN,
                   ms_report_wheel_name(p->dlc->lift_off ? p->dlc->lift_off_wheel : -1, wl, sizeof wl));
        else
            printf(" %6s\n", "-");
    }
out:
    free(fx);
    free(fy);
    free(ord);
    if (pv) {
        free(pv->turn_buf);
        free(pv->dlc_buf);
    }
    free(pv);
    free(pts);
    free(turns);
    free(dlcs);
    free(lps);
    return rc;
}

/* ---- the command -------------------------------------------------------------------------- */

static int shard_file(const char *dir, ms_shard *sh, int write)
{
    char path[1100];
    path_in(path, sizeof path, dir, FRONT_SHARD_FILE);
    if (write) {
        ms_atomic_file af;
        if (ms_atomic_open(&af, path))
            return -1;
        fprintf(af.f, "shard %u/%u\n", sh->index, sh->count);
        return ms_atomic_commit(&af);
    }
    FILE *f = fopen(path, "r");
    if (!f)
        return 1;
    char buf[64] = "";
    const int ok = fgets(buf, sizeof buf, f) && !strncmp(buf, "shard ", 6);
    fclose(f);
    char *nl = strchr(buf, '\n');
    if (nl)
        *nl = '\0';
    return ok && ms_shard_parse(buf + 6, sh) == 0 ? 0 : -1;
}

static int front_in_dir(front_study *fs);

int cmd_front(int argc, char **argv)
{
    front_study *fs = &g_front;
    memset(fs, 0, sizeof *fs);
    common_defaults(&fs->c);
    fs->c.set.pop = FRONT_POP;
    fs->c.set.max_gen = FRONT_GENS;
    fs->c.set.use_avg_target = false;
    fs->c.set.use_best_target = false;
    fs->dlc_budget = FRONT_DLC_BUDGET;
    fs->hv_ref[0] = FRONT_HV_REF_RADIUS_MM;
    fs->hv_ref[1] = FRONT_HV_REF_SLIP_DEG;
    fs->shard = (ms_shard){ 1, 1 };
    int shard_given = 0;
    const ms_opt opts[] = {
        {.name = "--dlc-budget", .kind = MS_OPT_U64, .dst = &fs->dlc_budget, .ulo = 0, .uhi = 10000000,
         .flags = SO_PROBLEM},
        {.name = "--margin", .kind = MS_OPT_DOUBLE, .dst = &fs->margin_mm, .lo = 0.0, .hi = 1000.0, .flags = SO_PROBLEM},
        {.name = "--hv-ref", .kind = MS_OPT_CUSTOM, .dst = fs->hv_ref, .parse = opt_hv_ref, .flags = SO_PROBLEM},
        {.name = "--sweep", .kind = MS_OPT_STRING, .dst = &fs->sweep_path, .allowed = "a steeropt sweep.csv",
         .flags = SO_PROBLEM},
        {.name = "--html", .kind = MS_OPT_STRING, .dst = &fs->html_path, .allowed = "an output file path"},
        {.name = "--shard", .kind = MS_OPT_CUSTOM, .dst = &fs->shard, .parse = opt_shard, .given = &shard_given,
         .flags = SO_PROBLEM},
    };
    int r = parse_cmdline_own_resume(argc, argv, "front", front_help, opts, ARRAY_LEN(opts), &fs->c);
    if (r)
        return r == PARSED_HELP ? 0 : r;
    if (refuse_ga_only(&fs->c.set))
        return USAGE_ERR;
    if (fs->dlc_budget && fs->dlc_budget < MS_DLC_SEARCH_MIN_BUDGET) {
        char v[32];
        snprintf(v, sizeof v, "%" PRIu64, fs->dlc_budget);
        return ms_cli_bad_value("steeropt front", "--dlc-budget", v, "0 (no lane-change checks) or 200 .. 10000000");
    }
    fs->dir = fs->c.resume_dir ? fs->c.resume_dir : (fs->c.out_dir ? fs->c.out_dir : "build/steeropt-front");
    /* one run per directory: the lock comes before anything there is read or written */
    ms_outdir od;
    if (open_out_dir(&od, fs->c.resume_dir ? "--resume" : "--out", fs->dir, fs->c.quiet))
        return 1;
    r = front_in_dir(fs);
    ms_outdir_close(&od);
    return r;
}

/* cmd_front in its locked directory fs->dir. */
static int front_in_dir(front_study *fs)
{
    int r;
    const int resumed = fs->c.resume_dir != NULL;
    if (resumed) {
        if ((r = restore_study(fs, fs->dir)))
            return r;
        const int sr = shard_file(fs->dir, &fs->shard, 0);
        if (sr < 0) {
            fprintf(stderr, "steeropt front: --resume %s: %s is not 'shard I/N'\n", fs->dir, FRONT_SHARD_FILE);
            return 1;
        }
    }
    if ((r = study_setup(fs))) {
        study_free(fs);
        return r;
    }
    if (!resumed && fs->sweep_path && (r = load_sweep(fs, fs->sweep_path))) {
        study_free(fs);
        return r;
    }
    study_extras(fs);
    if (!resumed && fs->shard.count > 1 && shard_file(fs->dir, &fs->shard, 1)) {
        fprintf(stderr, "steeropt front: %s/%s: %s\n", fs->dir, FRONT_SHARD_FILE, strerror(errno));
        study_free(fs);
        return 1;
    }
    if (!resumed && fs->shard.count == 1) {
        /* a whole study: no shard mark of an earlier run in the same directory */
        char sp[1100];
        path_in(sp, sizeof sp, fs->dir, FRONT_SHARD_FILE);
        unlink(sp);
    }
    stop_on_signals();
    fs->t0 = now_s();
    r = evolve(fs, resumed);
    if (r == 0)
        r = collect_front(fs);
    if (r == 0 && resumed) {
        char err[700] = "";
        ms_shard sh;
        const int cr = checks_read(fs, fs->dir, &fs->shard, &sh, err, sizeof err);
        if (cr < 0) {
            fprintf(stderr, "steeropt front: --resume %s: %s\n", fs->dir, err);
            r = 1;
        }
    }
    if (r == 0)
        r = run_checks(fs);
    if (r == 0 && fs->shard.count > 1) {
        uint32_t mine = 0;
        for (uint32_t i = 0; i < fs->n_front; i++)
            mine += ms_shard_owns(&fs->shard, i);
        printf("problem=front\nshard=%u/%u\nfront_points=%u\nshard_points=%u\ndlc_budget=%" PRIu64 "\nthreads=%u\n"
               "wall_s=%.3f\nmerge=steeropt merge DIR1 .. DIR%u --out DIR\n", fs->shard.index, fs->shard.count,
               fs->n_front, mine, fs->dlc_budget, fs->threads, now_s() - fs->t0, fs->shard.count);
    } else if (r == 0) {
        r = report(fs, fs->dir);
        printf("wall_s=%.3f\n", now_s() - fs->t0);
    }
    study_free(fs);
    return r;
}

/* ---- merge ---------------------------------------------------------------------------------- */

static int copy_file(const char *from, const char *to)
{
    FILE *in = fopen(from, "rb");
    if (!in)
        return -1;
    ms_atomic_file af;
    if (ms_atomic_open(&af, to)) {
        fclose(in);
        return -1;
    }
    char buf[65536];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, in)) > 0)
        if (fwrite(buf, 1, n, af.f) != n)
            break;
    const int bad = ferror(in);
    fclose(in);
    if (bad) {
        ms_atomic_abort(&af);
        return -1;
    }
    return ms_atomic_commit(&af);
}

int front_merge(const char *const *dirs, uint32_t n, const char *out_dir, const char *html_path, unsigned threads,
                int quiet)
{
    front_study *fs = &g_front;
    memset(fs, 0, sizeof *fs);
    common_defaults(&fs->c);
    fs->c.threads = threads;
    fs->c.quiet = quiet;
    fs->html_path = html_path;
    fs->dir = dirs[0];
    int r = restore_study(fs, dirs[0]);
    if (r)
        return r;
    if ((r = study_setup(fs))) {
        study_free(fs);
        return r;
    }
    study_extras(fs);
    char path[1100], err[700];
    uint64_t h0 = 0, hc0 = 0;
    fs->t0 = now_s();
    /* every shard found the same front: byte-identical checkpoints and CSVs */
    for (uint32_t d = 0; d < n; d++) {
        uint64_t h = 0, hc = 0;
        char csv[1100];
        path_in(path, sizeof path, dirs[d], FRONT_CKPT_FILE);
        path_in(csv, sizeof csv, dirs[d], FRONT_CSV_FILE);
        if (ms_file_fnv1a64(path, &h, err, sizeof err) || ms_file_fnv1a64(csv, &hc, err, sizeof err)) {
            fprintf(stderr, "steeropt merge: %s (is the shard's front complete?)\n", err);
            study_free(fs);
            return 1;
        }
        if (d == 0) {
            h0 = h;
            hc0 = hc;
        } else if (h != h0 || hc != hc0) {
            fprintf(stderr, "steeropt merge: %s: its front differs from %s's (not shards of one study)\n", dirs[d],
                    dirs[0]);
            study_free(fs);
            return 1;
        }
    }
    path_in(path, sizeof path, dirs[0], FRONT_CKPT_FILE);
    if (ms_nsga2_ckpt_read_state(path, &fs->a, err, sizeof err) || !ms_nsga2_done(&fs->a)) {
        fprintf(stderr, "steeropt merge: %s: %s\n", dirs[0], fs->a.started ? "its front is not complete" : err);
        study_free(fs);
        return 1;
    }
    if ((r = collect_front(fs))) {
        study_free(fs);
        return r;
    }
    /* the shards: 1..N each once, every point checked by its owner */
    uint32_t count = 0, seen_mask_n = 0;
    unsigned char *seen = calloc(n + 1u, 1);
    for (uint32_t d = 0; d < n && r == 0; d++) {
        ms_shard sh = { 1, 1 }, fsh;
        const int sr = shard_file(dirs[d], &sh, 0);
        if (sr != 0) {
            fprintf(stderr, "steeropt merge: %s: no %s (not a shard: run steeropt front --shard I/N)\n", dirs[d],
                    FRONT_SHARD_FILE);
            r = 1;
            break;
        }
        if (d == 0)
            count = sh.count;
        if (sh.count != count || sh.count != n || !seen || seen[sh.index]) {
            fprintf(stderr, "steeropt merge: %s is shard %u/%u: the merge needs shards 1..%u of %u, each once\n",
                    dirs[d], sh.index, sh.count, n, n);
            r = USAGE_ERR;
            break;
        }
        seen[sh.index] = 1;
        seen_mask_n++;
        if (fs->dlc_budget) {
            err[0] = '\0';
            const int cr = checks_read(fs, dirs[d], &sh, &fsh, err, sizeof err);
            if (cr != 0) {
                fprintf(stderr, "steeropt merge: %s\n", cr > 0 ? "a shard has no front_checks.txt" : err);
                r = 1;
            }
        }
    }
    free(seen);
    for (uint32_t i = 0; r == 0 && fs->dlc_budget && i < fs->n_front; i++)
        if (!fs->chk[i].done) {
            fprintf(stderr, "steeropt merge: point %u was not checked by shard %u/%u (is it complete? steeropt front "
                            "--resume DIR)\n", i + 1u, i % n + 1u, n);
            r = 1;
        }
    (void)seen_mask_n;
    ms_outdir od = { .fd = -1 };
    if (r == 0 && open_out_dir(&od, "--out", out_dir, fs->c.quiet))
        r = 1;
    if (r == 0) {
        char to[1100];
        path_in(path, sizeof path, dirs[0], FRONT_CKPT_FILE);
        path_in(to, sizeof to, out_dir, FRONT_CKPT_FILE);
        int bad = copy_file(path, to);
        path_in(path, sizeof path, dirs[0], FRONT_CSV_FILE);
        path_in(to, sizeof to, out_dir, FRONT_CSV_FILE);
        bad |= copy_file(path, to);
        const ms_shard whole = { 1, 1 };
        if (fs->dlc_budget)
            bad |= checks_write(fs, out_dir, &whole);
        if (bad) {
            fprintf(stderr, "steeropt merge: %s: cannot write: %s\n", out_dir, strerror(errno));
            r = 1;
        }
    }
    if (r == 0) {
        fs->dir = out_dir;
        r = report(fs, out_dir);
        printf("wall_s=%.3f\n", now_s() - fs->t0);
    }
    ms_outdir_close(&od);
    study_free(fs);
    return r;
}
