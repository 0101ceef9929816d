/* Encoders: frame -> the bytes each sniffer or node would send (trka/encode.h). */
#include <string.h>

#include "prv.h"
#include "trka/tag.h"
#include "trka/can.h"
#include "trka/encode.h"
#include "trka/mac.h"
#include "trka/node.h"

enum { PRV_MPDU_MAX = 125 }; /* 127-byte PSDU minus the FCS */

static trk_status_t prv_round_i8(float v, int8_t *out)
{
    if (!(v >= -128.0f && v <= 127.0f)) {
        return TRK_E_RANGE;
    }
    *out = (int8_t)(v < 0 ? v - 0.5f : v + 0.5f);
    return TRK_OK;
}

/* What every sniffer encoder starts with: argument checks, the MPDU (the caller's, or the
 * synthesized one in tmp) and the RSS as an integer dBm. */
typedef struct prv_sniff {
    uint8_t tmp[32];
    const uint8_t *mpdu;
    size_t len;
    int8_t rssi;
} prv_sniff_t;

static trk_status_t prv_sniff_begin(prv_sniff_t *s, const trka_frame_t *f, const uint8_t *mpdu,
                                    size_t mpdu_len, const uint8_t *out, const size_t *out_len)
{
    trk_status_t st;
    if (f == NULL || out == NULL || out_len == NULL) {
        return TRK_E_ARG;
    }
    if (mpdu != NULL) {
        if (mpdu_len > PRV_MPDU_MAX || mpdu_len < 3) {
            return TRK_E_ARG;
        }
        s->mpdu = mpdu;
        s->len = mpdu_len;
    } else {
        st = trka_mac_build_data(f, s->tmp, sizeof(s->tmp), &s->len);
        if (st != TRK_OK) {
            return st;
        }
        s->mpdu = s->tmp;
    }
    return prv_round_i8(f->rssi_dbm, &s->rssi);
}

trk_status_t trka_encode_nrf(const trka_frame_t *frame, const uint8_t *mpdu, size_t mpdu_len, uint8_t *out,
                             size_t cap, size_t *out_len)
{
    prv_sniff_t sn;
    size_t pos = 0, i;
    trk_status_t st = prv_sniff_begin(&sn, frame, mpdu, mpdu_len, out, out_len);

    if (st != TRK_OK) {
        return st;
    }
    mpdu = sn.mpdu;
    mpdu_len = sn.len;
    if (trka_put_str_(out, cap, &pos, "received: ") != 0) {
        return TRK_E_NOMEM;
    }
    for (i = 0; i < mpdu_len; i++) {
        if (trka_put_hex_(out, cap, &pos, mpdu[i], 2, 0) != 0) {
            return TRK_E_NOMEM;
        }
    }
    /* The two bytes where the FCS was: this driver's copy of RSSI and LQI. */
    if (trka_put_hex_(out, cap, &pos, (uint8_t)sn.rssi, 2, 0) != 0 ||
        trka_put_hex_(out, cap, &pos, frame->lqi, 2, 0) != 0 ||
        trka_put_str_(out, cap, &pos, " power: ") != 0 || trka_put_i64_(out, cap, &pos, sn.rssi) != 0 ||
        trka_put_str_(out, cap, &pos, " lqi: ") != 0 ||
        trka_put_u64_(out, cap, &pos, frame->has_lqi ? frame->lqi : 0) != 0 ||
        trka_put_str_(out, cap, &pos, " time: ") != 0 ||
        trka_put_u64_(out, cap, &pos, frame->t_kind != TRKA_T_NONE ? (uint64_t)frame->t : 0) != 0 ||
        trka_put_str_(out, cap, &pos, "\r\n") != 0) {
        return TRK_E_NOMEM;
    }
    *out_len = pos;
    return TRK_OK;
}

static trk_status_t prv_sensniff(const trka_frame_t *frame, const uint8_t *mpdu, size_t mpdu_len, int legacy,
                                 uint8_t *out, size_t cap, size_t *out_len)
{
    static const uint8_t m2[8] = {0xC1, 0x1F, 0xFE, 0x72, 0x02, 0x00, 0x00, 0x00};
    static const uint8_t m1[4] = {'S', 'n', 'i', 'f'};
    prv_sniff_t sn;
    size_t hdr = legacy ? 5u : 8u, len;
    trk_status_t st = prv_sniff_begin(&sn, frame, mpdu, mpdu_len, out, out_len);

    if (st != TRK_OK) {
        return st;
    }
    mpdu = sn.mpdu;
    mpdu_len = sn.len;
    if (frame->has_lqi && frame->lqi > 127) {
        return TRK_E_RANGE;
    }
    len = mpdu_len + 2;
    if (cap < hdr + len) {
        return TRK_E_NOMEM;
    }
    if (legacy) {
        memcpy(out, m1, 4);
        out[4] = (uint8_t)len;
    } else {
        memcpy(out, m2, 8);
        out[6] = (uint8_t)(len >> 8);
        out[7] = (uint8_t)len;
    }
    memcpy(out + hdr, mpdu, mpdu_len);
    out[hdr + mpdu_len] = (uint8_t)sn.rssi;
    out[hdr + mpdu_len + 1] = (uint8_t)(0x80u | (frame->has_lqi ? frame->lqi : 0u));
    *out_len = hdr + len;
    return TRK_OK;
}

trk_status_t trka_encode_sensniff(const trka_frame_t *frame, const uint8_t *mpdu, size_t mpdu_len,
                                  uint8_t *out, size_t cap, size_t *out_len)
{
    return prv_sensniff(frame, mpdu, mpdu_len, 0, out, cap, out_len);
}

trk_status_t trka_encode_sensniff_legacy(const trka_frame_t *frame, const uint8_t *mpdu, size_t mpdu_len,
                                         uint8_t *out, size_t cap, size_t *out_len)
{
    return prv_sensniff(frame, mpdu, mpdu_len, 1, out, cap, out_len);
}

trk_status_t trka_encode_ti(const trka_frame_t *frame, const uint8_t *mpdu, size_t mpdu_len, uint8_t *out,
                            size_t cap, size_t *out_len)
{
    prv_sniff_t sn;
    size_t phr, len, i;
    uint64_t ts;
    uint16_t fcs;
    trk_status_t st = prv_sniff_begin(&sn, frame, mpdu, mpdu_len, out, out_len);

    if (st != TRK_OK) {
        return st;
    }
    mpdu = sn.mpdu;
    mpdu_len = sn.len;
    phr = mpdu_len + 2;
    len = 6 + 1 + phr + 2;
    if (cap < 5 + len + 2) {
        return TRK_E_NOMEM;
    }
    ts = frame->t_kind != TRKA_T_NONE ? (uint64_t)frame->t : 0;
    out[0] = 0x40;
    out[1] = 0x53;
    out[2] = 0xC0;
    out[3] = (uint8_t)len;
    out[4] = (uint8_t)(len >> 8);
    for (i = 0; i < 6; i++) {
        out[5 + i] = (uint8_t)(ts >> (8u * i));
    }
    out[11] = (uint8_t)phr;
    memcpy(out + 12, mpdu, mpdu_len);
    fcs = trka_crc16_kermit(mpdu, mpdu_len);
    out[12 + mpdu_len] = (uint8_t)fcs;
    out[13 + mpdu_len] = (uint8_t)(fcs >> 8);
    out[14 + mpdu_len] = (uint8_t)sn.rssi;
    out[15 + mpdu_len] = 0x80;
    out[16 + mpdu_len] = 0x40;
    out[17 + mpdu_len] = 0x45;
    *out_len = 5 + len + 2;
    return TRK_OK;
}

static int prv_xbee_put(uint8_t *out, size_t cap, size_t *pos, uint8_t c, int escaped)
{
    if (escaped && (c == 0x7E || c == 0x7D || c == 0x11 || c == 0x13)) {
        if (trka_put_char_(out, cap, pos, 0x7D) != 0) {
            return -1;
        }
        c = (uint8_t)(c ^ 0x20u);
    }
    return trka_put_char_(out, cap, pos, (char)c);
}

trk_status_t trka_encode_xbee(const trka_frame_t *frame, const uint8_t *payload, size_t payload_len,
                              int escaped, uint8_t *out, size_t cap, size_t *out_len)
{
    uint8_t d[200];
    size_t alen, n = 0, i, pos = 0;
    uint8_t sum = 0;
    float r;

    if (frame == NULL || out == NULL || out_len == NULL || (payload == NULL && payload_len > 0)) {
        return TRK_E_ARG;
    }
    if (frame->tag_mode != TRKA_ADDR_SHORT && frame->tag_mode != TRKA_ADDR_EXT) {
        return TRK_E_ARG;
    }
    alen = frame->tag_mode == TRKA_ADDR_EXT ? 8u : 2u;
    if (payload_len > sizeof(d) - 3 - alen) {
        return TRK_E_ARG;
    }
    r = frame->rssi_dbm;
    if (!(r <= 0.0f && r >= -255.0f)) {
        return TRK_E_RANGE;
    }
    d[n++] = alen == 8 ? 0x80 : 0x81;
    for (i = alen; i-- > 0;) {
        d[n++] = (uint8_t)(frame->tag >> (8u * i));
    }
    d[n++] = (uint8_t)(-r + 0.5f);
    d[n++] = 0; /* options */
    if (payload_len > 0) {
        memcpy(d + n, payload, payload_len);
        n += payload_len;
    }
    if (trka_put_char_(out, cap, &pos, 0x7E) != 0 ||
        prv_xbee_put(out, cap, &pos, (uint8_t)(n >> 8), escaped) != 0 ||
        prv_xbee_put(out, cap, &pos, (uint8_t)n, escaped) != 0) {
        return TRK_E_NOMEM;
    }
    for (i = 0; i < n; i++) {
        sum = (uint8_t)(sum + d[i]);
        if (prv_xbee_put(out, cap, &pos, d[i], escaped) != 0) {
            return TRK_E_NOMEM;
        }
    }
    if (prv_xbee_put(out, cap, &pos, (uint8_t)(0xFFu - sum), escaped) != 0) {
        return TRK_E_NOMEM;
    }
    *out_len = pos;
    return TRK_OK;
}

trk_status_t trka_encode_candump(const trka_frame_t *frame, uint8_t *out, size_t cap, size_t *out_len)
{
    trka_can_msg_t m;
    size_t pos = 0, i;
    int64_t t;
    trk_status_t st;

    if (frame == NULL || out == NULL || out_len == NULL) {
        return TRK_E_ARG;
    }
    if ((st = trka_can_encode(frame, &m)) != TRK_OK) {
        return st;
    }
    /* A device time is a zero-based log's relative time (candump -t z). */
    t = frame->t_kind != TRKA_T_NONE && frame->t > 0 ? frame->t : 0;
    if (trka_put_char_(out, cap, &pos, '(') != 0 || trka_put_micro_(out, cap, &pos, t) != 0 ||
        trka_put_str_(out, cap, &pos, ") can0 ") != 0 ||
        trka_put_hex_(out, cap, &pos, m.id, m.ext ? 8u : 3u, 1) != 0 ||
        trka_put_char_(out, cap, &pos, '#') != 0) {
        return TRK_E_NOMEM;
    }
    for (i = 0; i < m.dlc; i++) {
        if (trka_put_hex_(out, cap, &pos, m.data[i], 2, 1) != 0) {
            return TRK_E_NOMEM;
        }
    }
    if (trka_put_char_(out, cap, &pos, '\n') != 0) {
        return TRK_E_NOMEM;
    }
    *out_len = pos;
    return TRK_OK;
}

const char *trka_csv_header(void)
{
    return "t,ap,tag,rssi,lqi,seq,channel";
}

/* RSS with at most 6 decimals and no trailing zeros: -60, -67.5. Formatted in a scratch
 * buffer first, so that the zeros it trims need no room in out (a row fits in exactly its
 * length). The caller keeps v within -200..100 dBm: at most 11 characters. */
static int prv_put_rssi(uint8_t *out, size_t cap, size_t *pos, float v)
{
    double d = (double)v * 1e6;
    int64_t m = (int64_t)(d < 0 ? d - 0.5 : d + 0.5);
    uint8_t tmp[24];
    size_t n = 0, i;
    (void)trka_put_micro_(tmp, sizeof tmp, &n, m);
    while (n > 0 && tmp[n - 1] == '0') {
        n--;
    }
    if (n > 0 && tmp[n - 1] == '.') {
        n--;
    }
    for (i = 0; i < n; i++) {
        if (trka_put_char_(out, cap, pos, (char)tmp[i]) != 0) {
            return -1;
        }
    }
    return 0;
}

trk_status_t trka_encode_csv(const trka_frame_t *frame, uint8_t *out, size_t cap, size_t *out_len)
{
    size_t pos = 0;
    char tag[TRKA_TAG_TEXT_MAX];

    if (frame == NULL || out == NULL || out_len == NULL || !frame->has_ap) {
        return TRK_E_ARG;
    }
    /* The one text form of the tag (short, extended or BLE), which the csv parser reads back. */
    if (trka_tag_format(frame->tag, frame->tag_mode, tag, sizeof tag) != TRK_OK) {
        return TRK_E_ARG;
    }
    if (!(frame->rssi_dbm >= -200.0f && frame->rssi_dbm <= 100.0f)) {
        return TRK_E_RANGE;
    }
    if (trka_put_micro_(out, cap, &pos, frame->t_kind != TRKA_T_NONE ? frame->t : 0) != 0 ||
        trka_put_char_(out, cap, &pos, ',') != 0 || trka_put_u64_(out, cap, &pos, frame->ap) != 0 ||
        trka_put_char_(out, cap, &pos, ',') != 0 || trka_put_str_(out, cap, &pos, tag) != 0 ||
        trka_put_char_(out, cap, &pos, ',') != 0 || prv_put_rssi(out, cap, &pos, frame->rssi_dbm) != 0 ||
        trka_put_char_(out, cap, &pos, ',') != 0 ||
        (frame->has_lqi && trka_put_u64_(out, cap, &pos, frame->lqi) != 0) ||
        trka_put_char_(out, cap, &pos, ',') != 0 ||
        (frame->has_seq && trka_put_u64_(out, cap, &pos, frame->seq) != 0) ||
        trka_put_char_(out, cap, &pos, ',') != 0 ||
        (frame->has_channel && trka_put_u64_(out, cap, &pos, frame->channel) != 0) ||
        trka_put_char_(out, cap, &pos, '\n') != 0) {
        return TRK_E_NOMEM;
    }
    *out_len = pos;
    return TRK_OK;
}

trk_status_t trka_encode_node(const trka_frame_t *frame, uint8_t *out, size_t cap, size_t *out_len)
{
    trka_node_report_t r;
    trk_status_t st;

    if (frame == NULL || out == NULL || out_len == NULL || !frame->has_ap) {
        return TRK_E_ARG;
    }
    if (frame->tag_mode != TRKA_ADDR_SHORT && frame->tag_mode != TRKA_ADDR_EXT) {
        return TRK_E_ARG;
    }
    memset(&r, 0, sizeof(r));
    if ((st = prv_round_i8(frame->rssi_dbm, &r.rssi_dbm)) != TRK_OK) {
        return st;
    }
    r.tag = frame->tag;
    r.flags = (uint8_t)((frame->tag_mode == TRKA_ADDR_EXT ? TRKA_NODE_F_EXT : 0u) |
                        (frame->has_lqi ? TRKA_NODE_F_LQI : 0u) |
                        (frame->t_kind != TRKA_T_NONE ? TRKA_NODE_F_TIME : 0u) |
                        (frame->has_seq ? TRKA_NODE_F_SEQ : 0u));
    r.seq = frame->has_seq ? frame->seq : 0;
    r.lqi = frame->has_lqi ? frame->lqi : 0;
    r.t_us = (uint32_t)(uint64_t)frame->t;
    return trka_node_encode(frame->ap, frame->has_channel ? frame->channel : 0, &r, 1, out, cap, out_len);
}

trk_status_t trka_enc_nrf_(const trka_frame_t *f, uint8_t *out, size_t cap, size_t *len)
{
    return trka_encode_nrf(f, NULL, 0, out, cap, len);
}

trk_status_t trka_enc_sensniff_(const trka_frame_t *f, uint8_t *out, size_t cap, size_t *len)
{
    return trka_encode_sensniff(f, NULL, 0, out, cap, len);
}

trk_status_t trka_enc_ti_(const trka_frame_t *f, uint8_t *out, size_t cap, size_t *len)
{
    return trka_encode_ti(f, NULL, 0, out, cap, len);
}

trk_status_t trka_enc_xbee1_(const trka_frame_t *f, uint8_t *out, size_t cap, size_t *len)
{
    return trka_encode_xbee(f, NULL, 0, 0, out, cap, len);
}

trk_status_t trka_enc_xbee2_(const trka_frame_t *f, uint8_t *out, size_t cap, size_t *len)
{
    return trka_encode_xbee(f, NULL, 0, 1, out, cap, len);
}
