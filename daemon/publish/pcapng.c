#include "pcapng.h"

#include "trka/mac.h"

#include <inttypes.h>
#include <string.h>

#define BT_SHB 0x0A0D0D0Au
#define BT_IDB 0x00000001u
#define BT_EPB 0x00000006u

enum { TLV_FCS = 0, TLV_RSS = 1, TLV_CHANNEL = 3, TLV_SOF_TS = 5, TLV_LQI = 10 };

static void prv_put16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
}

static void prv_put32(uint8_t *p, uint32_t v)
{
    prv_put16(p, (uint16_t)v);
    prv_put16(p + 2, (uint16_t)(v >> 16));
}

static void prv_put64(uint8_t *p, uint64_t v)
{
    prv_put32(p, (uint32_t)v);
    prv_put32(p + 4, (uint32_t)(v >> 32));
}

static size_t prv_pad4(size_t n)
{
    return (n + 3u) & ~(size_t)3u;
}

/* One TLV at p (value zero-padded); returns its size on the wire. */
static size_t prv_tlv(uint8_t *p, uint16_t type, const uint8_t *val, uint16_t len)
{
    size_t total = 4 + prv_pad4(len);

    memset(p, 0, total);
    prv_put16(p, type);
    prv_put16(p + 2, len);
    memcpy(p + 4, val, len);
    return total;
}

/* Minimal 2006 data frame from the tag to broadcast (layout in pcapng.h); returns its length
 * with FCS, or 0 for a bad address mode. */
static size_t prv_synth_mpdu(const trka_frame_t *fr, uint8_t *out)
{
    size_t n = 0;
    int i;
    uint16_t fcf = 0x0001u | 0x0040u | (2u << 10) | (1u << 12); /* data, PAN comp, dst short */

    if (fr->tag_mode == TRKA_ADDR_SHORT)
        fcf |= 2u << 14;
    else if (fr->tag_mode == TRKA_ADDR_EXT)
        fcf |= 3u << 14;
    else
        return 0;
    prv_put16(out, fcf);
    out[2] = fr->has_seq ? fr->seq : 0;
    prv_put16(out + 3, fr->has_pan ? fr->pan : 0xFFFFu);
    prv_put16(out + 5, 0xFFFFu);
    n = 7;
    if (fr->tag_mode == TRKA_ADDR_SHORT) {
        prv_put16(out + n, (uint16_t)fr->tag);
        n += 2;
    } else {
        for (i = 0; i < 8; i++)
            out[n++] = (uint8_t)(fr->tag >> (8 * i)); /* least significant octet first */
    }
    prv_put16(out + n, trka_crc16_kermit(out, n));
    return n + 2;
}

trk_status_t trkd_pcapng_packet(const trka_frame_t *fr, const uint8_t *mpdu, size_t mpdu_len, int has_fcs,
                                uint8_t *out, size_t cap, size_t *out_len)
{
    uint8_t hdr[TRKD_PCAPNG_TAP_MAX], val[8], synth[32];
    uint32_t rss_bits;
    size_t h = 4;

    if (fr == NULL || out == NULL || out_len == NULL)
        return TRK_E_ARG;
    if (mpdu == NULL) {
        mpdu_len = prv_synth_mpdu(fr, synth);
        if (mpdu_len == 0)
            return TRK_E_ARG;
        mpdu = synth;
        has_fcs = 1;
    } else if (mpdu_len > TRKD_PCAPNG_MPDU_MAX || (has_fcs && mpdu_len < 2)) {
        return TRK_E_ARG;
    }
    val[0] = has_fcs ? 1 : 0;
    h += prv_tlv(hdr + h, TLV_FCS, val, 1);
    memcpy(&rss_bits, &fr->rssi_dbm, sizeof rss_bits);
    prv_put32(val, rss_bits);
    h += prv_tlv(hdr + h, TLV_RSS, val, 4);
    if (fr->has_channel) {
        prv_put16(val, fr->channel);
        val[2] = 0; /* page 0: 2.4 GHz O-QPSK */
        h += prv_tlv(hdr + h, TLV_CHANNEL, val, 3);
    }
    if (fr->t_kind != TRKA_T_NONE && fr->t >= 0) {
        prv_put64(val, (uint64_t)fr->t * 1000u);
        h += prv_tlv(hdr + h, TLV_SOF_TS, val, 8);
    }
    if (fr->has_lqi) {
        val[0] = fr->lqi;
        h += prv_tlv(hdr + h, TLV_LQI, val, 1);
    }
    hdr[0] = 0;
    hdr[1] = 0;
    prv_put16(hdr + 2, (uint16_t)h);
    if (cap < h + mpdu_len)
        return TRK_E_NOMEM;
    memcpy(out, hdr, h);
    memcpy(out + h, mpdu, mpdu_len);
    *out_len = h + mpdu_len;
    return TRK_OK;
}

static trk_status_t prv_put_block(trkd_pcapng_t *w, const uint8_t *b, size_t n)
{
    return fwrite(b, 1, n, w->f) == n ? TRK_OK : TRK_E_IO;
}

trk_status_t trkd_pcapng_open(trkd_pcapng_t *w, FILE *f)
{
    uint8_t shb[28], idb[20];

    if (w == NULL || f == NULL)
        return TRK_E_ARG;
    w->f = f;
    w->packets = 0;
    prv_put32(shb, BT_SHB);
    prv_put32(shb + 4, sizeof shb);
    prv_put32(shb + 8, 0x1A2B3C4Du); /* byte-order magic: written LE, so the section is LE */
    prv_put16(shb + 12, 1);
    prv_put16(shb + 14, 0);
    prv_put64(shb + 16, UINT64_MAX); /* section length not known in advance */
    prv_put32(shb + 24, sizeof shb);
    prv_put32(idb, BT_IDB);
    prv_put32(idb + 4, sizeof idb);
    prv_put16(idb + 8, TRKD_PCAPNG_LINKTYPE_TAP);
    prv_put16(idb + 10, 0);
    prv_put32(idb + 12, 0); /* no snap length */
    prv_put32(idb + 16, sizeof idb);
    if (prv_put_block(w, shb, sizeof shb) != TRK_OK || prv_put_block(w, idb, sizeof idb) != TRK_OK)
        return TRK_E_IO;
    return fflush(f) == 0 ? TRK_OK : TRK_E_IO;
}

trk_status_t trkd_pcapng_write(trkd_pcapng_t *w, const trka_frame_t *fr, const uint8_t *mpdu, size_t mpdu_len,
                               int has_fcs, int64_t ts_us)
{
    uint8_t blk[28 + TRKD_PCAPNG_TAP_MAX + TRKD_PCAPNG_MPDU_MAX + 3 + 32 + 8];
    uint8_t *pkt = blk + 28;
    size_t plen, n;
    uint64_t ts = ts_us > 0 ? (uint64_t)ts_us : 0;
    trk_status_t st;

    if (w == NULL || w->f == NULL)
        return TRK_E_ARG;
    st = trkd_pcapng_packet(fr, mpdu, mpdu_len, has_fcs, pkt, TRKD_PCAPNG_TAP_MAX + TRKD_PCAPNG_MPDU_MAX,
                            &plen);
    if (st != TRK_OK)
        return st;
    n = 28 + prv_pad4(plen);
    memset(blk + 28 + plen, 0, n - 28 - plen);
    if (fr->has_ap) {
        char txt[24];
        int tl = snprintf(txt, sizeof txt, "ap=%" PRIu32, fr->ap);

        prv_put16(blk + n, 1); /* opt_comment */
        prv_put16(blk + n + 2, (uint16_t)tl);
        memset(blk + n + 4, 0, prv_pad4((size_t)tl));
        memcpy(blk + n + 4, txt, (size_t)tl);
        n += 4 + prv_pad4((size_t)tl);
        prv_put32(blk + n, 0); /* opt_endofopt */
        n += 4;
    }
    n += 4;
    prv_put32(blk, BT_EPB);
    prv_put32(blk + 4, (uint32_t)n);
    prv_put32(blk + 8, 0); /* interface 0 */
    prv_put32(blk + 12, (uint32_t)(ts >> 32));
    prv_put32(blk + 16, (uint32_t)ts);
    prv_put32(blk + 20, (uint32_t)plen);
    prv_put32(blk + 24, (uint32_t)plen);
    prv_put32(blk + n - 4, (uint32_t)n);
    if (prv_put_block(w, blk, n) != TRK_OK)
        return TRK_E_IO;
    w->packets++;
    return TRK_OK;
}

trk_status_t trkd_pcapng_write_heard(trkd_pcapng_t *w, const trka_parser_t *p, const trka_frame_t *fr,
                                     int64_t ts_us)
{
    const uint8_t *mpdu = NULL;
    size_t len = 0;
    int has_fcs = 0;

    if (p == NULL)
        return TRK_E_ARG;
    if (trka_parser_mpdu(p, &mpdu, &len, &has_fcs) != TRK_OK)
        mpdu = NULL; /* decoded fields only: synthesise */
    return trkd_pcapng_write(w, fr, mpdu, len, has_fcs, ts_us);
}
