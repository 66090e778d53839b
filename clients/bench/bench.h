/* bench.h — private to steerlab-bench (bench.c, bench_sweep.c). */
#ifndef SL_BENCH_H
#define SL_BENCH_H

void bench_usage(void);
/* Parses text as a number for option opt; -1 with a message on stderr. */
int bench_num(const char *opt, const char *text, double *out);

/* `sweep SPEC.json` (follow = 0) or `follow-sweep ID` (follow = 1); `status`; `cancel`. Each
 * returns the exit status; argv[0] is the command's name. */
int bench_sweep(int argc, char **argv, int domain, int follow);
int bench_status(int argc, char **argv, int domain);
int bench_cancel(int argc, char **argv, int domain);

#endif
