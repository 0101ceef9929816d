/* The raw-report payload: see rawrep.h. */
#include "rawrep.h"

#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "trka/tag.h"

int trkd_rawrep_gw_ok(const char *id)
{
    size_t n;

    if (id == NULL)
        return 0;
    n = strlen(id);
    return n >= 1 && n <= TRKD_RAWREP_GW_MAX &&
           strspn(id, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-") == n;
}

trk_status_t trkd_rawrep_header(char *buf, size_t cap, const char *gateway, int64_t t0_us, int64_t sent_us,
                                size_t *len)
{
    int n;

    if (buf == NULL || len == NULL || !trkd_rawrep_gw_ok(gateway))
        return TRK_E_ARG;
    n = snprintf(buf, cap, "R1 %s %" PRId64 " %" PRId64 "\n", gateway, t0_us, sent_us);
    if (n < 0 || (size_t)n >= cap)
        return TRK_E_NOMEM;
    *len = (size_t)n;
    return TRK_OK;
}

trk_status_t trkd_rawrep_append(char *buf, size_t cap, size_t *len, int64_t t0_us, const trkd_rawrep_t *r)
{
    char line[TRKD_RAWREP_LINE_MAX + 8], tag[32], seq[4] = "-", ts[24] = "-";
    int n;

    if (buf == NULL || len == NULL || r == NULL || !isfinite(r->rss_dbm) || r->t_kind > TRKD_RAWREP_T_UNIX ||
        trka_tag_format(r->tag, r->tag_mode, tag, sizeof tag) != TRK_OK)
        return TRK_E_ARG;
    if (r->has_seq)
        snprintf(seq, sizeof seq, "%u", (unsigned)r->seq);
    if (r->t_kind != TRKD_RAWREP_T_NONE)
        snprintf(ts, sizeof ts, "%c%" PRId64, r->t_kind == TRKD_RAWREP_T_DEVICE ? 'd' : 'u', r->t_sniffer);
    /* %.9g reads back as the same float: the tracker sums what the gateway decoded. */
    n = snprintf(line, sizeof line, "%" PRIu32 " %s %.9g %s %" PRId64 " %s\n", r->ap, tag, (double)r->rss_dbm,
                 seq, r->t_gw_us - t0_us, ts);
    if (n < 0 || (size_t)n >= sizeof line)
        return TRK_E_ARG;
    if (*len + (size_t)n >= cap)
        return TRK_E_NOMEM;
    memcpy(buf + *len, line, (size_t)n + 1);
    *len += (size_t)n;
    return TRK_OK;
}

/* One space-separated field of the current line: [*pos, end). */
typedef struct prv_cursor {
    const char *p;
    size_t pos, end; /* offsets into the whole message */
    unsigned line;
} prv_cursor_t;

static trk_status_t prv_err(const prv_cursor_t *c, size_t at, const char *field, const char *what, char *err,
                            size_t errlen)
{
    if (err != NULL && errlen > 0)
        snprintf(err, errlen, "line %u, byte %zu: field '%s': %s", c->line, at, field, what);
    return TRK_E_FORMAT;
}

/* The next field into out (NUL-terminated); @return its length, 0 when the line ends. */
static size_t prv_field(prv_cursor_t *c, char *out, size_t cap, size_t *at)
{
    size_t s = c->pos, n;

    while (c->pos < c->end && c->p[c->pos] != ' ')
        c->pos++;
    n = c->pos - s;
    *at = s;
    if (c->pos < c->end)
        c->pos++; /* the separator */
    if (n >= cap)
        n = cap - 1; /* over-long: cut, so the number check refuses it */
    memcpy(out, c->p + s, n);
    out[n] = '\0';
    return c->pos - s;
}

/* A whole decimal integer in [lo, hi]. */
static int prv_int(const char *s, int64_t lo, int64_t hi, int64_t *out)
{
    char *e;
    long long v;

    if (s[0] == '\0' || s[0] == '+' || s[0] == ' ')
        return -1;
    errno = 0;
    v = strtoll(s, &e, 10);
    if (errno != 0 || *e != '\0' || v < lo || v > hi)
        return -1;
    *out = (int64_t)v;
    return 0;
}

/* Gets field @p name or fails naming it. */
#define PRV_NEXT(c, buf, name)                                                                               \
    do {                                                                                                     \
        if (prv_field((c), (buf), sizeof(buf), &at) == 0)                                                    \
            return prv_err((c), at, (name), "missing", err, errlen);                                         \
    } while (0)

trk_status_t trkd_rawrep_open(trkd_rawrep_reader_t *rd, const char *msg, size_t len, char *err, size_t errlen)
{
    prv_cursor_t c;
    char f[80];
    size_t at, eol;
    int64_t v;

    if (rd == NULL || msg == NULL)
        return TRK_E_ARG;
    memset(rd, 0, sizeof *rd);
    rd->p = msg;
    rd->len = len;
    rd->line = 1;
    for (eol = 0; eol < len && msg[eol] != '\n'; eol++) {
    }
    c.p = msg;
    c.pos = 0;
    c.end = eol;
    c.line = 1;
    PRV_NEXT(&c, f, "version");
    if (f[0] == 'R' && strcmp(f, "R1") != 0 && prv_int(f + 1, 0, INT32_MAX, &v) == 0) {
        prv_err(&c, at, "version", "this reader knows R1 only", err, errlen);
        return TRK_E_UNSUPPORTED;
    }
    if (strcmp(f, "R1") != 0)
        return prv_err(&c, at, "version", "expected R1 (not a raw-report message)", err, errlen);
    PRV_NEXT(&c, f, "gateway");
    if (!trkd_rawrep_gw_ok(f))
        return prv_err(&c, at, "gateway", "expected 1..63 of A-Z a-z 0-9 _ -", err, errlen);
    memcpy(rd->gateway, f, strlen(f) + 1);
    PRV_NEXT(&c, f, "t0");
    if (prv_int(f, INT64_MIN / 2, INT64_MAX / 2, &rd->t0_us) != 0)
        return prv_err(&c, at, "t0", "expected microseconds since 1970", err, errlen);
    PRV_NEXT(&c, f, "sent");
    if (prv_int(f, INT64_MIN / 2, INT64_MAX / 2, &rd->sent_us) != 0)
        return prv_err(&c, at, "sent", "expected microseconds since 1970", err, errlen);
    if (c.pos < c.end || (c.pos == c.end && c.end > 0 && msg[c.end - 1] == ' '))
        return prv_err(&c, c.pos, "sent", "unexpected text after it", err, errlen);
    rd->pos = eol < len ? eol + 1 : len;
    return TRK_OK;
}

trk_status_t trkd_rawrep_next(trkd_rawrep_reader_t *rd, trkd_rawrep_t *r, char *err, size_t errlen)
{
    prv_cursor_t c;
    char f[40];
    size_t at, eol;
    int64_t v;
    double d;
    char *e;

    if (rd == NULL || r == NULL)
        return TRK_E_ARG;
    if (rd->pos >= rd->len)
        return TRK_E_EMPTY;
    for (eol = rd->pos; eol < rd->len && rd->p[eol] != '\n'; eol++) {
    }
    memset(r, 0, sizeof *r);
    c.p = rd->p;
    c.pos = rd->pos;
    c.end = eol;
    c.line = ++rd->line;
    rd->pos = eol < rd->len ? eol + 1 : rd->len; /* on every return below: the next line */
    PRV_NEXT(&c, f, "ap");
    if (prv_int(f, 0, UINT32_MAX, &v) != 0)
        return prv_err(&c, at, "ap", "expected an AP id 0..4294967295", err, errlen);
    r->ap = (uint32_t)v;
    PRV_NEXT(&c, f, "tag");
    if (trka_tag_parse(f, strlen(f), 0, &r->tag, &r->tag_mode) != TRK_OK)
        return prv_err(&c, at, "tag", "expected a tag address like 0x11f4 or 0x00124b0001020304", err,
                       errlen);
    PRV_NEXT(&c, f, "rss");
    errno = 0;
    d = strtod(f, &e);
    if (errno != 0 || *e != '\0' || e == f || !isfinite(d) || d < -200.0 || d > 50.0)
        return prv_err(&c, at, "rss", "expected dBm in -200..50", err, errlen);
    r->rss_dbm = (float)d;
    PRV_NEXT(&c, f, "seq");
    if (strcmp(f, "-") != 0) {
        if (prv_int(f, 0, 255, &v) != 0)
            return prv_err(&c, at, "seq", "expected 0..255 or -", err, errlen);
        r->has_seq = 1;
        r->seq = (uint8_t)v;
    }
    PRV_NEXT(&c, f, "dt");
    if (prv_int(f, INT64_MIN / 4, INT64_MAX / 4, &v) != 0)
        return prv_err(&c, at, "dt", "expected signed microseconds", err, errlen);
    r->t_gw_us = rd->t0_us + v;
    PRV_NEXT(&c, f, "sniffer_time");
    if (strcmp(f, "-") != 0) {
        if ((f[0] != 'd' && f[0] != 'u') || prv_int(f + 1, 0, INT64_MAX, &r->t_sniffer) != 0)
            return prv_err(&c, at, "sniffer_time", "expected -, d<us> or u<us>", err, errlen);
        r->t_kind = f[0] == 'd' ? TRKD_RAWREP_T_DEVICE : TRKD_RAWREP_T_UNIX;
    }
    if (c.pos < c.end || rd->p[c.end - 1] == ' ')
        return prv_err(&c, c.pos, "sniffer_time", "unexpected text after the last field", err, errlen);
    return TRK_OK;
}

unsigned trkd_rawrep_shard(uint64_t tag, uint8_t tag_mode, unsigned count)
{
    char text[32];
    uint64_t h = 14695981039346656037ull;

    if (count <= 1 || trka_tag_format(tag, tag_mode, text, sizeof text) != TRK_OK)
        return 0;
    for (const char *s = text; *s; s++) {
        h ^= (uint8_t)*s;
        h *= 1099511628211ull;
    }
    return (unsigned)(h % count);
}
