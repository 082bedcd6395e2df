/* ms_nsga2.c - NSGA-II: non-dominated sorting, crowding distance, the generation (ms_nsga2.h). */
#include "ms_nsga2.h"

#include <math.h>
#include <string.h>

const char *ms_nsga2_status_name(ms_nsga2_status s)
{
    switch (s) {
    case MS_NSGA2_OK: return "ok";
    case MS_NSGA2_E_SETTINGS: return "bad settings";
    case MS_NSGA2_E_PROBLEM: return "bad problem definition";
    case MS_NSGA2_E_MEMORY: return "memory missing or too small";
    case MS_NSGA2_E_EVAL: return "evaluation failed";
    case MS_NSGA2_E_STATE: return "called out of order";
    }
    return "unknown";
}

/* ---- dominance, sorting, crowding, hypervolume --------------------------------------- */

bool ms_nsga2_dominates(const double *obj, const double *viol, uint32_t n_obj, uint32_t i, uint32_t j)
{
    const double vi = viol[i], vj = viol[j];
    if (vi != vj) {
        /* feasible before infeasible, then the smaller violation */
        return vi < vj;
    }
    const double *a = obj + (size_t)i * n_obj, *b = obj + (size_t)j * n_obj;
    bool better = false;
    for (uint32_t k = 0; k < n_obj; k++) {
        if (a[k] > b[k])
            return false;
        if (a[k] < b[k])
            better = true;
    }
    /* exact twins: the earlier slot dominates (a strict order on equal points, so no cycle) */
    return better || i < j;
}

uint32_t ms_nsga2_sort(const double *obj, const double *viol, uint32_t n, uint32_t n_obj, uint32_t *rank,
                       uint32_t *count, uint32_t *front)
{
    for (uint32_t i = 0; i < n; i++) {
        count[i] = 0;
        for (uint32_t j = 0; j < n; j++)
            if (j != i && ms_nsga2_dominates(obj, viol, n_obj, j, i))
                count[i]++;
    }
    /* front[] is a queue of the individuals in the order their rank became known */
    uint32_t tail = 0;
    for (uint32_t i = 0; i < n; i++)
        if (count[i] == 0) {
            rank[i] = 0;
            front[tail++] = i;
        }
    uint32_t head = 0, level = 0;
    while (head < tail) {
        const uint32_t level_end = tail;
        for (; head < level_end; head++) {
            const uint32_t p = front[head];
            for (uint32_t q = 0; q < n; q++)
                if (q != p && count[q] > 0 && ms_nsga2_dominates(obj, viol, n_obj, p, q) && --count[q] == 0) {
                    rank[q] = level + 1u;
                    front[tail++] = q;
                }
        }
        level++;
    }
    return level;
}

void ms_nsga2_crowding(const double *obj, uint32_t n_obj, const uint32_t *idx, uint32_t m, double *crowd,
                       uint32_t *order)
{
    for (uint32_t k = 0; k < m; k++)
        crowd[idx[k]] = m <= 2 ? INFINITY : 0.0;
    if (m <= 2)
        return;
    for (uint32_t o = 0; o < n_obj; o++) {
        /* stable insertion sort of the members by objective o: ties keep their order in idx */
        for (uint32_t k = 0; k < m; k++) {
            const uint32_t v = idx[k];
            const double f = obj[(size_t)v * n_obj + o];
            uint32_t j = k;
            while (j > 0 && obj[(size_t)order[j - 1] * n_obj + o] > f) {
                order[j] = order[j - 1];
                j--;
            }
            order[j] = v;
        }
        const double lo = obj[(size_t)order[0] * n_obj + o], hi = obj[(size_t)order[m - 1] * n_obj + o];
        crowd[order[0]] = INFINITY;
        crowd[order[m - 1]] = INFINITY;
        const double span = hi - lo;
        if (!(span > 0.0) || !isfinite(span))
            continue;
        for (uint32_t k = 1; k + 1 < m; k++)
            crowd[order[k]] += (obj[(size_t)order[k + 1] * n_obj + o] - obj[(size_t)order[k - 1] * n_obj + o]) / span;
    }
}

double ms_nsga2_hypervolume2(const double *x, const double *y, uint32_t n, double ref_x, double ref_y,
                             uint32_t *order)
{
    uint32_t m = 0;
    for (uint32_t i = 0; i < n; i++) {
        if (!isfinite(x[i]) || !isfinite(y[i]) || !(x[i] < ref_x) || !(y[i] < ref_y))
            continue;
        /* insertion by x, then y (stable) */
        uint32_t j = m++;
        while (j > 0 && (x[order[j - 1]] > x[i] || (x[order[j - 1]] == x[i] && y[order[j - 1]] > y[i]))) {
            order[j] = order[j - 1];
            j--;
        }
        order[j] = i;
    }
    /* sweep in x: each point that lowers the best y so far adds the strip below that y */
    double hv = 0.0, best_y = ref_y;
    for (uint32_t k = 0; k < m; k++) {
        const uint32_t i = order[k];
        if (y[i] < best_y) {
            hv += (ref_x - x[i]) * (best_y - y[i]);
            best_y = y[i];
        }
    }
    return hv;
}

/* ---- the run --------------------------------------------------------------------------- */

static size_t align8(size_t n) { return (n + 7u) & ~(size_t)7u; }

size_t ms_nsga2_mem_size(const ms_ga_settings *s, const ms_nsga2_problem *p)
{
    const size_t N = 2u * (size_t)s->pop, n = p->base ? p->base->n_genes : 0u, m = p->n_obj;
    return 2u * (align8(N * n * sizeof(double)) + align8(N * m * sizeof(double)) + align8(N * sizeof(double)) +
                 align8(N * sizeof(uint32_t)) + align8(N * sizeof(double))) +
           align8(N * sizeof(uint64_t)) + 3u * align8(N * sizeof(uint32_t)) +
           align8(((size_t)s->max_gen + 1u) * sizeof(ms_nsga2_gen_stats));
}

static int no_eval(void *ctx, const double *genes, uint64_t seed, ms_ga_eval *out)
{
    (void)ctx;
    (void)genes;
    (void)seed;
    (void)out;
    return 0;
}

ms_nsga2_status ms_nsga2_check(const ms_ga_settings *s, const ms_nsga2_problem *p, const char **field)
{
    const char *dummy;
    if (!field)
        field = &dummy;
    *field = NULL;
    if (!p || !p->base || !p->eval) {
        *field = "problem";
        return MS_NSGA2_E_PROBLEM;
    }
    if (p->n_obj < 1 || p->n_obj > MS_NSGA2_MAX_OBJ) {
        *field = "n_obj";
        return MS_NSGA2_E_PROBLEM;
    }
    if (p->hv_ref && (p->n_obj != 2 || !isfinite(p->hv_ref[0]) || !isfinite(p->hv_ref[1]))) {
        *field = "hv_ref";
        return MS_NSGA2_E_PROBLEM;
    }
    if (!s || s->pop < 4 || s->pop > MS_GA_MAX_POP || (s->pop % 2u)) {
        *field = "pop";
        return MS_NSGA2_E_SETTINGS;
    }
    /* the genes, the operators and their parameters as the GA checks them; the GA's selection,
     * pairing and elitism have no part here */
    ms_ga_settings c = *s;
    c.n_elite = 0;
    c.selection = MS_GA_SEL_FITTEST_HALF;
    c.pairing = MS_GA_PAIR_RANDOM;
    c.tournament_size = 2;
    ms_ga_problem b = *p->base;
    b.eval = no_eval;
    const ms_ga_status st = ms_ga_check(&c, &b, field);
    if (st == MS_GA_E_PROBLEM)
        return MS_NSGA2_E_PROBLEM;
    return st == MS_GA_OK ? MS_NSGA2_OK : MS_NSGA2_E_SETTINGS;
}

ms_nsga2_status ms_nsga2_init(ms_nsga2 *a, const ms_ga_settings *s, const ms_nsga2_problem *p,
                              ms_nsga2_for_fn par, void *par_ctx, void *mem, size_t mem_size)
{
    const ms_nsga2_status st = ms_nsga2_check(s, p, NULL);
    if (st != MS_NSGA2_OK)
        return st;
    if (!mem || mem_size < ms_nsga2_mem_size(s, p) || ((uintptr_t)mem & 7u))
        return MS_NSGA2_E_MEMORY;
    memset(a, 0, sizeof *a);
    a->set = *s;
    a->base = *p->base;
    if (a->base.station_stride == 0)
        a->base.station_stride = a->base.n_genes / 2u;
    a->prob = *p;
    a->prob.base = &a->base;
    if (p->hv_ref) {
        a->hv_ref[0] = p->hv_ref[0];
        a->hv_ref[1] = p->hv_ref[1];
        a->prob.hv_ref = a->hv_ref;
    }
    a->par = par;
    a->par_ctx = par_ctx;
    const size_t N = 2u * (size_t)s->pop, n = a->base.n_genes, m = p->n_obj;
    unsigned char *q = mem;
#define CARVE(ptr, type, count) do { ptr = (type *)(void *)q; q += align8((count) * sizeof(type)); } while (0)
    CARVE(a->genes, double, N * n);
    CARVE(a->obj, double, N * m);
    CARVE(a->viol, double, N);
    CARVE(a->rank, uint32_t, N);
    CARVE(a->crowd, double, N);
    CARVE(a->s_genes, double, N * n);
    CARVE(a->s_obj, double, N * m);
    CARVE(a->s_viol, double, N);
    CARVE(a->s_rank, uint32_t, N);
    CARVE(a->s_crowd, double, N);
    CARVE(a->seeds, uint64_t, N);
    CARVE(a->order, uint32_t, N);
    CARVE(a->count, uint32_t, N);
    CARVE(a->front, uint32_t, N);
    CARVE(a->hist, ms_nsga2_gen_stats, (size_t)s->max_gen + 1u);
#undef CARVE
    return MS_NSGA2_OK;
}

/* Evaluation i of the current batch: slot eval_first + i (an item of the parallel-for). */
static int eval_item(void *ctx, uint32_t i)
{
    ms_nsga2 *a = ctx;
    const uint32_t slot = a->eval_first + i, m = a->prob.n_obj;
    double *o = a->obj + (size_t)slot * m, v = 0.0;
    const int rc = a->prob.eval(a->prob.ctx, a->genes + (size_t)slot * a->base.n_genes, a->seeds[slot], o, &v);
    /* canonical form: a NaN objective is the worst value, a NaN violation +inf, a negative one 0 */
    for (uint32_t k = 0; k < m; k++)
        if (isnan(o[k]))
            o[k] = INFINITY;
    a->viol[slot] = isnan(v) ? INFINITY : (v < 0.0 ? 0.0 : v);
    return rc;
}

/* Evaluate slots first .. first + n - 1 of this generation (streams by their index in it). */
static ms_nsga2_status evaluate(ms_nsga2 *a, uint32_t first, uint32_t n, uint32_t generation)
{
    for (uint32_t i = 0; i < n; i++)
        a->seeds[first + i] = ms_rng_derive(a->set.seed, generation, i);
    a->eval_first = first;
    int rc = 0;
    if (a->par) {
        rc = a->par(a->par_ctx, n, eval_item, a);
    } else {
        for (uint32_t i = 0; i < n && rc == 0; i++)
            rc = eval_item(a, i);
    }
    if (rc)
        return MS_NSGA2_E_EVAL;
    a->evaluations += n;
    return MS_NSGA2_OK;
}

/* Sort the first N slots into fronts, crowd every front, and move the best `keep` (rank, then
 * crowding descending, then slot) to slots 0 .. keep-1 in that order. */
static void survive(ms_nsga2 *a, uint32_t N, uint32_t keep)
{
    const uint32_t n = a->base.n_genes, m = a->prob.n_obj;
    const uint32_t n_fronts = ms_nsga2_sort(a->obj, a->viol, N, m, a->rank, a->count, a->front);
    for (uint32_t f = 0; f < n_fronts; f++) {
        uint32_t cnt = 0;
        for (uint32_t i = 0; i < N; i++)
            if (a->rank[i] == f)
                a->front[cnt++] = i;          /* ascending slots */
        ms_nsga2_crowding(a->obj, m, a->front, cnt, a->crowd, a->order);
    }
    /* stable insertion sort of all slots by (rank, -crowding) */
    for (uint32_t i = 0; i < N; i++) {
        uint32_t j = i;
        while (j > 0) {
            const uint32_t p = a->order[j - 1];
            const bool after = a->rank[p] > a->rank[i] || (a->rank[p] == a->rank[i] && a->crowd[p] < a->crowd[i]);
            if (!after)
                break;
            a->order[j] = p;
            j--;
        }
        a->order[j] = i;
    }
    for (uint32_t k = 0; k < keep; k++) {
        const uint32_t src = a->order[k];
        memcpy(a->s_genes + (size_t)k * n, a->genes + (size_t)src * n, n * sizeof(double));
        memcpy(a->s_obj + (size_t)k * m, a->obj + (size_t)src * m, m * sizeof(double));
        a->s_viol[k] = a->viol[src];
        a->s_rank[k] = a->rank[src];
        a->s_crowd[k] = a->crowd[src];
    }
    memcpy(a->genes, a->s_genes, (size_t)keep * n * sizeof(double));
    memcpy(a->obj, a->s_obj, (size_t)keep * m * sizeof(double));
    memcpy(a->viol, a->s_viol, keep * sizeof(double));
    memcpy(a->rank, a->s_rank, keep * sizeof(uint32_t));
    memcpy(a->crowd, a->s_crowd, keep * sizeof(double));
}

ms_nsga2_status ms_nsga2_start(ms_nsga2 *a)
{
    const ms_ga_problem *p = &a->base;
    const uint32_t P = a->set.pop, n = p->n_genes;
    ms_rng_seed(&a->rng, a->set.seed);
    a->generation = 0;
    a->evaluations = 0;
    for (uint32_t i = 0; i < P; i++) {
        double *g = a->genes + (size_t)i * n;
        if (p->init) {
            p->init(p->ctx, &a->rng, g);
        } else {
            for (uint32_t k = 0; k < n; k++)
                g[k] = ms_ga_uniform_grid(p, k, &a->rng, p->lo[k], p->hi[k]);
        }
        ms_ga_snap_repair(p, &a->rng, g);
    }
    const ms_nsga2_status st = evaluate(a, 0, P, 0);
    if (st != MS_NSGA2_OK)
        return st;
    survive(a, P, P);
    a->started = true;
    ms_nsga2_record_stats(a);
    return MS_NSGA2_OK;
}

/* Binary tournament: two distinct uniform picks, the lower rank, then the larger crowding
 * distance, then the lower slot wins. */
static uint32_t tournament(ms_nsga2 *a)
{
    const uint32_t P = a->set.pop;
    const uint32_t i = (uint32_t)ms_rng_below(&a->rng, P);
    uint32_t j = (uint32_t)ms_rng_below(&a->rng, P - 1u);
    if (j >= i)
        j++;
    if (a->rank[i] != a->rank[j])
        return a->rank[i] < a->rank[j] ? i : j;
    if (a->crowd[i] != a->crowd[j])
        return a->crowd[i] > a->crowd[j] ? i : j;
    return i < j ? i : j;
}

ms_nsga2_status ms_nsga2_step(ms_nsga2 *a)
{
    if (!a->started || a->generation >= a->set.max_gen)
        return MS_NSGA2_E_STATE;
    const ms_ga_problem *p = &a->base;
    const uint32_t P = a->set.pop, n = p->n_genes;
    for (uint32_t k = 0; k < P; k += 2) {
        const uint32_t pa = tournament(a), pb = tournament(a);
        double *c1 = a->genes + (size_t)(P + k) * n, *c2 = c1 + n;
        memcpy(c1, a->genes + (size_t)pa * n, n * sizeof(double));
        memcpy(c2, a->genes + (size_t)pb * n, n * sizeof(double));
        ms_ga_mate(&a->set, p, &a->rng, c1, c2);
        ms_ga_mutate(&a->set, p, &a->rng, c1);
        ms_ga_snap_repair(p, &a->rng, c1);
        ms_ga_mutate(&a->set, p, &a->rng, c2);
        ms_ga_snap_repair(p, &a->rng, c2);
    }
    const ms_nsga2_status st = evaluate(a, P, P, a->generation + 1u);
    if (st != MS_NSGA2_OK)
        return st;
    survive(a, 2u * P, P);
    a->generation++;
    ms_nsga2_record_stats(a);
    return MS_NSGA2_OK;
}

uint32_t ms_nsga2_front(const ms_nsga2 *a, uint32_t *idx)
{
    const uint32_t P = a->set.pop, m = a->prob.n_obj;
    uint32_t cnt = 0;
    for (uint32_t i = 0; i < P; i++) {
        if (a->rank[i] != 0 || a->viol[i] != 0.0)
            continue;
        const double *oi = ms_nsga2_obj(a, i);
        uint32_t j = cnt++;
        while (j > 0) {
            const double *oj = ms_nsga2_obj(a, idx[j - 1]);
            int c = 0;
            for (uint32_t k = 0; k < m && c == 0; k++)
                c = oj[k] > oi[k] ? 1 : (oj[k] < oi[k] ? -1 : 0);
            if (c <= 0 && !(c == 0 && idx[j - 1] > i))
                break;
            idx[j] = idx[j - 1];
            j--;
        }
        idx[j] = i;
    }
    return cnt;
}

void ms_nsga2_record_stats(ms_nsga2 *a)
{
    ms_nsga2_gen_stats *h = &a->hist[a->generation];
    /* scratch after survival: front[] for the members, s_viol / s_crowd for their objectives */
    const uint32_t m = ms_nsga2_front(a, a->front);
    h->front_size = m;
    h->evaluations = a->evaluations;
    h->hypervolume = 0.0;
    if (!a->prob.hv_ref)
        return;
    for (uint32_t k = 0; k < m; k++) {
        a->s_viol[k] = ms_nsga2_obj(a, a->front[k])[0];
        a->s_crowd[k] = ms_nsga2_obj(a, a->front[k])[1];
    }
    h->hypervolume = ms_nsga2_hypervolume2(a->s_viol, a->s_crowd, m, a->hv_ref[0], a->hv_ref[1], a->order);
}
