/* dds.c — steerlabd on Cyclone DDS: the topics of idl/steerlab.idl, glue only.
 *
 * Requests arrive on listeners (Cyclone's receive thread). A listener only validates the
 * sample, hands the run to the job registry (srv_jobs_start_output: the same registry, limits
 * and worker pool as HTTP) or the sweep to lib's executor on the same pool, and writes a
 * RunStatus / SweepProgress sample; it never waits for anything but short mutexes, and every
 * writer it uses is keep-last (a keep-last writer never blocks in Cyclone).
 *
 * Frames are written on the worker, batched (RunRequest.batch_frames, default 256, and at
 * least every 100 ms), on a reliable keep-all writer with bounded history. A write that finds
 * the history full of batches not yet acknowledged blocks SL_DDS_FRAME_BLOCK (200 ms) and
 * returns a timeout; the worker retries until cfg->stream_stall_s (the same stall budget as
 * HTTP streams) has passed, then the run ends with io_error — so a reader that stops reading
 * holds a worker for at most the stall budget. Paced runs (RunRequest.pace > 0) wait for the
 * wall clock before each frame, publish at least every half deadline (empty batches while
 * waiting for the next frame), and go out on a second writer that offers the deadline
 * SL_DDS_PACED_DEADLINE, so a reader requesting it is told when the model falls behind.
 *
 * Per-client isolation: reliability is per writer–reader pair, so a reader that stops reading
 * holds back every run on the writer it is matched with. A RunRequest names the partition of
 * its client's frame reader (RunRequest.partition); the daemon keeps one publisher per
 * partition with its own free and paced frame writers (created by the first run's worker,
 * kept while idle, at most MAX_PARTS partitions, deleted after PART_IDLE_S without runs or
 * when a new partition needs the slot), so a stalled reader only holds back its own client's
 * runs. A new writer matches the client's reader through discovery: before a run's first
 * batch the worker waits (at most MATCH_WAIT_S) until its writer has a matched reader, as
 * volatile samples written before that would go to nobody. The empty partition is the
 * default one, served by the two shared writers (a client that does not say).
 *
 * Locks: srv_dds.lock guards the run and sweep tables and every field marked `lock`, and is
 * held around each RunStatus/SweepProgress write so a later state never gets overwritten by
 * an earlier one. Fields marked `worker` are touched only by the job's worker thread.
 * srv_dds.mk is held by workers only (never by listeners, and lock is never taken inside
 * it) while partition publishers and writers are created or deleted; fields marked `mk` are
 * guarded by it. */
#include "dds.h"

#include <stdio.h>
#include <string.h>

#include "jobs.h"

/* Without Cyclone DDS (SL_DDS=OFF), or while jobs.h lacks the job-output hook, steerlabd
 * runs without DDS and says so in its start-up line. */
#if !defined(SL_HAVE_DDS)

struct srv_dds {
    int unused;
};

int srv_dds_start(srv_app *app, srv_dds **out)
{
    (void)app;
    *out = NULL;
    return 0;
}

void srv_dds_stop(srv_dds *dds, double grace_s)
{
    (void)dds;
    (void)grace_s;
}

const char *srv_dds_describe(const srv_dds *dds, char *buf, size_t n)
{
    (void)dds;
#ifdef SL_HAVE_DDS
    snprintf(buf, n, "no_job_output_hook");
#else
    snprintf(buf, n, "not_built");
#endif
    return buf;
}

#else

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

#include <dds/dds.h>

#include "steerlab.h"
#include "steerlab_qos.h"
#include "steerlab/json.h"
#include "steerlab/request.h"
#include "steerlab/params.h"
#include "steerlab/registry.h"
#include "steerlab/run.h"
#include "steerlab/sweep.h"

#define MAX_ID 128            /* request and sweep ids longer than this are rejected */
#define DEFAULT_BATCH 256     /* frames per FrameBatch unless the request says */
#define MAX_BATCH 65536
#define FLUSH_S 0.1           /* a free-running run publishes at least this often */
#define STATUS_S 0.25         /* RunStatus progress samples at most this often */
#define MAX_PACE 1000.0
#define KEEP_SWEEPS 16        /* finished sweeps kept (their instances stay registered) */
#define PATH_LEN 1024
#define MAX_PART 128          /* partition names longer than this are rejected */
#define MAX_PARTS 64          /* client partitions with their own frame writers at most */
#define PART_IDLE_S 60.0      /* a partition's writers go after this long without runs */
#define MATCH_WAIT_S 2.0      /* longest a run waits for its new writer to match a reader */
/* Paced mode: wall-clock seconds of frames per batch, 0.7 of the offered deadline — a run
 * whose throughput drops below 0.7 of its pace (or that stalls) misses the deadline, and a
 * run on time has 30 ms of margin for scheduling jitter. */
#define PACED_SLOT (0.7 * (double)SL_DDS_PACED_DEADLINE * 1e-9)

typedef struct drun drun;
typedef struct dsweep dsweep;
typedef struct dpart dpart;

/* The frame writers of one client partition. */
struct dpart {
    char name[MAX_PART + 1];      /* constant */
    int refs;                     /* lock: runs holding it, from request to end() */
    double idle_since;            /* lock: srv_now() when refs dropped to 0 */
    dds_entity_t pub;             /* mk: the publisher in this partition, 0 until first use */
    dds_entity_t wr[2];           /* mk: free and paced FrameBatch writer, 0 until first use */
    dpart *next;                  /* lock */
};

/* One DDS run: the request's key, its job, its batching state. */
struct drun {
    srv_dds *dds;                 /* constant */
    char id[MAX_ID + 1];          /* constant: RunRequest.request_id */
    sl_request req;               /* constant after start (the job has its own copy) */
    double pace;                  /* constant: 0 free running, else real-time factor */
    size_t batch;                 /* constant: frames per batch at most */
    srv_job *job;                 /* lock: reference while the run is in the table */
    const atomic_int *cancel;     /* worker: the job's cancel flag (set by begin) */
    int state;                    /* lock: SL_DDS_… */
    int ended;                    /* lock: end() has run */
    long long frames, batches;    /* lock (written by the worker under lock) */
    double lag_s;                 /* lock */
    double t_start;               /* worker: srv_now() at begin */
    double last_flush, last_status; /* worker */
    size_t nch;                   /* worker */
    size_t fill;                  /* worker: frames in the buffer */
    long long first;              /* worker: index of the buffer's first frame */
    double *tbuf, *vbuf;          /* worker */
    dpart *part;                  /* constant: the client's partition, NULL: the default */
    dds_entity_t writer;          /* worker (set by begin for a partition): the free or the
                                     paced frame writer */
    drun *next;                   /* lock: active list or finished list */
};

struct dsweep {
    srv_dds *dds;                 /* constant */
    char id[MAX_ID + 1];          /* constant */
    sl_sweep *sw;                 /* constant */
    int ended;                    /* lock */
    double ended_at;              /* lock */
    dsweep *next;                 /* lock */
};

struct srv_dds {
    srv_app *app;                 /* constant */
    int domain_id;                /* constant */
    dds_entity_t domain;          /* constant: 0 when CYCLONEDDS_URI configures it */
    dds_entity_t participant;     /* constant */
    dds_entity_t rd_run, rd_sweep; /* constant */
    dds_entity_t wr_status, wr_frames, wr_paced, wr_result, wr_sprog, wr_scase; /* constant */
    dds_entity_t t_frames;        /* constant: the FrameBatch topic */
    pthread_mutex_t lock;
    pthread_mutex_t mk;           /* creating or deleting partition entities */
    dpart *parts;                 /* lock: partitions with their own writers, <= MAX_PARTS */
    size_t nparts;                /* lock */
    dpart *dead_parts;            /* lock: evicted partitions whose entities a worker deletes */
    pthread_cond_t cond;          /* signalled when a run ends */
    drun *active;                 /* lock: runs whose end() has not run */
    drun *finished, *finished_tail; /* lock: ended runs whose instances stay, oldest first */
    size_t nfinished;             /* lock */
    dsweep *sweeps;               /* lock: every kept sweep, newest first */
    atomic_int closing;           /* raised by srv_dds_stop: requests are refused */
    atomic_long deadline_missed;  /* offered-deadline misses of the paced writer */
};

/* ---- small helpers ---- */

static char *or_empty(const char *s) { return (char *)(s ? s : ""); }

static void sleep_s(double s)
{
    if (s <= 0)
        return;
    struct timespec ts = {.tv_sec = (time_t)s, .tv_nsec = (long)((s - (double)(time_t)s) * 1e9)};
    while (nanosleep(&ts, &ts) != 0 && errno == EINTR)
        ;
}

static drun *find_active_locked(srv_dds *d, const char *id)
{
    for (drun *r = d->active; r; r = r->next)
        if (strcmp(r->id, id) == 0)
            return r;
    return NULL;
}

static const char *state_word(int s)
{
    static const char *const w[] = {"queued", "running", "done", "failed", "canceled",
                                    "rejected"};
    return s >= 0 && s <= SL_DDS_REJECTED ? w[s] : "unknown";
}

/* Writes one RunStatus sample of r (lock held). err: the error of a failed, canceled or
 * rejected run, else NULL. */
static void write_status_locked(srv_dds *d, drun *r, const sl_error *err)
{
    const sl_model *m = r->req.model;
    steerlab_RunStatus s;
    memset(&s, 0, sizeof s);
    char *names[SL_MAX_CHANNELS], *units[SL_MAX_CHANNELS];
    size_t nch = 0;
    if (m) {
        nch = r->req.opt.nchannels ? r->req.opt.nchannels : m->nchannels;
        for (size_t j = 0; j < nch; j++) {
            size_t c = r->req.opt.nchannels ? r->req.channels[j] : j;
            names[j] = (char *)m->channels[c].name;
            units[j] = (char *)m->channels[c].unit;
        }
    }
    s.request_id = r->id;
    s.job_id = or_empty(r->job ? srv_job_id(r->job) : "");
    s.model = or_empty(m ? m->name : "");
    s.state = r->state;
    s.state_name = (char *)state_word(r->state);
    s.frames = r->frames;
    s.frames_total = m ? sl_frame_count(r->req.opt.duration_s, r->req.opt.sample_rate_hz) : 0;
    s.progress = s.frames_total > 0 ? (double)s.frames / (double)s.frames_total : 0;
    s.batches = r->batches;
    s.error_code = err ? err->code : 0;
    s.error_name = (char *)(err ? sl_strerror(err->code) : "");
    s.error_param = or_empty(err ? err->param : "");
    s.message = or_empty(err ? err->message : "");
    s.channels._length = s.channels._maximum = (uint32_t)nch;
    s.channels._buffer = names;
    s.units._length = s.units._maximum = (uint32_t)nch;
    s.units._buffer = units;
    s.pace = r->pace;
    s.lag_s = r->lag_s;
    s.wall_s = r->t_start > 0 ? srv_now() - r->t_start : 0;
    dds_return_t rc = dds_write(d->wr_status, &s);
    if (rc != DDS_RETCODE_OK)
        srv_log(SRV_LOG_WARN, "dds_write_failed", "topic=RunStatus request=%s rc=%d", r->id,
                (int)rc);
}

/* Unregisters the RunStatus/RunResult instances of the oldest finished runs beyond
 * keep_jobs, so transient-local history stays bounded (lock held). */
static void evict_locked(srv_dds *d)
{
    size_t keep = d->app->cfg->keep_jobs;
    while (d->nfinished > keep && d->finished) {
        drun *r = d->finished;
        d->finished = r->next;
        if (d->finished == NULL)
            d->finished_tail = NULL;
        d->nfinished--;
        steerlab_RunStatus ks = {.request_id = r->id};
        steerlab_RunResult kr = {.request_id = r->id};
        dds_unregister_instance(d->wr_status, &ks);
        if (r->state == SL_DDS_DONE)
            dds_unregister_instance(d->wr_result, &kr);
        free(r);
    }
}

/* ---- client partitions ---- */

/* The partition entry of name with one more reference (lock held), created when new. A
 * full table gives up its longest-idle entry (its entities are deleted later by a worker,
 * never here: listeners must not wait for a writer to linger). Returns NULL with err when
 * every partition has runs. */
static dpart *part_acquire_locked(srv_dds *d, const char *name, sl_error *err)
{
    for (dpart *p = d->parts; p; p = p->next)
        if (strcmp(p->name, name) == 0) {
            p->refs++;
            return p;
        }
    if (d->nparts >= MAX_PARTS) {
        dpart **oldp = NULL;
        for (dpart **pp = &d->parts; *pp; pp = &(*pp)->next)
            if ((*pp)->refs == 0 && (oldp == NULL || (*pp)->idle_since < (*oldp)->idle_since))
                oldp = pp;
        if (oldp == NULL) {
            sl_error_set(err, SL_EBUSY, "partition",
                         "%d client partitions have runs queued or running; no FrameBatch "
                         "writer for partition '%s'", MAX_PARTS, name);
            return NULL;
        }
        dpart *old = *oldp;
        *oldp = old->next;
        old->next = d->dead_parts;
        d->dead_parts = old;
        d->nparts--;
    }
    dpart *p = calloc(1, sizeof *p);
    if (p == NULL) {
        sl_error_set(err, SL_ENOMEM, "", "out of memory for partition '%s'", name);
        return NULL;
    }
    snprintf(p->name, sizeof p->name, "%s", name);
    p->refs = 1;
    p->next = d->parts;
    d->parts = p;
    d->nparts++;
    return p;
}

static void part_release_locked(dpart *p)
{
    if (p && --p->refs == 0)
        p->idle_since = srv_now();
}

/* Deletes the entities of evicted partitions and of those idle for PART_IDLE_S (worker
 * thread, lock not held). A writer with unacknowledged batches lingers in dds_delete (Cyclone:
 * at most its writer linger duration, 1 s by default). */
static void part_collect(srv_dds *d)
{
    double now = srv_now();
    pthread_mutex_lock(&d->lock);
    dpart *dead = d->dead_parts;
    d->dead_parts = NULL;
    for (dpart **pp = &d->parts; *pp;) {
        dpart *p = *pp;
        if (p->refs == 0 && now - p->idle_since > PART_IDLE_S) {
            *pp = p->next;
            d->nparts--;
            p->next = dead;
            dead = p;
            continue;
        }
        pp = &p->next;
    }
    pthread_mutex_unlock(&d->lock);
    for (dpart *p = dead, *next; p; p = next) {
        next = p->next;
        pthread_mutex_lock(&d->mk);
        if (p->pub > 0)
            dds_delete(p->pub); /* and its writers */
        pthread_mutex_unlock(&d->mk);
        srv_log(SRV_LOG_INFO, "dds_partition_closed", "partition=%s idle_s=%.1f", p->name,
                now - p->idle_since);
        free(p);
    }
}

static void paced_deadline_missed(dds_entity_t writer, const dds_offered_deadline_missed_status_t st,
                                  void *arg);

/* The free (paced = 0) or paced frame writer of partition p, created on first use. Returns
 * the writer or a negative DDS return code. */
static dds_entity_t part_writer(srv_dds *d, dpart *p, int paced)
{
    pthread_mutex_lock(&d->mk);
    dds_entity_t w = p->wr[paced];
    if (w <= 0 && p->pub <= 0) {
        dds_qos_t *q = dds_create_qos();
        dds_qset_partition1(q, p->name);
        p->pub = dds_create_publisher(d->participant, q, NULL);
        dds_delete_qos(q);
        if (p->pub < 0) {
            w = p->pub;
            p->pub = 0;
        }
    }
    if (w <= 0 && p->pub > 0) {
        dds_listener_t *l = NULL;
        if (paced) {
            l = dds_create_listener(d);
            dds_lset_offered_deadline_missed(l, paced_deadline_missed);
        }
        dds_qos_t *q = sl_dds_qos_frames(1, paced);
        w = dds_create_writer(p->pub, d->t_frames, q, l);
        dds_delete_qos(q);
        if (l)
            dds_delete_listener(l);
        if (w > 0) {
            p->wr[paced] = w;
            srv_log(SRV_LOG_INFO, "dds_partition_writer", "partition=%s paced=%d", p->name,
                    paced);
        }
    }
    pthread_mutex_unlock(&d->mk);
    return w;
}

/* Waits until r's frame writer has a matched reader, at most MATCH_WAIT_S (or until the run
 * is canceled): a volatile sample written before the match reaches no one. */
static void wait_matched(drun *r)
{
    double t0 = srv_now();
    for (;;) {
        dds_publication_matched_status_t st;
        if (dds_get_publication_matched_status(r->writer, &st) != DDS_RETCODE_OK ||
            st.current_count > 0)
            return;
        if (r->cancel && atomic_load(r->cancel))
            return;
        if (srv_now() - t0 >= MATCH_WAIT_S) {
            srv_log(SRV_LOG_WARN, "dds_frames_unmatched",
                    "request=%s partition=%s waited_s=%g", r->id, r->part->name,
                    MATCH_WAIT_S);
            return;
        }
        sleep_s(0.002);
    }
}

/* ---- the job's output (worker thread) ---- */

/* Publishes the buffered frames as one FrameBatch (possibly empty: a paced heartbeat or the
 * final batch). Retries a write that timed out until the stall budget is spent. Returns 0,
 * SL_ECANCELED (the run's cancel flag rose meanwhile) or SL_EIO (stalled). */
static int flush_batch(drun *r, int last)
{
    srv_dds *d = r->dds;
    steerlab_FrameBatch b;
    memset(&b, 0, sizeof b);
    b.request_id = r->id;
    pthread_mutex_lock(&d->lock);
    b.seq = r->batches;
    pthread_mutex_unlock(&d->lock);
    b.first_frame = r->first;
    b.nchannels = (uint32_t)r->nch;
    b.last = last;
    b.t._length = b.t._maximum = (uint32_t)r->fill;
    b.t._buffer = r->tbuf;
    b.values._length = b.values._maximum = (uint32_t)(r->fill * r->nch);
    b.values._buffer = r->vbuf;
    double t0 = srv_now();
    dds_return_t rc;
    while ((rc = dds_write(r->writer, &b)) == DDS_RETCODE_TIMEOUT) {
        if (r->cancel && atomic_load(r->cancel) && !last)
            return SL_ECANCELED;
        if (srv_now() - t0 > d->app->cfg->stream_stall_s)
            return SL_EIO;
    }
    if (rc != DDS_RETCODE_OK) {
        srv_log(SRV_LOG_WARN, "dds_write_failed", "topic=FrameBatch request=%s rc=%d", r->id,
                (int)rc);
        return SL_EIO;
    }
    double now = srv_now();
    pthread_mutex_lock(&d->lock);
    r->frames += (long long)r->fill;
    r->batches++;
    if (now - r->last_status >= STATUS_S && !last) {
        r->last_status = now;
        write_status_locked(d, r, NULL);
    }
    pthread_mutex_unlock(&d->lock);
    r->first += (long long)r->fill;
    r->fill = 0;
    r->last_flush = now;
    return 0;
}

static int out_begin(void *ctx, srv_job *job, const sl_run_options *opt, sl_error *err)
{
    (void)job;
    drun *r = ctx;
    r->cancel = opt->cancel;
    if (r->part) {
        r->writer = part_writer(r->dds, r->part, r->pace > 0);
        if (r->writer < 0) {
            int rc = (int)r->writer;
            r->writer = 0;
            return sl_error_set(err, SL_EIO, "partition",
                                "cannot create the FrameBatch writer of partition '%s' (%d)",
                                r->part->name, rc);
        }
        wait_matched(r);
    }
    const sl_model *m = r->req.model;
    r->nch = r->req.opt.nchannels ? r->req.opt.nchannels : m->nchannels;
    r->tbuf = malloc(r->batch * sizeof *r->tbuf);
    r->vbuf = malloc(r->batch * (r->nch ? r->nch : 1) * sizeof *r->vbuf);
    if (r->tbuf == NULL || r->vbuf == NULL)
        return sl_error_set(err, SL_ENOMEM, "batch_frames",
                            "out of memory for a FrameBatch of %zu frames", r->batch);
    r->t_start = r->last_flush = srv_now();
    pthread_mutex_lock(&r->dds->lock);
    r->state = SL_DDS_RUNNING;
    r->last_status = r->t_start;
    write_status_locked(r->dds, r, NULL);
    pthread_mutex_unlock(&r->dds->lock);
    return 0;
}

/* Paced mode: waits until frame time t is due on the wall clock, publishing an (empty)
 * batch every PACED_SLOT meanwhile so a reader's deadline only lapses when the daemon
 * really falls behind. Returns like flush_batch. */
static int pace_wait(drun *r, double t)
{
    double due = r->t_start + t / r->pace;
    double half = PACED_SLOT;
    for (;;) {
        double now = srv_now();
        if (now >= due) {
            double lag = now - due;
            pthread_mutex_lock(&r->dds->lock);
            r->lag_s = lag;
            pthread_mutex_unlock(&r->dds->lock);
            return 0;
        }
        if (r->cancel && atomic_load(r->cancel))
            return SL_ECANCELED;
        double next_flush = r->last_flush + half;
        if (now >= next_flush) {
            int rc = flush_batch(r, 0);
            if (rc)
                return rc;
            continue;
        }
        double until = due < next_flush ? due : next_flush;
        sleep_s(until - now < 0.05 ? until - now : 0.05);
    }
}

/* Frames to the buffer; a batch goes out when full, and besides: free running, at least
 * every FLUSH_S of wall time; paced, at the end of each slot of PACED_SLOT × pace of frame
 * time, i.e. when the slot's last frame is due on the wall clock. A paced model that computes
 * at less than 0.7 of the pace completes its slots late, so its batches are more than a
 * deadline apart and the reader's requested deadline lapses: that is how a bench sees it fall
 * behind (RunStatus.lag_s says by how much, also for smaller lags). */
static int out_frame(void *ctx, double t, const double *values, size_t n)
{
    drun *r = ctx;
    int rc;
    if (r->pace > 0 && (rc = pace_wait(r, t)) != 0)
        return rc;
    r->tbuf[r->fill] = t;
    memcpy(r->vbuf + r->fill * r->nch, values, n * sizeof *values);
    r->fill++;
    if (r->fill == r->batch)
        return flush_batch(r, 0);
    if (r->pace > 0) {
        double slot = PACED_SLOT * r->pace; /* frame time */
        long long next = r->first + (long long)r->fill;                    /* next frame */
        double t_next = (double)next / r->req.opt.sample_rate_hz;
        if (floor(t_next / slot) > floor(t / slot))
            return flush_batch(r, 0);
        return 0;
    }
    if (srv_now() - r->last_flush >= FLUSH_S)
        return flush_batch(r, 0);
    return 0;
}

/* Fills the Metric sequence of a result (names and units point into the model's table). */
static void fill_metrics(dds_sequence_steerlab_Metric *seq, steerlab_Metric *buf,
                         const sl_model *m, const double *metrics)
{
    for (size_t i = 0; i < m->nmetrics; i++) {
        buf[i].name = (char *)m->metrics[i].name;
        buf[i].unit = (char *)m->metrics[i].unit;
        buf[i].value = metrics[i];
    }
    seq->_length = seq->_maximum = (uint32_t)m->nmetrics;
    seq->_buffer = buf;
}

static void out_end(void *ctx, srv_job *job, srv_job_state state, const double *metrics,
                    const sl_error *err_in)
{
    drun *r = ctx;
    srv_dds *d = r->dds;
    const sl_model *m = r->req.model;
    sl_error err;
    if (err_in)
        err = *err_in;
    else
        sl_error_clear(&err);
    int rc = 0;
    if (r->tbuf && r->writer > 0) { /* begin ran: close the frame stream with a last batch */
        rc = flush_batch(r, 1);
        /* The writer forgets the instance (its samples still go out): no deadline is
         * watched for a finished run, and the daemon holds no state per past run. */
        steerlab_FrameBatch key = {.request_id = r->id};
        dds_unregister_instance(r->writer, &key);
        if (rc == SL_EIO && state == SRV_JOB_DONE) {
            state = SRV_JOB_FAILED;
            sl_error_set(&err, SL_EIO, "", "the final FrameBatch of %s could not be written",
                         r->id);
        }
    }
    if (state != SRV_JOB_DONE && err.code == SL_EIO)
        sl_error_set(&err, SL_EIO, "", "FrameBatch writes of %s were blocked for %g s (a "
                     "reliable reader stopped reading); run stopped", r->id,
                     d->app->cfg->stream_stall_s);
    if (state == SRV_JOB_DONE) {
        steerlab_RunResult res;
        memset(&res, 0, sizeof res);
        steerlab_Metric mb[SL_MAX_METRICS];
        sl_buf doc = {0};
        sl_json_result(&doc, m, r->req.params, metrics, &r->req.opt, NULL);
        res.request_id = r->id;
        res.job_id = (char *)srv_job_id(job);
        res.model = (char *)m->name;
        pthread_mutex_lock(&d->lock);
        res.frames = r->frames;
        res.batches = r->batches;
        pthread_mutex_unlock(&d->lock);
        fill_metrics(&res.metrics, mb, m, metrics);
        res.document = doc.data ? doc.data : "";
        dds_return_t wrc = dds_write(d->wr_result, &res);
        if (wrc != DDS_RETCODE_OK)
            srv_log(SRV_LOG_WARN, "dds_write_failed", "topic=RunResult request=%s rc=%d",
                    r->id, (int)wrc);
        sl_buf_free(&doc);
    }
    free(r->tbuf);
    free(r->vbuf);
    r->tbuf = r->vbuf = NULL;
    /* Before the run leaves the active list: srv_dds_stop frees the partitions once it is
     * empty. */
    part_collect(d);

    pthread_mutex_lock(&d->lock);
    r->state = state == SRV_JOB_DONE     ? SL_DDS_DONE
               : state == SRV_JOB_CANCELED ? SL_DDS_CANCELED
                                           : SL_DDS_FAILED;
    write_status_locked(d, r, state == SRV_JOB_DONE ? NULL : &err);
    /* Move from the active list to the finished list; the job reference goes. */
    for (drun **p = &d->active; *p; p = &(*p)->next)
        if (*p == r) {
            *p = r->next;
            break;
        }
    r->next = NULL;
    srv_job *ref = r->job;
    r->job = NULL;
    r->ended = 1;
    if (d->finished_tail)
        d->finished_tail->next = r;
    else
        d->finished = r;
    d->finished_tail = r;
    d->nfinished++;
    evict_locked(d);
    part_release_locked(r->part);
    r->part = NULL; /* the entry may go once idle; the finished record keeps no pointer */
    pthread_cond_broadcast(&d->cond);
    pthread_mutex_unlock(&d->lock);
    srv_job_unref(ref);
}

/* ---- requests (listener thread) ---- */

/* Builds the sl_request of a RunRequest sample with the lib's validation: the same calls,
 * and so the same messages, as the HTTP request parser. Returns 0 or SL_E… with err. */
static int build_request(srv_dds *d, const steerlab_RunRequest *s, sl_request *req,
                         double *pace, size_t *batch, sl_error *err)
{
    memset(req, 0, sizeof *req);
    if (s->model == NULL || s->model[0] == '\0')
        return sl_error_set(err, SL_EPARSE, "model", "missing \"model\"");
    const sl_model *m = sl_model_find(s->model);
    if (m == NULL)
        return sl_error_set(err, SL_ENOTFOUND, "model", "unknown model '%s'", s->model);
    req->model = m;
    sl_params_defaults(m, req->params);
    sl_run_options_init(&req->opt, m);
    for (uint32_t i = 0; i < s->params._length; i++) {
        const steerlab_Param *p = &s->params._buffer[i];
        const char *name = p->name ? p->name : "";
        for (uint32_t k = 0; k < i; k++)
            if (s->params._buffer[k].name && strcmp(s->params._buffer[k].name, name) == 0)
                return sl_error_set(err, SL_EPARSE, name, "duplicate key '%s'", name);
        int rc = p->text && p->text[0]
                     ? sl_params_set_text(m, req->params, name, p->text, err)
                     : sl_params_set_value(m, req->params, name, p->value, err);
        if (rc != 0)
            return rc;
    }
    const struct { const char *name; double v; double *dst; } reals[] = {
        {"duration_s", s->duration_s, &req->opt.duration_s},
        {"sample_rate_hz", s->sample_rate_hz, &req->opt.sample_rate_hz},
        {"rtol", s->rtol, &req->opt.rtol},
        {"atol", s->atol, &req->opt.atol},
        {"max_wall_s", s->max_wall_s, &req->opt.max_wall_s},
    };
    for (size_t i = 0; i < SL_COUNT(reals); i++) {
        if (!isfinite(reals[i].v))
            return sl_error_set(err, SL_EPARAM, reals[i].name, "%s is not a finite number",
                                reals[i].name);
        if (reals[i].v != 0) /* 0: the default stays */
            *reals[i].dst = reals[i].v;
    }
    if (s->max_steps < 0)
        return sl_error_set(err, SL_EPARAM, "max_steps",
                            "max_steps = %lld must be a whole number >= 0",
                            (long long)s->max_steps);
    req->opt.max_steps = (long)s->max_steps;
    size_t n = 0;
    for (uint32_t i = 0; i < s->channels._length; i++) {
        const char *c = s->channels._buffer[i] ? s->channels._buffer[i] : "";
        int ci = sl_channel_index(m, c);
        if (ci < 0)
            return sl_error_set(err, SL_ENOTFOUND, c, "unknown channel '%s' for model %s", c,
                                m->name);
        if (n >= SL_MAX_CHANNELS)
            return sl_error_set(err, SL_EPARAM, "channels", "too many channels");
        req->channels[n++] = (size_t)ci;
    }
    req->opt.channels = n ? req->channels : NULL;
    req->opt.nchannels = n;
    if (!isfinite(s->pace) || s->pace < 0 || s->pace > MAX_PACE)
        return sl_error_set(err, SL_EPARAM, "pace",
                            "pace = %g must be 0 (free running) or a real-time factor in "
                            "(0, %g]", s->pace, MAX_PACE);
    *pace = s->pace;
    if (s->batch_frames > MAX_BATCH)
        return sl_error_set(err, SL_EPARAM, "batch_frames",
                            "batch_frames = %u is above %d", (unsigned)s->batch_frames,
                            MAX_BATCH);
    *batch = s->batch_frames ? s->batch_frames : DEFAULT_BATCH;
    /* In the order of the HTTP route: the request (sl_json_parse_request ends with these
     * two), then the server's limits. */
    int rc = sl_params_validate(m, req->params, err);
    if (rc == 0)
        rc = sl_run_options_check(m, &req->opt, err);
    if (rc == 0)
        rc = sl_request_apply_limits(m, &req->opt, 0, srv_jobs_limits(d->app->jobs), err);
    return rc;
}

/* A rejected request: a RunStatus "rejected" with the message (lock held). The record is
 * kept like a finished run so the instance is unregistered in turn. */
static void reject_locked(srv_dds *d, const char *id, const sl_request *req,
                          const sl_error *err)
{
    drun *r = calloc(1, sizeof *r);
    if (r == NULL)
        return;
    r->dds = d;
    snprintf(r->id, sizeof r->id, "%s", id);
    if (req)
        r->req = *req;
    if (r->req.opt.nchannels)
        r->req.opt.channels = r->req.channels;
    r->state = SL_DDS_REJECTED;
    r->ended = 1;
    write_status_locked(d, r, err);
    if (d->finished_tail)
        d->finished_tail->next = r;
    else
        d->finished = r;
    d->finished_tail = r;
    d->nfinished++;
    evict_locked(d);
    char q[512];
    srv_log(SRV_LOG_INFO, "dds_rejected", "request=%s code=%s error=%s", id,
            sl_strerror(err->code), srv_log_quote(q, sizeof q, err->message));
}

static void on_run_request(srv_dds *d, const steerlab_RunRequest *s)
{
    sl_error err;
    sl_error_clear(&err);
    const char *id = s->request_id ? s->request_id : "";
    char idbuf[MAX_ID + 1];
    snprintf(idbuf, sizeof idbuf, "%s", id);
    sl_request req;
    memset(&req, 0, sizeof req);
    double pace = 0;
    size_t batch = DEFAULT_BATCH;
    int rc;
    if (id[0] == '\0' || strlen(id) > MAX_ID)
        rc = sl_error_set(&err, SL_EPARSE, "request_id",
                          "request_id must be 1 to %d characters (got %zu)", MAX_ID, strlen(id));
    else if (atomic_load(&d->app->stopping) || atomic_load(&d->closing))
        rc = sl_error_set(&err, SL_ENOMEM, "", "steerlabd is stopping; no new runs");
    else
        rc = build_request(d, s, &req, &pace, &batch, &err);
    const char *part = s->partition ? s->partition : "";
    if (rc == 0 && (strlen(part) > MAX_PART || strpbrk(part, "*?")))
        rc = sl_error_set(&err, SL_EPARAM, "partition",
                          "partition must be at most %d characters without '*' or '?' (got "
                          "%zu characters)", MAX_PART, strlen(part));
    pthread_mutex_lock(&d->lock);
    if (rc == 0 && find_active_locked(d, idbuf))
        rc = sl_error_set(&err, SL_EPARAM, "request_id",
                          "request_id '%s' is already queued or running", idbuf);
    if (rc != 0) {
        reject_locked(d, idbuf, req.model ? &req : NULL, &err);
        pthread_mutex_unlock(&d->lock);
        return;
    }
    drun *r = calloc(1, sizeof *r);
    if (r == NULL) {
        sl_error_set(&err, SL_ENOMEM, "", "out of memory queueing a run");
        reject_locked(d, idbuf, &req, &err);
        pthread_mutex_unlock(&d->lock);
        return;
    }
    r->dds = d;
    snprintf(r->id, sizeof r->id, "%s", idbuf);
    r->req = req;
    if (r->req.opt.nchannels)
        r->req.opt.channels = r->req.channels;
    r->pace = pace;
    r->batch = batch;
    if (pace > 0) { /* a paced slot is one batch, so a late slot is a late sample */
        double per_slot = ceil(req.opt.sample_rate_hz * PACED_SLOT * pace) + 1;
        if (per_slot > (double)r->batch)
            r->batch = per_slot < MAX_BATCH ? (size_t)per_slot : MAX_BATCH;
    }
    if (part[0] && (r->part = part_acquire_locked(d, part, &err)) == NULL) {
        free(r);
        reject_locked(d, idbuf, &req, &err);
        pthread_mutex_unlock(&d->lock);
        return;
    }
    r->writer = r->part ? 0 : pace > 0 ? d->wr_paced : d->wr_frames;
    r->state = SL_DDS_QUEUED;
    srv_job_output o = {.begin = out_begin,
                        .sink = {.frame = out_frame, .ctx = r},
                        .end = out_end,
                        .ctx = r};
    /* Listed before the job starts: its worker may end it before we get here again. */
    r->next = d->active;
    d->active = r;
    rc = srv_jobs_start(d->app->jobs, &req, &o, &r->job, &err);
    if (rc != 0) {
        d->active = r->next;
        part_release_locked(r->part);
        free(r);
        reject_locked(d, idbuf, &req, &err);
        pthread_mutex_unlock(&d->lock);
        return;
    }
    if (r->state == SL_DDS_QUEUED) /* the worker has not written "running" yet */
        write_status_locked(d, r, NULL);
    srv_log(SRV_LOG_INFO, "dds_run", "request=%s job=%s model=%s client=%s partition=%s pace=%g",
            r->id, srv_job_id(r->job), req.model->name,
            s->client && s->client[0] ? s->client : "-", part[0] ? part : "-", pace);
    pthread_mutex_unlock(&d->lock);
}

/* A disposed request, or one whose writers are all gone: cancel its run. */
static void on_run_gone(srv_dds *d, const steerlab_RunRequest *key, int disposed)
{
    if (key->request_id == NULL)
        return;
    pthread_mutex_lock(&d->lock);
    drun *r = find_active_locked(d, key->request_id);
    if (r && r->job) {
        srv_job_cancel(r->job);
        srv_log(SRV_LOG_INFO, "dds_cancel", "request=%s job=%s why=%s", r->id,
                srv_job_id(r->job), disposed ? "disposed" : "no_writers");
    }
    pthread_mutex_unlock(&d->lock);
}

static void run_request_listener(dds_entity_t reader, void *arg)
{
    srv_dds *d = arg;
    void *samples[16] = {NULL};
    dds_sample_info_t infos[16];
    int n;
    while ((n = dds_take(reader, samples, infos, 16, 16)) > 0) {
        for (int i = 0; i < n; i++) {
            const steerlab_RunRequest *s = samples[i];
            if (infos[i].valid_data)
                on_run_request(d, s);
            else if (infos[i].instance_state != DDS_IST_ALIVE)
                on_run_gone(d, s, infos[i].instance_state == DDS_IST_NOT_ALIVE_DISPOSED);
        }
        dds_return_loan(reader, samples, n);
    }
}

/* ---- sweeps ---- */

static void write_progress_locked(srv_dds *d, const char *id, sl_sweep *sw,
                                  const sl_error *err)
{
    steerlab_SweepProgress p;
    memset(&p, 0, sizeof p);
    p.sweep_id = (char *)id;
    if (sw) {
        sl_sweep_progress g;
        sl_sweep_get_progress(sw, &g);
        p.state = g.state == SL_SWEEP_DONE ? SL_DDS_DONE
                  : g.state == SL_SWEEP_CANCELED ? SL_DDS_CANCELED : SL_DDS_RUNNING;
        p.state_name = (char *)state_word(p.state); /* "created" is announced as running */
        p.total = (uint32_t)g.total;
        p.done = (uint32_t)g.done;
        p.failed = (uint32_t)g.failed;
        p.canceled = (uint32_t)g.canceled;
        p.running = (uint32_t)g.running;
        p.pending = (uint32_t)g.pending;
        p.elapsed_s = g.elapsed_s;
        p.eta_s = g.eta_s;
    } else {
        p.state = SL_DDS_REJECTED;
        p.state_name = "rejected";
        p.eta_s = NAN;
    }
    p.error_code = err ? err->code : 0;
    p.error_name = (char *)(err ? sl_strerror(err->code) : "");
    p.error_param = or_empty(err ? err->param : "");
    p.message = or_empty(err ? err->message : "");
    dds_write(d->wr_sprog, &p);
}

/* Observer of a DDS sweep (pool thread): one SweepCaseResult per finished case and a
 * SweepProgress sample; both writers are keep-last, so this never blocks. */
static void sweep_observer(void *ctx, sl_sweep *sw, size_t k, int last)
{
    dsweep *x = ctx;
    srv_dds *d = x->dds;
    if (!last) {
        sl_sweep_case c;
        double params[SL_MAX_PARAMS];
        sl_error e;
        if (sl_sweep_get_case(sw, k, &c, params, &e) == 0) {
            const sl_sweep_spec *spec = sl_sweep_spec_of(sw);
            const sl_model *m = spec->model;
            steerlab_Param pb[SL_MAX_PARAMS];
            steerlab_Metric mb[SL_MAX_METRICS];
            for (size_t i = 0; i < m->nparams; i++) {
                pb[i].name = (char *)m->params[i].name;
                pb[i].value = params[i];
                pb[i].text = (char *)(m->params[i].kind == SL_CHOICE
                                          ? sl_param_choice_name(&m->params[i], params[i])
                                          : "");
            }
            for (size_t i = 0; i < spec->nmetrics; i++) {
                mb[i].name = (char *)m->metrics[spec->metrics[i]].name;
                mb[i].unit = (char *)m->metrics[spec->metrics[i]].unit;
                mb[i].value = c.metrics[i];
            }
            steerlab_SweepCaseResult r;
            memset(&r, 0, sizeof r);
            r.sweep_id = x->id;
            r.case_index = (uint32_t)c.index;
            r.status = (int32_t)c.status;
            r.status_name = (char *)sl_case_status_name(c.status);
            r.params._length = r.params._maximum = (uint32_t)m->nparams;
            r.params._buffer = pb;
            r.metrics._length = r.metrics._maximum = (uint32_t)spec->nmetrics;
            r.metrics._buffer = mb;
            r.wall_s = c.wall_s;
            r.error_code = c.status == SL_CASE_OK ? 0 : c.error.code;
            r.message = c.error.message;
            dds_write(d->wr_scase, &r);
        }
    }
    pthread_mutex_lock(&d->lock);
    write_progress_locked(d, x->id, sw, NULL);
    if (last) {
        x->ended = 1;
        x->ended_at = srv_now();
        pthread_cond_broadcast(&d->cond);
    }
    pthread_mutex_unlock(&d->lock);
}

/* Frees the oldest finished sweeps beyond KEEP_SWEEPS (lock held; their last observer call
 * returned more than a second ago, so sl_sweep_destroy does not wait). Returns a chain to
 * destroy outside the lock. */
static dsweep *evict_sweeps_locked(srv_dds *d)
{
    size_t kept = 0;
    dsweep *dead = NULL;
    double now = srv_now();
    for (dsweep **p = &d->sweeps; *p;) {
        dsweep *x = *p;
        if (x->ended && ++kept > KEEP_SWEEPS && now - x->ended_at > 1.0) {
            *p = x->next;
            x->next = dead;
            dead = x;
            continue;
        }
        p = &x->next;
    }
    return dead;
}

static void destroy_sweeps(srv_dds *d, dsweep *dead)
{
    for (dsweep *x = dead, *next; x; x = next) {
        next = x->next;
        size_t n = sl_sweep_case_count(x->sw);
        steerlab_SweepProgress kp = {.sweep_id = x->id};
        dds_unregister_instance(d->wr_sprog, &kp);
        for (size_t k = 0; k < n; k++) {
            sl_sweep_case c;
            sl_error e;
            if (sl_sweep_get_case(x->sw, k, &c, NULL, &e) == 0) {
                steerlab_SweepCaseResult kc = {.sweep_id = x->id, .case_index = (uint32_t)c.index};
                dds_unregister_instance(d->wr_scase, &kc);
            }
        }
        sl_sweep_destroy(x->sw);
        free(x);
    }
}

static void on_sweep_request(srv_dds *d, const steerlab_SweepRequest *s)
{
    sl_error err;
    sl_error_clear(&err);
    const char *id = s->sweep_id ? s->sweep_id : "";
    char idbuf[MAX_ID + 1];
    snprintf(idbuf, sizeof idbuf, "%s", id);
    const char *text = s->spec_json ? s->spec_json : "";
    sl_sweep_spec *spec = NULL;
    sl_sweep *sw = NULL;
    dsweep *x = NULL;
    int rc;
    if (id[0] == '\0' || strlen(id) > MAX_ID) {
        rc = sl_error_set(&err, SL_EPARSE, "sweep_id",
                          "sweep_id must be 1 to %d characters (got %zu)", MAX_ID, strlen(id));
        goto err_reject;
    }
    if (atomic_load(&d->app->stopping) || atomic_load(&d->closing)) {
        rc = sl_error_set(&err, SL_ENOMEM, "", "steerlabd is stopping; no new sweeps");
        goto err_reject;
    }
    rc = sl_sweep_spec_parse(text, strlen(text), NULL, d->app->cfg->max_cases, &spec, &err);
    if (rc != 0)
        goto err_reject;
    /* The server's per-run limits, applied by the same function as for runs. */
    if ((rc = sl_request_apply_limits(spec->model, &spec->opt, 0,
                                      srv_jobs_limits(d->app->jobs), &err)) != 0)
        goto err_spec;
    pthread_mutex_lock(&d->lock);
    for (dsweep *y = d->sweeps; y; y = y->next)
        if (strcmp(y->id, idbuf) == 0 && !y->ended)
            rc = sl_error_set(&err, SL_EPARAM, "sweep_id", "sweep_id '%s' is already running",
                              idbuf);
    pthread_mutex_unlock(&d->lock);
    if (rc != 0)
        goto err_spec;
    x = calloc(1, sizeof *x);
    if (x == NULL) {
        rc = sl_error_set(&err, SL_ENOMEM, "", "out of memory starting a sweep");
        goto err_spec;
    }
    x->dds = d;
    snprintf(x->id, sizeof x->id, "%s", idbuf);
    rc = sl_sweep_create(&sw, spec, NULL, &err);
    spec = NULL; /* taken, also on failure */
    if (rc != 0)
        goto err_alloc;
    x->sw = sw;
    sl_sweep_set_observer(sw, sweep_observer, x);
    /* Listed and announced before it starts (the observer may report its end before
     * sl_sweep_start returns); started without our lock, which the observer takes. */
    pthread_mutex_lock(&d->lock);
    x->next = d->sweeps;
    d->sweeps = x;
    write_progress_locked(d, x->id, sw, NULL);
    pthread_mutex_unlock(&d->lock);
    rc = sl_sweep_start(sw, d->app->pool, s->concurrency, &err);
    if (rc != 0) {
        pthread_mutex_lock(&d->lock);
        for (dsweep **p = &d->sweeps; *p; p = &(*p)->next)
            if (*p == x) {
                *p = x->next;
                break;
            }
        pthread_mutex_unlock(&d->lock);
        goto err_sweep;
    }
    pthread_mutex_lock(&d->lock);
    dsweep *dead = evict_sweeps_locked(d);
    pthread_mutex_unlock(&d->lock);
    destroy_sweeps(d, dead);
    srv_log(SRV_LOG_INFO, "dds_sweep", "sweep=%s cases=%zu client=%s", idbuf,
            sl_sweep_case_count(sw), s->client && s->client[0] ? s->client : "-");
    return;

err_sweep:
    sl_sweep_destroy(sw);
err_alloc:
    free(x);
err_spec:
    sl_sweep_spec_free(spec);
err_reject:
    pthread_mutex_lock(&d->lock);
    write_progress_locked(d, idbuf, NULL, &err);
    pthread_mutex_unlock(&d->lock);
    char q[512];
    srv_log(SRV_LOG_INFO, "dds_rejected", "sweep=%s code=%s error=%s", idbuf,
            sl_strerror(rc), srv_log_quote(q, sizeof q, err.message));
}

static void sweep_request_listener(dds_entity_t reader, void *arg)
{
    srv_dds *d = arg;
    void *samples[8] = {NULL};
    dds_sample_info_t infos[8];
    int n;
    while ((n = dds_take(reader, samples, infos, 8, 8)) > 0) {
        for (int i = 0; i < n; i++) {
            const steerlab_SweepRequest *s = samples[i];
            if (infos[i].valid_data) {
                on_sweep_request(d, s);
            } else if (infos[i].instance_state != DDS_IST_ALIVE && s->sweep_id) {
                pthread_mutex_lock(&d->lock);
                for (dsweep *x = d->sweeps; x; x = x->next)
                    if (strcmp(x->id, s->sweep_id) == 0 && !x->ended)
                        sl_sweep_cancel(x->sw);
                pthread_mutex_unlock(&d->lock);
            }
        }
        dds_return_loan(reader, samples, n);
    }
}

static void paced_deadline_missed(dds_entity_t writer, const dds_offered_deadline_missed_status_t st,
                                  void *arg)
{
    (void)writer;
    srv_dds *d = arg;
    long n = atomic_fetch_add(&d->deadline_missed, 1) + 1;
    if ((n & (n - 1)) == 0) /* 1, 2, 4, 8, …: a log line that cannot flood */
        srv_log(SRV_LOG_WARN, "dds_paced_deadline_missed", "total=%ld instance_total=%u", n,
                (unsigned)st.total_count);
}

/* ---- start and stop ---- */

/* The configuration Cyclone gets: CYCLONEDDS_URI when set (NULL here: Cyclone reads it),
 * else the file cfg->dds_config, as given or relative to the source tree. */
static int config_uri(const srv_config *c, char *uri, size_t n)
{
    const char *env = getenv("CYCLONEDDS_URI");
    if (env && env[0]) {
        uri[0] = '\0';
        return 0;
    }
    char *abs = realpath(c->dds_config, NULL); /* as given (absolute, or from the cwd) */
#ifdef SL_SOURCE_DIR
    if (abs == NULL && c->dds_config[0] != '/') {
        char path[PATH_LEN];
        int k = snprintf(path, sizeof path, "%s/%s", SL_SOURCE_DIR, c->dds_config);
        if (k > 0 && (size_t)k < sizeof path)
            abs = realpath(path, NULL);
    }
#endif
    int k = abs && access(abs, R_OK) == 0 ? snprintf(uri, n, "file://%s", abs) : -1;
    free(abs);
    if (k < 0 || (size_t)k >= n) {
        srv_log(SRV_LOG_ERROR, "startup_failed", "what=dds config=%s error=\"cannot read the "
                "Cyclone DDS configuration (set --dds-config or CYCLONEDDS_URI, or --no-dds)\"",
                c->dds_config);
        return -1;
    }
    return 0;
}

static dds_entity_t make_topic(srv_dds *d, const dds_topic_descriptor_t *desc, const char *name)
{
    return dds_create_topic(d->participant, desc, name, NULL, NULL);
}

static dds_entity_t make_writer(srv_dds *d, dds_entity_t topic, dds_qos_t *q,
                                const dds_listener_t *l)
{
    dds_entity_t w = dds_create_writer(d->participant, topic, q, l);
    dds_delete_qos(q);
    return w;
}

int srv_dds_start(srv_app *app, srv_dds **out)
{
    *out = NULL;
    const srv_config *c = app->cfg;
    if (c->no_dds)
        return 0;
    char uri[PATH_LEN + 16];
    if (config_uri(c, uri, sizeof uri) != 0)
        return -1;
    srv_dds *d = calloc(1, sizeof *d);
    if (d == NULL)
        return -1;
    d->app = app;
    d->domain_id = c->dds_domain;
    pthread_mutex_init(&d->lock, NULL);
    pthread_mutex_init(&d->mk, NULL);
    pthread_cond_init(&d->cond, NULL);
    atomic_init(&d->closing, 0);
    atomic_init(&d->deadline_missed, 0);
    const char *what = "domain";
    dds_listener_t *l = NULL;
    if (uri[0]) {
        d->domain = dds_create_domain((dds_domainid_t)c->dds_domain, uri);
        if (d->domain < 0)
            goto err;
    }
    what = "participant";
    d->participant = dds_create_participant((dds_domainid_t)c->dds_domain, NULL, NULL);
    if (d->participant < 0)
        goto err;
    what = "topics";
    dds_entity_t t_req = make_topic(d, &steerlab_RunRequest_desc, SL_DDS_TOPIC_RUN_REQUEST);
    dds_entity_t t_st = make_topic(d, &steerlab_RunStatus_desc, SL_DDS_TOPIC_RUN_STATUS);
    dds_entity_t t_fr = make_topic(d, &steerlab_FrameBatch_desc, SL_DDS_TOPIC_FRAME_BATCH);
    dds_entity_t t_res = make_topic(d, &steerlab_RunResult_desc, SL_DDS_TOPIC_RUN_RESULT);
    dds_entity_t t_sreq = make_topic(d, &steerlab_SweepRequest_desc, SL_DDS_TOPIC_SWEEP_REQUEST);
    dds_entity_t t_sp = make_topic(d, &steerlab_SweepProgress_desc, SL_DDS_TOPIC_SWEEP_PROGRESS);
    dds_entity_t t_sc = make_topic(d, &steerlab_SweepCaseResult_desc, SL_DDS_TOPIC_SWEEP_CASE);
    if (t_req < 0 || t_st < 0 || t_fr < 0 || t_res < 0 || t_sreq < 0 || t_sp < 0 || t_sc < 0)
        goto err;
    d->t_frames = t_fr;
    what = "writers";
    d->wr_status = make_writer(d, t_st, sl_dds_qos_state(1), NULL);
    d->wr_frames = make_writer(d, t_fr, sl_dds_qos_frames(1, 0), NULL);
    l = dds_create_listener(d);
    dds_lset_offered_deadline_missed(l, paced_deadline_missed);
    d->wr_paced = make_writer(d, t_fr, sl_dds_qos_frames(1, 1), l);
    dds_delete_listener(l);
    l = NULL;
    d->wr_result = make_writer(d, t_res, sl_dds_qos_state(1), NULL);
    d->wr_sprog = make_writer(d, t_sp, sl_dds_qos_state(1), NULL);
    d->wr_scase = make_writer(d, t_sc, sl_dds_qos_state(1), NULL);
    if (d->wr_status < 0 || d->wr_frames < 0 || d->wr_paced < 0 || d->wr_result < 0 ||
        d->wr_sprog < 0 || d->wr_scase < 0)
        goto err;
    what = "readers";
    l = dds_create_listener(d);
    dds_lset_data_available(l, run_request_listener);
    dds_qos_t *q = sl_dds_qos_request(0);
    d->rd_run = dds_create_reader(d->participant, t_req, q, l);
    dds_lset_data_available(l, sweep_request_listener);
    d->rd_sweep = dds_create_reader(d->participant, t_sreq, q, l);
    dds_delete_qos(q);
    dds_delete_listener(l);
    if (d->rd_run < 0 || d->rd_sweep < 0)
        goto err;
    *out = d;
    srv_log(SRV_LOG_INFO, "dds_joined", "domain=%d config=%s", c->dds_domain,
            uri[0] ? uri : "CYCLONEDDS_URI");
    return 0;
err:
    srv_log(SRV_LOG_ERROR, "startup_failed", "what=dds step=%s config=%s", what,
            uri[0] ? uri : "CYCLONEDDS_URI");
    if (d->domain > 0)
        dds_delete(d->domain);
    else if (d->participant > 0)
        dds_delete(d->participant);
    pthread_cond_destroy(&d->cond);
    pthread_mutex_destroy(&d->mk);
    pthread_mutex_destroy(&d->lock);
    free(d);
    return -1;
}

void srv_dds_stop(srv_dds *d, double grace_s)
{
    if (d == NULL)
        return;
    atomic_store(&d->closing, 1);
    /* No new requests: the readers (and their listeners) go first. */
    dds_delete(d->rd_run);
    dds_delete(d->rd_sweep);
    struct timespec until;
    clock_gettime(CLOCK_REALTIME, &until);
    until.tv_sec += (time_t)grace_s + 1;
    pthread_mutex_lock(&d->lock);
    int rc = 0;
    while (d->active && rc == 0)
        rc = pthread_cond_timedwait(&d->cond, &d->lock, &until);
    for (drun *r = d->active; r; r = r->next)
        if (r->job)
            srv_job_cancel(r->job);
    for (dsweep *x = d->sweeps; x; x = x->next)
        if (!x->ended)
            sl_sweep_cancel(x->sw);
    /* Canceled runs end within a frame or an integrator step; a run whose end() never
     * comes (a wedged worker) is left, and its entities die with the participant. */
    clock_gettime(CLOCK_REALTIME, &until);
    until.tv_sec += 30;
    rc = 0;
    while (d->active && rc == 0)
        rc = pthread_cond_timedwait(&d->cond, &d->lock, &until);
    int leftover = d->active != NULL;
    dsweep *sweeps = d->sweeps;
    d->sweeps = NULL;
    pthread_mutex_unlock(&d->lock);
    for (dsweep *x = sweeps, *next; x; x = next) {
        next = x->next;
        sl_sweep_destroy(x->sw); /* waits for its cases */
        free(x);
    }
    long missed = atomic_load(&d->deadline_missed);
    /* Deleting the domain (or participant) deletes every entity below it; readers elsewhere
     * see the writers' liveliness end. */
    if (d->domain > 0)
        dds_delete(d->domain);
    else
        dds_delete(d->participant);
    for (drun *r = d->finished, *next; r; r = next) {
        next = r->next;
        free(r);
    }
    if (!leftover) { /* the partitions' entities went with the participant */
        for (int k = 0; k < 2; k++)
            for (dpart *p = k ? d->dead_parts : d->parts, *next; p; p = next) {
                next = p->next;
                free(p);
            }
        pthread_cond_destroy(&d->cond);
        pthread_mutex_destroy(&d->mk);
        pthread_mutex_destroy(&d->lock);
        free(d);
    }
    srv_log(SRV_LOG_INFO, "dds_left", "paced_deadline_missed=%ld leftover_runs=%d", missed,
            leftover);
}

const char *srv_dds_describe(const srv_dds *d, char *buf, size_t n)
{
    if (d == NULL)
        snprintf(buf, n, "off");
    else
        snprintf(buf, n, "domain=%d", d->domain_id);
    return buf;
}

#endif
