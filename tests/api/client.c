/* client.c — a small HTTP client for steerlabd's black-box tests and benches.
 *
 * It opens C concurrent streaming runs (POST /v1/runs with Accept: application/x-ndjson or
 * text/event-stream), decodes the chunked body, and checks every stream: the header comes
 * first and announces N frames; `frames` lines follow in order with seq equal to the frames
 * seen so far, each t[k] exactly (seq+k)/rate, each row as wide as the channel list; the last
 * line is the result; the frame count is exactly N (and the announced N equals the expected
 * count the caller passes, when it does). Client i asks for duration D + i*step so that
 * streams that crossed would disagree. One JSON line per client on stdout; exit status 0
 * only when every stream passed.
 *
 *   client [-p PORT] [-m MODEL] [-d DURATION] [-i STEP] [-r RATE] [-P PACE] [-b BODY] [-a ndjson|sse]
 *          [-c CLIENTS] [-k FRAMES] [-S SECONDS] [-t TIMEOUT]
 *   -P PACE   a paced run (output.pace): its wall time is its simulated time / PACE, so a
 *             run that must still be going when a test acts is long by construction
 *   -b BODY   raw request body instead of the one built from -m/-d/-r
 *   -k N      disconnect (RST) after N frames, then poll GET /v1/runs/{id} and report how
 *             long after the disconnect the run ended ("disconnect_to_end_ms")
 *   -S S      slow reader: a tiny receive buffer and no reading for S seconds first
 *   -x N      expected frame count for client 0 (checks the header's announcement)
 */
#include <arpa/inet.h>
#include <errno.h>
#include <math.h>
#include <netinet/in.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

#include <cjson/cJSON.h>

static int port = 8080;
static const char *model = "stability";
static double duration = 1, step = 0, rate = 0, pace = 0;
static const char *raw_body = NULL;
static int sse = 0;
static int kill_after = -1;
static double slow_s = 0;
static double timeout_s = 60;
static long expect0 = -1;

static void sleep_s(double s)
{
    struct timespec ts = {.tv_sec = (time_t)s, .tv_nsec = (long)((s - (double)(long)s) * 1e9)};
    nanosleep(&ts, NULL);
}

static double now_real(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

typedef struct conn {
    int fd;
    char buf[65536];
    size_t len, off;
} conn;

static int conn_open(conn *c, int small_rcvbuf)
{
    c->len = c->off = 0;
    c->fd = socket(AF_INET, SOCK_STREAM, 0);
    if (c->fd < 0)
        return -1;
    if (small_rcvbuf) {
        int sz = 4096;
        setsockopt(c->fd, SOL_SOCKET, SO_RCVBUF, &sz, sizeof sz);
    }
    struct timeval tv = {.tv_sec = (time_t)timeout_s,
                         .tv_usec = (suseconds_t)((timeout_s - (double)(long)timeout_s) * 1e6)};
    setsockopt(c->fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    struct sockaddr_in sa = {.sin_family = AF_INET, .sin_port = htons((uint16_t)port)};
    inet_pton(AF_INET, "127.0.0.1", &sa.sin_addr);
    if (connect(c->fd, (struct sockaddr *)&sa, sizeof sa) != 0) {
        close(c->fd);
        return -1;
    }
    return 0;
}

static void conn_reset(conn *c)
{
    struct linger lg = {.l_onoff = 1, .l_linger = 0};
    setsockopt(c->fd, SOL_SOCKET, SO_LINGER, &lg, sizeof lg);
    close(c->fd);
}

/* Next byte, or -1 at EOF/error/timeout. */
static int conn_getc(conn *c)
{
    if (c->off == c->len) {
        ssize_t n = recv(c->fd, c->buf, sizeof c->buf, 0);
        if (n <= 0)
            return -1;
        c->len = (size_t)n;
        c->off = 0;
    }
    return (unsigned char)c->buf[c->off++];
}

static int conn_line(conn *c, char *out, size_t n)
{
    size_t k = 0;
    int ch;
    while ((ch = conn_getc(c)) >= 0) {
        if (ch == '\n')
            break;
        if (k + 1 < n)
            out[k++] = (char)ch;
    }
    if (ch < 0 && k == 0)
        return -1;
    if (k && out[k - 1] == '\r')
        k--;
    out[k] = '\0';
    return (int)k;
}

static int send_all(int fd, const char *p, size_t n)
{
    while (n) {
        ssize_t w = send(fd, p, n, MSG_NOSIGNAL);
        if (w <= 0)
            return -1;
        p += w;
        n -= (size_t)w;
    }
    return 0;
}

/* Response head: status, chunked?, content length, X-Run-Id. */
typedef struct head {
    int status;
    int chunked;
    long length;
    char id[64];
} head;

static int read_head(conn *c, head *h)
{
    char line[2048];
    memset(h, 0, sizeof *h);
    h->length = -1;
    if (conn_line(c, line, sizeof line) < 0 || sscanf(line, "HTTP/1.%*d %d", &h->status) != 1)
        return -1;
    while (conn_line(c, line, sizeof line) > 0) {
        if (strncasecmp(line, "transfer-encoding:", 18) == 0 && strstr(line, "chunked"))
            h->chunked = 1;
        else if (strncasecmp(line, "content-length:", 15) == 0)
            h->length = strtol(line + 15, NULL, 10);
        else if (strncasecmp(line, "x-run-id:", 9) == 0)
            sscanf(line + 9, " %63s", h->id);
    }
    return 0;
}

/* A body reader that undoes chunked encoding. */
typedef struct body {
    conn *c;
    head *h;
    long left; /* bytes left in the current chunk (or the whole body) */
    int done;
} body;

static int body_getc(body *b)
{
    if (b->done)
        return -1;
    if (b->h->chunked) {
        if (b->left == 0) {
            char line[128];
            if (conn_line(b->c, line, sizeof line) == 0) /* CRLF after the previous chunk */
                if (conn_line(b->c, line, sizeof line) < 0)
                    return b->done = 1, -1;
            b->left = strtol(line, NULL, 16);
            if (b->left <= 0)
                return b->done = 1, -1;
        }
        b->left--;
        return conn_getc(b->c);
    }
    if (b->h->length >= 0) {
        if (b->left == 0)
            return b->done = 1, -1;
        b->left--;
    }
    return conn_getc(b->c);
}

/* One line of the body into a growing buffer; -1 at the end. */
static long body_line(body *b, char **buf, size_t *cap)
{
    size_t k = 0;
    int ch;
    while ((ch = body_getc(b)) >= 0 && ch != '\n') {
        if (k + 2 > *cap) {
            *cap = *cap ? *cap * 2 : 65536;
            *buf = realloc(*buf, *cap);
        }
        (*buf)[k++] = (char)ch;
    }
    if (ch < 0 && k == 0)
        return -1;
    if (*cap == 0) {
        *cap = 65536;
        *buf = malloc(*cap);
    }
    (*buf)[k] = '\0';
    return (long)k;
}

/* Simple request with a JSON body; returns the status, the body in *out (malloc'd). */
static int request(const char *method, const char *path, const char *accept, const char *json,
                   conn *c, head *h, int small)
{
    if (conn_open(c, small) != 0)
        return -1;
    char req[1024];
    size_t blen = json ? strlen(json) : 0;
    int n = snprintf(req, sizeof req,
                     "%s %s HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n"
                     "Accept: %s\r\nContent-Type: application/json\r\nContent-Length: %zu\r\n\r\n",
                     method, path, accept, blen);
    if (send_all(c->fd, req, (size_t)n) != 0 || (blen && send_all(c->fd, json, blen) != 0))
        return -1;
    if (slow_s > 0 && small)
        sleep_s(slow_s);
    if (read_head(c, h) != 0)
        return -1;
    return h->status;
}

static char *get_text(const char *path, int *status)
{
    conn c;
    head h;
    *status = request("GET", path, "application/json", NULL, &c, &h, 0);
    if (*status < 0)
        return NULL;
    body b = {.c = &c, .h = &h, .left = h.chunked ? 0 : h.length};
    size_t cap = 0, len = 0;
    char *out = NULL;
    int ch;
    while ((ch = body_getc(&b)) >= 0) {
        if (len + 2 > cap) {
            cap = cap ? cap * 2 : 4096;
            out = realloc(out, cap);
        }
        out[len++] = (char)ch;
    }
    if (out)
        out[len] = '\0';
    close(c.fd);
    return out;
}

typedef struct result {
    int index;
    int status;
    char id[64];
    long announced, frames, lines;
    int got_result, ok;
    double seconds;
    double disconnect_to_end_ms;
    char state[32];
    char error[256];
} result;

static void fail(result *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void fail(result *r, const char *fmt, ...)
{
    if (r->error[0] == '\0') {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(r->error, sizeof r->error, fmt, ap);
        va_end(ap);
    }
    r->ok = 0;
}

/* Checks one `frames` document against the stream so far. */
static void check_frames(result *r, const cJSON *doc, double hz, long nch)
{
    const cJSON *seq = cJSON_GetObjectItemCaseSensitive(doc, "seq");
    const cJSON *t = cJSON_GetObjectItemCaseSensitive(doc, "t");
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(doc, "values");
    if (!cJSON_IsNumber(seq) || !cJSON_IsArray(t) || !cJSON_IsArray(v))
        { fail(r, "frames line without seq/t/values (line %ld)", r->lines); return; }
    if ((long)seq->valuedouble != r->frames)
        { fail(r, "seq %ld where %ld frames were seen", (long)seq->valuedouble, r->frames); return; }
    int n = cJSON_GetArraySize(t);
    if (n != cJSON_GetArraySize(v))
        { fail(r, "t has %d entries, values %d", n, cJSON_GetArraySize(v)); return; }
    long k = 0;
    for (const cJSON *e = t->child, *row = v->child; e && row; e = e->next, row = row->next, k++) {
        double want = (double)(r->frames + k) / hz;
        if (!cJSON_IsNumber(e) || e->valuedouble != want)
            { fail(r, "frame %ld has a t that is not n/rate (line %ld)", r->frames + k,
                        r->lines); return; }
        if (cJSON_GetArraySize(row) != nch)
            { fail(r, "frame %ld has %d values", r->frames + k, cJSON_GetArraySize(row)); return; }
    }
    r->frames += n;
}

static void *client_main(void *arg)
{
    result *r = arg;
    r->ok = 1;
    char json[1024];
    if (raw_body)
        snprintf(json, sizeof json, "%s", raw_body);
    else {
        int n = snprintf(json, sizeof json, "{\"model\":\"%s\",\"output\":{\"duration_s\":%.17g",
                         model, duration + step * r->index);
        if (rate > 0)
            n += snprintf(json + n, sizeof json - (size_t)n, ",\"sample_rate_hz\":%.17g", rate);
        if (pace > 0)
            n += snprintf(json + n, sizeof json - (size_t)n, ",\"pace\":%.17g", pace);
        snprintf(json + n, sizeof json - (size_t)n, "}}");
    }
    conn c;
    head h;
    double t0 = now_real();
    r->status = request("POST", "/v1/runs", sse ? "text/event-stream" : "application/x-ndjson",
                        json, &c, &h, slow_s > 0);
    snprintf(r->id, sizeof r->id, "%s", h.id);
    if (r->status != 200) {
        fail(r, "status %d", r->status);
        if (r->status >= 0)
            close(c.fd);
        return NULL;
    }
    body b = {.c = &c, .h = &h, .left = h.chunked ? 0 : h.length};
    char *line = NULL;
    size_t cap = 0;
    double hz = 0;
    long nch = -1;
    char event[32] = "";
    long len;
    int killed = 0;
    while ((len = body_line(&b, &line, &cap)) >= 0) {
        const char *js = line;
        if (sse) {
            if (len == 0)
                continue; /* event separator */
            if (strncmp(line, "event: ", 7) == 0) {
                snprintf(event, sizeof event, "%s", line + 7);
                continue;
            }
            if (strncmp(line, "data: ", 6) != 0) {
                fail(r, "SSE line that is neither event nor data (line %ld)", r->lines);
                break;
            }
            js = line + 6;
        }
        r->lines++;
        cJSON *doc = cJSON_Parse(js);
        const cJSON *type = cJSON_GetObjectItemCaseSensitive(doc, "type");
        if (!cJSON_IsString(type)) {
            fail(r, "line %ld is not a typed JSON document", r->lines);
            cJSON_Delete(doc);
            break;
        }
        if (sse && strcmp(event, type->valuestring) != 0)
            fail(r, "SSE event name differs from the document type (line %ld)", r->lines);
        if (r->got_result)
            fail(r, "a line after the result (line %ld)", r->lines);
        if (strcmp(type->valuestring, "header") == 0) {
            if (r->lines != 1)
                fail(r, "header on line %ld", r->lines);
            r->announced = (long)cJSON_GetObjectItemCaseSensitive(doc, "frames")->valuedouble;
            hz = cJSON_GetObjectItemCaseSensitive(doc, "sample_rate_hz")->valuedouble;
            nch = cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(doc, "channels"));
        } else if (strcmp(type->valuestring, "frames") == 0) {
            if (hz <= 0)
                fail(r, "frames before the header (line %ld)", r->lines);
            else
                check_frames(r, doc, hz, nch);
        } else if (strcmp(type->valuestring, "result") == 0) {
            r->got_result = 1;
        } else if (strcmp(type->valuestring, "error") == 0) {
            const cJSON *e = cJSON_GetObjectItemCaseSensitive(doc, "error");
            const cJSON *m = cJSON_GetObjectItemCaseSensitive(e, "message");
            if (r->error[0] == '\0')
                snprintf(r->error, sizeof r->error, "error line: %s",
                         cJSON_IsString(m) ? m->valuestring : "?");
            r->ok = 0;
            r->got_result = 1;
        }
        cJSON_Delete(doc);
        if (kill_after >= 0 && r->frames >= kill_after) {
            killed = 1;
            break;
        }
    }
    free(line);
    r->seconds = now_real() - t0;
    if (killed) {
        double closed = now_real();
        conn_reset(&c);
        char path[128];
        snprintf(path, sizeof path, "/v1/runs/%s", r->id);
        for (int i = 0; i < 2000; i++) { /* at most 10 s */
            int st;
            char *txt = get_text(path, &st);
            cJSON *doc = txt ? cJSON_Parse(txt) : NULL;
            const cJSON *state = cJSON_GetObjectItemCaseSensitive(doc, "state");
            const cJSON *fin = cJSON_GetObjectItemCaseSensitive(doc, "finished_s");
            if (cJSON_IsString(state) && cJSON_IsNumber(fin)) {
                snprintf(r->state, sizeof r->state, "%s", state->valuestring);
                r->disconnect_to_end_ms = (fin->valuedouble - closed) * 1e3;
                cJSON_Delete(doc);
                free(txt);
                break;
            }
            cJSON_Delete(doc);
            free(txt);
            sleep_s(0.005);
        }
        r->ok = strcmp(r->state, "canceled") == 0;
        if (!r->ok)
            fail(r, "run did not end canceled after the disconnect");
        return NULL;
    }
    close(c.fd);
    if (!r->got_result)
        fail(r, "stream ended without a result line after %ld frames", r->frames);
    if (r->frames != r->announced)
        fail(r, "%ld frames where the header announced %ld", r->frames, r->announced);
    if (r->index == 0 && expect0 >= 0 && r->announced != expect0)
        fail(r, "header announced %ld frames, expected %ld", r->announced, expect0);
    return NULL;
}

int main(int argc, char **argv)
{
    int clients = 1, opt;
    while ((opt = getopt(argc, argv, "p:m:d:i:r:P:b:a:c:k:S:t:x:")) != -1) {
        switch (opt) {
        case 'p': port = atoi(optarg); break;
        case 'm': model = optarg; break;
        case 'd': duration = atof(optarg); break;
        case 'i': step = atof(optarg); break;
        case 'r': rate = atof(optarg); break;
        case 'P': pace = atof(optarg); break;
        case 'b': raw_body = optarg; break;
        case 'a': sse = strcmp(optarg, "sse") == 0; break;
        case 'c': clients = atoi(optarg); break;
        case 'k': kill_after = atoi(optarg); break;
        case 'S': slow_s = atof(optarg); break;
        case 't': timeout_s = atof(optarg); break;
        case 'x': expect0 = atol(optarg); break;
        default:
            fprintf(stderr, "usage: see the comment at the top of tests/api/client.c\n");
            return 2;
        }
    }
    if (clients < 1 || clients > 1000)
        return 2;
    result *res = calloc((size_t)clients, sizeof *res);
    pthread_t *th = calloc((size_t)clients, sizeof *th);
    double t0 = now_real();
    for (int i = 0; i < clients; i++) {
        res[i].index = i;
        pthread_create(&th[i], NULL, client_main, &res[i]);
    }
    int all_ok = 1;
    long total = 0;
    for (int i = 0; i < clients; i++) {
        pthread_join(th[i], NULL);
        result *r = &res[i];
        all_ok &= r->ok;
        total += r->frames;
        char q[300];
        size_t j = 0;
        for (const char *p = r->error; *p && j + 2 < sizeof q; p++) {
            if (*p == '"' || *p == '\\')
                q[j++] = '\\';
            q[j++] = *p;
        }
        q[j] = '\0';
        printf("{\"client\":%d,\"status\":%d,\"id\":\"%s\",\"announced\":%ld,\"frames\":%ld,"
               "\"lines\":%ld,\"result\":%s,\"seconds\":%.6f,\"ok\":%s", i, r->status, r->id,
               r->announced, r->frames, r->lines, r->got_result ? "true" : "false", r->seconds,
               r->ok ? "true" : "false");
        if (kill_after >= 0)
            printf(",\"state\":\"%s\",\"disconnect_to_end_ms\":%.3f", r->state,
                   r->disconnect_to_end_ms);
        printf(",\"error\":\"%s\"}\n", q);
    }
    double wall = now_real() - t0;
    fprintf(stderr, "client: %d streams, %ld frames in %.3f s (%.0f frames/s), %s\n", clients,
            total, wall, wall > 0 ? (double)total / wall : 0.0, all_ok ? "all ok" : "FAILED");
    free(res);
    free(th);
    return all_ok ? 0 : 1;
}
