/* The live map's server (web.h): an SSE client's bounded buffer (whole events, drops counted),
 * the per-AP status, and the real libmicrohttpd server on loopback driven the way trackd's
 * loop drives it: the token, the page, the event stream, a stalled client whose events are
 * dropped while the daemon goes on. */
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
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "webaps.h"
#include "web.h"
#include "websse.h"

#define WWW TRK_TEST_DATA_DIR "/../daemon/web/www"

static void test_websse_whole_events_and_drops(void **state)
{
    const char ev[] = "{\"class\":\"POSITION\",\"entity\":\"alice\",\"x\":1.00}"; /* 46 bytes */
    trkd_websse_t c;
    char out[256];
    size_t n;

    (void)state;
    assert_int_equal(trkd_websse_init(&c, 128), TRK_OK);
    assert_int_equal(trkd_websse_event(&c, ev, sizeof ev - 1), TRK_OK); /* 54 bytes */
    assert_int_equal(trkd_websse_event(&c, ev, sizeof ev - 1), TRK_OK); /* 108 */
    assert_int_equal(trkd_websse_event(&c, ev, sizeof ev - 1), TRK_E_NOMEM);
    assert_int_equal(c.dropped, 1);
    assert_int_equal(c.events, 2);
    /* The browser takes part of the first event: the rest stays whole and in order. */
    n = trkd_websse_take(&c, out, 10);
    assert_int_equal(n, 10);
    assert_memory_equal(out, "data: {\"cl", 10);
    assert_int_equal(trkd_websse_event(&c, ev, sizeof ev - 1), TRK_E_NOMEM); /* 98 + 54 > 128 */
    n = trkd_websse_take(&c, out, sizeof out);
    assert_int_equal(n, 98);
    assert_memory_equal(out + 41, "}\n\ndata: {", 10);
    assert_memory_equal(out + 96, "\n\n", 2);
    assert_int_equal(trkd_websse_pending(&c), 0);
    assert_int_equal(trkd_websse_event(&c, ev, sizeof ev - 1), TRK_OK);
    assert_int_equal(trkd_websse_raw(&c, ": k\n\n", 5), TRK_OK);
    assert_int_equal(trkd_websse_pending(&c), 59);
    /* An object with a newline would end the event early: refused. */
    assert_int_equal(trkd_websse_event(&c, "{\n}", 3), TRK_E_ARG);
    assert_int_equal(c.dropped, 2);
    trkd_websse_free(&c);
    trkd_websse_free(&c);
}

static void test_webaps_status_and_rate(void **state)
{
    const uint32_t ids[] = {5, 3, 9, 3};
    trkd_webaps_t a;
    size_t len;

    (void)state;
    assert_int_equal(trkd_webaps_init(&a, ids, 4), TRK_OK);
    assert_int_equal(a.n, 3);
    len = trkd_webaps_json(&a);
    assert_string_equal(a.json, "{\"class\":\"APS\",\"aps\":[{\"id\":3,\"frames\":0},{\"id\":5,\"frames\":0},"
                                "{\"id\":9,\"frames\":0}]}");
    assert_int_equal(len, strlen(a.json));
    assert_int_equal(trkd_webaps_heard(&a, 7, 500000), 0);  /* not a site AP */
    assert_int_equal(trkd_webaps_heard(&a, 3, 1000000), 1); /* the first: an event is due */
    assert_int_equal(trkd_webaps_heard(&a, 9, 1500000), 0); /* within a second of it */
    assert_int_equal(trkd_webaps_heard(&a, 3, 1200000), 0);
    assert_int_equal(trkd_webaps_heard(&a, 5, 2000000), 1);
    len = trkd_webaps_json(&a);
    assert_string_equal(a.json,
                        "{\"class\":\"APS\",\"t\":2.000,\"aps\":[{\"id\":3,\"last\":1.200,\"frames\":2},"
                        "{\"id\":5,\"last\":2.000,\"frames\":1},{\"id\":9,\"last\":1.500,\"frames\":1}]}");
    assert_int_equal(len, strlen(a.json));
    trkd_webaps_free(&a);
    assert_int_equal(trkd_webaps_init(&a, NULL, 0), TRK_OK);
    assert_int_equal(trkd_webaps_heard(&a, 3, 1), 0);
    trkd_webaps_free(&a);
}

/* One round of trackd's loop for the server. */
static void pump(trkd_web_t *w, int timeout_ms)
{
    struct pollfd p[1];
    size_t n = trkd_web_pollfds(w, p, 1);
    int t = trkd_web_timeout_ms(w);

    assert_int_equal(n, 1);
    if (t < 0 || t > timeout_ms)
        t = timeout_ms;
    (void)poll(p, 1, t);
    trkd_web_handle(w, p, 1);
}

static int connect_to(int port, int rcvbuf)
{
    struct sockaddr_in sa;
    int fd = socket(AF_INET, SOCK_STREAM, 0);

    assert_true(fd >= 0);
    if (rcvbuf > 0)
        assert_int_equal(setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf), 0);
    memset(&sa, 0, sizeof sa);
    sa.sin_family = AF_INET;
    sa.sin_port = htons((uint16_t)port);
    sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    assert_int_equal(connect(fd, (struct sockaddr *)&sa, sizeof sa), 0);
    return fd;
}

/* Serve and read until @p needle has arrived (or about 5 s passed); returns the bytes read. */
static size_t read_until(trkd_web_t *w, int fd, char *buf, size_t cap, size_t have, const char *needle)
{
    for (int i = 0; i < 500; i++) {
        ssize_t n;

        pump(w, 10);
        while ((n = recv(fd, buf + have, cap - 1 - have, MSG_DONTWAIT)) > 0)
            have += (size_t)n;
        buf[have] = '\0';
        if (strstr(buf, needle) != NULL || n == 0 || have == cap - 1)
            break;
    }
    return have;
}

static size_t request(trkd_web_t *w, int port, const char *req, char *buf, size_t cap, const char *needle)
{
    int fd = connect_to(port, 0);
    size_t n;

    assert_int_equal(send(fd, req, strlen(req), 0), (ssize_t)strlen(req));
    n = read_until(w, fd, buf, cap, 0, needle);
    close(fd);
    return n;
}

static trkd_web_t *open_web(const char *token, size_t client_buf)
{
    static const uint32_t ids[] = {1, 2};
    trkd_web_cfg_t cfg;
    trkd_web_t *w = NULL;

    memset(&cfg, 0, sizeof cfg);
    cfg.port = 0;
    cfg.token = token;
    cfg.root = WWW;
    cfg.client_buf = client_buf;
    cfg.site_json = "{\"name\":\"t\",\"aps\":[]}";
    cfg.ap_ids = ids;
    cfg.n_aps = 2;
    cfg.release = "9.9.9";
    assert_int_equal(trkd_web_open(&cfg, &w), TRK_OK);
    assert_true(trkd_web_port(w) > 0);
    return w;
}

static void test_web_token_page_and_stream(void **state)
{
    static char buf[65536];
    const char pos[] =
        "{\"class\":\"POSITION\",\"entity\":\"bob\",\"t\":5.000,\"kind\":\"rt\",\"x\":1.00,\"y\":2.00}";
    trkd_web_t *w = open_web("tok", 0);
    int port = trkd_web_port(w), fd;
    trkd_web_stats_t st;
    size_t n;

    (void)state;
    request(w, port, "GET /events HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n", buf, sizeof buf,
            "\r\n\r\n");
    assert_non_null(strstr(buf, "HTTP/1.1 401"));
    request(w, port, "GET /site.json?token=tok HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n", buf,
            sizeof buf, "\"aps\":[]}");
    assert_non_null(strstr(buf, "HTTP/1.1 200"));
    assert_non_null(strstr(buf, "application/json"));
    request(w, port,
            "GET /stats HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer tok\r\nConnection: close\r\n\r\n", buf,
            sizeof buf, "\r\n\r\n");
    assert_non_null(strstr(buf, "HTTP/1.1 404")); /* no STATS callback configured */
    request(w, port, "GET / HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n", buf, sizeof buf, "</html>");
    assert_non_null(strstr(buf, "HTTP/1.1 200"));
    assert_non_null(strstr(buf, "<canvas id=\"map\""));

    fd = connect_to(port, 0);
    {
        const char req[] = "GET /events?token=tok HTTP/1.1\r\nHost: x\r\n\r\n";
        assert_int_equal(send(fd, req, sizeof req - 1, 0), (ssize_t)sizeof req - 1);
    }
    n = read_until(w, fd, buf, sizeof buf, 0, "\"class\":\"APS\"");
    assert_non_null(strstr(buf, "text/event-stream"));
    assert_non_null(strstr(buf, "retry: 2000\n\n"));
    assert_non_null(strstr(buf, "data: {\"class\":\"VERSION\",\"release\":\"9.9.9\""));
    assert_int_equal(trkd_web_send(w, pos, sizeof pos - 1), TRK_OK);
    trkd_web_ap_heard(w, 2, 4000000);
    n = read_until(w, fd, buf, sizeof buf, n, "\"last\":4.000");
    assert_non_null(strstr(buf, "data: {\"class\":\"POSITION\",\"entity\":\"bob\""));
    assert_non_null(strstr(buf, "{\"id\":2,\"last\":4.000,\"frames\":1}"));
    assert_int_equal(trkd_web_stats(w, &st), TRK_OK);
    assert_int_equal(st.refused, 1);
    assert_int_equal(st.accepted, 1);
    assert_int_equal(st.clients, 1);
    assert_int_equal(st.events, 2);
    assert_int_equal(st.dropped, 0);
    close(fd);
    trkd_web_close(w);
}

static void test_web_stalled_client_is_dropped_not_waited_for(void **state)
{
    static char buf[1 << 20];
    char ev[300];
    trkd_web_t *w = open_web(NULL, 8192);
    int port = trkd_web_port(w), stalled, reader;
    const char req[] = "GET /events HTTP/1.1\r\nHost: x\r\n\r\n";
    trkd_web_stats_t st;
    size_t n = 0;
    int i;

    (void)state;
    stalled = connect_to(port, 2048);
    reader = connect_to(port, 0);
    assert_int_equal(send(stalled, req, sizeof req - 1, 0), (ssize_t)sizeof req - 1);
    assert_int_equal(send(reader, req, sizeof req - 1, 0), (ssize_t)sizeof req - 1);
    n = read_until(w, reader, buf, sizeof buf, 0, "\"class\":\"APS\"");
    /* 2000 events of ~290 bytes (580 kB) while one client never reads: each call returns at
     * once, the reader gets every event, the stalled client's copies are dropped. */
    for (i = 0; i < 2000; i++) {
        int len = snprintf(ev, sizeof ev,
                           "{\"class\":\"POSITION\",\"entity\":\"e\",\"n\":%d,\"pad\":\"%0240d\"}", i, 0);
        assert_int_equal(trkd_web_send(w, ev, (size_t)len), TRK_OK);
        pump(w, 0);
        while (1) {
            ssize_t r = recv(reader, buf + n, sizeof buf - 1 - n, MSG_DONTWAIT);
            if (r <= 0)
                break;
            n += (size_t)r;
        }
        if (n > sizeof buf / 2) {
            /* keep the tail only: the last event's number is what counts */
            memmove(buf, buf + n - 4096, 4096);
            n = 4096;
        }
    }
    n = read_until(w, reader, buf, sizeof buf, n, "\"n\":1999,");
    assert_non_null(strstr(buf, "\"n\":1999,"));
    assert_int_equal(trkd_web_stats(w, &st), TRK_OK);
    assert_int_equal(st.events, 2000);
    assert_int_equal(st.clients, 2);
    assert_true(st.dropped > 1500); /* at most ~8 kB ours + the kernel's share reached it */
    assert_true(st.dropped < 2000);
    /* Shutdown waits for the reader (nothing pending) and at most the bound for the other. */
    assert_true(trkd_web_drain_wait(w, 200) > 0);
    close(stalled);
    close(reader);
    trkd_web_close(w);
}

static void test_web_open_errors(void **state)
{
    trkd_web_cfg_t cfg;
    trkd_web_t *w = NULL;
    struct sockaddr_in sa;
    socklen_t sl = sizeof sa;
    int busy = socket(AF_INET, SOCK_STREAM, 0);

    (void)state;
    memset(&cfg, 0, sizeof cfg);
    cfg.root = WWW;
    cfg.addr = "localhost";
    assert_int_equal(trkd_web_open(&cfg, &w), TRK_E_CONFIG);
    assert_null(w);
    cfg.addr = NULL;
    cfg.port = 70000;
    assert_int_equal(trkd_web_open(&cfg, &w), TRK_E_CONFIG);
    cfg.port = 0;
    cfg.root = "/nonexistent-trackd-www";
    assert_int_equal(trkd_web_open(&cfg, &w), TRK_E_IO);
    cfg.root = NULL;
    assert_int_equal(trkd_web_open(&cfg, &w), TRK_E_ARG);
    /* A port someone else listens on. */
    memset(&sa, 0, sizeof sa);
    sa.sin_family = AF_INET;
    sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    assert_int_equal(bind(busy, (struct sockaddr *)&sa, sizeof sa), 0);
    assert_int_equal(listen(busy, 1), 0);
    assert_int_equal(getsockname(busy, (struct sockaddr *)&sa, &sl), 0);
    cfg.root = WWW;
    cfg.port = ntohs(sa.sin_port);
    assert_int_equal(trkd_web_open(&cfg, &w), TRK_E_IO);
    close(busy);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_websse_whole_events_and_drops),
        cmocka_unit_test(test_webaps_status_and_rate),
        cmocka_unit_test(test_web_token_page_and_stream),
        cmocka_unit_test(test_web_stalled_client_is_dropped_not_waited_for),
        cmocka_unit_test(test_web_open_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
