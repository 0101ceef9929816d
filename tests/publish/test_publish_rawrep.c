/* Unit tests of the raw-report payload (daemon/publish/rawrep.h): round trip, every malformed
 * field gives an error naming it, version and gateway checks, full buffers, the shard hash. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "rawrep.h"

#define T0 INT64_C(1700000000000000)

static trkd_rawrep_t prv_rec(uint32_t ap, uint64_t tag, uint8_t mode, float rss, int seq, uint8_t kind,
                             int64_t ts, int64_t tgw)
{
    trkd_rawrep_t r = {.ap = ap,
                       .tag = tag,
                       .tag_mode = mode,
                       .rss_dbm = rss,
                       .has_seq = seq >= 0,
                       .seq = (uint8_t)(seq >= 0 ? seq : 0),
                       .t_kind = kind,
                       .t_sniffer = ts,
                       .t_gw_us = tgw};
    return r;
}

static void test_round_trip(void **st)
{
    const trkd_rawrep_t in[] = {
        prv_rec(11, 0x11f4, 16, -45.0f, 1, TRKD_RAWREP_T_NONE, 0, T0),
        prv_rec(4294967295u, 0x00124b0001020304ull, 64, -67.25f, 255, TRKD_RAWREP_T_DEVICE, 2469134,
                T0 + 51000),
        prv_rec(0, 0xaabbccddeeffull, 48, -101.7f, -1, TRKD_RAWREP_T_UNIX, T0 - 3000, T0 - 20),
    };
    char buf[1024], err[128];
    size_t len;
    trkd_rawrep_reader_t rd;
    trkd_rawrep_t out;
    (void)st;

    assert_int_equal(trkd_rawrep_header(buf, sizeof buf, "gw-1_a", T0, T0 + 80000, &len), TRK_OK);
    for (size_t i = 0; i < 3; i++)
        assert_int_equal(trkd_rawrep_append(buf, sizeof buf, &len, T0, &in[i]), TRK_OK);
    assert_int_equal(strlen(buf), len);
    assert_non_null(strstr(buf, "0x00124b0001020304")); /* the full 64-bit text form */
    assert_int_equal(trkd_rawrep_open(&rd, buf, len, err, sizeof err), TRK_OK);
    assert_string_equal(rd.gateway, "gw-1_a");
    assert_true(rd.t0_us == T0);
    assert_true(rd.sent_us == T0 + 80000);
    for (size_t i = 0; i < 3; i++) {
        assert_int_equal(trkd_rawrep_next(&rd, &out, err, sizeof err), TRK_OK);
        assert_int_equal(out.ap, in[i].ap);
        assert_true(out.tag == in[i].tag);
        assert_int_equal(out.tag_mode, in[i].tag_mode);
        assert_true(out.rss_dbm == in[i].rss_dbm); /* exact: %.9g reads back as the same float */
        assert_int_equal(out.has_seq, in[i].has_seq);
        assert_int_equal(out.seq, in[i].seq);
        assert_int_equal(out.t_kind, in[i].t_kind);
        assert_true(out.t_sniffer == in[i].t_sniffer);
        assert_true(out.t_gw_us == in[i].t_gw_us);
    }
    assert_int_equal(trkd_rawrep_next(&rd, &out, err, sizeof err), TRK_E_EMPTY);
}

/* One record line after a good header: the error must name the field and the line. */
static void prv_bad_line(const char *line, const char *field)
{
    char msg[256], err[160], want[64];
    trkd_rawrep_reader_t rd;
    trkd_rawrep_t r;
    int n =
        snprintf(msg, sizeof msg, "R1 gw 1700000000000000 1700000000050000\n%s\n11 0x11f4 -45 1 0 -\n", line);

    assert_int_equal(trkd_rawrep_open(&rd, msg, (size_t)n, err, sizeof err), TRK_OK);
    err[0] = '\0';
    assert_int_equal(trkd_rawrep_next(&rd, &r, err, sizeof err), TRK_E_FORMAT);
    snprintf(want, sizeof want, "field '%s'", field);
    if (!strstr(err, want) || !strstr(err, "line 2"))
        fail_msg("'%s': error '%s' does not name %s on line 2", line, err, want);
    /* the reader went on to the next line */
    assert_int_equal(trkd_rawrep_next(&rd, &r, err, sizeof err), TRK_OK);
    assert_int_equal(r.ap, 11);
}

static void test_malformed_fields(void **st)
{
    (void)st;
    prv_bad_line("", "ap");
    prv_bad_line("x11 0x11f4 -45 1 0 -", "ap");
    prv_bad_line("4294967296 0x11f4 -45 1 0 -", "ap");
    prv_bad_line("-1 0x11f4 -45 1 0 -", "ap");
    prv_bad_line("11", "tag");
    prv_bad_line("11 0x11f4g -45 1 0 -", "tag");
    prv_bad_line("11 0x11f4", "rss");
    prv_bad_line("11 0x11f4 loud 1 0 -", "rss");
    prv_bad_line("11 0x11f4 -300 1 0 -", "rss");
    prv_bad_line("11 0x11f4 nan 1 0 -", "rss");
    prv_bad_line("11 0x11f4 -45", "seq");
    prv_bad_line("11 0x11f4 -45 256 0 -", "seq");
    prv_bad_line("11 0x11f4 -45 x 0 -", "seq");
    prv_bad_line("11 0x11f4 -45 1", "dt");
    prv_bad_line("11 0x11f4 -45 1 1.5 -", "dt");
    prv_bad_line("11 0x11f4 -45 1 0", "sniffer_time");
    prv_bad_line("11 0x11f4 -45 1 0 x5", "sniffer_time");
    prv_bad_line("11 0x11f4 -45 1 0 d", "sniffer_time");
    prv_bad_line("11 0x11f4 -45 1 0 d-5", "sniffer_time");
    prv_bad_line("11 0x11f4 -45 1 0 - extra", "sniffer_time");
    prv_bad_line("11 0x11f4 -45 1 0 - ", "sniffer_time");
}

static void prv_bad_header(const char *msg, trk_status_t want, const char *field)
{
    char err[160] = "", name[64];
    trkd_rawrep_reader_t rd;

    assert_int_equal(trkd_rawrep_open(&rd, msg, strlen(msg), err, sizeof err), want);
    snprintf(name, sizeof name, "field '%s'", field);
    if (!strstr(err, name) || !strstr(err, "line 1"))
        fail_msg("'%s': error '%s' does not name %s", msg, err, name);
}

static void test_header(void **st)
{
    (void)st;
    prv_bad_header("", TRK_E_FORMAT, "version");
    prv_bad_header("{\"class\":\"POSITION\"}\n", TRK_E_FORMAT, "version");
    prv_bad_header("R2 gw 1 2\n", TRK_E_UNSUPPORTED, "version");
    prv_bad_header("R1\n", TRK_E_FORMAT, "gateway");
    prv_bad_header("R1 g/w 1 2\n", TRK_E_FORMAT, "gateway");
    prv_bad_header("R1 gw\n", TRK_E_FORMAT, "t0");
    prv_bad_header("R1 gw 12ab 2\n", TRK_E_FORMAT, "t0");
    prv_bad_header("R1 gw 1\n", TRK_E_FORMAT, "sent");
    prv_bad_header("R1 gw 1 -\n", TRK_E_FORMAT, "sent");
    prv_bad_header("R1 gw 1 2 3\n", TRK_E_FORMAT, "sent");
}

static void test_begin_append_errors(void **st)
{
    char buf[64];
    size_t len = 0, before;
    trkd_rawrep_t r = prv_rec(11, 0x11f4, 16, -45.0f, 1, TRKD_RAWREP_T_NONE, 0, T0);
    (void)st;

    assert_int_equal(trkd_rawrep_header(buf, sizeof buf, "", T0, T0, &len), TRK_E_ARG);
    assert_int_equal(trkd_rawrep_header(buf, sizeof buf, "a b", T0, T0, &len), TRK_E_ARG);
    assert_int_equal(trkd_rawrep_header(buf, 8, "gw", T0, T0, &len), TRK_E_NOMEM);
    assert_int_equal(trkd_rawrep_header(buf, sizeof buf, "gw", T0, T0, &len), TRK_OK);
    assert_int_equal(trkd_rawrep_append(buf, sizeof buf, &len, T0, &r), TRK_OK);
    before = len;
    /* full: the message stays as it was */
    while (trkd_rawrep_append(buf, sizeof buf, &len, T0, &r) == TRK_OK)
        before = len;
    assert_int_equal(trkd_rawrep_append(buf, sizeof buf, &len, T0, &r), TRK_E_NOMEM);
    assert_int_equal(len, before);
    assert_int_equal(strlen(buf), len);
    r.tag_mode = 7;
    assert_int_equal(trkd_rawrep_append(buf, sizeof buf, &len, T0, &r), TRK_E_ARG);
    r.tag_mode = 16;
    r.t_kind = 9;
    assert_int_equal(trkd_rawrep_append(buf, sizeof buf, &len, T0, &r), TRK_E_ARG);
}

/* The longest header fits TRKD_RAWREP_HEADER_MAX. */
static void test_header_max(void **st)
{
    char buf[TRKD_RAWREP_HEADER_MAX], gw[TRKD_RAWREP_GW_MAX + 1];
    size_t len;
    (void)st;
    memset(gw, 'g', TRKD_RAWREP_GW_MAX);
    gw[TRKD_RAWREP_GW_MAX] = '\0';
    assert_int_equal(trkd_rawrep_header(buf, sizeof buf, gw, INT64_MIN / 2, INT64_MIN / 2, &len), TRK_OK);
    assert_int_equal(strlen(buf), len);
}

static void test_shard(void **st)
{
    unsigned count[4] = {0, 0, 0, 0};
    (void)st;
    assert_int_equal(trkd_rawrep_shard(0x11f4, 16, 1), 0);
    /* the same tag always lands in the same shard; 1000 tags spread over all four */
    assert_int_equal(trkd_rawrep_shard(0x00124b0001020304ull, 64, 4),
                     trkd_rawrep_shard(0x00124b0001020304ull, 64, 4));
    for (uint64_t t = 0; t < 1000; t++)
        count[trkd_rawrep_shard(0x00124b0000000000ull + t, 64, 4)]++;
    for (int i = 0; i < 4; i++)
        assert_in_range(count[i], 200, 300);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip), cmocka_unit_test(test_malformed_fields),
        cmocka_unit_test(test_header),     cmocka_unit_test(test_begin_append_errors),
        cmocka_unit_test(test_header_max), cmocka_unit_test(test_shard),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
