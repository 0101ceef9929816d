/* The capture line codec (daemon/capture/capline.h) on its own: every text function at every
 * buffer size, the header line offsets the Python tools read whole values from, the parsers'
 * argument checks. The file reader and writer on top of it are test_capture.c's. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "capline.h"

static char g_what[TRKD_CAPLINE_WHAT_MAX];

/* A text function at every capacity below the text's: TRK_E_NOMEM, the size needed reported,
 * nothing half-written; at the exact size and above: the same text. */
typedef trk_status_t (*text_fn)(const void *arg, char *buf, size_t cap, size_t *len);

static void prv_every_capacity(text_fn fn, const void *arg, const char *expect)
{
    char buf[1024];
    size_t len = 0, want = strlen(expect), cap;
    assert_true(want + 1 <= sizeof buf);
    for (cap = 0; cap <= want; cap++) {
        memset(buf, 'x', sizeof buf);
        assert_int_equal(fn(arg, cap ? buf : NULL, cap, &len), TRK_E_NOMEM);
        assert_int_equal(len, want);
        if (cap)
            assert_int_equal(buf[0], '\0');
    }
    for (cap = want + 1; cap <= want + 3; cap++) {
        assert_int_equal(fn(arg, buf, cap, &len), TRK_OK);
        assert_int_equal(len, want);
        assert_string_equal(buf, expect);
    }
}

static trk_status_t prv_header(const void *arg, char *buf, size_t cap, size_t *len)
{
    return trkd_capline_header_text(arg, 1, buf, cap, len);
}

static trk_status_t prv_source(const void *arg, char *buf, size_t cap, size_t *len)
{
    return trkd_capline_source_text(arg, buf, cap, len);
}

static trk_status_t prv_data(const void *arg, char *buf, size_t cap, size_t *len)
{
    return trkd_capline_data_text(1700000000000001, "p0", arg, 70, buf, cap, len);
}

static trk_status_t prv_event(const void *arg, char *buf, size_t cap, size_t *len)
{
    return trkd_capline_event_text(5, "p0", "close", arg, buf, cap, len);
}

static trk_status_t prv_field(const void *arg, char *buf, size_t cap, size_t *len)
{
    return trkd_capline_field_text("entity", arg, buf, cap, len);
}

static void test_texts_at_every_capacity(void **state)
{
    trkd_capture_header_t h;
    uint8_t data[70];
    size_t i;
    (void)state;
    memset(&h, 0, sizeof h);
    snprintf(h.created, sizeof h.created, "2026-12-17T00:00:00Z");
    snprintf(h.notes, sizeof h.notes, "one\ntwo");
    snprintf(h.sources[0].name, sizeof h.sources[0].name, "p0");
    snprintf(h.sources[0].adapter, sizeof h.sources[0].adapter, "nrf");
    h.sources[0].ap = 12;
    h.sources[0].has_ap = 1;
    h.sources[0].baud = 460800;
    h.n_sources = 1;
    prv_every_capacity(prv_header, &h,
                       "# trk-capture 1\n# created: 2026-12-17T00:00:00Z\n# notes: one\n# notes: two\n"
                       "# source: p0 adapter=nrf ap=12 baud=460800\n");
    prv_every_capacity(prv_source, &h.sources[0], "# source: p0 adapter=nrf ap=12 baud=460800\n");
    for (i = 0; i < sizeof data; i++)
        data[i] = (uint8_t)(i * 7);
    {
        char expect[400], *p = expect;
        p += sprintf(p, "1700000000.000001 p0 ");
        for (i = 0; i < 64; i++)
            p += sprintf(p, "%02x", data[i]);
        p += sprintf(p, "\n1700000000.000001 p0 ");
        for (; i < 70; i++)
            p += sprintf(p, "%02x", data[i]);
        sprintf(p, "\n");
        prv_every_capacity(prv_data, data, expect);
        assert_true(strlen(expect) < TRKD_CAPLINE_DATA_MAX(70, 2));
    }
    prv_every_capacity(prv_event, "unplugged", "0.000005 p0 !close unplugged\n");
    prv_every_capacity(prv_field, "alice tags=0x1001", "# entity: alice tags=0x1001\n");
}

static void test_text_args(void **state)
{
    char buf[64];
    size_t n;
    uint8_t b = 1;
    (void)state;
    assert_int_equal(trkd_capline_header_text(NULL, 1, buf, sizeof buf, &n), TRK_E_ARG);
    assert_int_equal(trkd_capline_source_text(NULL, buf, sizeof buf, &n), TRK_E_ARG);
    assert_int_equal(trkd_capline_data_text(0, "p", &b, 0, buf, sizeof buf, &n), TRK_E_ARG);
    assert_int_equal(trkd_capline_data_text(-1, "p", &b, 1, buf, sizeof buf, &n), TRK_E_ARG);
    assert_int_equal(trkd_capline_data_text(0, NULL, &b, 1, buf, sizeof buf, &n), TRK_E_ARG);
    assert_int_equal(trkd_capline_event_text(0, "p", "reboot", NULL, buf, sizeof buf, &n), TRK_E_ARG);
    assert_int_equal(trkd_capline_event_text(-1, "p", "open", NULL, buf, sizeof buf, &n), TRK_E_ARG);
    assert_int_equal(trkd_capline_event_text(0, "p", "open", NULL, buf, sizeof buf, &n), TRK_OK);
    assert_string_equal(buf, "0.000000 p !open\n");
    assert_int_equal(trkd_capline_field_text("", "v", buf, sizeof buf, &n), TRK_E_ARG);
    assert_int_equal(trkd_capline_field_text("k", "a\nb", buf, sizeof buf, &n), TRK_E_ARG);
    assert_int_equal(trkd_capline_field_text("a: b", "v", buf, sizeof buf, &n), TRK_E_ARG);
    assert_int_equal(trkd_capline_time_text(-1, buf, sizeof buf), TRK_E_ARG);
    assert_int_equal(trkd_capline_time_text(1, buf, 8), TRK_E_NOMEM);
    assert_int_equal(trkd_capline_time_text(1700000000123456, buf, sizeof buf), TRK_OK);
    assert_string_equal(buf, "1700000000.123456");
}

/* Header lines: the fields cut at their sizes, the offsets of the whole key and value. */
static void test_header_offsets(void **state)
{
    trkd_capture_header_t h;
    char line[2100];
    int other = -1;
    size_t k = 99, v = 99;
    (void)state;
    memset(&h, 0, sizeof h);
    snprintf(line, sizeof line, "#  entity: alice tags=0x1001");
    assert_int_equal(trkd_capline_header(&h, line, &other, &k, &v, g_what, sizeof g_what), TRK_OK);
    assert_int_equal(other, 1);
    assert_string_equal(line + k, "entity");
    assert_string_equal(line + v, "alice tags=0x1001");
    memset(line, 0, sizeof line);
    memcpy(line, "# command: ", 11);
    memset(line + 11, 'c', 2000);
    assert_int_equal(trkd_capline_header(&h, line, &other, &k, &v, g_what, sizeof g_what), TRK_OK);
    assert_int_equal(other, 0);
    assert_int_equal(strlen(line + v), 2000);                  /* whole at the offset */
    assert_int_equal(strlen(h.command), sizeof h.command - 1); /* cut in the struct */
    snprintf(line, sizeof line, "# a plain comment");
    assert_int_equal(trkd_capline_header(&h, line, &other, &k, &v, g_what, sizeof g_what), TRK_OK);
    assert_int_equal(other, 0);
    assert_int_equal(v, 0);
    snprintf(line, sizeof line, "# source: p adapter=nrf ap=-1");
    assert_int_equal(trkd_capline_header(&h, line, NULL, NULL, NULL, g_what, sizeof g_what), TRK_E_FORMAT);
    assert_string_equal(g_what, "source p: bad ap '-1'");
    snprintf(line, sizeof line, "no hash");
    assert_int_equal(trkd_capline_header(&h, line, NULL, NULL, NULL, g_what, sizeof g_what), TRK_E_ARG);
}

static void test_parsers(void **state)
{
    trkd_capture_header_t h;
    trkd_capture_rec_t rec;
    char line[TRKD_CAPTURE_LINE_MAX * 2];
    int64_t t;
    int v = 0;
    (void)state;
    memset(&h, 0, sizeof h);
    assert_int_equal(trkd_capline_magic("# trk-capture 1", &v, g_what, sizeof g_what), TRK_OK);
    assert_int_equal(v, 1);
    assert_int_equal(trkd_capline_magic("t,ap,tag,rssi", &v, g_what, sizeof g_what), TRK_E_FORMAT);
    assert_int_equal(trkd_capline_is_magic("t,ap,tag,rssi"), 0);
    assert_int_equal(trkd_capline_magic("# trk-capture 3", &v, g_what, sizeof g_what), TRK_E_VERSION);
    assert_int_equal(trkd_capline_magic(NULL, &v, g_what, sizeof g_what), TRK_E_ARG);
    snprintf(line, sizeof line, "# source: p0 adapter=nrf");
    assert_int_equal(trkd_capline_header(&h, line, NULL, NULL, NULL, g_what, sizeof g_what), TRK_OK);
    snprintf(line, sizeof line, "# source: p1 adapter=ti");
    assert_int_equal(trkd_capline_header(&h, line, NULL, NULL, NULL, g_what, sizeof g_what), TRK_OK);
    snprintf(line, sizeof line, "2.5 p1 0aff");
    assert_int_equal(trkd_capline_record(&h, line, 0, &rec, g_what, sizeof g_what), TRK_OK);
    assert_int_equal(rec.source, 1);
    assert_int_equal(rec.t_us, 2500000);
    assert_int_equal(rec.len, 2);
    assert_int_equal(rec.data[1], 0xff);
    snprintf(line, sizeof line, "2.4 p1 0aff");
    assert_int_equal(trkd_capline_record(&h, line, 2500000, &rec, g_what, sizeof g_what), TRK_E_FORMAT);
    assert_string_equal(g_what, "time goes back (2.4 s is before the previous record)");
    /* Longer than any line the file reader passes: refused, not written past rec.data. */
    memcpy(line, "1 p0 ", 5);
    memset(line + 5, 'a', 2 * sizeof rec.data + 2);
    line[5 + 2 * sizeof rec.data + 2] = '\0';
    assert_int_equal(trkd_capline_record(&h, line, 0, &rec, g_what, sizeof g_what), TRK_E_FORMAT);
    assert_string_equal(g_what, "more than 2048 data bytes on one line");
    assert_int_equal(trkd_capline_record(NULL, line, 0, &rec, g_what, sizeof g_what), TRK_E_ARG);
    assert_int_equal(trkd_capline_time("12.000001", &t), TRK_OK);
    assert_int_equal(t, 12000001);
    assert_int_equal(trkd_capline_time("12.", &t), TRK_E_FORMAT);
    assert_int_equal(trkd_capline_time("1234567890123", &t), TRK_E_FORMAT);
    assert_int_equal(trkd_capline_time(NULL, &t), TRK_E_ARG);
    assert_int_equal(trkd_capline_find_source(&h, "p1"), 1);
    assert_int_equal(trkd_capline_find_source(&h, "p2"), -1);
    assert_int_equal(trkd_capline_abi_sizeof("rec"), sizeof(trkd_capture_rec_t));
    assert_int_equal(trkd_capline_abi_sizeof("header"), sizeof(trkd_capture_header_t));
    assert_int_equal(trkd_capline_abi_sizeof("source"), sizeof(trkd_capture_source_t));
    assert_int_equal(trkd_capline_abi_sizeof("other"), 0);
}

/* Data records of every length up to 40 bytes (the 16-digit blocks and the rest), every
 * byte value in both cases of hex, and every character that is not a hex digit at every
 * position: the bytes, or the error naming that column. */
static void test_hex_data(void **state)
{
    static const char lower[] = "0123456789abcdef", upper[] = "0123456789ABCDEF";
    trkd_capture_header_t h;
    trkd_capture_rec_t rec;
    char line[128];
    size_t n, i, pos;
    (void)state;
    memset(&h, 0, sizeof h);
    snprintf(line, sizeof line, "# source: p0 adapter=nrf");
    assert_int_equal(trkd_capline_header(&h, line, NULL, NULL, NULL, g_what, sizeof g_what), TRK_OK);
    for (n = 1; n <= 40; n++) {
        for (unsigned v0 = 0; v0 < 256; v0 += 7) {
            const char *digits = (v0 / 7) % 2 ? upper : lower;
            memcpy(line, "1.5 p0 ", 7);
            for (i = 0; i < n; i++) {
                unsigned v = (v0 + 37 * i) & 0xFFu;
                line[7 + 2 * i] = digits[v >> 4];
                line[8 + 2 * i] = digits[v & 15u];
            }
            line[7 + 2 * n] = '\0';
            assert_int_equal(trkd_capline_record(&h, line, 0, &rec, g_what, sizeof g_what), TRK_OK);
            assert_int_equal(rec.len, n);
            for (i = 0; i < n; i++)
                assert_int_equal(rec.data[i], (v0 + 37 * i) & 0xFFu);
        }
    }
    for (pos = 0; pos < 40; pos++) {
        for (unsigned c = 1; c < 256; c++) {
            char want[64];
            if (strchr("0123456789abcdefABCDEF", (int)c) || (pos == 0 && c == '!')) /* '!': an event */
                continue;
            memcpy(line, "1.5 p0 ", 7);
            memset(line + 7, 'e', 40);
            line[7 + 40] = '\0';
            line[7 + pos] = (char)c;
            assert_int_equal(trkd_capline_record(&h, line, 0, &rec, g_what, sizeof g_what), TRK_E_FORMAT);
            snprintf(want, sizeof want, "bad hex digit at column %zu", 8 + pos);
            assert_string_equal(g_what, want);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_texts_at_every_capacity),
        cmocka_unit_test(test_text_args),
        cmocka_unit_test(test_header_offsets),
        cmocka_unit_test(test_parsers),
        cmocka_unit_test(test_hex_data),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
