/* bench_csv.c — the bench's input files (bench.h): CSV tables of time_s and one or more
 * input columns, read by the CLI's reader (clients/cli/input_csv.c: one format, one set of
 * messages for `steerlab run --input` and `steerlab-bench lockstep --input`). Here: reading
 * the file (bounded), naming the columns (from --input or the header) and keeping the tables.
 * Times and values are checked by the reader as numbers and increasing times only: the daemon
 * judges ranges and names with the same messages as HTTP. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "input_csv.h"

/* Splits a copy of "NAME1,NAME2" at commas into at most max names; returns the count. */
static size_t split_names(char *s, char **out, size_t max)
{
    size_t n = 0;
    for (char *p = s; p; n++) {
        char *c = strchr(p, ',');
        if (c)
            *c = '\0';
        if (n < max)
            out[n] = p;
        p = c ? c + 1 : NULL;
    }
    return n;
}

/* Reads FILE into k new channels of in (names from `names`, comma-separated, or from the
 * header). */
static int read_file(bench_inputs *in, const char *path, const char *names)
{
    size_t len = 0;
    char *text = bench_read_file(path, CLI_INPUT_MAX_BYTES, &len);
    if (text == NULL)
        return -1;
    cli_input_table tab;
    sl_error err;
    int rc = cli_input_csv_parse(text, len, path, 0, &tab, &err);
    free(text);
    if (rc != 0) {
        fprintf(stderr, "steerlab-bench: %s\n", err.message);
        return -1;
    }
    rc = -1;
    size_t nval = tab.ncols, base = in->n;
    char namebuf[512], *nm[BENCH_MAX_INPUTS + 1];
    snprintf(namebuf, sizeof namebuf, "%s", names ? names : "");
    size_t nn = names ? split_names(namebuf, nm, BENCH_MAX_INPUTS + 1) : 0;
    if (base + nval > BENCH_MAX_INPUTS) {
        fprintf(stderr, "steerlab-bench: more than %d inputs\n", BENCH_MAX_INPUTS);
        goto done;
    }
    /* Channel names: NAME[,NAME…] from the option, else the header's. */
    if (names ? nn != nval : tab.names[0][0] == '\0') {
        fprintf(stderr, "steerlab-bench: %s has %zu input column(s); name %s with "
                "--input NAME%s=%s\n", path, nval, nval == 1 ? "it" : "them",
                nval == 1 ? "" : ",NAME…", path);
        goto done;
    }
    for (size_t j = 0; j < nval; j++) {
        size_t c = base + j;
        in->name[c] = strdup(names ? nm[j] : tab.names[j]);
        in->t[c] = malloc(tab.n * sizeof *in->t[c]);
        if (in->name[c] == NULL || in->t[c] == NULL) {
            fprintf(stderr, "steerlab-bench: out of memory reading %s\n", path);
            free(in->name[c]);
            free(in->t[c]);
            goto done;
        }
        memcpy(in->t[c], tab.t, tab.n * sizeof *tab.t);
        in->v[c] = tab.v[j];
        tab.v[j] = NULL;
        in->npts[c] = tab.n;
        in->n = c + 1;
    }
    rc = 0;
done:
    cli_input_table_free(&tab);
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
