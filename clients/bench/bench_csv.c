/* bench_csv.c — the bench's input files: CSV tables of time_s and one or more input columns
 * (bench.h). Small on purpose: the CLI has its own reader (clients/cli/input_csv.c); the two
 * read the same format and are to become one.
 *
 * Format: one row per line, fields separated by commas (spaces around them ignored); column 0
 * is the time in seconds, columns 1 … k the values; every row has the same number of
 * columns. An optional first line whose first field is not a number is a header (its names
 * are the channels' when --input gives none). Empty lines and lines starting with '#' are
 * skipped. Numbers are read with strtod (the C locale: the bench never sets LC_NUMERIC).
 * Times and values are passed on unchecked: the daemon judges them (monotonic times, ranges)
 * with the same messages as HTTP. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"

#define LINE_MAX_LEN 4096

static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t')
        s++;
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r' || s[n - 1] == '\n'))
        s[--n] = '\0';
    return s;
}

/* Splits line at commas into at most max fields (trimmed, in place); returns the count. */
static size_t split(char *line, char **f, size_t max)
{
    size_t n = 0;
    for (char *p = line;;) {
        char *comma = strchr(p, ',');
        if (comma)
            *comma = '\0';
        if (n < max)
            f[n] = trim(p);
        n++;
        if (comma == NULL)
            return n;
        p = comma + 1;
    }
}

static int number(const char *s, double *out)
{
    char *end = NULL;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end != '\0')
        return -1;
    *out = v;
    return 0;
}

static int grow(double **p, size_t *cap, size_t need)
{
    if (need <= *cap)
        return 0;
    size_t nc = *cap ? *cap * 2 : 1024;
    while (nc < need)
        nc *= 2;
    double *q = realloc(*p, nc * sizeof *q);
    if (q == NULL)
        return -1;
    *p = q;
    *cap = nc;
    return 0;
}

/* Reads FILE into k new channels of in (names from `names`, comma-separated, or from the
 * header). */
static int read_file(bench_inputs *in, const char *path, const char *names)
{
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        fprintf(stderr, "steerlab-bench: cannot read %s: %s\n", path, strerror(errno));
        return -1;
    }
    char line[LINE_MAX_LEN];
    char *fld[BENCH_MAX_INPUTS + 2];
    size_t ncols = 0, nrows = 0, lineno = 0, cap = 0, base = in->n;
    char header[BENCH_MAX_INPUTS][64];
    int have_header = 0, rc = -1;
    double *t = NULL, *v[BENCH_MAX_INPUTS] = {NULL};
    size_t vcap[BENCH_MAX_INPUTS] = {0};
    while (fgets(line, sizeof line, f)) {
        lineno++;
        if (strlen(line) == sizeof line - 1 && line[sizeof line - 2] != '\n') {
            fprintf(stderr, "steerlab-bench: %s:%zu: line longer than %d characters\n", path,
                    lineno, LINE_MAX_LEN - 2);
            goto done;
        }
        char *s = trim(line);
        if (s[0] == '\0' || s[0] == '#')
            continue;
        size_t k = split(s, fld, BENCH_MAX_INPUTS + 2);
        if (k < 2 || k > BENCH_MAX_INPUTS + 1) {
            fprintf(stderr, "steerlab-bench: %s:%zu: %zu columns; want time_s and 1 to %d "
                    "input columns\n", path, lineno, k, BENCH_MAX_INPUTS);
            goto done;
        }
        double x;
        if (ncols == 0 && !have_header && number(fld[0], &x) != 0) {
            have_header = 1;
            ncols = k;
            for (size_t j = 1; j < k; j++)
                snprintf(header[j - 1], sizeof header[j - 1], "%s", fld[j]);
            continue;
        }
        if (ncols == 0)
            ncols = k;
        if (k != ncols) {
            fprintf(stderr, "steerlab-bench: %s:%zu: %zu columns where the file has %zu\n",
                    path, lineno, k, ncols);
            goto done;
        }
        if (nrows >= BENCH_MAX_POINTS) {
            fprintf(stderr, "steerlab-bench: %s: more than %d rows\n", path, BENCH_MAX_POINTS);
            goto done;
        }
        if (grow(&t, &cap, nrows + 1) != 0)
            goto oom;
        for (size_t j = 1; j < k; j++)
            if (grow(&v[j - 1], &vcap[j - 1], nrows + 1) != 0)
                goto oom;
        for (size_t j = 0; j < k; j++) {
            if (number(fld[j], &x) != 0) {
                fprintf(stderr, "steerlab-bench: %s:%zu: '%s' is not a number\n", path,
                        lineno, fld[j]);
                goto done;
            }
            if (j == 0)
                t[nrows] = x;
            else
                v[j - 1][nrows] = x;
        }
        nrows++;
    }
    if (nrows == 0) {
        fprintf(stderr, "steerlab-bench: %s has no data rows\n", path);
        goto done;
    }
    size_t nval = ncols - 1;
    if (base + nval > BENCH_MAX_INPUTS) {
        fprintf(stderr, "steerlab-bench: more than %d inputs\n", BENCH_MAX_INPUTS);
        goto done;
    }
    /* Channel names: NAME[,NAME…] from the option, else the header's. */
    char namebuf[512];
    snprintf(namebuf, sizeof namebuf, "%s", names ? names : "");
    char *nm[BENCH_MAX_INPUTS + 1];
    size_t nn = names ? split(namebuf, nm, BENCH_MAX_INPUTS + 1) : 0;
    if (names ? nn != nval : !have_header) {
        fprintf(stderr, "steerlab-bench: %s has %zu input column(s); name %s with "
                "--input NAME%s=%s\n", path, nval, nval == 1 ? "it" : "them",
                nval == 1 ? "" : ",NAME…", path);
        goto done;
    }
    for (size_t j = 0; j < nval; j++) {
        size_t c = base + j;
        in->name[c] = strdup(names ? nm[j] : header[j]);
        in->t[c] = malloc(nrows * sizeof *in->t[c]);
        if (in->name[c] == NULL || in->t[c] == NULL)
            goto oom;
        memcpy(in->t[c], t, nrows * sizeof *t);
        in->v[c] = v[j];
        v[j] = NULL;
        in->npts[c] = nrows;
        in->n = c + 1;
    }
    rc = 0;
    goto done;
oom:
    fprintf(stderr, "steerlab-bench: out of memory reading %s\n", path);
done:
    for (size_t j = 0; j < BENCH_MAX_INPUTS; j++)
        free(v[j]);
    free(t);
    fclose(f);
    return rc;
}

int bench_inputs_add(bench_inputs *in, const char *spec)
{
    const char *eq = strchr(spec, '=');
    if (eq == NULL)
        return read_file(in, spec, NULL);
    char names[512];
    snprintf(names, sizeof names, "%.*s", (int)(eq - spec), spec);
    return read_file(in, eq + 1, names);
}

void bench_inputs_free(bench_inputs *in)
{
    for (size_t i = 0; i < in->n; i++) {
        free(in->name[i]);
        free(in->t[i]);
        free(in->v[i]);
    }
    memset(in, 0, sizeof *in);
}

void bench_inputs_tables(const bench_inputs *in, steerlab_InputTable *buf,
                         steerlab_RunRequest *req)
{
    for (size_t i = 0; i < in->n; i++) {
        buf[i].name = in->name[i];
        buf[i].interp = (char *)(in->interp ? in->interp : "");
        buf[i].t._length = buf[i].t._maximum = (uint32_t)in->npts[i];
        buf[i].t._buffer = in->t[i];
        buf[i].v._length = buf[i].v._maximum = (uint32_t)in->npts[i];
        buf[i].v._buffer = in->v[i];
    }
    req->inputs._length = req->inputs._maximum = (uint32_t)in->n;
    req->inputs._buffer = buf;
}
