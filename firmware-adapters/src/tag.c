/* Tag address text: the canonical form and the parser of every accepted form (trka/tag.h). */
#include "trka/tag.h"

#include "prv.h"

static const char prv_hex[] = "0123456789abcdef";

trk_status_t trka_tag_format(uint64_t tag, uint8_t mode, char *buf, size_t cap)
{
    size_t pos = 0, need, i;
    unsigned digits;

    if (buf == NULL) {
        return TRK_E_ARG;
    }
    if (mode == TRKA_ADDR_SHORT || mode == TRKA_ADDR_EXT) {
        digits = mode == TRKA_ADDR_SHORT ? 4u : 16u;
        need = 2u + digits + 1u;
    } else if (mode == TRKA_ADDR_BLE) {
        digits = 12u;
        need = 17u + 1u;
    } else {
        return TRK_E_ARG;
    }
    if (cap < need) {
        if (cap > 0) {
            buf[0] = '\0';
        }
        return TRK_E_NOMEM;
    }
    if (mode != TRKA_ADDR_BLE) {
        buf[pos++] = '0';
        buf[pos++] = 'x';
    }
    for (i = 0; i < digits; i++) {
        unsigned shift = 4u * (digits - 1u - (unsigned)i);
        if (mode == TRKA_ADDR_BLE && i > 0 && i % 2 == 0) {
            buf[pos++] = ':';
        }
        buf[pos++] = prv_hex[(tag >> shift) & 0xFu];
    }
    buf[pos] = '\0';
    return TRK_OK;
}

trk_status_t trka_tag_format_id(uint64_t id, char *buf, size_t cap)
{
    return trka_tag_format(id, id <= 0xFFFFu ? TRKA_ADDR_SHORT : TRKA_ADDR_EXT, buf, cap);
}

/* n hex digits, or octets "aa:bb:.." when sep; *v receives the value. Returns the number of
 * digits (0 on a syntax error). */
static unsigned prv_hex_run(const char *s, size_t n, int sep, uint64_t *v)
{
    size_t i;
    unsigned nd = 0;
    uint64_t acc = 0;
    for (i = 0; i < n; i++) {
        int h;
        if (sep && i % 3 == 2) {
            if (s[i] != ':') {
                return 0;
            }
            continue;
        }
        h = trka_hexval_((uint8_t)s[i]);
        if (h < 0 || nd == 16) {
            return 0;
        }
        acc = acc << 4 | (uint64_t)h;
        nd++;
    }
    if (sep && n % 3 != 2) {
        return 0; /* a trailing ':' or a lone digit */
    }
    *v = acc;
    return nd;
}

trk_status_t trka_tag_parse(const char *s, size_t n, unsigned flags, uint64_t *tag, uint8_t *mode)
{
    int loose = (flags & TRKA_TAG_LOOSE) != 0;
    uint64_t v = 0;
    unsigned nd;
    size_t i;

    if (s == NULL || tag == NULL || mode == NULL) {
        return TRK_E_ARG;
    }
    if (n > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
        nd = prv_hex_run(s + 2, n - 2, 0, &v);
        if (nd == 0 || (!loose && nd > 4 && nd != 16)) {
            return TRK_E_FORMAT;
        }
        *mode = nd <= 4 ? TRKA_ADDR_SHORT : TRKA_ADDR_EXT;
        *tag = v;
        return TRK_OK;
    }
    if (n == 23 || n == 17) { /* 8 or 6 octets with ':' */
        if (prv_hex_run(s, n, 1, &v) == 0) {
            return TRK_E_FORMAT;
        }
        *mode = n == 23 ? TRKA_ADDR_EXT : TRKA_ADDR_BLE;
        *tag = v;
        return TRK_OK;
    }
    if (n == 16 || n == 12) { /* bare hex: EUI-64 or MAC-48 */
        if (prv_hex_run(s, n, 0, &v) == 0) {
            return TRK_E_FORMAT;
        }
        *mode = n == 16 ? TRKA_ADDR_EXT : TRKA_ADDR_BLE;
        *tag = v;
        return TRK_OK;
    }
    i = 0;
    if (!loose || n == 0 || trka_parse_u64_((const uint8_t *)s, n, &i, &v) != 0 || i != n) {
        return TRK_E_FORMAT;
    }
    *mode = v <= 0xFFFFu ? TRKA_ADDR_SHORT : TRKA_ADDR_EXT;
    *tag = v;
    return TRK_OK;
}
