/**
 * @file pcapng.h
 * @brief pcapng export of decoded frames, link type 283 (IEEE 802.15.4 TAP), for Wireshark.
 *
 * One section, one interface (link type 283, no snap length), one Enhanced Packet Block per
 * frame. Each packet is a TAP header followed by the MPDU:
 *   TAP header: version 0, reserved 0, length u16 LE (header + TLVs), then TLVs (type u16 LE,
 *   length u16 LE, value padded with zeros to 4 bytes):
 *     0 FCS type (u8: 0 none, 1 16-bit)    always
 *     1 RSS (float32 dBm)                  always (trka_frame_t::rssi_dbm)
 *     3 channel (u16 channel, u8 page 0)   when has_channel
 *     5 start-of-frame timestamp (u64 ns)  when t_kind is not TRKA_T_NONE and t >= 0: the
 *                                          frame's own clock (the sniffer's for TRKA_T_DEVICE)
 *     10 LQI (u8)                          when has_lqi
 * The MPDU is the one the sniffer reported when the caller has it (trkd_pcapng_write_heard():
 * nrf, sensniff and ti frames keep their frame version, type, security flags and PAN ids as
 * heard), with FCS type 1 when the sniffer gave the FCS (ti) and 0 when it gave none (nrf,
 * sensniff put radio metadata in its place). When only decoded fields are known (xbee, node
 * protocol, CAN, CSV), a minimal data frame is synthesised from the frame:
 * frame version 2006, PAN-ID compression, destination broadcast 0xFFFF, destination PAN =
 * frame->pan (0xFFFF when absent), source = frame->tag (short or extended), sequence number =
 * frame->seq (0 when absent), no payload, and a correct 16-bit FCS (CRC-16/KERMIT). This is
 * trka_mac_build_data()'s layout without its 2-byte payload: Wireshark hands any data payload
 * to its 6LoWPAN dissector, which marks "hi" malformed. The packet timestamp is the gateway time given by
 * the caller (microsecond resolution, the pcapng default). When the frame names its AP, the
 * packet carries the comment "ap=<id>" (decimal), since the TAP format has no receiver field.
 *
 * All integers are written little-endian, whatever the host (a little-endian section).
 */
#ifndef TRKD_PCAPNG_H
#define TRKD_PCAPNG_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "trk/status.h"
#include "trka/adapter.h"
#include "trka/frame.h"

#define TRKD_PCAPNG_LINKTYPE_TAP 283
/** Longest TAP header this writer produces (4 + 8 + 8 + 8 + 12 + 8). */
#define TRKD_PCAPNG_TAP_MAX 48
/** Longest MPDU (802.15.4 aMaxPhyPacketSize). */
#define TRKD_PCAPNG_MPDU_MAX 127

/** A writer on a stdio stream opened by the caller ("wb"). */
typedef struct trkd_pcapng {
    FILE *f;          /**< the stream; the caller closes it */
    uint64_t packets; /**< packets written */
} trkd_pcapng_t;

/**
 * @brief Start a file: section header and interface description.
 * @param w the writer (zeroed, then f set).
 * @param f the stream.
 * @return TRK_OK; TRK_E_ARG on NULL; TRK_E_IO when the write fails.
 */
trk_status_t trkd_pcapng_open(trkd_pcapng_t *w, FILE *f);

/**
 * @brief The packet bytes for one frame: TAP header + MPDU (+ FCS when synthesised).
 * @param fr the frame.
 * @param mpdu the MPDU as heard, or NULL to synthesise one from fr.
 * @param mpdu_len its length (ignored when mpdu is NULL); at most TRKD_PCAPNG_MPDU_MAX.
 * @param has_fcs 1 when the last 2 bytes of mpdu are the FCS (ignored when mpdu is NULL).
 * @param out receives the packet; TRKD_PCAPNG_TAP_MAX + TRKD_PCAPNG_MPDU_MAX bytes suffice.
 * @param cap capacity of out.
 * @param out_len receives the packet length.
 * @return TRK_OK; TRK_E_ARG on NULL, a bad tag_mode when synthesising, or mpdu_len above the
 *         maximum (or below 2 with has_fcs); TRK_E_NOMEM when cap is too small.
 */
trk_status_t trkd_pcapng_packet(const trka_frame_t *fr, const uint8_t *mpdu, size_t mpdu_len, int has_fcs,
                                uint8_t *out, size_t cap, size_t *out_len);

/**
 * @brief Append one frame as an Enhanced Packet Block.
 * @param w the writer.
 * @param fr the frame.
 * @param mpdu, mpdu_len, has_fcs as for trkd_pcapng_packet().
 * @param ts_us packet time [us since epoch, gateway clock].
 * @return TRK_OK; the errors of trkd_pcapng_packet(); TRK_E_IO when the write fails.
 */
trk_status_t trkd_pcapng_write(trkd_pcapng_t *w, const trka_frame_t *fr, const uint8_t *mpdu, size_t mpdu_len,
                               int has_fcs, int64_t ts_us);

/**
 * @brief trkd_pcapng_write() for a frame being delivered by @p p's frame callback: the MPDU
 *        as the sniffer reported it (trka_parser_mpdu(), with its FCS when the sniffer gave
 *        one), or the synthesised one when the adapter gives decoded fields only. Call it
 *        from the frame callback.
 * @param w the writer.
 * @param p the parser whose callback is running.
 * @param fr the frame to write (the callback's frame, possibly with the AP filled in).
 * @param ts_us packet time [us since epoch, gateway clock].
 * @return as trkd_pcapng_write(); TRK_E_ARG when p is NULL.
 */
trk_status_t trkd_pcapng_write_heard(trkd_pcapng_t *w, const trka_parser_t *p, const trka_frame_t *fr,
                                     int64_t ts_us);

#endif /* TRKD_PCAPNG_H */
