/* retain.c — retention: limits by count, age and bytes, oldest first, finished items only. */
#include <math.h>
#include <stdlib.h>

#include "store_int.h"

#define FINAL "state IN ('done','failed','canceled','interrupted')"

static const char sql_age_runs[] = "DELETE FROM runs WHERE " FINAL " AND created < ?1";
static const char sql_age_sweeps[] = "DELETE FROM sweeps WHERE " FINAL " AND created < ?1";
static const char sql_count_runs[] =
    "DELETE FROM runs WHERE id IN (SELECT id FROM runs WHERE " FINAL
    " ORDER BY created, id LIMIT max(0, (SELECT count(*) FROM runs) - ?1))";
static const char sql_count_sweeps[] =
    "DELETE FROM sweeps WHERE id IN (SELECT id FROM sweeps WHERE " FINAL
    " ORDER BY created, id LIMIT max(0, (SELECT count(*) FROM sweeps) - ?1))";
static const char sql_total[] =
    "SELECT (SELECT coalesce(sum(bytes),0) FROM runs) + (SELECT coalesce(sum(bytes),0) FROM "
    "sweeps)";
static const char sql_oldest[] =
    "SELECT 0, id, bytes, created FROM runs WHERE " FINAL
    " UNION ALL SELECT 1, id, bytes, created FROM sweeps WHERE " FINAL " ORDER BY 4, 2";
static const char sql_del_run[] = "DELETE FROM runs WHERE id = ?1";
static const char sql_del_sweep[] = "DELETE FROM sweeps WHERE id = ?1";

static int run_delete(sl__conn *c, const char *sql, int is_int, int64_t i, double r,
                      size_t *removed, sl_error *err)
{
    sqlite3_stmt *s;
    int rc = sl__stmt(c, sql, &s, err);
    if (rc != 0)
        return rc;
    if (is_int)
        sqlite3_bind_int64(s, 1, i);
    else
        sqlite3_bind_double(s, 1, r);
    if ((rc = sqlite3_step(s)) != SQLITE_DONE)
        return sl__sqlerr(c->db, rc, "applying retention", err);
    *removed += (size_t)sqlite3_changes(c->db);
    return 0;
}

/* Oldest finished items go until the total is within max_bytes. The victims are collected
 * first and deleted after the scan ends, so no statement reads a table it is changing. */
static int trim_bytes(sl__conn *c, int64_t max_bytes, size_t *removed, sl_error *err)
{
    sqlite3_stmt *s;
    int rc = sl__stmt(c, sql_total, &s, err);
    if (rc != 0)
        return rc;
    if ((rc = sqlite3_step(s)) != SQLITE_ROW)
        return sl__sqlerr(c->db, rc, "applying retention", err);
    int64_t excess = sqlite3_column_int64(s, 0) - max_bytes;
    sqlite3_reset(s);
    if (excess <= 0)
        return 0;
    struct victim {
        int kind;
        int64_t id;
    } *v = NULL;
    size_t n = 0, cap = 0;
    if ((rc = sl__stmt(c, sql_oldest, &s, err)) != 0)
        return rc;
    int q;
    while (excess > 0 && (q = sqlite3_step(s)) == SQLITE_ROW) {
        if (n == cap) {
            cap = cap ? 2 * cap : 64;
            struct victim *nv = realloc(v, cap * sizeof *v);
            if (nv == NULL) {
                free(v);
                return sl_error_set(err, SL_ENOMEM, "store", "store: out of memory");
            }
            v = nv;
        }
        v[n].kind = sqlite3_column_int(s, 0);
        v[n].id = sqlite3_column_int64(s, 1);
        excess -= sqlite3_column_int64(s, 2);
        n++;
    }
    sqlite3_reset(s);
    for (size_t k = 0; k < n && rc == 0; k++)
        rc = run_delete(c, v[k].kind == 0 ? sql_del_run : sql_del_sweep, 1, v[k].id, 0, removed,
                        err);
    free(v);
    return rc;
}

typedef struct retain_arg {
    const sl_store_limits *lim;
    size_t gone;
} retain_arg;

static int retain(sl_store *st, void *arg, sl_error *err)
{
    retain_arg *ra = arg;
    const sl_store_limits *lim = ra->lim;
    size_t gone = 0;
    sl__conn *c;
    int rc = sl__write_begin(st, &c, err);
    if (rc != 0)
        return rc;
    if (lim->max_age_s > 0) {
        double before = lim->now_s - lim->max_age_s;
        rc = run_delete(c, sql_age_runs, 0, 0, before, &gone, err);
        if (rc == 0)
            rc = run_delete(c, sql_age_sweeps, 0, 0, before, &gone, err);
    }
    if (rc == 0 && lim->max_runs > 0)
        rc = run_delete(c, sql_count_runs, 1, lim->max_runs, 0, &gone, err);
    if (rc == 0 && lim->max_sweeps > 0)
        rc = run_delete(c, sql_count_sweeps, 1, lim->max_sweeps, 0, &gone, err);
    if (rc == 0 && lim->max_bytes > 0)
        rc = trim_bytes(c, lim->max_bytes, &gone, err);
    rc = sl__write_end(st, c, rc, err);
    if (rc == 0 && gone > 0) { /* hand freed pages back to the file system (best effort) */
        pthread_mutex_lock(&st->wlock);
        sqlite3_exec(c->db, "PRAGMA incremental_vacuum", NULL, NULL, NULL);
        pthread_mutex_unlock(&st->wlock);
    }
    ra->gone = rc == 0 ? gone : 0;
    return rc;
}

int sl_store_retain(sl_store *st, const sl_store_limits *lim, size_t *removed, sl_error *err)
{
    retain_arg ra = {.lim = lim};
    int rc = sl__deleting(st, retain, &ra, err);
    if (removed != NULL)
        *removed = rc == 0 ? ra.gone : 0;
    return rc;
}
