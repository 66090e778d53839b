/* sweeps.h — private: the sweep registry (in jobs.c), on lib/run's sweep executor
 * (steerlab/sweep.h). Built when lib/run/sweep.c exists (SRV_HAVE_SWEEP); otherwise
 * srv_sweeps_create leaves NULL and the sweep routes answer 501. */
#ifndef SRV_SWEEPS_H
#define SRV_SWEEPS_H

#include "srv.h"
#include "steerlab/buf.h"

int srv_sweeps_create(srv_sweeps **out, srv_app *app);
void srv_sweeps_destroy(srv_sweeps *sweeps);

/* Parses the spec (server limits applied: max_cases, per-run steps, wall time, samples),
 * starts it on the pool and appends {"id","state","total"} to doc. Returns 0 or an SL_E…
 * code with err (SL_EBUSY → 429). id receives the new id. */
int srv_sweeps_start(srv_sweeps *sweeps, const char *body, size_t len, char *id, size_t idlen,
                     sl_buf *doc, sl_error *err);

/* The sweep document of `id` to b: format 0 JSON (sl_sweep_json, everything), 1 cases CSV,
 * 2 analyses CSV. cancel first raises its cancel flag (DELETE). Returns 0 or SL_ENOTFOUND. */
int srv_sweeps_show(srv_sweeps *sweeps, const char *id, int format, int cancel, sl_buf *b,
                    sl_error *err);

/* Sweeps still running (for metrics). */
size_t srv_sweeps_running(srv_sweeps *sweeps);
/* Waits until every sweep has ended, at most timeout_s; 0 when all have. */
int srv_sweeps_wait_idle(srv_sweeps *sweeps, double timeout_s);
void srv_sweeps_cancel_all(srv_sweeps *sweeps);

#endif
