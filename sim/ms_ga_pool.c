/* ms_ga_pool.c - worker threads for ms_ga batches. */
#include "ms_ga_pool.h"

#include <string.h>
#include <unistd.h>

/* Take and run items until none are left; called with the mutex held. */
static void drain(ms_ga_pool *pool)
{
    while (pool->next < pool->n && pool->rc == 0) {
        const uint32_t i = pool->next++;
        pthread_mutex_unlock(&pool->mu);
        const int rc = pool->item(pool->item_ctx, i);
        pthread_mutex_lock(&pool->mu);
        if (rc && pool->rc == 0)
            pool->rc = rc;
    }
}

static void *worker(void *arg)
{
    ms_ga_pool *pool = arg;
    uint64_t seen = 0;
    pthread_mutex_lock(&pool->mu);
    for (;;) {
        while (!pool->quit && pool->job_id == seen)
            pthread_cond_wait(&pool->cv_work, &pool->mu);
        if (pool->quit)
            break;
        seen = pool->job_id;
        pool->busy++;
        drain(pool);
        if (--pool->busy == 0)
            pthread_cond_signal(&pool->cv_done);
    }
    pthread_mutex_unlock(&pool->mu);
    return NULL;
}

int ms_ga_pool_start(ms_ga_pool *pool, uint32_t n_threads)
{
    memset(pool, 0, sizeof *pool);
    if (n_threads < 1 || n_threads > MS_GA_POOL_MAX_THREADS)
        return -1;
    if (pthread_mutex_init(&pool->mu, NULL))
        return -1;
    if (pthread_cond_init(&pool->cv_work, NULL) || pthread_cond_init(&pool->cv_done, NULL))
        return -1;
    for (uint32_t i = 0; i + 1u < n_threads; i++) {
        if (pthread_create(&pool->th[i], NULL, worker, pool)) {
            ms_ga_pool_stop(pool);
            return -1;
        }
        pool->n_workers++;
    }
    return 0;
}

void ms_ga_pool_stop(ms_ga_pool *pool)
{
    pthread_mutex_lock(&pool->mu);
    pool->quit = true;
    pthread_cond_broadcast(&pool->cv_work);
    pthread_mutex_unlock(&pool->mu);
    for (uint32_t i = 0; i < pool->n_workers; i++)
        pthread_join(pool->th[i], NULL);
    pool->n_workers = 0;
    pthread_cond_destroy(&pool->cv_work);
    pthread_cond_destroy(&pool->cv_done);
    pthread_mutex_destroy(&pool->mu);
}

int ms_ga_pool_for(void *pool_ctx, uint32_t n, int (*item)(void *item_ctx, uint32_t i), void *item_ctx)
{
    ms_ga_pool *pool = pool_ctx;
    pthread_mutex_lock(&pool->mu);
    pool->item = item;
    pool->item_ctx = item_ctx;
    pool->n = n;
    pool->next = 0;
    pool->rc = 0;
    pool->job_id++;
    pthread_cond_broadcast(&pool->cv_work);
    pool->busy++;
    drain(pool);
    pool->busy--;
    /* Wait for workers still inside an item of this job. */
    while (pool->busy > 0)
        pthread_cond_wait(&pool->cv_done, &pool->mu);
    const int rc = pool->rc;
    pthread_mutex_unlock(&pool->mu);
    return rc;
}

/* One GA evaluation of the batch set up by ms_ga_pool_batch (fields written before the job starts). */
static int batch_item(void *ctx, uint32_t i)
{
    const ms_ga_pool *pool = ctx;
    const ms_ga_problem *p = pool->p;
    return p->eval(p->ctx, pool->genes + (size_t)i * p->n_genes, pool->seeds[i], &pool->out[i]);
}

int ms_ga_pool_batch(void *batch_ctx, const ms_ga_problem *p, const double *genes, uint32_t n,
                     const uint64_t *seeds, ms_ga_eval *out)
{
    ms_ga_pool *pool = batch_ctx;
    pool->p = p;
    pool->genes = genes;
    pool->seeds = seeds;
    pool->out = out;
    return ms_ga_pool_for(pool, n, batch_item, pool);
}

uint32_t ms_ga_pool_cores(void)
{
    const long n = sysconf(_SC_NPROCESSORS_ONLN);
    if (n < 1)
        return 1;
    return n > (long)MS_GA_POOL_MAX_THREADS ? MS_GA_POOL_MAX_THREADS : (uint32_t)n;
}
