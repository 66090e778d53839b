/* conns.c — the connection table (conns.h): request deadlines cut by a reaper thread,
 * per-address limits for remote clients, a reserve that evicts the slowest arriving request.
 *
 * A connection is cut with shutdown(2) on its socket, from whichever thread: libmicrohttpd's
 * thread then reads end-of-file and closes it the ordinary way (its completion callbacks
 * run, the record is closed here before MHD closes the descriptor — the descriptor cannot
 * be reused by another connection while the record still names it, because both the cut
 * and srv_conns_close take the table's lock). */
#include "conns.h"

#include <netinet/in.h>
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "srv.h"

struct srv_conn {
    int fd;                        /* constant */
    struct sockaddr_storage addr;  /* constant */
    int loopback;                  /* constant: the address names no client */
    int reserved;                  /* constant: accepted into the reserve */
    double deadline;               /* lock: whole request by then; 0 while answered */
    int cut;                       /* lock: shut down, waiting for MHD to close it */
    srv_conn *prev, *next;         /* lock */
};

struct srv_conns {
    size_t max_total, max_per_addr; /* constant */
    double timeout_s;              /* constant */
    pthread_mutex_t lock;
    pthread_cond_t wake;           /* lock: signalled to stop the reaper */
    int stop;                      /* lock */
    pthread_t reaper;              /* constant */
    srv_conn *head;                /* lock: open connections */
    size_t nopen, ncut;            /* lock: open; of those, cut and not closed yet */
    unsigned long long timed_out, evicted; /* lock */
};

static double mono_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static int is_loopback(const struct sockaddr *a)
{
    if (a->sa_family == AF_INET) {
        uint32_t ip = ntohl(((const struct sockaddr_in *)a)->sin_addr.s_addr);
        return (ip >> 24) == 127;
    }
    if (a->sa_family == AF_INET6) {
        const struct in6_addr *ip = &((const struct sockaddr_in6 *)a)->sin6_addr;
        if (IN6_IS_ADDR_LOOPBACK(ip))
            return 1;
        return IN6_IS_ADDR_V4MAPPED(ip) && ip->s6_addr[12] == 127;
    }
    return 1; /* a Unix socket: local */
}

static int same_host(const struct sockaddr *a, const struct sockaddr *b)
{
    if (a->sa_family != b->sa_family)
        return 0;
    if (a->sa_family == AF_INET)
        return ((const struct sockaddr_in *)a)->sin_addr.s_addr ==
               ((const struct sockaddr_in *)b)->sin_addr.s_addr;
    if (a->sa_family == AF_INET6)
        return memcmp(&((const struct sockaddr_in6 *)a)->sin6_addr,
                      &((const struct sockaddr_in6 *)b)->sin6_addr, sizeof(struct in6_addr)) == 0;
    return 0;
}

static void cut_locked(srv_conns *t, srv_conn *c)
{
    c->cut = 1;
    c->deadline = 0;
    t->ncut++;
    shutdown(c->fd, SHUT_RDWR);
}

/* Every 100 ms: cuts the connections whose request missed its deadline. */
static void *reaper_main(void *arg)
{
    srv_conns *t = arg;
    pthread_mutex_lock(&t->lock);
    while (!t->stop) {
        struct timespec until;
        clock_gettime(CLOCK_MONOTONIC, &until);
        until.tv_nsec += 100000000L;
        if (until.tv_nsec >= 1000000000L) {
            until.tv_sec++;
            until.tv_nsec -= 1000000000L;
        }
        pthread_cond_timedwait(&t->wake, &t->lock, &until);
        double now = mono_now();
        size_t n = 0;
        for (srv_conn *c = t->head; c; c = c->next)
            if (!c->cut && c->deadline > 0 && c->deadline < now) {
                cut_locked(t, c);
                t->timed_out++;
                n++;
            }
        if (n) {
            pthread_mutex_unlock(&t->lock); /* the logger takes its own lock */
            srv_log(SRV_LOG_INFO, "connections_cut", "reason=request_timeout count=%zu "
                    "timeout_s=%g", n, t->timeout_s);
            pthread_mutex_lock(&t->lock);
        }
    }
    pthread_mutex_unlock(&t->lock);
    return NULL;
}

srv_conns *srv_conns_create(size_t max_total, size_t max_per_addr, double request_timeout_s)
{
    srv_conns *t = calloc(1, sizeof *t);
    if (t == NULL)
        return NULL;
    t->max_total = max_total;
    t->max_per_addr = max_per_addr;
    t->timeout_s = request_timeout_s;
    pthread_condattr_t ca;
    pthread_condattr_init(&ca);
    pthread_condattr_setclock(&ca, CLOCK_MONOTONIC);
    pthread_cond_init(&t->wake, &ca);
    pthread_condattr_destroy(&ca);
    pthread_mutex_init(&t->lock, NULL);
    if (pthread_create(&t->reaper, NULL, reaper_main, t) != 0)
        goto err_thread;
    return t;
err_thread:
    pthread_cond_destroy(&t->wake);
    pthread_mutex_destroy(&t->lock);
    free(t);
    return NULL;
}

void srv_conns_destroy(srv_conns *t)
{
    if (t == NULL)
        return;
    pthread_mutex_lock(&t->lock);
    t->stop = 1;
    pthread_cond_signal(&t->wake);
    pthread_mutex_unlock(&t->lock);
    pthread_join(t->reaper, NULL);
    while (t->head) { /* none after MHD_stop_daemon; freed anyway */
        srv_conn *c = t->head;
        t->head = c->next;
        free(c);
    }
    pthread_cond_destroy(&t->wake);
    pthread_mutex_destroy(&t->lock);
    free(t);
}

int srv_conns_admit(srv_conns *t, const struct sockaddr *addr, size_t addrlen)
{
    (void)addrlen;
    int ok = 1;
    pthread_mutex_lock(&t->lock);
    if (t->nopen >= t->max_total + SRV_CONNS_RESERVE)
        ok = 0;
    if (ok && !is_loopback(addr)) {
        size_t same = 0;
        for (srv_conn *c = t->head; c; c = c->next)
            if (!c->cut && same_host((const struct sockaddr *)&c->addr, addr))
                same++;
        ok = same < t->max_per_addr;
    }
    pthread_mutex_unlock(&t->lock);
    return ok ? 0 : -1;
}

srv_conn *srv_conns_open(srv_conns *t, int fd, const struct sockaddr *addr, size_t addrlen)
{
    srv_conn *c = calloc(1, sizeof *c);
    if (c == NULL)
        return NULL;
    c->fd = fd;
    if (addr && addrlen <= sizeof c->addr)
        memcpy(&c->addr, addr, addrlen);
    c->loopback = addr ? is_loopback(addr) : 1;
    pthread_mutex_lock(&t->lock);
    c->deadline = mono_now() + t->timeout_s;
    if (t->nopen - t->ncut >= t->max_total) {
        /* Over the table: the oldest connection whose request is still arriving goes. */
        srv_conn *victim = NULL;
        for (srv_conn *o = t->head; o; o = o->next)
            if (!o->cut && o->deadline > 0 && (victim == NULL || o->deadline < victim->deadline))
                victim = o;
        if (victim) {
            cut_locked(t, victim);
            t->evicted++;
        } else {
            c->reserved = 1;
        }
    }
    c->next = t->head;
    if (t->head)
        t->head->prev = c;
    t->head = c;
    t->nopen++;
    pthread_mutex_unlock(&t->lock);
    return c;
}

void srv_conns_close(srv_conns *t, srv_conn *c)
{
    if (c == NULL)
        return;
    pthread_mutex_lock(&t->lock);
    if (c->prev)
        c->prev->next = c->next;
    else
        t->head = c->next;
    if (c->next)
        c->next->prev = c->prev;
    t->nopen--;
    if (c->cut)
        t->ncut--;
    pthread_mutex_unlock(&t->lock);
    free(c);
}

void srv_conns_received(srv_conns *t, srv_conn *c)
{
    if (c == NULL)
        return;
    pthread_mutex_lock(&t->lock);
    c->deadline = 0;
    pthread_mutex_unlock(&t->lock);
}

void srv_conns_answered(srv_conns *t, srv_conn *c)
{
    if (c == NULL)
        return;
    pthread_mutex_lock(&t->lock);
    if (!c->cut)
        c->deadline = mono_now() + t->timeout_s;
    pthread_mutex_unlock(&t->lock);
}

int srv_conns_reserved(srv_conns *t, const srv_conn *c)
{
    (void)t;
    return c ? c->reserved : 0; /* constant */
}

void srv_conns_counts(srv_conns *t, size_t *open, unsigned long long *timed_out,
                      unsigned long long *evicted)
{
    pthread_mutex_lock(&t->lock);
    *open = t->nopen;
    *timed_out = t->timed_out;
    *evicted = t->evicted;
    pthread_mutex_unlock(&t->lock);
}
