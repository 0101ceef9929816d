/* Capture format reader/writer (docs/capture-format.md). Times are kept as integer
 * microseconds so that a capture written and read back is bit-identical. */
#include "capture.h"
#include "capline.h"
#include "csvlog.h"

#include <ctype.h>
#include <errno.h>
#include <inttypes.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

trk_status_t trkd_capture_fail_(const trkd_capture_reader_t *r, char *err, size_t errlen, trk_status_t st,
                                const char *fmt, ...)
{
    if (err && errlen) {
        int n = snprintf(err, errlen, "%s:%lu: ", r->path, r->line);
        if (n >= 0 && (size_t)n < errlen) {
            va_list ap;
            va_start(ap, fmt);
            vsnprintf(err + n, errlen - (size_t)n, fmt, ap);
            va_end(ap);
        }
    }
    return st;
}

/* Length of what fgets() wrote into b (cap bytes, the rest of it filler that is neither '\n'
 * nor NUL): up to its newline, else up to its terminator, the last NUL in b. */
static size_t prv_chunk_len(const char *b, size_t cap)
{
    const char *nl = memchr(b, '\n', cap - 1);
    size_t k = cap - 1;
    if (nl)
        return (size_t)(nl - b) + 1;
    while (k > 0 && b[k] != '\0')
        k--;
    return k;
}

/* Reads one line into r->buf without its newline. 1 = got a line, 0 = EOF, -1 = too long,
 * -2 = read error, -3 = a NUL byte (r->nul_col: its column). A last line without newline
 * sets r->unterminated. fgets() finds the newline a block at a time (getc per byte was ~19 %
 * of an hour's replay), but cannot say how much it read when the line holds a NUL byte: so
 * the bytes of r->buf it does not write are a filler that is neither '\n' nor NUL, and the
 * end of what it wrote is its newline or else its terminator. The filler is put back over
 * the previous line (r->buf_used bytes) first. Not fread() into a buffer of our own: on a pipe
 * (trackd reading a live capture from stdin) fread() waits for a whole block, fgets() returns
 * each line as it arrives. */
int trkd_capture_read_line_(trkd_capture_reader_t *r)
{
    size_t n = 0; /* characters of the line so far, its newline included */
    int nl = 0, nul = 0;

    r->unterminated = 0;
    if (!r->buf_ready) {
        r->buf_used = sizeof r->buf;
        r->buf_ready = 1;
    }
    while (!nl) {
        size_t k, z;
        memset(r->buf, TRKD_CAPTURE_FILLER, r->buf_used);
        r->buf_used = 0;
        if (!fgets(r->buf, (int)sizeof r->buf, r->f))
            break;
        k = prv_chunk_len(r->buf, sizeof r->buf);
        r->buf_used = k + 1;
        nl = r->buf[k - 1] == '\n';
        z = strlen(r->buf);
        if (z < k && !nul) {
            nul = 1;
            r->nul_col = (unsigned long)(n + z) + 1;
        }
        n += k;
        if (!nl && k + 1 < sizeof r->buf)
            break; /* short of a full buffer without a newline: the end of the file, or an error */
        /* else a line longer than the buffer: read on to its end, it is refused below */
    }
    if (!nl && ferror(r->f)) {
        r->buf_ready = 0; /* fgets() may have written anything */
        return -2;
    }
    if (!nl && n == 0)
        return 0;
    r->line++;
    if (nl)
        n--;
    else
        r->unterminated = 1;
    if (n > TRKD_CAPTURE_LINE_MAX)
        return -1;
    if (nul)
        return -3;
    if (n && r->buf[n - 1] == '\r')
        n--;
    r->buf[n] = '\0';
    return 1;
}

/* A header line through the line codec, its message prefixed with file:line. */
static trk_status_t prv_header_line(trkd_capture_reader_t *r, char *err, size_t errlen)
{
    char what[TRKD_CAPLINE_WHAT_MAX];
    trk_status_t st = trkd_capline_header(&r->hdr, r->buf, NULL, NULL, NULL, what, sizeof what);
    return st == TRK_OK ? TRK_OK : trkd_capture_fail_(r, err, errlen, st, "%s", what);
}

trk_status_t trkd_capture_open_stream(trkd_capture_reader_t *r, FILE *f, const char *name, char *err,
                                      size_t errlen)
{
    int got;
    trk_status_t st;
    if (!r || !f || !name)
        return TRK_E_ARG;
    memset(r, 0, sizeof *r);
    r->f = f;
    snprintf(r->path, sizeof r->path, "%s", name);
    got = trkd_capture_read_line_(r);
    if (got > 0 && !trkd_capline_is_magic(r->buf) && trkd_csvlog_detect(name, r->buf))
        return trkd_csvlog_open(r, err, errlen);
    if (got <= 0 && r->line == 0)
        r->line = 1;
    {
        char what[TRKD_CAPLINE_WHAT_MAX];
        st = trkd_capline_magic(got > 0 ? r->buf : "", &r->hdr.version, what, sizeof what);
        if (st != TRK_OK)
            return trkd_capture_fail_(r, err, errlen, st, "%s", what);
    }
    for (;;) {
        got = trkd_capture_read_line_(r);
        if (got == 0)
            return TRK_OK;
        if (got == -1)
            return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT, "line longer than %d characters",
                                      TRKD_CAPTURE_LINE_MAX);
        if (got == -2)
            return trkd_capture_fail_(r, err, errlen, TRK_E_IO, "read error: %s", strerror(errno));
        if (got == -3)
            return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT,
                                      "NUL byte at column %lu (a binary file, or a "
                                      "disk error?)",
                                      r->nul_col);
        if (r->buf[0] == '#') {
            st = prv_header_line(r, err, errlen);
            if (st != TRK_OK)
                return st;
            continue;
        }
        if (r->buf[0] == '\0')
            continue;
        r->pending = 1; /* first record: keep it for trkd_capture_next() */
        return TRK_OK;
    }
}

trk_status_t trkd_capture_open(trkd_capture_reader_t *r, const char *path, char *err, size_t errlen)
{
    FILE *f;
    trk_status_t st;
    if (!r || !path)
        return TRK_E_ARG;
    if (strcmp(path, "-") == 0)
        return trkd_capture_open_stream(r, stdin, "<stdin>", err, errlen);
    f = fopen(path, "r");
    if (!f) {
        if (err && errlen)
            snprintf(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        memset(r, 0, sizeof *r);
        return TRK_E_IO;
    }
    st = trkd_capture_open_stream(r, f, path, err, errlen);
    r->f = f;
    r->owns_f = 1;
    if (st != TRK_OK)
        trkd_capture_close(r);
    return st;
}

int trkd_capture_find_source(const trkd_capture_header_t *h, const char *name)
{
    return trkd_capline_find_source(h, name);
}

static trk_status_t prv_record(trkd_capture_reader_t *r, trkd_capture_rec_t *rec, char *err, size_t errlen)
{
    char what[TRKD_CAPLINE_WHAT_MAX];
    trk_status_t st = trkd_capline_record(&r->hdr, r->buf, r->last_t_us, rec, what, sizeof what);
    if (st != TRK_OK)
        return trkd_capture_fail_(r, err, errlen, st, "%s", what);
    rec->line = r->line;
    r->last_t_us = rec->t_us;
    return TRK_OK;
}

/* The last line had no newline and does not parse: the file was cut in the middle of a
 * record (a crash, a full disk, a copy that stopped). Everything before it is good. */
static trk_status_t prv_truncated(trkd_capture_reader_t *r, char *err, size_t errlen)
{
    r->truncated = 1;
    (void)trkd_capture_fail_(r, err, errlen, TRK_E_EMPTY,
                             "the capture ends in the middle of a record (cut off?); "
                             "replayed everything before this line");
    return TRK_E_EMPTY;
}

trk_status_t trkd_capture_next(trkd_capture_reader_t *r, trkd_capture_rec_t *rec, char *err, size_t errlen)
{
    trk_status_t st;

    if (!r || !rec || !r->f)
        return TRK_E_ARG;
    if (r->truncated)
        return TRK_E_EMPTY;
    if (r->csv)
        return trkd_csvlog_next(r, rec, err, errlen);
    for (;;) {
        if (r->pending) {
            r->pending = 0;
        } else {
            int got = trkd_capture_read_line_(r);
            if (got == 0)
                return TRK_E_EMPTY;
            if (got < 0 && got != -2 && r->unterminated)
                return prv_truncated(r, err, errlen);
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
        }
        if (r->buf[0] == '#' || r->buf[0] == '\0')
            continue;
        st = prv_record(r, rec, err, errlen);
        if (st == TRK_E_FORMAT && r->unterminated)
            return prv_truncated(r, err, errlen);
        return st;
    }
}

void trkd_capture_close(trkd_capture_reader_t *r)
{
    if (r && r->f && r->owns_f)
        fclose(r->f);
    if (r)
        r->f = NULL;
}

/* Writes a text the line codec made; a text longer than the stack buffer is made again in
 * heap memory of the size the codec asked for. */
static trk_status_t prv_write(FILE *f, const char *text, size_t len)
{
    return fwrite(text, 1, len, f) == len && !ferror(f) ? TRK_OK : TRK_E_IO;
}

trk_status_t trkd_capture_write_header(FILE *f, const trkd_capture_header_t *h)
{
    char stack[4096], *heap;
    size_t len;
    trk_status_t st;
    if (!f || !h)
        return TRK_E_ARG;
    st = trkd_capline_header_text(h, 1, stack, sizeof stack, &len);
    if (st == TRK_OK)
        return prv_write(f, stack, len);
    if (st != TRK_E_NOMEM || (heap = malloc(len + 1)) == NULL)
        return st == TRK_E_NOMEM ? TRK_E_NOMEM : st;
    st = trkd_capline_header_text(h, 1, heap, len + 1, &len);
    if (st == TRK_OK)
        st = prv_write(f, heap, len);
    free(heap);
    return st;
}

trk_status_t trkd_capture_write_data(FILE *f, int64_t t_us, const char *src, const uint8_t *data, size_t len)
{
    char buf[TRKD_CAPLINE_DATA_MAX(TRKD_CAPTURE_CHUNK, TRKD_CAPTURE_NAME_MAX)];
    size_t off = 0, n;
    trk_status_t st = TRK_OK;
    if (!f || !src || !data || len == 0 || t_us < 0 || strlen(src) >= TRKD_CAPTURE_NAME_MAX)
        return TRK_E_ARG;
    /* One line's worth at a time: the codec splits at the same TRKD_CAPTURE_CHUNK bytes. */
    for (; off < len && st == TRK_OK; off += TRKD_CAPTURE_CHUNK) {
        size_t k = len - off < TRKD_CAPTURE_CHUNK ? len - off : TRKD_CAPTURE_CHUNK;
        st = trkd_capline_data_text(t_us, src, data + off, k, buf, sizeof buf, &n);
        if (st == TRK_OK)
            st = prv_write(f, buf, n);
    }
    return st;
}

trk_status_t trkd_capture_write_event(FILE *f, int64_t t_us, const char *src, const char *event,
                                      const char *text)
{
    char buf[TRKD_CAPTURE_LINE_MAX + 2];
    size_t n;
    trk_status_t st;
    if (!f)
        return TRK_E_ARG;
    st = trkd_capline_event_text(t_us, src, event, text, buf, sizeof buf, &n);
    return st == TRK_OK ? prv_write(f, buf, n) : st;
}
