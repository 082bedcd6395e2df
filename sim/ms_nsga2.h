/* ms_nsga2.h - NSGA-II (Deb, Pratap, Agarwal & Meyarivan 2002): a multi-objective genetic
 * algorithm that keeps a whole trade-off front instead of one weighted optimum (the thesis's
 * future work, METHOD.md 6).  Every objective is minimised.
 *
 * The genes, their bounds, grid and rules are an ms_ga_problem (its init, repair, reset_gene,
 * gauss_gene, cut points and station stride; its eval is not used), bred by the GA's own
 * operators (ms_ga_mate, ms_ga_mutate, ms_ga_snap_repair: the thesis's single point, single
 * station, reset and gauss, or SBX and polynomial).  The objectives come from this problem's eval.
 *
 * Shape as ms_ga.h: the caller owns the memory (ms_nsga2_mem_size, ms_nsga2_init), nothing is
 * allocated after that.  One run = ms_nsga2_start (generation 0: P evaluations) then
 * ms_nsga2_step per generation (P evaluations) until the generation count reaches max_gen.
 *
 * One generation:
 *   1. P offspring: parents by binary tournament (two distinct uniform picks; the lower rank
 *      wins, then the larger crowding distance, then the lower slot), mated in pairs, each
 *      child mutated (mutation_rate genes), snapped to the grid and repaired;
 *   2. evaluated (the caller's parallel-for, any thread count);
 *   3. parents + offspring (2P) sorted into non-dominated fronts (below), the crowding
 *      distance computed per front, and the next P taken front by front; the front that does
 *      not fit whole gives its members of largest crowding distance.
 * Dominance is constrained (Deb 2000): a feasible individual (violation 0) dominates an
 * infeasible one, an infeasible one with the smaller violation dominates a larger one, and
 * between feasible ones a dominates b when it is no worse in every objective and better in
 * one.  An individual whose objectives and violation equal an earlier slot's exactly is
 * dominated by it (so a front holds no two identical points: duplicates sort into later fronts
 * and the front keeps its spread).  NaN objectives count as +inf, a NaN violation as +inf.
 *
 * Determinism: the run's stream (rng) is consumed only by the thread calling ms_nsga2_step;
 * evaluation i of generation g gets ms_rng_derive(seed, g, i) and writes its result by index;
 * every sort is stable (ties keep slot order).  A run is bit-identical for any evaluator.
 *
 * After ms_nsga2_start / ms_nsga2_step the population slots 0..P-1 are in survival order
 * (rank ascending, then crowding distance descending, then the slot in the merged 2P set),
 * with rank and crowding distance of the merged sort: plain data that ms_nsga2_ckpt.h saves.
 */
#ifndef MS_NSGA2_H
#define MS_NSGA2_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "ms_ga.h"
#include "ms_rng.h"

#define MS_NSGA2_MAX_OBJ 4u

typedef enum {
    MS_NSGA2_OK = 0,
    MS_NSGA2_E_SETTINGS,        /* a setting outside its range (field names it) */
    MS_NSGA2_E_PROBLEM,         /* genes/bounds/objectives inconsistent */
    MS_NSGA2_E_MEMORY,          /* mem NULL, misaligned or smaller than ms_nsga2_mem_size() */
    MS_NSGA2_E_EVAL,            /* an evaluation reported an error */
    MS_NSGA2_E_STATE            /* called out of order (step before start, after the end) */
} ms_nsga2_status;

/* The problem: genes and rules from base (base->eval unused), n_obj minimised objectives. */
typedef struct {
    const ms_ga_problem *base;
    uint32_t n_obj;             /* 1..MS_NSGA2_MAX_OBJ */
    /* Objectives obj[n_obj] (minimised) and violation (>= 0; 0 = feasible) of one individual;
     * seed = its private stream.  Thread-safe; non-zero return = fatal error. */
    int (*eval)(void *ctx, const double *genes, uint64_t seed, double *obj, double *violation);
    void *ctx;
    /* The reference point of the per-generation hypervolume (n_obj == 2 only; NULL: none). */
    const double *hv_ref;
} ms_nsga2_problem;

/* What one generation left: the size of the feasible non-dominated front, its hypervolume
 * against problem->hv_ref (0 without one), the evaluations so far. */
typedef struct {
    uint32_t front_size;
    double hypervolume;
    uint64_t evaluations;
} ms_nsga2_gen_stats;

/* Run item(item_ctx, i) for every i < n, in any order and on any thread; 0, or the first
 * non-zero item status.  ms_ga_pool_for (ms_ga_pool.h) is one; NULL = serial, in order. */
typedef int (*ms_nsga2_for_fn)(void *for_ctx, uint32_t n, int (*item)(void *item_ctx, uint32_t i),
                               void *item_ctx);

/* Run state; read-only for callers.  Uses of the settings: pop (even, 4..MS_GA_MAX_POP),
 * max_gen, mating, mutation, mutation_rate, sbx_eta, pm_eta, seed; the others are ignored. */
typedef struct {
    ms_ga_settings set;
    ms_ga_problem base;         /* copy of *prob.base */
    ms_nsga2_problem prob;
    ms_nsga2_for_fn par;
    void *par_ctx;
    ms_rng rng;
    uint32_t generation;
    uint64_t evaluations;
    bool started;
    uint32_t eval_first;        /* first slot of the batch being evaluated */
    double hv_ref[2];           /* copy of *prob.hv_ref */
    /* caller memory, carved by ms_nsga2_init: 2P slots (0..P-1 the population, P..2P-1 offspring) */
    double *genes;              /* 2P x n_genes */
    double *obj;                /* 2P x n_obj */
    double *viol;               /* 2P */
    uint32_t *rank;             /* 2P: front index, 0 = non-dominated */
    double *crowd;              /* 2P: crowding distance (+inf at a front's ends) */
    uint64_t *seeds;            /* 2P */
    ms_nsga2_gen_stats *hist;   /* max_gen + 1: generations 0 .. generation */
    /* scratch */
    double *s_genes, *s_obj, *s_viol, *s_crowd;
    uint32_t *s_rank, *order, *count, *front;
} ms_nsga2;

/* Bytes of caller memory for these settings and problem. */
size_t ms_nsga2_mem_size(const ms_ga_settings *s, const ms_nsga2_problem *p);

/* Check settings and problem; on error *field (may be NULL) names the bad one (static string). */
ms_nsga2_status ms_nsga2_check(const ms_ga_settings *s, const ms_nsga2_problem *p, const char **field);

/* Bind settings, problem, parallel-for (NULL = serial) and memory (8-byte aligned). */
ms_nsga2_status ms_nsga2_init(ms_nsga2 *a, const ms_ga_settings *s, const ms_nsga2_problem *p,
                              ms_nsga2_for_fn par, void *par_ctx, void *mem, size_t mem_size);

/* Seed the stream, create, evaluate, sort and rank generation 0 (P evaluations). */
ms_nsga2_status ms_nsga2_start(ms_nsga2 *a);

/* One generation (P evaluations); MS_NSGA2_E_STATE before start or once generation == max_gen. */
ms_nsga2_status ms_nsga2_step(ms_nsga2 *a);

/* true once the generation count reached max_gen. */
static inline bool ms_nsga2_done(const ms_nsga2 *a) { return a->started && a->generation >= a->set.max_gen; }

/* Genes and objectives of population slot i (0..P-1). */
static inline const double *ms_nsga2_genes(const ms_nsga2 *a, uint32_t i)
{
    return a->genes + (size_t)i * a->base.n_genes;
}
static inline const double *ms_nsga2_obj(const ms_nsga2 *a, uint32_t i)
{
    return a->obj + (size_t)i * a->prob.n_obj;
}

/* The non-dominated, feasible members of the population (rank 0, violation 0) into idx[P],
 * ordered by objective 0, then 1, ... ascending, ties by slot; returns their count. */
uint32_t ms_nsga2_front(const ms_nsga2 *a, uint32_t *idx);

/* The statistics of the current population into a->hist[a->generation] (ms_nsga2_start and
 * ms_nsga2_step call it; a checkpoint reader may). */
void ms_nsga2_record_stats(ms_nsga2 *a);

/* ---- the pieces, on their own (tests, reports) ---------------------------------------- */

/* Constrained dominance of the text above between individuals i and j (i != j) of a set:
 * objectives obj (n x n_obj rows), violations viol; i's slot before j's decides exact twins. */
bool ms_nsga2_dominates(const double *obj, const double *viol, uint32_t n_obj, uint32_t i, uint32_t j);

/* Non-dominated sorting of n individuals: rank[i] = front index (0 = non-dominated); count[n] and
 * front[n] are scratch.  Returns the number of fronts.  O(n^2) dominance checks per front pass. */
uint32_t ms_nsga2_sort(const double *obj, const double *viol, uint32_t n, uint32_t n_obj, uint32_t *rank,
                       uint32_t *count, uint32_t *front);

/* Crowding distance of the m members idx[m] of one front (obj rows as above) into crowd[idx[k]]:
 * per objective the members sorted ascending (stable), the two ends +inf, the others the sum over
 * objectives of (next - previous) / (max - min) (an objective with max == min or a non-finite
 * range adds 0).  order[m] is scratch. */
void ms_nsga2_crowding(const double *obj, uint32_t n_obj, const uint32_t *idx, uint32_t m, double *crowd,
                       uint32_t *order);

/* Exact 2-D hypervolume (both objectives minimised) of points (x[i], y[i]), i < n, against the
 * reference point (ref_x, ref_y): the area dominated by the points and bounded by the reference;
 * points not strictly better than the reference in both objectives add nothing, non-finite ones
 * are skipped, dominated ones add nothing.  order[n] is scratch. */
double ms_nsga2_hypervolume2(const double *x, const double *y, uint32_t n, double ref_x, double ref_y,
                             uint32_t *order);

/* Static name of a status. */
const char *ms_nsga2_status_name(ms_nsga2_status s);

#endif
