/* ms_ga.c - the genetic algorithm engine (see ms_ga.h for the generation). */
#include "ms_ga.h"

#include <math.h>
#include <string.h>

/* ---- names ------------------------------------------------------------ */

static const char *const sel_names[MS_GA_SEL_COUNT] = {"fittest-half", "random", "roulette",
                                                       "tournament"};
static const char *const pair_names[MS_GA_PAIR_COUNT] = {"fittest", "random", "weighted-random"};
static const char *const mate_names[MS_GA_MATE_COUNT] = {"single-point", "two-point",
                                                         "single-station", "sbx"};
static const char *const mut_names[MS_GA_MUT_COUNT] = {"reset", "gauss", "polynomial"};
static const char *const term_names[MS_GA_TERM_COUNT] = {"running", "best-target", "avg-target",
                                                         "stall", "max-gen"};

static const char *name_of(const char *const *names, unsigned n, unsigned v)
{
    return v < n ? names[v] : "unknown";
}

static bool parse_name(const char *const *names, unsigned n, const char *s, unsigned *v)
{
    if (!s)
        return false;
    for (unsigned i = 0; i < n; i++)
        if (!strcmp(names[i], s)) {
            *v = i;
            return true;
        }
    return false;
}

const char *ms_ga_selection_name(ms_ga_selection v) { return name_of(sel_names, MS_GA_SEL_COUNT, (unsigned)v); }
const char *ms_ga_pairing_name(ms_ga_pairing v) { return name_of(pair_names, MS_GA_PAIR_COUNT, (unsigned)v); }
const char *ms_ga_mating_name(ms_ga_mating v) { return name_of(mate_names, MS_GA_MATE_COUNT, (unsigned)v); }
const char *ms_ga_mutation_name(ms_ga_mutation v) { return name_of(mut_names, MS_GA_MUT_COUNT, (unsigned)v); }
const char *ms_ga_termination_name(ms_ga_termination v) { return name_of(term_names, MS_GA_TERM_COUNT, (unsigned)v); }

const char *ms_ga_status_name(ms_ga_status v)
{
    switch (v) {
    case MS_GA_OK: return "ok";
    case MS_GA_E_SETTINGS: return "bad settings";
    case MS_GA_E_PROBLEM: return "bad problem definition";
    case MS_GA_E_MEMORY: return "memory missing or too small";
    case MS_GA_E_EVAL: return "evaluation failed";
    case MS_GA_E_STATE: return "called out of order";
    }
    return "unknown";
}

#define PARSER(fn, type, names, count)                   \
    bool fn(const char *name, type *v)                   \
    {                                                    \
        unsigned u = 0;                                  \
        if (!parse_name(names, count, name, &u))         \
            return false;                                \
        *v = (type)u;                                    \
        return true;                                     \
    }
PARSER(ms_ga_selection_parse, ms_ga_selection, sel_names, MS_GA_SEL_COUNT)
PARSER(ms_ga_pairing_parse, ms_ga_pairing, pair_names, MS_GA_PAIR_COUNT)
PARSER(ms_ga_mating_parse, ms_ga_mating, mate_names, MS_GA_MATE_COUNT)
PARSER(ms_ga_mutation_parse, ms_ga_mutation, mut_names, MS_GA_MUT_COUNT)
PARSER(ms_ga_termination_parse, ms_ga_termination, term_names, MS_GA_TERM_COUNT)
#undef PARSER

const char *ms_ga_selection_names(void) { return "fittest-half, random, roulette, tournament"; }
const char *ms_ga_pairing_names(void) { return "fittest, random, weighted-random"; }
const char *ms_ga_mating_names(void) { return "single-point, two-point, single-station, sbx"; }
const char *ms_ga_mutation_names(void) { return "reset, gauss, polynomial"; }

void ms_ga_settings_default(ms_ga_settings *s)
{
    *s = (ms_ga_settings){ .pop = 20, .n_elite = 1, .selection = MS_GA_SEL_FITTEST_HALF,
                           .pairing = MS_GA_PAIR_RANDOM, .mating = MS_GA_MATE_SINGLE_POINT,
                           .mutation = MS_GA_MUT_RESET, .mutation_rate = 1, .tournament_size = 2,
                           .sbx_eta = 15.0, .pm_eta = 20.0, .max_gen = 100, .stall_gen = 50,
                           .use_avg_target = true, .avg_target = -0.1, .use_best_target = true,
                           .best_target = 0.0, .seed = 1 };
}

/* ---- helpers ---------------------------------------------------------- */

double ms_ga_snap(const ms_ga_problem *p, uint32_t k, double x)
{
    if (p->grid && p->grid[k] > 0.0)
        x = round(x / p->grid[k]) * p->grid[k];
    if (!(x >= p->lo[k])) /* also catches NaN */
        x = p->lo[k];
    if (x > p->hi[k])
        x = p->hi[k];
    return x;
}

double ms_ga_uniform_grid(const ms_ga_problem *p, uint32_t k, ms_rng *rng, double a, double b)
{
    if (!(a <= b))
        return ms_ga_snap(p, k, a);
    if (p->grid && p->grid[k] > 0.0) {
        const double g = p->grid[k];
        /* The tolerance keeps bounds that are grid points (-27.3 / 0.1) inside. */
        const double ia = ceil(a / g - 1e-9), ib = floor(b / g + 1e-9);
        if (ib < ia)
            return ms_ga_snap(p, k, 0.5 * (a + b));
        const uint64_t n = (uint64_t)(ib - ia) + 1u;
        return (ia + (double)ms_rng_below(rng, n)) * g;
    }
    return a + ms_rng_uniform(rng) * (b - a);
}

/* <0: a ranks before b; 0: equal key (then the slot decides). */
int ms_ga_eval_cmp(const ms_ga_eval *a, const ms_ga_eval *b)
{
    if (a->violation != b->violation)
        return a->violation < b->violation ? -1 : 1;
    if (a->fitness != b->fitness)
        return a->fitness > b->fitness ? -1 : 1;
    return 0;
}

/* Canonical form: violation >= 0 (NaN = +inf), fitness NaN = -inf, so cmp is a total order. */
static void sanitize(ms_ga_eval *e)
{
    if (isnan(e->violation))
        e->violation = INFINITY;
    if (e->violation < 0.0)
        e->violation = 0.0;
    if (isnan(e->fitness))
        e->fitness = -INFINITY;
}

static size_t align8(size_t n) { return (n + 7u) & ~(size_t)7u; }

size_t ms_ga_mem_size(const ms_ga_settings *s, const ms_ga_problem *p)
{
    const size_t P = s->pop, n = p->n_genes;
    size_t sz = 0;
    sz += 2 * align8(P * n * sizeof(double));
    sz += 2 * align8(P * sizeof(ms_ga_eval));
    sz += align8(P * sizeof(uint64_t));
    sz += 2 * align8(P * sizeof(uint32_t));
    sz += align8(P * sizeof(double));
    sz += align8(((size_t)s->max_gen + 1u) * sizeof(ms_ga_gen_stats));
    return sz;
}

ms_ga_status ms_ga_check(const ms_ga_settings *s, const ms_ga_problem *p, const char **field)
{
    const char *dummy;
    if (!field)
        field = &dummy;
    *field = NULL;
#define BAD(name, code) do { *field = name; return code; } while (0)
    if (!p || p->n_genes < 1 || p->n_genes > MS_GA_MAX_GENES)
        BAD("n_genes", MS_GA_E_PROBLEM);
    if (!p->lo || !p->hi || !p->eval)
        BAD("lo/hi/eval", MS_GA_E_PROBLEM);
    for (uint32_t k = 0; k < p->n_genes; k++) {
        if (!(p->lo[k] <= p->hi[k]))
            BAD("lo/hi", MS_GA_E_PROBLEM);
        if (p->grid && !(p->grid[k] > 0.0))
            BAD("grid", MS_GA_E_PROBLEM);
    }
    if (p->cut_points) {
        if (p->n_cut_points < 1 || p->n_cut_points > MS_GA_MAX_CUTS)
            BAD("n_cut_points", MS_GA_E_PROBLEM);
        for (uint32_t i = 0; i < p->n_cut_points; i++)
            if (p->cut_points[i] < 1 || p->cut_points[i] >= p->n_genes ||
                (i > 0 && p->cut_points[i] <= p->cut_points[i - 1]))
                BAD("cut_points", MS_GA_E_PROBLEM);
    }
    if (p->station_stride >= p->n_genes)
        BAD("station_stride", MS_GA_E_PROBLEM);
    if (!s || s->pop < 4 || s->pop > MS_GA_MAX_POP)
        BAD("pop", MS_GA_E_SETTINGS);
    if (s->n_elite >= s->pop / 2)
        BAD("n_elite", MS_GA_E_SETTINGS);
    if ((unsigned)s->selection >= MS_GA_SEL_COUNT)
        BAD("selection", MS_GA_E_SETTINGS);
    if ((unsigned)s->pairing >= MS_GA_PAIR_COUNT)
        BAD("pairing", MS_GA_E_SETTINGS);
    if ((unsigned)s->mating >= MS_GA_MATE_COUNT)
        BAD("mating", MS_GA_E_SETTINGS);
    if ((unsigned)s->mutation >= MS_GA_MUT_COUNT)
        BAD("mutation", MS_GA_E_SETTINGS);
    if (s->mutation_rate > p->n_genes)
        BAD("mutation_rate", MS_GA_E_SETTINGS);
    if (s->tournament_size < 2)
        BAD("tournament_size", MS_GA_E_SETTINGS);
    if (!(s->sbx_eta > 0.0))
        BAD("sbx_eta", MS_GA_E_SETTINGS);
    if (!(s->pm_eta > 0.0))
        BAD("pm_eta", MS_GA_E_SETTINGS);
    if (s->max_gen < 1 || s->max_gen > 1000000u)
        BAD("max_gen", MS_GA_E_SETTINGS);
    if (s->mating == MS_GA_MATE_TWO_POINT) {
        const uint32_t cuts = p->cut_points ? p->n_cut_points : p->n_genes - 1u;
        if (cuts < 2)
            BAD("mating", MS_GA_E_SETTINGS);
    }
    if (s->mating == MS_GA_MATE_SINGLE_POINT && !p->cut_points && p->n_genes < 2)
        BAD("mating", MS_GA_E_SETTINGS);
    if (s->mating == MS_GA_MATE_SINGLE_STATION && p->n_genes < 2)
        BAD("mating", MS_GA_E_SETTINGS);
#undef BAD
    return MS_GA_OK;
}

ms_ga_status ms_ga_init(ms_ga *ga, const ms_ga_settings *s, const ms_ga_problem *p,
                        ms_ga_batch_fn batch, void *batch_ctx, void *mem, size_t mem_size)
{
    const ms_ga_status st = ms_ga_check(s, p, NULL);
    if (st != MS_GA_OK)
        return st;
    if (!mem || mem_size < ms_ga_mem_size(s, p) || ((uintptr_t)mem & 7u))
        return MS_GA_E_MEMORY;
    memset(ga, 0, sizeof *ga);
    ga->set = *s;
    ga->prob = *p;
    if (ga->prob.station_stride == 0)
        ga->prob.station_stride = p->n_genes / 2u;
    ga->batch = batch ? batch : ms_ga_batch_serial;
    ga->batch_ctx = batch_ctx;
    const size_t P = s->pop, n = p->n_genes;
    unsigned char *m = mem;
#define CARVE(ptr, type, count) do { ptr = (type *)(void *)m; m += align8((count) * sizeof(type)); } while (0)
    CARVE(ga->genes, double, P * n);
    CARVE(ga->next_genes, double, P * n);
    CARVE(ga->res, ms_ga_eval, P);
    CARVE(ga->next_res, ms_ga_eval, P);
    CARVE(ga->seeds, uint64_t, P);
    CARVE(ga->order, uint32_t, P);
    CARVE(ga->sel, uint32_t, P);
    CARVE(ga->weight, double, P);
    CARVE(ga->hist, ms_ga_gen_stats, (size_t)s->max_gen + 1u);
#undef CARVE
    ga->term = MS_GA_RUNNING;
    return MS_GA_OK;
}

int ms_ga_batch_serial(void *batch_ctx, const ms_ga_problem *p, const double *genes, uint32_t n,
                       const uint64_t *seeds, ms_ga_eval *out)
{
    (void)batch_ctx;
    for (uint32_t i = 0; i < n; i++) {
        int rc = p->eval(p->ctx, genes + (size_t)i * p->n_genes, seeds[i], &out[i]);
        if (rc)
            return rc;
    }
    return 0;
}

/* ---- ranking and statistics ------------------------------------------- */

/* Stable insertion sort of the next population into genes/res (slot 0 best).
 * P is small (<= a few hundred in practice), so O(P^2) worst case is fine and
 * stability (ties by slot) is what makes runs independent of evaluation order. */
static void rank_next(ms_ga *ga)
{
    const uint32_t P = ga->set.pop, n = ga->prob.n_genes;
    for (uint32_t i = 0; i < P; i++) {
        sanitize(&ga->next_res[i]);
        ga->order[i] = i;
    }
    for (uint32_t i = 1; i < P; i++) {
        const uint32_t v = ga->order[i];
        uint32_t j = i;
        while (j > 0 && ms_ga_eval_cmp(&ga->next_res[v], &ga->next_res[ga->order[j - 1]]) < 0) {
            ga->order[j] = ga->order[j - 1];
            j--;
        }
        ga->order[j] = v;
    }
    for (uint32_t i = 0; i < P; i++) {
        const uint32_t src = ga->order[i];
        memcpy(ga->genes + (size_t)i * n, ga->next_genes + (size_t)src * n, n * sizeof(double));
        ga->res[i] = ga->next_res[src];
    }
}

static void record_stats(ms_ga *ga)
{
    const uint32_t P = ga->set.pop;
    double sum = 0.0;
    uint32_t cnt = 0;
    for (uint32_t i = 0; i < P; i++)
        if (isfinite(ga->res[i].fitness)) {
            sum += ga->res[i].fitness;
            cnt++;
        }
    ms_ga_gen_stats *h = &ga->hist[ga->generation];
    h->best = ga->res[0].fitness;
    h->best_violation = ga->res[0].violation;
    h->average = cnt ? sum / (double)cnt : -INFINITY;
    h->evaluations = ga->evaluations;
}

ms_ga_termination ms_ga_check_termination(const ms_ga *ga)
{
    const ms_ga_settings *s = &ga->set;
    const ms_ga_gen_stats *h = &ga->hist[ga->generation];
    if (s->use_best_target && h->best_violation == 0.0 && h->best >= s->best_target)
        return MS_GA_TERM_BEST_TARGET;
    if (s->use_avg_target && h->average >= s->avg_target)
        return MS_GA_TERM_AVG_TARGET;
    if (s->stall_gen > 0 && ga->generation - ga->last_improvement >= s->stall_gen)
        return MS_GA_TERM_STALL;
    if (ga->generation >= s->max_gen)
        return MS_GA_TERM_MAX_GEN;
    return MS_GA_RUNNING;
}

static ms_ga_status evaluate(ms_ga *ga, uint32_t first, uint32_t generation)
{
    const uint32_t P = ga->set.pop, n = ga->prob.n_genes;
    for (uint32_t i = first; i < P; i++)
        ga->seeds[i] = ms_rng_derive(ga->set.seed, generation, i);
    if (first >= P)
        return MS_GA_OK;
    if (ga->batch(ga->batch_ctx, &ga->prob, ga->next_genes + (size_t)first * n, P - first,
                  ga->seeds + first, ga->next_res + first))
        return MS_GA_E_EVAL;
    ga->evaluations += P - first;
    return MS_GA_OK;
}

void ms_ga_snap_repair(const ms_ga_problem *p, ms_rng *rng, double *g)
{
    for (uint32_t k = 0; k < p->n_genes; k++)
        g[k] = ms_ga_snap(p, k, g[k]);
    if (p->repair) {
        p->repair(p->ctx, rng, g);
        for (uint32_t k = 0; k < p->n_genes; k++)
            g[k] = ms_ga_snap(p, k, g[k]);
    }
}

static void snap_repair(ms_ga *ga, double *g) { ms_ga_snap_repair(&ga->prob, &ga->rng, g); }

ms_ga_status ms_ga_start(ms_ga *ga)
{
    const ms_ga_problem *p = &ga->prob;
    const uint32_t P = ga->set.pop, n = p->n_genes;
    ms_rng_seed(&ga->rng, ga->set.seed);
    ga->generation = 0;
    ga->evaluations = 0;
    ga->last_improvement = 0;
    for (uint32_t i = 0; i < P; i++) {
        double *g = ga->next_genes + (size_t)i * n;
        if (p->init) {
            p->init(p->ctx, &ga->rng, g);
        } else {
            for (uint32_t k = 0; k < n; k++)
                g[k] = ms_ga_uniform_grid(p, k, &ga->rng, p->lo[k], p->hi[k]);
        }
        snap_repair(ga, g);
    }
    const ms_ga_status st = evaluate(ga, 0, 0);
    if (st != MS_GA_OK)
        return st;
    rank_next(ga);
    ga->best_ever = ga->res[0];
    record_stats(ga);
    ga->started = true;
    ga->term = ms_ga_check_termination(ga);
    return MS_GA_OK;
}

/* ---- operators -------------------------------------------------------- */

/* Roulette weights of the candidates: fitness shifted so the worst finite one
 * keeps a share of 1/(count) of the spread (a pure min-shift would never pick
 * it, a raw fitness cannot be used because J is negative); infeasible or
 * non-finite candidates get a tiny weight so they are picked only last. */
static void roulette_weights(ms_ga *ga, const uint32_t *cand, uint32_t count)
{
    double fmin = INFINITY, fmax = -INFINITY;
    for (uint32_t i = 0; i < count; i++) {
        const ms_ga_eval *e = &ga->res[cand[i]];
        if (e->violation == 0.0 && isfinite(e->fitness)) {
            fmin = fmin < e->fitness ? fmin : e->fitness;
            fmax = fmax > e->fitness ? fmax : e->fitness;
        }
    }
    const double spread = (fmax > fmin) ? fmax - fmin : 1.0;
    const double floor_w = spread / (double)count;
    for (uint32_t i = 0; i < count; i++) {
        const ms_ga_eval *e = &ga->res[cand[i]];
        if (e->violation == 0.0 && isfinite(e->fitness))
            ga->weight[i] = (fmax > fmin ? e->fitness - fmin : 0.0) + floor_w;
        else
            ga->weight[i] = 1e-9 * floor_w;
    }
}

/* Pick one index in [0, count) by weight, skipping taken ones (weight[i] < 0 = taken). */
static uint32_t roulette_pick(ms_ga *ga, uint32_t count)
{
    double total = 0.0;
    uint32_t last = 0;
    for (uint32_t i = 0; i < count; i++)
        if (ga->weight[i] >= 0.0) {
            total += ga->weight[i];
            last = i;
        }
    const double r = ms_rng_uniform(&ga->rng) * total;
    double acc = 0.0;
    for (uint32_t i = 0; i < count; i++) {
        if (ga->weight[i] < 0.0)
            continue;
        acc += ga->weight[i];
        if (r < acc)
            return i;
    }
    return last; /* rounding: r landed on the total */
}

static void sort_u32(uint32_t *a, uint32_t n)
{
    for (uint32_t i = 1; i < n; i++) {
        const uint32_t v = a[i];
        uint32_t j = i;
        while (j > 0 && a[j - 1] > v) {
            a[j] = a[j - 1];
            j--;
        }
        a[j] = v;
    }
}

/* Selection: ga->sel[0..h-1] = distinct ranks, ascending; ranks 0..n_elite-1 always in. */
static void select_half(ms_ga *ga, uint32_t h)
{
    const uint32_t P = ga->set.pop, e = ga->set.n_elite;
    uint32_t *sel = ga->sel;
    for (uint32_t i = 0; i < e; i++)
        sel[i] = i;
    /* The candidates ranks e..P-1 live in order[] as a pool; taken ones are swapped out. */
    uint32_t pool = P - e;
    for (uint32_t i = 0; i < pool; i++)
        ga->order[i] = e + i;
    switch (ga->set.selection) {
    case MS_GA_SEL_FITTEST_HALF:
        for (uint32_t i = e; i < h; i++)
            sel[i] = i;
        break;
    case MS_GA_SEL_RANDOM:
        for (uint32_t i = e; i < h; i++) {
            const uint32_t j = (uint32_t)ms_rng_below(&ga->rng, pool);
            sel[i] = ga->order[j];
            ga->order[j] = ga->order[--pool];
        }
        break;
    case MS_GA_SEL_ROULETTE:
        roulette_weights(ga, ga->order, pool);
        for (uint32_t i = e; i < h; i++) {
            const uint32_t j = roulette_pick(ga, pool);
            sel[i] = ga->order[j];
            ga->weight[j] = -1.0;
        }
        break;
    case MS_GA_SEL_TOURNAMENT:
    default:
        for (uint32_t i = e; i < h; i++) {
            uint32_t best_j = (uint32_t)ms_rng_below(&ga->rng, pool);
            for (uint32_t t = 1; t < ga->set.tournament_size; t++) {
                const uint32_t j = (uint32_t)ms_rng_below(&ga->rng, pool);
                if (ga->order[j] < ga->order[best_j]) /* lower rank = fitter */
                    best_j = j;
            }
            sel[i] = ga->order[best_j];
            ga->order[best_j] = ga->order[--pool];
        }
        break;
    }
    sort_u32(sel, h);
}

/* Parents (ranks) of pair number `pair` among the h selected. */
static void pick_pair(ms_ga *ga, uint32_t h, uint32_t pair, uint32_t *a, uint32_t *b)
{
    uint32_t ia, ib;
    switch (ga->set.pairing) {
    case MS_GA_PAIR_FITTEST:
        ia = (2u * pair) % h;
        ib = (2u * pair + 1u) % h;
        break;
    case MS_GA_PAIR_RANDOM:
        ia = (uint32_t)ms_rng_below(&ga->rng, h);
        ib = (uint32_t)ms_rng_below(&ga->rng, h - 1u);
        if (ib >= ia)
            ib++;
        break;
    case MS_GA_PAIR_WEIGHTED:
    default:
        roulette_weights(ga, ga->sel, h);
        ia = roulette_pick(ga, h);
        ga->weight[ia] = -1.0;
        ib = roulette_pick(ga, h);
        break;
    }
    *a = ga->sel[ia];
    *b = ga->sel[ib];
}

static uint32_t pick_cut(const ms_ga_problem *p, ms_rng *rng)
{
    if (p->cut_points)
        return p->cut_points[ms_rng_below(rng, p->n_cut_points)];
    return 1u + (uint32_t)ms_rng_below(rng, p->n_genes - 1u);
}

static void swap_range(double *x, double *y, uint32_t from, uint32_t to)
{
    for (uint32_t k = from; k < to; k++) {
        const double t = x[k];
        x[k] = y[k];
        y[k] = t;
    }
}

/* One side of the bounded SBX spread factor. */
static double sbx_betaq(double u, double beta, double eta)
{
    const double alpha = 2.0 - pow(beta, -(eta + 1.0));
    if (u <= 1.0 / alpha)
        return pow(u * alpha, 1.0 / (eta + 1.0));
    return pow(1.0 / (2.0 - u * alpha), 1.0 / (eta + 1.0));
}

void ms_ga_mate(const ms_ga_settings *s, const ms_ga_problem *p, ms_rng *rng, double *c1, double *c2)
{
    const uint32_t n = p->n_genes;
    switch (s->mating) {
    case MS_GA_MATE_SINGLE_POINT:
        swap_range(c1, c2, pick_cut(p, rng), n);
        break;
    case MS_GA_MATE_TWO_POINT: {
        const uint32_t cuts = p->cut_points ? p->n_cut_points : n - 1u;
        const uint32_t i = (uint32_t)ms_rng_below(rng, cuts);
        uint32_t j = (uint32_t)ms_rng_below(rng, cuts - 1u);
        if (j >= i)
            j++;
        uint32_t a = p->cut_points ? p->cut_points[i] : i + 1u;
        uint32_t b = p->cut_points ? p->cut_points[j] : j + 1u;
        if (a > b) {
            const uint32_t t = a;
            a = b;
            b = t;
        }
        swap_range(c1, c2, a, b);
        break;
    }
    case MS_GA_MATE_SINGLE_STATION: {
        const uint32_t stride = p->station_stride ? p->station_stride : n / 2u;
        const uint32_t k = (uint32_t)ms_rng_below(rng, stride);
        swap_range(c1, c2, k, k + 1u);
        if (k + stride < n)
            swap_range(c1, c2, k + stride, k + stride + 1u);
        break;
    }
    case MS_GA_MATE_SBX:
    default:
        for (uint32_t k = 0; k < n; k++) {
            /* Draw the same number of variates for every gene so the stream's use
             * does not depend on gene values. */
            const double u_do = ms_rng_uniform(rng);
            const double u = ms_rng_uniform(rng);
            const double u_swap = ms_rng_uniform(rng);
            const double lo = p->lo[k], hi = p->hi[k];
            double y1 = c1[k], y2 = c2[k];
            if (u_do > 0.5 || fabs(y1 - y2) <= 1e-14 || hi <= lo)
                continue;
            if (y1 > y2) {
                const double t = y1;
                y1 = y2;
                y2 = t;
            }
            const double d = y2 - y1;
            const double b1 = sbx_betaq(u, 1.0 + 2.0 * (y1 - lo) / d, s->sbx_eta);
            const double b2 = sbx_betaq(u, 1.0 + 2.0 * (hi - y2) / d, s->sbx_eta);
            double o1 = 0.5 * ((y1 + y2) - b1 * d);
            double o2 = 0.5 * ((y1 + y2) + b2 * d);
            o1 = o1 < lo ? lo : (o1 > hi ? hi : o1);
            o2 = o2 < lo ? lo : (o2 > hi ? hi : o2);
            if (u_swap < 0.5) {
                c1[k] = o1;
                c2[k] = o2;
            } else {
                c1[k] = o2;
                c2[k] = o1;
            }
        }
        break;
    }
}

static double poly_mutate(double y, double lo, double hi, double u, double eta)
{
    if (hi <= lo)
        return lo;
    const double d1 = (y - lo) / (hi - lo), d2 = (hi - y) / (hi - lo);
    const double mpow = 1.0 / (eta + 1.0);
    double dq;
    if (u < 0.5) {
        const double val = 2.0 * u + (1.0 - 2.0 * u) * pow(1.0 - d1, eta + 1.0);
        dq = pow(val, mpow) - 1.0;
    } else {
        const double val = 2.0 * (1.0 - u) + 2.0 * (u - 0.5) * pow(1.0 - d2, eta + 1.0);
        dq = 1.0 - pow(val, mpow);
    }
    return y + dq * (hi - lo);
}

void ms_ga_mutate(const ms_ga_settings *s, const ms_ga_problem *p, ms_rng *rng, double *g)
{
    const uint32_t n = p->n_genes, rate = s->mutation_rate;
    if (s->mutation == MS_GA_MUT_POLYNOMIAL) {
        const double prob = (double)rate / (double)n;
        for (uint32_t k = 0; k < n; k++) {
            const double u_do = ms_rng_uniform(rng);
            const double u = ms_rng_uniform(rng);
            if (u_do < prob)
                g[k] = poly_mutate(g[k], p->lo[k], p->hi[k], u, s->pm_eta);
        }
        return;
    }
    /* rate distinct genes: a partial Fisher-Yates shuffle of the gene indices. */
    uint32_t idx[MS_GA_MAX_GENES];
    for (uint32_t k = 0; k < n; k++)
        idx[k] = k;
    for (uint32_t m = 0; m < rate; m++) {
        const uint32_t j = m + (uint32_t)ms_rng_below(rng, n - m);
        const uint32_t k = idx[j];
        idx[j] = idx[m];
        idx[m] = k;
        if (s->mutation == MS_GA_MUT_RESET) {
            if (p->reset_gene)
                p->reset_gene(p->ctx, rng, g, k);
            else
                g[k] = ms_ga_uniform_grid(p, k, rng, p->lo[k], p->hi[k]);
        } else if (p->gauss_gene) {
            p->gauss_gene(p->ctx, rng, g, k);
        } else {
            g[k] += (p->hi[k] - p->lo[k]) / 10.0 * ms_rng_normal(rng);
        }
    }
}

static void mate(ms_ga *ga, double *c1, double *c2) { ms_ga_mate(&ga->set, &ga->prob, &ga->rng, c1, c2); }

static void mutate(ms_ga *ga, double *g) { ms_ga_mutate(&ga->set, &ga->prob, &ga->rng, g); }

ms_ga_status ms_ga_step(ms_ga *ga, ms_ga_termination *term)
{
    if (!ga->started || ga->term != MS_GA_RUNNING) {
        if (term)
            *term = ga->term;
        return MS_GA_E_STATE;
    }
    const ms_ga_problem *p = &ga->prob;
    const uint32_t P = ga->set.pop, n = p->n_genes, e = ga->set.n_elite;
    const uint32_t h = P / 2u;

    select_half(ga, h);
    /* Elite and survivors keep their rank order in the next population. */
    for (uint32_t i = 0; i < h; i++) {
        memcpy(ga->next_genes + (size_t)i * n, ms_ga_genes(ga, ga->sel[i]), n * sizeof(double));
        ga->next_res[i] = ga->res[ga->sel[i]];
    }
    /* Offspring fill slots h..P-1, two per pair (the last pair may give one). */
    for (uint32_t slot = h, pair = 0; slot < P; pair++) {
        uint32_t a, b;
        pick_pair(ga, h, pair, &a, &b);
        double c1[MS_GA_MAX_GENES], c2[MS_GA_MAX_GENES];
        memcpy(c1, ms_ga_genes(ga, a), n * sizeof(double));
        memcpy(c2, ms_ga_genes(ga, b), n * sizeof(double));
        mate(ga, c1, c2);
        memcpy(ga->next_genes + (size_t)slot * n, c1, n * sizeof(double));
        slot++;
        if (slot < P) {
            memcpy(ga->next_genes + (size_t)slot * n, c2, n * sizeof(double));
            slot++;
        }
    }
    for (uint32_t i = e; i < P; i++) {
        double *g = ga->next_genes + (size_t)i * n;
        mutate(ga, g);
        snap_repair(ga, g);
    }
    const ms_ga_status st = evaluate(ga, e, ga->generation + 1u);
    if (st != MS_GA_OK)
        return st;
    rank_next(ga);
    ga->generation++;
    /* Against the best ever, so that without elitism a lost best is not "new". */
    if (ms_ga_eval_cmp(&ga->res[0], &ga->best_ever) < 0) {
        ga->best_ever = ga->res[0];
        ga->last_improvement = ga->generation;
    }
    record_stats(ga);
    ga->term = ms_ga_check_termination(ga);
    if (term)
        *term = ga->term;
    return MS_GA_OK;
}
