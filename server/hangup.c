/* hangup.c — the hang-up watcher (hangup.h): a table of watched sockets under one lock, and a
 * thread polling a snapshot of it. The table is small (connections suspended right now), so
 * it is a plain array searched linearly. A socket closed and its number reused between the
 * snapshot and the check is harmless: a hit counts only if its ticket is still in the table,
 * and an entry leaves the table (unwatch) before its connection's socket is closed. */
#define _GNU_SOURCE /* POLLRDHUP */
#include <errno.h>
#include <poll.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "hangup.h"

typedef struct watch {
    unsigned long ticket;
    int fd;
    void (*fn)(void *);
    void *arg;
} watch;

struct srv_hangup {
    pthread_t thread;          /* constant */
    pthread_mutex_t lock;
    pthread_cond_t changed;    /* lock: signalled on watch, stop and when a callback ends */
    watch *w;                  /* lock */
    size_t n, cap;             /* lock */
    unsigned long next_ticket; /* lock */
    unsigned long running;     /* lock: ticket whose callback runs now, 0 if none */
    int stop;                  /* lock */
};

/* Removes entry i; lock held. */
static void drop_locked(srv_hangup *h, size_t i)
{
    h->w[i] = h->w[--h->n];
}

static void *watcher_main(void *arg)
{
    srv_hangup *h = arg;
    struct pollfd *fds = NULL;
    unsigned long *tickets = NULL;
    size_t fcap = 0;
    pthread_mutex_lock(&h->lock);
    while (!h->stop) {
        if (h->n == 0) {
            pthread_cond_wait(&h->changed, &h->lock);
            continue;
        }
        if (h->n > fcap) {
            size_t cap = h->n * 2;
            struct pollfd *nf = realloc(fds, cap * sizeof *nf);
            if (nf)
                fds = nf;
            unsigned long *nt = realloc(tickets, cap * sizeof *nt);
            if (nt)
                tickets = nt;
            if (nf == NULL || nt == NULL) { /* out of memory: try again later */
                pthread_mutex_unlock(&h->lock);
                poll(NULL, 0, SRV_HANGUP_POLL_MS);
                pthread_mutex_lock(&h->lock);
                continue;
            }
            fcap = cap;
        }
        size_t n = h->n;
        for (size_t i = 0; i < n; i++) {
            fds[i] = (struct pollfd){.fd = h->w[i].fd, .events = POLLRDHUP};
            tickets[i] = h->w[i].ticket;
        }
        pthread_mutex_unlock(&h->lock);
        int k = poll(fds, n, SRV_HANGUP_POLL_MS);
        if (k > 0) {
            /* POLLRDHUP/POLLHUP: the peer's side is closed for good. POLLNVAL: the socket
             * was closed meanwhile (its entry is gone or about to be): not a hang-up. */
            for (size_t i = 0; i < n; i++) {
                if (!(fds[i].revents & (POLLRDHUP | POLLHUP | POLLERR | POLLNVAL)))
                    continue;
                pthread_mutex_lock(&h->lock);
                for (size_t j = 0; j < h->n; j++)
                    if (h->w[j].ticket == tickets[i] && !(fds[i].revents & POLLNVAL)) {
                        watch hit = h->w[j];
                        drop_locked(h, j);
                        h->running = hit.ticket;
                        pthread_mutex_unlock(&h->lock);
                        hit.fn(hit.arg);
                        pthread_mutex_lock(&h->lock);
                        h->running = 0;
                        pthread_cond_broadcast(&h->changed);
                        break;
                    }
                pthread_mutex_unlock(&h->lock);
            }
        } else if (k < 0 && errno != EINTR) {
            poll(NULL, 0, SRV_HANGUP_POLL_MS);
        }
        pthread_mutex_lock(&h->lock);
    }
    pthread_mutex_unlock(&h->lock);
    free(fds);
    free(tickets);
    return NULL;
}

int srv_hangup_create(srv_hangup **out)
{
    *out = NULL;
    srv_hangup *h = calloc(1, sizeof *h);
    if (h == NULL)
        return -1;
    pthread_mutex_init(&h->lock, NULL);
    pthread_cond_init(&h->changed, NULL);
    h->next_ticket = 1;
    if (pthread_create(&h->thread, NULL, watcher_main, h) != 0) {
        pthread_cond_destroy(&h->changed);
        pthread_mutex_destroy(&h->lock);
        free(h);
        return -1;
    }
    *out = h;
    return 0;
}

void srv_hangup_destroy(srv_hangup *h)
{
    if (h == NULL)
        return;
    pthread_mutex_lock(&h->lock);
    h->stop = 1;
    pthread_cond_broadcast(&h->changed);
    pthread_mutex_unlock(&h->lock);
    pthread_join(h->thread, NULL);
    pthread_cond_destroy(&h->changed);
    pthread_mutex_destroy(&h->lock);
    free(h->w);
    free(h);
}

unsigned long srv_hangup_watch(srv_hangup *h, int fd, void (*fn)(void *), void *arg)
{
    if (h == NULL || fd < 0 || fn == NULL)
        return 0;
    unsigned long t = 0;
    pthread_mutex_lock(&h->lock);
    if (h->n == h->cap) {
        size_t cap = h->cap ? h->cap * 2 : 16;
        watch *nw = realloc(h->w, cap * sizeof *nw);
        if (nw == NULL) {
            pthread_mutex_unlock(&h->lock);
            return 0;
        }
        h->w = nw;
        h->cap = cap;
    }
    t = h->next_ticket++;
    h->w[h->n++] = (watch){.ticket = t, .fd = fd, .fn = fn, .arg = arg};
    pthread_cond_broadcast(&h->changed);
    pthread_mutex_unlock(&h->lock);
    return t;
}

void srv_hangup_unwatch(srv_hangup *h, unsigned long ticket)
{
    if (h == NULL || ticket == 0)
        return;
    pthread_mutex_lock(&h->lock);
    for (size_t i = 0; i < h->n; i++)
        if (h->w[i].ticket == ticket) {
            drop_locked(h, i);
            break;
        }
    while (h->running == ticket)
        pthread_cond_wait(&h->changed, &h->lock);
    pthread_mutex_unlock(&h->lock);
}
