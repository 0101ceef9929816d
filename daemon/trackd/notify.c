/* sd_notify without libsystemd: see notify.h. */
#include "notify.h"

#include <errno.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

int trkd_notify(const char *state)
{
    const char *path = getenv("NOTIFY_SOCKET");
    struct sockaddr_un sa;
    socklen_t len;
    size_t n;
    int fd, rc;

    if (path == NULL || path[0] == '\0' || state == NULL)
        return 0;
    n = strlen(path);
    if ((path[0] != '/' && path[0] != '@') || n >= sizeof sa.sun_path) {
        errno = EINVAL;
        return -1;
    }
    memset(&sa, 0, sizeof sa);
    sa.sun_family = AF_UNIX;
    memcpy(sa.sun_path, path, n);
    if (path[0] == '@')
        sa.sun_path[0] = '\0'; /* abstract namespace */
    len = (socklen_t)(offsetof(struct sockaddr_un, sun_path) + n + (path[0] == '/' ? 1 : 0));
    fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd < 0)
        return -1;
    rc = sendto(fd, state, strlen(state), MSG_NOSIGNAL, (const struct sockaddr *)&sa, len) < 0 ? -1 : 1;
    close(fd);
    return rc;
}

int64_t trkd_notify_watchdog_period_us(void)
{
    const char *us = getenv("WATCHDOG_USEC"), *pid = getenv("WATCHDOG_PID");
    long long v;

    if (us == NULL || (pid != NULL && atol(pid) != (long)getpid()))
        return 0;
    v = atoll(us);
    return v > 0 ? v / 2 : 0;
}

static int64_t prv_mono_us(void)
{
    struct timespec ts;

    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

void trkd_notify_watchdog(void)
{
    static int64_t last_us;
    int64_t period = trkd_notify_watchdog_period_us(), now;

    if (period <= 0)
        return;
    now = prv_mono_us();
    if (last_us != 0 && now - last_us < period)
        return;
    last_us = now;
    (void)trkd_notify("WATCHDOG=1");
}
