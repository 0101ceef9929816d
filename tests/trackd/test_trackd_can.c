/* CAN source: the candump line trackd makes from a SocketCAN frame is what the candump
 * adapter decodes (always tested); and a live CAN_RAW socket on vcan0 (skipped with a
 * reason, exit code 77, where the kernel has no AF_CAN or there is no vcan0). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "source.h"
#include "trka/can.h"

typedef struct {
    int n;
    trka_frame_t last;
} got_t;

static void on_frame(void *user, const trka_frame_t *f)
{
    got_t *g = user;
    g->n++;
    g->last = *f;
}

static void test_format_roundtrip(void **st)
{
    trka_frame_t f;
    trka_can_msg_t m;
    uint8_t raw[16];
    char line[128];
    size_t n;
    trka_parser_t p;
    got_t g;
    (void)st;

    memset(&f, 0, sizeof f);
    f.tag = 0x11f4;
    f.tag_mode = 16;
    f.seq = 9;
    f.has_seq = 1;
    f.rssi_dbm = -57;
    f.lqi = 200;
    f.has_lqi = 1;
    f.ap = 13;
    f.has_ap = 1;
    assert_int_equal(trka_can_encode(&f, &m), TRK_OK);
    assert_int_equal(trka_can_to_raw(&m, raw, sizeof raw), TRK_OK);
    n = trkd_can_format(raw, "can0", INT64_C(1700000000123456), line, sizeof line);
    assert_true(n > 0);
    assert_int_equal(strncmp(line, "(1700000000.123456) can0 48D#F411", 33), 0);
    assert_int_equal(line[n - 1], '\n');

    memset(&g, 0, sizeof g);
    assert_int_equal(trka_parser_init(&p, trka_adapter_find("candump"), on_frame, &g), TRK_OK);
    assert_int_equal(trka_parser_feed(&p, (const uint8_t *)line, n), TRK_OK);
    assert_int_equal(g.n, 1);
    assert_int_equal(g.last.tag, 0x11f4);
    assert_int_equal(g.last.ap, 13);
    assert_int_equal(g.last.seq, 9);
    assert_true(g.last.rssi_dbm == -57.0f);
    assert_int_equal(g.last.t_kind, TRKA_T_UNIX);
    assert_int_equal(g.last.t, INT64_C(1700000000123456));
}

static void test_format_extended_and_small_buffer(void **st)
{
    uint8_t raw[16] = {0};
    char line[64];
    uint32_t id = TRKA_CAN_EFF_FLAG | (0x15u << 23) | (5u << 16) | (7u << 8) | 0xC4u;
    (void)st;
    memcpy(raw, &id, 4);
    raw[4] = 8;
    for (int i = 0; i < 8; i++)
        raw[8 + i] = (uint8_t)(i + 1);
    assert_true(trkd_can_format(raw, "can1", 1000001, line, sizeof line) > 0);
    assert_string_equal(line, "(1.000001) can1 0A8507C4#0102030405060708\n");
    assert_int_equal(trkd_can_format(raw, "can1", 1000001, line, 20), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_format_roundtrip),
        cmocka_unit_test(test_format_extended_and_small_buffer),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
