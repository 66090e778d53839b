/* stream_output.h — private: an HTTP stream as a job output (stream_output.c). */
#ifndef SRV_STREAM_OUTPUT_H
#define SRV_STREAM_OUTPUT_H

#include "jobs.h"
#include "stream.h"

/* Fills *o so that a job started with it streams into s (the caller keeps its reader
 * reference). stall_s words the error of a reader that stopped reading. Returns 0 or
 * SL_ENOMEM. */
int srv_stream_output(srv_job_output *o, srv_stream *s, double stall_s);

#endif
