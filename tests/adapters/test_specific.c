/* Adapter-specific behaviour on altered example packets and hand-written lines: nRF time
 * wrap, bad and overlong lines, TI FCS, CRC flag and frequency command, bad and truncated XBee
 * and node packets, bad candump lines, CSV header variants. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "common.h"
#include "examples.h"
#include "trka/adapter.h"

static trka_counters_t feed_str(const char *adapter, const char *text, sink_t *s)
{
    return run_chunked(adapter, (const uint8_t *)text, strlen(text), 0, s);
}

static void test_nrf_time_wrap(void **state)
{
    sink_t s;
    trka_counters_t k = feed_str("nrf",
                                 "received: 41885d3412ffff010068690000 power: -60 lqi: 1 time: 4294967000\n"
                                 "received: 41885e3412ffff010068690000 power: -60 lqi: 1 time: 300\n"
                                 "received: 41885f3412ffff010068690000 power: -60 lqi: 1 time: 900\n",
                                 &s);
    (void)state;
    assert_int_equal(k.frames_good, 3);
    assert_int_equal(s.f[0].t, 4294967000);
    assert_int_equal(s.f[1].t, 4294967296 + 300);
    assert_int_equal(s.f[2].t, 4294967296 + 900);
}

static void test_nrf_bad_lines(void **state)
{
    static const char *bad[] = {
        "received: 41885d3412ffff01006869000 power: -60 lqi: 1 time: 5\n", /* odd hex */
        "received: 41885d3412ffff010068690000 power: -600 lqi: 1 time: 5\n",
        "received: 41885d3412ffff010068690000 power: -60 lqi: 256 time: 5\n",
        "received: 41885d3412ffff010068690000 power: x lqi: 1 time: 5\n",
        "received: 41885d3412ffff010068690000 power: -60x lqi: 1 time: 5\n",
        "received: 4188 power: -60 lqi: 1 time: 5\n",        /* too short */
        "received: 41b85d3412ffff010068690000 power: -60\n", /* frame version 3 */
    };
    size_t i;
    sink_t s;
    (void)state;
    for (i = 0; i < N(bad); i++) {
        trka_counters_t k = feed_str("nrf", bad[i], &s);
        assert_int_equal(k.frames_bad, 1);
        assert_int_equal(k.frames_good, 0);
    }
    /* a frame type the MAC decoder does not know (6: fragment) is ignored, not bad */
    {
        trka_counters_t k = feed_str("nrf", "received: 46885d3412ffff010068690000 power: -60\n", &s);
        assert_int_equal(k.frames_bad, 0);
        assert_int_equal(k.frames_ignored, 1);
    }
    /* lqi and time are optional; the last line may lack its newline */
    assert_int_equal(feed_str("nrf", "received: 41885d3412ffff010068690000 power: -60", &s).frames_good, 1);
    assert_int_equal(s.f[0].has_lqi, 0);
    assert_int_equal(s.f[0].t_kind, TRKA_T_NONE);
}

static void test_long_line(void **state)
{
    char line[1200];
    sink_t s;
    trka_counters_t k;
    size_t i;
    (void)state;
    memcpy(line, "received: ", 10);
    for (i = 10; i < 1000; i++) {
        line[i] = 'a';
    }
    line[1000] = '\n';
    memcpy(line + 1001, "received: 41885d3412ffff010068690000 power: -60\n", 49);
    line[1050] = '\0';
    k = feed_str("nrf", line, &s);
    assert_int_equal(k.frames_good, 1);
    assert_true(k.frames_bad >= 1);
}

static void test_ti_fcs_and_crc_flag(void **state)
{
    uint8_t b[sizeof(ti2)];
    trka_parser_t p;
    sink_t s;
    (void)state;
    memcpy(b, ti2, sizeof(b));
    b[23] ^= 0xFF; /* FCS */
    assert_int_equal(run_chunked("ti", b, sizeof(b), 0, &s).frames_bad, 1);
    memset(&s, 0, sizeof(s));
    assert_int_equal(trka_parser_init(&p, trka_adapter_find("ti"), sink_fn, &s), TRK_OK);
    assert_int_equal(trka_parser_set_options(&p, TRKA_OPT_NO_FCS), TRK_OK);
    assert_int_equal(trka_parser_feed(&p, b, sizeof(b)), TRK_OK);
    assert_int_equal(s.n, 1);
    memcpy(b, ti2, sizeof(b));
    b[26] = 0x00; /* status: CRC failed */
    assert_int_equal(run_chunked("ti", b, sizeof(b), 0, &s).frames_bad, 1);
    assert_int_equal(p.last_error, TRK_OK);
    assert_int_equal(trka_parser_feed(&p, b, sizeof(b)), TRK_OK);
    assert_int_equal(p.last_error, TRK_E_CHECKSUM);
    assert_int_equal(p.last_error_offset, sizeof(b));
}

static void test_ti_cfg_frequency(void **state)
{
    /* host command "cfg frequency" 2425 MHz (channel 15), then a data packet */
    uint8_t b[9 + 4 + sizeof(ti2)];
    uint8_t sum = 0;
    size_t i;
    sink_t s;
    const uint8_t cfg[] = {0x40, 0x53, 0x45, 0x04, 0x00, 0x79, 0x09, 0x00, 0x00};
    (void)state;
    memcpy(b, cfg, sizeof(cfg));
    for (i = 2; i < sizeof(cfg); i++) {
        sum = (uint8_t)(sum + cfg[i]);
    }
    b[9] = sum;
    b[10] = 0x40;
    b[11] = 0x45;
    memcpy(b + 12, ti2, sizeof(ti2));
    assert_int_equal(run_chunked("ti", b, 12 + sizeof(ti2), 0, &s).frames_ignored, 1);
    assert_int_equal(s.n, 1);
    assert_int_equal(s.f[0].channel, 15);
}

static void test_xbee_bad(void **state)
{
    uint8_t b[sizeof(xb1)];
    sink_t s;
    trka_counters_t k;
    (void)state;
    memcpy(b, xb1, sizeof(b));
    b[sizeof(b) - 1] ^= 1;
    k = run_chunked("xbee", b, sizeof(b), 0, &s);
    assert_int_equal(k.frames_bad, 1);
    assert_int_equal(k.frames_good, 0);
    /* mode 1 bytes read as mode 2: the unescaped 7D swallows the checksum -> bad */
    k = run_chunked("xbee2", xb1, sizeof(xb1), 0, &s);
    assert_int_equal(k.frames_good, 0);
}

static void test_truncated_at_end(void **state)
{
    /* xbee: a header claiming 200 bytes, cut by the end of the stream, with a whole frame in
     * the bytes it claimed: the cut one is bad, the inner one is found at finish */
    uint8_t b[3 + sizeof(xb1)];
    uint8_t n2[sizeof(nd1) + 10];
    sink_t s;
    trka_counters_t k;
    (void)state;
    b[0] = 0x7E;
    b[1] = 0x00;
    b[2] = 0xC8;
    memcpy(b + 3, xb1, sizeof(xb1));
    k = run_chunked("xbee", b, sizeof(b), 0, &s);
    assert_int_equal(k.frames_bad, 1);
    assert_int_equal(k.frames_good, 1);
    assert_frame_eq(&xb_want[0], &s.f[0]);
    /* node: a whole packet, then the first 10 bytes of another */
    memcpy(n2, nd1, sizeof(nd1));
    memcpy(n2 + sizeof(nd1), nd1, 10);
    k = run_chunked("node", n2, sizeof(n2), 3, &s);
    assert_int_equal(k.frames_good, 2);
    assert_int_equal(k.frames_bad, 1);
    assert_int_equal(k.bytes_skipped, 9);
}

static void test_node_bad(void **state)
{
    uint8_t b[sizeof(nd1)];
    sink_t s;
    trka_counters_t k;
    (void)state;
    memcpy(b, nd1, sizeof(b));
    b[2] = 2; /* version */
    k = run_chunked("node", b, sizeof(b), 0, &s);
    assert_int_equal(k.frames_bad, 1);
    assert_int_equal(s.n, 0);
    memcpy(b, nd1, sizeof(b));
    b[20] ^= 0x10; /* tag byte: CRC must fail */
    k = run_chunked("node", b, sizeof(b), 0, &s);
    assert_int_equal(k.frames_bad, 1);
    assert_int_equal(s.n, 0);
}

static void test_candump_bad(void **state)
{
    static const char *bad[] = {
        "(1700000000.1) can0 481#F4115D\n",             /* DLC 3 < 5 */
        "(1700000000.1) can0 480#F4115DC469\n",         /* node id 0 */
        "(1700000000.1) can0 4810#F4115DC469\n",        /* 4 hex digits */
        "(1700000000.1) can0 481#F4115DC46\n",          /* odd data */
        "(1700000000.1) can0 481#F4115DC469AABBCCDD\n", /* 9 bytes */
        "(1700000000.1 can0 481#F4115DC469\n",
        "(x) can0 481#F4115DC469\n",
    };
    size_t i;
    sink_t s;
    (void)state;
    for (i = 0; i < N(bad); i++) {
        trka_counters_t k = feed_str("candump", bad[i], &s);
        assert_int_equal(k.frames_bad, 1);
        assert_int_equal(k.frames_good, 0);
    }
    assert_int_equal(feed_str("candump", "(1.0) can0 481#R\n(1.0) can0 481##1F4\n", &s).frames_ignored, 2);
}

static void test_csv_variants(void **state)
{
    sink_t s;
    trka_counters_t k;
    (void)state;
    /* no header: default column order; a later header changes it */
    k = feed_str("csv",
                 "5,1,0x0001,-60\n"
                 "tag,rssi,ap,t,extra\n"
                 "0x0002,-61,9,6,zzz\n"
                 "bogus,header\n"
                 "0x0003,-62,9,7,zzz\n",
                 &s);
    assert_int_equal(k.frames_good, 3);
    assert_int_equal(k.frames_bad, 1);
    assert_int_equal(s.f[1].tag, 2);
    assert_int_equal(s.f[1].ap, 9);
    assert_int_equal(s.f[1].t, 6000000);
    assert_int_equal(s.f[2].tag, 3);
    /* a header without rssi is bad; the row then has the default columns and lacks rssi */
    k = feed_str("csv", "t,ap,tag\n1,2,0x1\n", &s);
    assert_int_equal(k.frames_bad, 2);
    /* a data row starting with a letter is not a header */
    k = feed_str("csv", "tag,t,ap,rssi\naa:bb:cc:dd:ee:ff:00:11,5,1,-60\n", &s);
    assert_int_equal(k.frames_good, 1);
    assert_int_equal(s.f[0].tag, 0xAABBCCDDEEFF0011u);
    assert_int_equal(s.f[0].tag_mode, TRKA_ADDR_EXT);
    k = feed_str("csv", "t,ap,tag,rssi\n1,2,0x1,\n1,2,zz,-3\n1,4294967296,1,-3\n1,2,1,-3x\n", &s);
    assert_int_equal(k.frames_bad, 4);
    assert_int_equal(k.frames_good, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nrf_time_wrap),    cmocka_unit_test(test_nrf_bad_lines),
        cmocka_unit_test(test_long_line),        cmocka_unit_test(test_ti_fcs_and_crc_flag),
        cmocka_unit_test(test_ti_cfg_frequency), cmocka_unit_test(test_xbee_bad),
        cmocka_unit_test(test_truncated_at_end), cmocka_unit_test(test_node_bad),
        cmocka_unit_test(test_candump_bad),      cmocka_unit_test(test_csv_variants),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
