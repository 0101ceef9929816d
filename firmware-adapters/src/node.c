/* Decoder of the ceiling-node report protocol (trka/node.h, docs/node-protocol.md). A packet is
 * checked completely (CRC, count, every report) before any of its frames is emitted. */
#include "prv.h"
#include "trka/node.h"

trka_scan_t trka_scan_node_(trka_parser_t *p, const uint8_t *b, size_t n, int eof, size_t *used,
                            trk_status_t *why)
{
    trka_frame_t f[TRKA_NODE_MAX_REPORTS];
    size_t k, len, total, cnt, i;
    uint16_t crc;
    uint32_t node;
    uint8_t ch;

    (void)eof;
    for (k = 0; k < n; k++) {
        if (b[k] == TRKA_NODE_SYNC0 && (k + 1 == n || b[k + 1] == TRKA_NODE_SYNC1)) {
            break;
        }
    }
    if (k > 0) {
        *used = k;
        return TRKA_SCAN_SKIP;
    }
    *used = 1;
    if (n < 4) {
        return TRKA_SCAN_NEED;
    }
    if (b[2] != TRKA_NODE_VERSION) {
        *why = TRK_E_VERSION;
        return TRKA_SCAN_BAD;
    }
    len = b[3];
    if (len < 8 + TRKA_NODE_REPORT_SIZE || (len - 8) % TRKA_NODE_REPORT_SIZE != 0) {
        return TRKA_SCAN_BAD;
    }
    total = 4 + len + 2;
    if (n < total) {
        return TRKA_SCAN_NEED;
    }
    crc = trka_crc16_ccitt(0xFFFFu, b + 2, total - 4);
    if ((uint16_t)(b[total - 2] | b[total - 1] << 8) != crc) {
        *why = TRK_E_CHECKSUM;
        return TRKA_SCAN_BAD;
    }
    cnt = (len - 8) / TRKA_NODE_REPORT_SIZE;
    if (b[9] != cnt) {
        return TRKA_SCAN_BAD;
    }
    node = (uint32_t)trka_le_(b + 4, 4);
    ch = b[8];
    for (i = 0; i < cnt; i++) {
        const uint8_t *r = b + 12 + TRKA_NODE_REPORT_SIZE * i;
        uint8_t fl = r[0];
        trka_frame_clear_(&f[i]);
        f[i].ap = node;
        f[i].has_ap = 1;
        f[i].tag = trka_le_(r + 8, 8);
        f[i].tag_mode = (fl & TRKA_NODE_F_EXT) ? TRKA_ADDR_EXT : TRKA_ADDR_SHORT;
        if (!(fl & TRKA_NODE_F_EXT) && f[i].tag > 0xFFFFu) {
            return TRKA_SCAN_BAD;
        }
        f[i].seq = r[1];
        f[i].has_seq = (uint8_t)((fl & TRKA_NODE_F_SEQ) != 0);
        if (!f[i].has_seq) {
            f[i].seq = 0;
        }
        f[i].rssi_dbm = (float)(int8_t)r[2];
        if (fl & TRKA_NODE_F_LQI) {
            f[i].lqi = r[3];
            f[i].has_lqi = 1;
        }
        if (fl & TRKA_NODE_F_TIME) {
            /* Raw 32-bit node clock: one line may carry several nodes, so no wrap extension. */
            f[i].t = (int64_t)trka_le_(r + 4, 4);
            f[i].t_kind = TRKA_T_DEVICE;
        }
        if (ch != 0 && ch <= 26) {
            f[i].channel = ch;
            f[i].has_channel = 1;
        }
    }
    for (i = 0; i < cnt; i++) {
        trka_emit_(p, &f[i]);
    }
    *used = total;
    return TRKA_SCAN_DONE;
}
