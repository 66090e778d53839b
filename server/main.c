/* main.c — steerlabd: configuration (flags and matching environment variables), signals,
 * start-up and the orderly stop, and the logfmt logger.
 *
 * Start-up: options from the environment, then flags (a flag beats its variable); the pool,
 * the job registry, the metrics and the HTTP daemon are created in that order. SIGTERM and
 * SIGINT are blocked in every thread and taken by the main thread with sigwait(), so no
 * handler runs in signal context. Stop: refuse new work (503), stop accepting connections,
 * give running jobs `grace_s`, cancel what is left, drain the streams, resume suspended
 * connections, stop the daemon, exit 0. */
#include <errno.h>
#include <limits.h>
#include <pthread.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cpu_quota.h"
#include "http.h"
#include "jobs.h"
#include "metrics.h"
#include "srv.h"
#include "sweeps.h"
#ifdef SRV_HAVE_DDS_GLUE
#include "dds.h"
#else
typedef struct srv_dds srv_dds; /* server/dds.c not in this build: DDS is off */
static int srv_dds_start(srv_app *app, srv_dds **out)
{
    (void)app;
    *out = NULL;
    return 0;
}
static void srv_dds_stop(srv_dds *dds, double grace_s) { (void)dds, (void)grace_s; }
static const char *srv_dds_describe(const srv_dds *dds, char *buf, size_t n)
{
    (void)dds;
    snprintf(buf, n, "not_built");
    return buf;
}
#endif

/* ---- logging ---- */

static atomic_int log_level = SRV_LOG_INFO;

int srv_log_enabled(int level) { return level >= atomic_load(&log_level); }

double srv_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

const char *srv_log_quote(char *dst, size_t n, const char *s)
{
    size_t j = 0;
    if (n < 3) {
        if (n)
            dst[0] = '\0';
        return dst;
    }
    dst[j++] = '"';
    for (const char *p = s ? s : ""; *p && j + 3 < n; p++) {
        if (*p == '"' || *p == '\\') {
            dst[j++] = '\\';
            dst[j++] = *p;
        } else if ((unsigned char)*p < 0x20) {
            dst[j++] = ' ';
        } else {
            dst[j++] = *p;
        }
    }
    dst[j++] = '"';
    dst[j] = '\0';
    return dst;
}

static const char *const level_names[] = {"debug", "info", "warn", "error"};

void srv_log(int level, const char *msg, const char *fields_fmt, ...)
{
    if (!srv_log_enabled(level))
        return;
    char line[2048];
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    struct tm tm;
    gmtime_r(&ts.tv_sec, &tm);
    int n = snprintf(line, sizeof line,
                     "ts=%04d-%02d-%02dT%02d:%02d:%02d.%03ldZ level=%s msg=%s",
                     tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min,
                     tm.tm_sec, ts.tv_nsec / 1000000L, level_names[level], msg);
    if (n < 0)
        return;
    if (fields_fmt && fields_fmt[0] && (size_t)n < sizeof line - 2) {
        line[n++] = ' ';
        va_list ap;
        va_start(ap, fields_fmt);
        int k = vsnprintf(line + n, sizeof line - (size_t)n, fields_fmt, ap);
        va_end(ap);
        if (k > 0)
            n += k;
    }
    if ((size_t)n > sizeof line - 2)
        n = (int)sizeof line - 2;
    line[n++] = '\n';
    fwrite(line, 1, (size_t)n, stderr); /* one call: lines of different threads do not mix */
}

/* ---- options ---- */

enum opt_kind { OPT_STR, OPT_SIZE, OPT_LONG, OPT_UINT, OPT_REAL, OPT_INT, OPT_FLAG, OPT_LEVEL,
                OPT_LISTEN };

/* Column by column: flag, environment variable, kind, field offset in srv_config (or -1),
 * size of a string field, default as shown by --help, one-line meaning. The defaults are
 * set in config_defaults(); --help prints this table. */
static const struct option_row {
    const char *flag;
    const char *env;
    enum opt_kind kind;
    size_t offset;
    size_t size;
    const char *def;
    const char *help;
} options[] = {
#define F(field) offsetof(srv_config, field)
    {"--listen", "STEERLABD_LISTEN", OPT_LISTEN, 0, 0, "127.0.0.1:8080",
     "ADDR:PORT to serve HTTP on (port 0: a free port)"},
    {"--port-file", "STEERLABD_PORT_FILE", OPT_STR, F(port_file), sizeof(((srv_config *)0)->port_file),
     "", "write the bound port to FILE once listening"},
    {"--workers", "STEERLABD_WORKERS", OPT_SIZE, F(workers), 0, "cores",
     "model worker threads"},
    {"--queue", "STEERLABD_QUEUE", OPT_SIZE, F(queue), 0, "64",
     "jobs waiting for a worker; beyond it POST answers 429 with Retry-After"},
    {"--http-threads", "STEERLABD_HTTP_THREADS", OPT_SIZE, F(http_threads), 0, "cores",
     "libmicrohttpd thread-pool size (epoll)"},
    {"--max-body", "STEERLABD_MAX_BODY", OPT_SIZE, F(max_body), 0, "1048576",
     "request body bytes; larger bodies answer 413"},
    {"--max-samples", "STEERLABD_MAX_SAMPLES", OPT_LONG, F(max_samples), 0, "10000000",
     "frames per run (duration_s x sample_rate_hz + 1); above: 422 limit_exceeded"},
    {"--max-series-samples", "STEERLABD_MAX_SERIES_SAMPLES", OPT_LONG, F(max_series_samples), 0,
     "200000", "frames per run when output.series collects them in memory"},
    {"--max-steps", "STEERLABD_MAX_STEPS", OPT_LONG, F(max_steps), 0, "10000000",
     "integrator steps per run: default and upper bound of output.max_steps"},
    {"--max-wall", "STEERLABD_MAX_WALL", OPT_REAL, F(max_wall_s), 0, "300",
     "wall-clock seconds per run: default and upper bound of output.max_wall_s"},
    {"--max-streams", "STEERLABD_MAX_STREAMS", OPT_SIZE, F(max_streams), 0, "64",
     "concurrent streaming responses; beyond: 429"},
    {"--max-connections", "STEERLABD_MAX_CONNECTIONS", OPT_SIZE, F(max_connections), 0, "1024",
     "open connections in total"},
    {"--max-conn-per-client", "STEERLABD_MAX_CONN_PER_CLIENT", OPT_SIZE, F(max_conn_per_client),
     0, "128", "open connections per client address (further ones are closed)"},
    {"--timeout", "STEERLABD_TIMEOUT", OPT_UINT, F(timeout_s), 0, "30",
     "seconds an idle connection (slow request, keep-alive) stays open"},
    {"--max-cases", "STEERLABD_MAX_CASES", OPT_SIZE, F(max_cases), 0, "10000",
     "cases per sweep; above: 422 limit_exceeded"},
    {"--stream-buffer", "STEERLABD_STREAM_BUFFER", OPT_SIZE, F(stream_buffer), 0, "262144",
     "bytes queued per stream before the model waits for the reader"},
    {"--stream-stall", "STEERLABD_STREAM_STALL", OPT_REAL, F(stream_stall_s), 0, "30",
     "seconds a model waits on a full stream buffer before the run fails"},
    {"--stream-batch", "STEERLABD_STREAM_BATCH", OPT_SIZE, F(stream_batch), 0, "256",
     "frames per streamed `frames` line at most (lines also flush every 100 ms)"},
    {"--grace", "STEERLABD_GRACE", OPT_REAL, F(grace_s), 0, "10",
     "on SIGTERM: seconds running jobs may take before they are canceled"},
    {"--keep-jobs", "STEERLABD_KEEP_JOBS", OPT_SIZE, F(keep_jobs), 0, "1000",
     "finished runs kept for GET /v1/runs/{id}"},
    {"--cors-origins", "STEERLABD_CORS_ORIGINS", OPT_STR, F(cors_origins),
     sizeof(((srv_config *)0)->cors_origins), "",
     "comma-separated origins allowed to call the API from a browser, * for any"},
    {"--log-level", "STEERLABD_LOG_LEVEL", OPT_LEVEL, F(log_level), 0, "info",
     "debug, info, warn or error"},
    {"--dds-domain", "STEERLABD_DDS_DOMAIN", OPT_INT, F(dds_domain), 0, "0",
     "DDS domain id (accepted and ignored in a build without DDS)"},
    {"--dds-config", "STEERLABD_DDS_CONFIG", OPT_STR, F(dds_config),
     sizeof(((srv_config *)0)->dds_config), "deploy/cyclonedds/loopback.xml",
     "Cyclone DDS configuration file (CYCLONEDDS_URI wins; see server/dds.h)"},
    {"--no-dds", "STEERLABD_NO_DDS", OPT_FLAG, F(no_dds), 0, "off",
     "do not join DDS (always the case in a build without DDS)"},
#undef F
};

static void usage(FILE *f)
{
    fputs("usage: steerlabd [OPTION VALUE]...\n"
          "SteerLab daemon: runs the registered models over HTTP/JSON (see README.md).\n"
          "Every option also reads the environment variable shown; a flag wins.\n\n",
          f);
    for (size_t i = 0; i < SL_COUNT(options); i++) {
        const struct option_row *o = &options[i];
        fprintf(f, "  %-22s %s%s\n      %s (default %s)\n", o->flag,
                o->kind == OPT_FLAG ? "" : "VALUE  env ", o->env, o->help,
                o->def[0] ? o->def : "none");
    }
    fputs("  --help                 this text\n"
          "\nSIGTERM/SIGINT: stop accepting, let jobs finish within --grace, cancel the rest, "
          "exit 0.\n",
          f);
}

static void config_defaults(srv_config *c)
{
    size_t n = srv_cpu_count(); /* affinity and cgroup CPU quota (server/cpu_quota.c) */
    memset(c, 0, sizeof *c);
    snprintf(c->listen_host, sizeof c->listen_host, "127.0.0.1");
    c->port = 8080;
    c->workers = n;
    c->queue = 64;
    c->http_threads = n;
    c->max_body = 1048576;
    c->max_samples = 10000000;
    c->max_series_samples = 200000;
    c->max_steps = 10000000;
    c->max_wall_s = 300;
    c->max_streams = 64;
    c->max_connections = 1024;
    c->max_conn_per_client = 128;
    c->timeout_s = 30;
    c->max_cases = 10000;
    c->stream_buffer = 262144;
    c->stream_stall_s = 30;
    c->stream_batch = 256;
    c->grace_s = 10;
    c->keep_jobs = 1000;
    c->log_level = SRV_LOG_INFO;
    snprintf(c->dds_config, sizeof c->dds_config, "deploy/cyclonedds/loopback.xml");
}

/* Parses one option value into the config. Returns 0 or -1 with a message on stderr that
 * names the option and the value. */
static int set_option(srv_config *c, const struct option_row *o, const char *v, const char *who)
{
    char *end = NULL;
    void *field = (char *)c + o->offset;
    errno = 0;
    switch (o->kind) {
    case OPT_STR:
        if (strlen(v) >= o->size)
            goto bad;
        snprintf(field, o->size, "%s", v);
        return 0;
    case OPT_SIZE: {
        unsigned long long x = strtoull(v, &end, 10);
        if (errno || end == v || *end || v[0] == '-' || x == 0 || x > (1ULL << 40))
            goto bad;
        *(size_t *)field = (size_t)x;
        return 0;
    }
    case OPT_LONG: {
        long x = strtol(v, &end, 10);
        if (errno || end == v || *end || x <= 0)
            goto bad;
        *(long *)field = x;
        return 0;
    }
    case OPT_UINT: {
        unsigned long x = strtoul(v, &end, 10);
        if (errno || end == v || *end || v[0] == '-' || x == 0 || x > 86400)
            goto bad;
        *(unsigned *)field = (unsigned)x;
        return 0;
    }
    case OPT_INT: {
        long x = strtol(v, &end, 10);
        if (errno || end == v || *end || x < 0 || x > 232)
            goto bad;
        *(int *)field = (int)x;
        return 0;
    }
    case OPT_REAL: {
        double x = strtod(v, &end);
        if (errno || end == v || *end || !(x > 0) || x > 1e9)
            goto bad;
        *(double *)field = x;
        return 0;
    }
    case OPT_FLAG:
        if (strcmp(v, "1") == 0 || strcmp(v, "true") == 0 || strcmp(v, "yes") == 0)
            *(int *)field = 1;
        else if (strcmp(v, "0") == 0 || strcmp(v, "false") == 0 || strcmp(v, "no") == 0)
            *(int *)field = 0;
        else
            goto bad;
        return 0;
    case OPT_LEVEL:
        for (int i = 0; i < 4; i++)
            if (strcmp(v, level_names[i]) == 0) {
                c->log_level = i;
                return 0;
            }
        goto bad;
    case OPT_LISTEN: {
        const char *colon = strrchr(v, ':');
        if (colon == NULL || colon == v || (size_t)(colon - v) >= sizeof c->listen_host)
            goto bad;
        unsigned long p = strtoul(colon + 1, &end, 10);
        if (end == colon + 1 || *end || p > 65535)
            goto bad;
        memcpy(c->listen_host, v, (size_t)(colon - v));
        c->listen_host[colon - v] = '\0';
        c->port = (unsigned)p;
        return 0;
    }
    }
bad:
    if (who[0] == '-')
        fprintf(stderr, "steerlabd: %s = '%s' is not valid: %s (default %s)\n", who, v, o->help,
                o->def[0] ? o->def : "none");
    else
        fprintf(stderr, "steerlabd: %s (%s) = '%s' is not valid: %s (default %s)\n", who,
                o->flag, v, o->help, o->def[0] ? o->def : "none");
    return -1;
}

/* Environment first, then flags. Returns 0, 1 for --help, or -1 (message printed). */
static int configure(srv_config *c, int argc, char **argv)
{
    config_defaults(c);
    for (size_t i = 0; i < SL_COUNT(options); i++) {
        const char *v = getenv(options[i].env);
        if (v && v[0] && set_option(c, &options[i], v, options[i].env) != 0)
            return -1;
    }
    for (int a = 1; a < argc; a++) {
        if (strcmp(argv[a], "--help") == 0 || strcmp(argv[a], "-h") == 0)
            return 1;
        const struct option_row *o = NULL;
        const char *value = NULL;
        size_t flen = strcspn(argv[a], "=");
        for (size_t i = 0; i < SL_COUNT(options); i++)
            if (strlen(options[i].flag) == flen && strncmp(argv[a], options[i].flag, flen) == 0)
                o = &options[i];
        if (o == NULL) {
            fprintf(stderr, "steerlabd: unknown option '%s' (see --help)\n", argv[a]);
            return -1;
        }
        if (argv[a][flen] == '=')
            value = argv[a] + flen + 1;
        else if (o->kind == OPT_FLAG)
            value = "1";
        else if (a + 1 < argc)
            value = argv[++a];
        else {
            fprintf(stderr, "steerlabd: %s needs a value (see --help)\n", o->flag);
            return -1;
        }
        if (set_option(c, o, value, o->flag) != 0)
            return -1;
    }
    if (c->max_series_samples > c->max_samples)
        c->max_series_samples = c->max_samples;
    return 0;
}

static int write_port_file(const char *path, unsigned port)
{
    char tmp[300];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *f = fopen(tmp, "w");
    if (f == NULL)
        return -1;
    fprintf(f, "%u\n", port);
    if (fclose(f) != 0)
        return -1;
    return rename(tmp, path); /* readers never see a half-written file */
}

int main(int argc, char **argv)
{
    srv_config cfg;
    int rc = configure(&cfg, argc, argv);
    if (rc == 1) {
        usage(stdout);
        return 0;
    }
    if (rc != 0)
        return 2;
    atomic_store(&log_level, cfg.log_level);

    /* Blocked before any thread starts, so every thread inherits the mask. */
    sigset_t sigs;
    sigemptyset(&sigs);
    sigaddset(&sigs, SIGTERM);
    sigaddset(&sigs, SIGINT);
    pthread_sigmask(SIG_BLOCK, &sigs, NULL);
    signal(SIGPIPE, SIG_IGN);

    srv_app app = {.cfg = &cfg};
    atomic_init(&app.stopping, 0);
    sl_error err;
    sl_error_clear(&err);
    int status = 1;
    if (srv_metrics_create(&app.metrics) != 0) {
        srv_log(SRV_LOG_ERROR, "startup_failed", "what=metrics");
        goto err_metrics;
    }
    /* Sweep cases and runs share one pool; its queue holds both. */
    if (sl_pool_create(&app.pool, cfg.workers, cfg.queue, &err) != 0) {
        char q[512];
        srv_log(SRV_LOG_ERROR, "startup_failed", "what=pool error=%s",
                srv_log_quote(q, sizeof q, err.message));
        goto err_pool;
    }
    if (srv_jobs_create(&app.jobs, &app) != 0) {
        srv_log(SRV_LOG_ERROR, "startup_failed", "what=jobs");
        goto err_jobs;
    }
    if (srv_sweeps_create(&app.sweeps, &app) != 0) {
        srv_log(SRV_LOG_ERROR, "startup_failed", "what=sweeps");
        goto err_sweeps;
    }
    srv_dds *dds = NULL;
    char dds_word[64];
    if (srv_dds_start(&app, &dds) != 0)
        goto err_dds;
    app.dds = srv_dds_describe(dds, dds_word, sizeof dds_word);
    if (srv_http_start(&app) != 0)
        goto err_http;
    unsigned port = srv_http_port(&app);
    if (cfg.port_file[0] && write_port_file(cfg.port_file, port) != 0) {
        srv_log(SRV_LOG_ERROR, "startup_failed", "what=port_file path=%s", cfg.port_file);
        goto err_port;
    }
    srv_log(SRV_LOG_INFO, "listening",
            "addr=%s:%u workers=%zu queue=%zu http_threads=%zu dds=%s", cfg.listen_host, port,
            cfg.workers, cfg.queue, cfg.http_threads, app.dds);

    int sig = 0;
    while (sigwait(&sigs, &sig) != 0)
        ;
    double t_stop = srv_now();
    srv_log(SRV_LOG_INFO, "stopping", "signal=%s grace_s=%g", sig == SIGTERM ? "TERM" : "INT",
            cfg.grace_s);
    atomic_store(&app.stopping, 1);
    srv_http_quiesce(&app);
    srv_dds_stop(dds, cfg.grace_s); /* its own runs: grace, then canceled */
    dds = NULL;
    /* Runs and sweeps share the grace period. */
    double left = cfg.grace_s - (srv_now() - t_stop);
    int busy = srv_jobs_wait_idle(app.jobs, left > 0 ? left : 0);
    left = cfg.grace_s - (srv_now() - t_stop);
    busy |= srv_sweeps_wait_idle(app.sweeps, left > 0 ? left : 0);
    if (busy) {
        srv_log(SRV_LOG_WARN, "grace_expired", "action=cancel");
        if (app.sweeps)
            srv_sweeps_cancel_all(app.sweeps);
        srv_jobs_cancel_all(app.jobs);
        srv_jobs_wait_idle(app.jobs, 60);
        if (app.sweeps)
            srv_sweeps_wait_idle(app.sweeps, 60);
    }
    /* Let finished streams drain to their readers for a moment. */
    for (int i = 0; i < 200 && srv_http_streams(&app) > 0; i++)
        nanosleep(&(struct timespec){.tv_nsec = 10000000L}, NULL);
    status = 0;
err_port:
    srv_http_stop(&app);
err_http:
    srv_dds_stop(dds, 0);
err_dds:
    sl_pool_destroy(app.pool); /* joins the workers: no job runs after this */
    app.pool = NULL;
    srv_sweeps_destroy(app.sweeps);
err_sweeps:
    sl_pool_destroy(app.pool);
    app.pool = NULL;
    srv_jobs_destroy(app.jobs);
err_jobs:
    sl_pool_destroy(app.pool);
err_pool:
    srv_metrics_destroy(app.metrics);
err_metrics:
    if (status == 0)
        srv_log(SRV_LOG_INFO, "stopped", "after_s=%.3f", srv_now() - t_stop);
    return status;
}
