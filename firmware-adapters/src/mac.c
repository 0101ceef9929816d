/* IEEE 802.15.4 MAC header decoding (IEEE 802.15.4-2003/2006/2015, clause 7 of 2015). */
#include <string.h>

#include "trka/mac.h"

static uint64_t prv_le(const uint8_t *p, size_t n)
{
    uint64_t v = 0;
    while (n-- > 0) {
        v = (v << 8) | p[n];
    }
    return v;
}

static size_t prv_addr_len(uint8_t mode)
{
    return mode == TRKA_MAC_AM_SHORT ? 2u : (mode == TRKA_MAC_AM_EXT ? 8u : 0u);
}

/* PAN-ID presence for frame versions 0 and 1: compression only ever removes the source PAN,
 * and only when both addresses are present. */
static void prv_pan_v01(trka_mac_hdr_t *h, uint8_t *dpan, uint8_t *span)
{
    if (h->dst_mode != 0 && h->src_mode != 0) {
        *dpan = 1;
        *span = (uint8_t)!h->pan_compress;
    } else {
        *dpan = (uint8_t)(h->dst_mode != 0);
        *span = (uint8_t)(h->src_mode != 0);
    }
}

/* IEEE 802.15.4-2015 table 7-2: with version 2 the compression bit can also remove a lone
 * PAN id, and two extended addresses share one PAN id (or none). */
static void prv_pan_v2(trka_mac_hdr_t *h, uint8_t *dpan, uint8_t *span)
{
    uint8_t c = h->pan_compress;
    if (h->dst_mode == 0 && h->src_mode == 0) {
        *dpan = c;
        *span = 0;
    } else if (h->src_mode == 0) {
        *dpan = (uint8_t)!c;
        *span = 0;
    } else if (h->dst_mode == 0) {
        *dpan = 0;
        *span = (uint8_t)!c;
    } else if (h->dst_mode == TRKA_MAC_AM_EXT && h->src_mode == TRKA_MAC_AM_EXT) {
        *dpan = (uint8_t)!c;
        *span = 0;
    } else {
        *dpan = 1;
        *span = (uint8_t)!c;
    }
}

/* Auxiliary security header: security control, frame counter (unless suppressed, 2015 only),
 * key identifier of 0/1/5/9 bytes by key-id mode. */
static trk_status_t prv_aux_sec(const uint8_t *m, size_t len, size_t *pos, trka_mac_hdr_t *h)
{
    static const uint8_t key_id_len[4] = {0, 1, 5, 9};
    size_t need;
    uint8_t sc;

    if (*pos >= len) {
        return TRK_E_FORMAT;
    }
    sc = m[*pos];
    need = 1u + key_id_len[(sc >> 3) & 3u];
    if (!(h->version >= 2 && (sc & 0x20u) != 0)) {
        need += 4u;
    }
    if (len - *pos < need) {
        return TRK_E_FORMAT;
    }
    h->sec_len = (uint8_t)need;
    *pos += need;
    return TRK_OK;
}

static trk_status_t prv_addresses(const uint8_t *m, size_t len, size_t *pos, trka_mac_hdr_t *h, uint8_t dpan,
                                  uint8_t span)
{
    size_t dl = prv_addr_len(h->dst_mode);
    size_t sl = prv_addr_len(h->src_mode);
    size_t need = (dpan ? 2u : 0u) + dl + (span ? 2u : 0u) + sl;

    if (len - *pos < need) {
        return TRK_E_FORMAT;
    }
    if (dpan) {
        h->dst_pan = (uint16_t)prv_le(m + *pos, 2);
        h->has_dst_pan = 1;
        *pos += 2;
    }
    h->dst_addr = prv_le(m + *pos, dl);
    *pos += dl;
    if (span) {
        h->src_pan = (uint16_t)prv_le(m + *pos, 2);
        h->has_src_pan = 1;
        h->src_pan_carried = 1;
        *pos += 2;
    } else if (dpan && h->src_mode != 0) {
        /* Compressed: the source shares the destination's PAN. */
        h->src_pan = h->dst_pan;
        h->has_src_pan = 1;
    }
    h->src_addr = prv_le(m + *pos, sl);
    *pos += sl;
    return TRK_OK;
}

static trk_status_t prv_multipurpose(const uint8_t *m, size_t len, trka_mac_hdr_t *h)
{
    size_t pos = 1;
    uint8_t seq_supp = 0;
    trk_status_t st;

    h->type = TRKA_MAC_MULTIPURPOSE;
    h->dst_mode = (uint8_t)((m[0] >> 4) & 3u);
    h->src_mode = (uint8_t)((m[0] >> 6) & 3u);
    h->fcf = m[0];
    if ((m[0] & 0x08u) != 0) { /* long frame control */
        if (len < 2) {
            return TRK_E_FORMAT;
        }
        h->fcf = (uint16_t)(m[0] | (m[1] << 8));
        h->pan_compress = (uint8_t)(m[1] & 1u); /* here: "PAN ID present" */
        h->security = (uint8_t)((m[1] >> 1) & 1u);
        seq_supp = (uint8_t)((m[1] >> 2) & 1u);
        h->version = (uint8_t)((m[1] >> 4) & 3u);
        h->ie_present = (uint8_t)((m[1] >> 7) & 1u);
        pos = 2;
    }
    if (h->dst_mode == 1 || h->src_mode == 1) {
        return TRK_E_FORMAT;
    }
    if (!seq_supp) {
        if (pos >= len) {
            return TRK_E_FORMAT;
        }
        h->seq = m[pos++];
        h->has_seq = 1;
    }
    st = prv_addresses(m, len, &pos, h, h->pan_compress, 0);
    if (st == TRK_OK && h->security) {
        st = prv_aux_sec(m, len, &pos, h);
    }
    h->hdr_len = (uint8_t)pos;
    return st;
}

trk_status_t trka_mac_decode(const uint8_t *mpdu, size_t len, trka_mac_hdr_t *out)
{
    trka_mac_hdr_t *h = out;
    uint8_t dpan = 0, span = 0;
    size_t pos = 2;
    trk_status_t st;

    if (mpdu == NULL || out == NULL) {
        return TRK_E_ARG;
    }
    memset(h, 0, sizeof(*h));
    if (len < 1) {
        return TRK_E_FORMAT;
    }
    h->type = (uint8_t)(mpdu[0] & 7u);
    if (h->type == TRKA_MAC_MULTIPURPOSE) {
        return prv_multipurpose(mpdu, len, h);
    }
    if (h->type == 4 || h->type >= 6) {
        return TRK_E_UNSUPPORTED;
    }
    if (len < 2) {
        return TRK_E_FORMAT;
    }
    h->fcf = (uint16_t)(mpdu[0] | (mpdu[1] << 8));
    h->security = (uint8_t)((h->fcf >> 3) & 1u);
    h->pan_compress = (uint8_t)((h->fcf >> 6) & 1u);
    h->dst_mode = (uint8_t)((h->fcf >> 10) & 3u);
    h->version = (uint8_t)((h->fcf >> 12) & 3u);
    h->src_mode = (uint8_t)((h->fcf >> 14) & 3u);
    if (h->version == 3) {
        return TRK_E_VERSION;
    }
    if (h->dst_mode == 1 || h->src_mode == 1) {
        return TRK_E_FORMAT;
    }
    /* Bits 8 and 9 are reserved before 2015; only version 2 may suppress the sequence number. */
    if (h->version == 2) {
        h->ie_present = (uint8_t)((h->fcf >> 9) & 1u);
    }
    if (!(h->version == 2 && ((h->fcf >> 8) & 1u) != 0)) {
        if (len < 3) {
            return TRK_E_FORMAT;
        }
        h->seq = mpdu[pos++];
        h->has_seq = 1;
    }
    if (h->version == 2) {
        prv_pan_v2(h, &dpan, &span);
    } else {
        prv_pan_v01(h, &dpan, &span);
    }
    st = prv_addresses(mpdu, len, &pos, h, dpan, span);
    /* 2003 frames carry their security material in the payload, not in an MHR field. */
    if (st == TRK_OK && h->security && h->version >= 1) {
        st = prv_aux_sec(mpdu, len, &pos, h);
    }
    h->hdr_len = (uint8_t)pos;
    return st;
}

trk_status_t trka_mac_to_frame(const trka_mac_hdr_t *hdr, trka_frame_t *frame)
{
    if (hdr == NULL || frame == NULL) {
        return TRK_E_ARG;
    }
    if (hdr->src_mode == TRKA_MAC_AM_NONE) {
        return TRK_E_EMPTY;
    }
    frame->tag = hdr->src_addr;
    frame->tag_mode = hdr->src_mode == TRKA_MAC_AM_EXT ? TRKA_ADDR_EXT : TRKA_ADDR_SHORT;
    frame->seq = hdr->seq;
    frame->has_seq = hdr->has_seq;
    frame->pan = hdr->src_pan;
    frame->has_pan = hdr->has_src_pan;
    return TRK_OK;
}

uint16_t trka_crc16_kermit(const uint8_t *data, size_t len)
{
    /* Nibble table of the reflected polynomial 0x8408: half the work of the bit loop and only
     * 32 bytes of flash. */
    static const uint16_t tab[16] = {0x0000, 0x1081, 0x2102, 0x3183, 0x4204, 0x5285, 0x6306, 0x7387,
                                     0x8408, 0x9489, 0xA50A, 0xB58B, 0xC60C, 0xD68D, 0xE70E, 0xF78F};
    uint16_t crc = 0;
    size_t i;

    for (i = 0; i < len; i++) {
        crc = (uint16_t)(crc ^ data[i]);
        crc = (uint16_t)((crc >> 4) ^ tab[crc & 0xFu]);
        crc = (uint16_t)((crc >> 4) ^ tab[crc & 0xFu]);
    }
    return crc;
}

trk_status_t trka_mac_check_fcs(const uint8_t *mpdu, size_t len)
{
    uint16_t fcs;

    if (mpdu == NULL) {
        return TRK_E_ARG;
    }
    if (len < 5) {
        return TRK_E_FORMAT;
    }
    fcs = (uint16_t)(mpdu[len - 2] | (mpdu[len - 1] << 8));
    return trka_crc16_kermit(mpdu, len - 2) == fcs ? TRK_OK : TRK_E_CHECKSUM;
}

trk_status_t trka_mac_build_data(const trka_frame_t *frame, uint8_t *out, size_t cap, size_t *out_len)
{
    uint16_t pan;
    size_t alen, n, i;

    if (frame == NULL || out == NULL || out_len == NULL) {
        return TRK_E_ARG;
    }
    if (frame->tag_mode != TRKA_ADDR_SHORT && frame->tag_mode != TRKA_ADDR_EXT) {
        return TRK_E_ARG;
    }
    alen = frame->tag_mode == TRKA_ADDR_EXT ? 8u : 2u;
    n = 3u + 2u + 2u + alen + 2u;
    if (cap < n) {
        return TRK_E_NOMEM;
    }
    pan = frame->has_pan ? frame->pan : 0xFFFFu;
    out[0] = 0x41; /* data frame, PAN-ID compression */
    out[1] = (uint8_t)(0x08u | (frame->tag_mode == TRKA_ADDR_EXT ? 0xC0u : 0x80u));
    out[2] = frame->seq;
    out[3] = (uint8_t)(pan & 0xFFu);
    out[4] = (uint8_t)(pan >> 8);
    out[5] = 0xFF;
    out[6] = 0xFF;
    for (i = 0; i < alen; i++) {
        out[7 + i] = (uint8_t)(frame->tag >> (8u * i));
    }
    out[7 + alen] = 'h';
    out[8 + alen] = 'i';
    *out_len = n;
    return TRK_OK;
}
