/* Measurement log CSV: a header naming the columns (any order; t, ap, tag, rssi required;
 * lqi, seq, channel optional; others ignored), then one row per measurement. Without a
 * header the columns are t,ap,tag,rssi,lqi,seq,channel. Blank lines and lines starting with
 * '#' are skipped. No quoting: no field of this format needs it. */
#include "prv.h"
#include "trka/tag.h"

enum { COL_IGNORE = 0, COL_T, COL_AP, COL_TAG, COL_RSSI, COL_LQI, COL_SEQ, COL_CHANNEL };

/* 2000-01-01 in microseconds: smaller t values are relative times of the log, not dates. */
#define PRV_UNIX_MIN 946684800000000

static int prv_lower(int c)
{
    return (c >= 'A' && c <= 'Z') ? c + ('a' - 'A') : c;
}

static int prv_is(const uint8_t *s, size_t n, const char *name)
{
    size_t i;
    for (i = 0; i < n && name[i] != '\0'; i++) {
        if (prv_lower(s[i]) != name[i]) {
            return 0;
        }
    }
    return i == n && name[i] == '\0';
}

static uint8_t prv_col_kind(const uint8_t *s, size_t n)
{
    if (prv_is(s, n, "t") || prv_is(s, n, "time") || prv_is(s, n, "timestamp")) {
        return COL_T;
    }
    if (prv_is(s, n, "ap") || prv_is(s, n, "node")) {
        return COL_AP;
    }
    if (prv_is(s, n, "tag")) {
        return COL_TAG;
    }
    if (prv_is(s, n, "rssi") || prv_is(s, n, "rssi_dbm") || prv_is(s, n, "rss")) {
        return COL_RSSI;
    }
    if (prv_is(s, n, "lqi")) {
        return COL_LQI;
    }
    if (prv_is(s, n, "seq")) {
        return COL_SEQ;
    }
    if (prv_is(s, n, "channel")) {
        return COL_CHANNEL;
    }
    return COL_IGNORE;
}

/* Next field [*fs, *fe) of the line, trimmed; returns 0 at the end of the line. */
static int prv_field(const uint8_t *s, size_t n, size_t *pos, size_t *fs, size_t *fe)
{
    size_t i = *pos;
    if (i > n) {
        return 0;
    }
    trka_skip_sp_(s, n, &i);
    *fs = i;
    while (i < n && s[i] != ',') {
        i++;
    }
    *fe = i;
    while (*fe > *fs && (s[*fe - 1] == ' ' || s[*fe - 1] == '\t')) {
        (*fe)--;
    }
    *pos = i + 1;
    return 1;
}

/* A header is a line with at least one field that names a known column; no data row has
 * one (a tag such as aa:bb:.. starts with a letter, so the first character cannot decide). */
static int prv_names_a_column(const uint8_t *s, size_t n)
{
    size_t pos = 0, fs, fe;
    while (prv_field(s, n, &pos, &fs, &fe)) {
        if (prv_col_kind(s + fs, fe - fs) != COL_IGNORE) {
            return 1;
        }
    }
    return 0;
}

static trka_scan_t prv_header(trka_parser_t *p, const uint8_t *s, size_t n)
{
    uint8_t col[TRKA_CSV_MAX_COLS];
    size_t pos = 0, fs, fe, i;
    unsigned seen = 0, nc = 0;
    while (prv_field(s, n, &pos, &fs, &fe)) {
        uint8_t k = prv_col_kind(s + fs, fe - fs);
        if (nc == TRKA_CSV_MAX_COLS) {
            break; /* later columns cannot be required ones we miss: checked below */
        }
        if (k != COL_IGNORE && (seen & (1u << k))) {
            k = COL_IGNORE; /* a repeated name: the first one wins */
        }
        seen |= 1u << k;
        col[nc++] = k;
    }
    if ((seen & (1u << COL_T | 1u << COL_AP | 1u << COL_TAG | 1u << COL_RSSI)) !=
        (1u << COL_T | 1u << COL_AP | 1u << COL_TAG | 1u << COL_RSSI)) {
        return TRKA_SCAN_BAD; /* the columns in force stay */
    }
    for (i = 0; i < nc; i++) {
        p->priv.csv_col[i] = col[i];
    }
    p->priv.csv_ncols = (uint8_t)nc;
    return TRKA_SCAN_IGNORED;
}

static int prv_uint(const uint8_t *s, size_t n, uint64_t max, uint64_t *v)
{
    size_t i = 0;
    if (n > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
        uint64_t acc = 0;
        if (n - 2 > 16) {
            return -1;
        }
        for (i = 2; i < n; i++) {
            int h = trka_hexval_(s[i]);
            if (h < 0) {
                return -1;
            }
            acc = acc << 4 | (uint64_t)h;
        }
        *v = acc;
    } else if (trka_parse_u64_(s, n, &i, v) != 0 || i != n) {
        return -1;
    }
    return *v <= max ? 0 : -1;
}

/* Any form of trka/tag.h: 0x11f4, 0x0011223344556677, 00:11:22:33:44:55:66:77,
 * aa:bb:cc:dd:ee:ff or 12 hex digits (BLE), decimal. */
static int prv_tag(const uint8_t *s, size_t n, trka_frame_t *f)
{
    return trka_tag_parse((const char *)s, n, TRKA_TAG_LOOSE, &f->tag, &f->tag_mode) == TRK_OK ? 0 : -1;
}

/* An AP given by name: its id from the caller's table (trka_parser_set_ap_names()). */
static int prv_ap_name(const trka_parser_t *p, const uint8_t *s, size_t n, uint64_t *id)
{
    size_t i, k;
    for (i = 0; i < p->priv.n_ap_names; i++) {
        const char *name = p->priv.ap_names[i].name;
        for (k = 0; k < n && name[k] != '\0' && (uint8_t)name[k] == s[k]; k++) {
        }
        if (k == n && name[k] == '\0') {
            *id = p->priv.ap_names[i].id;
            return 0;
        }
    }
    return -1;
}

static const char *const prv_col_name[] = {"", "t", "ap", "tag", "rssi", "lqi", "seq", "channel"};

/* "column 3 (tag): 'zz'" (value cut at 20 bytes) into the parser's error detail. */
static trka_scan_t prv_bad_field(trka_parser_t *p, size_t col, uint8_t kind, const uint8_t *v, size_t vn)
{
    uint8_t *out = (uint8_t *)p->priv.detail;
    size_t pos = 0, i, cap = sizeof(p->priv.detail) - 1;
    (void)(trka_put_str_(out, cap, &pos, "column ") || trka_put_u64_(out, cap, &pos, col + 1) ||
           trka_put_str_(out, cap, &pos, " (") || trka_put_str_(out, cap, &pos, prv_col_name[kind]) ||
           trka_put_str_(out, cap, &pos, "): '"));
    for (i = 0; i < vn && i < 20; i++) {
        (void)trka_put_char_(out, cap, &pos, (char)(v[i] >= 0x20 && v[i] < 0x7F ? v[i] : '?'));
    }
    (void)trka_put_str_(out, cap, &pos, i < vn ? "...'" : "'");
    out[pos] = 0;
    return TRKA_SCAN_BAD;
}

/* "missing column: tag" when a required field is absent or empty. */
static trka_scan_t prv_missing(trka_parser_t *p, unsigned seen)
{
    uint8_t *out = (uint8_t *)p->priv.detail;
    size_t pos = 0, cap = sizeof(p->priv.detail) - 1;
    uint8_t k;
    for (k = COL_T; k <= COL_RSSI && (seen & (1u << k)); k++) {
    }
    (void)(trka_put_str_(out, cap, &pos, "no value in column ") ||
           trka_put_str_(out, cap, &pos, prv_col_name[k]));
    out[pos] = 0;
    return TRKA_SCAN_BAD;
}

static trka_scan_t prv_row(trka_parser_t *p, const uint8_t *s, size_t n)
{
    size_t pos = 0, fs, fe, c;
    unsigned seen = 0;
    trka_frame_t f;

    trka_frame_clear_(&f);
    for (c = 0; c < p->priv.csv_ncols && prv_field(s, n, &pos, &fs, &fe); c++) {
        const uint8_t *v = s + fs;
        size_t vn = fe - fs, i = 0;
        uint64_t u;
        int64_t m;
        uint8_t k = p->priv.csv_col[c];

        if (k == COL_IGNORE || vn == 0) {
            continue; /* empty optional fields are absent values; required ones fail below */
        }
        switch (k) {
        case COL_T:
            if (trka_parse_micro_(v, vn, &i, &m) != 0 || i != vn) {
                return prv_bad_field(p, c, k, v, vn);
            }
            f.t = m;
            f.t_kind = m >= PRV_UNIX_MIN ? TRKA_T_UNIX : TRKA_T_DEVICE;
            break;
        case COL_AP:
            if (prv_uint(v, vn, 0xFFFFFFFFu, &u) != 0 && prv_ap_name(p, v, vn, &u) != 0) {
                return prv_bad_field(p, c, k, v, vn);
            }
            f.ap = (uint32_t)u;
            f.has_ap = 1;
            break;
        case COL_TAG:
            if (prv_tag(v, vn, &f) != 0) {
                return prv_bad_field(p, c, k, v, vn);
            }
            break;
        case COL_RSSI:
            if (trka_parse_micro_(v, vn, &i, &m) != 0 || i != vn || m < -200000000 || m > 100000000) {
                return prv_bad_field(p, c, k, v, vn);
            }
            f.rssi_dbm = (float)((double)m / 1e6);
            break;
        case COL_LQI:
        case COL_SEQ:
        case COL_CHANNEL:
            if (prv_uint(v, vn, k == COL_CHANNEL ? 26u : 255u, &u) != 0) {
                return prv_bad_field(p, c, k, v, vn);
            }
            if (k == COL_LQI) {
                f.lqi = (uint8_t)u;
                f.has_lqi = 1;
            } else if (k == COL_SEQ) {
                f.seq = (uint8_t)u;
                f.has_seq = 1;
            } else if (u != 0) {
                f.channel = (uint8_t)u;
                f.has_channel = 1;
            }
            break;
        default: break;
        }
        seen |= 1u << k;
    }
    if ((seen & (1u << COL_T | 1u << COL_AP | 1u << COL_TAG | 1u << COL_RSSI)) !=
        (1u << COL_T | 1u << COL_AP | 1u << COL_TAG | 1u << COL_RSSI)) {
        return prv_missing(p, seen);
    }
    trka_emit_(p, &f);
    return TRKA_SCAN_DONE;
}

trka_scan_t trka_scan_csv_(trka_parser_t *p, const uint8_t *b, size_t n, int eof, size_t *used,
                           trk_status_t *why)
{
    static const uint8_t defaults[7] = {COL_T, COL_AP, COL_TAG, COL_RSSI, COL_LQI, COL_SEQ, COL_CHANNEL};
    size_t len = 0, k = 0, i;
    int r = trka_line_(p, b, n, eof, &len, used);
    *why = TRK_E_FORMAT;
    if (r == TRKA_LINE_NEED) {
        return TRKA_SCAN_NEED;
    }
    if (r == TRKA_LINE_LONG) {
        *why = TRK_E_RANGE;
        return TRKA_SCAN_BAD;
    }
    trka_skip_sp_(b, len, &k);
    if (k == len || b[k] == '#') {
        return TRKA_SCAN_SKIP;
    }
    if (prv_names_a_column(b, len)) {
        return prv_header(p, b, len);
    }
    if (p->priv.csv_ncols == 0) {
        for (i = 0; i < sizeof(defaults); i++) {
            p->priv.csv_col[i] = defaults[i];
        }
        p->priv.csv_ncols = (uint8_t)sizeof(defaults);
    }
    return prv_row(p, b, len);
}
