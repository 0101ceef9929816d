/* Encoder contracts (trka/encode.h, trka_encode()): every capacity short of the output is
 * TRK_E_NOMEM with nothing claimed, the exact capacity gives the same bytes as a large buffer;
 * NULL pointers and frames a format cannot express are TRK_E_ARG; values outside a format's
 * range are TRK_E_RANGE. Frames are chosen so that every optional field, escape and id width
 * is written once. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "trka/adapter.h"
#include "trka/can.h"
#include "trka/encode.h"

typedef trk_status_t (*enc_fn)(const trka_frame_t *f, uint8_t *out, size_t cap, size_t *n);

static trka_frame_t short_frame(void)
{
    trka_frame_t f;
    memset(&f, 0, sizeof(f));
    f.tag = 0x0102;
    f.tag_mode = TRKA_ADDR_SHORT;
    f.rssi_dbm = -60.0f;
    f.ap = 7;
    f.has_ap = 1;
    return f;
}

static trka_frame_t full_frame(void)
{
    trka_frame_t f = short_frame();
    f.seq = 0x5D;
    f.has_seq = 1;
    f.lqi = 105;
    f.has_lqi = 1;
    f.channel = 15;
    f.has_channel = 1;
    f.t = 1234567;
    f.t_kind = TRKA_T_DEVICE;
    return f;
}

/* Encode with a large buffer, then with every smaller capacity: each one short of the length
 * fails with TRK_E_NOMEM and leaves *out_len alone; the exact length gives the same bytes. */
static size_t check_caps(enc_fn enc, const trka_frame_t *f, uint8_t *want)
{
    uint8_t out[TRKA_BUF_SIZE];
    size_t n = 0, m, cap;
    assert_int_equal(enc(f, want, TRKA_BUF_SIZE, &n), TRK_OK);
    assert_true(n > 0);
    for (cap = 0; cap < n; cap++) {
        m = 12345;
        assert_int_equal(enc(f, out, cap, &m), TRK_E_NOMEM);
        assert_int_equal(m, 12345);
    }
    m = 0;
    assert_int_equal(enc(f, out, n, &m), TRK_OK);
    assert_int_equal(m, n);
    assert_memory_equal(out, want, n);
    return n;
}

static trk_status_t enc_by_name(const char *name, const trka_frame_t *f, uint8_t *out, size_t cap, size_t *n)
{
    return trka_encode(trka_adapter_find(name), f, out, cap, n);
}

#define ADAPTER_ENC(id, name)                                                                                \
    static trk_status_t enc_##id(const trka_frame_t *f, uint8_t *o, size_t c, size_t *n)                     \
    {                                                                                                        \
        return enc_by_name(name, f, o, c, n);                                                                \
    }
ADAPTER_ENC(nrf, "nrf")
ADAPTER_ENC(sensniff, "sensniff")
ADAPTER_ENC(ti, "ti")
ADAPTER_ENC(xbee, "xbee")
ADAPTER_ENC(xbee2, "xbee2")
ADAPTER_ENC(node, "node")
ADAPTER_ENC(candump, "candump")
ADAPTER_ENC(csv, "csv")

static trk_status_t enc_legacy(const trka_frame_t *f, uint8_t *o, size_t c, size_t *n)
{
    return trka_encode_sensniff_legacy(f, NULL, 0, o, c, n);
}

static void test_every_capacity(void **state)
{
    static const enc_fn all[] = {enc_nrf,   enc_sensniff, enc_legacy,  enc_ti, enc_xbee,
                                 enc_xbee2, enc_node,     enc_candump, enc_csv};
    uint8_t want[TRKA_BUF_SIZE];
    trka_frame_t f[3];
    size_t i, k;
    (void)state;
    f[0] = short_frame();
    f[1] = full_frame();
    f[2] = full_frame();
    f[2].tag = 0x0011223344556677u;
    f[2].tag_mode = TRKA_ADDR_EXT;
    for (k = 0; k < 3; k++) {
        for (i = 0; i < sizeof(all) / sizeof(all[0]); i++) {
            (void)check_caps(all[i], &f[k], want);
        }
    }
}

static void test_nrf_fields(void **state)
{
    uint8_t out[TRKA_BUF_SIZE];
    trka_frame_t f = short_frame();
    const char *tail;
    size_t n;
    (void)state;
    /* No LQI and no time: both are written as 0 (what the firmware prints without them). */
    f.lqi = 99;
    f.t = 555;
    assert_int_equal(trka_encode_nrf(&f, NULL, 0, out, sizeof(out), &n), TRK_OK);
    tail = " power: -60 lqi: 0 time: 0\r\n";
    assert_true(n > strlen(tail));
    assert_memory_equal(out + n - strlen(tail), tail, strlen(tail));
    f = full_frame();
    assert_int_equal(trka_encode_nrf(&f, NULL, 0, out, sizeof(out), &n), TRK_OK);
    tail = " power: -60 lqi: 105 time: 1234567\r\n";
    assert_memory_equal(out + n - strlen(tail), tail, strlen(tail));
}

static void test_sniffer_args(void **state)
{
    static const uint8_t mpdu[125] = {0x41, 0x88, 0x01};
    uint8_t out[TRKA_BUF_SIZE];
    trka_frame_t f = short_frame();
    size_t n;
    (void)state;
    assert_int_equal(trka_encode_nrf(NULL, NULL, 0, out, sizeof(out), &n), TRK_E_ARG);
    assert_int_equal(trka_encode_nrf(&f, NULL, 0, NULL, sizeof(out), &n), TRK_E_ARG);
    assert_int_equal(trka_encode_sensniff(&f, NULL, 0, out, sizeof(out), NULL), TRK_E_ARG);
    /* An MPDU of 125 bytes (127 minus the FCS) is the longest; 126 and 2 are refused. */
    assert_int_equal(trka_encode_ti(&f, mpdu, 125, out, sizeof(out), &n), TRK_OK);
    assert_int_equal(n, 5u + 6u + 1u + 127u + 2u + 2u);
    assert_int_equal(trka_encode_ti(&f, mpdu, 126, out, sizeof(out), &n), TRK_E_ARG);
    assert_int_equal(trka_encode_sensniff_legacy(&f, mpdu, 2, out, sizeof(out), &n), TRK_E_ARG);
    assert_int_equal(trka_encode_sensniff_legacy(&f, mpdu, 3, out, sizeof(out), &n), TRK_OK);
    assert_int_equal(n, 5u + 3u + 2u);
    /* No MPDU and a frame no data frame can carry (no address): the builder's error. */
    f.tag_mode = TRKA_ADDR_NONE;
    assert_int_not_equal(trka_encode_nrf(&f, NULL, 0, out, sizeof(out), &n), TRK_OK);
    /* RSS must fit an int8 after rounding: -128 and 127 do, -128.5, 127.5 and NaN do not. */
    f = short_frame();
    f.rssi_dbm = -128.0f;
    assert_int_equal(trka_encode_sensniff(&f, NULL, 0, out, sizeof(out), &n), TRK_OK);
    f.rssi_dbm = 127.0f;
    assert_int_equal(trka_encode_nrf(&f, NULL, 0, out, sizeof(out), &n), TRK_OK);
    f.rssi_dbm = -128.5f;
    assert_int_equal(trka_encode_ti(&f, NULL, 0, out, sizeof(out), &n), TRK_E_RANGE);
    f.rssi_dbm = 127.5f;
    assert_int_equal(trka_encode_nrf(&f, NULL, 0, out, sizeof(out), &n), TRK_E_RANGE);
    f.rssi_dbm = NAN;
    assert_int_equal(trka_encode_sensniff(&f, NULL, 0, out, sizeof(out), &n), TRK_E_RANGE);
    /* sensniff's LQI has 7 bits (the top bit is CRC OK): 127 is the largest. */
    f = full_frame();
    f.lqi = 127;
    assert_int_equal(trka_encode_sensniff_legacy(&f, NULL, 0, out, sizeof(out), &n), TRK_OK);
    assert_int_equal(out[n - 1], 0xFF);
    f.lqi = 128;
    assert_int_equal(trka_encode_sensniff_legacy(&f, NULL, 0, out, sizeof(out), &n), TRK_E_RANGE);
    /* Without LQI the status byte is CRC OK alone, whatever lqi holds. */
    f.has_lqi = 0;
    assert_int_equal(trka_encode_sensniff(&f, NULL, 0, out, sizeof(out), &n), TRK_OK);
    assert_int_equal(out[n - 1], 0x80);
}

static void test_ti_time(void **state)
{
    uint8_t out[TRKA_BUF_SIZE];
    trka_frame_t f = short_frame();
    size_t n;
    (void)state;
    f.t = 0x0000123456789ABCll;
    assert_int_equal(trka_encode_ti(&f, NULL, 0, out, sizeof(out), &n), TRK_OK);
    assert_memory_equal(out + 5, "\0\0\0\0\0\0", 6); /* no time kind: 0 */
    f.t_kind = TRKA_T_DEVICE;
    assert_int_equal(trka_encode_ti(&f, NULL, 0, out, sizeof(out), &n), TRK_OK);
    assert_memory_equal(out + 5, "\xBC\x9A\x78\x56\x34\x12", 6);
}

static void test_xbee_limits(void **state)
{
    uint8_t out[TRKA_BUF_SIZE], payload[200];
    trka_frame_t f = short_frame();
    size_t n;
    (void)state;
    memset(payload, 0x7E, sizeof(payload));
    assert_int_equal(trka_encode_xbee(NULL, NULL, 0, 0, out, sizeof(out), &n), TRK_E_ARG);
    assert_int_equal(trka_encode_xbee(&f, NULL, 0, 0, NULL, sizeof(out), &n), TRK_E_ARG);
    assert_int_equal(trka_encode_xbee(&f, NULL, 0, 0, out, sizeof(out), NULL), TRK_E_ARG);
    assert_int_equal(trka_encode_xbee(&f, NULL, 1, 0, out, sizeof(out), &n), TRK_E_ARG);
    /* 200 bytes of frame data: 3 of header, the address, the rest payload. */
    assert_int_equal(trka_encode_xbee(&f, payload, 195, 0, out, sizeof(out), &n), TRK_OK);
    assert_int_equal(n, 3u + 200u + 1u);
    assert_int_equal(trka_encode_xbee(&f, payload, 196, 0, out, sizeof(out), &n), TRK_E_ARG);
    f.tag_mode = TRKA_ADDR_EXT;
    assert_int_equal(trka_encode_xbee(&f, payload, 189, 0, out, sizeof(out), &n), TRK_OK);
    assert_int_equal(trka_encode_xbee(&f, payload, 190, 0, out, sizeof(out), &n), TRK_E_ARG);
    /* Mode 2 escapes every 0x7E of the payload: 189 more bytes. */
    assert_int_equal(trka_encode_xbee(&f, payload, 189, 1, out, sizeof(out), &n), TRK_OK);
    assert_true(n >= 3u + 200u + 1u + 189u);
    f.tag_mode = TRKA_ADDR_BLE;
    assert_int_equal(trka_encode_xbee(&f, NULL, 0, 0, out, sizeof(out), &n), TRK_E_ARG);
    /* The RSSI byte is a magnitude: 0 and -255 fit, +1 and -256 do not. */
    f = short_frame();
    f.rssi_dbm = 0.0f;
    assert_int_equal(trka_encode_xbee(&f, NULL, 0, 0, out, sizeof(out), &n), TRK_OK);
    f.rssi_dbm = -255.0f;
    assert_int_equal(trka_encode_xbee(&f, NULL, 0, 0, out, sizeof(out), &n), TRK_OK);
    assert_int_equal(out[6], 0xFF);
    f.rssi_dbm = 1.0f;
    assert_int_equal(trka_encode_xbee(&f, NULL, 0, 0, out, sizeof(out), &n), TRK_E_RANGE);
    f.rssi_dbm = -256.0f;
    assert_int_equal(trka_encode_xbee(&f, NULL, 0, 0, out, sizeof(out), &n), TRK_E_RANGE);
}

static void test_xbee_escapes(void **state)
{
    /* Address 0x7D13, RSSI -17 (0x11): three bytes that mode 2 escapes (and 0x11 ^ 0x20). */
    static const uint8_t want[] = {0x7E, 0x00, 0x05, 0x81, 0x7D, 0x5D, 0x7D, 0x33, 0x7D, 0x31, 0x00, 0xDD};
    uint8_t out[64];
    trka_frame_t f = short_frame();
    size_t n, cap;
    (void)state;
    f.tag = 0x7D13;
    f.rssi_dbm = -17.0f;
    assert_int_equal(trka_encode_xbee(&f, NULL, 0, 1, out, sizeof(out), &n), TRK_OK);
    assert_int_equal(n, sizeof(want));
    assert_memory_equal(out, want, n);
    /* A capacity that ends between an escape and its byte is short too. */
    for (cap = 0; cap < n; cap++) {
        assert_int_equal(trka_encode_xbee(&f, NULL, 0, 1, out, cap, &n), TRK_E_NOMEM);
    }
    assert_int_equal(trka_encode_xbee(&f, NULL, 0, 0, out, sizeof(out), &n), TRK_OK);
    assert_int_equal(n, 9u);
}

static void test_candump_lines(void **state)
{
    uint8_t out[TRKA_BUF_SIZE];
    trka_frame_t f = short_frame();
    size_t n;
    (void)state;
    assert_int_equal(trka_encode_candump(NULL, out, sizeof(out), &n), TRK_E_ARG);
    assert_int_equal(trka_encode_candump(&f, NULL, sizeof(out), &n), TRK_E_ARG);
    assert_int_equal(trka_encode_candump(&f, out, sizeof(out), NULL), TRK_E_ARG);
    f.has_ap = 0;
    assert_int_equal(trka_encode_candump(&f, out, sizeof(out), &n), TRK_E_ARG);
    f = short_frame();
    f.ap = 0;
    assert_int_equal(trka_encode_candump(&f, out, sizeof(out), &n), TRK_E_RANGE);
    /* A negative device time is written as 0; a time kind of none too. */
    f = short_frame();
    f.t = -5;
    f.t_kind = TRKA_T_DEVICE;
    assert_int_equal(trka_encode_candump(&f, out, sizeof(out), &n), TRK_OK);
    assert_memory_equal(out, "(0.000000) can0 487#020100C400\n", n);
    f.t = 1500000;
    f.t_kind = TRKA_T_UNIX;
    f.tag = 0x0102030405060708u;
    f.tag_mode = TRKA_ADDR_EXT;
    assert_int_equal(trka_encode_candump(&f, out, sizeof(out), &n), TRK_OK);
    /* Long report: mark 0x15, node 7, seq 0, RSSI 0xC4 in the 29-bit id; the tag in the data. */
    assert_int_equal(n, strlen("(1.500000) can0 0A8700C4#0807060504030201\n"));
    assert_memory_equal(out, "(1.500000) can0 0A8700C4#0807060504030201\n", n);
}

static void test_can_encode_args(void **state)
{
    trka_can_msg_t m;
    uint8_t raw[TRKA_CAN_FRAME_SIZE];
    trka_frame_t f = short_frame();
    (void)state;
    assert_int_equal(trka_can_encode(NULL, &m), TRK_E_ARG);
    assert_int_equal(trka_can_encode(&f, NULL), TRK_E_ARG);
    f.tag_mode = TRKA_ADDR_BLE;
    assert_int_equal(trka_can_encode(&f, &m), TRK_E_ARG);
    f = short_frame();
    f.tag = 0x10000;
    assert_int_equal(trka_can_encode(&f, &m), TRK_E_RANGE);
    f = short_frame();
    f.rssi_dbm = 127.5f;
    assert_int_equal(trka_can_encode(&f, &m), TRK_E_RANGE);
    f.rssi_dbm = NAN;
    assert_int_equal(trka_can_encode(&f, &m), TRK_E_RANGE);
    /* Positive RSS rounds half away from zero like the negative ones. */
    f.rssi_dbm = 3.5f;
    assert_int_equal(trka_can_encode(&f, &m), TRK_OK);
    assert_int_equal(m.data[3], 4);
    assert_int_equal(m.dlc, 5);
    assert_int_equal(trka_can_to_raw(NULL, raw, sizeof(raw)), TRK_E_ARG);
    assert_int_equal(trka_can_to_raw(&m, NULL, sizeof(raw)), TRK_E_ARG);
    assert_int_equal(trka_can_to_raw(&m, raw, sizeof(raw) - 1), TRK_E_NOMEM);
    m.rtr = 1;
    assert_int_equal(trka_can_to_raw(&m, raw, sizeof(raw)), TRK_OK);
    assert_int_equal(raw[3] & 0x40, 0x40); /* CAN_RTR_FLAG, little-endian id word */
    m.dlc = 9;
    assert_int_equal(trka_can_to_raw(&m, raw, sizeof(raw)), TRK_E_ARG);
}

static void test_csv_rows(void **state)
{
    uint8_t out[TRKA_BUF_SIZE];
    trka_frame_t f = short_frame();
    size_t n;
    (void)state;
    assert_int_equal(trka_encode_csv(NULL, out, sizeof(out), &n), TRK_E_ARG);
    assert_int_equal(trka_encode_csv(&f, NULL, sizeof(out), &n), TRK_E_ARG);
    assert_int_equal(trka_encode_csv(&f, out, sizeof(out), NULL), TRK_E_ARG);
    f.has_ap = 0;
    assert_int_equal(trka_encode_csv(&f, out, sizeof(out), &n), TRK_E_ARG);
    f = short_frame();
    f.tag_mode = TRKA_ADDR_NONE;
    assert_int_equal(trka_encode_csv(&f, out, sizeof(out), &n), TRK_E_ARG);
    /* RSS -200..100 dBm; NaN is out of range too. */
    f = short_frame();
    f.rssi_dbm = -200.5f;
    assert_int_equal(trka_encode_csv(&f, out, sizeof(out), &n), TRK_E_RANGE);
    f.rssi_dbm = 100.5f;
    assert_int_equal(trka_encode_csv(&f, out, sizeof(out), &n), TRK_E_RANGE);
    f.rssi_dbm = NAN;
    assert_int_equal(trka_encode_csv(&f, out, sizeof(out), &n), TRK_E_RANGE);
    /* Trailing zeros go, and the point with them: -60, -67.5, 0. */
    f.rssi_dbm = -60.0f;
    assert_int_equal(trka_encode_csv(&f, out, sizeof(out), &n), TRK_OK);
    assert_memory_equal(out, "0.000000,7,0x0102,-60,,,\n", n);
    f.rssi_dbm = -67.5f;
    assert_int_equal(trka_encode_csv(&f, out, sizeof(out), &n), TRK_OK);
    assert_memory_equal(out, "0.000000,7,0x0102,-67.5,,,\n", n);
    f = full_frame();
    f.rssi_dbm = 0.0f;
    f.t_kind = TRKA_T_UNIX;
    assert_int_equal(trka_encode_csv(&f, out, sizeof(out), &n), TRK_OK);
    assert_memory_equal(out, "1.234567,7,0x0102,0,105,93,15\n", n);
}

static void test_node_args(void **state)
{
    uint8_t out[TRKA_BUF_SIZE];
    trka_frame_t f = short_frame();
    size_t n;
    (void)state;
    assert_int_equal(trka_encode_node(NULL, out, sizeof(out), &n), TRK_E_ARG);
    assert_int_equal(trka_encode_node(&f, NULL, sizeof(out), &n), TRK_E_ARG);
    assert_int_equal(trka_encode_node(&f, out, sizeof(out), NULL), TRK_E_ARG);
    f.has_ap = 0;
    assert_int_equal(trka_encode_node(&f, out, sizeof(out), &n), TRK_E_ARG);
    f = short_frame();
    f.tag_mode = TRKA_ADDR_BLE;
    assert_int_equal(trka_encode_node(&f, out, sizeof(out), &n), TRK_E_ARG);
    f = short_frame();
    f.rssi_dbm = -129.0f;
    assert_int_equal(trka_encode_node(&f, out, sizeof(out), &n), TRK_E_RANGE);
    /* trka_encode() checks its own arguments before the adapter's. */
    f = short_frame();
    assert_int_equal(trka_encode(NULL, &f, out, sizeof(out), &n), TRK_E_ARG);
    assert_int_equal(trka_encode(trka_adapter_find("node"), NULL, out, sizeof(out), &n), TRK_E_ARG);
    assert_int_equal(trka_encode(trka_adapter_find("node"), &f, NULL, sizeof(out), &n), TRK_E_ARG);
    assert_int_equal(trka_encode(trka_adapter_find("node"), &f, out, sizeof(out), NULL), TRK_E_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_capacity), cmocka_unit_test(test_nrf_fields),
        cmocka_unit_test(test_sniffer_args),   cmocka_unit_test(test_ti_time),
        cmocka_unit_test(test_xbee_limits),    cmocka_unit_test(test_xbee_escapes),
        cmocka_unit_test(test_candump_lines),  cmocka_unit_test(test_can_encode_args),
        cmocka_unit_test(test_csv_rows),       cmocka_unit_test(test_node_args),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
