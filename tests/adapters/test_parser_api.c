/* The parser driver's contract (trka/adapter.h): argument checks of every entry point, the
 * state errors, pull mode with the smallest output, the MPDU accessor, wrong-adapter
 * detection; then malformed input per adapter: which packets are bad, ignored or skipped,
 * the status and detail of the last error and its byte offset. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "common.h"
#include "trka/adapter.h"
#include "trka/encode.h"

#define N(x) (sizeof(x) / sizeof((x)[0]))

static trka_parser_t g_p;
static sink_t g_s;

/* Parse all of in with the adapter into g_p / g_s; returns the counters. */
static trka_counters_t parse(const char *adapter, const void *in, size_t len)
{
    trka_counters_t c;
    memset(&g_s, 0, sizeof(g_s));
    assert_int_equal(trka_parser_init(&g_p, trka_adapter_find(adapter), sink_fn, &g_s), TRK_OK);
    assert_int_equal(trka_parser_feed(&g_p, in, len), TRK_OK);
    assert_int_equal(trka_parser_finish(&g_p), TRK_OK);
    assert_int_equal(trka_parser_counters(&g_p, &c), TRK_OK);
    return c;
}

static trka_counters_t parse_str(const char *adapter, const char *text)
{
    return parse(adapter, text, strlen(text));
}

static void test_argument_checks(void **state)
{
    trka_parser_t p;
    trka_frame_t out[TRKA_MAX_FRAMES_PER_PACKET];
    trka_counters_t c;
    trka_ap_name_t names[1] = {{"door", 3}};
    const uint8_t *mpdu;
    size_t used, n, len;
    int fcs;
    uint8_t b = 0;
    (void)state;
    assert_string_equal(trka_adapter_description(NULL), "");
    assert_int_equal(trka_parser_init(&p, NULL, NULL, NULL), TRK_E_ARG);
    assert_int_equal(trka_parser_init(&p, trka_adapter_find("csv"), NULL, NULL), TRK_OK);
    assert_int_equal(trka_parser_set_error_fn(NULL, NULL), TRK_E_ARG);
    assert_int_equal(trka_parser_set_error_fn(&p, NULL), TRK_OK);
    assert_int_equal(trka_parser_set_options(NULL, 0), TRK_E_ARG);
    assert_int_equal(trka_parser_set_options(&p, 1u << 2), TRK_E_ARG);
    assert_int_equal(trka_parser_set_options(&p, TRKA_OPT_NO_FCS | TRKA_OPT_KEEP_BAD_CRC), TRK_OK);
    assert_int_equal(trka_parser_set_ap_names(NULL, names, 1), TRK_E_ARG);
    assert_int_equal(trka_parser_set_ap_names(&p, NULL, 1), TRK_E_ARG);
    assert_int_equal(trka_parser_set_ap_names(&p, NULL, 0), TRK_OK);
    assert_int_equal(trka_parser_set_channel(NULL, 11), TRK_E_ARG);
    assert_int_equal(trka_parser_set_channel(&p, 27), TRK_E_ARG);
    assert_int_equal(trka_parser_set_channel(&p, 26), TRK_OK);
    assert_int_equal(trka_parser_counters(NULL, &c), TRK_E_ARG);
    assert_int_equal(trka_parser_counters(&p, NULL), TRK_E_ARG);
    assert_string_equal(trka_parser_error_detail(NULL), "");
    assert_string_equal(trka_parser_error_detail(&p), "");
    /* Feeding and finishing need a frame callback; pull mode does not. */
    assert_int_equal(trka_parser_feed(NULL, &b, 1), TRK_E_ARG);
    assert_int_equal(trka_parser_feed(&p, NULL, 1), TRK_E_ARG);
    assert_int_equal(trka_parser_feed(&p, NULL, 0), TRK_E_STATE);
    assert_int_equal(trka_parser_finish(NULL), TRK_E_ARG);
    assert_int_equal(trka_parser_finish(&p), TRK_E_STATE);
    assert_int_equal(trka_parser_pull(NULL, &b, 1, &used, out, N(out), &n), TRK_E_ARG);
    assert_int_equal(trka_parser_pull(&p, NULL, 1, &used, out, N(out), &n), TRK_E_ARG);
    assert_int_equal(trka_parser_pull(&p, &b, 1, NULL, out, N(out), &n), TRK_E_ARG);
    assert_int_equal(trka_parser_pull(&p, &b, 1, &used, NULL, N(out), &n), TRK_E_ARG);
    assert_int_equal(trka_parser_pull(&p, &b, 1, &used, out, N(out), NULL), TRK_E_ARG);
    assert_int_equal(trka_parser_pull(&p, NULL, 0, &used, out, N(out), &n), TRK_OK);
    assert_int_equal(n, 0);
    assert_int_equal(trka_parser_pull_finish(NULL, out, N(out), &n), TRK_E_ARG);
    assert_int_equal(trka_parser_pull_finish(&p, NULL, N(out), &n), TRK_E_ARG);
    assert_int_equal(trka_parser_pull_finish(&p, out, N(out), NULL), TRK_E_ARG);
    assert_int_equal(trka_parser_mpdu(NULL, &mpdu, &len, &fcs), TRK_E_ARG);
    assert_int_equal(trka_parser_mpdu(&p, NULL, &len, &fcs), TRK_E_ARG);
    assert_int_equal(trka_parser_mpdu(&p, &mpdu, NULL, &fcs), TRK_E_ARG);
    assert_int_equal(trka_parser_mpdu(&p, &mpdu, &len, NULL), TRK_E_ARG);
    /* Outside a frame callback there is no frame being delivered. */
    assert_int_equal(trka_parser_mpdu(&p, &mpdu, &len, &fcs), TRK_E_EMPTY);
    assert_int_equal(trka_parser_wrong_adapter(NULL), 0);
    assert_int_equal(trka_parser_wrong_adapter(&p), 0); /* nothing fed */
}

/* Pull mode through the smallest output array: every frame arrives, none twice. */
static void test_pull_many_per_call(void **state)
{
    trka_parser_t p;
    trka_frame_t out[TRKA_MAX_FRAMES_PER_PACKET], f;
    uint8_t in[4096];
    size_t len = 0, n, used, off = 0, got = 0, k, calls = 0;
    (void)state;
    memset(&f, 0, sizeof(f));
    f.tag_mode = TRKA_ADDR_SHORT;
    f.rssi_dbm = -70.0f;
    f.ap = 2;
    f.has_ap = 1;
    for (k = 0; k < 100; k++) {
        f.tag = k + 1;
        assert_int_equal(trka_encode_csv(&f, in + len, sizeof(in) - len, &n), TRK_OK);
        len += n;
    }
    assert_int_equal(trka_parser_init(&p, trka_adapter_find("csv"), NULL, NULL), TRK_OK);
    while (off < len || n > 0) {
        assert_int_equal(trka_parser_pull(&p, in + off, len - off, &used, out, N(out), &n), TRK_OK);
        for (k = 0; k < n; k++) {
            assert_int_equal(out[k].tag, got + k + 1);
        }
        got += n;
        off += used;
        calls++;
    }
    assert_int_equal(got, 100);
    assert_true(calls >= 100 / N(out)); /* the output capacity bounded each call */
}

static int g_mpdu_st;
static size_t g_mpdu_len;

static void mpdu_fn(void *user, const trka_frame_t *f)
{
    const uint8_t *m;
    int fcs;
    (void)f;
    g_mpdu_st = trka_parser_mpdu(user, &m, &g_mpdu_len, &fcs);
}

/* Adapters that carry decoded fields only have no MPDU to give, even in the callback. */
static void test_mpdu_in_callback(void **state)
{
    trka_parser_t p;
    trka_frame_t f;
    uint8_t buf[64];
    size_t n;
    (void)state;
    memset(&f, 0, sizeof(f));
    f.tag = 0x0102;
    f.tag_mode = TRKA_ADDR_SHORT;
    f.rssi_dbm = -50.0f;
    assert_int_equal(trka_encode(trka_adapter_find("xbee"), &f, buf, sizeof(buf), &n), TRK_OK);
    assert_int_equal(trka_parser_init(&p, trka_adapter_find("xbee"), mpdu_fn, &p), TRK_OK);
    g_mpdu_st = 1;
    assert_int_equal(trka_parser_feed(&p, buf, n), TRK_OK);
    assert_int_equal(g_mpdu_st, TRK_E_EMPTY);
    assert_int_equal(trka_encode(trka_adapter_find("sensniff"), &f, buf, sizeof(buf), &n), TRK_OK);
    assert_int_equal(trka_parser_init(&p, trka_adapter_find("sensniff"), mpdu_fn, &p), TRK_OK);
    assert_int_equal(trka_parser_feed(&p, buf, n), TRK_OK);
    assert_int_equal(g_mpdu_st, TRK_OK);
    assert_int_equal(g_mpdu_len, n - 8 - 2); /* header and the two status bytes */
}

static void test_wrong_adapter(void **state)
{
    trka_counters_t c;
    (void)state;
    c = parse_str("xbee", "just some text\n");
    assert_int_equal(c.bytes_skipped, 15);
    assert_int_equal(trka_parser_wrong_adapter(&g_p), 1);
    c = parse_str("csv", "1,2,0x1,-50\n");
    assert_int_equal(c.frames_good, 1);
    assert_int_equal(trka_parser_wrong_adapter(&g_p), 0);
}

typedef struct line_case {
    const char *in;
    unsigned good, bad, ignored;
    trk_status_t err;   /* last_error when bad > 0 */
    const char *detail; /* expected detail, NULL: not checked */
} line_case_t;

static void run_cases(const char *adapter, const line_case_t *cs, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        trka_counters_t c = parse_str(adapter, cs[i].in);
        if (c.frames_good != cs[i].good || c.frames_bad != cs[i].bad || c.frames_ignored != cs[i].ignored) {
            fail_msg("%s case %zu '%s': good %u bad %u ignored %u", adapter, i, cs[i].in,
                     (unsigned)c.frames_good, (unsigned)c.frames_bad, (unsigned)c.frames_ignored);
        }
        if (cs[i].bad > 0) {
            assert_int_equal(g_p.last_error, cs[i].err);
        }
        if (cs[i].detail != NULL) {
            assert_string_equal(trka_parser_error_detail(&g_p), cs[i].detail);
        }
    }
}

static void test_csv_fields(void **state)
{
    static const line_case_t cs[] = {
        {"time,node,tag,rss\n1,2,0x1,-50\n", 1, 0, 1, TRK_OK, NULL},
        {"timestamp,ap,tag,rssi_dbm,lqi,seq,channel\n1,2,0x1,-50,200,7,0\n", 1, 0, 1, TRK_OK, NULL},
        {"T,AP,Tag,RSSI\n1,2,0x1,-50\n", 1, 0, 1, TRK_OK, NULL},
        /* a repeated column: the first one wins, the second is ignored */
        {"t,ap,tag,rssi,rssi\n1,2,0x1,-50,junk\n", 1, 0, 1, TRK_OK, NULL},
        /* a header without a required column is bad; the defaults stay in force */
        {"t,ap,tag\n1,2,0x1,-50\n", 1, 1, 0, TRK_E_FORMAT, ""},
        {"1 , 2\t, 0x1 ,-50\t\n", 1, 0, 0, TRK_OK, NULL},
        {"1,0x10,0x1,-50\n", 1, 0, 0, TRK_OK, NULL},
        {"1,0X1F,0x1,-50\n", 1, 0, 0, TRK_OK, NULL},
        {"1,0x1ffffffff,0x1,-50\n", 0, 1, 0, TRK_E_FORMAT, "column 2 (ap): '0x1ffffffff'"},
        {"1,0x00000000000000001,0x1,-50\n", 0, 1, 0, TRK_E_FORMAT, NULL},
        {"1,0xzz,0x1,-50\n", 0, 1, 0, TRK_E_FORMAT, "column 2 (ap): '0xzz'"},
        {"1,2x,0x1,-50\n", 0, 1, 0, TRK_E_FORMAT, "column 2 (ap): '2x'"},
        {"1,2,0x1,-200\n1,2,0x1,100\n", 2, 0, 0, TRK_OK, NULL},
        {"1,2,0x1,-200.5\n", 0, 1, 0, TRK_E_FORMAT, "column 4 (rssi): '-200.5'"},
        {"1,2,0x1,100.5\n", 0, 1, 0, TRK_E_FORMAT, "column 4 (rssi): '100.5'"},
        {"1,2,0x1,-5x\n", 0, 1, 0, TRK_E_FORMAT, "column 4 (rssi): '-5x'"},
        {"1x,2,0x1,-50\n", 0, 1, 0, TRK_E_FORMAT, "column 1 (t): '1x'"},
        {"1,2,0x1,-50,256\n", 0, 1, 0, TRK_E_FORMAT, "column 5 (lqi): '256'"},
        {"1,2,0x1,-50,1,256\n", 0, 1, 0, TRK_E_FORMAT, "column 6 (seq): '256'"},
        {"1,2,0x1,-50,1,2,27\n", 0, 1, 0, TRK_E_FORMAT, "column 7 (channel): '27'"},
        /* a value longer than 20 bytes is cut in the detail; control bytes show as '?' */
        {"1,2,0x1,-50,123456789012345678901234\n", 0, 1, 0, TRK_E_FORMAT,
         "column 5 (lqi): '12345678901234567890...'"},
        {"1,2,\x01zz,-50\n", 0, 1, 0, TRK_E_FORMAT, "column 3 (tag): '?zz'"},
        {"1,2,0x1\n", 0, 1, 0, TRK_E_FORMAT, "no value in column rssi"},
        {",2,0x1,-50\n", 0, 1, 0, TRK_E_FORMAT, "no value in column t"},
        {"1,,0x1,-50\n", 0, 1, 0, TRK_E_FORMAT, "no value in column ap"},
        {"   \n# note\n\n", 0, 0, 0, TRK_OK, NULL},
    };
    (void)state;
    run_cases("csv", cs, N(cs));
}

/* More header columns than the parser keeps: the rest are dropped; required ones must come
 * first. */
static void test_csv_wide_header(void **state)
{
    char line[512];
    size_t i, pos;
    trka_counters_t c;
    (void)state;
    pos = (size_t)sprintf(line, "t,ap,tag,rssi");
    for (i = 0; i < TRKA_CSV_MAX_COLS + 4; i++) {
        pos += (size_t)sprintf(line + pos, ",x%zu", i);
    }
    sprintf(line + pos, "\n1,2,0x1,-50\n");
    c = parse_str("csv", line);
    assert_int_equal(c.frames_good, 1);
    assert_int_equal(c.frames_ignored, 1);
    /* A line over TRKA_LINE_MAX is bad with TRK_E_RANGE (the byte after the limit starts
     * the next line: here the newline, a blank line). */
    memset(line, '1', TRKA_LINE_MAX + 1);
    line[TRKA_LINE_MAX + 1] = '\n';
    line[TRKA_LINE_MAX + 2] = '\0';
    c = parse_str("csv", line);
    assert_int_equal(c.frames_bad, 1);
    assert_int_equal(g_p.last_error_offset, 0);
    assert_int_equal(g_p.last_error, TRK_E_RANGE);
}

static void test_candump_lines(void **state)
{
    static const line_case_t cs[] = {
        {"(1.000000) can0 487#020100C400\n", 1, 0, 0, TRK_OK, NULL},
        {"(1.000000) can0 487#02.01.00.C4.00.\n", 1, 0, 0, TRK_OK, NULL},
        {"(1.000000)\tvcan0\t487#020100C400  T\n", 1, 0, 0, TRK_OK, NULL},
        {"(1.000000) can0 487#020100C400 R", 1, 0, 0, TRK_OK, NULL},
        {"(1.000000) can0 487#020100C400 X\n", 0, 1, 0, TRK_E_FORMAT, NULL},
        {"(1.000000) can0 487#020100C400 RT\n", 0, 1, 0, TRK_E_FORMAT, NULL},
        {"(-1.000000) can0 487#020100C400\n", 0, 1, 0, TRK_E_FORMAT, NULL},
        {"(1.000000 can0 487#020100C400\n", 0, 1, 0, TRK_E_FORMAT, NULL},
        {"(1.000000)can0 487#020100C400\n", 0, 1, 0, TRK_E_FORMAT, NULL},
        {"(1.000000) averyveryverylongname 487#020100C400\n", 0, 1, 0, TRK_E_FORMAT, NULL},
        {"(1.000000) can0 1234567890#00\n", 0, 1, 0, TRK_E_FORMAT, NULL},
        {"(1.000000) can0 48#00\n", 0, 1, 0, TRK_E_FORMAT, NULL},
        {"(1.000000) can0 487\n", 0, 1, 0, TRK_E_FORMAT, NULL},
        {"(1.000000) can0 800#00\n", 0, 1, 0, TRK_E_FORMAT, NULL},
        {"(1.000000) can0 4FFFFFFF#00\n", 0, 1, 0, TRK_E_FORMAT, NULL},
        {"(1.000000) can0 20000001#00\n", 0, 0, 1, TRK_OK, NULL},      /* error frame */
        {"(1.000000) can0 487##1020100C400\n", 0, 0, 1, TRK_OK, NULL}, /* CAN FD */
        {"(1.000000) can0 487#R\n", 0, 0, 1, TRK_OK, NULL},            /* remote request */
        {"(1.000000) can0 487#r5\n", 0, 0, 1, TRK_OK, NULL},
        {"(1.000000) can0 487#0201\n", 0, 1, 0, TRK_E_FORMAT, NULL}, /* too short a report */
        {"(1.000000) can0 487#02010\n", 0, 1, 0, TRK_E_FORMAT, NULL},
        {"(1.000000) can0 487#0201zz\n", 0, 1, 0, TRK_E_FORMAT, NULL},
        {"(1.000000) can0 487#000102030405060708\n", 0, 1, 0, TRK_E_FORMAT, NULL},
        {"(1.000000) can0 0A8700C4#0807060504030201_9\n", 1, 0, 0, TRK_OK, NULL},
        {"(1.000000) can0 0A8700C4#0807060504030201_\n", 0, 1, 0, TRK_E_FORMAT, NULL},
        {"(1.000000) can0 0A8700C4#0807060504030201_x\n", 0, 1, 0, TRK_E_FORMAT, NULL},
        /* a line cut by the next '(' ends there, trailing blanks dropped */
        {"(1.000000) can0 487#020100C400  (2.000000) can0 487#020100C400\n", 2, 0, 0, TRK_OK, NULL},
        {"  (1.000000) can0 487#020100C400\n", 1, 0, 0, TRK_OK, NULL},
        {"# comment\n\n", 0, 0, 0, TRK_OK, NULL},
    };
    char longl[TRKA_LINE_MAX + 40];
    trka_counters_t c;
    (void)state;
    run_cases("candump", cs, N(cs));
    /* An over-long line is bad when it starts like a record, skipped otherwise. */
    memset(longl, 'a', sizeof(longl));
    longl[0] = '(';
    longl[sizeof(longl) - 2] = '\n';
    longl[sizeof(longl) - 1] = '\0';
    c = parse_str("candump", longl);
    assert_int_equal(c.frames_bad, 1);
    assert_int_equal(g_p.last_error, TRK_E_RANGE);
    longl[0] = 'x';
    c = parse_str("candump", longl);
    assert_int_equal(c.frames_bad, 0);
    assert_int_equal(c.frames_good, 0);
}

static void test_nrf_lines(void **state)
{
    static const line_case_t cs[] = {
        {"received: 41885d3412ffff01006869c469 power: -60 lqi: 105 time: 1\n", 1, 0, 0, TRK_OK, NULL},
        {"received: 41885d3412ffff01006869c469\tpower: -60\tlqi: 105\ttime: 1  \n", 1, 0, 0, TRK_OK, NULL},
        {"received: 41885d3412ffff01006869c469 power: -129 lqi: 105 time: 1\n", 0, 1, 0, TRK_E_FORMAT, NULL},
        {"received: 41885d3412ffff01006869c469 power: 128 lqi: 105 time: 1\n", 0, 1, 0, TRK_E_FORMAT, NULL},
        {"received: 41885d3412ffff01006869c469 power: -60 lqi: 256 time: 1\n", 0, 1, 0, TRK_E_FORMAT, NULL},
        {"received: 41885d3412ffff01006869c469 power: -60x lqi: 1 time: 1\n", 0, 1, 0, TRK_E_FORMAT, NULL},
        {"received: 4188 power: -60 lqi: 1 time: 1\n", 0, 1, 0, TRK_E_FORMAT, NULL},
        {"received: 41885d3412ffff01006869c469x power: -60 lqi: 1 time: 1\n", 0, 1, 0, TRK_E_FORMAT, NULL},
    };
    char line[600];
    size_t pos, i;
    trka_counters_t c;
    (void)state;
    run_cases("nrf", cs, N(cs));
    /* More hex than a PSDU holds (127 bytes + 2) is bad. */
    pos = (size_t)sprintf(line, "received: ");
    for (i = 0; i < 130; i++) {
        pos += (size_t)sprintf(line + pos, "41");
    }
    sprintf(line + pos, " power: -60 lqi: 1 time: 1\n");
    c = parse_str("nrf", line);
    assert_int_equal(c.frames_bad, 1);
}

/* XBee frame with a correct checksum around the given frame data. */
static size_t xbee_frame(uint8_t *out, const uint8_t *d, size_t n)
{
    uint8_t sum = 0;
    size_t i;
    out[0] = 0x7E;
    out[1] = (uint8_t)(n >> 8);
    out[2] = (uint8_t)n;
    for (i = 0; i < n; i++) {
        out[3 + i] = d[i];
        sum = (uint8_t)(sum + d[i]);
    }
    out[3 + n] = (uint8_t)(0xFF - sum);
    return n + 4;
}

static void test_xbee_frames(void **state)
{
    static const uint8_t rx64[] = {0x82, 1, 2, 3, 4, 5, 6, 7, 8, 40, 0};
    static const uint8_t rx16[] = {0x83, 0x12, 0x34, 45, 0};
    static const uint8_t short16[] = {0x81, 0x12, 0x34};
    static const uint8_t status[] = {0x8A, 0x00};
    uint8_t b[64];
    size_t n;
    trka_counters_t c;
    (void)state;
    n = xbee_frame(b, rx64, sizeof(rx64));
    c = parse("xbee", b, n);
    assert_int_equal(c.frames_good, 1);
    assert_int_equal(g_s.f[0].tag, 0x0102030405060708u);
    assert_int_equal(g_s.f[0].tag_mode, TRKA_ADDR_EXT);
    assert_true(g_s.f[0].rssi_dbm == -40.0f);
    n = xbee_frame(b, rx16, sizeof(rx16));
    c = parse("xbee2", b, n);
    assert_int_equal(c.frames_good, 1);
    assert_int_equal(g_s.f[0].tag, 0x1234);
    /* Frame data too short for its source address and RSSI: bad. */
    n = xbee_frame(b, short16, sizeof(short16));
    c = parse("xbee", b, n);
    assert_int_equal(c.frames_bad, 1);
    c = parse("xbee2", b, n);
    assert_int_equal(c.frames_bad, 1);
    /* Another API frame (modem status) is valid and ignored. */
    n = xbee_frame(b, status, sizeof(status));
    c = parse("xbee2", b, n);
    assert_int_equal(c.frames_ignored, 1);
    assert_int_equal(c.frames_bad, 0);
    /* A zero or over-long length field is bad. */
    memcpy(b, "\x7E\x00\x00\xFF", 4);
    c = parse("xbee2", b, 4);
    assert_true(c.frames_bad >= 1);
    memcpy(b, "\x7E\x00\xC9\xFF", 4);
    c = parse("xbee", b, 4);
    assert_true(c.frames_bad >= 1);
    /* Mode 2: a start byte right after an escape marks a frame cut short. */
    memcpy(b, "\x7E\x00\x7D\x7E\x00\x05\x83\x12\x34\x2D\x00\x09", 12);
    c = parse("xbee2", b, 12);
    assert_int_equal(c.frames_bad, 1);
    assert_int_equal(c.frames_good, 1);
}

/* What a host needs to know about a sniffer besides its wire format: the default speed,
 * whether frames name their AP, and the bytes to send after opening the port. */
static void test_host_facts(void **state)
{
    uint8_t b[TRKA_START_MAX];
    size_t n;
    static const uint8_t sens[] = {0xC1, 0x1F, 0xFE, 0x72, 0x02, 0x84, 0x00, 0x01, 15};
    static const uint8_t ti[] = {0x40, 0x53, 0x41, 0x00, 0x00, 0x41, 0x40, 0x45};
    (void)state;
    assert_int_equal(trka_adapter_default_baud(trka_adapter_find("sensniff")), 460800);
    assert_int_equal(trka_adapter_default_baud(trka_adapter_find("ti")), 921600);
    assert_int_equal(trka_adapter_default_baud(trka_adapter_find("xbee2")), 9600);
    assert_int_equal(trka_adapter_default_baud(trka_adapter_find("nrf")), 115200);
    assert_int_equal(trka_adapter_default_baud(NULL), 115200);
    assert_true(trka_adapter_names_ap(trka_adapter_find("node")));
    assert_true(trka_adapter_names_ap(trka_adapter_find("candump")));
    assert_true(trka_adapter_names_ap(trka_adapter_find("csv")));
    assert_false(trka_adapter_names_ap(trka_adapter_find("sensniff")));
    assert_false(trka_adapter_names_ap(NULL));
    n = trka_adapter_start(trka_adapter_find("nrf"), 20, b, sizeof b);
    assert_int_equal(n, strlen("sleep\r\nshell echo off\r\nchannel 20\r\nreceive\r\n"));
    assert_memory_equal(b, "sleep\r\nshell echo off\r\nchannel 20\r\nreceive\r\n", n);
    n = trka_adapter_start(trka_adapter_find("nrf"), 0, b, sizeof b);
    assert_memory_equal(b, "sleep\r\nshell echo off\r\nreceive\r\n", n);
    assert_int_equal(trka_adapter_start(trka_adapter_find("sensniff"), 15, b, sizeof b), sizeof sens);
    assert_memory_equal(b, sens, sizeof sens);
    assert_int_equal(trka_adapter_start(trka_adapter_find("sensniff"), 0, b, sizeof b), 0);
    assert_int_equal(trka_adapter_start(trka_adapter_find("ti"), 0, b, sizeof b), sizeof ti);
    assert_memory_equal(b, ti, sizeof ti);
    assert_int_equal(trka_adapter_start(trka_adapter_find("ti"), 0, b, 4), 0); /* short buffer */
    assert_int_equal(trka_adapter_start(trka_adapter_find("xbee"), 15, b, sizeof b), 0);
    assert_int_equal(trka_adapter_start(NULL, 15, b, sizeof b), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_host_facts),         cmocka_unit_test(test_argument_checks),
        cmocka_unit_test(test_pull_many_per_call), cmocka_unit_test(test_mpdu_in_callback),
        cmocka_unit_test(test_wrong_adapter),      cmocka_unit_test(test_csv_fields),
        cmocka_unit_test(test_csv_wide_header),    cmocka_unit_test(test_candump_lines),
        cmocka_unit_test(test_nrf_lines),          cmocka_unit_test(test_xbee_frames),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
