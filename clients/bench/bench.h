/* bench.h — private to steerlab-bench (bench.c, bench_sweep.c, bench_lockstep.c,
 * bench_csv.c). */
#ifndef SL_BENCH_H
#define SL_BENCH_H

#include <stddef.h>

#include "ddsclient.h"
#include "steerlab.h"

#define BENCH_MAX_INPUTS 8         /* the IDL's MAX_INPUTS */

/* Input tables read from CSV files (bench_csv.c): channel i is name[i] with npts[i] points
 * t[i][k], v[i][k]; interp "hold"/"linear" for every table, NULL: the channels' defaults. */
typedef struct bench_inputs {
    size_t n;
    char *name[BENCH_MAX_INPUTS];
    size_t npts[BENCH_MAX_INPUTS];
    double *t[BENCH_MAX_INPUTS], *v[BENCH_MAX_INPUTS];
    const char *interp;
} bench_inputs;

/* Adds the channels of one --input: "NAME=FILE.csv", "NAME1,NAME2=FILE.csv" (a file with as
 * many value columns) or "FILE.csv" (names from its header). Returns 0 or -1 with a message
 * on stderr. */
int bench_inputs_add(bench_inputs *in, const char *spec);
void bench_inputs_free(bench_inputs *in);
/* Points req->inputs at buf[0 … in->n-1], which refer to in's arrays (no copy). */
void bench_inputs_tables(const bench_inputs *in, steerlab_InputTable *buf,
                         steerlab_RunRequest *req);

#define BENCH_MAX_SPEC_BYTES ((size_t)64 << 20) /* a sweep spec file: the daemon's --max-body cap */

/* The whole of file path, NUL-terminated (*len bytes before the NUL), at most max bytes; NULL
 * with the reason on stderr (cannot open, larger than max, a read error, out of memory). */
char *bench_read_file(const char *path, size_t max, size_t *len);

/* A DDS client with options o, or NULL with the reason on stderr. */
sl_ddsc *bench_client(const sl_ddsc_options *o);

void bench_usage(void);
/* Non-zero once SIGTERM or SIGINT arrived (leave through sl_ddsc_destroy). */
int bench_stopped(void);
/* Parses text as a number for option opt; -1 with a message on stderr. */
int bench_num(const char *opt, const char *text, double *out);
/* "NAME=VALUE" of --set into p (a number, or text as typed); p->name is malloc'd. */
int bench_param(const char *v, steerlab_Param *p);

/* `sweep SPEC.json` (follow = 0) or `follow-sweep ID` (follow = 1); `status`; `cancel`. Each
 * returns the exit status; argv[0] is the command's name. */
int bench_sweep(int argc, char **argv, int domain, int follow);
int bench_status(int argc, char **argv, int domain);
int bench_cancel(int argc, char **argv, int domain);
/* `lockstep MODEL --input …` and `inject ID --t T --values V,…` (bench_lockstep.c). */
int bench_lockstep(int argc, char **argv, int domain);
int bench_inject(int argc, char **argv, int domain);

#endif
