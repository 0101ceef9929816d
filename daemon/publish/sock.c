#include "sock.h"

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

#include "json.h"
#include "sockcmd.h"

#ifndef TRKD_RELEASE
#define TRKD_RELEASE "unknown"
#endif

typedef struct client {
    int fd;        /* -1 when the slot is free */
    size_t len;    /* bytes pending at buf */
    char *buf;     /* client_buf bytes */
    int rd_closed; /* the client shut down its writing side: no more reads, still sends */
    int in_over;   /* the command line being read is too long: skip to its end */
    size_t in_len;
    char in[TRKD_SOCKCMD_LINE_MAX];
} client_t;

struct trkd_sock {
    int unix_fd, tcp_fd;
    int tcp_port;
    char unix_path[sizeof(((struct sockaddr_un *)0)->sun_path)];
    char banner[TRKD_JSON_MAX + 1];
    size_t banner_len;
    size_t max_clients, client_buf;
    client_t *clients;
    trkd_sock_stats_t st;
    trkd_pub_log_t log;
    trkd_sock_stats_fn stats_fn;
    void *stats_user;
};

static int prv_set_nonblock(int fd)
{
    int fl = fcntl(fd, F_GETFL);

    if (fl < 0 || fcntl(fd, F_SETFL, fl | O_NONBLOCK) < 0)
        return -1;
    return fcntl(fd, F_SETFD, FD_CLOEXEC);
}

/* A socket file that nobody accepts on is left over from a crash and may be replaced;
 * anything else at the path is not ours to remove. */
static trk_status_t prv_clear_stale(trkd_sock_t *s, const struct sockaddr_un *sa)
{
    struct stat sb;
    int fd;

    if (lstat(sa->sun_path, &sb) != 0)
        return TRK_OK;
    if (!S_ISSOCK(sb.st_mode)) {
        trkd_pub_logf(&s->log, TRKD_LOG_ERROR, "socket: %s exists and is not a socket", sa->sun_path);
        return TRK_E_IO;
    }
    fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd >= 0 && connect(fd, (const struct sockaddr *)sa, sizeof *sa) == 0) {
        close(fd);
        trkd_pub_logf(&s->log, TRKD_LOG_ERROR, "socket: %s is in use by another process", sa->sun_path);
        return TRK_E_IO;
    }
    if (fd >= 0)
        close(fd);
    unlink(sa->sun_path);
    return TRK_OK;
}

static trk_status_t prv_open_unix(trkd_sock_t *s, const char *path)
{
    struct sockaddr_un sa;
    trk_status_t st;

    memset(&sa, 0, sizeof sa);
    sa.sun_family = AF_UNIX;
    if (strlen(path) >= sizeof sa.sun_path)
        return TRK_E_CONFIG;
    strcpy(sa.sun_path, path);
    st = prv_clear_stale(s, &sa);
    if (st != TRK_OK)
        return st;
    s->unix_fd = socket(AF_UNIX, SOCK_STREAM, 0);
    if (s->unix_fd < 0 || prv_set_nonblock(s->unix_fd) != 0 ||
        bind(s->unix_fd, (const struct sockaddr *)&sa, sizeof sa) != 0 || listen(s->unix_fd, 8) != 0) {
        trkd_pub_logf(&s->log, TRKD_LOG_ERROR, "socket: cannot listen on %s: %s", path, strerror(errno));
        return TRK_E_IO;
    }
    strcpy(s->unix_path, path);
    trkd_pub_logf(&s->log, TRKD_LOG_INFO, "socket: listening on %s", path);
    return TRK_OK;
}

static trk_status_t prv_open_tcp(trkd_sock_t *s, const char *addr, int port)
{
    struct sockaddr_in sa;
    socklen_t sl = sizeof sa;
    int one = 1;

    if (port > 65535)
        return TRK_E_CONFIG;
    memset(&sa, 0, sizeof sa);
    sa.sin_family = AF_INET;
    sa.sin_port = htons((uint16_t)port);
    if (inet_pton(AF_INET, addr, &sa.sin_addr) != 1) {
        trkd_pub_logf(&s->log, TRKD_LOG_ERROR, "socket: bad TCP address '%s'", addr);
        return TRK_E_CONFIG;
    }
    s->tcp_fd = socket(AF_INET, SOCK_STREAM, 0);
    if (s->tcp_fd < 0 || prv_set_nonblock(s->tcp_fd) != 0 ||
        setsockopt(s->tcp_fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) != 0 ||
        bind(s->tcp_fd, (const struct sockaddr *)&sa, sizeof sa) != 0 || listen(s->tcp_fd, 8) != 0 ||
        getsockname(s->tcp_fd, (struct sockaddr *)&sa, &sl) != 0) {
        trkd_pub_logf(&s->log, TRKD_LOG_ERROR, "socket: cannot listen on %s:%d: %s", addr, port,
                      strerror(errno));
        return TRK_E_IO;
    }
    s->tcp_port = ntohs(sa.sin_port);
    trkd_pub_logf(&s->log, TRKD_LOG_INFO, "socket: listening on %s:%d", addr, s->tcp_port);
    return TRK_OK;
}

trk_status_t trkd_sock_open(const trkd_sock_cfg_t *cfg, trkd_sock_t **out)
{
    trkd_sock_t *s;
    trk_status_t st = TRK_OK;
    int want_unix;
    size_t i;

    if (cfg == NULL || out == NULL)
        return TRK_E_ARG;
    *out = NULL;
    want_unix = cfg->unix_path != NULL && cfg->unix_path[0] != '\0';
    if (!want_unix && cfg->tcp_port < 0)
        return TRK_E_ARG;
    s = calloc(1, sizeof *s);
    if (s == NULL)
        return TRK_E_NOMEM;
    s->unix_fd = s->tcp_fd = s->tcp_port = -1;
    s->log = cfg->log;
    s->stats_fn = cfg->stats_fn;
    s->stats_user = cfg->stats_user;
    s->max_clients = cfg->max_clients ? cfg->max_clients : TRKD_SOCK_DEFAULT_CLIENTS;
    s->client_buf = cfg->client_buf ? cfg->client_buf : TRKD_SOCK_DEFAULT_BUF;
    s->clients = calloc(s->max_clients, sizeof *s->clients);
    if (s->clients == NULL) {
        free(s);
        return TRK_E_NOMEM;
    }
    for (i = 0; i < s->max_clients; i++)
        s->clients[i].fd = -1;
    st = trkd_json_version(cfg->release ? cfg->release : TRKD_RELEASE, s->banner, sizeof s->banner - 1,
                           &s->banner_len);
    if (st == TRK_OK) {
        s->banner[s->banner_len++] = '\n';
        if (s->banner_len > s->client_buf)
            st = TRK_E_ARG;
    }
    if (st == TRK_OK && want_unix)
        st = prv_open_unix(s, cfg->unix_path);
    if (st == TRK_OK && cfg->tcp_port >= 0)
        st = prv_open_tcp(s, cfg->tcp_addr ? cfg->tcp_addr : "127.0.0.1", cfg->tcp_port);
    if (st != TRK_OK) {
        trkd_sock_close(s);
        return st;
    }
    *out = s;
    return TRK_OK;
}

static void prv_drop_prio(trkd_sock_t *s, client_t *c, trkd_log_level_t prio, const char *why)
{
    trkd_pub_logf(&s->log, prio, "socket: client %d disconnected (%s)", c->fd, why);
    close(c->fd);
    free(c->buf);
    c->fd = -1;
    c->buf = NULL;
    c->len = 0;
    c->rd_closed = c->in_over = 0;
    c->in_len = 0;
    s->st.clients--;
}

static void prv_drop(trkd_sock_t *s, client_t *c, const char *why)
{
    prv_drop_prio(s, c, TRKD_LOG_INFO, why);
}

/* Write what the socket takes now; 0 on success (also when some remains), -1 on error. */
static int prv_flush(client_t *c)
{
    size_t off = 0;

    while (off < c->len) {
        ssize_t n = send(c->fd, c->buf + off, c->len - off, MSG_NOSIGNAL | MSG_DONTWAIT);
        if (n > 0) {
            off += (size_t)n;
        } else if (n < 0 && errno == EINTR) {
            continue;
        } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
            break;
        } else {
            return -1;
        }
    }
    memmove(c->buf, c->buf + off, c->len - off);
    c->len -= off;
    return 0;
}

static int64_t prv_mono_ms(void)
{
    struct timespec ts;

    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000 + ts.tv_nsec / 1000000;
}

size_t trkd_sock_drain_wait(trkd_sock_t *s, int wait_ms)
{
    int64_t end = prv_mono_ms() + (wait_ms > 0 ? wait_ms : 0);
    size_t left = 0, i;

    if (s == NULL)
        return 0;
    for (;;) {
        struct pollfd p[64];
        size_t n = 0;
        int64_t now = prv_mono_ms();

        for (i = 0; i < s->max_clients && n < 64; i++)
            if (s->clients[i].fd >= 0 && s->clients[i].len > 0) {
                p[n].fd = s->clients[i].fd;
                p[n].events = POLLOUT;
                p[n++].revents = 0;
            }
        if (n == 0 || now >= end)
            break;
        if (poll(p, (nfds_t)n, (int)(end - now > 100 ? 100 : end - now)) > 0)
            for (i = 0; i < s->max_clients; i++)
                if (s->clients[i].fd >= 0 && s->clients[i].len > 0 && prv_flush(&s->clients[i]) != 0)
                    prv_drop(s, &s->clients[i], "write error");
    }
    for (i = 0; i < s->max_clients; i++)
        if (s->clients[i].fd >= 0 && s->clients[i].len > 0) {
            trkd_pub_logf(&s->log, TRKD_LOG_WARN, "socket: client %d: %zu bytes not delivered at exit",
                          s->clients[i].fd, s->clients[i].len);
            left += s->clients[i].len;
        }
    return left;
}

void trkd_sock_close(trkd_sock_t *s)
{
    size_t i;

    if (s == NULL)
        return;
    for (i = 0; i < s->max_clients; i++)
        if (s->clients[i].fd >= 0)
            prv_drop(s, &s->clients[i], "shutdown");
    if (s->unix_fd >= 0) {
        close(s->unix_fd);
        unlink(s->unix_path);
    }
    if (s->tcp_fd >= 0)
        close(s->tcp_fd);
    free(s->clients);
    free(s);
}

static void prv_accept_on(trkd_sock_t *s, int lfd)
{
    for (;;) {
        client_t *c = NULL;
        size_t i;
        int fd = accept(lfd, NULL, NULL);

        if (fd < 0)
            return; /* EAGAIN: nothing more; other errors: try at the next event */
        for (i = 0; i < s->max_clients && c == NULL; i++)
            if (s->clients[i].fd < 0)
                c = &s->clients[i];
        if (c == NULL || prv_set_nonblock(fd) != 0 || (c->buf = malloc(s->client_buf)) == NULL) {
            s->st.rejected++;
            trkd_pub_logf(&s->log, TRKD_LOG_WARN, "socket: connection refused (%zu clients)", s->st.clients);
            close(fd);
            continue;
        }
        c->fd = fd;
        memcpy(c->buf, s->banner, s->banner_len);
        c->len = s->banner_len;
        s->st.accepted++;
        s->st.clients++;
        trkd_pub_logf(&s->log, TRKD_LOG_INFO, "socket: client %d connected", fd);
        if (prv_flush(c) != 0)
            prv_drop(s, c, "write error");
    }
}

trk_status_t trkd_sock_send(trkd_sock_t *s, const char *line, size_t len)
{
    size_t i;

    if (s == NULL || line == NULL)
        return TRK_E_ARG;
    s->st.lines++;
    for (i = 0; i < s->max_clients; i++) {
        client_t *c = &s->clients[i];

        if (c->fd < 0)
            continue;
        if (c->len + len + 1 > s->client_buf) {
            s->st.dropped++;
            prv_drop_prio(s, c, TRKD_LOG_WARN, "too slow: its output buffer is full");
            continue;
        }
        memcpy(c->buf + c->len, line, len);
        c->buf[c->len + len] = '\n';
        c->len += len + 1;
        if (prv_flush(c) != 0)
            prv_drop(s, c, "write error");
    }
    return TRK_OK;
}

size_t trkd_sock_pollfds(const trkd_sock_t *s, struct pollfd *fds, size_t cap)
{
    size_t n = 0, i;

    if (s == NULL)
        return 0;
#define TRKD_PUT(fd_, ev_)                                                                                   \
    do {                                                                                                     \
        if (n < cap) {                                                                                       \
            fds[n].fd = (fd_);                                                                               \
            fds[n].events = (short)(ev_);                                                                    \
            fds[n].revents = 0;                                                                              \
        }                                                                                                    \
        n++;                                                                                                 \
    } while (0)
    if (s->unix_fd >= 0)
        TRKD_PUT(s->unix_fd, POLLIN);
    if (s->tcp_fd >= 0)
        TRKD_PUT(s->tcp_fd, POLLIN);
    for (i = 0; i < s->max_clients; i++)
        if (s->clients[i].fd >= 0)
            TRKD_PUT(s->clients[i].fd,
                     (s->clients[i].rd_closed ? 0 : POLLIN) | (s->clients[i].len ? POLLOUT : 0));
#undef TRKD_PUT
    return n;
}

/* Queue a reply for one client; 0, or -1 when it does not fit (the client is not dropped
 * for asking: it gets a short ERROR instead, if even that fits). */
static int prv_reply(client_t *c, size_t cap, const char *txt, size_t len)
{
    if (c->len + len + 1 > cap)
        return -1;
    memcpy(c->buf + c->len, txt, len);
    c->buf[c->len + len] = '\n';
    c->len += len + 1;
    return 0;
}

static void prv_error_reply(client_t *c, size_t cap, const char *msg)
{
    char txt[160];
    int n = snprintf(txt, sizeof txt, "{\"class\":\"ERROR\",\"message\":\"%s\"}", msg);

    if (n > 0 && (size_t)n < sizeof txt)
        (void)prv_reply(c, cap, txt, (size_t)n);
}

static void prv_command(trkd_sock_t *s, client_t *c)
{
    char out[16384];
    size_t n;

    s->st.commands++;
    switch (trkd_sockcmd_parse(c->in, c->in_len)) {
    case TRKD_SOCKCMD_NONE: s->st.commands--; return;
    case TRKD_SOCKCMD_VERSION: (void)prv_reply(c, s->client_buf, s->banner, s->banner_len - 1); return;
    case TRKD_SOCKCMD_STATS:
        n = s->stats_fn != NULL ? s->stats_fn(s->stats_user, out, sizeof out) : 0;
        if (n == 0)
            prv_error_reply(c, s->client_buf, "no statistics available");
        else if (prv_reply(c, s->client_buf, out, n) != 0)
            prv_error_reply(c, s->client_buf, "STATS does not fit the free output buffer");
        return;
    default: prv_error_reply(c, s->client_buf, "unknown command (STATS, VERSION)"); return;
    }
}

/* Read client input: command lines are answered. 0 = nothing more now; 1 = the client
 * half-closed (end of its input); -1 = error. */
static int prv_drain(trkd_sock_t *s, client_t *c)
{
    char in[512];

    for (;;) {
        ssize_t n = recv(c->fd, in, sizeof in, MSG_DONTWAIT);
        if (n > 0) {
            for (ssize_t i = 0; i < n; i++) {
                if (in[i] == '\n') {
                    if (c->in_over)
                        prv_error_reply(c, s->client_buf, "command line too long");
                    else
                        prv_command(s, c);
                    c->in_len = 0;
                    c->in_over = 0;
                } else if (c->in_len < sizeof c->in) {
                    c->in[c->in_len++] = in[i];
                } else {
                    c->in_over = 1;
                }
            }
            continue;
        }
        if (n < 0 && errno == EINTR)
            continue;
        if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK))
            return 0;
        return n == 0 ? 1 : -1;
    }
}

void trkd_sock_handle(trkd_sock_t *s, const struct pollfd *fds, size_t n)
{
    size_t k, i;

    if (s == NULL || fds == NULL)
        return;
    for (k = 0; k < n; k++) {
        if (fds[k].revents == 0 || fds[k].fd < 0)
            continue;
        if (fds[k].fd == s->unix_fd || fds[k].fd == s->tcp_fd) {
            prv_accept_on(s, fds[k].fd);
            continue;
        }
        for (i = 0; i < s->max_clients; i++) {
            client_t *c = &s->clients[i];

            if (c->fd != fds[k].fd)
                continue;
            if (c->rd_closed && (fds[k].revents & (POLLHUP | POLLERR))) {
                prv_drop(s, c, "closed by peer");
                break;
            }
            if (!c->rd_closed && (fds[k].revents & (POLLIN | POLLHUP | POLLERR))) {
                int r = prv_drain(s, c);
                if (r < 0) {
                    prv_drop(s, c, "closed by peer");
                    break;
                }
                if (r > 0) {
                    /* Half-closed (or gone: the next write or POLLHUP will tell). */
                    c->rd_closed = 1;
                    trkd_pub_logf(&s->log, TRKD_LOG_DEBUG, "socket: client %d closed its input", c->fd);
                }
            }
            if (c->len > 0 && prv_flush(c) != 0)
                prv_drop(s, c, "write error");
            break;
        }
    }
}

int trkd_sock_tcp_port(const trkd_sock_t *s)
{
    return s != NULL ? s->tcp_port : -1;
}

trk_status_t trkd_sock_stats(const trkd_sock_t *s, trkd_sock_stats_t *st)
{
    if (s == NULL || st == NULL)
        return TRK_E_ARG;
    *st = s->st;
    return TRK_OK;
}
