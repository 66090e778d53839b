/* dds_request.h — private: a RunRequest sample → an sl_request, through the one request
 * builder every interface uses (lib/run/request.c). Split from dds_runs.c so the libFuzzer
 * harness tests/fuzz/fuzz_dds_request.c can drive exactly this path without a domain. */
#ifndef SRV_DDS_REQUEST_H
#define SRV_DDS_REQUEST_H

#include "steerlab.h"
#include "steerlab/request.h"

/* Builds req from sample s (zero output fields mean the defaults: the IDL has no optional
 * members) and checks it against limits. Returns 0 or SL_E… with err (the message names the
 * field and value as for POST /v1/runs). s is only read; req owns nothing of s. */
int srv_dds_build_request(const steerlab_RunRequest *s, const sl_request_limits *limits,
                          sl_request *req, sl_error *err);

#endif
