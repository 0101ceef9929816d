/* Encoder of the ceiling-node report protocol. This file is what node firmware links: it uses
 * no library function at all (not even memcpy), so it builds with -ffreestanding -nostdlib. */
#include "trka/node.h"

uint16_t trka_crc16_ccitt(uint16_t crc, const uint8_t *data, size_t len)
{
    size_t i;
    int b;
    for (i = 0; i < len; i++) {
        crc = (uint16_t)(crc ^ (uint16_t)(data[i] << 8));
        for (b = 0; b < 8; b++) {
            crc = (uint16_t)((crc & 0x8000u) ? ((unsigned)crc << 1) ^ 0x1021u : (unsigned)crc << 1);
        }
    }
    return crc;
}

/* 32-bit shifts only: a variable 64-bit shift would pull __aeabi_llsr from libgcc on
 * Cortex-M, and this file must link with nothing at all. */
static void prv_put_le32(uint8_t *out, uint32_t v)
{
    out[0] = (uint8_t)v;
    out[1] = (uint8_t)(v >> 8);
    out[2] = (uint8_t)(v >> 16);
    out[3] = (uint8_t)(v >> 24);
}

trk_status_t trka_node_encode(uint32_t node_id, uint8_t channel, const trka_node_report_t *reports,
                              size_t n, uint8_t *out, size_t cap, size_t *out_len)
{
    const uint8_t known = TRKA_NODE_F_EXT | TRKA_NODE_F_LQI | TRKA_NODE_F_TIME | TRKA_NODE_F_SEQ;
    size_t total, i;
    uint16_t crc;
    uint8_t *r;

    if (reports == NULL || out == NULL || out_len == NULL || n == 0) {
        return TRK_E_ARG;
    }
    if (n > TRKA_NODE_MAX_REPORTS) {
        return TRK_E_RANGE;
    }
    for (i = 0; i < n; i++) {
        if ((reports[i].flags & (uint8_t)~known) != 0) {
            return TRK_E_ARG;
        }
        if ((reports[i].flags & TRKA_NODE_F_EXT) == 0 && reports[i].tag > 0xFFFFu) {
            return TRK_E_RANGE;
        }
    }
    total = TRKA_NODE_PACKET_SIZE(n);
    if (cap < total) {
        return TRK_E_NOMEM;
    }
    out[0] = TRKA_NODE_SYNC0;
    out[1] = TRKA_NODE_SYNC1;
    out[2] = TRKA_NODE_VERSION;
    out[3] = (uint8_t)(8u + TRKA_NODE_REPORT_SIZE * n);
    prv_put_le32(out + 4, node_id);
    out[8] = channel;
    out[9] = (uint8_t)n;
    out[10] = 0;
    out[11] = 0;
    for (i = 0; i < n; i++) {
        r = out + 12 + TRKA_NODE_REPORT_SIZE * i;
        r[0] = reports[i].flags;
        r[1] = reports[i].seq;
        r[2] = (uint8_t)reports[i].rssi_dbm;
        r[3] = reports[i].lqi;
        prv_put_le32(r + 4, reports[i].t_us);
        prv_put_le32(r + 8, (uint32_t)reports[i].tag);
        prv_put_le32(r + 12, (uint32_t)(reports[i].tag >> 32));
    }
    crc = trka_crc16_ccitt(0xFFFFu, out + 2, total - 4);
    out[total - 2] = (uint8_t)(crc & 0xFFu);
    out[total - 1] = (uint8_t)(crc >> 8);
    *out_len = total;
    return TRK_OK;
}
