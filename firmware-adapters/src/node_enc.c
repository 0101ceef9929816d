/* Encoder of the ceiling-node report protocol. This file is what node firmware links: it uses
 * no library function at all (not even memcpy), so it builds with -ffreestanding -nostdlib. */
#include "trka/node.h"
#include "trka/opt.h"

#if TRKA_NODE_CRC_TABLE
/* crc16_tab[b] is the CRC register after shifting the byte b through it from zero: one
 * lookup per byte instead of eight conditional shifts (this CRC was ~46 % of trackd's replay
 * time on node captures). Constant data only, so it sits in flash on a microcontroller. */
static const uint16_t crc16_tab[256] = {
    0x0000u, 0x1021u, 0x2042u, 0x3063u, 0x4084u, 0x50A5u, 0x60C6u, 0x70E7u, 0x8108u, 0x9129u, 0xA14Au,
    0xB16Bu, 0xC18Cu, 0xD1ADu, 0xE1CEu, 0xF1EFu, 0x1231u, 0x0210u, 0x3273u, 0x2252u, 0x52B5u, 0x4294u,
    0x72F7u, 0x62D6u, 0x9339u, 0x8318u, 0xB37Bu, 0xA35Au, 0xD3BDu, 0xC39Cu, 0xF3FFu, 0xE3DEu, 0x2462u,
    0x3443u, 0x0420u, 0x1401u, 0x64E6u, 0x74C7u, 0x44A4u, 0x5485u, 0xA56Au, 0xB54Bu, 0x8528u, 0x9509u,
    0xE5EEu, 0xF5CFu, 0xC5ACu, 0xD58Du, 0x3653u, 0x2672u, 0x1611u, 0x0630u, 0x76D7u, 0x66F6u, 0x5695u,
    0x46B4u, 0xB75Bu, 0xA77Au, 0x9719u, 0x8738u, 0xF7DFu, 0xE7FEu, 0xD79Du, 0xC7BCu, 0x48C4u, 0x58E5u,
    0x6886u, 0x78A7u, 0x0840u, 0x1861u, 0x2802u, 0x3823u, 0xC9CCu, 0xD9EDu, 0xE98Eu, 0xF9AFu, 0x8948u,
    0x9969u, 0xA90Au, 0xB92Bu, 0x5AF5u, 0x4AD4u, 0x7AB7u, 0x6A96u, 0x1A71u, 0x0A50u, 0x3A33u, 0x2A12u,
    0xDBFDu, 0xCBDCu, 0xFBBFu, 0xEB9Eu, 0x9B79u, 0x8B58u, 0xBB3Bu, 0xAB1Au, 0x6CA6u, 0x7C87u, 0x4CE4u,
    0x5CC5u, 0x2C22u, 0x3C03u, 0x0C60u, 0x1C41u, 0xEDAEu, 0xFD8Fu, 0xCDECu, 0xDDCDu, 0xAD2Au, 0xBD0Bu,
    0x8D68u, 0x9D49u, 0x7E97u, 0x6EB6u, 0x5ED5u, 0x4EF4u, 0x3E13u, 0x2E32u, 0x1E51u, 0x0E70u, 0xFF9Fu,
    0xEFBEu, 0xDFDDu, 0xCFFCu, 0xBF1Bu, 0xAF3Au, 0x9F59u, 0x8F78u, 0x9188u, 0x81A9u, 0xB1CAu, 0xA1EBu,
    0xD10Cu, 0xC12Du, 0xF14Eu, 0xE16Fu, 0x1080u, 0x00A1u, 0x30C2u, 0x20E3u, 0x5004u, 0x4025u, 0x7046u,
    0x6067u, 0x83B9u, 0x9398u, 0xA3FBu, 0xB3DAu, 0xC33Du, 0xD31Cu, 0xE37Fu, 0xF35Eu, 0x02B1u, 0x1290u,
    0x22F3u, 0x32D2u, 0x4235u, 0x5214u, 0x6277u, 0x7256u, 0xB5EAu, 0xA5CBu, 0x95A8u, 0x8589u, 0xF56Eu,
    0xE54Fu, 0xD52Cu, 0xC50Du, 0x34E2u, 0x24C3u, 0x14A0u, 0x0481u, 0x7466u, 0x6447u, 0x5424u, 0x4405u,
    0xA7DBu, 0xB7FAu, 0x8799u, 0x97B8u, 0xE75Fu, 0xF77Eu, 0xC71Du, 0xD73Cu, 0x26D3u, 0x36F2u, 0x0691u,
    0x16B0u, 0x6657u, 0x7676u, 0x4615u, 0x5634u, 0xD94Cu, 0xC96Du, 0xF90Eu, 0xE92Fu, 0x99C8u, 0x89E9u,
    0xB98Au, 0xA9ABu, 0x5844u, 0x4865u, 0x7806u, 0x6827u, 0x18C0u, 0x08E1u, 0x3882u, 0x28A3u, 0xCB7Du,
    0xDB5Cu, 0xEB3Fu, 0xFB1Eu, 0x8BF9u, 0x9BD8u, 0xABBBu, 0xBB9Au, 0x4A75u, 0x5A54u, 0x6A37u, 0x7A16u,
    0x0AF1u, 0x1AD0u, 0x2AB3u, 0x3A92u, 0xFD2Eu, 0xED0Fu, 0xDD6Cu, 0xCD4Du, 0xBDAAu, 0xAD8Bu, 0x9DE8u,
    0x8DC9u, 0x7C26u, 0x6C07u, 0x5C64u, 0x4C45u, 0x3CA2u, 0x2C83u, 0x1CE0u, 0x0CC1u, 0xEF1Fu, 0xFF3Eu,
    0xCF5Du, 0xDF7Cu, 0xAF9Bu, 0xBFBAu, 0x8FD9u, 0x9FF8u, 0x6E17u, 0x7E36u, 0x4E55u, 0x5E74u, 0x2E93u,
    0x3EB2u, 0x0ED1u, 0x1EF0u,
};

#if TRKA_NODE_CRC_TABLE == 8
#include "node_crc_slice.h"
#endif

uint16_t trka_crc16_ccitt(uint16_t crc, const uint8_t *data, size_t len)
{
    size_t i = 0;
#if TRKA_NODE_CRC_TABLE == 8
    /* Slicing by 8: the CRC is linear, so 8 bytes are 8 independent lookups, the register's
     * two bytes folded into the first two; one lookup per byte left one dependent chain of
     * ~7 cycles per byte (the CRC was ~19 % of an hour's replay on one node line). */
    for (; len - i >= 8; i += 8) {
        const uint8_t *d = data + i;
        crc = (uint16_t)(crc16_slice[6][((unsigned)crc >> 8 ^ d[0]) & 0xFFu] ^
                         crc16_slice[5][((unsigned)crc ^ d[1]) & 0xFFu] ^ crc16_slice[4][d[2]] ^
                         crc16_slice[3][d[3]] ^ crc16_slice[2][d[4]] ^ crc16_slice[1][d[5]] ^
                         crc16_slice[0][d[6]] ^ crc16_tab[d[7]]);
    }
#endif
    for (; i < len; i++) {
        crc = (uint16_t)(((unsigned)crc << 8) ^ crc16_tab[((unsigned)crc >> 8 ^ data[i]) & 0xFFu]);
    }
    return crc;
}
#else
/* No table: the smallest code, for node firmware, which only checksums its own packets, so
 * flash matters more than speed (docs/node-protocol.md). */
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
#endif

/* 32-bit shifts only: a variable 64-bit shift would pull __aeabi_llsr from libgcc on
 * Cortex-M, and this file must link with nothing at all. */
static void prv_put_le32(uint8_t *out, uint32_t v)
{
    out[0] = (uint8_t)v;
    out[1] = (uint8_t)(v >> 8);
    out[2] = (uint8_t)(v >> 16);
    out[3] = (uint8_t)(v >> 24);
}

trk_status_t trka_node_encode(uint32_t node_id, uint8_t channel, const trka_node_report_t *reports, size_t n,
                              uint8_t *out, size_t cap, size_t *out_len)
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
