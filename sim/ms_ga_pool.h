/* ms_ga_pool.h - parallel evaluation of a GA batch with POSIX threads.
 *
 * A fixed set of worker threads, created once (ms_ga_pool_start) and reused
 * for every batch, so the generation loop creates no thread and allocates
 * nothing.  The calling thread works too.  Individuals are handed out one at
 * a time (evaluations of a maneuver differ in cost) and every result is
 * written to its own index, so the outcome never depends on which thread ran
 * what: with a deterministic problem->eval, any thread count gives the same
 * numbers bit for bit.
 */
#ifndef MS_GA_POOL_H
#define MS_GA_POOL_H

#include <pthread.h>
#include <stdbool.h>
#include <stdint.h>

#include "ms_ga.h"

#define MS_GA_POOL_MAX_THREADS 256u

typedef struct {
    pthread_t th[MS_GA_POOL_MAX_THREADS];
    uint32_t n_workers;         /* threads besides the caller */
    pthread_mutex_t mu;
    pthread_cond_t cv_work, cv_done;
    uint64_t job_id;            /* incremented per batch */
    bool quit;
    /* current job: item(item_ctx, i) for every i < n */
    int (*item)(void *item_ctx, uint32_t i);
    void *item_ctx;
    /* the current GA batch (ms_ga_pool_batch's items) */
    const ms_ga_problem *p;
    const double *genes;
    const uint64_t *seeds;
    ms_ga_eval *out;
    uint32_t n, next, busy;
    int rc;
} ms_ga_pool;

/* Start n_threads - 1 workers (n_threads 1..MS_GA_POOL_MAX_THREADS); 0 on success. */
int ms_ga_pool_start(ms_ga_pool *pool, uint32_t n_threads);

/* Join the workers (safe on a pool whose start failed half-way). */
void ms_ga_pool_stop(ms_ga_pool *pool);

/* An ms_ga_batch_fn: batch_ctx is the ms_ga_pool.  Returns the first non-zero eval status. */
int ms_ga_pool_batch(void *batch_ctx, const ms_ga_problem *p, const double *genes, uint32_t n,
                     const uint64_t *seeds, ms_ga_eval *out);

/* Run item(item_ctx, i) for every i in [0, n) on the pool's threads (the caller's too), items
 * handed out one at a time; returns when all are done: 0, or the first non-zero item status (items
 * not yet started are then skipped).  item must be thread-safe; results go by index. */
int ms_ga_pool_for(void *pool, uint32_t n, int (*item)(void *item_ctx, uint32_t i), void *item_ctx);

/* Number of online processors (>= 1), the default thread count. */
uint32_t ms_ga_pool_cores(void);

#endif
