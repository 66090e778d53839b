/* jobs.c — the job registry: ids, lifecycle (queued → running → done | failed | canceled),
 * cancellation through the model's cancel flag, the server's per-run limits, and the kept
 * history of finished runs; and the sweep registry on lib/run's sweep executor.
 *
 * A job is reference counted: the registry holds one until the job is evicted, the worker
 * one until it has finished, the HTTP exchange one while it waits, and an open stream one
 * until its reader closes. All mutable job fields are guarded by the registry's lock. */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "jobs.h"
#include "metrics.h"
#include "stream.h"
#include "sweeps.h"
#include "steerlab/result.h"
#include "steerlab/run.h"
#ifdef SRV_HAVE_SWEEP
#include "steerlab/sweep.h"
#endif

#define NBUCKETS 1024

struct srv_job {
    srv_jobs *jobs;             /* constant */
    unsigned long num;          /* constant: the id's number */
    char id[24];                /* constant: "r-<num>" */
    sl_request req;             /* constant once queued; req.opt.cancel → cancel */
    atomic_int cancel;          /* raised by DELETE, a closed stream reader, shutdown */
    srv_stream *stream;         /* worker only: writer reference, NULL without streaming */
    int streaming;              /* constant */
    int has_output;             /* constant: frames and outcome go to `output` */
    srv_job_output output;      /* constant */
    void (*on_done)(void *);    /* constant */
    void *on_done_arg;          /* constant */
    double created_wall;        /* constant: Unix time of creation */
    int refs;                   /* lock */
    srv_job_state state;        /* lock */
    double created, started, finished; /* lock: srv_now() times, 0 until they happen */
    long frames;                /* lock: frames delivered (streams) */
    double cancel_latency_s;    /* lock: reader closed → run ended, NaN when not applicable */
    sl_error err;               /* lock: when failed or canceled */
    double metrics[SL_MAX_METRICS]; /* lock: when done */
    char *reply;                /* lock: answer for the waiting POST, taken by srv_job_reply */
    srv_job *prev, *next;       /* lock: registry list, oldest first */
    srv_job *hnext;             /* lock: hash chain */
};

struct srv_jobs {
    srv_app *app;               /* constant */
    pthread_mutex_t lock;
    pthread_cond_t idle;        /* signalled when a job finishes */
    unsigned long next_num;     /* lock */
    srv_job *head, *tail;       /* lock */
    srv_job *buckets[NBUCKETS]; /* lock */
    size_t count[SRV_JOB_NSTATES]; /* lock */
};

static const char *const state_names[SRV_JOB_NSTATES] = {"queued", "running", "done",
                                                         "failed", "canceled"};

const char *srv_job_state_name(srv_job_state s)
{
    return s < SRV_JOB_NSTATES ? state_names[s] : "unknown";
}

int srv_jobs_create(srv_jobs **out, srv_app *app)
{
    srv_jobs *j = calloc(1, sizeof *j);
    *out = j;
    if (j == NULL)
        return -1;
    j->app = app;
    j->next_num = 1;
    pthread_mutex_init(&j->lock, NULL);
    pthread_condattr_t ca;
    pthread_condattr_init(&ca);
    pthread_condattr_setclock(&ca, CLOCK_MONOTONIC);
    pthread_cond_init(&j->idle, &ca);
    pthread_condattr_destroy(&ca);
    return 0;
}

static void job_free(srv_job *job)
{
    free(job->reply);
    free(job);
}

/* Drops a reference; lock held. Returns the job when it must be freed (outside the lock). */
static srv_job *unref_locked(srv_job *job)
{
    return --job->refs == 0 ? job : NULL;
}

void srv_job_unref(srv_job *job)
{
    if (job == NULL)
        return;
    srv_jobs *jobs = job->jobs;
    pthread_mutex_lock(&jobs->lock);
    srv_job *dead = unref_locked(job);
    pthread_mutex_unlock(&jobs->lock);
    if (dead)
        job_free(dead);
}

void srv_jobs_destroy(srv_jobs *jobs)
{
    if (jobs == NULL)
        return;
    for (srv_job *job = jobs->head, *next; job; job = next) {
        next = job->next;
        if (--job->refs == 0)
            job_free(job);
    }
    pthread_cond_destroy(&jobs->idle);
    pthread_mutex_destroy(&jobs->lock);
    free(jobs);
}

/* Unlinks a job from the list and its hash chain; lock held. */
static void unlink_locked(srv_jobs *jobs, srv_job *job)
{
    if (job->prev)
        job->prev->next = job->next;
    else
        jobs->head = job->next;
    if (job->next)
        job->next->prev = job->prev;
    else
        jobs->tail = job->prev;
    srv_job **p = &jobs->buckets[job->num % NBUCKETS];
    while (*p && *p != job)
        p = &(*p)->hnext;
    if (*p)
        *p = job->hnext;
    jobs->count[job->state]--;
}

/* Evicts the oldest finished jobs beyond keep_jobs; lock held. Returns a chain (through
 * hnext) of jobs to free outside the lock. */
static srv_job *evict_locked(srv_jobs *jobs)
{
    size_t kept = jobs->count[SRV_JOB_DONE] + jobs->count[SRV_JOB_FAILED] +
                  jobs->count[SRV_JOB_CANCELED];
    srv_job *dead = NULL;
    for (srv_job *job = jobs->head, *next; job && kept > jobs->app->cfg->keep_jobs;
         job = next) {
        next = job->next;
        if (job->state < SRV_JOB_DONE)
            continue;
        unlink_locked(jobs, job);
        kept--;
        if (unref_locked(job)) {
            job->hnext = dead;
            dead = job;
        }
    }
    return dead;
}

int srv_jobs_limit(const srv_jobs *jobs, sl_request *req, sl_error *err)
{
    const srv_config *c = jobs->app->cfg;
    sl_run_options *o = &req->opt;
    if (o->max_steps > c->max_steps)
        return sl_error_set(err, SL_ELIMIT, "max_steps",
                            "output.max_steps = %ld is above the server limit of %ld steps",
                            o->max_steps, c->max_steps);
    if (o->max_steps == 0)
        o->max_steps = c->max_steps;
    if (o->max_wall_s > c->max_wall_s)
        return sl_error_set(err, SL_ELIMIT, "max_wall_s",
                            "output.max_wall_s = %g is above the server limit of %g s",
                            o->max_wall_s, c->max_wall_s);
    if (o->max_wall_s == 0)
        o->max_wall_s = c->max_wall_s;
    o->max_samples = req->series ? c->max_series_samples : c->max_samples;
    long n = sl_frame_count(o->duration_s, o->sample_rate_hz);
    if (n < 0 || n > o->max_samples)
        return sl_error_set(err, SL_ELIMIT, "duration_s",
                            "duration_s = %g at sample_rate_hz = %g gives %ld frames; the "
                            "server limit is %ld%s",
                            o->duration_s, o->sample_rate_hz, n, o->max_samples,
                            req->series ? " when output.series collects them (stream instead)"
                                        : "");
    return sl_run_options_check(req->model, o, err);
}

static void set_state_locked(srv_jobs *jobs, srv_job *job, srv_job_state st)
{
    jobs->count[job->state]--;
    job->state = st;
    jobs->count[st]++;
}

/* The reader of the job's stream went away: cancel the run (see stream.h on_close). */
static void stream_closed(void *arg)
{
    srv_job *job = arg;
    atomic_store(&job->cancel, 1);
    srv_job_unref(job);
}

static void log_job(const srv_job *job, double wall_s, long frames)
{
    char msg[512];
    if (job->state == SRV_JOB_DONE)
        srv_log(SRV_LOG_INFO, "job", "id=%s model=%s state=done wall_ms=%.3f frames=%ld", job->id,
                job->req.model->name, wall_s * 1e3, frames);
    else if (isnan(job->cancel_latency_s))
        srv_log(SRV_LOG_INFO, "job", "id=%s model=%s state=%s wall_ms=%.3f frames=%ld code=%s "
                "error=%s", job->id, job->req.model->name, srv_job_state_name(job->state),
                wall_s * 1e3, frames, sl_strerror(job->err.code),
                srv_log_quote(msg, sizeof msg, job->err.message));
    else
        srv_log(SRV_LOG_INFO, "job", "id=%s model=%s state=%s wall_ms=%.3f frames=%ld "
                "cancel_latency_ms=%.3f", job->id, job->req.model->name,
                srv_job_state_name(job->state), wall_s * 1e3, frames,
                job->cancel_latency_s * 1e3);
}

/* The pool job: runs the model, streams or collects its output, records the outcome. */
static void job_main(void *arg, size_t worker)
{
    srv_job *job = arg;
    srv_jobs *jobs = job->jobs;
    job->req.opt.ws = sl_pool_ws(jobs->app->pool, worker); /* the worker's integrators */
    const sl_model *m = job->req.model;
    sl_error err;
    sl_error_clear(&err);
    double metrics[SL_MAX_METRICS];
    for (size_t i = 0; i < SL_MAX_METRICS; i++)
        metrics[i] = NAN;
    sl_series series;
    int collect = job->stream == NULL && job->req.series;
    size_t nch = job->req.opt.nchannels ? job->req.opt.nchannels : m->nchannels;
    sl_series_init(&series, nch);
    sl_buf doc = {0};
    int rc = 0;

    pthread_mutex_lock(&jobs->lock);
    int canceled = atomic_load(&job->cancel);
    if (!canceled) {
        set_state_locked(jobs, job, SRV_JOB_RUNNING);
        job->started = srv_now();
    }
    pthread_mutex_unlock(&jobs->lock);
    double t0 = srv_now();

    if (canceled) {
        rc = sl_error_set(&err, SL_ECANCELED, "", "run %s canceled before it started", job->id);
        if (job->stream)
            srv_stream_end(job->stream, m, NULL, &err);
    } else if (job->has_output) {
        if (job->output.begin)
            rc = job->output.begin(job->output.ctx, job, &job->req.opt, &err);
        if (rc == 0)
            rc = sl_run(m, job->req.params, &job->req.opt, &job->output.sink, metrics, &err);
    } else if (job->stream) {
        rc = srv_stream_begin(job->stream, m, job->req.params, &job->req.opt);
        if (rc == 0) {
            sl_sink sink = srv_stream_sink(job->stream);
            rc = sl_run(m, job->req.params, &job->req.opt, &sink, metrics, &err);
        } else {
            sl_error_set(&err, rc, "", "stream of %s could not start: %s", job->id,
                         sl_strerror(rc));
        }
        if (rc == SL_EIO)
            sl_error_set(&err, SL_EIO, "", "the client did not read the stream for %g s; run "
                         "%s stopped", jobs->app->cfg->stream_stall_s, job->id);
        srv_stream_end(job->stream, m, metrics, rc ? &err : NULL);
    } else {
        sl_sink sink = sl_series_sink(&series);
        rc = sl_run(m, job->req.params, &job->req.opt, collect ? &sink : NULL, metrics, &err);
        if (rc == 0)
            sl_json_result(&doc, m, job->req.params, metrics, &job->req.opt,
                           collect ? &series : NULL);
        else
            sl_json_error(&doc, &err);
    }
    sl_series_free(&series);
    double wall = srv_now() - t0;
    long frames = job->stream ? srv_stream_frames(job->stream) : 0;
    double closed_at = job->stream ? srv_stream_closed_at(job->stream) : 0;
    srv_stream_unref(job->stream); /* the writer's reference */
    job->stream = NULL;

    pthread_mutex_lock(&jobs->lock);
    job->finished = srv_now();
    job->frames = frames;
    job->err = err;
    memcpy(job->metrics, metrics, sizeof job->metrics);
    if (rc == SL_ECANCELED && closed_at > 0)
        job->cancel_latency_s = job->finished - closed_at;
    if (doc.failed) {
        sl_buf_free(&doc);
        sl_error_set(&job->err, SL_ENOMEM, "", "out of memory writing the result of %s",
                     job->id);
        sl_json_error(&doc, &job->err);
        rc = SL_ENOMEM;
    }
    job->reply = sl_buf_take(&doc);
    srv_job_state final = rc == 0 ? SRV_JOB_DONE
                                  : rc == SL_ECANCELED ? SRV_JOB_CANCELED : SRV_JOB_FAILED;
    set_state_locked(jobs, job, final);
    srv_job *dead = evict_locked(jobs);
    pthread_cond_broadcast(&jobs->idle);
    pthread_mutex_unlock(&jobs->lock);
    for (srv_job *d = dead, *next; d; d = next) {
        next = d->hnext;
        job_free(d);
    }
    sl_buf_free(&doc);

    srv_metrics_run(jobs->app->metrics, wall);
    if (frames)
        srv_metrics_frames(jobs->app->metrics, frames);
    if (srv_log_enabled(SRV_LOG_INFO))
        log_job(job, wall, frames);
    if (job->has_output && job->output.end)
        job->output.end(job->output.ctx, job, final, metrics, rc ? &err : NULL);
    if (job->on_done)
        job->on_done(job->on_done_arg);
    srv_job_unref(job);
}

/* Queues a job with either a stream, another output (o) or neither. */
static int start_job(srv_jobs *jobs, const sl_request *req, srv_stream *stream,
                     const srv_job_output *o, void (*on_done)(void *), void *arg,
                     srv_job **out, sl_error *err)
{
    *out = NULL;
    srv_job *job = calloc(1, sizeof *job);
    if (job == NULL)
        return sl_error_set(err, SL_ENOMEM, "", "out of memory queueing a run");
    job->jobs = jobs;
    job->req = *req;
    if (job->req.opt.nchannels)
        job->req.opt.channels = job->req.channels; /* point into our copy */
    atomic_init(&job->cancel, 0);
    job->req.opt.cancel = &job->cancel;
    job->stream = stream;
    job->streaming = stream != NULL;
    if (o) {
        job->output = *o;
        job->has_output = 1;
    }
    job->on_done = on_done;
    job->on_done_arg = arg;
    job->cancel_latency_s = NAN;
    struct timespec wall;
    clock_gettime(CLOCK_REALTIME, &wall);
    job->created_wall = (double)wall.tv_sec + (double)wall.tv_nsec * 1e-9;
    /* References: registry, worker, caller, and the stream's reader (on_close). */
    job->refs = stream ? 4 : 3;

    pthread_mutex_lock(&jobs->lock);
    job->num = jobs->next_num++;
    snprintf(job->id, sizeof job->id, "r-%lu", job->num);
    job->created = srv_now();
    job->state = SRV_JOB_QUEUED;
    jobs->count[SRV_JOB_QUEUED]++;
    job->prev = jobs->tail;
    if (jobs->tail)
        jobs->tail->next = job;
    else
        jobs->head = job;
    jobs->tail = job;
    job->hnext = jobs->buckets[job->num % NBUCKETS];
    jobs->buckets[job->num % NBUCKETS] = job;
    pthread_mutex_unlock(&jobs->lock);

    if (stream) {
        srv_stream_ref(stream); /* the writer's */
        srv_stream_set_cancel(stream, &job->cancel);
        srv_stream_on_close(stream, stream_closed, job);
    }
    if (sl_pool_submit(jobs->app->pool, job_main, job) != 0) {
        if (stream) {
            srv_stream_on_close(stream, NULL, NULL);
            srv_stream_set_cancel(stream, NULL);
            srv_stream_unref(stream);
        }
        pthread_mutex_lock(&jobs->lock);
        unlink_locked(jobs, job);
        pthread_mutex_unlock(&jobs->lock);
        job_free(job);
        size_t queued = 0, busy = 0, workers = 0;
        sl_pool_stats(jobs->app->pool, &queued, &busy, &workers);
        return sl_error_set(err, SL_EBUSY, "", "the job queue is full (%zu waiting, %zu of %zu "
                            "workers busy); retry later", queued, busy, workers);
    }
    *out = job;
    return 0;
}

int srv_jobs_start(srv_jobs *jobs, const sl_request *req, srv_stream *stream,
                   void (*on_done)(void *), void *arg, srv_job **out, sl_error *err)
{
    return start_job(jobs, req, stream, NULL, on_done, arg, out, err);
}

int srv_jobs_start_output(srv_jobs *jobs, const sl_request *req, const srv_job_output *o,
                          srv_job **out, sl_error *err)
{
    return start_job(jobs, req, NULL, o, NULL, NULL, out, err);
}

srv_job *srv_jobs_find(srv_jobs *jobs, const char *id)
{
    if (strncmp(id, "r-", 2) != 0)
        return NULL;
    char *end = NULL;
    unsigned long num = strtoul(id + 2, &end, 10);
    if (end == id + 2 || *end)
        return NULL;
    pthread_mutex_lock(&jobs->lock);
    srv_job *job = jobs->buckets[num % NBUCKETS];
    while (job && job->num != num)
        job = job->hnext;
    if (job)
        job->refs++;
    pthread_mutex_unlock(&jobs->lock);
    return job;
}

const char *srv_job_id(const srv_job *job) { return job->id; }

srv_job_state srv_job_state_of(srv_job *job)
{
    pthread_mutex_lock(&job->jobs->lock);
    srv_job_state s = job->state;
    pthread_mutex_unlock(&job->jobs->lock);
    return s;
}

srv_job_state srv_job_cancel(srv_job *job)
{
    pthread_mutex_lock(&job->jobs->lock);
    srv_job_state s = job->state;
    if (s < SRV_JOB_DONE)
        atomic_store(&job->cancel, 1);
    pthread_mutex_unlock(&job->jobs->lock);
    return s;
}

static void time_field(sl_buf *b, const char *name, double mono, double created_mono,
                       double created_wall)
{
    sl_buf_printf(b, ",\"%s\":", name);
    if (mono > 0)
        sl_buf_number(b, created_wall + (mono - created_mono));
    else
        sl_buf_puts(b, "null");
}

void srv_job_json(srv_job *job, sl_buf *b)
{
    srv_jobs *jobs = job->jobs;
    const sl_model *m = job->req.model;
    pthread_mutex_lock(&jobs->lock);
    sl_buf_puts(b, "{\"id\":");
    sl_buf_json_string(b, job->id);
    sl_buf_puts(b, ",\"model\":");
    sl_buf_json_string(b, m->name);
    sl_buf_puts(b, ",\"state\":");
    sl_buf_json_string(b, srv_job_state_name(job->state));
    sl_buf_printf(b, ",\"streaming\":%s", job->streaming ? "true" : "false");
    time_field(b, "created_s", job->created, job->created, job->created_wall);
    time_field(b, "started_s", job->started, job->created, job->created_wall);
    time_field(b, "finished_s", job->finished, job->created, job->created_wall);
    sl_buf_printf(b, ",\"frames\":%ld,\"expected_frames\":%ld", job->frames,
                  sl_frame_count(job->req.opt.duration_s, job->req.opt.sample_rate_hz));
    if (!isnan(job->cancel_latency_s)) {
        sl_buf_puts(b, ",\"cancel_latency_s\":");
        sl_buf_number(b, job->cancel_latency_s);
    }
    if (job->state == SRV_JOB_FAILED || job->state == SRV_JOB_CANCELED) {
        sl_buf_puts(b, ",");
        sl_buf b2 = {0};
        sl_json_error(&b2, &job->err); /* {"error":{…}} → splice its member */
        if (b2.data && b2.len > 2)
            sl_buf_append(b, b2.data + 1, b2.len - 2);
        sl_buf_free(&b2);
    }
    if (job->state == SRV_JOB_DONE) {
        sl_buf_puts(b, ",\"result\":");
        sl_json_result(b, m, job->req.params, job->metrics, &job->req.opt, NULL);
    }
    sl_buf_puts(b, "}");
    pthread_mutex_unlock(&jobs->lock);
}

int srv_job_reply(srv_job *job, sl_buf *b)
{
    pthread_mutex_lock(&job->jobs->lock);
    int status = job->state == SRV_JOB_DONE ? 200 : sl_error_http_status(job->err.code);
    if (job->reply)
        sl_buf_puts(b, job->reply);
    free(job->reply);
    job->reply = NULL;
    pthread_mutex_unlock(&job->jobs->lock);
    return status;
}

void srv_jobs_counts(srv_jobs *jobs, size_t counts[SRV_JOB_NSTATES])
{
    pthread_mutex_lock(&jobs->lock);
    memcpy(counts, jobs->count, sizeof jobs->count);
    pthread_mutex_unlock(&jobs->lock);
}

int srv_jobs_wait_idle(srv_jobs *jobs, double timeout_s)
{
    struct timespec until;
    clock_gettime(CLOCK_MONOTONIC, &until);
    until.tv_sec += (time_t)timeout_s;
    until.tv_nsec += (long)((timeout_s - (double)(long)timeout_s) * 1e9);
    if (until.tv_nsec >= 1000000000L) {
        until.tv_sec++;
        until.tv_nsec -= 1000000000L;
    }
    int rc = 0;
    pthread_mutex_lock(&jobs->lock);
    while (jobs->count[SRV_JOB_QUEUED] + jobs->count[SRV_JOB_RUNNING] > 0 && rc == 0)
        rc = pthread_cond_timedwait(&jobs->idle, &jobs->lock, &until);
    int busy = jobs->count[SRV_JOB_QUEUED] + jobs->count[SRV_JOB_RUNNING] > 0;
    pthread_mutex_unlock(&jobs->lock);
    return busy;
}

void srv_jobs_cancel_all(srv_jobs *jobs)
{
    pthread_mutex_lock(&jobs->lock);
    for (srv_job *job = jobs->head; job; job = job->next)
        if (job->state < SRV_JOB_DONE)
            atomic_store(&job->cancel, 1);
    pthread_mutex_unlock(&jobs->lock);
}

/* ---- sweeps ---- */

#ifdef SRV_HAVE_SWEEP

#define KEEP_SWEEPS_MAX 100

/* One sweep of the registry. refs: the registry's and each request's that is reading it. */
typedef struct sweep_entry {
    unsigned long num;          /* constant */
    char id[24];                /* constant: "s-<num>" */
    sl_sweep *sw;               /* constant */
    srv_sweeps *owner;          /* constant */
    double t0;                  /* constant: srv_now() at start */
    int refs;                   /* owner->lock */
    struct sweep_entry *next;   /* owner->lock: newest first */
} sweep_entry;

struct srv_sweeps {
    srv_app *app;               /* constant */
    pthread_mutex_t lock;
    unsigned long next_num;     /* lock */
    sweep_entry *head;          /* lock */
    size_t count;               /* lock */
};

int srv_sweeps_create(srv_sweeps **out, srv_app *app)
{
    srv_sweeps *s = calloc(1, sizeof *s);
    *out = s;
    if (s == NULL)
        return -1;
    s->app = app;
    s->next_num = 1;
    pthread_mutex_init(&s->lock, NULL);
    return 0;
}

static void entry_free(sweep_entry *e)
{
    sl_sweep_destroy(e->sw);
    free(e);
}

void srv_sweeps_destroy(srv_sweeps *sweeps)
{
    if (sweeps == NULL)
        return;
    for (sweep_entry *e = sweeps->head, *next; e; e = next) {
        next = e->next;
        entry_free(e);
    }
    pthread_mutex_destroy(&sweeps->lock);
    free(sweeps);
}

/* Observer: each finished case goes into the run-duration histogram; the end is logged. */
static void sweep_observer(void *ctx, sl_sweep *sw, size_t k, int last)
{
    sweep_entry *e = ctx;
    if (!last) {
        sl_sweep_case c;
        if (sl_sweep_get_case(sw, k, &c, NULL, NULL) == 0)
            srv_metrics_run(e->owner->app->metrics, c.wall_s);
        return;
    }
    sl_sweep_progress p;
    sl_sweep_get_progress(sw, &p);
    srv_log(SRV_LOG_INFO, "sweep", "id=%s model=%s state=%s total=%zu done=%zu failed=%zu "
            "canceled=%zu elapsed_ms=%.3f", e->id, sl_sweep_spec_of(sw)->model->name,
            sl_sweep_state_name(p.state), p.total, p.done, p.failed, p.canceled,
            p.elapsed_s * 1e3);
}

static int ended(sl_sweep *sw)
{
    sl_sweep_progress p;
    sl_sweep_get_progress(sw, &p);
    return p.state == SL_SWEEP_DONE || p.state == SL_SWEEP_CANCELED;
}

int srv_sweeps_start(srv_sweeps *sweeps, const char *body, size_t len, char *id, size_t idlen,
                     sl_buf *doc, sl_error *err)
{
    const srv_config *c = sweeps->app->cfg;
    sl_sweep_spec *spec = NULL;
    sl_sweep *sw = NULL;
    int rc = sl_sweep_spec_parse(body, len, NULL, c->max_cases, &spec, err);
    if (rc != 0)
        return rc;
    sl_run_options *o = &spec->opt;
    if (o->max_steps > c->max_steps) {
        rc = sl_error_set(err, SL_ELIMIT, "max_steps", "output.max_steps = %ld is above the "
                          "server limit of %ld steps", o->max_steps, c->max_steps);
        goto err_spec;
    }
    if (o->max_wall_s > c->max_wall_s) {
        rc = sl_error_set(err, SL_ELIMIT, "max_wall_s", "output.max_wall_s = %g is above the "
                          "server limit of %g s", o->max_wall_s, c->max_wall_s);
        goto err_spec;
    }
    if (o->max_steps == 0)
        o->max_steps = c->max_steps;
    if (o->max_wall_s == 0)
        o->max_wall_s = c->max_wall_s;
    o->max_samples = c->max_samples;
    if ((rc = sl_run_options_check(spec->model, o, err)) != 0)
        goto err_spec;
    sweep_entry *e = calloc(1, sizeof *e);
    if (e == NULL) {
        rc = sl_error_set(err, SL_ENOMEM, "", "out of memory creating a sweep");
        goto err_spec;
    }
    if ((rc = sl_sweep_create(&sw, spec, NULL, err)) != 0) { /* takes spec */
        free(e);
        return rc;
    }
    e->sw = sw;
    e->owner = sweeps;
    e->refs = 1;
    e->t0 = srv_now();
    pthread_mutex_lock(&sweeps->lock);
    e->num = sweeps->next_num++;
    pthread_mutex_unlock(&sweeps->lock);
    snprintf(e->id, sizeof e->id, "s-%lu", e->num);
    sl_sweep_set_observer(sw, sweep_observer, e);
    if ((rc = sl_sweep_start(sw, sweeps->app->pool, 0, err)) != 0) {
        if (rc == SL_EBUSY)
            sl_error_set(err, SL_EBUSY, "", "the job queue is full; retry the sweep later");
        entry_free(e);
        return rc;
    }
    snprintf(id, idlen, "%s", e->id);
    size_t total = sl_sweep_case_count(sw);
    srv_log(SRV_LOG_INFO, "sweep", "id=%s model=%s state=running total=%zu", e->id,
            sl_sweep_spec_of(sw)->model->name, total);

    /* Register, then evict the oldest ended sweeps nobody is reading. */
    size_t keep = c->keep_jobs < KEEP_SWEEPS_MAX ? c->keep_jobs : KEEP_SWEEPS_MAX;
    sweep_entry *dead = NULL;
    pthread_mutex_lock(&sweeps->lock);
    e->next = sweeps->head;
    sweeps->head = e;
    sweeps->count++;
    size_t n = 0;
    for (sweep_entry **p = &sweeps->head; *p;) {
        sweep_entry *x = *p;
        if (++n > keep && x->refs == 1 && ended(x->sw)) {
            *p = x->next;
            sweeps->count--;
            x->next = dead;
            dead = x;
        } else {
            p = &x->next;
        }
    }
    pthread_mutex_unlock(&sweeps->lock);
    for (sweep_entry *x = dead, *next; x; x = next) {
        next = x->next;
        entry_free(x);
    }
    sl_buf_puts(doc, "{\"id\":");
    sl_buf_json_string(doc, id);
    sl_buf_printf(doc, ",\"state\":\"running\",\"total\":%zu}", total);
    return 0;
err_spec:
    sl_sweep_spec_free(spec);
    return rc;
}

static sweep_entry *find_entry(srv_sweeps *sweeps, const char *id)
{
    pthread_mutex_lock(&sweeps->lock);
    sweep_entry *e = sweeps->head;
    while (e && strcmp(e->id, id) != 0)
        e = e->next;
    if (e)
        e->refs++;
    pthread_mutex_unlock(&sweeps->lock);
    return e;
}

static void put_entry(srv_sweeps *sweeps, sweep_entry *e)
{
    pthread_mutex_lock(&sweeps->lock);
    int last = --e->refs == 0;
    pthread_mutex_unlock(&sweeps->lock);
    if (last)
        entry_free(e);
}

int srv_sweeps_show(srv_sweeps *sweeps, const char *id, int format, int cancel, sl_buf *b,
                    sl_error *err)
{
    sweep_entry *e = find_entry(sweeps, id);
    if (e == NULL)
        return sl_error_set(err, SL_ENOTFOUND, "id", "no sweep '%s' (finished sweeps are kept "
                            "until %d newer ones exist)", id, KEEP_SWEEPS_MAX);
    if (cancel)
        sl_sweep_cancel(e->sw);
    if (format == 1)
        sl_sweep_csv(b, e->sw);
    else if (format == 2)
        sl_sweep_analyses_csv(b, e->sw);
    else {
        /* {"id":…, <the sweep document's members>} */
        sl_buf d = {0};
        sl_sweep_json(&d, e->sw, SL_SWEEP_JSON_ALL);
        sl_buf_puts(b, "{\"id\":");
        sl_buf_json_string(b, e->id);
        if (d.data && d.len > 2) {
            sl_buf_puts(b, ",");
            sl_buf_append(b, d.data + 1, d.len - 1);
        } else {
            sl_buf_puts(b, "}");
        }
        sl_buf_free(&d);
    }
    put_entry(sweeps, e);
    return 0;
}

/* References to every registered sweep (at most KEEP_SWEEPS_MAX + the running ones). */
static size_t snapshot(srv_sweeps *sweeps, sweep_entry ***out)
{
    pthread_mutex_lock(&sweeps->lock);
    sweep_entry **v = calloc(sweeps->count + 1, sizeof *v);
    size_t n = 0;
    for (sweep_entry *e = sweeps->head; e && v; e = e->next) {
        e->refs++;
        v[n++] = e;
    }
    pthread_mutex_unlock(&sweeps->lock);
    *out = v;
    return n;
}

size_t srv_sweeps_running(srv_sweeps *sweeps)
{
    if (sweeps == NULL)
        return 0;
    sweep_entry **v;
    size_t n = snapshot(sweeps, &v), running = 0;
    for (size_t i = 0; i < n; i++) {
        running += !ended(v[i]->sw);
        put_entry(sweeps, v[i]);
    }
    free(v);
    return running;
}

int srv_sweeps_wait_idle(srv_sweeps *sweeps, double timeout_s)
{
    if (sweeps == NULL)
        return 0;
    sweep_entry **v;
    size_t n = snapshot(sweeps, &v);
    double until = srv_now() + timeout_s;
    int busy = 0;
    for (size_t i = 0; i < n; i++) {
        double left = until - srv_now();
        if (!sl_sweep_wait_for(v[i]->sw, left > 0 ? left : 0))
            busy = 1;
        put_entry(sweeps, v[i]);
    }
    free(v);
    return busy;
}

void srv_sweeps_cancel_all(srv_sweeps *sweeps)
{
    if (sweeps == NULL)
        return;
    sweep_entry **v;
    size_t n = snapshot(sweeps, &v);
    for (size_t i = 0; i < n; i++) {
        sl_sweep_cancel(v[i]->sw);
        put_entry(sweeps, v[i]);
    }
    free(v);
}

#else /* no sweep executor in lib yet: the routes answer 501 */

int srv_sweeps_create(srv_sweeps **out, srv_app *app)
{
    (void)app;
    *out = NULL;
    return 0;
}
void srv_sweeps_destroy(srv_sweeps *sweeps) { (void)sweeps; }
int srv_sweeps_start(srv_sweeps *sweeps, const char *body, size_t len, char *id, size_t idlen,
                     sl_buf *doc, sl_error *err)
{
    (void)sweeps, (void)body, (void)len, (void)id, (void)idlen, (void)doc;
    return sl_error_set(err, SL_ENOTFOUND, "", "sweeps are not built into this steerlabd");
}
int srv_sweeps_show(srv_sweeps *sweeps, const char *id, int format, int cancel, sl_buf *b,
                    sl_error *err)
{
    (void)sweeps, (void)format, (void)cancel, (void)b;
    return sl_error_set(err, SL_ENOTFOUND, "id", "no sweep '%s'", id);
}
size_t srv_sweeps_running(srv_sweeps *sweeps)
{
    (void)sweeps;
    return 0;
}
int srv_sweeps_wait_idle(srv_sweeps *sweeps, double timeout_s)
{
    (void)sweeps, (void)timeout_s;
    return 0;
}
void srv_sweeps_cancel_all(srv_sweeps *sweeps) { (void)sweeps; }

#endif
