/* input_csv.c — CSV input tables: time_s and value columns (input_csv.h). */
#include "input_csv.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FIELD_MAX 64 /* the longest field read as a number (a double needs at most 24) */

static int is_blank(char c)
{
    return c == ' ' || c == '\t' || c == '\r';
}

static void trim(const char **b, const char **e)
{
    while (*b < *e && is_blank(**b))
        (*b)++;
    while (*e > *b && is_blank((*e)[-1]))
        (*e)--;
}

/* The field [b, e) as a whole finite number: 0 and *out, or -1. strtod must read all of it
 * ("1.5x", "", "nan", "1e999" are not numbers); the copy makes a NUL byte a bad character. */
static int field_number(const char *b, const char *e, double *out)
{
    size_t n = (size_t)(e - b);
    char buf[FIELD_MAX + 1];
    if (n == 0 || n > FIELD_MAX)
        return -1;
    memcpy(buf, b, n);
    buf[n] = '\0';
    char *end = NULL;
    double v = strtod(buf, &end);
    if (end != buf + n || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

/* The field [b, e) for a message: at most 32 bytes, anything but printable ASCII as '?', so a
 * binary file gives a readable (and valid UTF-8) message. */
static const char *shown(const char *b, const char *e, char out[40])
{
    size_t n = (size_t)(e - b), k = 0;
    for (; k < n && k < 32; k++)
        out[k] = b[k] >= 0x20 && b[k] < 0x7f ? b[k] : '?';
    if (n > 32)
        memcpy(out + k, "...", 3), k += 3;
    out[k] = '\0';
    return out;
}

/* Appends a point (time t, values v[0 … ncols-1]), growing the arrays by doubling (bounded by
 * SL_INPUT_MAX_POINTS). */
static int append(cli_input_table *tab, size_t *cap, double t, const double *v)
{
    if (tab->n == *cap) {
        size_t c = *cap ? *cap * 2 : 256;
        if (c > SL_INPUT_MAX_POINTS)
            c = SL_INPUT_MAX_POINTS;
        double *nt = realloc(tab->t, c * sizeof *nt);
        if (nt == NULL)
            return -1;
        tab->t = nt;
        for (size_t j = 0; j < tab->ncols; j++) {
            double *nv = realloc(tab->v[j], c * sizeof *nv);
            if (nv == NULL)
                return -1;
            tab->v[j] = nv;
        }
        *cap = c;
    }
    tab->t[tab->n] = t;
    for (size_t j = 0; j < tab->ncols; j++)
        tab->v[j][tab->n] = v[j];
    tab->n++;
    return 0;
}

/* Splits [b, e) at commas into at most max fields (trimmed); returns the count (which may be
 * more than max: the fields beyond are not stored). */
static size_t split(const char *b, const char *e, const char **fb, const char **fe, size_t max)
{
    size_t n = 0;
    for (const char *f = b;; n++) {
        const char *c = memchr(f, ',', (size_t)(e - f));
        const char *fend = c ? c : e;
        if (n < max) {
            fb[n] = f;
            fe[n] = fend;
            trim(&fb[n], &fe[n]);
        }
        if (c == NULL)
            return n + 1;
        f = c + 1;
    }
}

/* One line at a time: the comment cut off, blanks trimmed, then either skipped (blank), taken
 * as the header (the first such line, no field a number) or read as a point. */
int cli_input_csv_parse(const char *text, size_t len, const char *name, size_t ncols,
                        cli_input_table *out, sl_error *err)
{
    memset(out, 0, sizeof *out);
    const char *p = text, *end = text + len;
    size_t line = 0, prev_line = 0, cap = 0, want = ncols ? ncols + 1 : 0;
    int first = 1, rc = 0;
    char s[40];
    const char *fb[SL_MAX_INPUTS + 1], *fe[SL_MAX_INPUTS + 1];
    double x[SL_MAX_INPUTS + 1];
    for (; p < end && rc == 0;) {
        const char *eol = memchr(p, '\n', (size_t)(end - p));
        const char *b = p, *e = eol ? eol : end;
        const char *hash = memchr(b, '#', (size_t)(e - b));
        p = eol ? eol + 1 : end;
        line++;
        if (hash)
            e = hash;
        trim(&b, &e);
        if (b == e)
            continue;
        size_t k = split(b, e, fb, fe, SL_MAX_INPUTS + 1);
        if (want == 0 && (k < 2 || k > SL_MAX_INPUTS + 1)) {
            rc = sl_error_set(err, SL_EPARSE, "", "%s:%zu: %zu column%s; want time_s and 1 to "
                              "%d value columns", name, line, k, k == 1 ? "" : "s",
                              SL_MAX_INPUTS);
            break;
        }
        if (want == 0)
            want = k;
        if (k != want) {
            rc = ncols ? sl_error_set(err, SL_EPARSE, "", "%s:%zu: %zu column%s, expected %zu "
                                      "(time_s,value%s)", name, line, k, k == 1 ? "" : "s",
                                      want, want > 2 ? ",…" : "")
                       : sl_error_set(err, SL_EPARSE, "", "%s:%zu: %zu columns where the file "
                                      "has %zu", name, line, k, want);
            break;
        }
        out->ncols = want - 1;
        size_t bad = 0; /* 1 + the first field that is not a number, 0: none */
        int numbers = 0;
        for (size_t j = 0; j < k; j++) {
            if (field_number(fb[j], fe[j], &x[j]) != 0)
                bad = bad ? bad : j + 1;
            else
                numbers++;
        }
        if (first && numbers == 0) { /* the header: its names of the value columns */
            first = 0;
            for (size_t j = 1; j < k; j++)
                snprintf(out->names[j - 1], sizeof out->names[j - 1], "%.*s",
                         (int)(fe[j] - fb[j]), fb[j]);
            continue;
        }
        first = 0;
        if (bad) {
            rc = sl_error_set(err, SL_EPARSE, "", "%s:%zu: column %zu: '%s' is not a number%s",
                              name, line, bad, shown(fb[bad - 1], fe[bad - 1], s),
                              bad == 1 ? " (time_s)" : " (value)");
        } else if (out->n && !(x[0] > out->t[out->n - 1])) {
            rc = sl_error_set(err, SL_EPARSE, "", "%s:%zu: column 1: time %.17g is not above "
                              "%.17g of line %zu (times must increase)", name, line, x[0],
                              out->t[out->n - 1], prev_line);
        } else if (out->n == SL_INPUT_MAX_POINTS) {
            rc = sl_error_set(err, SL_ELIMIT, "", "%s:%zu: more than %d points (the most a "
                              "request takes)", name, line, SL_INPUT_MAX_POINTS);
        } else if (append(out, &cap, x[0], x + 1) != 0) {
            rc = sl_error_set(err, SL_ENOMEM, "", "%s: out of memory", name);
        }
        prev_line = line;
    }
    if (rc == 0 && out->n == 0)
        rc = sl_error_set(err, SL_EPARSE, "", "%s: no points (lines of time_s,value)", name);
    if (rc != 0)
        cli_input_table_free(out);
    return rc;
}

void cli_input_table_free(cli_input_table *tab)
{
    free(tab->t);
    for (size_t j = 0; j < SL_MAX_INPUTS; j++)
        free(tab->v[j]);
    memset(tab, 0, sizeof *tab);
}
