/* The capture format's lines (docs/capture-format.md): parse and format, no I/O. Times are
 * integer microseconds so that a capture written and read back is bit-identical. */
#include "capline.h"

#include <ctype.h>
#include <errno.h>
#include <inttypes.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#if !defined(TRK_NO_SIMD) && defined(__SSE2__)
#include <emmintrin.h>
#endif

static trk_status_t prv_fail(char *what, size_t whatlen, trk_status_t st, const char *fmt, ...)
{
    if (what && whatlen) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(what, whatlen, fmt, ap);
        va_end(ap);
    }
    return st;
}

static void prv_copy_str(char *dst, size_t n, const char *src)
{
    snprintf(dst, n, "%s", src);
}

static int prv_valid_name(const char *s)
{
    size_t n = 0;
    for (; s[n]; n++) {
        unsigned char c = (unsigned char)s[n];
        if (!(isalnum(c) || c == '_' || c == '.' || c == ':' || c == '-'))
            return 0;
    }
    return n >= 1 && n < TRKD_CAPTURE_NAME_MAX;
}

int trkd_capline_is_magic(const char *line)
{
    return line != NULL && strncmp(line, "# trk-capture ", 14) == 0;
}

trk_status_t trkd_capline_magic(const char *line, int *version, char *what, size_t whatlen)
{
    char *end;
    long v;
    if (!line || !version)
        return TRK_E_ARG;
    if (!trkd_capline_is_magic(line))
        return prv_fail(what, whatlen, TRK_E_FORMAT,
                        "not a capture file (first line must be '# trk-capture 1')");
    v = strtol(line + 14, &end, 10);
    if (end == line + 14 || *end)
        return prv_fail(what, whatlen, TRK_E_FORMAT, "bad version '%s'", line + 14);
    if (v != TRKD_CAPTURE_VERSION)
        return prv_fail(what, whatlen, TRK_E_VERSION,
                        "capture version %ld is not supported (this reader reads %d)", v,
                        TRKD_CAPTURE_VERSION);
    *version = (int)v;
    return TRK_OK;
}

int trkd_capline_find_source(const trkd_capture_header_t *h, const char *name)
{
    unsigned i;
    for (i = 0; i < h->n_sources; i++)
        if (strcmp(h->sources[i].name, name) == 0)
            return (int)i;
    return -1;
}

/* One key=value of a source line. */
static trk_status_t prv_source_key(trkd_capture_source_t *s, char *tok, char *what, size_t whatlen)
{
    char *eq = strchr(tok, '='), *v, *end;
    if (!eq)
        return prv_fail(what, whatlen, TRK_E_FORMAT, "source %s: expected key=value, got '%s'", s->name, tok);
    *eq = '\0';
    v = eq + 1;
    if (strcmp(tok, "adapter") == 0) {
        if (!prv_valid_name(v))
            return prv_fail(what, whatlen, TRK_E_FORMAT, "source %s: bad adapter name '%s'", s->name, v);
        prv_copy_str(s->adapter, sizeof s->adapter, v);
    } else if (strcmp(tok, "ap") == 0) {
        unsigned long ap;
        errno = 0;
        ap = strtoul(v, &end, 0);
        /* strtoul takes "-1" as ULONG_MAX: out of range on a 64-bit host, a valid 32-bit id on
         * a 32-bit one; a sign is refused on both. */
        if (errno || *end || end == v || ap > UINT32_MAX || strchr(v, '-'))
            return prv_fail(what, whatlen, TRK_E_FORMAT, "source %s: bad ap '%s'", s->name, v);
        s->ap = (uint32_t)ap;
        s->has_ap = 1;
    } else if (strcmp(tok, "device") == 0) {
        prv_copy_str(s->device, sizeof s->device, v);
    } else if (strcmp(tok, "baud") == 0) {
        unsigned long b;
        errno = 0;
        b = strtoul(v, &end, 10);
        if (errno || *end || end == v || b == 0 || b > 100000000ul)
            return prv_fail(what, whatlen, TRK_E_FORMAT, "source %s: bad baud '%s'", s->name, v);
        s->baud = (uint32_t)b;
    } else if (strcmp(tok, "framing") == 0) {
        prv_copy_str(s->framing, sizeof s->framing, v);
    } /* unknown keys: ignored, for forward compatibility */
    return TRK_OK;
}

static trk_status_t prv_source(trkd_capture_header_t *h, char *val, char *what, size_t whatlen)
{
    trkd_capture_source_t *s;
    char *save = NULL, *tok;
    trk_status_t st;

    if (h->n_sources >= TRKD_CAPTURE_MAX_SOURCES)
        return prv_fail(what, whatlen, TRK_E_RANGE, "more than %d sources", TRKD_CAPTURE_MAX_SOURCES);
    s = &h->sources[h->n_sources];
    memset(s, 0, sizeof *s);
    tok = strtok_r(val, " \t", &save);
    if (!tok || !prv_valid_name(tok))
        return prv_fail(what, whatlen, TRK_E_FORMAT, "source: bad or missing name '%s'", tok ? tok : "");
    if (trkd_capline_find_source(h, tok) >= 0)
        return prv_fail(what, whatlen, TRK_E_FORMAT, "source: duplicate name '%s'", tok);
    prv_copy_str(s->name, sizeof s->name, tok);
    while ((tok = strtok_r(NULL, " \t", &save)) != NULL) {
        st = prv_source_key(s, tok, what, whatlen);
        if (st != TRK_OK)
            return st;
    }
    if (!s->adapter[0])
        return prv_fail(what, whatlen, TRK_E_FORMAT, "source %s: missing adapter=", s->name);
    h->n_sources++;
    return TRK_OK;
}

trk_status_t trkd_capline_header(trkd_capture_header_t *h, char *line, int *other, size_t *key_off,
                                 size_t *val_off, char *what, size_t whatlen)
{
    char *p, *colon, *key, *val;
    if (!h || !line || line[0] != '#')
        return TRK_E_ARG;
    if (other)
        *other = 0;
    if (key_off)
        *key_off = 0;
    if (val_off)
        *val_off = 0;
    p = line + 1;
    while (*p == ' ')
        p++;
    colon = strstr(p, ": ");
    if (!colon)
        return TRK_OK; /* a plain comment, or a key with an empty value */
    *colon = '\0';
    key = p;
    val = colon + 2;
    if (key_off)
        *key_off = (size_t)(key - line);
    if (val_off)
        *val_off = (size_t)(val - line);
    if (strcmp(key, "created") == 0) {
        prv_copy_str(h->created, sizeof h->created, val);
    } else if (strcmp(key, "command") == 0) {
        prv_copy_str(h->command, sizeof h->command, val);
    } else if (strcmp(key, "site") == 0) {
        prv_copy_str(h->site, sizeof h->site, val);
    } else if (strcmp(key, "notes") == 0) {
        size_t n = strlen(h->notes);
        if (n && n + 1 < sizeof h->notes)
            h->notes[n++] = '\n';
        prv_copy_str(h->notes + n, sizeof h->notes - n, val);
    } else if (strcmp(key, "source") == 0) {
        return prv_source(h, val, what, whatlen);
    } else if (other) {
        *other = 1;
    }
    return TRK_OK;
}

/* "1700000000.123456" -> microseconds; up to 6 decimals; no sign, no exponent. */
static int prv_parse_time(const char *s, int64_t *out)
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

trk_status_t trkd_capline_time(const char *text, int64_t *t_us)
{
    if (!text || !t_us)
        return TRK_E_ARG;
    return prv_parse_time(text, t_us) == 0 ? TRK_OK : TRK_E_FORMAT;
}

/* Hex digit value with bit 4 set (0: not a hex digit): one lookup per character instead of
 * three range tests, and no test per character at all, as the digits of a line are checked
 * together (the AND of every lookup keeps bit 4 only if all are digits); a replayed capture is
 * mostly hex (an hour of three people on 57 APs is 430 MB). */
static const unsigned char k_hex[256] = {
    ['0'] = 0x10, ['1'] = 0x11, ['2'] = 0x12, ['3'] = 0x13, ['4'] = 0x14, ['5'] = 0x15,
    ['6'] = 0x16, ['7'] = 0x17, ['8'] = 0x18, ['9'] = 0x19, ['a'] = 0x1A, ['b'] = 0x1B,
    ['c'] = 0x1C, ['d'] = 0x1D, ['e'] = 0x1E, ['f'] = 0x1F, ['A'] = 0x1A, ['B'] = 0x1B,
    ['C'] = 0x1C, ['D'] = 0x1D, ['E'] = 0x1E, ['F'] = 0x1F,
};

/* Column (1-based, in the line) of the first character of hex that is not a hex digit. */
static size_t prv_bad_hex_col(const char *line, const char *hex)
{
    size_t i = 0;
    while (k_hex[(unsigned char)hex[i]])
        i++;
    return (size_t)(hex - line) + i + 1;
}

#if !defined(TRK_NO_SIMD) && defined(__SSE2__)
/* 16 hex digits -> 8 bytes in SSE2; 0 if one of the 16 is not a hex digit. A digit is c - '0'
 * below 10, a letter (c | 0x20) - 'a' below 6 (unsigned, as min(x, 9) == x), the rest is
 * neither; the two digits of a byte are the two bytes of a 16-bit lane. */
static int prv_unhex16(const char *hex, uint8_t *out)
{
    const __m128i v = _mm_loadu_si128((const __m128i *)(const void *)hex);
    const __m128i d = _mm_sub_epi8(v, _mm_set1_epi8('0'));
    const __m128i l = _mm_sub_epi8(_mm_or_si128(v, _mm_set1_epi8(0x20)), _mm_set1_epi8('a'));
    const __m128i is_d = _mm_cmpeq_epi8(_mm_min_epu8(d, _mm_set1_epi8(9)), d);
    const __m128i is_l = _mm_cmpeq_epi8(_mm_min_epu8(l, _mm_set1_epi8(5)), l);
    const __m128i val =
        _mm_or_si128(_mm_and_si128(is_d, d), _mm_and_si128(is_l, _mm_add_epi8(l, _mm_set1_epi8(10))));
    const __m128i hi = _mm_slli_epi16(_mm_and_si128(val, _mm_set1_epi16(0xFF)), 4);
    const __m128i b = _mm_or_si128(hi, _mm_srli_epi16(val, 8));
    _mm_storel_epi64((__m128i *)(void *)out, _mm_packus_epi16(b, b));
    return _mm_movemask_epi8(_mm_or_si128(is_d, is_l)) == 0xFFFF;
}
#endif

/* n bytes from 2 n hex digits; 0 if a character is not a hex digit (out then unspecified). */
static int prv_unhex(const char *hex, size_t n, uint8_t *out)
{
    unsigned digits = 0x10u;
    size_t i = 0;
#if !defined(TRK_NO_SIMD) && defined(__SSE2__)
    for (; n - i >= 8; i += 8)
        if (!prv_unhex16(hex + 2 * i, out + i))
            return 0;
#endif
    for (; i < n; i++) {
        unsigned hi = k_hex[(unsigned char)hex[2 * i]], lo = k_hex[(unsigned char)hex[2 * i + 1]];
        digits &= hi & lo;
        /* (0x10 | h) << 4 ^ (0x10 | l) ^ 0x10 is 0x100 | h << 4 | l */
        out[i] = (uint8_t)(hi << 4 ^ lo ^ 0x10u);
    }
    return digits != 0;
}

static trk_status_t prv_event(char *payload, trkd_capture_rec_t *rec, char *what, size_t whatlen)
{
    char *txt = strchr(payload, ' ');
    if (txt)
        *txt++ = '\0';
    if (strcmp(payload + 1, "open") && strcmp(payload + 1, "close") && strcmp(payload + 1, "error"))
        return prv_fail(what, whatlen, TRK_E_FORMAT, "unknown event '%s' (open, close, error)", payload);
    rec->kind = TRKD_CAPTURE_EVENT;
    rec->len = 0;
    prv_copy_str(rec->event, sizeof rec->event, payload + 1);
    prv_copy_str(rec->text, sizeof rec->text, txt ? txt : "");
    return TRK_OK;
}

trk_status_t trkd_capline_record(const trkd_capture_header_t *h, char *line, int64_t last_t_us,
                                 trkd_capture_rec_t *rec, char *what, size_t whatlen)
{
    char *p = line, *sp1, *sp2, *payload;
    int src;
    size_t n;

    if (!h || !line || !rec)
        return TRK_E_ARG;
    sp1 = strchr(p, ' ');
    if (!sp1)
        return prv_fail(what, whatlen, TRK_E_FORMAT, "expected '<time> <source> <payload>'");
    *sp1 = '\0';
    if (prv_parse_time(p, &rec->t_us) != 0)
        return prv_fail(what, whatlen, TRK_E_FORMAT, "bad time '%s' (seconds with up to 6 decimals)", p);
    if (rec->t_us < last_t_us)
        return prv_fail(what, whatlen, TRK_E_FORMAT, "time goes back (%s s is before the previous record)",
                        p);
    p = sp1 + 1;
    sp2 = strchr(p, ' ');
    if (!sp2)
        return prv_fail(what, whatlen, TRK_E_FORMAT, "missing payload after source '%s'", p);
    *sp2 = '\0';
    src = trkd_capline_find_source(h, p);
    if (src < 0)
        return prv_fail(what, whatlen, TRK_E_FORMAT, "source '%s' is not declared in the header", p);
    rec->source = (unsigned)src;
    payload = sp2 + 1;
    if (payload[0] == '!')
        return prv_event(payload, rec, what, whatlen);
    n = strlen(payload);
    if (n == 0 || n % 2)
        return prv_fail(what, whatlen, TRK_E_FORMAT, "data must be an even, non-zero number of hex digits");
    if (n / 2 > sizeof rec->data)
        return prv_fail(what, whatlen, TRK_E_FORMAT, "more than %zu data bytes on one line",
                        sizeof rec->data);
    if (!prv_unhex(payload, n / 2, rec->data))
        return prv_fail(what, whatlen, TRK_E_FORMAT, "bad hex digit at column %zu",
                        prv_bad_hex_col(line, payload));
    rec->kind = TRKD_CAPTURE_DATA;
    rec->len = n / 2;
    rec->event[0] = rec->text[0] = '\0';
    return TRK_OK;
}

/* Appends printf text at *pos while it fits; *pos advances by the full length either way,
 * so the caller learns the size needed. */
static void prv_put(char *buf, size_t cap, size_t *pos, const char *fmt, ...)
{
    va_list ap;
    int n;
    va_start(ap, fmt);
    n = vsnprintf(*pos < cap ? buf + *pos : NULL, *pos < cap ? cap - *pos : 0, fmt, ap);
    va_end(ap);
    if (n > 0)
        *pos += (size_t)n;
}

static void prv_time(char *buf, size_t cap, size_t *pos, int64_t t_us)
{
    prv_put(buf, cap, pos, "%" PRId64 ".%06" PRId64, t_us / 1000000, t_us % 1000000);
}

static trk_status_t prv_done(char *buf, size_t cap, size_t pos, size_t *len)
{
    if (len)
        *len = pos;
    if (pos >= cap) {
        if (cap)
            buf[0] = '\0'; /* nothing half-written is mistaken for a whole text */
        return TRK_E_NOMEM;
    }
    return TRK_OK;
}

static void prv_source_line(const trkd_capture_source_t *s, char *buf, size_t cap, size_t *pos)
{
    prv_put(buf, cap, pos, "# source: %s adapter=%s", s->name, s->adapter);
    if (s->has_ap)
        prv_put(buf, cap, pos, " ap=%" PRIu32, s->ap);
    if (s->device[0])
        prv_put(buf, cap, pos, " device=%s", s->device);
    if (s->baud)
        prv_put(buf, cap, pos, " baud=%" PRIu32, s->baud);
    if (s->framing[0])
        prv_put(buf, cap, pos, " framing=%s", s->framing);
    prv_put(buf, cap, pos, "\n");
}

trk_status_t trkd_capline_source_text(const trkd_capture_source_t *s, char *buf, size_t cap, size_t *len)
{
    size_t pos = 0;
    if (!s || (!buf && cap))
        return TRK_E_ARG;
    prv_source_line(s, buf, cap, &pos);
    return prv_done(buf, cap, pos, len);
}

trk_status_t trkd_capline_header_text(const trkd_capture_header_t *h, int with_sources, char *buf, size_t cap,
                                      size_t *len)
{
    size_t pos = 0;
    unsigned i;
    if (!h || (!buf && cap))
        return TRK_E_ARG;
    prv_put(buf, cap, &pos, "# trk-capture %d\n", TRKD_CAPTURE_VERSION);
    if (h->created[0])
        prv_put(buf, cap, &pos, "# created: %s\n", h->created);
    if (h->command[0])
        prv_put(buf, cap, &pos, "# command: %s\n", h->command);
    if (h->site[0])
        prv_put(buf, cap, &pos, "# site: %s\n", h->site);
    for (const char *p = h->notes; *p;) {
        const char *nl = strchr(p, '\n');
        int n = nl ? (int)(nl - p) : (int)strlen(p);
        prv_put(buf, cap, &pos, "# notes: %.*s\n", n, p);
        p += n + (nl ? 1 : 0);
    }
    for (i = 0; with_sources && i < h->n_sources; i++)
        prv_source_line(&h->sources[i], buf, cap, &pos);
    return prv_done(buf, cap, pos, len);
}

trk_status_t trkd_capline_time_text(int64_t t_us, char *buf, size_t cap)
{
    size_t pos = 0;
    if (!buf || t_us < 0)
        return TRK_E_ARG;
    prv_time(buf, cap, &pos, t_us);
    return prv_done(buf, cap, pos, NULL);
}

trk_status_t trkd_capline_field_text(const char *key, const char *value, char *buf, size_t cap, size_t *len)
{
    size_t pos = 0;
    if (!key || !value || !key[0] || (!buf && cap) || strchr(key, '\n') || strchr(value, '\n') ||
        strstr(key, ": "))
        return TRK_E_ARG;
    prv_put(buf, cap, &pos, "# %s: %s\n", key, value);
    return prv_done(buf, cap, pos, len);
}

trk_status_t trkd_capline_data_text(int64_t t_us, const char *src, const uint8_t *data, size_t len, char *buf,
                                    size_t cap, size_t *out_len)
{
    static const char hex[] = "0123456789abcdef";
    size_t off = 0, pos = 0, i;
    if (!src || !data || len == 0 || t_us < 0 || (!buf && cap))
        return TRK_E_ARG;
    while (off < len) {
        size_t n = len - off < TRKD_CAPTURE_CHUNK ? len - off : TRKD_CAPTURE_CHUNK;
        prv_time(buf, cap, &pos, t_us);
        prv_put(buf, cap, &pos, " %s ", src);
        for (i = 0; i < n; i++, pos += 2) {
            if (pos + 2 < cap) {
                buf[pos] = hex[data[off + i] >> 4];
                buf[pos + 1] = hex[data[off + i] & 15];
            }
        }
        prv_put(buf, cap, &pos, "\n");
        off += n;
    }
    return prv_done(buf, cap, pos, out_len);
}

trk_status_t trkd_capline_event_text(int64_t t_us, const char *src, const char *event, const char *text,
                                     char *buf, size_t cap, size_t *out_len)
{
    size_t pos = 0;
    if (!src || !event || t_us < 0 || (!buf && cap))
        return TRK_E_ARG;
    if (strcmp(event, "open") && strcmp(event, "close") && strcmp(event, "error"))
        return TRK_E_ARG;
    prv_time(buf, cap, &pos, t_us);
    prv_put(buf, cap, &pos, " %s !%s", src, event);
    if (text && text[0])
        prv_put(buf, cap, &pos, " %s", text);
    prv_put(buf, cap, &pos, "\n");
    return prv_done(buf, cap, pos, out_len);
}

size_t trkd_capline_abi_sizeof(const char *name)
{
    if (!name)
        return 0;
    if (strcmp(name, "header") == 0)
        return sizeof(trkd_capture_header_t);
    if (strcmp(name, "source") == 0)
        return sizeof(trkd_capture_source_t);
    if (strcmp(name, "rec") == 0)
        return sizeof(trkd_capture_rec_t);
    return 0;
}
