/* The systemd notification protocol without libsystemd (daemon/trackd/notify.c): no socket
 * is a no-op, a bad $NOTIFY_SOCKET an error (EINVAL), a path socket and an abstract socket
 * receive the state; the watchdog period is half WATCHDOG_USEC for this process only, and
 * keep-alives are sent at most once per period. */
#include <errno.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cmocka.h>

#include "notify.h"

/* A datagram socket bound to name (a path, or "@..." for the abstract namespace). */
static int bind_dgram(const char *name)
{
    struct sockaddr_un sa;
    socklen_t len;
    size_t n = strlen(name);
    int fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    assert_true(fd >= 0);
    memset(&sa, 0, sizeof sa);
    sa.sun_family = AF_UNIX;
    memcpy(sa.sun_path, name, n);
    if (name[0] == '@')
        sa.sun_path[0] = '\0';
    len = (socklen_t)(offsetof(struct sockaddr_un, sun_path) + n + (name[0] == '/' ? 1 : 0));
    assert_int_equal(bind(fd, (const struct sockaddr *)&sa, len), 0);
    return fd;
}

static void expect_datagram(int fd, const char *want)
{
    char buf[64];
    ssize_t n = recv(fd, buf, sizeof buf - 1, MSG_DONTWAIT);
    assert_true(n >= 0);
    buf[n] = '\0';
    assert_string_equal(buf, want);
}

static void expect_nothing(int fd)
{
    char buf[64];
    assert_true(recv(fd, buf, sizeof buf, MSG_DONTWAIT) < 0);
}

/* sun_path holds 108 bytes: a deep build tree puts the socket in /tmp instead. */
static void sock_path(char *buf, size_t cap)
{
    const char *dir = strlen(TRK_TEST_BUILD_DIR) < 80 ? TRK_TEST_BUILD_DIR : "/tmp";
    snprintf(buf, cap, "%s/notify-%ld.sock", dir, (long)getpid());
}

static void test_notify(void **state)
{
    char path[200], abs_name[64], longp[200];
    int fd, afd;
    (void)state;
    unsetenv("NOTIFY_SOCKET");
    assert_int_equal(trkd_notify("READY=1"), 0);
    setenv("NOTIFY_SOCKET", "", 1);
    assert_int_equal(trkd_notify("READY=1"), 0);
    setenv("NOTIFY_SOCKET", "relative/sock", 1);
    errno = 0;
    assert_int_equal(trkd_notify("READY=1"), -1);
    assert_int_equal(errno, EINVAL);
    memset(longp, 'x', sizeof longp - 1);
    longp[0] = '/';
    longp[sizeof longp - 1] = '\0';
    setenv("NOTIFY_SOCKET", longp, 1);
    assert_int_equal(trkd_notify("READY=1"), -1);
    assert_int_equal(errno, EINVAL);
    /* Nobody listening there. */
    sock_path(path, sizeof path);
    unlink(path);
    setenv("NOTIFY_SOCKET", path, 1);
    assert_int_equal(trkd_notify("READY=1"), -1);
    fd = bind_dgram(path);
    assert_int_equal(trkd_notify(NULL), 0);
    assert_int_equal(trkd_notify("READY=1"), 1);
    expect_datagram(fd, "READY=1");
    snprintf(abs_name, sizeof abs_name, "@trkd-notify-test-%ld", (long)getpid());
    afd = bind_dgram(abs_name);
    setenv("NOTIFY_SOCKET", abs_name, 1);
    assert_int_equal(trkd_notify("STOPPING=1"), 1);
    expect_datagram(afd, "STOPPING=1");
    /* The watchdog: half of WATCHDOG_USEC, only when WATCHDOG_PID is ours or unset. */
    unsetenv("WATCHDOG_USEC");
    unsetenv("WATCHDOG_PID");
    assert_int_equal(trkd_notify_watchdog_period_us(), 0);
    trkd_notify_watchdog();
    expect_nothing(afd);
    setenv("WATCHDOG_USEC", "0", 1);
    assert_int_equal(trkd_notify_watchdog_period_us(), 0);
    setenv("WATCHDOG_USEC", "3000000", 1);
    assert_int_equal(trkd_notify_watchdog_period_us(), 1500000);
    setenv("WATCHDOG_PID", "1", 1);
    assert_int_equal(trkd_notify_watchdog_period_us(), getpid() == 1 ? 1500000 : 0);
    snprintf(path + 100, 50, "%ld", (long)getpid());
    setenv("WATCHDOG_PID", path + 100, 1);
    assert_int_equal(trkd_notify_watchdog_period_us(), 1500000);
    /* The first keep-alive goes out, the next within 1.5 s does not. */
    trkd_notify_watchdog();
    expect_datagram(afd, "WATCHDOG=1");
    trkd_notify_watchdog();
    expect_nothing(afd);
    close(afd);
    close(fd);
    sock_path(path, sizeof path);
    unlink(path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_notify),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
