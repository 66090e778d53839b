/* dds.h — private: steerlabd on Cyclone DDS (dds.c is the only file that includes dds/dds.h).
 *
 * dds.c is glue only: a RunRequest sample becomes the same sl_request the HTTP route builds,
 * checked by the same lib validation (sl_params_set_*, sl_params_validate,
 * sl_run_options_check) and the same server limits (srv_jobs_limit), and runs as a job of the
 * same registry on the same worker pool (srv_jobs_start_output); a SweepRequest goes to lib's
 * sweep executor on that pool with the same spec parser. Topics, keys and QoS:
 * idl/steerlab.idl, idl/steerlab_qos.h and README.md ("DDS interface").
 *
 * Configuration: the domain is cfg->dds_domain. CYCLONEDDS_URI, when set, is Cyclone's
 * configuration; otherwise cfg->dds_config (default deploy/cyclonedds/loopback.xml, looked
 * up relative to the working directory and then to the source tree), and a missing file is a
 * start-up error — steerlabd never falls back to Cyclone's defaults, which use every
 * interface and multicast. */
#ifndef SRV_DDS_H
#define SRV_DDS_H

#include "srv.h"

typedef struct srv_dds srv_dds;

/* Joins the domain and starts listening for requests (after the pool and the job registry
 * exist). With cfg->no_dds, or in a build without DDS, *out is NULL and 0 is returned.
 * Returns 0 or -1 with a log line. */
int srv_dds_start(srv_app *app, srv_dds **out);

/* Stops taking requests, cancels and waits for the runs and sweeps it started (at most
 * grace seconds, then cancels), publishes their final RunStatus, leaves the domain (peers see
 * the daemon's writers lose liveliness) and frees everything. Call before the pool is
 * destroyed. NULL is a no-op. */
void srv_dds_stop(srv_dds *dds, double grace_s);

/* A short word for the start-up log line: "off", "not_built", or "domain=<id>". */
const char *srv_dds_describe(const srv_dds *dds, char *buf, size_t n);

#endif
