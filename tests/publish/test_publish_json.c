/* JSON encoding of the published objects: exact strings, omission rules, limits; and the
 * stdout publisher's line framing. */
#include <errno.h>
#include <fcntl.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <math.h>
#include <unistd.h>

#include <cmocka.h>

#include "json.h"
#include "out.h"

static trkd_position_t alice(void)
{
    trkd_position_t p;

    memset(&p, 0, sizeof p);
    strcpy(p.entity, "alice");
    p.t_us = INT64_C(1765615384123456);
    p.kind = TRKD_KIND_RT;
    p.x = 3.25f;
    p.y = 4.5f;
    p.floor = 0;
    strcpy(p.room, "kitchen");
    p.heading_deg = 90.0f;
    p.cost = 2.5f;
    p.n_tags = 1;
    p.n_aps = 3;
    return p;
}

static void test_position_full(void **state)
{
    char buf[TRKD_JSON_MAX];
    size_t len = 0;
    trkd_position_t p = alice();
    const char *want = "{\"class\":\"POSITION\",\"entity\":\"alice\",\"t\":1765615384.123,"
                       "\"kind\":\"rt\",\"x\":3.25,\"y\":4.50,\"floor\":0,\"room\":\"kitchen\","
                       "\"heading\":90.0,\"cost\":2.50,\"n_tags\":1,\"n_aps\":3}";
    (void)state;
    assert_int_equal(trkd_json_position(&p, buf, sizeof buf, &len), TRK_OK);
    assert_string_equal(buf, want);
    assert_int_equal(len, strlen(want));
}

static void test_position_omits_unknown(void **state)
{
    char buf[TRKD_JSON_MAX];
    trkd_position_t p = alice();

    (void)state;
    strcpy(p.entity, "bob");
    p.kind = TRKD_KIND_SMOOTHED;
    p.t_us = 999500; /* rounds up to the next millisecond */
    p.x = -1.0f;
    p.y = -0.001f; /* would print as -0.00 */
    p.floor = 2;
    p.room[0] = '\0';
    p.heading_deg = NAN;
    p.cost = INFINITY;
    p.n_tags = 3;
    p.n_aps = 7;
    assert_int_equal(trkd_json_position(&p, buf, sizeof buf, NULL), TRK_OK);
    assert_string_equal(buf, "{\"class\":\"POSITION\",\"entity\":\"bob\",\"t\":1.000,"
                             "\"kind\":\"smoothed\",\"x\":-1.00,\"y\":0.00,\"floor\":2,"
                             "\"n_tags\":3,\"n_aps\":7}");
    assert_null(strstr(buf, "null"));
    /* no position at all: x and y go together */
    p.x = NAN;
    assert_int_equal(trkd_json_position(&p, buf, sizeof buf, NULL), TRK_OK);
    assert_null(strstr(buf, "\"x\""));
    assert_null(strstr(buf, "\"y\""));
}

static void test_position_escapes_and_errors(void **state)
{
    char buf[TRKD_JSON_MAX];
    trkd_position_t p = alice();
    size_t len = 99;

    (void)state;
    strcpy(p.entity, "a\"b\\c");
    strcpy(p.room, "caf\xc3\xa9"); /* UTF-8 passes through */
    assert_int_equal(trkd_json_position(&p, buf, sizeof buf, NULL), TRK_OK);
    assert_non_null(strstr(buf, "\"entity\":\"a\\\"b\\\\c\""));
    assert_non_null(strstr(buf, "\"room\":\"caf\xc3\xa9\""));
    assert_int_equal(trkd_json_position(&p, buf, 40, &len), TRK_E_NOMEM);
    assert_string_equal(buf, "");
    assert_int_equal(len, 0);
    memset(p.room, 'r', sizeof p.room); /* no terminator: refused, not overread */
    assert_int_equal(trkd_json_position(&p, buf, sizeof buf, NULL), TRK_E_ARG);
    p.room[0] = '\0';
    p.kind = (trkd_kind_t)7;
    assert_int_equal(trkd_json_position(&p, buf, sizeof buf, NULL), TRK_E_ARG);
    assert_int_equal(trkd_json_position(NULL, buf, sizeof buf, NULL), TRK_E_ARG);
    assert_int_equal(trkd_json_position(&p, NULL, sizeof buf, NULL), TRK_E_ARG);
}

static void test_longest_position_fits(void **state)
{
    char buf[TRKD_JSON_MAX];
    trkd_position_t p = alice();

    (void)state;
    /* every string at its maximum, made of characters JSON must escape as \u00XX */
    memset(p.entity, 0x01, sizeof p.entity - 1);
    p.entity[sizeof p.entity - 1] = '\0';
    memset(p.room, 0x02, sizeof p.room - 1);
    p.room[sizeof p.room - 1] = '\0';
    p.t_us = INT64_MAX;
    p.x = -3.0e38f;
    p.y = -3.0e38f;
    p.heading_deg = -3.0e38f;
    p.cost = 3.0e38f;
    p.floor = 255;
    p.n_tags = 255;
    p.n_aps = 255;
    assert_int_equal(trkd_json_position(&p, buf, sizeof buf, NULL), TRK_OK);
    assert_int_equal(buf[0], '{');
    assert_non_null(strstr(buf, "\"t\":9223372036854.776,"));
}

static void test_version(void **state)
{
    char buf[TRKD_JSON_MAX];

    (void)state;
    assert_int_equal(trkd_json_version("0.1.0", buf, sizeof buf, NULL), TRK_OK);
    assert_string_equal(buf, "{\"class\":\"VERSION\",\"release\":\"0.1.0\",\"proto_major\":1,"
                             "\"proto_minor\":1}");
}

static void test_tag(void **state)
{
    char buf[TRKD_JSON_MAX];
    trkd_tag_status_t s;

    (void)state;
    memset(&s, 0, sizeof s);
    strcpy(s.entity, "bob");
    s.tag = 0x11f4;
    s.tag_mode = 16;
    s.state = TRKD_TAG_NEVER_SEEN;
    s.t_us = 100000000;
    assert_int_equal(trkd_json_tag(&s, buf, sizeof buf, NULL), TRK_OK);
    assert_string_equal(buf, "{\"class\":\"TAG\",\"entity\":\"bob\",\"tag\":\"0x11f4\","
                             "\"state\":\"never_seen\",\"t\":100.000}");
    s.entity[0] = '\0';
    s.tag = UINT64_C(0x00124b0001020304);
    s.tag_mode = 64;
    s.state = TRKD_TAG_SILENT;
    s.last_seen_us = 42000;
    assert_int_equal(trkd_json_tag(&s, buf, sizeof buf, NULL), TRK_OK);
    assert_string_equal(buf, "{\"class\":\"TAG\",\"tag\":\"0x00124b0001020304\","
                             "\"state\":\"silent\",\"t\":100.000,\"last_seen\":0.042}");
    s.tag_mode = 32;
    assert_int_equal(trkd_json_tag(&s, buf, sizeof buf, NULL), TRK_E_ARG);
    s.tag_mode = 16;
    s.state = (trkd_tag_state_t)9;
    assert_int_equal(trkd_json_tag(&s, buf, sizeof buf, NULL), TRK_E_ARG);
}

static void test_negative_time(void **state)
{
    char buf[TRKD_JSON_MAX];
    trkd_tag_status_t s;

    (void)state;
    memset(&s, 0, sizeof s);
    s.tag = 1;
    s.tag_mode = 16;
    s.t_us = -1500; /* before the epoch: replays of synthetic data may start at 0 */
    assert_int_equal(trkd_json_tag(&s, buf, sizeof buf, NULL), TRK_OK);
    assert_non_null(strstr(buf, "\"t\":-0.002"));
}

static void test_stdout_lines(void **state)
{
    trkd_out_t o;
    char line[64];
    FILE *f = tmpfile();

    (void)state;
    assert_non_null(f);
    assert_int_equal(trkd_out_open(&o, fileno(f), 0, NULL), TRK_OK);
    assert_int_equal(trkd_out_line(&o, "{\"a\":1}", 7), TRK_OK);
    assert_int_equal(trkd_out_line(&o, "{\"b\":2}", 7), TRK_OK);
    assert_int_equal(o.lines, 2);
    trkd_out_close(&o, 0);
    rewind(f);
    assert_non_null(fgets(line, sizeof line, f));
    assert_string_equal(line, "{\"a\":1}\n");
    assert_non_null(fgets(line, sizeof line, f));
    assert_string_equal(line, "{\"b\":2}\n");
    assert_null(fgets(line, sizeof line, f));
    fclose(f);
    assert_int_equal(trkd_out_line(NULL, "x", 1), TRK_E_ARG);
}

static void test_stdout_error(void **state)
{
    trkd_out_t o;
    int fd = open("/dev/full", O_WRONLY);

    (void)state;
    if (fd < 0)
        skip();
    assert_int_equal(trkd_out_open(&o, fd, 0, NULL), TRK_OK);
    assert_int_equal(trkd_out_line(&o, "{}", 2), TRK_E_IO);
    assert_int_equal(o.sink.st.stop_errno, ENOSPC);
    /* Stopped: later lines are counted as lost, not retried into the full device. */
    assert_int_equal(trkd_out_line(&o, "{}", 2), TRK_E_IO);
    assert_int_equal(o.errors, 2);
    assert_int_equal(o.lines, 0);
    trkd_out_close(&o, 0);
    close(fd);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_position_full),
        cmocka_unit_test(test_position_omits_unknown),
        cmocka_unit_test(test_position_escapes_and_errors),
        cmocka_unit_test(test_longest_position_fits),
        cmocka_unit_test(test_version),
        cmocka_unit_test(test_tag),
        cmocka_unit_test(test_negative_time),
        cmocka_unit_test(test_stdout_lines),
        cmocka_unit_test(test_stdout_error),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
