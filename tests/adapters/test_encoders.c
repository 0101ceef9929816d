/* Encoders: byte-exact against the real examples, and random round trips (encode many frames,
 * decode the stream in random chunks, get the same frames back) for every adapter. Also the
 * CAN entry points on struct can_frame bytes. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "common.h"
#include "trka/adapter.h"
#include "trka/can.h"
#include "trka/encode.h"
#include "trka/mac.h"
#include "trka/node.h"

#define N(x) (sizeof(x) / sizeof((x)[0]))

static const uint8_t sn_mpdu[] = {0x41, 0x88, 0x5D, 0x34, 0x12, 0xFF, 0xFF, 0x01, 0x00, 0x68, 0x69};

static trka_frame_t base_frame(void)
{
    trka_frame_t f;
    memset(&f, 0, sizeof(f));
    f.tag = 0x0001;
    f.tag_mode = TRKA_ADDR_SHORT;
    f.seq = 0x5D;
    f.has_seq = 1;
    f.pan = 0x1234;
    f.has_pan = 1;
    f.rssi_dbm = -60;
    f.lqi = 105;
    f.has_lqi = 1;
    return f;
}

static void test_exact_sensniff(void **state)
{
    const uint8_t want[] = {0xC1, 0x1F, 0xFE, 0x72, 0x02, 0x00, 0x00, 0x0D, 0x41, 0x88, 0x5D,
                            0x34, 0x12, 0xFF, 0xFF, 0x01, 0x00, 0x68, 0x69, 0xC4, 0xE9};
    trka_frame_t f = base_frame();
    uint8_t out[64];
    size_t n;
    (void)state;
    assert_int_equal(trka_encode_sensniff(&f, sn_mpdu, sizeof(sn_mpdu), out, sizeof(out), &n), TRK_OK);
    assert_int_equal(n, sizeof(want));
    assert_memory_equal(out, want, n);
    /* NULL MPDU: the synthesized data frame of the same tag is this very MPDU */
    assert_int_equal(trka_encode(trka_adapter_find("sensniff"), &f, out, sizeof(out), &n), TRK_OK);
    assert_memory_equal(out, want, n);
    assert_int_equal(trka_encode_sensniff(&f, sn_mpdu, sizeof(sn_mpdu), out, n - 1, &n), TRK_E_NOMEM);
    f.lqi = 200;
    assert_int_equal(trka_encode_sensniff(&f, sn_mpdu, sizeof(sn_mpdu), out, sizeof(out), &n), TRK_E_RANGE);
}

static void test_exact_ti(void **state)
{
    const uint8_t want[] = {0x40, 0x53, 0xC0, 0x16, 0x00, 0x00, 0x01, 0x02, 0x03, 0x04,
                            0x05, 0x0D, 0x41, 0x88, 0x5D, 0x34, 0x12, 0xFF, 0xFF, 0x01,
                            0x00, 0x68, 0x69, 0xD3, 0x7F, 0xC4, 0x80, 0x40, 0x45};
    trka_frame_t f = base_frame();
    uint8_t out[64];
    size_t n;
    (void)state;
    f.t = 0x050403020100;
    f.t_kind = TRKA_T_DEVICE;
    assert_int_equal(trka_encode_ti(&f, sn_mpdu, sizeof(sn_mpdu), out, sizeof(out), &n), TRK_OK);
    assert_int_equal(n, sizeof(want));
    assert_memory_equal(out, want, n);
}

static void test_exact_xbee(void **state)
{
    const uint8_t want1[] = {0x7E, 0x00, 0x0D, 0x81, 0x01, 0x02, 0x55, 0x00, 0x7B,
                             0x74, 0x65, 0x73, 0x74, 0x3D, 0x31, 0x7D, 0x00};
    const uint8_t want2[] = {0x7E, 0x00, 0x0D, 0x81, 0x01, 0x02, 0x55, 0x00, 0x7B,
                             0x74, 0x65, 0x73, 0x74, 0x3D, 0x31, 0x7D, 0x5D, 0x00};
    const uint8_t data[] = "{test=1}";
    trka_frame_t f = base_frame();
    uint8_t out[64];
    size_t n;
    (void)state;
    f.tag = 0x0102;
    f.rssi_dbm = -85;
    assert_int_equal(trka_encode_xbee(&f, data, 8, 0, out, sizeof(out), &n), TRK_OK);
    assert_int_equal(n, sizeof(want1));
    assert_memory_equal(out, want1, n);
    assert_int_equal(trka_encode_xbee(&f, data, 8, 1, out, sizeof(out), &n), TRK_OK);
    assert_int_equal(n, sizeof(want2));
    assert_memory_equal(out, want2, n);
    f.rssi_dbm = 3;
    assert_int_equal(trka_encode_xbee(&f, data, 8, 0, out, sizeof(out), &n), TRK_E_RANGE);
}

static void test_exact_node(void **state)
{
    /* Same packet as tests/adapters/test_adapters.c nd1, computed there independently. */
    const uint8_t want[] = {0xA5, 0x5A, 0x01, 0x28, 0x07, 0x00, 0x00, 0x00, 0x0F, 0x02, 0x00, 0x00,
                            0x0E, 0x5D, 0xC4, 0x69, 0x5F, 0x6F, 0xF1, 0x00, 0xF4, 0x11, 0x00, 0x00,
                            0x00, 0x00, 0x00, 0x00, 0x09, 0x12, 0xB8, 0x00, 0x00, 0x00, 0x00, 0x00,
                            0x77, 0x66, 0x55, 0x44, 0x33, 0x22, 0x11, 0x00, 0xEE, 0xF9};
    trka_node_report_t r[2];
    trka_node_report_t many[TRKA_NODE_MAX_REPORTS + 1];
    uint8_t out[TRKA_NODE_PACKET_SIZE(TRKA_NODE_MAX_REPORTS)];
    size_t n;
    (void)state;
    memset(r, 0, sizeof(r));
    r[0].tag = 0x11F4;
    r[0].seq = 0x5D;
    r[0].rssi_dbm = -60;
    r[0].lqi = 105;
    r[0].t_us = 15822687;
    r[0].flags = TRKA_NODE_F_LQI | TRKA_NODE_F_TIME | TRKA_NODE_F_SEQ;
    r[1].tag = 0x0011223344556677u;
    r[1].seq = 0x12;
    r[1].rssi_dbm = -72;
    r[1].flags = TRKA_NODE_F_EXT | TRKA_NODE_F_SEQ;
    assert_int_equal(trka_node_encode(7, 15, r, 2, out, sizeof(out), &n), TRK_OK);
    assert_int_equal(n, sizeof(want));
    assert_int_equal(n, TRKA_NODE_PACKET_SIZE(2));
    assert_memory_equal(out, want, n);
    assert_int_equal(trka_node_encode(7, 15, r, 2, out, n - 1, &n), TRK_E_NOMEM);
    assert_int_equal(trka_node_encode(7, 15, r, 0, out, sizeof(out), &n), TRK_E_ARG);
    memset(many, 0, sizeof(many));
    assert_int_equal(trka_node_encode(7, 15, many, TRKA_NODE_MAX_REPORTS, out, sizeof(out), &n), TRK_OK);
    assert_int_equal(n, 254);
    assert_int_equal(trka_node_encode(7, 15, many, N(many), out, sizeof(out), &n), TRK_E_RANGE);
    r[0].flags = 0x80;
    assert_int_equal(trka_node_encode(7, 15, r, 1, out, sizeof(out), &n), TRK_E_ARG);
    r[0].flags = 0;
    r[0].tag = 0x10000;
    assert_int_equal(trka_node_encode(7, 15, r, 1, out, sizeof(out), &n), TRK_E_RANGE);
}

static void test_exact_text(void **state)
{
    trka_frame_t f = base_frame();
    uint8_t out[256];
    size_t n;
    const char *nrf = "received: 41885d3412ffff01006869c469 power: -60 lqi: 105 time: 15900000\r\n";
    const char *cd = "(1700000000.123456) can0 481#F4115DC469\n";
    const char *csv = "1700000000.500000,3,0x11f4,-67.5,200,93,\n";
    (void)state;
    f.t = 15900000;
    f.t_kind = TRKA_T_DEVICE;
    assert_int_equal(trka_encode_nrf(&f, sn_mpdu, sizeof(sn_mpdu), out, sizeof(out), &n), TRK_OK);
    assert_int_equal(n, strlen(nrf));
    assert_memory_equal(out, nrf, n);
    f = base_frame();
    f.ap = 1;
    f.has_ap = 1;
    f.tag = 0x11F4;
    f.t = 1700000000123456;
    f.t_kind = TRKA_T_UNIX;
    assert_int_equal(trka_encode_candump(&f, out, sizeof(out), &n), TRK_OK);
    assert_int_equal(n, strlen(cd));
    assert_memory_equal(out, cd, n);
    f.ap = 0;
    assert_int_equal(trka_encode_candump(&f, out, sizeof(out), &n), TRK_E_RANGE);
    f = base_frame();
    f.ap = 3;
    f.has_ap = 1;
    f.tag = 0x11F4;
    f.rssi_dbm = -67.5f;
    f.lqi = 200;
    f.seq = 93;
    f.has_pan = 0;
    f.t = 1700000000500000;
    f.t_kind = TRKA_T_UNIX;
    assert_int_equal(trka_encode_csv(&f, out, sizeof(out), &n), TRK_OK);
    assert_int_equal(n, strlen(csv));
    assert_memory_equal(out, csv, n);
    assert_int_equal(trka_encode_csv(&f, out, 10, &n), TRK_E_NOMEM);
    assert_string_equal(trka_csv_header(), "t,ap,tag,rssi,lqi,seq,channel");
}

/* ---- random round trips ---- */

static uint32_t rng_state = 12345;
static uint32_t rnd(void)
{
    rng_state = rng_state * 1664525u + 1013904223u;
    return rng_state >> 8;
}

/* A random frame restricted to what `adapter` carries, as its decoder will return it. */
static trka_frame_t rand_frame(const char *a, size_t i)
{
    trka_frame_t f;
    memset(&f, 0, sizeof(f));
    f.tag_mode = (rnd() & 1) ? TRKA_ADDR_EXT : TRKA_ADDR_SHORT;
    f.tag = ((uint64_t)rnd() << 40) ^ ((uint64_t)rnd() << 16) ^ rnd();
    if (f.tag_mode == TRKA_ADDR_SHORT) {
        f.tag &= 0xFFFF;
    }
    f.rssi_dbm = (float)(-(int)(rnd() % 100) - 10);
    if (strcmp(a, "nrf") == 0 || strcmp(a, "sensniff") == 0 || strcmp(a, "ti") == 0) {
        f.seq = (uint8_t)rnd();
        f.has_seq = 1;
        f.pan = (uint16_t)rnd();
        f.has_pan = 1;
    }
    if (strcmp(a, "nrf") == 0) {
        f.lqi = (uint8_t)rnd();
        f.has_lqi = 1;
        f.t = (int64_t)(1000 + i * 100000);
        f.t_kind = TRKA_T_DEVICE;
    } else if (strcmp(a, "sensniff") == 0) {
        f.lqi = (uint8_t)(rnd() & 0x7F);
        f.has_lqi = 1;
    } else if (strcmp(a, "ti") == 0) {
        f.t = (int64_t)(((uint64_t)1 << 40) + i * 100000);
        f.t_kind = TRKA_T_DEVICE;
    } else if (strcmp(a, "node") == 0 || strcmp(a, "csv") == 0 || strcmp(a, "candump") == 0) {
        f.ap = strcmp(a, "candump") == 0 ? 1 + rnd() % 127 : rnd();
        f.has_ap = 1;
        f.has_seq = (uint8_t)(strcmp(a, "candump") == 0 ? 1 : rnd() & 1);
        f.seq = f.has_seq ? (uint8_t)rnd() : 0;
        f.has_lqi = (uint8_t)(rnd() & 1);
        f.lqi = f.has_lqi ? (uint8_t)rnd() : 0;
        f.has_channel = (uint8_t)(rnd() & 1);
        f.channel = f.has_channel ? (uint8_t)(11 + rnd() % 16) : 0;
        if (strcmp(a, "node") == 0) {
            f.t = rnd() & 1 ? (int64_t)rnd() : 0;
            f.t_kind = f.t != 0 ? TRKA_T_DEVICE : TRKA_T_NONE;
        } else {
            f.t = 1700000000000000 + (int64_t)i * 12345;
            f.t_kind = TRKA_T_UNIX;
        }
        if (strcmp(a, "csv") == 0) {
            f.rssi_dbm += (float)(rnd() % 4) * 0.25f;
            if (rnd() % 3 == 0) { /* CSV logs also carry BLE device addresses */
                f.tag_mode = TRKA_ADDR_BLE;
                f.tag = (((uint64_t)rnd() << 24) ^ rnd()) & UINT64_C(0xFFFFFFFFFFFF);
            }
        }
        if (strcmp(a, "candump") == 0 && f.tag_mode == TRKA_ADDR_SHORT) {
            f.has_lqi = 1; /* short-tag CAN reports always carry the LQI byte */
        }
        if (strcmp(a, "candump") == 0 && f.tag_mode == TRKA_ADDR_EXT) {
            f.has_lqi = 0; /* long-tag CAN reports have no room for it */
            f.lqi = 0;
            f.has_channel = 0;
            f.channel = 0;
        }
    }
    return f;
}

static void test_round_trips(void **state)
{
    static const char *names[] = {"nrf", "sensniff", "ti", "xbee", "xbee2", "node", "candump", "csv"};
    static uint8_t stream[300 * 400];
    static trka_frame_t want[300];
    size_t ai;
    (void)state;
    for (ai = 0; ai < N(names); ai++) {
        const trka_adapter_t *a = trka_adapter_find(names[ai]);
        trka_parser_t p;
        sink_t s;
        size_t i, n = 0, off = 0, got = 0;
        for (i = 0; i < N(want); i++) {
            size_t len;
            want[i] = rand_frame(names[ai], i);
            assert_int_equal(trka_encode(a, &want[i], stream + n, sizeof(stream) - n, &len), TRK_OK);
            n += len;
        }
        memset(&s, 0, sizeof(s));
        assert_int_equal(trka_parser_init(&p, a, sink_fn, &s), TRK_OK);
        while (off < n) {
            size_t c = 1 + rnd() % 40;
            if (c > n - off) {
                c = n - off;
            }
            assert_int_equal(trka_parser_feed(&p, stream + off, c), TRK_OK);
            off += c;
            for (i = 0; i < s.n; i++) {
                assert_frame_eq(&want[got + i], &s.f[i]);
            }
            got += s.n;
            s.n = 0;
        }
        assert_int_equal(trka_parser_finish(&p), TRK_OK);
        assert_int_equal(got, N(want));
        assert_int_equal(p.counters.frames_bad, 0);
        assert_int_equal(p.counters.bytes_skipped, 0);
        print_message("%-8s %u frames, %u bytes round-tripped\n", names[ai], (unsigned)got, (unsigned)n);
    }
}

/* ---- CAN ---- */

static void test_can_raw(void **state)
{
    /* struct can_frame: id 0x481 (host order), dlc 6, pad, data */
    uint8_t raw[16];
    uint32_t id = 0x481;
    trka_frame_t f, g;
    trka_can_msg_t m;
    (void)state;
    memset(raw, 0, sizeof(raw));
    memcpy(raw, &id, 4);
    raw[4] = 6;
    raw[8] = 0xF4;
    raw[9] = 0x11;
    raw[10] = 0x5D;
    raw[11] = 0xC4;
    raw[12] = 0x69;
    raw[13] = 0x0F;
    assert_int_equal(trka_can_decode_raw(raw, sizeof(raw), &f), TRK_OK);
    assert_int_equal(f.ap, 1);
    assert_int_equal(f.tag, 0x11F4);
    assert_int_equal(f.tag_mode, TRKA_ADDR_SHORT);
    assert_int_equal(f.seq, 0x5D);
    assert_true(f.rssi_dbm == -60.0f);
    assert_int_equal(f.lqi, 105);
    assert_int_equal(f.channel, 15);
    assert_int_equal(trka_can_decode_raw(raw, 15, &f), TRK_E_ARG);
    /* encode -> raw -> decode */
    assert_int_equal(trka_can_encode(&f, &m), TRK_OK);
    assert_int_equal(trka_can_to_raw(&m, raw, sizeof(raw)), TRK_OK);
    assert_int_equal(trka_can_decode_raw(raw, sizeof(raw), &g), TRK_OK);
    assert_frame_eq(&f, &g);
    /* long tag: extended id */
    f.tag = 0x0011223344556677u;
    f.tag_mode = TRKA_ADDR_EXT;
    f.has_lqi = 0;
    f.lqi = 0;
    f.has_channel = 0;
    f.channel = 0;
    f.ap = 127;
    assert_int_equal(trka_can_encode(&f, &m), TRK_OK);
    assert_int_equal(m.ext, 1);
    assert_int_equal(m.id, 0x0AFF5DC4u);
    assert_int_equal(trka_can_to_raw(&m, raw, sizeof(raw)), TRK_OK);
    memcpy(&id, raw, 4);
    assert_int_equal(id, 0x8AFF5DC4u);
    assert_int_equal(trka_can_decode_raw(raw, sizeof(raw), &g), TRK_OK);
    assert_frame_eq(&f, &g);
    /* error frames, remote requests, other ids, bad dlc */
    id = 0x481 | TRKA_CAN_ERR_FLAG;
    memcpy(raw, &id, 4);
    assert_int_equal(trka_can_decode_raw(raw, sizeof(raw), &g), TRK_E_EMPTY);
    id = 0x481 | TRKA_CAN_RTR_FLAG;
    memcpy(raw, &id, 4);
    assert_int_equal(trka_can_decode_raw(raw, sizeof(raw), &g), TRK_E_EMPTY);
    id = 0x123;
    memcpy(raw, &id, 4);
    assert_int_equal(trka_can_decode_raw(raw, sizeof(raw), &g), TRK_E_EMPTY);
    id = 0x481;
    memcpy(raw, &id, 4);
    raw[4] = 9;
    assert_int_equal(trka_can_decode_raw(raw, sizeof(raw), &g), TRK_E_FORMAT);
    raw[4] = 4;
    assert_int_equal(trka_can_decode_raw(raw, sizeof(raw), &g), TRK_E_FORMAT);
    f.ap = 128;
    assert_int_equal(trka_can_encode(&f, &m), TRK_E_RANGE);
    f.has_ap = 0;
    assert_int_equal(trka_can_encode(&f, &m), TRK_E_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_exact_sensniff), cmocka_unit_test(test_exact_ti),
        cmocka_unit_test(test_exact_xbee),     cmocka_unit_test(test_exact_node),
        cmocka_unit_test(test_exact_text),     cmocka_unit_test(test_round_trips),
        cmocka_unit_test(test_can_raw),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
