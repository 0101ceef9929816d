/* sensniff: version 2 frames (C1 1F FE 72, version 2, cmd, BE length, data) and the legacy
 * form (magic, 1-byte length, frame). Read as the official host reads them (read_frame() in
 * g-oikonomou/sensniff host/sensniff.py): after either magic, a version byte of 2 starts a
 * version 2 header; any other value is the length of a legacy frame that follows. A frame is
 * then taken by its length field alone, so a payload that contains the magic or "Snif" is
 * kept. ERR_NOT_SUPPORTED (0x7F) has no data (the host reads none). There is no checksum:
 * the checks left are length bounds (no sensniff message exceeds 129 data bytes), the CRC-OK
 * bit of the last byte and a MAC header that fits; a frame cut short and followed by the next
 * one is read across it, as the host does, and usually fails the MAC check. */
#include <string.h>

#include "prv.h"

static const uint8_t prv_magic2[4] = {0xC1, 0x1F, 0xFE, 0x72};
static const uint8_t prv_magic1[4] = {'S', 'n', 'i', 'f'};

enum {
    PRV_HDR2 = 8,
    PRV_MAX_LEN = 129, /* aMaxPhyPacketSize MPDU without FCS (125) + RSSI + LQI, and slack */
    PRV_VERSION = 2,
    PRV_CMD_FRAME = 0x00,
    PRV_CMD_CHANNEL = 0x01,
    PRV_CMD_ERR_NOT_SUPPORTED = 0x7F
};

static int prv_prefix(const uint8_t *b, size_t n, const uint8_t *magic)
{
    size_t m = n < 4 ? n : 4;
    return memcmp(b, magic, m) == 0;
}

/* MPDU + RSSI + (CRC-OK | LQI) -> frame. */
static trka_scan_t prv_frame(trka_parser_t *p, const uint8_t *d, size_t len, trk_status_t *why)
{
    trka_frame_t f;
    uint8_t tail;

    if (len < 5) {
        return TRKA_SCAN_BAD; /* no room for a MAC header and the two status bytes */
    }
    tail = d[len - 1];
    trka_frame_clear_(&f);
    if ((tail & 0x80u) == 0 && (p->priv.options & TRKA_OPT_KEEP_BAD_CRC) == 0) {
        *why = TRK_E_CHECKSUM;
        return TRKA_SCAN_BAD;
    }
    f.rssi_dbm = (float)(int8_t)d[len - 2];
    f.lqi = (uint8_t)(tail & 0x7Fu);
    f.has_lqi = 1;
    /* The two status bytes sit where the FCS was: the MPDU goes out without one. */
    return trka_emit_mpdu_(p, &f, d, len - 2, 0, why);
}

static trka_scan_t prv_v2(trka_parser_t *p, const uint8_t *b, size_t n, size_t *used, trk_status_t *why)
{
    size_t len, total;
    uint8_t cmd;

    if (n < 6) {
        return TRKA_SCAN_NEED;
    }
    cmd = b[5];
    if (n < PRV_HDR2) {
        return TRKA_SCAN_NEED;
    }
    if (cmd == PRV_CMD_ERR_NOT_SUPPORTED) {
        *used = PRV_HDR2; /* the host reads no data after this header */
        return TRKA_SCAN_IGNORED;
    }
    len = (size_t)b[6] << 8 | b[7];
    if (len > PRV_MAX_LEN) {
        *why = TRK_E_RANGE;
        return TRKA_SCAN_BAD;
    }
    total = PRV_HDR2 + len;
    if (n < total) {
        return TRKA_SCAN_NEED;
    }
    if (cmd == PRV_CMD_FRAME) {
        trka_scan_t r = prv_frame(p, b + PRV_HDR2, len, why);
        *used = r == TRKA_SCAN_BAD ? 1 : total;
        return r;
    }
    /* Command responses (CHANNEL, CHANNEL_MIN, CHANNEL_MAX, and codes the host only warns
     * about) carry no measurement; the current channel is worth keeping. */
    if (cmd == PRV_CMD_CHANNEL && len >= 1 && b[8] <= 26) {
        p->priv.channel = b[8];
        p->priv.has_channel = 1;
    }
    *used = total;
    return TRKA_SCAN_IGNORED;
}

static trka_scan_t prv_legacy(trka_parser_t *p, const uint8_t *b, size_t n, size_t *used, trk_status_t *why)
{
    size_t len = b[4], total = 5 + len;
    trka_scan_t r;

    if (n < total) {
        return TRKA_SCAN_NEED;
    }
    r = prv_frame(p, b + 5, len, why);
    *used = r == TRKA_SCAN_BAD ? 1 : total;
    return r;
}

trka_scan_t trka_scan_sensniff_(trka_parser_t *p, const uint8_t *b, size_t n, int eof, size_t *used,
                                trk_status_t *why)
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
    if (n < 5) {
        return TRKA_SCAN_NEED;
    }
    *used = 1;
    return b[4] == PRV_VERSION ? prv_v2(p, b, n, used, why) : prv_legacy(p, b, n, used, why);
}
