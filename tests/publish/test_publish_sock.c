/* The socket publisher: banner on connect, lines to every client, a stalled client is dropped
 * while the others keep receiving, limits, stale socket files; and the fan-out (publish.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include "publish.h"

#define BANNER "{\"class\":\"VERSION\",\"release\":\"9.9.9\",\"proto_major\":1,\"proto_minor\":1}\n"

static char g_dir[64];
static char g_path[128];

static int setup(void **state)
{
    (void)state;
    snprintf(g_dir, sizeof g_dir, "/tmp/trkd-sock-XXXXXX");
    if (mkdtemp(g_dir) == NULL)
        return -1;
    snprintf(g_path, sizeof g_path, "%s/trackd.sock", g_dir);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    unlink(g_path);
    rmdir(g_dir);
    return 0;
}

/* One round of the event loop as trackd runs it. */
static void pump(trkd_sock_t *s, int timeout_ms)
{
    struct pollfd fds[40];
    size_t n = trkd_sock_pollfds(s, fds, 40);

    assert_true(n <= 40);
    if (poll(fds, (nfds_t)n, timeout_ms) >= 0)
        trkd_sock_handle(s, fds, n);
}

static int connect_unix(const char *path)
{
    struct sockaddr_un sa;
    int fd = socket(AF_UNIX, SOCK_STREAM, 0);

    memset(&sa, 0, sizeof sa);
    sa.sun_family = AF_UNIX;
    strcpy(sa.sun_path, path);
    assert_true(fd >= 0);
    assert_int_equal(connect(fd, (struct sockaddr *)&sa, sizeof sa), 0);
    return fd;
}

static int connect_tcp(int port)
{
    struct sockaddr_in sa;
    int fd = socket(AF_INET, SOCK_STREAM, 0);

    memset(&sa, 0, sizeof sa);
    sa.sin_family = AF_INET;
    sa.sin_port = htons((uint16_t)port);
    sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    assert_true(fd >= 0);
    assert_int_equal(connect(fd, (struct sockaddr *)&sa, sizeof sa), 0);
    return fd;
}

/* Read up to one line while pumping the publisher; bounded by ~200 rounds. */
static size_t read_line(trkd_sock_t *s, int fd, char *buf, size_t cap)
{
    size_t n = 0;
    int round;

    for (round = 0; round < 200 && n + 1 < cap; round++) {
        struct pollfd p = {fd, POLLIN, 0};
        pump(s, 0);
        if (poll(&p, 1, 10) <= 0)
            continue;
        if (recv(fd, buf + n, 1, 0) != 1)
            break;
        if (buf[n++] == '\n')
            break;
    }
    buf[n] = '\0';
    return n;
}

static void test_unix_banner_and_lines(void **state)
{
    trkd_sock_cfg_t cfg;
    trkd_sock_t *s = NULL;
    trkd_sock_stats_t st;
    char line[256];
    struct stat sb;
    int a, b;

    (void)state;
    memset(&cfg, 0, sizeof cfg);
    cfg.unix_path = g_path;
    cfg.tcp_port = -1;
    cfg.release = "9.9.9";
    assert_int_equal(trkd_sock_open(&cfg, &s), TRK_OK);
    assert_int_equal(trkd_sock_tcp_port(s), -1);
    assert_int_equal(stat(g_path, &sb), 0);
    assert_true(S_ISSOCK(sb.st_mode));
    a = connect_unix(g_path);
    b = connect_unix(g_path);
    read_line(s, a, line, sizeof line);
    assert_string_equal(line, BANNER);
    read_line(s, b, line, sizeof line);
    assert_string_equal(line, BANNER);
    assert_int_equal(trkd_sock_send(s, "{\"class\":\"X\"}", 13), TRK_OK);
    read_line(s, a, line, sizeof line);
    assert_string_equal(line, "{\"class\":\"X\"}\n");
    read_line(s, b, line, sizeof line);
    assert_string_equal(line, "{\"class\":\"X\"}\n");
    /* a client that says something and leaves is cleaned up */
    assert_int_equal(send(b, "?WATCH;\n", 8, 0), 8);
    close(b);
    pump(s, 50);
    pump(s, 50);
    assert_int_equal(trkd_sock_stats(s, &st), TRK_OK);
    assert_int_equal(st.accepted, 2);
    assert_int_equal(st.clients, 1);
    assert_int_equal(st.dropped, 0);
    close(a);
    trkd_sock_close(s);
    assert_int_not_equal(stat(g_path, &sb), 0); /* the socket file is removed */
}

static void test_tcp_loopback(void **state)
{
    trkd_sock_cfg_t cfg;
    trkd_sock_t *s = NULL;
    char line[256];
    int fd;

    (void)state;
    memset(&cfg, 0, sizeof cfg);
    cfg.tcp_port = 0;
    cfg.release = "9.9.9";
    assert_int_equal(trkd_sock_open(&cfg, &s), TRK_OK);
    assert_true(trkd_sock_tcp_port(s) > 0);
    {
        /* the listener (the only entry before any client) is bound to loopback only */
        struct sockaddr_in bound;
        socklen_t sl = sizeof bound;
        struct pollfd lfd;

        assert_int_equal(trkd_sock_pollfds(s, &lfd, 1), 1);
        assert_int_equal(getsockname(lfd.fd, (struct sockaddr *)&bound, &sl), 0);
        assert_int_equal(ntohl(bound.sin_addr.s_addr), INADDR_LOOPBACK);
    }
    fd = connect_tcp(trkd_sock_tcp_port(s));
    read_line(s, fd, line, sizeof line);
    assert_string_equal(line, BANNER);
    trkd_sock_send(s, "{}", 2);
    read_line(s, fd, line, sizeof line);
    assert_string_equal(line, "{}\n");
    close(fd);
    trkd_sock_close(s);
}

/* Read whatever is there without waiting; count newlines. */
static size_t drain_count(int fd)
{
    char buf[4096];
    size_t lines = 0;
    ssize_t n, i;

    while ((n = recv(fd, buf, sizeof buf, MSG_DONTWAIT)) > 0)
        for (i = 0; i < n; i++)
            lines += buf[i] == '\n';
    return lines;
}

static void test_stalled_client_dropped(void **state)
{
    trkd_sock_cfg_t cfg;
    trkd_sock_t *s = NULL;
    trkd_sock_stats_t st;
    char line[200];
    size_t got = 0, i;
    const size_t n_lines = 6000; /* 1.2 MB: more than any socket buffer plus client_buf */
    int reader, stalled, small = 4096;

    (void)state;
    memset(&cfg, 0, sizeof cfg);
    cfg.unix_path = g_path;
    cfg.tcp_port = -1;
    cfg.client_buf = 8192;
    assert_int_equal(trkd_sock_open(&cfg, &s), TRK_OK);
    reader = connect_unix(g_path);
    stalled = connect_unix(g_path);
    setsockopt(stalled, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
    pump(s, 100);
    pump(s, 100);
    memset(line, 'x', sizeof line);
    memcpy(line, "{\"pad\":\"", 8);
    memcpy(line + sizeof line - 2, "\"}", 2);
    for (i = 0; i < n_lines; i++) {
        /* every call returns at once: sockets are non-blocking, nothing waits for clients */
        assert_int_equal(trkd_sock_send(s, line, sizeof line), TRK_OK);
        pump(s, 0);
        got += drain_count(reader);
    }
    for (i = 0; i < 100 && got < n_lines + 1; i++) {
        pump(s, 10);
        got += drain_count(reader);
    }
    assert_int_equal(got, n_lines + 1); /* banner + every line, none lost */
    assert_int_equal(trkd_sock_stats(s, &st), TRK_OK);
    assert_int_equal(st.dropped, 1);
    assert_int_equal(st.clients, 1);
    assert_int_equal(st.lines, n_lines);
    /* the stalled client sees the end of the stream once it reads what it was sent */
    while (recv(stalled, line, sizeof line, MSG_DONTWAIT) > 0)
        ;
    assert_int_equal(recv(stalled, line, sizeof line, MSG_DONTWAIT), 0);
    close(reader);
    close(stalled);
    trkd_sock_close(s);
}

static void test_client_limit(void **state)
{
    trkd_sock_cfg_t cfg;
    trkd_sock_t *s = NULL;
    trkd_sock_stats_t st;
    char line[256];
    int a, b, i;
    ssize_t r = -1;

    (void)state;
    memset(&cfg, 0, sizeof cfg);
    cfg.unix_path = g_path;
    cfg.tcp_port = -1;
    cfg.max_clients = 1;
    assert_int_equal(trkd_sock_open(&cfg, &s), TRK_OK);
    assert_int_equal(trkd_sock_pollfds(s, NULL, 0), 1);
    a = connect_unix(g_path);
    read_line(s, a, line, sizeof line);
    assert_non_null(strstr(line, "\"class\":\"VERSION\""));
    b = connect_unix(g_path);
    for (i = 0; i < 100; i++) {
        struct pollfd p = {b, POLLIN, 0};
        pump(s, 0);
        if (poll(&p, 1, 10) > 0) {
            r = recv(b, line, sizeof line, 0);
            break;
        }
    }
    assert_int_equal(r, 0); /* closed without a banner */
    assert_int_equal(trkd_sock_stats(s, &st), TRK_OK);
    assert_int_equal(st.rejected, 1);
    assert_int_equal(st.clients, 1);
    close(a);
    close(b);
    trkd_sock_close(s);
}

static void test_socket_file_rules(void **state)
{
    trkd_sock_cfg_t cfg;
    trkd_sock_t *s = NULL, *s2 = NULL;
    struct sockaddr_un sa;
    int fd;
    FILE *f;

    (void)state;
    memset(&cfg, 0, sizeof cfg);
    cfg.unix_path = g_path;
    cfg.tcp_port = -1;
    /* a stale socket (bound, nobody listening) is replaced */
    fd = socket(AF_UNIX, SOCK_STREAM, 0);
    memset(&sa, 0, sizeof sa);
    sa.sun_family = AF_UNIX;
    strcpy(sa.sun_path, g_path);
    assert_int_equal(bind(fd, (struct sockaddr *)&sa, sizeof sa), 0);
    close(fd);
    assert_int_equal(trkd_sock_open(&cfg, &s), TRK_OK);
    /* a live one is not */
    assert_int_equal(trkd_sock_open(&cfg, &s2), TRK_E_IO);
    assert_null(s2);
    trkd_sock_close(s);
    /* nor is a file that is not a socket */
    f = fopen(g_path, "w");
    assert_non_null(f);
    fclose(f);
    assert_int_equal(trkd_sock_open(&cfg, &s2), TRK_E_IO);
    unlink(g_path);
    cfg.unix_path = NULL;
    assert_int_equal(trkd_sock_open(&cfg, &s2), TRK_E_ARG);
    cfg.tcp_port = 0;
    cfg.tcp_addr = "not-an-address";
    assert_int_equal(trkd_sock_open(&cfg, &s2), TRK_E_CONFIG);
}

static size_t fake_stats(void *user, char *buf, size_t cap)
{
    int n = snprintf(buf, cap, "{\"class\":\"STATS\",\"n\":%d}", *(int *)user);
    return n > 0 && (size_t)n < cap ? (size_t)n : 0;
}

/* Commands (sockcmd.h): STATS from the callback, VERSION again, ERROR for anything else and
 * for an over-long line; then the client half-closes and still receives every line. */
static void test_commands_and_half_close(void **state)
{
    trkd_sock_cfg_t cfg;
    trkd_sock_t *s = NULL;
    trkd_sock_stats_t st;
    char line[TRKD_JSON_MAX + 1], big[600];
    int fd, n = 42;

    (void)state;
    memset(&cfg, 0, sizeof cfg);
    cfg.unix_path = g_path;
    cfg.tcp_port = -1;
    cfg.release = "9.9.9";
    cfg.stats_fn = fake_stats;
    cfg.stats_user = &n;
    assert_int_equal(trkd_sock_open(&cfg, &s), TRK_OK);
    fd = connect_unix(g_path);
    read_line(s, fd, line, sizeof line);
    assert_string_equal(line, BANNER);
    {
        static const char cmds[] = "STATS\n?VERSION;\n\n  bogus \n";
        assert_int_equal(send(fd, cmds, strlen(cmds), 0), (ssize_t)strlen(cmds));
    }
    read_line(s, fd, line, sizeof line);
    assert_string_equal(line, "{\"class\":\"STATS\",\"n\":42}\n");
    read_line(s, fd, line, sizeof line);
    assert_string_equal(line, BANNER);
    read_line(s, fd, line, sizeof line);
    assert_non_null(strstr(line, "\"class\":\"ERROR\""));
    memset(big, 'A', sizeof big);
    big[sizeof big - 1] = '\n';
    assert_int_equal(send(fd, big, sizeof big, 0), (ssize_t)sizeof big);
    read_line(s, fd, line, sizeof line);
    assert_non_null(strstr(line, "too long"));
    assert_int_equal(trkd_sock_stats(s, &st), TRK_OK);
    assert_int_equal(st.commands, 3); /* the empty line is no command */
    /* Half-close: the client is done talking, not listening. */
    assert_int_equal(shutdown(fd, SHUT_WR), 0);
    for (int i = 0; i < 5; i++)
        pump(s, 10);
    assert_int_equal(trkd_sock_send(s, "{\"x\":1}", 7), TRK_OK);
    read_line(s, fd, line, sizeof line);
    assert_string_equal(line, "{\"x\":1}\n");
    assert_int_equal(trkd_sock_stats(s, &st), TRK_OK);
    assert_int_equal(st.clients, 1);
    /* Closing completely ends it. */
    close(fd);
    for (int i = 0; i < 5 && st.clients > 0; i++) {
        (void)trkd_sock_send(s, "{\"x\":2}", 7);
        pump(s, 10);
        assert_int_equal(trkd_sock_stats(s, &st), TRK_OK);
    }
    assert_int_equal(st.clients, 0);
    trkd_sock_close(s);
}

static void test_fanout(void **state)
{
    trkd_sock_cfg_t sc;
    trkd_publish_cfg_t pc;
    trkd_publish_t *p = NULL;
    trkd_position_t pos;
    char want[TRKD_JSON_MAX + 1], line[TRKD_JSON_MAX + 1], fromfile[TRKD_JSON_MAX + 1];
    struct pollfd fds[32];
    size_t n, len;
    int fd, i;
    FILE *f = tmpfile();

    (void)state;
    memset(&sc, 0, sizeof sc);
    sc.unix_path = g_path;
    sc.tcp_port = -1;
    memset(&pc, 0, sizeof pc);
    pc.out = f;
    pc.sock = &sc;
    assert_int_equal(trkd_publish_open(&pc, &p), TRK_OK);
    assert_int_equal(trkd_publish_timeout_ms(p), -1);
    assert_true(trkd_publish_max_fds(p) >= 2);
    fd = connect_unix(g_path);
    for (i = 0; i < 5; i++) {
        n = trkd_publish_pollfds(p, fds, 32);
        poll(fds, (nfds_t)n, 20);
        trkd_publish_handle(p, fds, n);
    }
    memset(&pos, 0, sizeof pos);
    strcpy(pos.entity, "carol");
    pos.t_us = 5000000;
    pos.heading_deg = 180.0f;
    assert_int_equal(trkd_publish_position(p, &pos), TRK_OK);
    assert_int_equal(trkd_json_position(&pos, want, sizeof want, &len), TRK_OK);
    strcat(want, "\n");
    read_line(trkd_publish_sock(p), fd, line, sizeof line); /* banner */
    read_line(trkd_publish_sock(p), fd, line, sizeof line);
    assert_string_equal(line, want);
    rewind(f);
    assert_non_null(fgets(fromfile, sizeof fromfile, f));
    assert_string_equal(fromfile, want);
    assert_int_equal(trkd_publish_out(p)->lines, 1);
    assert_null(trkd_publish_mqtt(p));
    assert_int_equal(trkd_publish_announce(p, "carol"), TRK_OK);
    assert_int_equal(trkd_publish_away(p, "carol"), TRK_OK);
    assert_int_equal(trkd_publish_out(p)->lines, 1); /* away writes no line */
    close(fd);
    trkd_publish_close(p);
    fclose(f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_unix_banner_and_lines, setup, teardown),
        cmocka_unit_test_setup_teardown(test_tcp_loopback, setup, teardown),
        cmocka_unit_test_setup_teardown(test_stalled_client_dropped, setup, teardown),
        cmocka_unit_test_setup_teardown(test_client_limit, setup, teardown),
        cmocka_unit_test_setup_teardown(test_commands_and_half_close, setup, teardown),
        cmocka_unit_test_setup_teardown(test_socket_file_rules, setup, teardown),
        cmocka_unit_test_setup_teardown(test_fanout, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
