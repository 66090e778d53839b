/* stream_output.c — an HTTP stream (stream.h) as a job's output (jobs.h): the stream's
 * reader closing cancels the run, the worker writes the header, the frames and the closing
 * line, and a stalled reader's SL_EIO is worded for the client. */
#include <stdlib.h>

#include "jobs.h"
#include "stream.h"
#include "stream_output.h"

typedef struct stream_out {
    srv_stream *s;   /* constant; the writer's reference from attach to end/detach */
    double stall_s;  /* constant */
} stream_out;

/* The reader went away: cancel the run, drop the reader's job reference (see attach). */
static void reader_closed(void *arg)
{
    srv_job *job = arg;
    srv_job_reader_gone(job);
    srv_job_unref(job);
}

static void out_attach(void *ctx, srv_job *job)
{
    stream_out *so = ctx;
    srv_job_ref(job); /* the reader's: released by reader_closed */
    srv_stream_ref(so->s); /* the writer's */
    srv_stream_set_cancel(so->s, srv_job_request(job)->opt.cancel);
    srv_stream_on_close(so->s, reader_closed, job);
}

static void out_detach(void *ctx, srv_job *job)
{
    stream_out *so = ctx;
    srv_stream_on_close(so->s, NULL, NULL);
    srv_stream_set_cancel(so->s, NULL);
    srv_stream_unref(so->s);
    srv_job_unref(job);
    free(so);
}

static int out_begin(void *ctx, srv_job *job, const sl_run_options *opt, sl_error *err)
{
    stream_out *so = ctx;
    const sl_request *r = srv_job_request(job);
    int rc = srv_stream_begin(so->s, r->model, r->params, opt);
    if (rc != 0)
        sl_error_set(err, rc, "", "stream of %s could not start: %s", srv_job_id(job),
                     sl_strerror(rc));
    return rc;
}

static void out_explain(void *ctx, srv_job *job, int rc, sl_error *err)
{
    stream_out *so = ctx;
    if (rc == SL_EIO)
        sl_error_set(err, SL_EIO, "", "the client did not read the stream for %g s; run %s "
                     "stopped", so->stall_s, srv_job_id(job));
}

static void out_end(void *ctx, srv_job *job, srv_job_state state, const double *metrics,
                    const sl_error *err)
{
    (void)state;
    stream_out *so = ctx;
    srv_stream_end(so->s, srv_job_request(job)->model, metrics, err);
    srv_job_set_frames(job, srv_stream_frames(so->s));
    srv_stream_unref(so->s);
    free(so);
}

int srv_stream_output(srv_job_output *o, srv_stream *s, double stall_s)
{
    stream_out *so = calloc(1, sizeof *so);
    if (so == NULL)
        return SL_ENOMEM;
    so->s = s;
    so->stall_s = stall_s;
    *o = (srv_job_output){.attach = out_attach,
                          .detach = out_detach,
                          .begin = out_begin,
                          .sink = srv_stream_sink(s),
                          .explain = out_explain,
                          .end = out_end,
                          .ctx = so};
    return 0;
}
