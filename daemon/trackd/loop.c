/* Event loop: see loop.h. */
#include "loop.h"

#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <string.h>
#include <unistd.h>

#include "log.h"
#include "notify.h"
#include "srcops.h"
#include "errbuf.h"

/** Poll entries reserved for the publishers (socket listeners and clients, MQTT). */
#define TRKD_PUB_MAX_FDS 72

/* Signal handlers can only talk through process state: two flags and a self-pipe that
 * wakes poll(). */
static volatile sig_atomic_t g_stop, g_reload, g_stats;
static int g_pipe[2] = {-1, -1};

static void prv_handler(int sig)
{
    int saved = errno;
    if (sig == SIGHUP)
        g_reload = 1;
    else if (sig == SIGUSR1)
        g_stats = 1;
    else
        g_stop = 1;
    if (g_pipe[1] >= 0)
        (void)!write(g_pipe[1], "x", 1);
    errno = saved;
}

int trkd_loop_signals(void)
{
    struct sigaction sa;

    if (g_pipe[0] < 0) {
        if (pipe(g_pipe) != 0)
            return -1;
        for (int i = 0; i < 2; i++) {
            fcntl(g_pipe[i], F_SETFL, fcntl(g_pipe[i], F_GETFL) | O_NONBLOCK);
            fcntl(g_pipe[i], F_SETFD, FD_CLOEXEC);
        }
    }
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = prv_handler;
    sigemptyset(&sa.sa_mask);
    if (sigaction(SIGTERM, &sa, NULL) != 0 || sigaction(SIGINT, &sa, NULL) != 0 ||
        sigaction(SIGHUP, &sa, NULL) != 0 || sigaction(SIGUSR1, &sa, NULL) != 0)
        return -1;
    /* A reader that left (EPIPE) and `ulimit -f` (EFBIG) must come back as write errors that
     * the outputs log and count, not kill the daemon. */
    sa.sa_handler = SIG_IGN;
    return sigaction(SIGPIPE, &sa, NULL) != 0 || sigaction(SIGXFSZ, &sa, NULL) != 0 ? -1 : 0;
}

/* poll(), where an interruption by a signal is "nothing ready": poll() then writes no
 * revents, and acting on the stale ones hung trackd in a blocking stdin read (qemu-aarch64).
 * @return poll()'s result, 0 after EINTR; -1 on another error (errno set). */
static int prv_poll(struct pollfd *fds, nfds_t n, int timeout)
{
    int r = poll(fds, n, timeout);
    if (r < 0 && errno == EINTR) {
        for (nfds_t k = 0; k < n; k++)
            fds[k].revents = 0;
        r = 0;
    }
    return r;
}

static void prv_drain_pipe(void)
{
    char b[64];
    while (read(g_pipe[0], b, sizeof b) > 0) {
    }
}

/* One capture record: data to its source, events as a real port would have them. */
static void prv_dispatch(trkd_app_t *a, const trkd_capture_rec_t *r)
{
    trkd_source_t *s = &a->src[a->replay_base + r->source];

    if (r->kind == TRKD_CAPTURE_DATA) {
        /* Data without !open: a capture started mid-stream, or a writer that logs no events. */
        if (s->state == TRKD_ST_RETRY)
            trkd_log(TRKD_LOG_INFO, "%s: reopened (%s)", s->cfg.name, s->how);
        s->state = TRKD_ST_OPEN;
        trkd_app_bytes(a, s, r->data, r->len);
    } else if (strcmp(r->event, "open") == 0) {
        if (s->state == TRKD_ST_RETRY)
            trkd_log(TRKD_LOG_INFO, "%s: reopened (%s)", s->cfg.name, s->how);
        s->state = TRKD_ST_OPEN;
        trkd_app_record_event(a, s, "open", r->text[0] ? r->text : NULL);
    } else if (strcmp(r->event, "close") == 0) {
        if (s->state == TRKD_ST_OPEN)
            trkd_app_lost(a, s, r->text[0] ? r->text : "closed", 0);
    } else {
        trkd_log(TRKD_LOG_WARN, "%s: error recorded in the capture: %s", s->cfg.name, r->text);
        trkd_app_record_event(a, s, "error", r->text);
    }
}

/* Reads the next record into a->rec. @return 1 read, 0 end, -1 damaged. */
static int prv_next_rec(trkd_app_t *a)
{
    char err[TRKD_ERR_MAX];
    trk_status_t st = trkd_capture_next(a->replay, a->rec, err, sizeof err);

    if (st == TRK_OK) {
        a->rec_pending = 1;
        return 1;
    }
    a->rec_pending = 0;
    if (st == TRK_E_EMPTY) {
        if (a->replay->truncated)
            trkd_log(TRKD_LOG_WARN, "%s", err);
        return 0;
    }
    trkd_log(TRKD_LOG_ERROR, "%s", err);
    return -1;
}

static void prv_replay_end(trkd_app_t *a)
{
    for (unsigned i = a->replay_base; i < a->replay_base + a->replay->hdr.n_sources; i++)
        if (a->src[i].state == TRKD_ST_OPEN) {
            (void)trka_parser_finish(&a->src[i].parser);
            a->src[i].state = TRKD_ST_EOF;
        }
    trkd_capture_close(a->replay);
}

/* A fast replay makes lines as fast as the CPU allows; a slower stdout reader would lose
 * them to the buffer's drop policy although nothing live is waiting. So the replay waits
 * while the buffer is more than a quarter full, still serving the socket and MQTT, and still
 * ending at SIGTERM. A quarter, not half: one record can close every entity's window at once,
 * a burst of an RT and a smoothed line per entity (100 people: ~38 KB, more than half of the
 * fault suite's 64 KiB buffer). @return 0 to go on, 1 when a signal asks to stop or reload. */
static int prv_wait_for_reader(trkd_app_t *a)
{
    struct pollfd fds[1 + TRKD_PUB_MAX_FDS];
    size_t cap, n;

    while (trkd_emit_out_pending(&a->emit, &cap) > cap / 4) {
        if (g_stop || g_reload)
            return 1;
        fds[0].fd = g_pipe[0];
        fds[0].events = POLLIN;
        fds[0].revents = 0;
        n = 1 + trkd_emit_pollfds(&a->emit, fds + 1, TRKD_PUB_MAX_FDS);
        if (prv_poll(fds, (nfds_t)n, 1000) < 0)
            return 0;
        trkd_notify_watchdog();
        if (fds[0].revents)
            prv_drain_pipe();
        trkd_emit_handle(&a->emit, fds, n);
    }
    return 0;
}

/* trkd_app_t::drain for the end of a fast replay. */
static void prv_drain(trkd_app_t *a)
{
    (void)prv_wait_for_reader(a);
}

static trkd_loop_result_t prv_fast(trkd_app_t *a)
{
    uint64_t n_recs = 0;
    int r;
    a->drain = prv_drain;
    while ((r = prv_next_rec(a)) == 1) {
        if (g_stop)
            return TRKD_LOOP_STOP;
        if (g_reload)
            return TRKD_LOOP_RELOAD;
        if (g_stats) {
            g_stats = 0;
            trkd_app_stats(a);
        }
        if (prv_wait_for_reader(a))
            return g_stop ? TRKD_LOOP_STOP : TRKD_LOOP_RELOAD;
        trkd_app_advance(a, a->rec->t_us);
        prv_dispatch(a, a->rec);
        /* No poll() on a virtual clock: let the publishers flush and accept now and then. */
        if (++n_recs % 256 == 0) {
            trkd_emit_handle(&a->emit, NULL, 0);
            trkd_notify_watchdog();
        }
    }
    trkd_emit_handle(&a->emit, NULL, 0);
    if (r < 0)
        return TRKD_LOOP_ERROR;
    prv_replay_end(a);
    return TRKD_LOOP_DONE;
}

/* Wall time at which the pending record is due: the capture's time line, started now and
 * run at @p speed times real time. */
static int64_t prv_due(const trkd_app_t *a, double speed)
{
    return a->replay_wall0_us + (int64_t)((double)(a->rec->t_us - a->replay_t0_us) / speed);
}

/* Wall time a real-speed replay starts at: now, or at speed 1 up to one window later, when
 * the wall clock is at the capture's first record's phase within a window. Windows are cut
 * at whole multiples of the window on the gateway clock, so the replay then cuts the same
 * windows as a fast replay of the capture -- and replays of parts of one capture in several
 * processes (edge gateways, docs/trackd.md) cut the same windows as one replay of it all. */
static int64_t prv_replay_start(const trkd_app_t *a, double speed)
{
    int64_t now = trkd_wall_us(), w = (int64_t)llround(a->cfg.window_s * 1e6), d;

    if (speed != 1.0 || w <= 0)
        return now;
    d = (a->replay_t0_us - now) % w;
    return now + (d < 0 ? d + w : d);
}

static int64_t prv_min(int64_t x, int64_t y)
{
    return x < y ? x : y;
}

static int prv_more_input(const trkd_app_t *a)
{
    if (a->rec_pending)
        return 1;
    for (unsigned i = 0; i < a->n_sources; i++) {
        const trkd_source_t *s = &a->src[i];
        if (!(s->ops->flags & TRKD_SRCF_FED) && s->state != TRKD_ST_EOF)
            return 1;
    }
    return 0;
}

static void prv_read(trkd_app_t *a, trkd_source_t *s)
{
    uint8_t buf[4096];
    int final_eof = (s->ops->flags & TRKD_SRCF_FINAL_EOF) != 0;

    for (unsigned i = 0; i < s->ops->burst; i++) {
        ssize_t n = s->ops->read(s, a->now_us, buf, sizeof buf);
        if (n > 0) {
            trkd_app_bytes(a, s, buf, (size_t)n);
            continue;
        }
        if (n == TRKD_READ_EOF)
            trkd_app_lost(a, s, "end of file", final_eof);
        else if (n == TRKD_READ_ERROR)
            trkd_app_lost(a, s, strerror(errno), final_eof);
        return;
    }
}

trkd_loop_result_t trkd_loop_run(trkd_app_t *a)
{
    struct pollfd fds[TRKD_APP_MAX_SOURCES + 1 + TRKD_PUB_MAX_FDS];
    unsigned idx[TRKD_APP_MAX_SOURCES + 1];
    nfds_t n_own;
    double speed = a->replay_idx >= 0 ? a->cfg.sources[a->replay_idx].speed : 1.0;

    g_stop = 0;
    g_reload = 0;
    if (a->replay && a->virtual_clock)
        return prv_fast(a);
    if (a->replay) {
        int r = prv_next_rec(a);
        if (r < 0)
            return TRKD_LOOP_ERROR;
        if (r == 0)
            prv_replay_end(a);
        else {
            a->replay_t0_us = a->rec->t_us;
            a->replay_wall0_us = prv_replay_start(a, speed);
        }
    }
    for (;;) {
        nfds_t n = 0;
        int64_t deadline, now;
        int timeout;

        if (g_stop)
            return TRKD_LOOP_STOP;
        if (g_reload)
            return TRKD_LOOP_RELOAD;
        if (g_stats) {
            g_stats = 0;
            trkd_app_stats(a);
        }
        if (!prv_more_input(a))
            return TRKD_LOOP_DONE;
        fds[n].fd = g_pipe[0];
        fds[n].events = POLLIN;
        idx[n++] = 0;
        deadline = trkd_registry_next_deadline(&a->reg);
        for (unsigned i = 0; i < a->n_sources; i++) {
            trkd_source_t *s = &a->src[i];
            if (s->state == TRKD_ST_OPEN && s->fd >= 0) {
                fds[n].fd = s->fd;
                fds[n].events = s->ops->events ? s->ops->events(s) : POLLIN;
                idx[n++] = i;
                if (s->ops->service)
                    deadline = prv_min(deadline, trkd_wall_us() + 1000000); /* its timers */
            } else if (s->state == TRKD_ST_RETRY && (s->ops->flags & TRKD_SRCF_REOPEN)) {
                deadline = prv_min(deadline, s->retry_at_us);
            }
        }
        if (a->rec_pending)
            deadline = prv_min(deadline, prv_due(a, speed));
        now = trkd_wall_us();
        if (deadline == INT64_MAX)
            timeout = -1;
        else if (deadline <= now)
            timeout = 0;
        else
            timeout = (int)prv_min((deadline - now + 999) / 1000, 60000);
        {
            int pt = trkd_emit_timeout_ms(&a->emit), rt = trkd_rawpub_timeout_ms(&a->raw, now);
            if (pt >= 0 && (timeout < 0 || pt < timeout))
                timeout = pt;
            if (rt >= 0 && (timeout < 0 || rt < timeout))
                timeout = rt; /* a raw-report message due */
        }
        /* A learning worker has no descriptor to wake poll(): look at it every second. */
        if (trkd_track_learn_busy(&a->track) && (timeout < 0 || timeout > 1000))
            timeout = 1000;
        /* The watchdog must hear from the loop in time, also when nothing happens. */
        {
            int64_t wd = trkd_notify_watchdog_period_us();
            if (wd > 0 && (timeout < 0 || timeout > wd / 1000))
                timeout = (int)(wd / 1000);
        }
        n_own = n;
        n += (nfds_t)trkd_emit_pollfds(&a->emit, fds + n, TRKD_PUB_MAX_FDS);
        if (prv_poll(fds, n, timeout) < 0) {
            trkd_log(TRKD_LOG_ERROR, "poll: %s", strerror(errno));
            return TRKD_LOOP_ERROR;
        }
        trkd_notify_watchdog();
        trkd_app_advance(a, trkd_wall_us());
        if (fds[0].revents)
            prv_drain_pipe();
        trkd_emit_handle(&a->emit, fds, n);
        for (nfds_t k = 1; k < n_own; k++) {
            trkd_source_t *s = &a->src[idx[k]];
            if (s->state != TRKD_ST_OPEN)
                continue;
            if (s->ops->service) {
                const char *why = s->ops->service(s, fds[k].revents, a->now_us);
                if (why)
                    trkd_app_lost(a, s, why, 0);
            } else if (fds[k].revents & POLLIN)
                prv_read(a, s);
            else if (fds[k].revents & (POLLHUP | POLLERR | POLLNVAL))
                trkd_app_lost(a, s, (fds[k].revents & POLLHUP) ? "hang-up" : "device error",
                              (s->ops->flags & TRKD_SRCF_FINAL_EOF) != 0);
        }
        trkd_app_retry(a);
        /* Real-speed replay: the capture's times shifted to now, scaled by the speed. */
        while (a->rec_pending) {
            if (prv_due(a, speed) > a->now_us)
                break;
            prv_dispatch(a, a->rec);
            if (prv_next_rec(a) < 0)
                return TRKD_LOOP_ERROR;
            if (!a->rec_pending)
                prv_replay_end(a);
        }
    }
}
