/**
 * @file web.h
 * @brief The live map: a small HTTP server (libmicrohttpd) that serves the page of
 *        daemon/web/www, the site geometry as JSON, and the publishers' JSON lines as a
 *        Server-Sent Events stream (docs/trackd.md, "Live map").
 *
 * Endpoints: GET / (index.html), /app.js, /style.css, /site.json, /events (SSE), /stats
 * (the socket's STATS object). With a token set, the data (/site.json, /events, /stats) is
 * only given to a request that carries it, as the query argument `token=` (what the page and
 * EventSource can send) or `Authorization: Bearer`; others get 401. The page's three files
 * are the same for everyone and served without it.
 *
 * Threading: none of its own. libmicrohttpd runs in its external-polling epoll mode, so the
 * whole server is one descriptor in trackd's poll() set and every callback runs on the
 * daemon's thread, like the socket publisher: no locks, no queue between threads.
 *
 * Drop policy (the sink's, sink.h): each SSE client has a bounded buffer of whole events. An
 * event that does not fit (the browser stopped reading, the kernel's socket buffer is full)
 * is dropped for that client, counted, and logged at most every 10 s; the events already
 * buffered stay whole and in order, so a browser sees a gap, never half an event. A client
 * that takes nothing for 60 s is disconnected by the server's connection timeout (the page
 * reconnects by itself). Tracking never waits for a browser.
 */
#ifndef TRKD_WEB_H
#define TRKD_WEB_H

#include <poll.h>
#include <stddef.h>
#include <stdint.h>

#include "publog.h"
#include "sock.h"
#include "trk/status.h"

#define TRKD_WEB_DEFAULT_PORT 8080
#define TRKD_WEB_DEFAULT_CLIENTS 8
#define TRKD_WEB_MAX_CLIENTS 32
#define TRKD_WEB_DEFAULT_BUF 65536
#define TRKD_WEB_MIN_BUF 4096
/** Longest token [characters]. */
#define TRKD_WEB_TOKEN_MAX 128

typedef struct trkd_web_cfg {
    const char *addr;       /**< IPv4 listen address; NULL = "127.0.0.1" */
    int port;               /**< TCP port; 0 = any free port (tests; logged) */
    const char *token;      /**< access token; NULL or "" = none */
    const char *root;       /**< directory with index.html, app.js, style.css */
    size_t max_clients;     /**< SSE clients at once; 0 = TRKD_WEB_DEFAULT_CLIENTS; more get 503 */
    size_t client_buf;      /**< event buffer per SSE client [bytes]; 0 = TRKD_WEB_DEFAULT_BUF */
    const char *site_json;  /**< GET /site.json; NULL = 404 (no site loaded); copied */
    const uint32_t *ap_ids; /**< the site's AP ids, for the APS status events; copied */
    size_t n_aps;
    const char *release;         /**< in the VERSION banner; NULL = this build's */
    trkd_sock_stats_fn stats_fn; /**< GET /stats; NULL = 404 */
    void *stats_user;
    trkd_pub_log_t log;
} trkd_web_cfg_t;

typedef struct trkd_web_stats {
    uint64_t requests; /**< HTTP requests answered (any status) */
    uint64_t refused;  /**< of them, refused for a missing or wrong token (401) */
    uint64_t accepted; /**< SSE streams started */
    uint64_t rejected; /**< SSE streams refused because max_clients were connected (503) */
    uint64_t events;   /**< events published (to however many clients) */
    uint64_t dropped;  /**< event copies dropped because a client's buffer was full */
    size_t clients;    /**< SSE clients connected now */
} trkd_web_stats_t;

typedef struct trkd_web trkd_web_t;

/**
 * @brief Read the page's files, bind the listener and start the server.
 * @param cfg the settings (strings and arrays are copied).
 * @param out receives the server.
 * @return TRK_OK; TRK_E_ARG on NULL or a missing root; TRK_E_CONFIG for a bad address, port
 *         or token; TRK_E_IO when a page file cannot be read or the port cannot be bound
 *         (logged with the reason); TRK_E_NOMEM.
 */
trk_status_t trkd_web_open(const trkd_web_cfg_t *cfg, trkd_web_t **out);

/**
 * @brief At shutdown: give the browsers at most @p wait_ms to take what is buffered for them
 *        (a reading one gets every event up to the last; a stalled one costs the bound).
 * @param w the server; NULL is ignored.
 * @param wait_ms the bound.
 * @return bytes still undelivered when the time ran out.
 */
size_t trkd_web_drain_wait(trkd_web_t *w, int wait_ms);

/** @brief Disconnect every client and stop the server. @param w NULL is ignored. */
void trkd_web_close(trkd_web_t *w);

/**
 * @brief Queue one JSON object (no newline) as an SSE event for every client.
 * @param w the server.
 * @param json the object.
 * @param len its length.
 * @return TRK_OK (also without clients); TRK_E_ARG on NULL.
 */
trk_status_t trkd_web_send(trkd_web_t *w, const char *json, size_t len);

/**
 * @brief A frame from AP @p ap was heard at gateway time @p t_us. At most once per second of
 *        that time an APS event (every site AP with its last-heard time) goes to the clients.
 * @param w the server; @param ap the AP id (ids not in the site are ignored); @param t_us time.
 */
void trkd_web_ap_heard(trkd_web_t *w, uint32_t ap, int64_t t_us);

/** @brief Poll entries (one: the server's epoll descriptor). @return entries wanted. */
size_t trkd_web_pollfds(const trkd_web_t *w, struct pollfd *fds, size_t cap);

/** @brief Longest poll() wait before trkd_web_handle() must run [ms]. */
int trkd_web_timeout_ms(const trkd_web_t *w);

/** @brief Serve: accept, read requests, write responses, keep-alive comments. Entries of
 *         other modules are ignored; call after every poll() return. */
void trkd_web_handle(trkd_web_t *w, const struct pollfd *fds, size_t n);

/** @brief The TCP port bound (useful with port 0); -1 for NULL. */
int trkd_web_port(const trkd_web_t *w);

/** @brief Counters. @return TRK_OK; TRK_E_ARG on NULL. */
trk_status_t trkd_web_stats(const trkd_web_t *w, trkd_web_stats_t *st);

/**
 * @brief The page directory to serve when the config names none: next to the program
 *        (<exe>/../share/trackd/www, an installed tree or a package unpacked anywhere), else
 *        the source tree this program was built from, else the configured install path.
 * @param buf receives the directory; @param cap its size.
 * @return 0; -1 when none of them holds index.html.
 */
int trkd_web_find_root(char *buf, size_t cap);

#endif /* TRKD_WEB_H */
