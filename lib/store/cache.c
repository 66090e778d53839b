/* cache.c — the answer cache: a request's key and the exact bytes first answered for it.
 *
 * The key is SHA-256 (GNU Nettle) over four length-prefixed fields — model name, model
 * version, canonical parameters, canonical output options — so no two different requests
 * can share a key by concatenation ("ab"+"c" vs "a"+"bc") and a collision is not a practical
 * concern. The caller decides what is canonical (lib/run renders parameters with every
 * default filled in, in table order, numbers in shortest round-trip form). */
#include <errno.h>
#include <nettle/sha2.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "store_int.h"

static void field(struct sha256_ctx *h, const char *s)
{
    size_t n = s != NULL ? strlen(s) : 0;
    uint8_t len[8];
    for (int b = 0; b < 8; b++)
        len[b] = (uint8_t)((uint64_t)n >> (8 * b));
    sha256_update(h, sizeof len, len);
    sha256_update(h, n, (const uint8_t *)(s != NULL ? s : ""));
}

void sl_store_cache_key(const char *model, const char *model_version, const char *params_json,
                        const char *output_json, uint8_t key[SL_STORE_KEY_LEN])
{
    struct sha256_ctx h;
    sha256_init(&h);
    field(&h, model);
    field(&h, model_version);
    field(&h, params_json);
    field(&h, output_json);
    sha256_digest(&h, SL_STORE_KEY_LEN, key);
}

int sl_store_hash_file(const char *path, uint8_t out[SL_STORE_KEY_LEN], sl_error *err)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return sl_error_set(err, SL_EIO, "store", "store: cannot read %s: %s", path,
                            strerror(errno));
    struct sha256_ctx h;
    sha256_init(&h);
    uint8_t buf[65536];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, f)) > 0)
        sha256_update(&h, n, buf);
    int bad = ferror(f);
    fclose(f);
    if (bad)
        return sl_error_set(err, SL_EIO, "store", "store: error reading %s", path);
    sha256_digest(&h, SL_STORE_KEY_LEN, out);
    return 0;
}

static const char sql_get[] = "SELECT run_id, type, answer FROM cache WHERE key = ?1";

int sl_store_cache_get(sl_store *st, const uint8_t key[SL_STORE_KEY_LEN], sl_store_answer **out,
                       sl_error *err)
{
    *out = NULL;
    sl__conn *c;
    int rc = sl__read_begin(st, &c, err);
    if (rc != 0)
        return rc;
    sqlite3_stmt *s;
    if ((rc = sl__stmt(c, sql_get, &s, err)) == 0) {
        sqlite3_bind_blob(s, 1, key, SL_STORE_KEY_LEN, SQLITE_STATIC);
        int q = sqlite3_step(s);
        if (q == SQLITE_ROW) {
            const char *type = (const char *)sqlite3_column_text(s, 1);
            size_t tl = strlen(type ? type : "") + 1;
            size_t len = (size_t)sqlite3_column_bytes(s, 2);
            sl_store_answer *a = malloc(sizeof *a + tl + len + 1);
            if (a == NULL) {
                rc = sl_error_set(err, SL_ENOMEM, "store", "store: out of memory");
            } else {
                char *p = (char *)(a + 1);
                a->run_id = sqlite3_column_int64(s, 0);
                a->type = memcpy(p, type ? type : "", tl);
                a->len = len;
                a->bytes = (unsigned char *)p + tl;
                if (len > 0)
                    memcpy(p + tl, sqlite3_column_blob(s, 2), len);
                p[tl + len] = '\0';
                *out = a;
            }
        } else if (q == SQLITE_DONE) {
            rc = sl_error_set(err, SL_ENOTFOUND, "key", "store: not in the cache");
        } else {
            rc = sl__sqlerr(c->db, q, "reading the cache", err);
        }
    }
    sl__read_end(st, c);
    return rc;
}

void sl_store_answer_free(sl_store_answer *a) { free(a); }
