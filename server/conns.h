/* conns.h — private: the connection table behind libmicrohttpd's (http.c feeds it from MHD's
 * accept-policy and connection-notify callbacks). It knows sockets and addresses, not MHD.
 *
 * Why our own table: libmicrohttpd counts connections per IP address and times out only
 * idle ones, so on loopback (every client is 127.0.0.1) 128 trickling clients, each sending a
 * byte before the idle timeout, lock every other client out. Here:
 *   - a request must arrive whole (headers and body) within request_timeout_s of the
 *     connection's start or of its previous response; a reaper thread shuts down the socket
 *     of one that did not (MHD then closes it): a trickling client is cut however it paces;
 *   - the per-address limit applies to remote addresses only; on loopback the address names
 *     no client, so each connection is its own identity, bounded by the request deadline;
 *   - the table holds max_total connections plus a small reserve. A connection accepted into
 *     the reserve first evicts the oldest connection whose request is still arriving (a
 *     complete request arrives in well under a millisecond on loopback, so the oldest one is
 *     the slowest); if none can go, it stays in the reserve, where only GET /healthz is
 *     served (others get 503), so a health probe is answered even when the table is full.
 * Thread-safe: one mutex; every call is short. */
#ifndef SRV_CONNS_H
#define SRV_CONNS_H

#include <stddef.h>
#include <sys/socket.h>

typedef struct srv_conns srv_conns;
typedef struct srv_conn srv_conn;

/* Connections the table may hold beyond max_total (the reserve), at most. */
#define SRV_CONNS_RESERVE 16

/* Starts the reaper. max_per_addr: connections per remote (non-loopback) address. Returns
 * NULL on failure. */
srv_conns *srv_conns_create(size_t max_total, size_t max_per_addr, double request_timeout_s);
/* Stops the reaper; the table must be empty (MHD stopped). NULL is a no-op. */
void srv_conns_destroy(srv_conns *t);
/* Accept policy: 0 to accept a connection from addr, -1 to refuse it (address over its
 * limit, or the table and its reserve full). */
int srv_conns_admit(srv_conns *t, const struct sockaddr *addr, size_t addrlen);
/* A connection accepted on fd; returns its record (NULL: out of memory, the connection is
 * then not guarded). Evicts the oldest arriving request when the table is over max_total. */
srv_conn *srv_conns_open(srv_conns *t, int fd, const struct sockaddr *addr, size_t addrlen);
/* The connection closed (before MHD closes its socket). NULL is a no-op. */
void srv_conns_close(srv_conns *t, srv_conn *c);
/* Its request has arrived whole: no deadline while it is answered (streams may be long). */
void srv_conns_received(srv_conns *t, srv_conn *c);
/* Its response is done: the next request on the connection has request_timeout_s. */
void srv_conns_answered(srv_conns *t, srv_conn *c);
/* 1 when c was accepted into the reserve (serve it /healthz only). */
int srv_conns_reserved(srv_conns *t, const srv_conn *c);
/* Connections cut so far: for missing their deadline, and evicted for a newer one. */
void srv_conns_counts(srv_conns *t, size_t *open, unsigned long long *timed_out,
                      unsigned long long *evicted);

#endif
