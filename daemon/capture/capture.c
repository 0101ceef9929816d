/* Capture format reader/writer (docs/capture-format.md). Times are kept as integer
 * microseconds so that a capture written and read back is bit-identical. */
#include "capture.h"
#include "csvlog.h"

#include <ctype.h>
#include <errno.h>
#include <inttypes.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

trk_status_t trkd_capture_fail_(const trkd_capture_reader_t *r, char *err, size_t errlen,
                                trk_status_t st, const char *fmt, ...)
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

static void copy_str(char *dst, size_t n, const char *src)
{
    snprintf(dst, n, "%s", src);
}

/* Reads one line into r->buf without its newline. 1 = got a line, 0 = EOF, -1 = too long,
 * -2 = read error, -3 = a NUL byte (r->nul_col: its column). A last line without newline
 * sets r->unterminated. getc_unlocked rather than fgets: fgets cannot tell a NUL byte from
 * the end of the line. */
int trkd_capture_read_line_(trkd_capture_reader_t *r)
{
    size_t n = 0;
    int c, nul = 0;

    r->unterminated = 0;
    while ((c = getc_unlocked(r->f)) != EOF && c != '\n') {
        if (c == '\0' && !nul) {
            nul = 1;
            r->nul_col = (unsigned long)n + 1;
        }
        if (n < TRKD_CAPTURE_LINE_MAX)
            r->buf[n] = (char)c;
        n++;
    }
    if (c == EOF && ferror(r->f))
        return -2;
    if (c == EOF && n == 0)
        return 0;
    r->line++;
    if (c == EOF)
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

static int valid_name(const char *s)
{
    size_t n = 0;
    for (; s[n]; n++) {
        unsigned char c = (unsigned char)s[n];
        if (!(isalnum(c) || c == '_' || c == '.' || c == ':' || c == '-'))
            return 0;
    }
    return n >= 1 && n < TRKD_CAPTURE_NAME_MAX;
}

static trk_status_t parse_source(trkd_capture_reader_t *r, char *val, char *err, size_t errlen)
{
    trkd_capture_header_t *h = &r->hdr;
    trkd_capture_source_t *s;
    char *save = NULL, *tok;
    unsigned i;

    if (h->n_sources >= TRKD_CAPTURE_MAX_SOURCES)
        return trkd_capture_fail_(r, err, errlen, TRK_E_RANGE, "more than %d sources", TRKD_CAPTURE_MAX_SOURCES);
    s = &h->sources[h->n_sources];
    memset(s, 0, sizeof *s);
    tok = strtok_r(val, " \t", &save);
    if (!tok || !valid_name(tok))
        return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT, "source: bad or missing name '%s'", tok ? tok : "");
    for (i = 0; i < h->n_sources; i++)
        if (strcmp(h->sources[i].name, tok) == 0)
            return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT, "source: duplicate name '%s'", tok);
    copy_str(s->name, sizeof s->name, tok);
    while ((tok = strtok_r(NULL, " \t", &save)) != NULL) {
        char *eq = strchr(tok, '=');
        char *v, *end;
        if (!eq)
            return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT, "source %s: expected key=value, got '%s'", s->name, tok);
        *eq = '\0';
        v = eq + 1;
        if (strcmp(tok, "adapter") == 0) {
            if (!valid_name(v))
                return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT, "source %s: bad adapter name '%s'", s->name, v);
            copy_str(s->adapter, sizeof s->adapter, v);
        } else if (strcmp(tok, "ap") == 0) {
            unsigned long ap;
            errno = 0;
            ap = strtoul(v, &end, 0);
            if (errno || *end || end == v || ap > UINT32_MAX)
                return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT, "source %s: bad ap '%s'", s->name, v);
            s->ap = (uint32_t)ap;
            s->has_ap = 1;
        } else if (strcmp(tok, "device") == 0) {
            copy_str(s->device, sizeof s->device, v);
        } else if (strcmp(tok, "baud") == 0) {
            unsigned long b;
            errno = 0;
            b = strtoul(v, &end, 10);
            if (errno || *end || end == v || b == 0 || b > 100000000ul)
                return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT, "source %s: bad baud '%s'", s->name, v);
            s->baud = (uint32_t)b;
        } else if (strcmp(tok, "framing") == 0) {
            copy_str(s->framing, sizeof s->framing, v);
        } /* unknown keys: ignored, for forward compatibility */
    }
    if (!s->adapter[0])
        return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT, "source %s: missing adapter=", s->name);
    h->n_sources++;
    return TRK_OK;
}

static trk_status_t parse_header_line(trkd_capture_reader_t *r, char *err, size_t errlen)
{
    trkd_capture_header_t *h = &r->hdr;
    char *p = r->buf + 1, *colon, *key, *val;
    while (*p == ' ')
        p++;
    colon = strstr(p, ": ");
    if (!colon)
        return TRK_OK; /* a plain comment, or a key with an empty value */
    *colon = '\0';
    key = p;
    val = colon + 2;
    if (strcmp(key, "created") == 0) {
        copy_str(h->created, sizeof h->created, val);
    } else if (strcmp(key, "command") == 0) {
        copy_str(h->command, sizeof h->command, val);
    } else if (strcmp(key, "site") == 0) {
        copy_str(h->site, sizeof h->site, val);
    } else if (strcmp(key, "notes") == 0) {
        size_t n = strlen(h->notes);
        if (n && n + 1 < sizeof h->notes)
            h->notes[n++] = '\n';
        copy_str(h->notes + n, sizeof h->notes - n, val);
    } else if (strcmp(key, "source") == 0) {
        return parse_source(r, val, err, errlen);
    }
    return TRK_OK;
}

trk_status_t trkd_capture_open_stream(trkd_capture_reader_t *r, FILE *f, const char *name,
                                      char *err, size_t errlen)
{
    int got;
    trk_status_t st;
    if (!r || !f || !name)
        return TRK_E_ARG;
    memset(r, 0, sizeof *r);
    r->f = f;
    copy_str(r->path, sizeof r->path, name);
    got = trkd_capture_read_line_(r);
    if (got > 0 && strncmp(r->buf, "# trk-capture ", 14) != 0 && trkd_csvlog_detect(name, r->buf))
        return trkd_csvlog_open(r, err, errlen);
    if (got <= 0 || strncmp(r->buf, "# trk-capture ", 14) != 0) {
        if (r->line == 0)
            r->line = 1;
        return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT, "not a capture file (first line must be '# trk-capture 1')");
    }
    {
        char *end;
        long v = strtol(r->buf + 14, &end, 10);
        if (end == r->buf + 14 || *end)
            return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT, "bad version '%s'", r->buf + 14);
        if (v != TRKD_CAPTURE_VERSION)
            return trkd_capture_fail_(r, err, errlen, TRK_E_VERSION, "capture version %ld is not supported (this reader reads %d)",
                        v, TRKD_CAPTURE_VERSION);
        r->hdr.version = (int)v;
    }
    for (;;) {
        got = trkd_capture_read_line_(r);
        if (got == 0)
            return TRK_OK;
        if (got == -1)
            return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT, "line longer than %d characters", TRKD_CAPTURE_LINE_MAX);
        if (got == -2)
            return trkd_capture_fail_(r, err, errlen, TRK_E_IO, "read error: %s", strerror(errno));
        if (got == -3)
            return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT, "NUL byte at column %lu (a binary file, or a "
                                      "disk error?)", r->nul_col);
        if (r->buf[0] == '#') {
            st = parse_header_line(r, err, errlen);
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
    unsigned i;
    for (i = 0; i < h->n_sources; i++)
        if (strcmp(h->sources[i].name, name) == 0)
            return (int)i;
    return -1;
}

/* "1700000000.123456" -> microseconds; up to 6 decimals; no sign, no exponent. */
static int parse_time(const char *s, int64_t *out)
{
    int64_t sec = 0, frac = 0;
    int digits = 0, fd = 0;
    for (; *s >= '0' && *s <= '9'; s++) {
        if (++digits > 12)
            return -1;
        sec = sec * 10 + (*s - '0');
    }
    if (!digits)
        return -1;
    if (*s == '.') {
        for (s++; *s >= '0' && *s <= '9'; s++) {
            if (++fd > 6)
                return -1;
            frac = frac * 10 + (*s - '0');
        }
        if (!fd)
            return -1;
    }
    if (*s)
        return -1;
    for (; fd < 6; fd++)
        frac *= 10;
    *out = sec * 1000000 + frac;
    return 0;
}

/* Hex digit value + 1 (0: not a hex digit): one lookup per character instead of three range
 * tests; a replayed capture is mostly hex (an hour of three people on 57 APs is 430 MB). */
static const unsigned char k_hex1[256] = {
    ['0'] = 1, ['1'] = 2, ['2'] = 3, ['3'] = 4, ['4'] = 5, ['5'] = 6, ['6'] = 7, ['7'] = 8,
    ['8'] = 9, ['9'] = 10, ['a'] = 11, ['b'] = 12, ['c'] = 13, ['d'] = 14, ['e'] = 15, ['f'] = 16,
    ['A'] = 11, ['B'] = 12, ['C'] = 13, ['D'] = 14, ['E'] = 15, ['F'] = 16,
};

static int hexval(char c)
{
    return (int)k_hex1[(unsigned char)c] - 1;
}

static trk_status_t parse_record(trkd_capture_reader_t *r, trkd_capture_rec_t *rec, char *err, size_t errlen)
{
    char *p = r->buf, *sp1, *sp2, *payload;
    int src;
    size_t i, n;

    sp1 = strchr(p, ' ');
    if (!sp1)
        return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT, "expected '<time> <source> <payload>'");
    *sp1 = '\0';
    if (parse_time(p, &rec->t_us) != 0)
        return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT, "bad time '%s' (seconds with up to 6 decimals)", p);
    if (rec->t_us < r->last_t_us)
        return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT, "time goes back (%s s is before the previous record)", p);
    p = sp1 + 1;
    sp2 = strchr(p, ' ');
    if (!sp2)
        return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT, "missing payload after source '%s'", p);
    *sp2 = '\0';
    src = trkd_capture_find_source(&r->hdr, p);
    if (src < 0)
        return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT, "source '%s' is not declared in the header", p);
    rec->source = (unsigned)src;
    rec->line = r->line;
    payload = sp2 + 1;
    if (payload[0] == '!') {
        char *txt = strchr(payload, ' ');
        if (txt)
            *txt++ = '\0';
        if (strcmp(payload + 1, "open") && strcmp(payload + 1, "close") && strcmp(payload + 1, "error"))
            return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT, "unknown event '%s' (open, close, error)", payload);
        rec->kind = TRKD_CAPTURE_EVENT;
        rec->len = 0;
        copy_str(rec->event, sizeof rec->event, payload + 1);
        copy_str(rec->text, sizeof rec->text, txt ? txt : "");
    } else {
        n = strlen(payload);
        if (n == 0 || n % 2)
            return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT, "data must be an even, non-zero number of hex digits");
        for (i = 0; i < n / 2; i++) {
            int hi = hexval(payload[2 * i]), lo = hexval(payload[2 * i + 1]);
            if (hi < 0 || lo < 0)
                return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT, "bad hex digit at column %zu",
                            (size_t)(payload - r->buf) + 2 * i + (hi < 0 ? 1 : 2));
            rec->data[i] = (uint8_t)(hi << 4 | lo);
        }
        rec->kind = TRKD_CAPTURE_DATA;
        rec->len = n / 2;
        rec->event[0] = rec->text[0] = '\0';
    }
    r->last_t_us = rec->t_us;
    return TRK_OK;
}

/* The last line had no newline and does not parse: the file was cut in the middle of a
 * record (a crash, a full disk, a copy that stopped). Everything before it is good. */
static trk_status_t truncated(trkd_capture_reader_t *r, char *err, size_t errlen)
{
    r->truncated = 1;
    (void)trkd_capture_fail_(r, err, errlen, TRK_E_EMPTY, "the capture ends in the middle of a record (cut off?); "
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
                return truncated(r, err, errlen);
            if (got == -1)
                return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT, "line longer than %d characters", TRKD_CAPTURE_LINE_MAX);
            if (got == -2)
                return trkd_capture_fail_(r, err, errlen, TRK_E_IO, "read error: %s", strerror(errno));
            if (got == -3)
                return trkd_capture_fail_(r, err, errlen, TRK_E_FORMAT, "NUL byte at column %lu (a binary "
                                          "file, or a disk error?)", r->nul_col);
        }
        if (r->buf[0] == '#' || r->buf[0] == '\0')
            continue;
        st = parse_record(r, rec, err, errlen);
        if (st == TRK_E_FORMAT && r->unterminated)
            return truncated(r, err, errlen);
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

trk_status_t trkd_capture_write_header(FILE *f, const trkd_capture_header_t *h)
{
    unsigned i;
    if (!f || !h)
        return TRK_E_ARG;
    fprintf(f, "# trk-capture %d\n", TRKD_CAPTURE_VERSION);
    if (h->created[0]) fprintf(f, "# created: %s\n", h->created);
    if (h->command[0]) fprintf(f, "# command: %s\n", h->command);
    if (h->site[0]) fprintf(f, "# site: %s\n", h->site);
    if (h->notes[0]) {
        const char *p = h->notes;
        while (*p) {
            const char *nl = strchr(p, '\n');
            int n = nl ? (int)(nl - p) : (int)strlen(p);
            fprintf(f, "# notes: %.*s\n", n, p);
            p += n + (nl ? 1 : 0);
        }
    }
    for (i = 0; i < h->n_sources; i++) {
        const trkd_capture_source_t *s = &h->sources[i];
        fprintf(f, "# source: %s adapter=%s", s->name, s->adapter);
        if (s->has_ap) fprintf(f, " ap=%" PRIu32, s->ap);
        if (s->device[0]) fprintf(f, " device=%s", s->device);
        if (s->baud) fprintf(f, " baud=%" PRIu32, s->baud);
        if (s->framing[0]) fprintf(f, " framing=%s", s->framing);
        fputc('\n', f);
    }
    return ferror(f) ? TRK_E_IO : TRK_OK;
}

static void put_time(FILE *f, int64_t t_us)
{
    fprintf(f, "%" PRId64 ".%06" PRId64, t_us / 1000000, t_us % 1000000);
}

trk_status_t trkd_capture_write_data(FILE *f, int64_t t_us, const char *src, const uint8_t *data, size_t len)
{
    static const char hex[] = "0123456789abcdef";
    size_t off = 0, i;
    if (!f || !src || !data || len == 0 || t_us < 0)
        return TRK_E_ARG;
    while (off < len) {
        size_t n = len - off < TRKD_CAPTURE_CHUNK ? len - off : TRKD_CAPTURE_CHUNK;
        put_time(f, t_us);
        fprintf(f, " %s ", src);
        for (i = 0; i < n; i++) {
            fputc(hex[data[off + i] >> 4], f);
            fputc(hex[data[off + i] & 15], f);
        }
        fputc('\n', f);
        off += n;
    }
    return ferror(f) ? TRK_E_IO : TRK_OK;
}

trk_status_t trkd_capture_write_event(FILE *f, int64_t t_us, const char *src, const char *event, const char *text)
{
    if (!f || !src || !event || t_us < 0)
        return TRK_E_ARG;
    if (strcmp(event, "open") && strcmp(event, "close") && strcmp(event, "error"))
        return TRK_E_ARG;
    put_time(f, t_us);
    fprintf(f, " %s !%s", src, event);
    if (text && text[0])
        fprintf(f, " %s", text);
    fputc('\n', f);
    return ferror(f) ? TRK_E_IO : TRK_OK;
}
