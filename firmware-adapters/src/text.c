/* Number parsing and printing for the text adapters, without libc (these run on Cortex-M). */
#include "prv.h"

int trka_hexval_(uint8_t c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    return -1;
}

int trka_line_(trka_parser_t *p, const uint8_t *b, size_t n, int eof, size_t *len, size_t *used)
{
    size_t lim = n < TRKA_LINE_MAX + 1u ? n : TRKA_LINE_MAX + 1u, i, l;
    i = p->priv.line_scanned < lim ? p->priv.line_scanned : 0;
    for (; i < lim && b[i] != '\n'; i++) {
    }
    if (i == lim) {
        if (lim > TRKA_LINE_MAX) {
            *used = lim;
            return TRKA_LINE_LONG;
        }
        if (!eof) {
            p->priv.line_scanned = lim;
            return TRKA_LINE_NEED;
        }
        *used = n;
    } else {
        *used = i + 1;
    }
    l = i;
    while (l > 0 && (b[l - 1] == '\r' || b[l - 1] == ' ' || b[l - 1] == '\t')) {
        l--;
    }
    *len = l;
    return TRKA_LINE_OK;
}

void trka_skip_sp_(const uint8_t *s, size_t n, size_t *i)
{
    while (*i < n && (s[*i] == ' ' || s[*i] == '\t')) {
        (*i)++;
    }
}

int trka_expect_(const uint8_t *s, size_t n, size_t *i, const char *word)
{
    size_t j = *i;
    while (*word != '\0') {
        if (j >= n || s[j] != (uint8_t)*word) {
            return -1;
        }
        j++;
        word++;
    }
    *i = j;
    return 0;
}

int trka_parse_u64_(const uint8_t *s, size_t n, size_t *i, uint64_t *v)
{
    uint64_t acc = 0;
    size_t j = *i;

    if (j >= n || s[j] < '0' || s[j] > '9') {
        return -1;
    }
    while (j < n && s[j] >= '0' && s[j] <= '9') {
        unsigned d = (unsigned)(s[j] - '0');
        if (acc > (UINT64_MAX - d) / 10u) {
            return -1;
        }
        acc = acc * 10u + d;
        j++;
    }
    *v = acc;
    *i = j;
    return 0;
}

int trka_parse_i64_(const uint8_t *s, size_t n, size_t *i, int64_t *v)
{
    size_t j = *i;
    int neg = 0;
    uint64_t u;

    if (j < n && (s[j] == '-' || s[j] == '+')) {
        neg = s[j] == '-';
        j++;
    }
    if (trka_parse_u64_(s, n, &j, &u) != 0 || u > (uint64_t)INT64_MAX) {
        return -1;
    }
    *v = neg ? -(int64_t)u : (int64_t)u;
    *i = j;
    return 0;
}

int trka_parse_micro_(const uint8_t *s, size_t n, size_t *i, int64_t *v)
{
    size_t j = *i;
    int neg = 0, digits = 0, frac = 0;
    uint64_t acc = 0;

    if (j < n && (s[j] == '-' || s[j] == '+')) {
        neg = s[j] == '-';
        j++;
    }
    while (j < n && s[j] >= '0' && s[j] <= '9') {
        if (acc > 900000000000u) { /* keeps acc * 1e6 below INT64_MAX */
            return -1;
        }
        acc = acc * 10u + (unsigned)(s[j] - '0');
        j++;
        digits++;
    }
    acc *= 1000000u;
    if (j < n && s[j] == '.') {
        uint64_t scale = 100000u;
        j++;
        while (j < n && s[j] >= '0' && s[j] <= '9') {
            /* Digits beyond microseconds are dropped (truncation toward zero). */
            acc += (uint64_t)(s[j] - '0') * scale;
            scale /= 10u;
            j++;
            frac++;
        }
    }
    if (digits == 0 && frac == 0) {
        return -1;
    }
    *v = neg ? -(int64_t)acc : (int64_t)acc;
    *i = j;
    return 0;
}

int trka_put_char_(uint8_t *out, size_t cap, size_t *pos, char c)
{
    if (*pos >= cap) {
        return -1;
    }
    out[(*pos)++] = (uint8_t)c;
    return 0;
}

int trka_put_str_(uint8_t *out, size_t cap, size_t *pos, const char *s)
{
    while (*s != '\0') {
        if (trka_put_char_(out, cap, pos, *s++) != 0) {
            return -1;
        }
    }
    return 0;
}

int trka_put_u64_(uint8_t *out, size_t cap, size_t *pos, uint64_t v)
{
    char tmp[21];
    int k = 0;
    do {
        tmp[k++] = (char)('0' + (int)(v % 10u));
        v /= 10u;
    } while (v != 0);
    while (k > 0) {
        if (trka_put_char_(out, cap, pos, tmp[--k]) != 0) {
            return -1;
        }
    }
    return 0;
}

int trka_put_i64_(uint8_t *out, size_t cap, size_t *pos, int64_t v)
{
    uint64_t u = v < 0 ? (uint64_t)0 - (uint64_t)v : (uint64_t)v;
    if (v < 0 && trka_put_char_(out, cap, pos, '-') != 0) {
        return -1;
    }
    return trka_put_u64_(out, cap, pos, u);
}

int trka_put_hex_(uint8_t *out, size_t cap, size_t *pos, uint64_t v, unsigned digits, int upper)
{
    const char *d = upper ? "0123456789ABCDEF" : "0123456789abcdef";
    while (digits-- > 0) {
        if (trka_put_char_(out, cap, pos, d[(v >> (4u * digits)) & 0xFu]) != 0) {
            return -1;
        }
    }
    return 0;
}

int trka_put_micro_(uint8_t *out, size_t cap, size_t *pos, int64_t v)
{
    uint64_t u = v < 0 ? (uint64_t)0 - (uint64_t)v : (uint64_t)v;
    uint64_t frac = u % 1000000u;
    int k;
    if (v < 0 && trka_put_char_(out, cap, pos, '-') != 0) {
        return -1;
    }
    if (trka_put_u64_(out, cap, pos, u / 1000000u) != 0 || trka_put_char_(out, cap, pos, '.') != 0) {
        return -1;
    }
    for (k = 5; k >= 0; k--) {
        uint64_t p10 = 1;
        int e;
        for (e = 0; e < k; e++) {
            p10 *= 10u;
        }
        if (trka_put_char_(out, cap, pos, (char)('0' + (int)((frac / p10) % 10u))) != 0) {
            return -1;
        }
    }
    return 0;
}

uint64_t trka_le_(const uint8_t *b, size_t n)
{
    uint64_t v = 0;
    while (n-- > 0) {
        v = (v << 8) | b[n];
    }
    return v;
}
