/* A CSV measurement log (t,ap,tag,rssi[,...]) read as a capture with one source, so that
 * `trackd --replay log.csv` plays it on the log's own clock (docs/capture-format.md "CSV
 * logs"). Each row's time is read by the csv adapter itself (firmware-adapters/src/csv.c),
 * the parser trackd then runs on the same bytes, so the reader and the daemon can never
 * disagree about columns, header detection or epoch vs relative times. */
#include "csvlog.h"

#include <ctype.h>
#include <errno.h>
#include <string.h>

static void prv_on_frame(void *user, const trka_frame_t *f)
{
    trkd_capture_reader_t *r = user;
    r->csv_t = f->t;
    r->csv_frames++;
}

int trkd_csvlog_detect(const char *path, const char *first_line)
{
    size_t n = path ? strlen(path) : 0;
    if (n >= 4 && path[n - 4] == '.' && tolower((unsigned char)path[n - 3]) == 'c' &&
        tolower((unsigned char)path[n - 2]) == 's' && tolower((unsigned char)path[n - 1]) == 'v')
        return 1;
    return first_line && first_line[0] != '#' && strchr(first_line, ',') != NULL;
}

/* Feeds r->buf (one line) to the csv adapter. 1 = a row with a frame (time in csv_t),
 * 0 = a line without a frame that the adapter accepted (a header), -1 = a bad row. */
static int prv_feed(trkd_capture_reader_t *r)
{
    uint64_t bad = r->csv_parser.counters.frames_bad;
    static const uint8_t lf = '\n';
    r->csv_frames = 0;
    (void)trka_parser_feed(&r->csv_parser, (const uint8_t *)r->buf, strlen(r->buf));
    (void)trka_parser_feed(&r->csv_parser, &lf, 1);
    if (r->csv_parser.counters.frames_bad != bad)
        return -1;
    return r->csv_frames > 0;
}

static int prv_skippable(const char *s)
{
    while (*s == ' ' || *s == '\t')
        s++;
    return *s == '\0' || *s == '#';
}

static trk_status_t prv_bad_row(trkd_capture_reader_t *r, char *err, size_t errlen)
{
    return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT,
                              "CSV row not understood by the csv adapter (columns t,ap,tag,rssi "
                              "by header names or in this order; docs/adapters.md)");
}

trk_status_t trkd_csvlog_open(trkd_capture_reader_t *r, char *err, size_t errlen)
{
    trkd_capture_source_t *s = &r->hdr.sources[0];

    r->csv = 1;
    r->hdr.version = TRKD_CAPTURE_VERSION;
    r->hdr.n_sources = 1;
    snprintf(s->name, sizeof s->name, "%s", TRKD_CAPTURE_CSV_SOURCE);
    snprintf(s->adapter, sizeof s->adapter, "csv");
    snprintf(r->hdr.notes, sizeof r->hdr.notes, "CSV measurement log %.900s", r->path);
    if (trka_parser_init(&r->csv_parser, trka_adapter_find("csv"), prv_on_frame, r) != TRK_OK)
        return trkd_capture_fail_(r, err, errlen, TRK_E_UNSUPPORTED, "this build has no csv adapter");
    r->pending = 2; /* line 1 is in buf, not yet fed */
    return TRK_OK;
}

/* Reads and feeds lines until one the adapter accepted: *kind 1 = a row (its time in
 * csv_t), 0 = a header. pending 1: buf holds a row already fed; 2: a line not yet fed. */
static trk_status_t prv_next_line(trkd_capture_reader_t *r, int *kind, char *err, size_t errlen)
{
    if (r->pending == 1) {
        r->pending = 0;
        *kind = 1;
        return TRK_OK;
    }
    for (;;) {
        int got = r->pending == 2 ? 1 : trkd_capture_read_line_(r);
        r->pending = 0;
        if (got == 0)
            return TRK_E_EMPTY;
        if (got == -1)
            return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT, "line longer than %d characters",
                                      TRKD_CAPTURE_LINE_MAX);
        if (got == -2)
            return trkd_capture_fail_(r, err, errlen, TRK_E_IO, "read error: %s", strerror(errno));
        if (got == -3)
            return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT,
                                      "NUL byte at column %lu (a binary "
                                      "file, or a disk error?)",
                                      r->nul_col);
        if (prv_skippable(r->buf))
            continue;
        *kind = prv_feed(r);
        if (*kind < 0)
            return prv_bad_row(r, err, errlen);
        return TRK_OK;
    }
}

static trk_status_t prv_fill(trkd_capture_reader_t *r, trkd_capture_rec_t *rec, const char *line,
                             unsigned long lineno, int64_t t_us, char *err, size_t errlen)
{
    size_t n = strlen(line);
    if (n + 1 > sizeof rec->data)
        return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT, "CSV line longer than %zu characters",
                                  sizeof rec->data - 1);
    memcpy(rec->data, line, n);
    rec->data[n] = '\n';
    rec->len = n + 1;
    rec->t_us = t_us;
    rec->source = 0;
    rec->kind = TRKD_CAPTURE_DATA;
    rec->event[0] = rec->text[0] = '\0';
    rec->line = lineno;
    return TRK_OK;
}

trk_status_t trkd_csvlog_next(trkd_capture_reader_t *r, trkd_capture_rec_t *rec, char *err, size_t errlen)
{
    int kind = 0;
    trk_status_t st;
    for (;;) {
        st = prv_next_line(r, &kind, err, errlen);
        if (st != TRK_OK)
            return st;
        if (kind == 1 || r->csv_rows)
            break;
        /* A header before the first row: it goes to trackd's parser at that row's time
         * (the adapter already took it; a later header replaces it, as in the adapter). */
        memcpy(r->csv_headbuf, r->buf, sizeof r->csv_headbuf);
        r->csv_head = 1;
        r->csv_head_line = r->line;
    }
    if (kind == 1) {
        if (r->csv_t < 0)
            return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT, "negative time in column t");
        if (r->csv_rows && r->csv_t < r->last_t_us)
            return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT,
                                      "time goes back (t is before the previous row; sort the log by t)");
        r->last_t_us = r->csv_t;
        r->csv_rows++;
    }
    if (r->csv_head) {
        /* The header line first, at the first row's time; that row comes next. */
        r->csv_head = 0;
        r->pending = 1;
        r->csv_rows--; /* counted again when the pending row is returned */
        return prv_fill(r, rec, r->csv_headbuf, r->csv_head_line, r->last_t_us, err, errlen);
    }
    /* A row, or a later header line (the adapter switches columns as trackd's will). */
    return prv_fill(r, rec, r->buf, r->line, r->last_t_us, err, errlen);
}
