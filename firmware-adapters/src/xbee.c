/* XBee 802.15.4 API frames: 7E | length BE | frame data | 0xFF - sum. API mode 2 escapes
 * 7E 7D 11 13 after the start byte as 7D, b ^ 0x20, so an unescaped 7E inside a frame marks
 * a frame cut short. Receive frames 0x80 / 0x82 (64-bit source) and 0x81 / 0x83 (16-bit
 * source) give a measurement; other API frames are valid but ignored. */
#include "prv.h"

enum { PRV_START = 0x7E, PRV_ESC = 0x7D, PRV_MAX_LEN = 200 };

static trka_scan_t prv_api(trka_parser_t *p, const uint8_t *d, size_t len)
{
    trka_frame_t f;
    size_t alen, i;
    uint8_t rssi;

    trka_frame_clear_(&f);
    if (d[0] == 0x80 || d[0] == 0x82) {
        alen = 8;
    } else if (d[0] == 0x81 || d[0] == 0x83) {
        alen = 2;
    } else {
        return TRKA_SCAN_IGNORED;
    }
    if (len < 1 + alen + 2) {
        return TRKA_SCAN_BAD;
    }
    for (i = 0; i < alen; i++) {
        f.tag = f.tag << 8 | d[1 + i]; /* most significant byte first */
    }
    f.tag_mode = alen == 8 ? TRKA_ADDR_EXT : TRKA_ADDR_SHORT;
    rssi = d[1 + alen];
    f.rssi_dbm = -(float)rssi;
    trka_emit_(p, &f);
    return TRKA_SCAN_DONE;
}

static size_t prv_find_start(const uint8_t *b, size_t n)
{
    size_t k;
    for (k = 0; k < n && b[k] != PRV_START; k++) {
    }
    return k;
}

trka_scan_t trka_scan_xbee1_(trka_parser_t *p, const uint8_t *b, size_t n, int eof, size_t *used,
                             trk_status_t *why)
{
    size_t k = prv_find_start(b, n), len, i;
    uint8_t sum = 0;
    trka_scan_t r;

    (void)eof;
    if (k > 0) {
        *used = k;
        return TRKA_SCAN_SKIP;
    }
    *used = 1;
    if (n < 3) {
        return TRKA_SCAN_NEED;
    }
    len = (size_t)b[1] << 8 | b[2];
    if (len == 0 || len > PRV_MAX_LEN) {
        return TRKA_SCAN_BAD;
    }
    if (n < len + 4) {
        return TRKA_SCAN_NEED;
    }
    for (i = 0; i <= len; i++) {
        sum = (uint8_t)(sum + b[3 + i]);
    }
    if (sum != 0xFF) {
        *why = TRK_E_CHECKSUM;
        return TRKA_SCAN_BAD;
    }
    r = prv_api(p, b + 3, len);
    if (r != TRKA_SCAN_BAD) {
        *used = len + 4;
    }
    return r;
}

/* Next unescaped byte; 0 ok, 1 need more, -1 an unescaped start byte (frame cut short). */
static int prv_next(const uint8_t *b, size_t n, size_t *j, uint8_t *out)
{
    uint8_t c;
    if (*j >= n) {
        return 1;
    }
    c = b[*j];
    if (c == PRV_START) {
        return -1;
    }
    if (c == PRV_ESC) {
        if (*j + 1 >= n) {
            return 1;
        }
        c = b[*j + 1];
        if (c == PRV_START) {
            return -1;
        }
        (*j)++;
        c = (uint8_t)(c ^ 0x20u);
    }
    (*j)++;
    *out = c;
    return 0;
}

trka_scan_t trka_scan_xbee2_(trka_parser_t *p, const uint8_t *b, size_t n, int eof, size_t *used,
                             trk_status_t *why)
{
    uint8_t d[PRV_MAX_LEN + 1];
    uint8_t hi = 0, lo = 0, sum = 0;
    size_t k = prv_find_start(b, n), j = 1, len, i;
    int rc;
    trka_scan_t r;

    (void)eof;
    if (k > 0) {
        *used = k;
        return TRKA_SCAN_SKIP;
    }
    *used = 1;
    if ((rc = prv_next(b, n, &j, &hi)) != 0 || (rc = prv_next(b, n, &j, &lo)) != 0) {
        return rc > 0 ? TRKA_SCAN_NEED : TRKA_SCAN_BAD;
    }
    len = (size_t)hi << 8 | lo;
    if (len == 0 || len > PRV_MAX_LEN) {
        return TRKA_SCAN_BAD;
    }
    for (i = 0; i <= len; i++) { /* frame data and checksum */
        rc = prv_next(b, n, &j, &d[i]);
        if (rc != 0) {
            return rc > 0 ? TRKA_SCAN_NEED : TRKA_SCAN_BAD;
        }
        sum = (uint8_t)(sum + d[i]);
    }
    if (sum != 0xFF) {
        *why = TRK_E_CHECKSUM;
        return TRKA_SCAN_BAD;
    }
    r = prv_api(p, d, len);
    if (r != TRKA_SCAN_BAD) {
        *used = j;
    }
    return r;
}
