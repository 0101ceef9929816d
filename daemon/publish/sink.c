/* A bounded, non-blocking output: see sink.h for the policies. */
#include "sink.h"

#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#define DROP_LOG_MS 10000

static int64_t prv_mono_ms(void)
{
    struct timespec ts;

    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000 + ts.tv_nsec / 1000000;
}

/* A pipe or terminal gets a file description of its own, opened non-blocking, so that the
 * shell (or stderr, when both go to the same place) keeps blocking writes. A socket is left
 * as it is and written with MSG_DONTWAIT: under systemd stdout and stderr are one journal
 * stream socket, and a non-blocking stderr would lose log lines. */
static void prv_make_nonblocking(int fd, const struct stat *sb)
{
    char path[64];
    int nfd, fl;

    if (S_ISFIFO(sb->st_mode) || isatty(fd)) {
        snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
        nfd = open(path, O_WRONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
        if (nfd >= 0) {
            if (dup2(nfd, fd) >= 0) {
                close(nfd);
                return;
            }
            close(nfd);
        }
        if (isatty(fd))
            return; /* never change a terminal the shell still uses; writes may block */
    }
    fl = fcntl(fd, F_GETFL);
    if (fl >= 0)
        (void)fcntl(fd, F_SETFL, fl | O_NONBLOCK);
}

trk_status_t trkd_sink_init(trkd_sink_t *s, int fd, int owns_fd, const char *name, size_t cap,
                            const trkd_pub_log_t *log)
{
    struct stat sb;

    if (s == NULL || fd < 0 || name == NULL)
        return TRK_E_ARG;
    memset(s, 0, sizeof *s);
    s->fd = -1;
    if (cap == 0)
        cap = TRKD_SINK_DEFAULT_BUF;
    if (cap < TRKD_SINK_MIN_BUF)
        cap = TRKD_SINK_MIN_BUF;
    s->ends_cap = cap / 128;
    s->buf = malloc(cap);
    s->ends = malloc(s->ends_cap * sizeof *s->ends);
    if (s->buf == NULL || s->ends == NULL) {
        free(s->buf);
        free(s->ends);
        s->buf = NULL;
        s->ends = NULL;
        return TRK_E_NOMEM;
    }
    s->cap = cap;
    snprintf(s->name, sizeof s->name, "%s", name);
    if (log != NULL)
        s->log = *log;
    if (fstat(fd, &sb) != 0) {
        free(s->buf);
        free(s->ends);
        s->buf = NULL;
        s->ends = NULL;
        return TRK_E_IO;
    }
    s->regular = S_ISREG(sb.st_mode);
    s->sock = S_ISSOCK(sb.st_mode);
    if (S_ISFIFO(sb.st_mode) || (S_ISCHR(sb.st_mode) && isatty(fd)))
        prv_make_nonblocking(fd, &sb);
    s->fd = fd;
    s->owns_fd = owns_fd;
    return TRK_OK;
}

trk_status_t trkd_sink_create(trkd_sink_t *s, const char *path, const char *name, size_t cap,
                              const trkd_pub_log_t *log)
{
    trk_status_t st;
    int fd;

    if (s == NULL || path == NULL)
        return TRK_E_ARG;
    /* O_NONBLOCK: opening a FIFO without a reader fails at once instead of hanging. */
    fd = open(path, O_WRONLY | O_CREAT | O_TRUNC | O_NONBLOCK | O_CLOEXEC, 0666);
    if (fd < 0)
        return TRK_E_IO;
    st = trkd_sink_init(s, fd, 1, name, cap, log);
    if (st != TRK_OK) {
        int e = errno;
        close(fd);
        errno = e;
    }
    return st;
}

/* Records whose end has been written move the boundary up. */
static void prv_advance_boundary(trkd_sink_t *s)
{
    while (s->n_ends > 0 && s->ends[s->ends_head].end <= s->stream_off) {
        s->boundary = s->ends[s->ends_head].end;
        s->pending_records -= s->ends[s->ends_head].n;
        s->ends_head = (s->ends_head + 1) % s->ends_cap;
        s->n_ends--;
    }
}

static void prv_push_end(trkd_sink_t *s, uint64_t end)
{
    s->pending_records++;
    if (s->n_ends == s->ends_cap) {
        /* Full (tiny records): move the newest end instead of forgetting the oldest, so the
         * boundary keeps following the write position closely. */
        struct trkd_sink_end *e = &s->ends[(s->ends_head + s->n_ends - 1) % s->ends_cap];
        e->end = end;
        e->n++;
        return;
    }
    s->ends[(s->ends_head + s->n_ends) % s->ends_cap].end = end;
    s->ends[(s->ends_head + s->n_ends) % s->ends_cap].n = 1;
    s->n_ends++;
}

static void prv_stop(trkd_sink_t *s, int err)
{
    /* Records not completely out; the one cut in the middle counts too. */
    uint64_t lost = s->pending_records;

    s->st.stop_errno = err != 0 ? err : EIO;
    if (s->regular && s->stream_off > s->boundary && ftruncate(s->fd, (off_t)s->boundary) == 0) {
        trkd_pub_logf(&s->log, TRKD_LOG_ERROR,
                      "%s: write failed (%s); output stopped, file cut back to the "
                      "last complete record (%" PRIu64 " bytes)",
                      s->name, strerror(s->st.stop_errno), s->boundary);
    } else {
        trkd_pub_logf(&s->log, TRKD_LOG_ERROR, "%s: write failed (%s); output stopped", s->name,
                      strerror(s->st.stop_errno));
    }
    s->st.lost += lost;
    s->n_ends = 0;
    s->ends_head = 0;
    s->pending_records = 0;
    s->off = s->len = 0;
}

int trkd_sink_flush(trkd_sink_t *s)
{
    if (s == NULL || s->fd < 0 || s->st.stop_errno != 0)
        return -1;
    while (s->off < s->len) {
        ssize_t n = s->sock ? send(s->fd, s->buf + s->off, s->len - s->off, MSG_DONTWAIT | MSG_NOSIGNAL)
                            : write(s->fd, s->buf + s->off, s->len - s->off);
        if (n > 0) {
            s->off += (size_t)n;
            s->stream_off += (uint64_t)n;
            s->st.bytes += (uint64_t)n;
            prv_advance_boundary(s);
        } else if (n < 0 && errno == EINTR) {
            continue;
        } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
            break;
        } else {
            prv_stop(s, n < 0 ? errno : EIO);
            return -1;
        }
    }
    if (s->off == s->len)
        s->off = s->len = 0;
    return 0;
}

static void prv_note_drop(trkd_sink_t *s)
{
    int64_t now = prv_mono_ms();

    s->st.dropped++;
    s->drops_unlogged++;
    if (s->drop_logged_ms == 0) {
        trkd_pub_logf(&s->log, TRKD_LOG_WARN,
                      "%s: consumer too slow, the %zu-byte buffer is full: "
                      "new records are dropped (reported at most every %d s)",
                      s->name, s->cap, DROP_LOG_MS / 1000);
    } else if (now - s->drop_logged_ms >= DROP_LOG_MS) {
        trkd_pub_logf(&s->log, TRKD_LOG_WARN,
                      "%s: %" PRIu64 " records dropped since the last report "
                      "(buffer full)",
                      s->name, s->drops_unlogged);
    } else {
        return;
    }
    s->drop_logged_ms = now;
    s->drops_unlogged = 0;
}

trk_status_t trkd_sink_write(trkd_sink_t *s, const void *rec, size_t len)
{
    if (s == NULL || rec == NULL || len == 0)
        return TRK_E_ARG;
    if (s->fd < 0 || s->st.stop_errno != 0) {
        s->st.dropped++;
        return TRK_E_IO;
    }
    if (len > s->cap - (s->len - s->off) && (trkd_sink_flush(s) != 0 || len > s->cap - (s->len - s->off))) {
        if (s->st.stop_errno != 0) {
            s->st.dropped++;
            return TRK_E_IO;
        }
        prv_note_drop(s);
        return TRK_E_NOMEM;
    }
    if (len > s->cap - s->len) {
        memmove(s->buf, s->buf + s->off, s->len - s->off);
        s->len -= s->off;
        s->off = 0;
    }
    memcpy(s->buf + s->len, rec, len);
    s->len += len;
    s->st.records++;
    prv_push_end(s, s->stream_off + (s->len - s->off));
    /* Files we created are written in batches (a quarter buffer, or trkd_sink_flush() by the
     * caller's clock); streams get every record at once (`trackd | jq` sees each line). */
    if (!s->owns_fd || !s->regular || s->len - s->off >= s->cap / 4)
        return trkd_sink_flush(s) == 0 ? TRK_OK : TRK_E_IO;
    return TRK_OK;
}

size_t trkd_sink_pending(const trkd_sink_t *s)
{
    return s != NULL ? s->len - s->off : 0;
}

int trkd_sink_running(const trkd_sink_t *s)
{
    return s != NULL && s->fd >= 0 && s->st.stop_errno == 0;
}

size_t trkd_sink_pollfds(const trkd_sink_t *s, struct pollfd *fds, size_t cap)
{
    if (!trkd_sink_running(s) || s->regular || s->len == s->off)
        return 0;
    if (cap >= 1) {
        fds[0].fd = s->fd;
        fds[0].events = POLLOUT;
        fds[0].revents = 0;
    }
    return 1;
}

void trkd_sink_handle(trkd_sink_t *s, const struct pollfd *fds, size_t n)
{
    if (!trkd_sink_running(s))
        return;
    for (size_t k = 0; fds != NULL && k < n; k++)
        if (fds[k].fd == s->fd && fds[k].revents != 0) {
            (void)trkd_sink_flush(s);
            return;
        }
}

int trkd_sink_close(trkd_sink_t *s, int wait_ms)
{
    int64_t end = prv_mono_ms() + (wait_ms > 0 ? wait_ms : 0);
    int rc = 0;

    if (s == NULL || s->fd < 0)
        return 0;
    (void)trkd_sink_flush(s);
    while (trkd_sink_running(s) && s->len > s->off) {
        int64_t left = end - prv_mono_ms();
        struct pollfd p = {s->fd, POLLOUT, 0};

        if (left <= 0)
            break;
        if (poll(&p, 1, left > 100 ? 100 : (int)left) > 0)
            (void)trkd_sink_flush(s);
    }
    if (s->len > s->off) {
        s->st.unwritten = s->len - s->off;
        s->st.lost += s->pending_records;
        trkd_pub_logf(&s->log, TRKD_LOG_WARN,
                      "%s: %" PRIu64 " bytes (%" PRIu64 " records) not written at "
                      "exit: the consumer did not read within %d ms",
                      s->name, s->st.unwritten, s->pending_records, wait_ms);
        rc = -1;
    }
    if (s->drops_unlogged > 0)
        trkd_pub_logf(&s->log, TRKD_LOG_WARN,
                      "%s: %" PRIu64 " records dropped since the last report "
                      "(buffer full)",
                      s->name, s->drops_unlogged);
    if (s->st.stop_errno != 0)
        rc = -1;
    if (s->owns_fd && close(s->fd) != 0 && s->st.stop_errno == 0) {
        trkd_pub_logf(&s->log, TRKD_LOG_ERROR, "%s: closing failed: %s", s->name, strerror(errno));
        rc = -1;
    }
    s->fd = -1;
    free(s->buf);
    free(s->ends);
    s->buf = NULL;
    s->ends = NULL;
    s->off = s->len = 0;
    return rc;
}
