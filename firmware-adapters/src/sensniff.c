/* sensniff: version 2 frames (C1 1F FE 72, version, cmd, BE length, data) and the legacy
 * "Snif" form (magic, 1-byte length, frame, RSSI, CRC-OK|correlation). There is no checksum,
 * so every structural check counts: version, command, length bounds, the CRC-OK bit, a MAC
 * header that fits, and no magic of either form inside the frame (the sign of a frame cut
 * short; a payload containing "Snif" is lost with it, a price worth paying). */
#include <string.h>

#include "prv.h"

static const uint8_t prv_magic2[4] = {0xC1, 0x1F, 0xFE, 0x72};
static const uint8_t prv_magic1[4] = {'S', 'n', 'i', 'f'};

enum { PRV_HDR2 = 8, PRV_MAX_LEN = 129 };

static int prv_prefix(const uint8_t *b, size_t n, const uint8_t *magic)
{
    size_t m = n < 4 ? n : 4;
    return memcmp(b, magic, m) == 0;
}

static int prv_contains_magic(const uint8_t *b, size_t n, const uint8_t *magic)
{
    size_t i;
    for (i = 0; i + 4 <= n; i++) {
        if (b[i] == magic[0] && memcmp(b + i, magic, 4) == 0) {
            return 1;
        }
    }
    return 0;
}

/* A magic of either form after the frame's own: the frame was cut short and the next one
 * started inside it. */
static int prv_cut_short(const uint8_t *b, size_t total)
{
    return prv_contains_magic(b + 4, total - 4, prv_magic2) ||
           prv_contains_magic(b + 4, total - 4, prv_magic1);
}

/* MPDU + RSSI + (CRC-OK | LQI) -> frame. */
static trka_scan_t prv_frame(trka_parser_t *p, const uint8_t *d, size_t len, trk_status_t *why)
{
    trka_frame_t f;
    uint8_t tail = d[len - 1];

    trka_frame_clear_(&f);
    if ((tail & 0x80u) == 0 && (p->priv.options & TRKA_OPT_KEEP_BAD_CRC) == 0) {
        *why = TRK_E_CHECKSUM;
        return TRKA_SCAN_BAD;
    }
    f.rssi_dbm = (float)(int8_t)d[len - 2];
    f.lqi = (uint8_t)(tail & 0x7Fu);
    f.has_lqi = 1;
    return trka_emit_mpdu_(p, &f, d, len - 2, why);
}

static trka_scan_t prv_v2(trka_parser_t *p, const uint8_t *b, size_t n, size_t *used,
                          trk_status_t *why)
{
    size_t len, total;
    uint8_t cmd;

    if (n < 6) {
        return TRKA_SCAN_NEED;
    }
    if (b[4] != 2) {
        *why = TRK_E_VERSION;
        return TRKA_SCAN_BAD;
    }
    cmd = b[5];
    if (cmd > 3 && cmd != 0x7F) {
        return TRKA_SCAN_BAD;
    }
    if (n < PRV_HDR2) {
        return TRKA_SCAN_NEED;
    }
    len = (size_t)b[6] << 8 | b[7];
    if (len > PRV_MAX_LEN || (cmd == 0 && len < 5) || ((cmd >= 1 && cmd <= 3) && len != 1)) {
        return TRKA_SCAN_BAD;
    }
    total = PRV_HDR2 + len;
    if (n < total) {
        return TRKA_SCAN_NEED;
    }
    if (prv_cut_short(b, total)) {
        return TRKA_SCAN_BAD;
    }
    *used = total;
    if (cmd == 0) {
        trka_scan_t r = prv_frame(p, b + PRV_HDR2, len, why);
        if (r == TRKA_SCAN_BAD) {
            *used = 1;
        }
        return r;
    }
    if (cmd == 1 && b[8] <= 26) {
        p->priv.channel = b[8];
    }
    return TRKA_SCAN_IGNORED;
}

static trka_scan_t prv_v1(trka_parser_t *p, const uint8_t *b, size_t n, size_t *used,
                          trk_status_t *why)
{
    size_t len, total;
    trka_scan_t r;

    if (n < 5) {
        return TRKA_SCAN_NEED;
    }
    len = b[4];
    if (len < 5 || len > 127) {
        return TRKA_SCAN_BAD;
    }
    total = 5 + len;
    if (n < total) {
        return TRKA_SCAN_NEED;
    }
    if (prv_cut_short(b, total)) {
        return TRKA_SCAN_BAD;
    }
    r = prv_frame(p, b + 5, len, why);
    *used = r == TRKA_SCAN_BAD ? 1 : total;
    return r;
}

trka_scan_t trka_scan_sensniff_(trka_parser_t *p, const uint8_t *b, size_t n, int eof,
                                size_t *used, trk_status_t *why)
{
    size_t k;
    (void)eof;
    for (k = 0; k < n; k++) {
        if ((b[k] == 0xC1 && prv_prefix(b + k, n - k, prv_magic2)) ||
            (b[k] == 'S' && prv_prefix(b + k, n - k, prv_magic1))) {
            break;
        }
    }
    if (k > 0) {
        *used = k;
        return TRKA_SCAN_SKIP;
    }
    if (n < 4) {
        return TRKA_SCAN_NEED;
    }
    *used = 1;
    return b[0] == 0xC1 ? prv_v2(p, b, n, used, why) : prv_v1(p, b, n, used, why);
}
