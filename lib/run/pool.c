/* pool.c — fixed worker threads over a bounded ring of jobs, and one integrator workspace per
 * worker (see steerlab/pool.h). */
#include <pthread.h>
#include <stdlib.h>

#include "steerlab/pool.h"

typedef struct job {
    sl_job_fn fn;
    void *arg;
} job;

struct sl_pool {
    pthread_mutex_t lock;
    pthread_cond_t has_job;   /* signalled when a job is queued or on shutdown */
    pthread_cond_t has_room;  /* signalled when a job leaves the queue */
    pthread_cond_t idle;      /* signalled when a job finishes */
    job *ring;                /* constant pointer; entries guarded by lock */
    size_t capacity;          /* constant */
    size_t head, count;       /* lock */
    size_t busy;              /* lock: workers running a job */
    int stopping;             /* lock */
    size_t nthreads;          /* constant */
    pthread_t *threads;       /* constant */
    sl_ode_ws **ws;           /* constant pointer to nws entries; entry i touched only by
                               * worker i (and by destroy after the join) */
    size_t nws;               /* constant */
    struct worker_arg {
        sl_pool *pool;
        size_t index;
    } *args;                  /* constant */
};

static void *worker_main(void *p)
{
    struct worker_arg *wa = p;
    sl_pool *pool = wa->pool;
    pthread_mutex_lock(&pool->lock);
    for (;;) {
        while (pool->count == 0 && !pool->stopping)
            pthread_cond_wait(&pool->has_job, &pool->lock);
        if (pool->count == 0 && pool->stopping)
            break;
        job j = pool->ring[pool->head];
        pool->head = (pool->head + 1) % pool->capacity;
        pool->count--;
        pool->busy++;
        pthread_cond_signal(&pool->has_room);
        pthread_mutex_unlock(&pool->lock);
        j.fn(j.arg, wa->index);
        pthread_mutex_lock(&pool->lock);
        pool->busy--;
        pthread_cond_broadcast(&pool->idle);
    }
    pthread_mutex_unlock(&pool->lock);
    return NULL;
}

int sl_pool_create(sl_pool **out, size_t workers, size_t queue_capacity, sl_error *err)
{
    *out = NULL;
    if (workers < 1 || workers > 1024 || queue_capacity < 1 || queue_capacity > 10000000)
        return sl_error_set(err, SL_EPARAM, "workers",
                            "pool of %zu workers and %zu queue slots is out of range (1..1024, "
                            "1..10000000)",
                            workers, queue_capacity);
    sl_pool *pool = calloc(1, sizeof *pool);
    if (pool == NULL)
        return sl_error_set(err, SL_ENOMEM, "", "out of memory creating the pool");
    pool->ring = calloc(queue_capacity, sizeof *pool->ring);
    pool->threads = calloc(workers, sizeof *pool->threads);
    pool->args = calloc(workers, sizeof *pool->args);
    pool->ws = calloc(workers, sizeof *pool->ws);
    if (pool->ring == NULL || pool->threads == NULL || pool->args == NULL || pool->ws == NULL)
        goto err_alloc;
    pool->capacity = queue_capacity;
    pool->nws = workers;
    pthread_mutex_init(&pool->lock, NULL);
    pthread_cond_init(&pool->has_job, NULL);
    pthread_cond_init(&pool->has_room, NULL);
    pthread_cond_init(&pool->idle, NULL);
    for (size_t i = 0; i < workers; i++) {
        pool->args[i] = (struct worker_arg){.pool = pool, .index = i};
        if (pthread_create(&pool->threads[i], NULL, worker_main, &pool->args[i]) != 0) {
            pool->nthreads = i;
            sl_pool_destroy(pool);
            return sl_error_set(err, SL_ENOMEM, "workers", "could not start worker thread %zu",
                                i);
        }
        pool->nthreads = i + 1;
    }
    *out = pool;
    return 0;

err_alloc:
    free(pool->ring);
    free(pool->threads);
    free(pool->args);
    free(pool->ws);
    free(pool);
    return sl_error_set(err, SL_ENOMEM, "", "out of memory creating the pool");
}

/* Puts a job in the ring; the caller holds the lock and has checked for room. */
static void enqueue(sl_pool *pool, sl_job_fn fn, void *arg)
{
    pool->ring[(pool->head + pool->count) % pool->capacity] = (job){fn, arg};
    pool->count++;
    pthread_cond_signal(&pool->has_job);
}

int sl_pool_submit(sl_pool *pool, sl_job_fn fn, void *arg)
{
    int rc = 0;
    pthread_mutex_lock(&pool->lock);
    if (pool->stopping || pool->count == pool->capacity)
        rc = SL_EBUSY;
    else
        enqueue(pool, fn, arg);
    pthread_mutex_unlock(&pool->lock);
    return rc;
}

int sl_pool_submit_wait(sl_pool *pool, sl_job_fn fn, void *arg)
{
    int rc = 0;
    pthread_mutex_lock(&pool->lock);
    while (!pool->stopping && pool->count == pool->capacity)
        pthread_cond_wait(&pool->has_room, &pool->lock);
    if (pool->stopping)
        rc = SL_EBUSY;
    else
        enqueue(pool, fn, arg);
    pthread_mutex_unlock(&pool->lock);
    return rc;
}

void sl_pool_stats(sl_pool *pool, size_t *queued, size_t *busy, size_t *workers)
{
    pthread_mutex_lock(&pool->lock);
    if (queued)
        *queued = pool->count;
    if (busy)
        *busy = pool->busy;
    if (workers)
        *workers = pool->nthreads;
    pthread_mutex_unlock(&pool->lock);
}

sl_ode_ws *sl_pool_ws(sl_pool *pool, size_t worker)
{
    if (pool == NULL || worker >= pool->nws)
        return NULL;
    if (pool->ws[worker] == NULL && sl_ode_ws_create(&pool->ws[worker], NULL) != 0)
        return NULL;
    return pool->ws[worker];
}

void sl_pool_wait_idle(sl_pool *pool)
{
    pthread_mutex_lock(&pool->lock);
    while (pool->count > 0 || pool->busy > 0)
        pthread_cond_wait(&pool->idle, &pool->lock);
    pthread_mutex_unlock(&pool->lock);
}

void sl_pool_destroy(sl_pool *pool)
{
    if (pool == NULL)
        return;
    pthread_mutex_lock(&pool->lock);
    pool->stopping = 1;
    pthread_cond_broadcast(&pool->has_job);
    pthread_cond_broadcast(&pool->has_room);
    pthread_mutex_unlock(&pool->lock);
    for (size_t i = 0; i < pool->nthreads; i++)
        pthread_join(pool->threads[i], NULL);
    pthread_mutex_destroy(&pool->lock);
    pthread_cond_destroy(&pool->has_job);
    pthread_cond_destroy(&pool->has_room);
    pthread_cond_destroy(&pool->idle);
    for (size_t i = 0; i < pool->nws; i++)
        sl_ode_ws_destroy(pool->ws[i]);
    free(pool->ws);
    free(pool->ring);
    free(pool->threads);
    free(pool->args);
    free(pool);
}
