/* test_pool.c — lib/run/pool.c: every job runs exactly once on a worker index in range, a full
 * queue refuses at once (SL_EBUSY), submit_wait waits for room, wait_idle waits for the end,
 * destroy lets queued jobs finish, and the work really spreads over the workers. */
#include <setjmp.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <time.h>

#include <cmocka.h>

#include "steerlab/pool.h"

#define NJOBS 2000

typedef struct counter {
    atomic_int runs[NJOBS];
    atomic_int per_worker[8];
    atomic_int bad_worker;
} counter;

static counter cnt;

typedef struct job_arg {
    size_t id;
} job_arg;

static job_arg args[NJOBS];

static void count_job(void *arg, size_t worker)
{
    job_arg *a = arg;
    atomic_fetch_add(&cnt.runs[a->id], 1);
    if (worker >= 8)
        atomic_fetch_add(&cnt.bad_worker, 1);
    else
        atomic_fetch_add(&cnt.per_worker[worker], 1);
}

static void reset(void)
{
    for (size_t i = 0; i < NJOBS; i++) {
        atomic_init(&cnt.runs[i], 0);
        args[i].id = i;
    }
    for (size_t w = 0; w < 8; w++)
        atomic_init(&cnt.per_worker[w], 0);
    atomic_init(&cnt.bad_worker, 0);
}

static void each_job_once(void **state)
{
    (void)state;
    reset();
    sl_pool *pool = NULL;
    assert_int_equal(sl_pool_create(&pool, 3, 16, NULL), 0);
    for (size_t i = 0; i < NJOBS; i++)
        assert_int_equal(sl_pool_submit_wait(pool, count_job, &args[i]), 0);
    sl_pool_wait_idle(pool);
    size_t queued = 9, busy = 9, workers = 0;
    sl_pool_stats(pool, &queued, &busy, &workers);
    assert_int_equal(queued, 0);
    assert_int_equal(busy, 0);
    assert_int_equal(workers, 3);
    for (size_t i = 0; i < NJOBS; i++)
        assert_int_equal(atomic_load(&cnt.runs[i]), 1);
    assert_int_equal(atomic_load(&cnt.bad_worker), 0);
    int total = 0;
    for (size_t w = 0; w < 3; w++)
        total += atomic_load(&cnt.per_worker[w]);
    assert_int_equal(total, NJOBS);
    sl_pool_destroy(pool);
    sl_pool_destroy(NULL);
}

static atomic_int gate;
static atomic_int started;

static void held_job(void *arg, size_t worker)
{
    (void)arg;
    (void)worker;
    atomic_fetch_add(&started, 1);
    while (!atomic_load(&gate)) {
        struct timespec nap = {0, 500000};
        nanosleep(&nap, NULL);
    }
}

static void full_queue_refuses(void **state)
{
    (void)state;
    reset();
    atomic_store(&gate, 0);
    atomic_store(&started, 0);
    sl_pool *pool = NULL;
    assert_int_equal(sl_pool_create(&pool, 2, 3, NULL), 0);
    assert_int_equal(sl_pool_submit(pool, held_job, NULL), 0);
    assert_int_equal(sl_pool_submit(pool, held_job, NULL), 0);
    while (atomic_load(&started) < 2) {
        struct timespec nap = {0, 500000};
        nanosleep(&nap, NULL);
    }
    for (size_t i = 0; i < 3; i++)
        assert_int_equal(sl_pool_submit(pool, count_job, &args[i]), 0);
    assert_int_equal(sl_pool_submit(pool, count_job, &args[3]), SL_EBUSY);
    size_t queued, busy;
    sl_pool_stats(pool, &queued, &busy, NULL);
    assert_int_equal(queued, 3);
    assert_int_equal(busy, 2);
    atomic_store(&gate, 1);
    sl_pool_wait_idle(pool);
    assert_int_equal(atomic_load(&cnt.runs[3]), 0); /* the refused one never ran */
    for (size_t i = 0; i < 3; i++)
        assert_int_equal(atomic_load(&cnt.runs[i]), 1);
    sl_pool_destroy(pool);
}

static void destroy_finishes_queued(void **state)
{
    (void)state;
    reset();
    sl_pool *pool = NULL;
    assert_int_equal(sl_pool_create(&pool, 1, NJOBS, NULL), 0);
    for (size_t i = 0; i < NJOBS; i++)
        assert_int_equal(sl_pool_submit(pool, count_job, &args[i]), 0);
    sl_pool_destroy(pool);
    for (size_t i = 0; i < NJOBS; i++)
        assert_int_equal(atomic_load(&cnt.runs[i]), 1);
}

static void bad_sizes(void **state)
{
    (void)state;
    sl_pool *pool = (sl_pool *)&pool;
    sl_error err;
    assert_int_equal(sl_pool_create(&pool, 0, 4, &err), SL_EPARAM);
    assert_null(pool);
    assert_string_equal(err.param, "workers");
    assert_int_equal(sl_pool_create(&pool, 2, 0, &err), SL_EPARAM);
    assert_null(pool);
}

/* Two busy jobs on two workers overlap in time (the pool really runs in parallel). */
static atomic_int inside, max_inside;

static void busy_job(void *arg, size_t worker)
{
    (void)arg;
    (void)worker;
    int now = atomic_fetch_add(&inside, 1) + 1;
    int seen = atomic_load(&max_inside);
    while (now > seen && !atomic_compare_exchange_weak(&max_inside, &seen, now))
        ;
    struct timespec nap = {0, 20 * 1000000L};
    nanosleep(&nap, NULL);
    atomic_fetch_sub(&inside, 1);
}

static void jobs_overlap(void **state)
{
    (void)state;
    atomic_store(&inside, 0);
    atomic_store(&max_inside, 0);
    sl_pool *pool = NULL;
    assert_int_equal(sl_pool_create(&pool, 2, 8, NULL), 0);
    for (int i = 0; i < 6; i++)
        assert_int_equal(sl_pool_submit(pool, busy_job, NULL), 0);
    sl_pool_wait_idle(pool);
    assert_int_equal(atomic_load(&max_inside), 2);
    sl_pool_destroy(pool);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(each_job_once),
        cmocka_unit_test(full_queue_refuses),
        cmocka_unit_test(destroy_finishes_queued),
        cmocka_unit_test(bad_sizes),
        cmocka_unit_test(jobs_overlap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
