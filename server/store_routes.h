/* store_routes.h — private: the HTTP handlers of the result store (store_routes.c), rows of
 * routes.c's table, and the fallbacks routes.c's run and sweep handlers call for ids that are
 * no longer (or never were, since a restart) in the in-memory registries. */
#ifndef SRV_STORE_ROUTES_H
#define SRV_STORE_ROUTES_H

#include "http.h"

/* GET /v1/runs and GET /v1/sweeps: ?model=&state=&since=&until=&cursor=&limit= (times in
 * Unix seconds), newest first: {"runs":[…],"next_cursor":"r-N"|null}. */
void srv_store_get_runs(srv_app *app, srv_ex *ex);
void srv_store_get_sweeps(srv_app *app, srv_ex *ex);
/* GET /v1/runs/{id}/series: ?channels=a,b&from=T&to=T&every=K&format=json|ndjson|csv (or by
 * Accept). */
void srv_store_get_series(srv_app *app, srv_ex *ex);

/* For GET and DELETE of /v1/runs/{id} and /v1/sweeps/{id} when the registry does not have the
 * id: answers from the store and returns 1, or returns 0 (nothing answered) when the store does
 * not have it either. DELETE removes the stored result (200 {"deleted":id}). */
int srv_store_run_fallback(srv_app *app, srv_ex *ex, const char *id, int delete);
int srv_store_sweep_fallback(srv_app *app, srv_ex *ex, const char *id, int delete);

#endif
