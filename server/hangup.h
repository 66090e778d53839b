/* hangup.h — private: notices promptly that a client left a connection nobody is writing to
 * (a POST waiting for its run, a stream between frames).
 *
 * libmicrohttpd does not poll a suspended connection, so a client that closes it is noticed
 * only when the daemon next writes — for a slow or paced run, seconds or minutes later, the
 * run computing for nobody all that time (issue 15, finding 9). The watcher is one thread that
 * poll()s the sockets of watched connections for POLLRDHUP/POLLHUP/POLLERR every
 * SRV_HANGUP_POLL_MS and calls the watch's callback once when the peer has gone. A client that
 * half-closes its side (shutdown(SHUT_WR)) after its request counts as gone. */
#ifndef SRV_HANGUP_H
#define SRV_HANGUP_H

#define SRV_HANGUP_POLL_MS 50

typedef struct srv_hangup srv_hangup;

/* Starts the watcher thread. Returns 0 or -1. */
int srv_hangup_create(srv_hangup **out);
/* Stops and joins the thread; NULL is a no-op. No callback runs after it returns. */
void srv_hangup_destroy(srv_hangup *h);

/* Watches fd: fn(arg) runs once on the watcher thread when its peer has gone (it must not
 * call srv_hangup_unwatch nor block). Returns a ticket (> 0), or 0 when it cannot watch
 * (h NULL, fd < 0, out of memory). */
unsigned long srv_hangup_watch(srv_hangup *h, int fd, void (*fn)(void *), void *arg);
/* Stops watching (ticket 0: no-op). When it returns the callback is not running and will
 * not run, so arg may be freed. */
void srv_hangup_unwatch(srv_hangup *h, unsigned long ticket);

#endif
