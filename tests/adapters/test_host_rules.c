/* The adapters read each format as its official host tool reads it. One table per class of
 * rule, every case fed whole and split at every byte; each case names where the rule is
 * defined:
 *   nrf      NordicSemiconductor/nRF-Sniffer-for-802.15.4 nrf802154_sniffer/nrf802154_sniffer.py:
 *            RCV_REGEX is searched in the line (text after the fields does not matter), the
 *            `time:` group is `-?\d+` masked with `& 0xffffffff`, correct_time() extends it
 *            across the 2^32 wrap; the last 2 bytes of the hex are dropped (no FCS).
 *   sensniff g-oikonomou/sensniff host/sensniff.py read_frame(): after either magic a
 *            version byte of 2 starts a v2 header (cmd, BE length), any other value is the
 *            length of a legacy frame; the data are read by that length; cmd 0x7F
 *            (ERR_NOT_SUPPORTED) has no data; other commands are responses.
 *   ti       TI SmartRF Packet Sniffer 2 user guide, "Command Interface": packet info =
 *            category (bits 7..6) | type; category 3 "data streaming and error" packets
 *            (0xC0 data, 0xC1 error) have no FCS byte; cfg frequency = u16 MHz + u16
 *            fraction/65536; IEEE 802.15.4-2006 sec. 6.1.2: 868.3 MHz ch 0, 906 + 2 (k - 1)
 *            MHz ch 1..10, 2405 + 5 (k - 11) MHz ch 11..26.
 *   candump  linux-can/can-utils lib.c parse_canframe(): optional '.' before each data byte,
 *            "_N" raw DLC after 8 data bytes (CC_DLC_DELIM), CAN_ERR_FLAG ids are error
 *            frames; candump.c -x appends " R"/" T", which log2asc.c reads as a 5th token;
 *            candump -t z logs start at (0.000000).
 * The report bytes are those of docs/can-reports.md and docs/adapters.md. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "trka/adapter.h"

#define N(x) (sizeof(x) / sizeof((x)[0]))
#define MAXF 8

/* What one decoded frame must be; mpdu_len 0 = the adapter gives no MPDU. */
typedef struct want {
    uint64_t tag;
    uint8_t tag_mode;
    int64_t t;
    uint8_t t_kind;
    int channel; /* -1: none */
    size_t mpdu_len;
    int has_fcs;
    const char *mpdu_hex; /* the bytes of trka_parser_mpdu(), NULL: not compared */
} want_t;

typedef struct hcase {
    const char *name;
    const char *adapter;
    const uint8_t *in;
    size_t n;
    uint64_t good, bad, ignored;
    want_t w[MAXF];
} hcase_t;

typedef struct got {
    trka_parser_t *p;
    size_t n;
    trka_frame_t f[MAXF];
    size_t mpdu_len[MAXF];
    int has_fcs[MAXF];
    uint8_t mpdu[MAXF][127];
} got_t;

static void on_frame(void *user, const trka_frame_t *f)
{
    got_t *g = user;
    const uint8_t *m = NULL;
    size_t len = 0;
    int fcs = 0;
    if (g->n >= MAXF) {
        g->n++;
        return;
    }
    g->f[g->n] = *f;
    if (trka_parser_mpdu(g->p, &m, &len, &fcs) == TRK_OK) {
        assert_true(len >= 1 && len <= 127);
        memcpy(g->mpdu[g->n], m, len);
    } else {
        len = 0;
    }
    g->mpdu_len[g->n] = len;
    g->has_fcs[g->n] = fcs;
    g->n++;
}

static int hexval(char c)
{
    return c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
}

static void check_case(const hcase_t *c, size_t cut)
{
    trka_parser_t p;
    got_t g;
    trka_counters_t k;
    size_t i, j;

    memset(&g, 0, sizeof g);
    g.p = &p;
    assert_int_equal(trka_parser_init(&p, trka_adapter_find(c->adapter), on_frame, &g), TRK_OK);
    assert_int_equal(trka_parser_feed(&p, c->in, cut), TRK_OK);
    assert_int_equal(trka_parser_feed(&p, c->in + cut, c->n - cut), TRK_OK);
    assert_int_equal(trka_parser_finish(&p), TRK_OK);
    assert_int_equal(trka_parser_counters(&p, &k), TRK_OK);
    if (k.frames_good != c->good || k.frames_bad != c->bad || k.frames_ignored != c->ignored) {
        print_error("case %s split at %zu: good %llu bad %llu ignored %llu\n", c->name, cut,
                    (unsigned long long)k.frames_good, (unsigned long long)k.frames_bad,
                    (unsigned long long)k.frames_ignored);
        fail();
    }
    assert_int_equal(g.n, c->good);
    for (i = 0; i < g.n; i++) {
        const want_t *w = &c->w[i];
        const trka_frame_t *f = &g.f[i];
        assert_int_equal(f->tag, w->tag);
        assert_int_equal(f->tag_mode, w->tag_mode);
        assert_int_equal(f->t_kind, w->t_kind);
        assert_int_equal(f->t, w->t);
        if (w->channel < 0) {
            assert_int_equal(f->has_channel, 0);
        } else {
            assert_int_equal(f->has_channel, 1);
            assert_int_equal(f->channel, w->channel);
        }
        assert_int_equal(g.mpdu_len[i], w->mpdu_len);
        assert_int_equal(g.has_fcs[i], w->has_fcs);
        if (w->mpdu_hex != NULL) {
            assert_int_equal(strlen(w->mpdu_hex), 2 * w->mpdu_len);
            for (j = 0; j < w->mpdu_len; j++) {
                int b = hexval(w->mpdu_hex[2 * j]) << 4 | hexval(w->mpdu_hex[2 * j + 1]);
                assert_int_equal(g.mpdu[i][j], b);
            }
        }
    }
}

static void run_table(const hcase_t *t, size_t n)
{
    size_t i, cut;
    for (i = 0; i < n; i++) {
        for (cut = 0; cut <= t[i].n; cut++) {
            check_case(&t[i], cut);
        }
    }
}

#define T(s) (const uint8_t *)(s), sizeof(s) - 1
#define B(a) a, sizeof(a)

/* ---- nrf ---- */
#define NRF_HEX "41885d3412ffff010068690000"
#define NRF_MPDU "41885d3412ffff01006869"
static const hcase_t nrf_cases[] = {
    {"signed time masked to 32 bits",
     "nrf",
     T("received: " NRF_HEX " power: -60 lqi: 1 time: -2147483000\n"),
     1,
     0,
     0,
     {{0x0001, 16, 2147484296, TRKA_T_DEVICE, -1, 11, 0, NRF_MPDU}}},
    {"signed counter runs on through its sign change and wraps",
     "nrf",
     T("received: " NRF_HEX " power: -60 time: 2147483000\n"
       "received: " NRF_HEX " power: -60 time: -2147483000\n"
       "received: " NRF_HEX " power: -60 time: -1\n"
       "received: " NRF_HEX " power: -60 time: 5\n"),
     4,
     0,
     0,
     {{0x0001, 16, 2147483000, TRKA_T_DEVICE, -1, 11, 0, NULL},
      {0x0001, 16, 2147484296, TRKA_T_DEVICE, -1, 11, 0, NULL},
      {0x0001, 16, 4294967295, TRKA_T_DEVICE, -1, 11, 0, NULL},
      {0x0001, 16, 4294967301, TRKA_T_DEVICE, -1, 11, 0, NULL}}},
    {"text after the fields",
     "nrf",
     T("received: " NRF_HEX " power: -60 lqi: 7 time: 15 crc: ok extra\r\n"),
     1,
     0,
     0,
     {{0x0001, 16, 15, TRKA_T_DEVICE, -1, 11, 0, NRF_MPDU}}},
    {"below the signed 32-bit range",
     "nrf",
     T("received: " NRF_HEX " power: -60 time: -2147483649\n"),
     0,
     1,
     0,
     {{0}}},
    {"a number glued to text is no number",
     "nrf",
     T("received: " NRF_HEX " power: -60 lqi: 1 time: 15us\n"),
     0,
     1,
     0,
     {{0}}},
};

/* ---- sensniff ---- */
/* v2 FRAME, MPDU 41 88 5D 34 12 FF FF 01 00 + payload C1 1F FE 72, RSSI -60, LQI 105. */
static const uint8_t sn_magic_in_payload[] = {0xC1, 0x1F, 0xFE, 0x72, 0x02, 0x00, 0x00, 0x0F,
                                              0x41, 0x88, 0x5D, 0x34, 0x12, 0xFF, 0xFF, 0x01,
                                              0x00, 0xC1, 0x1F, 0xFE, 0x72, 0xC4, 0xE9};
/* the same with payload "Snif" */
static const uint8_t sn_snif_in_payload[] = {0xC1, 0x1F, 0xFE, 0x72, 0x02, 0x00, 0x00, 0x0F,
                                             0x41, 0x88, 0x5D, 0x34, 0x12, 0xFF, 0xFF, 0x01,
                                             0x00, 'S',  'n',  'i',  'f',  0xC4, 0xE9};
/* v2 magic, version byte 0x0D: a legacy frame of 13 bytes as the host reads it */
static const uint8_t sn_v2magic_legacy[] = {0xC1, 0x1F, 0xFE, 0x72, 0x0D, 0x41, 0x88, 0x5D, 0x34,
                                            0x12, 0xFF, 0xFF, 0x01, 0x00, 0x68, 0x69, 0xC4, 0xE9};
/* legacy magic, version byte 2: a v2 header */
static const uint8_t sn_snif_v2[] = {'S',  'n',  'i',  'f',  0x02, 0x00, 0x00, 0x0D, 0x41, 0x88, 0x5D,
                                     0x34, 0x12, 0xFF, 0xFF, 0x01, 0x00, 0x68, 0x69, 0xC4, 0xE9};
/* ERR_NOT_SUPPORTED (no data follows its header), CHANNEL_MIN 11, an unknown response code,
 * then a frame */
static const uint8_t sn_responses[] = {0xC1, 0x1F, 0xFE, 0x72, 0x02, 0x7F, 0x00, 0x00, 0xC1, 0x1F, 0xFE, 0x72,
                                       0x02, 0x02, 0x00, 0x01, 0x0B, 0xC1, 0x1F, 0xFE, 0x72, 0x02, 0x10, 0x00,
                                       0x01, 0x00, 0xC1, 0x1F, 0xFE, 0x72, 0x02, 0x00, 0x00, 0x0D, 0x41, 0x88,
                                       0x5D, 0x34, 0x12, 0xFF, 0xFF, 0x01, 0x00, 0x68, 0x69, 0xC4, 0xE9};
/* a FRAME longer than any 802.15.4 frame: bad, the frame after it is found */
static const uint8_t sn_too_long[] = {0xC1, 0x1F, 0xFE, 0x72, 0x02, 0x00, 0x00, 0x82, 0xC1, 0x1F,
                                      0xFE, 0x72, 0x02, 0x00, 0x00, 0x0D, 0x41, 0x88, 0x5D, 0x34,
                                      0x12, 0xFF, 0xFF, 0x01, 0x00, 0x68, 0x69, 0xC4, 0xE9};
static const hcase_t sn_cases[] = {
    {"magic inside the payload",
     "sensniff",
     B(sn_magic_in_payload),
     1,
     0,
     0,
     {{0x0001, 16, 0, TRKA_T_NONE, -1, 13, 0, "41885d3412ffff0100c11ffe72"}}},
    {"Snif inside the payload",
     "sensniff",
     B(sn_snif_in_payload),
     1,
     0,
     0,
     {{0x0001, 16, 0, TRKA_T_NONE, -1, 13, 0, "41885d3412ffff0100536e6966"}}},
    {"v2 magic with another version byte is a legacy length",
     "sensniff",
     B(sn_v2magic_legacy),
     1,
     0,
     0,
     {{0x0001, 16, 0, TRKA_T_NONE, -1, 11, 0, NRF_MPDU}}},
    {"legacy magic with version 2 is a v2 header",
     "sensniff",
     B(sn_snif_v2),
     1,
     0,
     0,
     {{0x0001, 16, 0, TRKA_T_NONE, -1, 11, 0, NRF_MPDU}}},
    {"responses and ERR_NOT_SUPPORTED",
     "sensniff",
     B(sn_responses),
     1,
     0,
     3,
     {{0x0001, 16, 0, TRKA_T_NONE, -1, 11, 0, NRF_MPDU}}},
    {"length beyond any frame",
     "sensniff",
     B(sn_too_long),
     1,
     1,
     0,
     {{0x0001, 16, 0, TRKA_T_NONE, -1, 11, 0, NRF_MPDU}}},
};

/* ---- ti ---- */
#define TI_DATA                                                                                              \
    0x40, 0x53, 0xC0, 0x16, 0x00, 0x00, 0x01, 0x02, 0x03, 0x04, 0x05, 0x0D, 0x41, 0x88, 0x5D, 0x34, 0x12,    \
        0xFF, 0xFF, 0x01, 0x00, 0x68, 0x69, 0xD3, 0x7F, 0xC4, 0x80, 0x40, 0x45
#define TI_ERROR 0x40, 0x53, 0xC1, 0x01, 0x00, 0x01, 0x40, 0x45 /* error 1, no FCS byte */
#define TI_FREQ(lo, hi, flo, fhi, sum) 0x40, 0x53, 0x45, 0x04, 0x00, lo, hi, flo, fhi, sum, 0x40, 0x45
static const uint8_t ti_error[] = {TI_ERROR, TI_DATA, TI_ERROR};
static const uint8_t ti_f2405[] = {TI_FREQ(0x65, 0x09, 0x00, 0x00, 0xB7), TI_DATA};
static const uint8_t ti_f2404_99[] = {TI_FREQ(0x64, 0x09, 0xFF, 0xFF, 0xB4), TI_DATA};
static const uint8_t ti_f868_3[] = {TI_FREQ(0x64, 0x03, 0xCC, 0x4C, 0xC8), TI_DATA};
static const uint8_t ti_f2480_then_2430_5[] = {TI_FREQ(0xB0, 0x09, 0x00, 0x00, 0x02),
                                               TI_FREQ(0x7E, 0x09, 0x00, 0x80, 0x50), TI_DATA};
#define TI_W(ch)                                                                                             \
    {                                                                                                        \
        {                                                                                                    \
            0x0001, 16, 0x050403020100, TRKA_T_DEVICE, ch, 13, 1, NRF_MPDU "d37f"                            \
        }                                                                                                    \
    }
static const hcase_t ti_cases[] = {
    {"error packets are ignored, not bad", "ti", B(ti_error), 1, 0, 2, TI_W(-1)},
    {"2405 MHz", "ti", B(ti_f2405), 1, 0, 1, TI_W(11)},
    {"2404 + 65535/65536 MHz", "ti", B(ti_f2404_99), 1, 0, 1, TI_W(11)},
    {"868 + 19660/65536 MHz", "ti", B(ti_f868_3), 1, 0, 1, TI_W(0)},
    {"2430.5 MHz is no channel: 2480 stays", "ti", B(ti_f2480_then_2430_5), 1, 0, 2, TI_W(26)},
};

/* ---- candump ---- */
#define CD_T 1700000000123456
static const hcase_t cd_cases[] = {
    {"-x direction R",
     "candump",
     T("(1700000000.123456) can0 481#F4115DC469 R\n"),
     1,
     0,
     0,
     {{0x11F4, 16, CD_T, TRKA_T_UNIX, -1, 0, 0, NULL}}},
    {"-x direction T",
     "candump",
     T("(1700000000.123456) can0 481#F4115DC469 T\n"),
     1,
     0,
     0,
     {{0x11F4, 16, CD_T, TRKA_T_UNIX, -1, 0, 0, NULL}}},
    {"'.' separators",
     "candump",
     T("(1700000000.123456) can0 481#F4.11.5D.C4.69\n"),
     1,
     0,
     0,
     {{0x11F4, 16, CD_T, TRKA_T_UNIX, -1, 0, 0, NULL}}},
    {"raw DLC of an 8-byte frame",
     "candump",
     T("(1700000000.223456) can0 0A825DC4#77.66.55.44.33.22.11.00_9 R\n"),
     1,
     0,
     0,
     {{0x0011223344556677u, 64, 1700000000223456, TRKA_T_UNIX, -1, 0, 0, NULL}}},
    {"zero-based -t z log",
     "candump",
     T("(0000000000.000000) can0 481#F4115DC469\n(0000000012.500000) can0 481#F4115DC469\n"),
     2,
     0,
     0,
     {{0x11F4, 16, 0, TRKA_T_DEVICE, -1, 0, 0, NULL}, {0x11F4, 16, 12500000, TRKA_T_DEVICE, -1, 0, 0, NULL}}},
    {"error frame", "candump", T("(1700000000.123456) can0 20000080#0000000000000000\n"), 0, 0, 1, {{0}}},
    {"a raw DLC needs 8 bytes", "candump", T("(1700000000.123456) can0 481#F4115DC469_9\n"), 0, 1, 0, {{0}}},
    {"an unknown suffix", "candump", T("(1700000000.123456) can0 481#F4115DC469 X\n"), 0, 1, 0, {{0}}},
};

static void test_nrf_host_rules(void **state)
{
    (void)state;
    run_table(nrf_cases, N(nrf_cases));
}

static void test_sensniff_host_rules(void **state)
{
    (void)state;
    run_table(sn_cases, N(sn_cases));
}

static void test_ti_host_rules(void **state)
{
    (void)state;
    run_table(ti_cases, N(ti_cases));
}

static void test_candump_host_rules(void **state)
{
    (void)state;
    run_table(cd_cases, N(cd_cases));
}

/* Outside a callback, and for adapters with decoded fields only, there is no MPDU. */
static void test_mpdu_absent(void **state)
{
    static const uint8_t line[] = "(1700000000.123456) can0 481#F4115DC469\n";
    hcase_t c = {"candump has no MPDU",
                 "candump",
                 line,
                 sizeof line - 1,
                 1,
                 0,
                 0,
                 {{0x11F4, 16, CD_T, TRKA_T_UNIX, -1, 0, 0, NULL}}};
    trka_parser_t p;
    const uint8_t *m;
    size_t len;
    int fcs;
    (void)state;
    check_case(&c, c.n);
    assert_int_equal(trka_parser_init(&p, trka_adapter_find("nrf"), on_frame, NULL), TRK_OK);
    assert_int_equal(trka_parser_mpdu(&p, &m, &len, &fcs), TRK_E_EMPTY);
    assert_int_equal(trka_parser_mpdu(&p, NULL, &len, &fcs), TRK_E_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nrf_host_rules), cmocka_unit_test(test_sensniff_host_rules),
        cmocka_unit_test(test_ti_host_rules),  cmocka_unit_test(test_candump_host_rules),
        cmocka_unit_test(test_mpdu_absent),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
