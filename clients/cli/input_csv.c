/* input_csv.c — a two-column CSV input table (input_csv.h). */
#include "input_csv.h"

#include <math.h>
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

/* Appends a point, growing the arrays by doubling (bounded by SL_INPUT_MAX_POINTS). */
static int append(cli_input_table *tab, size_t *cap, double t, double v)
{
    if (tab->n == *cap) {
        size_t c = *cap ? *cap * 2 : 256;
        if (c > SL_INPUT_MAX_POINTS)
            c = SL_INPUT_MAX_POINTS;
        double *nt = realloc(tab->t, c * sizeof *nt);
        if (nt == NULL)
            return -1;
        tab->t = nt;
        double *nv = realloc(tab->v, c * sizeof *nv);
        if (nv == NULL)
            return -1;
        tab->v = nv;
        *cap = c;
    }
    tab->t[tab->n] = t;
    tab->v[tab->n] = v;
    tab->n++;
    return 0;
}

/* One line at a time: the comment cut off, blanks trimmed, then either skipped (blank), taken
 * as the header (the first such line, no field a number) or read as a point. */
int cli_input_csv_parse(const char *text, size_t len, const char *name, cli_input_table *out,
                        sl_error *err)
{
    memset(out, 0, sizeof *out);
    const char *p = text, *end = text + len;
    size_t line = 0, prev_line = 0, cap = 0;
    int first = 1, rc = 0;
    char s[40];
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
        size_t ncols = 1;
        const char *comma = NULL;
        for (const char *c = b; c < e; c++)
            if (*c == ',') {
                ncols++;
                comma = comma ? comma : c;
            }
        if (ncols != 2) {
            rc = sl_error_set(err, SL_EPARSE, "", "%s:%zu: %zu column%s, expected 2 (time_s,value)",
                              name, line, ncols, ncols == 1 ? "" : "s");
            break;
        }
        const char *b1 = b, *e1 = comma, *b2 = comma + 1, *e2 = e;
        trim(&b1, &e1);
        trim(&b2, &e2);
        double t = 0, v = 0;
        int bad1 = field_number(b1, e1, &t), bad2 = field_number(b2, e2, &v);
        if (first && bad1 && bad2) { /* the header */
            first = 0;
            continue;
        }
        first = 0;
        if (bad1 || bad2) {
            rc = sl_error_set(err, SL_EPARSE, "", "%s:%zu: column %d: '%s' is not a number%s",
                              name, line, bad1 ? 1 : 2,
                              bad1 ? shown(b1, e1, s) : shown(b2, e2, s),
                              bad1 ? " (time_s)" : " (value)");
        } else if (out->n && !(t > out->t[out->n - 1])) {
            rc = sl_error_set(err, SL_EPARSE, "", "%s:%zu: column 1: time %.17g is not above "
                              "%.17g of line %zu (times must increase)", name, line, t,
                              out->t[out->n - 1], prev_line);
        } else if (out->n == SL_INPUT_MAX_POINTS) {
            rc = sl_error_set(err, SL_ELIMIT, "", "%s:%zu: more than %d points (the most a "
                              "request takes)", name, line, SL_INPUT_MAX_POINTS);
        } else if (append(out, &cap, t, v) != 0) {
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
    free(tab->v);
    memset(tab, 0, sizeof *tab);
}
