/**
 * @file sock.h
 * @brief The socket publisher: the JSON lines of stdout, streamed to local clients.
 *
 * A unix stream socket (path configurable) and optionally a TCP listener on loopback.
 * Like gpsd, each client first receives a VERSION object, then every published line.
 * Clients may send commands, one per line (sockcmd.h: STATS, VERSION); the replies are
 * queued in the client's buffer like any line. A client that half-closes (shutdown of its
 * writing side) keeps receiving until it closes completely.
 *
 * Nothing here ever blocks: sockets are non-blocking, each client has a bounded output
 * buffer, and a client whose buffer would overflow (it stopped reading) is disconnected and
 * counted. Tracking never waits for a client.
 *
 * Event loop integration (poll()): trkd_sock_pollfds() fills pollfd entries,
 * trkd_sock_handle() takes the same array back after poll() returned. Single-threaded.
 */
#ifndef TRKD_SOCK_H
#define TRKD_SOCK_H

#include <poll.h>
#include <stddef.h>
#include <stdint.h>

#include "publog.h"
#include "trk/status.h"

#define TRKD_SOCK_DEFAULT_CLIENTS 16
#define TRKD_SOCK_DEFAULT_BUF 65536

/**
 * @brief Writes the STATS object (without newline) for a client's STATS command.
 * @param user trkd_sock_cfg_t::stats_user.
 * @param buf where to write.
 * @param cap its size.
 * @return the length written; 0 when it does not fit or there is nothing to say.
 */
typedef size_t (*trkd_sock_stats_fn)(void *user, char *buf, size_t cap);

typedef struct trkd_sock_cfg {
    const char *unix_path;       /**< unix socket path; NULL or "" for none. A stale socket file
                                 is replaced; a live one (another trackd) is an error. */
    const char *tcp_addr;        /**< TCP listen address; NULL = "127.0.0.1". Anything beyond
                                 loopback must be asked for explicitly. */
    int tcp_port;                /**< TCP port; -1 = no TCP listener; 0 = any free port (tests) */
    size_t max_clients;          /**< clients at once; 0 = TRKD_SOCK_DEFAULT_CLIENTS. Extra
                                 connections are accepted and closed at once. */
    size_t client_buf;           /**< output buffer per client [bytes]; 0 = TRKD_SOCK_DEFAULT_BUF */
    const char *release;         /**< release in the VERSION banner; NULL = this build's */
    trkd_pub_log_t log;          /**< where connects and drops are reported */
    trkd_sock_stats_fn stats_fn; /**< STATS replies; NULL: STATS gets an ERROR object */
    void *stats_user;
} trkd_sock_cfg_t;

typedef struct trkd_sock_stats {
    uint64_t accepted; /**< connections accepted (and given a banner) */
    uint64_t rejected; /**< connections closed at once because max_clients were connected */
    uint64_t dropped;  /**< clients disconnected because their buffer overflowed */
    uint64_t lines;    /**< lines published (to however many clients) */
    uint64_t commands; /**< client command lines answered */
    size_t clients;    /**< clients connected now */
} trkd_sock_stats_t;

typedef struct trkd_sock trkd_sock_t;

/**
 * @brief Create the listeners.
 * @param cfg the settings (strings are copied).
 * @param out receives the publisher.
 * @return TRK_OK; TRK_E_ARG on NULL, or neither unix_path nor tcp_port >= 0;
 *         TRK_E_CONFIG for a bad tcp_addr or a unix path that is too long; TRK_E_IO when a
 *         socket cannot be created or bound (in use, permission), logged with errno's text;
 *         TRK_E_NOMEM when memory runs out.
 */
trk_status_t trkd_sock_open(const trkd_sock_cfg_t *cfg, trkd_sock_t **out);

/**
 * @brief At shutdown: give the clients at most @p wait_ms to take what is buffered for them
 *        (a client that reads keeps every line up to the last; a stalled one costs the bound).
 * @param s the publisher; NULL is ignored.
 * @param wait_ms the bound.
 * @return bytes still undelivered when the time ran out (logged per client).
 */
size_t trkd_sock_drain_wait(trkd_sock_t *s, int wait_ms);

/**
 * @brief Disconnect all clients, close the listeners, remove the unix socket file.
 * @param s the publisher; NULL is ignored.
 */
void trkd_sock_close(trkd_sock_t *s);

/**
 * @brief Queue one line (a newline is appended) for every client, and write what the
 *        sockets take now. A client whose buffer cannot hold the line is dropped.
 * @param s the publisher.
 * @param line the JSON object without newline.
 * @param len its length.
 * @return TRK_OK (also when there are no clients); TRK_E_ARG on NULL.
 */
trk_status_t trkd_sock_send(trkd_sock_t *s, const char *line, size_t len);

/**
 * @brief The pollfd entries this publisher needs now (listeners, clients; POLLOUT only for
 *        clients with pending output).
 * @param s the publisher.
 * @param fds where to write entries; may be NULL when cap is 0.
 * @param cap entries available at fds; 2 + max_clients always suffice.
 * @return the number of entries wanted; if above cap, only cap were written.
 */
size_t trkd_sock_pollfds(const trkd_sock_t *s, struct pollfd *fds, size_t cap);

/**
 * @brief Act on poll() results: accept, read and discard client input, write pending
 *        output, close hung-up clients. Entries not belonging to this publisher are ignored.
 * @param s the publisher.
 * @param fds the array given to poll() (may hold other modules' entries).
 * @param n its length.
 */
void trkd_sock_handle(trkd_sock_t *s, const struct pollfd *fds, size_t n);

/**
 * @brief The TCP port actually bound (useful with tcp_port 0).
 * @param s the publisher.
 * @return the port; -1 when there is no TCP listener or s is NULL.
 */
int trkd_sock_tcp_port(const trkd_sock_t *s);

/**
 * @brief Counters.
 * @param s the publisher.
 * @param st receives them.
 * @return TRK_OK; TRK_E_ARG on NULL.
 */
trk_status_t trkd_sock_stats(const trkd_sock_t *s, trkd_sock_stats_t *st);

#endif /* TRKD_SOCK_H */
