/* reply.h — private: the answer to a POST /v1/runs that waits for its run (reply.c). */
#ifndef SRV_REPLY_H
#define SRV_REPLY_H

#include "jobs.h"

/* Fills *o so that a job started with it collects its series (when req->series), builds the
 * result document or the error document once the run has ended, hands it to the job
 * (srv_job_set_reply) and then calls wake(arg). Returns 0 or SL_ENOMEM. */
int srv_reply_output(srv_job_output *o, const sl_request *req, void (*wake)(void *),
                     void *arg);

#endif
