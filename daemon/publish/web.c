/* The live map's HTTP server: see web.h. libmicrohttpd parses HTTP; this file routes, checks
 * the token and feeds the SSE clients. */
#include "web.h"

#include <arpa/inet.h>
#include <errno.h>
#include <inttypes.h>
#include <limits.h>
#include <microhttpd.h>
#include <netinet/in.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>

#include "json.h"
#include "webaps.h"
#include "webpage.h"
#include "websse.h"

#ifndef TRKD_RELEASE
#define TRKD_RELEASE "unknown"
#endif

#define KEEPALIVE_MS 15000
#define DROP_LOG_MS 10000
#define IDLE_TIMEOUT_S 60

typedef struct web_client {
    trkd_web_t *w;
    struct MHD_Connection *conn; /* NULL: free slot */
    int suspended;
    trkd_websse_t out;
} web_client_t;

struct trkd_web {
    struct MHD_Daemon *d;
    int epoll_fd, port, closing;
    char token[TRKD_WEB_TOKEN_MAX + 1];
    trkd_webpage_t page;
    char *site_json;
    size_t site_len;
    char banner[TRKD_JSON_MAX];
    size_t banner_len;
    trkd_webaps_t aps;
    size_t max_clients, client_buf;
    web_client_t *clients;
    int64_t keepalive_ms;
    uint64_t drops_unlogged;
    int64_t drop_logged_ms;
    trkd_sock_stats_fn stats_fn;
    void *stats_user;
    trkd_web_stats_t st;
    trkd_pub_log_t log;
};

static int64_t prv_mono_ms(void)
{
    struct timespec ts;

    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000 + ts.tv_nsec / 1000000;
}

static void prv_mhd_log(void *cls, const char *fmt, va_list ap)
{
    trkd_web_t *w = cls;
    char msg[512];
    size_t n;

    vsnprintf(msg, sizeof msg, fmt, ap);
    n = strlen(msg);
    while (n > 0 && (msg[n - 1] == '\n' || msg[n - 1] == '\r'))
        msg[--n] = '\0';
    trkd_pub_logf(&w->log, TRKD_LOG_WARN, "web: %s", msg);
}

/* Equal without a timing signal about where they differ. */
static int prv_token_eq(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b), i;
    unsigned char d = (unsigned char)(la != lb);

    for (i = 0; i < la; i++)
        d |= (unsigned char)(a[i] ^ b[i < lb ? i : 0]);
    return d == 0;
}

static int prv_authorized(const trkd_web_t *w, struct MHD_Connection *c)
{
    const char *q, *h;

    if (w->token[0] == '\0')
        return 1;
    q = MHD_lookup_connection_value(c, MHD_GET_ARGUMENT_KIND, "token");
    if (q != NULL && prv_token_eq(q, w->token))
        return 1;
    h = MHD_lookup_connection_value(c, MHD_HEADER_KIND, MHD_HTTP_HEADER_AUTHORIZATION);
    return h != NULL && strncmp(h, "Bearer ", 7) == 0 && prv_token_eq(h + 7, w->token);
}

static enum MHD_Result prv_reply(struct MHD_Connection *c, unsigned status, const char *type,
                                 const void *data, size_t len, enum MHD_ResponseMemoryMode mode)
{
    struct MHD_Response *r = MHD_create_response_from_buffer(len, (void *)(uintptr_t)data, mode);
    enum MHD_Result ok;

    if (r == NULL)
        return MHD_NO;
    MHD_add_response_header(r, MHD_HTTP_HEADER_CONTENT_TYPE, type);
    MHD_add_response_header(r, MHD_HTTP_HEADER_CACHE_CONTROL, "no-store");
    if (status == MHD_HTTP_UNAUTHORIZED)
        MHD_add_response_header(r, MHD_HTTP_HEADER_WWW_AUTHENTICATE, "Bearer realm=\"trackd\"");
    ok = MHD_queue_response(c, status, r);
    MHD_destroy_response(r);
    return ok;
}

static enum MHD_Result prv_text(struct MHD_Connection *c, unsigned status, const char *msg)
{
    return prv_reply(c, status, "text/plain; charset=utf-8", msg, strlen(msg), MHD_RESPMEM_PERSISTENT);
}

/* The browser's socket takes bytes: hand it what is buffered, or park the connection until
 * the next event (returning 0 without suspending would make the server spin). */
static ssize_t prv_sse_read(void *cls, uint64_t pos, char *buf, size_t max)
{
    web_client_t *cl = cls;
    size_t n;

    (void)pos;
    if (cl->w->closing)
        return MHD_CONTENT_READER_END_OF_STREAM;
    n = trkd_websse_take(&cl->out, buf, max);
    if (n > 0)
        return (ssize_t)n;
    MHD_suspend_connection(cl->conn);
    cl->suspended = 1;
    return 0;
}

/* The server is done with the stream (browser gone, timeout, shutdown). */
static void prv_sse_free(void *cls)
{
    web_client_t *cl = cls;
    trkd_web_t *w = cl->w;

    trkd_pub_logf(&w->log, TRKD_LOG_INFO,
                  "web: event stream closed (%" PRIu64 " events, %" PRIu64 " dropped)", cl->out.events,
                  cl->out.dropped);
    trkd_websse_free(&cl->out);
    cl->conn = NULL;
    cl->suspended = 0;
    w->st.clients--;
}

static void prv_wake(web_client_t *cl)
{
    if (cl->suspended) {
        cl->suspended = 0;
        MHD_resume_connection(cl->conn);
    }
}

static enum MHD_Result prv_events(trkd_web_t *w, struct MHD_Connection *c)
{
    static const char retry[] = "retry: 2000\n\n";
    web_client_t *cl = NULL;
    struct MHD_Response *r;
    enum MHD_Result ok;
    size_t i, len;

    for (i = 0; i < w->max_clients && cl == NULL; i++)
        if (w->clients[i].conn == NULL)
            cl = &w->clients[i];
    if (cl == NULL || trkd_websse_init(&cl->out, w->client_buf) != TRK_OK) {
        w->st.rejected++;
        trkd_pub_logf(&w->log, TRKD_LOG_WARN, "web: event stream refused (%zu clients)", w->st.clients);
        return prv_text(c, MHD_HTTP_SERVICE_UNAVAILABLE, "too many live map clients\n");
    }
    (void)trkd_websse_raw(&cl->out, retry, sizeof retry - 1);
    (void)trkd_websse_event(&cl->out, w->banner, w->banner_len);
    len = trkd_webaps_json(&w->aps);
    if (len > 0)
        (void)trkd_websse_event(&cl->out, w->aps.json, len);
    {
        /* The kernel's share bounded too: a stalled browser holds at most about twice
         * client_buf (ours and the socket's), then its events are dropped here, counted. */
        const union MHD_ConnectionInfo *ci = MHD_get_connection_info(c, MHD_CONNECTION_INFO_CONNECTION_FD);
        int sz = w->client_buf > INT_MAX ? INT_MAX : (int)w->client_buf;
        if (ci != NULL)
            (void)setsockopt(ci->connect_fd, SOL_SOCKET, SO_SNDBUF, &sz, sizeof sz);
    }
    r = MHD_create_response_from_callback(MHD_SIZE_UNKNOWN, 4096, prv_sse_read, cl, prv_sse_free);
    if (r == NULL) {
        trkd_websse_free(&cl->out);
        return MHD_NO;
    }
    cl->w = w;
    cl->conn = c;
    cl->suspended = 0;
    w->st.clients++;
    w->st.accepted++;
    MHD_add_response_header(r, MHD_HTTP_HEADER_CONTENT_TYPE, "text/event-stream");
    MHD_add_response_header(r, MHD_HTTP_HEADER_CACHE_CONTROL, "no-store");
    ok = MHD_queue_response(c, MHD_HTTP_OK, r);
    MHD_destroy_response(r); /* the connection holds it; prv_sse_free() runs when it ends */
    trkd_pub_logf(&w->log, TRKD_LOG_INFO, "web: event stream opened (%zu clients)", w->st.clients);
    return ok;
}

static enum MHD_Result prv_stats(trkd_web_t *w, struct MHD_Connection *c)
{
    char buf[16384];
    size_t n = w->stats_fn != NULL ? w->stats_fn(w->stats_user, buf, sizeof buf) : 0;

    if (n == 0)
        return prv_text(c, MHD_HTTP_NOT_FOUND, "no statistics\n");
    return prv_reply(c, MHD_HTTP_OK, "application/json", buf, n, MHD_RESPMEM_MUST_COPY);
}

static enum MHD_Result prv_request(void *cls, struct MHD_Connection *c, const char *url, const char *method,
                                   const char *version, const char *upload, size_t *upload_len, void **req)
{
    static int first;
    trkd_web_t *w = cls;
    const trkd_webfile_t *f;

    (void)version;
    (void)upload;
    /* The first call has only the headers; answering in the second lets a body be read off. */
    if (*req == NULL) {
        *req = &first;
        return MHD_YES;
    }
    if (*upload_len != 0) {
        *upload_len = 0;
        return MHD_YES;
    }
    w->st.requests++;
    if (strcmp(method, MHD_HTTP_METHOD_GET) != 0 && strcmp(method, MHD_HTTP_METHOD_HEAD) != 0)
        return prv_text(c, MHD_HTTP_METHOD_NOT_ALLOWED, "only GET\n");
    /* The page's own files are code, the same for everyone (and fetched by the browser
     * without the query string); what the daemon knows needs the token. */
    if ((f = trkd_webpage_find(&w->page, url)) != NULL)
        return prv_reply(c, MHD_HTTP_OK, f->type, f->data, f->len, MHD_RESPMEM_PERSISTENT);
    if (strcmp(url, "/events") != 0 && strcmp(url, "/stats") != 0 && strcmp(url, "/site.json") != 0)
        return prv_text(c, MHD_HTTP_NOT_FOUND, "not found\n");
    if (!prv_authorized(w, c)) {
        w->st.refused++;
        return prv_text(c, MHD_HTTP_UNAUTHORIZED, "access token required (?token=...)\n");
    }
    if (strcmp(url, "/events") == 0)
        return prv_events(w, c);
    if (strcmp(url, "/stats") == 0)
        return prv_stats(w, c);
    return w->site_json != NULL ? prv_reply(c, MHD_HTTP_OK, "application/json", w->site_json, w->site_len,
                                            MHD_RESPMEM_PERSISTENT)
                                : prv_text(c, MHD_HTTP_NOT_FOUND, "no site loaded\n");
}

static trk_status_t prv_start(trkd_web_t *w, const char *addr, int port, size_t max_clients)
{
    struct sockaddr_in sa;
    const union MHD_DaemonInfo *di;

    memset(&sa, 0, sizeof sa);
    sa.sin_family = AF_INET;
    sa.sin_port = htons((uint16_t)port);
    if (inet_pton(AF_INET, addr, &sa.sin_addr) != 1) {
        trkd_pub_logf(&w->log, TRKD_LOG_ERROR, "web: bad listen address '%s'", addr);
        return TRK_E_CONFIG;
    }
    /* Page and site requests come on their own connections next to the streams. */
    w->d = MHD_start_daemon(MHD_USE_EPOLL | MHD_ALLOW_SUSPEND_RESUME | MHD_USE_ERROR_LOG, (uint16_t)port,
                            NULL, NULL, prv_request, w, MHD_OPTION_EXTERNAL_LOGGER, prv_mhd_log, w,
                            MHD_OPTION_SOCK_ADDR, (struct sockaddr *)&sa, MHD_OPTION_CONNECTION_LIMIT,
                            (unsigned)(max_clients + 8), MHD_OPTION_CONNECTION_TIMEOUT,
                            (unsigned)IDLE_TIMEOUT_S, MHD_OPTION_END);
    if (w->d == NULL) {
        trkd_pub_logf(&w->log, TRKD_LOG_ERROR, "web: cannot listen on %s:%d: %s", addr, port,
                      strerror(errno));
        return TRK_E_IO;
    }
    di = MHD_get_daemon_info(w->d, MHD_DAEMON_INFO_EPOLL_FD);
    w->epoll_fd = di != NULL ? di->epoll_fd : -1;
    di = MHD_get_daemon_info(w->d, MHD_DAEMON_INFO_BIND_PORT);
    w->port = di != NULL ? (int)di->port : port;
    if (w->epoll_fd < 0)
        return TRK_E_IO;
    trkd_pub_logf(&w->log, TRKD_LOG_INFO, "web: live map on http://%s:%d/%s", addr, w->port,
                  w->token[0] ? " (token required)" : "");
    return TRK_OK;
}

trk_status_t trkd_web_open(const trkd_web_cfg_t *cfg, trkd_web_t **out)
{
    trkd_web_t *w;
    trk_status_t st = TRK_OK;

    if (cfg == NULL || out == NULL || cfg->root == NULL)
        return TRK_E_ARG;
    *out = NULL;
    if (cfg->port < 0 || cfg->port > 65535 || (cfg->token != NULL && strlen(cfg->token) > TRKD_WEB_TOKEN_MAX))
        return TRK_E_CONFIG;
    w = calloc(1, sizeof *w);
    if (w == NULL)
        return TRK_E_NOMEM;
    w->epoll_fd = w->port = -1;
    w->log = cfg->log;
    w->stats_fn = cfg->stats_fn;
    w->stats_user = cfg->stats_user;
    snprintf(w->token, sizeof w->token, "%s", cfg->token != NULL ? cfg->token : "");
    w->max_clients = cfg->max_clients ? cfg->max_clients : TRKD_WEB_DEFAULT_CLIENTS;
    w->client_buf = cfg->client_buf ? cfg->client_buf : TRKD_WEB_DEFAULT_BUF;
    if (w->client_buf < TRKD_WEB_MIN_BUF)
        w->client_buf = TRKD_WEB_MIN_BUF;
    w->clients = calloc(w->max_clients, sizeof *w->clients);
    if (w->clients == NULL)
        st = TRK_E_NOMEM;
    if (st == TRK_OK)
        st = trkd_webpage_load(&w->page, cfg->root, &w->log);
    if (st == TRK_OK && cfg->site_json != NULL) {
        w->site_len = strlen(cfg->site_json);
        w->site_json = malloc(w->site_len + 1);
        if (w->site_json == NULL)
            st = TRK_E_NOMEM;
        else
            memcpy(w->site_json, cfg->site_json, w->site_len + 1);
    }
    if (st == TRK_OK)
        st = trkd_webaps_init(&w->aps, cfg->ap_ids, cfg->n_aps);
    if (st == TRK_OK)
        st = trkd_json_version(cfg->release ? cfg->release : TRKD_RELEASE, w->banner, sizeof w->banner,
                               &w->banner_len);
    if (st == TRK_OK)
        st = prv_start(w, cfg->addr ? cfg->addr : "127.0.0.1", cfg->port, w->max_clients);
    if (st != TRK_OK) {
        trkd_web_close(w);
        return st;
    }
    w->keepalive_ms = prv_mono_ms() + KEEPALIVE_MS;
    *out = w;
    return TRK_OK;
}

/* Bytes not yet handed to the kernel; a parked stream has handed over everything (the
 * server asked for more and there was none). */
static size_t prv_undelivered(const trkd_web_t *w)
{
    size_t left = 0, i;

    for (i = 0; i < w->max_clients; i++)
        if (w->clients[i].conn != NULL && !w->clients[i].suspended)
            left += trkd_websse_pending(&w->clients[i].out) + 1;
    return left;
}

size_t trkd_web_drain_wait(trkd_web_t *w, int wait_ms)
{
    int64_t end = prv_mono_ms() + (wait_ms > 0 ? wait_ms : 0);
    size_t left;

    if (w == NULL || w->d == NULL)
        return 0;
    while ((left = prv_undelivered(w)) > 0 && prv_mono_ms() < end) {
        struct pollfd p = {w->epoll_fd, POLLIN, 0};

        (void)MHD_run(w->d);
        if (prv_undelivered(w) > 0)
            (void)poll(&p, 1, 20);
    }
    if (left > 0)
        trkd_pub_logf(&w->log, TRKD_LOG_WARN, "web: about %zu bytes not delivered to browsers at exit", left);
    return left;
}

void trkd_web_close(trkd_web_t *w)
{
    size_t i;

    if (w == NULL)
        return;
    if (w->d != NULL) {
        /* Stopping with parked connections is not allowed: wake them to end their streams. */
        w->closing = 1;
        for (i = 0; i < w->max_clients; i++)
            if (w->clients[i].conn != NULL)
                prv_wake(&w->clients[i]);
        (void)MHD_run(w->d);
        MHD_stop_daemon(w->d);
    }
    if (w->drops_unlogged > 0)
        trkd_pub_logf(&w->log, TRKD_LOG_WARN,
                      "web: %" PRIu64 " events dropped for slow browsers since the last "
                      "report",
                      w->drops_unlogged);
    trkd_webpage_free(&w->page);
    trkd_webaps_free(&w->aps);
    free(w->site_json);
    free(w->clients);
    free(w);
}

static void prv_note_drop(trkd_web_t *w, const web_client_t *cl)
{
    int64_t now = prv_mono_ms();

    w->st.dropped++;
    w->drops_unlogged++;
    if (w->drop_logged_ms != 0 && now - w->drop_logged_ms < DROP_LOG_MS)
        return;
    trkd_pub_logf(&w->log, TRKD_LOG_WARN,
                  "web: a browser does not keep up (its %zu-byte buffer is full): %" PRIu64
                  " new events dropped (reported at most every %d s; %zu bytes wait for it)",
                  w->client_buf, w->drops_unlogged, DROP_LOG_MS / 1000, trkd_websse_pending(&cl->out));
    w->drop_logged_ms = now;
    w->drops_unlogged = 0;
}

trk_status_t trkd_web_send(trkd_web_t *w, const char *json, size_t len)
{
    size_t i;

    if (w == NULL || json == NULL)
        return TRK_E_ARG;
    w->st.events++;
    for (i = 0; i < w->max_clients; i++) {
        web_client_t *cl = &w->clients[i];

        if (cl->conn == NULL)
            continue;
        if (trkd_websse_event(&cl->out, json, len) == TRK_E_NOMEM)
            prv_note_drop(w, cl);
        else
            prv_wake(cl);
    }
    return TRK_OK;
}

void trkd_web_ap_heard(trkd_web_t *w, uint32_t ap, int64_t t_us)
{
    size_t len;

    if (w == NULL || !trkd_webaps_heard(&w->aps, ap, t_us))
        return;
    len = trkd_webaps_json(&w->aps);
    if (len > 0)
        (void)trkd_web_send(w, w->aps.json, len);
}

size_t trkd_web_pollfds(const trkd_web_t *w, struct pollfd *fds, size_t cap)
{
    if (w == NULL || w->epoll_fd < 0)
        return 0;
    if (cap >= 1) {
        fds[0].fd = w->epoll_fd;
        fds[0].events = POLLIN;
        fds[0].revents = 0;
    }
    return 1;
}

int trkd_web_timeout_ms(const trkd_web_t *w)
{
    MHD_UNSIGNED_LONG_LONG t;
    int64_t ka;

    if (w == NULL)
        return -1;
    ka = w->keepalive_ms - prv_mono_ms();
    if (ka < 0)
        ka = 0;
    if (MHD_get_timeout(w->d, &t) == MHD_YES && (int64_t)t < ka)
        ka = (int64_t)t;
    return (int)ka;
}

void trkd_web_handle(trkd_web_t *w, const struct pollfd *fds, size_t n)
{
    static const char ka[] = ": keep-alive\n\n";
    size_t i;

    (void)fds;
    (void)n;
    if (w == NULL)
        return;
    /* A comment now and then: proxies keep the stream open, and a browser that left is
     * noticed (a parked connection sees no hang-up until it writes). */
    if (prv_mono_ms() >= w->keepalive_ms) {
        w->keepalive_ms = prv_mono_ms() + KEEPALIVE_MS;
        for (i = 0; i < w->max_clients; i++)
            if (w->clients[i].conn != NULL &&
                trkd_websse_raw(&w->clients[i].out, ka, sizeof ka - 1) == TRK_OK)
                prv_wake(&w->clients[i]);
    }
    /* Non-blocking in this mode; cheap when nothing is ready (one epoll_wait). */
    (void)MHD_run(w->d);
}

int trkd_web_port(const trkd_web_t *w)
{
    return w != NULL ? w->port : -1;
}

trk_status_t trkd_web_stats(const trkd_web_t *w, trkd_web_stats_t *st)
{
    if (w == NULL || st == NULL)
        return TRK_E_ARG;
    *st = w->st;
    return TRK_OK;
}
