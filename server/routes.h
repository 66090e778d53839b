/* routes.h — private: the route table (routes.c) and its dispatcher. */
#ifndef SRV_ROUTES_H
#define SRV_ROUTES_H

#include "http.h"

/* Finds the route for the exchange's method and path and runs its handler; answers 404 when
 * no route has the path, 405 (with Allow) when the path exists for other methods, and 204 to
 * OPTIONS (CORS preflight) on a known path. */
void srv_route(srv_app *app, srv_ex *ex);

/* Methods allowed on path, as "GET, DELETE" (for Allow), or NULL when no route has it. */
const char *srv_route_allow(const char *path, char *buf, size_t n);

#endif
