/* Capture format: round trip, chunking, and one exact message per error class. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "capture.h"

static FILE *from_text(const char *text)
{
    FILE *f = tmpfile();
    assert_non_null(f);
    fputs(text, f);
    rewind(f);
    return f;
}

static void test_round_trip(void **state)
{
    static trkd_capture_header_t h;
    static trkd_capture_reader_t r;
    static trkd_capture_rec_t rec;
    uint8_t data[150];
    char err[256] = "";
    size_t i, total = 0;
    int lines = 0;
    FILE *f = tmpfile();
    (void)state;
    assert_non_null(f);
    memset(&h, 0, sizeof h);
    strcpy(h.created, "2026-12-13T08:00:00Z");
    strcpy(h.command, "trk-sim --seed 1");
    strcpy(h.notes, "first\nsecond");
    h.n_sources = 2;
    strcpy(h.sources[0].name, "port0");
    strcpy(h.sources[0].adapter, "sensniff");
    h.sources[0].ap = 12;
    h.sources[0].has_ap = 1;
    h.sources[0].baud = 460800;
    strcpy(h.sources[0].framing, "8N1");
    strcpy(h.sources[1].name, "can0");
    strcpy(h.sources[1].adapter, "candump");
    for (i = 0; i < sizeof data; i++)
        data[i] = (uint8_t)(i * 7);
    assert_int_equal(trkd_capture_write_header(f, &h), TRK_OK);
    assert_int_equal(trkd_capture_write_event(f, 1700000000000000, "port0", "open", NULL), TRK_OK);
    assert_int_equal(trkd_capture_write_data(f, 1700000000104512, "port0", data, sizeof data), TRK_OK);
    assert_int_equal(trkd_capture_write_event(f, 1700000012500001, "can0", "close", "unplugged"), TRK_OK);
    rewind(f);

    assert_int_equal(trkd_capture_open_stream(&r, f, "rt.trkcap", err, sizeof err), TRK_OK);
    assert_string_equal(r.hdr.created, "2026-12-13T08:00:00Z");
    assert_string_equal(r.hdr.command, "trk-sim --seed 1");
    assert_string_equal(r.hdr.notes, "first\nsecond");
    assert_int_equal(r.hdr.n_sources, 2);
    assert_string_equal(r.hdr.sources[0].adapter, "sensniff");
    assert_int_equal(r.hdr.sources[0].ap, 12);
    assert_int_equal(r.hdr.sources[0].baud, 460800);
    assert_int_equal(r.hdr.sources[1].has_ap, 0);

    assert_int_equal(trkd_capture_next(&r, &rec, err, sizeof err), TRK_OK);
    assert_int_equal(rec.kind, TRKD_CAPTURE_EVENT);
    assert_string_equal(rec.event, "open");
    while (trkd_capture_next(&r, &rec, err, sizeof err) == TRK_OK && rec.kind == TRKD_CAPTURE_DATA) {
        assert_true(rec.t_us == 1700000000104512);
        assert_true(rec.len <= TRKD_CAPTURE_CHUNK);
        assert_memory_equal(rec.data, data + total, rec.len);
        total += rec.len;
        lines++;
    }
    assert_int_equal(total, sizeof data);
    assert_int_equal(lines, 3); /* 64 + 64 + 22 */
    assert_int_equal(rec.kind, TRKD_CAPTURE_EVENT);
    assert_int_equal(rec.source, 1);
    assert_string_equal(rec.text, "unplugged");
    assert_true(rec.t_us == 1700000012500001);
    assert_int_equal(trkd_capture_next(&r, &rec, err, sizeof err), TRK_E_EMPTY);
    fclose(f);
}

static void expect_error(const char *text, trk_status_t want, const char *msg)
{
    static trkd_capture_reader_t r;
    static trkd_capture_rec_t rec;
    char err[256] = "";
    trk_status_t st;
    FILE *f = from_text(text);
    st = trkd_capture_open_stream(&r, f, "bad.trkcap", err, sizeof err);
    while (st == TRK_OK)
        st = trkd_capture_next(&r, &rec, err, sizeof err);
    fclose(f);
    assert_int_equal(st, want);
    assert_string_equal(err, msg);
}

#define HDR "# trk-capture 1\n# source: p0 adapter=nrf ap=3\n"

static void test_errors_name_file_and_line(void **state)
{
    (void)state;
    expect_error("hello\n", TRK_E_FORMAT,
                 "bad.trkcap:1: not a capture file (first line must be '# trk-capture 1')");
    expect_error("# trk-capture 2\n", TRK_E_VERSION,
                 "bad.trkcap:1: capture version 2 is not supported (this reader reads 1)");
    expect_error("# trk-capture 1\n# source: p0\n", TRK_E_FORMAT,
                 "bad.trkcap:2: source p0: missing adapter=");
    expect_error("# trk-capture 1\n# source: p0 adapter=nrf\n# source: p0 adapter=ti\n", TRK_E_FORMAT,
                 "bad.trkcap:3: source: duplicate name 'p0'");
    expect_error(HDR "1.5 p1 00\n", TRK_E_FORMAT, "bad.trkcap:3: source 'p1' is not declared in the header");
    expect_error(HDR "1.5 p0 abc\n", TRK_E_FORMAT,
                 "bad.trkcap:3: data must be an even, non-zero number of hex digits");
    expect_error(HDR "1.5 p0 00zz\n", TRK_E_FORMAT, "bad.trkcap:3: bad hex digit at column 10");
    expect_error(HDR "2.0 p0 00\n1.9 p0 00\n", TRK_E_FORMAT,
                 "bad.trkcap:4: time goes back (1.9 s is before the previous record)");
    expect_error(HDR "1.1234567 p0 00\n", TRK_E_FORMAT,
                 "bad.trkcap:3: bad time '1.1234567' (seconds with up to 6 decimals)");
    expect_error(HDR "1.0 p0 !unplug\n", TRK_E_FORMAT,
                 "bad.trkcap:3: unknown event '!unplug' (open, close, error)");
}

static void test_comments_and_blank_lines_are_skipped(void **state)
{
    static trkd_capture_reader_t r;
    static trkd_capture_rec_t rec;
    char err[256] = "";
    int n = 0;
    FILE *f = from_text(HDR "\n# a comment\n1 p0 0102\n\n3.25 p0 ff\r\n");
    (void)state;
    assert_int_equal(trkd_capture_open_stream(&r, f, "c.trkcap", err, sizeof err), TRK_OK);
    while (trkd_capture_next(&r, &rec, err, sizeof err) == TRK_OK)
        n++;
    assert_int_equal(n, 2);
    assert_true(rec.t_us == 3250000);
    assert_int_equal(rec.len, 1);
    assert_int_equal(rec.data[0], 0xff);
    assert_int_equal(rec.line, 7);
    fclose(f);
}

/* A CSV measurement log is read as one csv0 source, each row at its own t, the header line
 * first at the first row's time (docs/capture-format.md "CSV logs"). */
static void test_csv_log_rows_at_their_own_time(void **state)
{
    static trkd_capture_reader_t r;
    static trkd_capture_rec_t rec;
    static const int64_t want_t[] = {500000, 500000, 1250000, 1700000000250000};
    static const char *const want_line[] = {"t,ap,tag,rssi,extra", "0.5,11,0x11f4,-60,a",
                                            "1.25,12,0x11f4,-61.5,b", "1700000000.25,12,4596,-70,c"};
    char err[256] = "";
    int n = 0;
    FILE *f = from_text("# a comment\nt,ap,tag,rssi,extra\n0.5,11,0x11f4,-60,a\n\n1.25,12,0x11f4,-61.5,b\n"
                        "1700000000.25,12,4596,-70,c\n");
    (void)state;
    assert_int_equal(trkd_capture_open_stream(&r, f, "log.csv", err, sizeof err), TRK_OK);
    assert_int_equal(r.hdr.n_sources, 1);
    assert_string_equal(r.hdr.sources[0].name, TRKD_CAPTURE_CSV_SOURCE);
    assert_string_equal(r.hdr.sources[0].adapter, "csv");
    assert_int_equal(r.hdr.sources[0].has_ap, 0);
    while (trkd_capture_next(&r, &rec, err, sizeof err) == TRK_OK) {
        size_t len = strlen(want_line[n]);
        assert_true(n < 4);
        assert_true(rec.t_us == want_t[n]);
        assert_int_equal(rec.kind, TRKD_CAPTURE_DATA);
        assert_int_equal(rec.len, len + 1);
        assert_memory_equal(rec.data, want_line[n], len);
        assert_int_equal(rec.data[len], '\n');
        n++;
    }
    assert_int_equal(n, 4);
    assert_int_equal(rec.line, 6);
    fclose(f);
    expect_error("t,ap,tag,rssi\n1,1,1,-50\n0.5,1,1,-50\n", TRK_E_FORMAT,
                 "bad.trkcap:3: time goes back (t is before the previous row; sort the log by t)");
    expect_error("t,ap,tag,rssi\n1,1,1,x\n", TRK_E_FORMAT,
                 "bad.trkcap:2: CSV row not understood by the csv adapter (columns t,ap,tag,rssi "
                 "by header names or in this order; docs/adapters.md)");
}

/* A file cut in the middle of its last record (crash, full disk): every record before it
 * is read, then the end, with a warning naming the line. */
static void test_truncated_capture_reads_up_to_the_cut(void **state)
{
    static trkd_capture_reader_t r;
    static trkd_capture_rec_t rec;
    static const char *const cuts[] = {HDR "1 p0 0102\n2 p0 0304\n3 p0 05",
                                       HDR "1 p0 0102\n2 p0 0304\n3 p0 !clo", HDR "1 p0 0102\n2 p0 0304\n3.",
                                       HDR "1 p0 0102\n2 p0 0304\n3 p0 0"};
    (void)state;
    for (size_t i = 0; i < sizeof cuts / sizeof cuts[0]; i++) {
        char err[256] = "";
        int n = 0;
        trk_status_t st;
        FILE *f = from_text(cuts[i]);

        assert_int_equal(trkd_capture_open_stream(&r, f, "cut.trkcap", err, sizeof err), TRK_OK);
        while ((st = trkd_capture_next(&r, &rec, err, sizeof err)) == TRK_OK)
            n++;
        assert_int_equal(st, TRK_E_EMPTY);
        if (i == 0) {
            /* "05" is a whole byte: the cut may have been after it; it is read. */
            assert_int_equal(n, 3);
            assert_false(r.truncated);
        } else {
            assert_int_equal(n, 2);
            assert_true(r.truncated);
            assert_string_equal(err, "cut.trkcap:5: the capture ends in the middle of a record (cut off?); "
                                     "replayed everything before this line");
        }
        assert_int_equal(trkd_capture_next(&r, &rec, err, sizeof err), TRK_E_EMPTY);
        fclose(f);
    }
}

/* A NUL byte is its own error, not a confusing "bad hex digit" further on. */
static void test_nul_byte(void **state)
{
    static trkd_capture_reader_t r;
    static trkd_capture_rec_t rec;
    static const char text[] = HDR "1 p0 00\n2 p0 01\0002\n3 p0 03\n";
    char err[256] = "";
    FILE *f = tmpfile();

    (void)state;
    assert_non_null(f);
    assert_int_equal(fwrite(text, 1, sizeof text - 1, f), sizeof text - 1);
    rewind(f);
    assert_int_equal(trkd_capture_open_stream(&r, f, "nul.trkcap", err, sizeof err), TRK_OK);
    assert_int_equal(trkd_capture_next(&r, &rec, err, sizeof err), TRK_OK);
    assert_int_equal(trkd_capture_next(&r, &rec, err, sizeof err), TRK_E_FORMAT);
    assert_string_equal(err, "nul.trkcap:4: NUL byte at column 8 (a binary file, or a disk error?)");
    fclose(f);
}

/* Every other header and record check, each with its status and message. */
typedef struct cap_case {
    const char *text;
    trk_status_t st;
    const char *msg;
} cap_case_t;

static void test_every_check(void **state)
{
    static const cap_case_t cs[] = {
        {"# trk-capture x\n", TRK_E_FORMAT, ":1: bad version 'x'"},
        {"# trk-capture 1x\n", TRK_E_FORMAT, ":1: bad version '1x'"},
        {"# trk-capture 1\n# source: \n", TRK_E_FORMAT, ":2: source: bad or missing name ''"},
        {"# trk-capture 1\n# source: p/0 adapter=nrf\n", TRK_E_FORMAT,
         ":2: source: bad or missing name 'p/0'"},
        {"# trk-capture 1\n# source: p0 adapter\n", TRK_E_FORMAT,
         ":2: source p0: expected key=value, got 'adapter'"},
        {"# trk-capture 1\n# source: p0 adapter=n/rf\n", TRK_E_FORMAT,
         ":2: source p0: bad adapter name 'n/rf'"},
        {"# trk-capture 1\n# source: p0 adapter=nrf ap=x\n", TRK_E_FORMAT, ":2: source p0: bad ap 'x'"},
        {"# trk-capture 1\n# source: p0 adapter=nrf ap=99999999999\n", TRK_E_FORMAT,
         ":2: source p0: bad ap '99999999999'"},
        {"# trk-capture 1\n# source: p0 adapter=nrf baud=0\n", TRK_E_FORMAT, ":2: source p0: bad baud '0'"},
        {"# trk-capture 1\n# source: p0 adapter=nrf baud=fast\n", TRK_E_FORMAT,
         ":2: source p0: bad baud 'fast'"},
        {"# trk-capture 1\n# source: p0 adapter=nrf baud=200000000\n", TRK_E_FORMAT,
         ":2: source p0: bad baud '200000000'"},
        {"# trk-capture 1\n# source: p0 adapter=nrf colour=red device=/dev/x framing=8N1\n"
         "# site: office.site\n# notes: a\n# notes: b\n#\n# plain comment\n",
         TRK_E_EMPTY, ""},
        {HDR "1234567890123.0 p0 00\n", TRK_E_FORMAT,
         ":3: bad time '1234567890123.0' (seconds with up to 6 decimals)"},
        {HDR ".5 p0 00\n", TRK_E_FORMAT, ":3: bad time '.5' (seconds with up to 6 decimals)"},
        {HDR "1. p0 00\n", TRK_E_FORMAT, ":3: bad time '1.' (seconds with up to 6 decimals)"},
        {HDR "1.5x p0 00\n", TRK_E_FORMAT, ":3: bad time '1.5x' (seconds with up to 6 decimals)"},
        {HDR "1.5\n", TRK_E_FORMAT, ":3: expected '<time> <source> <payload>'"},
        {HDR "1.5 p0\n", TRK_E_FORMAT, ":3: missing payload after source 'p0'"},
        {HDR "1.5 p0 \n", TRK_E_FORMAT, ":3: data must be an even, non-zero number of hex digits"},
        {HDR "1.5 p0 z0\n", TRK_E_FORMAT, ":3: bad hex digit at column 8"},
        {HDR "1.5 p0 !open\n1.6 p0 !close unplugged\n1.7 p0 !error EIO\n", TRK_E_EMPTY, ""},
    };
    static trkd_capture_reader_t r;
    static trkd_capture_rec_t rec;
    char err[256], want[300];
    size_t i;
    int bad = 0;
    (void)state;
    for (i = 0; i < sizeof(cs) / sizeof(cs[0]); i++) {
        trk_status_t st;
        FILE *f = from_text(cs[i].text);
        err[0] = '\0';
        st = trkd_capture_open_stream(&r, f, "bad.trkcap", err, sizeof err);
        while (st == TRK_OK)
            st = trkd_capture_next(&r, &rec, err, sizeof err);
        fclose(f);
        snprintf(want, sizeof want, "%s%s", cs[i].msg[0] ? "bad.trkcap" : "", cs[i].msg);
        if (st != cs[i].st || strcmp(err, want) != 0) {
            print_message("cap %zu: status %d, message '%s'\n", i, (int)st,
                          strncmp(err, "bad.trkcap", 10) == 0 ? err + 10 : err);
            bad++;
        }
    }
    assert_int_equal(bad, 0);
}

/* More sources than the format allows. */
static void test_too_many_sources(void **state)
{
    char text[8192];
    size_t n = (size_t)snprintf(text, sizeof text, "# trk-capture 1\n");
    int i;
    (void)state;
    for (i = 0; i <= TRKD_CAPTURE_MAX_SOURCES; i++) {
        n += (size_t)snprintf(text + n, sizeof text - n, "# source: s%d adapter=nrf\n", i);
    }
    expect_error(text, TRK_E_RANGE, "bad.trkcap:66: more than 64 sources");
}

/* The writers refuse what the reader could not read back. */
static void test_writer_args(void **state)
{
    static trkd_capture_header_t h;
    FILE *f = tmpfile();
    const uint8_t d[1] = {0};
    (void)state;
    assert_non_null(f);
    memset(&h, 0, sizeof h);
    assert_int_equal(trkd_capture_write_header(NULL, &h), TRK_E_ARG);
    assert_int_equal(trkd_capture_write_header(f, NULL), TRK_E_ARG);
    assert_int_equal(trkd_capture_write_data(NULL, 1, "p0", d, 1), TRK_E_ARG);
    assert_int_equal(trkd_capture_write_data(f, 1, NULL, d, 1), TRK_E_ARG);
    assert_int_equal(trkd_capture_write_data(f, 1, "p0", NULL, 1), TRK_E_ARG);
    assert_int_equal(trkd_capture_write_data(f, 1, "p0", d, 0), TRK_E_ARG);
    assert_int_equal(trkd_capture_write_data(f, -1, "p0", d, 1), TRK_E_ARG);
    assert_int_equal(trkd_capture_write_event(NULL, 1, "p0", "open", NULL), TRK_E_ARG);
    assert_int_equal(trkd_capture_write_event(f, 1, NULL, "open", NULL), TRK_E_ARG);
    assert_int_equal(trkd_capture_write_event(f, 1, "p0", NULL, NULL), TRK_E_ARG);
    assert_int_equal(trkd_capture_write_event(f, -1, "p0", "open", NULL), TRK_E_ARG);
    assert_int_equal(trkd_capture_write_event(f, 1, "p0", "boot", NULL), TRK_E_ARG);
    assert_int_equal(trkd_capture_write_event(f, 1, "p0", "error", ""), TRK_OK);
    fclose(f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_every_check),
        cmocka_unit_test(test_too_many_sources),
        cmocka_unit_test(test_writer_args),
        cmocka_unit_test(test_errors_name_file_and_line),
        cmocka_unit_test(test_comments_and_blank_lines_are_skipped),
        cmocka_unit_test(test_csv_log_rows_at_their_own_time),
        cmocka_unit_test(test_truncated_capture_reads_up_to_the_cut),
        cmocka_unit_test(test_nul_byte),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
