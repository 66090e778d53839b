/* store_glue.h — private: steerlabd's result store (lib/store, docs/store.md) fed by the job
 * and sweep registries. jobs.c calls srv_store_tee before a run and srv_store_run_end after it
 * (before the run's output answers, so a result is stored when it is reported); sweeps are
 * stored by a sweep listener, case by case. Everything is a no-op with --no-store. */
#ifndef SRV_STORE_GLUE_H
#define SRV_STORE_GLUE_H

#include "srv.h"
#include "steerlab/request.h"
#include "steerlab/result.h"
#include "steerlab/store.h"

/* Opens the store per app->cfg (--data, --no-store, --store-fsync, --store-compress), applies
 * retention once, and registers the sweep listener (call after srv_sweeps_create, before the
 * daemon takes requests). *first_run and *first_sweep are the numbers the registries must
 * start from, so ids never repeat across restarts (1 with --no-store). Returns 0 or -1 with a
 * log line (a data folder that cannot be opened stops the start-up). */
int srv_store_start(srv_app *app, unsigned long *first_run, unsigned long *first_sweep);
void srv_store_stop(srv_app *app);
/* The open store, or NULL with --no-store. */
sl_store *srv_store_db(const srv_app *app);

/* The frames of one run on their way to its output, collected (up to --store-max-frames) for
 * the store. srv_store_tee fills *t and returns the sink to give the model (inner when the
 * store is off); srv_store_tee_free releases what was collected. */
typedef struct srv_store_frames {
    const sl_sink *inner;
    sl_sink sink;
    sl_series series;
    long cap;
    int on;
} srv_store_frames;
const sl_sink *srv_store_tee(srv_app *app, const sl_request *req, const sl_sink *inner,
                             srv_store_frames *t);
void srv_store_tee_free(srv_store_frames *t);

/* A finished run as jobs.c knows it. num is the N of its id "r-N"; err NULL on success. */
typedef struct srv_store_run {
    unsigned long num;
    const sl_request *req;
    const char *state; /* srv_job_state_name() */
    const double *metrics;
    const sl_error *err;
    double created_s, started_s, finished_s; /* Unix time; NaN when not reached */
    const srv_store_frames *tee;                /* NULL: no history */
} srv_store_run;

/* Stores the run; a failure (full disk, read-only folder) is logged and counted, never fails
 * the run. */
void srv_store_run_end(srv_app *app, const srv_store_run *r);

/* The answer cache (routes.c's POST /v1/runs): the key of a request answered in content type
 * `type`; a hit appends the stored bytes to b and returns 1. */
void srv_store_key(const sl_request *req, const char *type, uint8_t key[SL_STORE_KEY_LEN]);
int srv_store_cache_hit(srv_app *app, const uint8_t key[SL_STORE_KEY_LEN], sl_buf *b);
/* Remembers the exact bytes answered for run num under key (after srv_store_run_end). */
void srv_store_cache_put(srv_app *app, unsigned long num, const uint8_t key[SL_STORE_KEY_LEN],
                         const char *type, const char *bytes, size_t len);

#endif
