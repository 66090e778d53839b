/* jobs.h — private: the job registry. A job is one run of one model on the worker pool; the
 * registry gives it an id, tracks its state, applies the server's per-run limits, carries
 * cancellation to the model's cancel flag, and keeps finished jobs (up to keep_jobs) for
 * GET /v1/runs/{id}. */
#ifndef SRV_JOBS_H
#define SRV_JOBS_H

#include "srv.h"
#include "steerlab/buf.h"
#include "steerlab/json.h"

typedef enum srv_job_state {
    SRV_JOB_QUEUED = 0,
    SRV_JOB_RUNNING,
    SRV_JOB_DONE,
    SRV_JOB_FAILED,
    SRV_JOB_CANCELED,
    SRV_JOB_NSTATES
} srv_job_state;

typedef struct srv_job srv_job;
typedef struct srv_stream srv_stream;

const char *srv_job_state_name(srv_job_state s);

int srv_jobs_create(srv_jobs **out, srv_app *app);
void srv_jobs_destroy(srv_jobs *jobs);

/* Applies the server's limits to a parsed request (max_samples, max_steps, max_wall_s; the
 * series cap when req->series). Returns 0 or SL_ELIMIT naming the key and the limit. */
int srv_jobs_limit(const srv_jobs *jobs, sl_request *req, sl_error *err);

/* Queues a run of req (copied). With a stream, frames go there (the job takes a writer
 * reference). on_done(arg), when given, is called on the worker once the job has finished
 * (its state final). On success *out is a reference for the caller (srv_job_unref).
 * Errors: SL_EBUSY (queue full or the pool stopping), SL_ENOMEM. (Refusing work while the
 * daemon stops is the interfaces' business: routes.c answers 503.) */
int srv_jobs_start(srv_jobs *jobs, const sl_request *req, srv_stream *stream,
                   void (*on_done)(void *), void *arg, srv_job **out, sl_error *err);

/* Another interface's output for a run (server/dds.c): begin(ctx, job, opt, err) runs on the
 * worker before the model (opt->cancel is the run's cancel flag; non-zero fails the run with
 * err), frames go to sink, and end(ctx, job, state, metrics, err) runs once on the worker
 * after the job's state is final — also for a job canceled before it started (then begin
 * was not called); err is NULL when the run succeeded. The struct is copied. */
#define SRV_HAVE_JOB_OUTPUT 1
typedef struct srv_job_output {
    int (*begin)(void *ctx, srv_job *job, const sl_run_options *opt, sl_error *err);
    sl_sink sink;
    void (*end)(void *ctx, srv_job *job, srv_job_state state, const double *metrics,
                const sl_error *err);
    void *ctx;
} srv_job_output;

/* Queues a run of req whose frames and outcome go to *o instead of HTTP. Same registry,
 * limits (call srv_jobs_limit first), pool and errors as srv_jobs_start. */
int srv_jobs_start_output(srv_jobs *jobs, const sl_request *req, const srv_job_output *o,
                          srv_job **out, sl_error *err);

/* A reference to the job with this id, or NULL. */
srv_job *srv_jobs_find(srv_jobs *jobs, const char *id);
void srv_job_unref(srv_job *job);
const char *srv_job_id(const srv_job *job);
srv_job_state srv_job_state_of(srv_job *job);
/* Raises the cancel flag (queued jobs end without running). Returns the state seen. */
srv_job_state srv_job_cancel(srv_job *job);

/* {"id","model","state","created_s","started_s","finished_s","frames", "error"?,
 *  "result"?} — the result document once a non-streaming run is done. */
void srv_job_json(srv_job *job, sl_buf *b);
/* The answer to a finished non-streaming run: the result document (200) or the error;
 * returns the HTTP status and appends the body. */
int srv_job_reply(srv_job *job, sl_buf *b);

/* Counts by state (jobs still kept). */
void srv_jobs_counts(srv_jobs *jobs, size_t counts[SRV_JOB_NSTATES]);
/* Waits until no job is queued or running, at most timeout_s; returns 0 when idle. */
int srv_jobs_wait_idle(srv_jobs *jobs, double timeout_s);
/* Raises every unfinished job's cancel flag. */
void srv_jobs_cancel_all(srv_jobs *jobs);

#endif
