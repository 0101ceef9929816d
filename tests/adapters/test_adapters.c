/* Every adapter on real example packets (protocols.md) and hand-built ones: whole, split at
 * every byte, fed in chunks of 1..17 bytes, with garbage before and between packets, with
 * garbage inside a packet and with a packet cut short (that packet is bad, the next is found). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "common.h"
#include "trka/adapter.h"

typedef struct unit {
    const uint8_t *b;
    size_t n;
    uint8_t frames; /* frames this unit yields */
} unit_t;

typedef struct acase {
    const char *adapter;
    const unit_t *u;
    size_t nu;
    const trka_frame_t *want;
    size_t nwant;
    uint64_t ignored;    /* frames_ignored of the clean input */
    uint64_t skipped;    /* bytes_skipped of the clean input */
    int has_check;       /* a checksum / terminator / syntax catches garbage inside */
    const char *garbage; /* adapter-appropriate noise */
} acase_t;

#define U(a, fr)                                                                                             \
    {                                                                                                        \
        a, sizeof(a), fr                                                                                     \
    } /* binary packet */
#define S(a, fr)                                                                                             \
    {                                                                                                        \
        a, sizeof(a) - 1, fr                                                                                 \
    } /* text line (without the string's NUL) */
#define N(x) (sizeof(x) / sizeof((x)[0]))

/* ---- nrf ---- */
static const uint8_t nrf1[] =
    "received: 49a85d41a5fffff4110f10270000369756e65619d09428a04b301951821db234460aa5ec4ff506631e"
    "f8adb22674683700 power: -39 lqi: 220 time: 15822687\r\n";
static const uint8_t nrf2[] = "received: 02005d0000 power: -40 lqi: 100 time: 15823000\r\n";
static const uint8_t nrf3[] =
    "uart:~$ received: 41885d3412ffff010068690000 power: -60 lqi: 105 time: 15900000\r\n";
static const unit_t nrf_u[] = {S(nrf1, 1), S(nrf2, 0), S(nrf3, 1)};
/* clang-format off */
static const trka_frame_t nrf_want[] = {
    {.tag = 0x11F4, .tag_mode = 16, .seq = 0x5D, .has_seq = 1, .rssi_dbm = -39, .lqi = 220,
     .has_lqi = 1, .t = 15822687, .t_kind = TRKA_T_DEVICE, .pan = 0xA541, .has_pan = 1},
    {.tag = 0x0001, .tag_mode = 16, .seq = 0x5D, .has_seq = 1, .rssi_dbm = -60, .lqi = 105,
     .has_lqi = 1, .t = 15900000, .t_kind = TRKA_T_DEVICE, .pan = 0x1234, .has_pan = 1},
};
/* clang-format on */

/* ---- sensniff ---- */
static const uint8_t sn1[] = {0xC1, 0x1F, 0xFE, 0x72, 0x02, 0x00, 0x00, 0x0D, 0x41, 0x88, 0x5D,
                              0x34, 0x12, 0xFF, 0xFF, 0x01, 0x00, 0x68, 0x69, 0xC4, 0xE9};
static const uint8_t sn2[] = {'S',  'n',  'i',  'f',  0x0D, 0x41, 0x88, 0x5E, 0x34,
                              0x12, 0xFF, 0xFF, 0x02, 0x00, 0x68, 0x69, 0xB0, 0x85};
static const uint8_t sn3[] = {0xC1, 0x1F, 0xFE, 0x72, 0x02, 0x01, 0x00, 0x01, 0x0F};
static const uint8_t sn4[] = {0xC1, 0x1F, 0xFE, 0x72, 0x02, 0x00, 0x00, 0x11, 0x41, 0xC8, 0x07, 0x34, 0x12,
                              0xFF, 0xFF, 0x77, 0x66, 0x55, 0x44, 0x33, 0x22, 0x11, 0x00, 0xBA, 0xFF};
static const unit_t sn_u[] = {U(sn1, 1), U(sn2, 1), U(sn3, 0), U(sn4, 1)};
/* clang-format off */
static const trka_frame_t sn_want[] = {
    {.tag = 0x0001, .tag_mode = 16, .seq = 0x5D, .has_seq = 1, .rssi_dbm = -60, .lqi = 105,
     .has_lqi = 1, .pan = 0x1234, .has_pan = 1},
    {.tag = 0x0002, .tag_mode = 16, .seq = 0x5E, .has_seq = 1, .rssi_dbm = -80, .lqi = 5,
     .has_lqi = 1, .pan = 0x1234, .has_pan = 1},
    {.tag = 0x0011223344556677u, .tag_mode = 64, .seq = 0x07, .has_seq = 1, .rssi_dbm = -70,
     .lqi = 127, .has_lqi = 1, .pan = 0x1234, .has_pan = 1, .channel = 15, .has_channel = 1},
};
/* clang-format on */

/* ---- ti ---- */
static const uint8_t ti1[] = {0x40, 0x53, 0x80, 0x01, 0x00, 0x00, 0x81, 0x40, 0x45};
static const uint8_t ti2[] = {0x40, 0x53, 0xC0, 0x16, 0x00, 0x00, 0x01, 0x02, 0x03, 0x04,
                              0x05, 0x0D, 0x41, 0x88, 0x5D, 0x34, 0x12, 0xFF, 0xFF, 0x01,
                              0x00, 0x68, 0x69, 0xD3, 0x7F, 0xC4, 0x80, 0x40, 0x45};
static const uint8_t ti3[] = {0x40, 0x53, 0x40, 0x00, 0x00, 0x40, 0x40, 0x45}; /* ping */
static const uint8_t ti4[] = {0x40, 0x53, 0xC0, 0x3A, 0x00, 0x5F, 0x6F, 0xF1, 0x00, 0x00, 0x00, 0x31, 0x49,
                              0xA8, 0x5D, 0x41, 0xA5, 0xFF, 0xFF, 0xF4, 0x11, 0x0F, 0x10, 0x27, 0x00, 0x00,
                              0x36, 0x97, 0x56, 0xE6, 0x56, 0x19, 0xD0, 0x94, 0x28, 0xA0, 0x4B, 0x30, 0x19,
                              0x51, 0x82, 0x1D, 0xB2, 0x34, 0x46, 0x0A, 0xA5, 0xEC, 0x4F, 0xF5, 0x06, 0x63,
                              0x1E, 0xF8, 0xAD, 0xB2, 0x26, 0x74, 0x68, 0x9A, 0x8B, 0xD9, 0x80, 0x40, 0x45};
static const unit_t ti_u[] = {U(ti1, 0), U(ti2, 1), U(ti3, 0), U(ti4, 1)};
/* clang-format off */
static const trka_frame_t ti_want[] = {
    {.tag = 0x0001, .tag_mode = 16, .seq = 0x5D, .has_seq = 1, .rssi_dbm = -60,
     .t = 0x050403020100, .t_kind = TRKA_T_DEVICE, .pan = 0x1234, .has_pan = 1},
    {.tag = 0x11F4, .tag_mode = 16, .seq = 0x5D, .has_seq = 1, .rssi_dbm = -39, .t = 15822687,
     .t_kind = TRKA_T_DEVICE, .pan = 0xA541, .has_pan = 1},
};
/* clang-format on */

/* ---- xbee (API mode 1) and xbee2 (API mode 2) ---- */
static const uint8_t xb1[] = {0x7E, 0x00, 0x0D, 0x81, 0x01, 0x02, 0x55, 0x00, 0x7B,
                              0x74, 0x65, 0x73, 0x74, 0x3D, 0x31, 0x7D, 0x00};
static const uint8_t xb2[] = {0x7E, 0x00, 0x0D, 0x80, 0x00, 0x11, 0x22, 0x33, 0x44,
                              0x55, 0x66, 0x77, 0x28, 0x00, 0x68, 0x69, 0xAA};
static const uint8_t xb3[] = {0x7E, 0x00, 0x02, 0x8A, 0x00, 0x75}; /* modem status */
static const unit_t xb_u[] = {U(xb1, 1), U(xb3, 0), U(xb2, 1)};
static const uint8_t xe1[] = {0x7E, 0x00, 0x0D, 0x81, 0x01, 0x02, 0x55, 0x00, 0x7B,
                              0x74, 0x65, 0x73, 0x74, 0x3D, 0x31, 0x7D, 0x5D, 0x00};
static const uint8_t xe2[] = {0x7E, 0x00, 0x0D, 0x80, 0x00, 0x7D, 0x31, 0x22, 0x33,
                              0x44, 0x55, 0x66, 0x77, 0x28, 0x00, 0x68, 0x69, 0xAA};
static const unit_t xe_u[] = {U(xe1, 1), U(xb3, 0), U(xe2, 1)};
/* clang-format off */
static const trka_frame_t xb_want[] = {
    {.tag = 0x0102, .tag_mode = 16, .rssi_dbm = -85},
    {.tag = 0x0011223344556677u, .tag_mode = 64, .rssi_dbm = -40},
};
/* clang-format on */

/* ---- node (bytes computed independently, see docs/node-protocol.md) ---- */
static const uint8_t nd1[] = {0xA5, 0x5A, 0x01, 0x28, 0x07, 0x00, 0x00, 0x00, 0x0F, 0x02, 0x00, 0x00,
                              0x0E, 0x5D, 0xC4, 0x69, 0x5F, 0x6F, 0xF1, 0x00, 0xF4, 0x11, 0x00, 0x00,
                              0x00, 0x00, 0x00, 0x00, 0x09, 0x12, 0xB8, 0x00, 0x00, 0x00, 0x00, 0x00,
                              0x77, 0x66, 0x55, 0x44, 0x33, 0x22, 0x11, 0x00, 0xEE, 0xF9};
static const unit_t nd_u[] = {U(nd1, 2), U(nd1, 2)};
/* clang-format off */
static const trka_frame_t nd_want[] = {
    {.ap = 7, .has_ap = 1, .tag = 0x11F4, .tag_mode = 16, .seq = 0x5D, .has_seq = 1,
     .rssi_dbm = -60, .lqi = 105, .has_lqi = 1, .t = 15822687, .t_kind = TRKA_T_DEVICE,
     .channel = 15, .has_channel = 1},
    {.ap = 7, .has_ap = 1, .tag = 0x0011223344556677u, .tag_mode = 64, .seq = 0x12,
     .has_seq = 1, .rssi_dbm = -72, .channel = 15, .has_channel = 1},
    {.ap = 7, .has_ap = 1, .tag = 0x11F4, .tag_mode = 16, .seq = 0x5D, .has_seq = 1,
     .rssi_dbm = -60, .lqi = 105, .has_lqi = 1, .t = 15822687, .t_kind = TRKA_T_DEVICE,
     .channel = 15, .has_channel = 1},
    {.ap = 7, .has_ap = 1, .tag = 0x0011223344556677u, .tag_mode = 64, .seq = 0x12,
     .has_seq = 1, .rssi_dbm = -72, .channel = 15, .has_channel = 1},
};
/* clang-format on */

/* ---- candump ---- */
static const uint8_t cd1[] = "(1700000000.123456) can0 481#F4115DC469\n";
static const uint8_t cd2[] = "(1700000000.223456) can0 0A825DC4#7766554433221100\n";
static const uint8_t cd3[] = "(1700000000.300000) can0 080#0102\n";
static const uint8_t cd4[] = "(1700000000.400000) can1 4C0#341207B0800B\n";
static const unit_t cd_u[] = {S(cd1, 1), S(cd2, 1), S(cd3, 0), S(cd4, 1)};
/* clang-format off */
static const trka_frame_t cd_want[] = {
    {.ap = 1, .has_ap = 1, .tag = 0x11F4, .tag_mode = 16, .seq = 0x5D, .has_seq = 1,
     .rssi_dbm = -60, .lqi = 105, .has_lqi = 1, .t = 1700000000123456, .t_kind = TRKA_T_UNIX},
    {.ap = 2, .has_ap = 1, .tag = 0x0011223344556677u, .tag_mode = 64, .seq = 0x5D,
     .has_seq = 1, .rssi_dbm = -60, .t = 1700000000223456, .t_kind = TRKA_T_UNIX},
    {.ap = 64, .has_ap = 1, .tag = 0x1234, .tag_mode = 16, .seq = 7, .has_seq = 1,
     .rssi_dbm = -80, .lqi = 128, .has_lqi = 1, .channel = 11, .has_channel = 1,
     .t = 1700000000400000, .t_kind = TRKA_T_UNIX},
};
/* clang-format on */

/* ---- csv ---- */
static const uint8_t cv1[] = "t,ap,tag,rssi,lqi,seq\r\n";
static const uint8_t cv2[] = "1700000000.5,3,0x11f4,-67.5,200,93\r\n";
static const uint8_t cv3[] = "1700000001,4,00:11:22:33:44:55:66:77,-80,,\r\n";
static const uint8_t cv4[] = "12.25,0x10,4660,-50.25,,7\r\n";
static const unit_t cv_u[] = {S(cv1, 0), S(cv2, 1), S(cv3, 1), S(cv4, 1)};
/* clang-format off */
static const trka_frame_t cv_want[] = {
    {.t = 1700000000500000, .t_kind = TRKA_T_UNIX, .ap = 3, .has_ap = 1, .tag = 0x11F4,
     .tag_mode = 16, .rssi_dbm = -67.5f, .lqi = 200, .has_lqi = 1, .seq = 93, .has_seq = 1},
    {.t = 1700000001000000, .t_kind = TRKA_T_UNIX, .ap = 4, .has_ap = 1,
     .tag = 0x0011223344556677u, .tag_mode = 64, .rssi_dbm = -80},
    {.t = 12250000, .t_kind = TRKA_T_DEVICE, .ap = 16, .has_ap = 1, .tag = 0x1234,
     .tag_mode = 16, .rssi_dbm = -50.25f, .seq = 7, .has_seq = 1},
};
/* clang-format on */

static const char bin_garbage[] = "\x00\xff\x13\x40\x00\xc1\x1f\x00Sn\xa5\x00junk\r\n";

static const acase_t cases[] = {
    {"nrf", nrf_u, N(nrf_u), nrf_want, N(nrf_want), 1, 8, 1, "uart:~$ noise\r\n"},
    {"sensniff", sn_u, N(sn_u), sn_want, N(sn_want), 1, 0, 0, bin_garbage},
    {"ti", ti_u, N(ti_u), ti_want, N(ti_want), 2, 0, 1, bin_garbage},
    {"xbee", xb_u, N(xb_u), xb_want, N(xb_want), 1, 0, 1, bin_garbage},
    {"xbee2", xe_u, N(xe_u), xb_want, N(xb_want), 1, 0, 1, bin_garbage},
    {"node", nd_u, N(nd_u), nd_want, N(nd_want), 0, 0, 1, bin_garbage},
    {"candump", cd_u, N(cd_u), cd_want, N(cd_want), 1, 0, 1, "# candump noise\r\n"},
    {"csv", cv_u, N(cv_u), cv_want, N(cv_want), 1, 0, 1, "# comment\r\n\r\n"},
};

/* Build the input: units in order; `gap` garbage before unit `at` (or inside it at its
 * middle when inside), unit `cut` truncated to half its length. */
static size_t build(const acase_t *c, uint8_t *out, size_t at, int inside, size_t cut)
{
    size_t n = 0, i, gl = strlen(c->garbage);
    if (c->garbage == bin_garbage) {
        gl = sizeof(bin_garbage) - 1;
    }
    for (i = 0; i < c->nu; i++) {
        size_t len = c->u[i].n, half = len / 2;
        if (i == at && !inside) {
            memcpy(out + n, c->garbage, gl);
            n += gl;
        }
        if (i == at && inside) {
            memcpy(out + n, c->u[i].b, half);
            n += half;
            memcpy(out + n, c->garbage, gl);
            n += gl;
            memcpy(out + n, c->u[i].b + half, len - half);
            n += len - half;
        } else if (i == cut) {
            memcpy(out + n, c->u[i].b, half);
            n += half;
        } else {
            memcpy(out + n, c->u[i].b, len);
            n += len;
        }
    }
    return n;
}

static size_t glen(const acase_t *c)
{
    return c->garbage == bin_garbage ? sizeof(bin_garbage) - 1 : strlen(c->garbage);
}

static void expect_all(const acase_t *c, const sink_t *s, trka_counters_t k)
{
    size_t i;
    assert_int_equal(s->n, c->nwant);
    for (i = 0; i < c->nwant; i++) {
        assert_frame_eq(&c->want[i], &s->f[i]);
    }
    assert_int_equal(k.frames_good, c->nwant);
    assert_int_equal(k.frames_bad, 0);
}

/* Frames expected when unit `lost` yields nothing. */
static void expect_without(const acase_t *c, const sink_t *s, size_t lost)
{
    size_t i, w = 0, first = 0, got = 0;
    for (i = 0; i < lost; i++) {
        first += c->u[i].frames;
    }
    for (i = 0; i < c->nwant; i++) {
        if (i >= first && i < first + c->u[lost].frames) {
            continue;
        }
        assert_true(got < s->n);
        assert_frame_eq(&c->want[i], &s->f[got]);
        got++;
        w++;
    }
    assert_int_equal(s->n, w);
}

static void test_clean(void **state)
{
    uint8_t in[2048];
    size_t ci;
    (void)state;
    for (ci = 0; ci < N(cases); ci++) {
        const acase_t *c = &cases[ci];
        size_t n = build(c, in, SIZE_MAX, 0, SIZE_MAX), cut, chunk;
        sink_t s;
        trka_counters_t k = run_chunked(c->adapter, in, n, 0, &s);
        print_message("%s: %u bytes\n", c->adapter, (unsigned)n);
        expect_all(c, &s, k);
        assert_int_equal(k.frames_ignored, c->ignored);
        assert_int_equal(k.bytes_skipped, c->skipped);
        for (cut = 0; cut <= n; cut++) {
            k = run_split(c->adapter, in, n, cut, &s);
            expect_all(c, &s, k);
            assert_int_equal(k.bytes_skipped, c->skipped);
        }
        for (chunk = 1; chunk <= 17; chunk++) {
            k = run_chunked(c->adapter, in, n, chunk, &s);
            expect_all(c, &s, k);
        }
    }
}

static void test_garbage_between(void **state)
{
    uint8_t in[2048];
    size_t ci, at;
    (void)state;
    for (ci = 0; ci < N(cases); ci++) {
        const acase_t *c = &cases[ci];
        for (at = 0; at <= c->nu; at++) { /* at == nu: garbage at the end */
            sink_t s;
            size_t n = build(c, in, at, 0, SIZE_MAX), chunk;
            trka_counters_t k;
            if (at == c->nu) {
                memcpy(in + n, c->garbage, glen(c));
                n += glen(c);
            }
            for (chunk = 0; chunk <= 7; chunk += 7) {
                k = run_chunked(c->adapter, in, n, chunk, &s);
                expect_all(c, &s, k);
                assert_int_equal(k.bytes_skipped, c->skipped + glen(c));
                assert_int_equal(k.frames_ignored, c->ignored);
            }
        }
    }
}

static void test_garbage_inside(void **state)
{
    uint8_t in[2048];
    size_t ci, at;
    (void)state;
    for (ci = 0; ci < N(cases); ci++) {
        const acase_t *c = &cases[ci];
        if (!c->has_check) {
            continue; /* sensniff has no checksum: see test_cut_short */
        }
        for (at = 0; at < c->nu; at++) {
            sink_t s;
            size_t n;
            trka_counters_t k;
            if (c->u[at].frames == 0) {
                continue;
            }
            n = build(c, in, at, 1, SIZE_MAX);
            k = run_chunked(c->adapter, in, n, 5, &s);
            expect_without(c, &s, at);
            assert_true(k.frames_bad >= 1);
        }
    }
}

static void test_cut_short(void **state)
{
    uint8_t in[2048];
    size_t ci, cut;
    (void)state;
    for (ci = 0; ci < N(cases); ci++) {
        const acase_t *c = &cases[ci];
        if (strcmp(c->adapter, "csv") == 0 || strcmp(c->adapter, "sensniff") == 0) {
            /* CSV rows have no start marker: a cut row swallows the next one. sensniff
             * frames are read by their length field, as the official host reads them, so a
             * cut frame swallows the start of the next one too (test_host_rules.c). */
            continue;
        }
        for (cut = 0; cut + 1 < c->nu; cut++) {
            sink_t s;
            size_t n;
            trka_counters_t k;
            if (c->u[cut].frames == 0) {
                continue;
            }
            n = build(c, in, SIZE_MAX, 0, cut);
            k = run_chunked(c->adapter, in, n, 3, &s);
            expect_without(c, &s, cut);
            assert_true(k.frames_bad >= 1);
        }
    }
}

/* ---- adapter-specific behaviour ---- */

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

static void test_set_channel_and_options(void **state)
{
    trka_parser_t p;
    sink_t s;
    const char *l = "received: 41885d3412ffff010068690000 power: -60\n";
    (void)state;
    memset(&s, 0, sizeof(s));
    assert_int_equal(trka_parser_init(&p, trka_adapter_find("nrf"), sink_fn, &s), TRK_OK);
    assert_int_equal(trka_parser_set_channel(&p, 27), TRK_E_ARG);
    assert_int_equal(trka_parser_set_channel(&p, 20), TRK_OK);
    assert_int_equal(trka_parser_set_options(&p, 0x80), TRK_E_ARG);
    assert_int_equal(trka_parser_feed(&p, (const uint8_t *)l, strlen(l)), TRK_OK);
    assert_int_equal(s.n, 1);
    assert_int_equal(s.f[0].has_channel, 1);
    assert_int_equal(s.f[0].channel, 20);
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

static void test_pull_api(void **state)
{
    trka_parser_t p;
    trka_frame_t out[TRKA_MAX_FRAMES_PER_PACKET];
    uint8_t in[sizeof(nd1) * 20];
    size_t i, off = 0, got = 0, used, n;
    (void)state;
    for (i = 0; i < 20; i++) {
        memcpy(in + i * sizeof(nd1), nd1, sizeof(nd1));
    }
    assert_int_equal(trka_parser_init(&p, trka_adapter_find("node"), NULL, NULL), TRK_OK);
    assert_int_equal(trka_parser_feed(&p, in, 1), TRK_E_STATE);
    assert_int_equal(trka_parser_pull(&p, in, 1, &used, out, 3, &n), TRK_E_ARG);
    while (off < sizeof(in)) {
        assert_int_equal(trka_parser_pull(&p, in + off, sizeof(in) - off, &used, out, N(out), &n), TRK_OK);
        for (i = 0; i < n; i++) {
            assert_frame_eq(&nd_want[(got + i) % 2], &out[i]);
        }
        got += n;
        off += used;
    }
    do {
        assert_int_equal(trka_parser_pull(&p, NULL, 0, &used, out, N(out), &n), TRK_OK);
        got += n;
    } while (n > 0);
    assert_int_equal(got, 40);
    assert_int_equal(p.counters.frames_good, 40);
    assert_true(trka_parser_size() == sizeof(trka_parser_t));
}

static void test_pull_finish(void **state)
{
    trka_parser_t p;
    trka_frame_t out[TRKA_MAX_FRAMES_PER_PACKET];
    const char *csv = "t,ap,tag,rssi\n1,2,0x1,-50\n3,4,0x2,-60"; /* no final newline */
    size_t used, n;
    (void)state;
    assert_int_equal(trka_parser_init(&p, trka_adapter_find("csv"), NULL, NULL), TRK_OK);
    assert_int_equal(trka_parser_pull(&p, (const uint8_t *)csv, strlen(csv), &used, out, N(out), &n), TRK_OK);
    assert_int_equal(used, strlen(csv));
    assert_int_equal(n, 1);
    assert_int_equal(trka_parser_pull_finish(&p, out, N(out), &n), TRK_OK);
    assert_int_equal(n, 1);
    assert_int_equal(out[0].tag, 2);
    assert_int_equal(out[0].ap, 4);
    assert_int_equal(trka_parser_pull_finish(&p, out, N(out), &n), TRK_OK);
    assert_int_equal(n, 0);
    assert_int_equal(trka_parser_pull_finish(&p, out, 2, &n), TRK_E_ARG);
}

static void test_lookup(void **state)
{
    static const char *names[] = {"nrf", "sensniff", "ti", "xbee", "xbee2", "node", "candump", "csv"};
    size_t i;
    (void)state;
    assert_int_equal(trka_adapter_count(), N(names));
    for (i = 0; i < N(names); i++) {
        const trka_adapter_t *a = trka_adapter_find(names[i]);
        assert_non_null(a);
        assert_ptr_equal(a, trka_adapter_at(i));
        assert_string_equal(trka_adapter_name(a), names[i]);
        assert_true(strlen(trka_adapter_description(a)) > 0);
    }
    assert_null(trka_adapter_find("NRF"));
    assert_null(trka_adapter_find(NULL));
    assert_null(trka_adapter_at(N(names)));
    assert_string_equal(trka_adapter_name(NULL), "");
    assert_int_equal(trka_parser_init(NULL, trka_adapter_at(0), NULL, NULL), TRK_E_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_clean),
        cmocka_unit_test(test_garbage_between),
        cmocka_unit_test(test_garbage_inside),
        cmocka_unit_test(test_cut_short),
        cmocka_unit_test(test_nrf_time_wrap),
        cmocka_unit_test(test_nrf_bad_lines),
        cmocka_unit_test(test_long_line),
        cmocka_unit_test(test_set_channel_and_options),
        cmocka_unit_test(test_ti_fcs_and_crc_flag),
        cmocka_unit_test(test_ti_cfg_frequency),
        cmocka_unit_test(test_xbee_bad),
        cmocka_unit_test(test_truncated_at_end),
        cmocka_unit_test(test_node_bad),
        cmocka_unit_test(test_candump_bad),
        cmocka_unit_test(test_csv_variants),
        cmocka_unit_test(test_pull_api),
        cmocka_unit_test(test_pull_finish),
        cmocka_unit_test(test_lookup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
