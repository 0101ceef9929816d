/**
 * @file trka/encode.h
 * @brief Encoders from frames to each sniffer's bytes, with a caller-chosen MPDU.
 *
 * Each one writes exactly what that firmware would send for the packet; the decoders in
 * trka/adapter.h read it back (round trips in tests/adapters). Pass mpdu = NULL to use the
 * minimal data frame of trka_mac_build_data(). No callbacks, no varargs: callable through cffi.
 * All return TRK_OK; TRK_E_ARG on NULL pointers (mpdu may be NULL) or an mpdu longer than
 * 125 bytes; TRK_E_NOMEM when cap is too small; TRK_E_RANGE when a value does not fit the
 * format (RSS outside int8, LQI > 127 for sensniff).
 */
#ifndef TRKA_ENCODE_H
#define TRKA_ENCODE_H

#include <stddef.h>
#include <stdint.h>

#include "trk/status.h"
#include "trka/frame.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * @brief nRF Sniffer line: `received: <hex MPDU + 2 LQI bytes> power: P lqi: L time: T\r\n`.
 * @param frame rssi_dbm, lqi (0 when absent), t (0 when absent).
 * @param mpdu MPDU without FCS or NULL. @param mpdu_len its length.
 * @param out buffer. @param cap capacity. @param out_len receives the length (no NUL written).
 */
trk_status_t trka_encode_nrf(const trka_frame_t *frame, const uint8_t *mpdu, size_t mpdu_len, uint8_t *out,
                             size_t cap, size_t *out_len);

/**
 * @brief sensniff version 2 FRAME message.
 * @param frame rssi_dbm, lqi (0..127; 0 when absent).
 * @param mpdu MPDU without FCS or NULL. @param mpdu_len its length.
 * @param out buffer. @param cap capacity. @param out_len receives the length.
 */
trk_status_t trka_encode_sensniff(const trka_frame_t *frame, const uint8_t *mpdu, size_t mpdu_len,
                                  uint8_t *out, size_t cap, size_t *out_len);

/**
 * @brief Legacy sensniff `Snif` frame: "Snif", length (MPDU + 2), MPDU, RSSI, 0x80 | LQI.
 * @param frame rssi_dbm, lqi (0..127).
 * @param mpdu MPDU without FCS or NULL. @param mpdu_len its length.
 * @param out buffer. @param cap capacity. @param out_len receives the length.
 */
trk_status_t trka_encode_sensniff_legacy(const trka_frame_t *frame, const uint8_t *mpdu, size_t mpdu_len,
                                         uint8_t *out, size_t cap, size_t *out_len);

/**
 * @brief TI Packet Sniffer 2 data packet (type 0xC0) with timestamp, PHR, MPDU + its FCS
 *        (computed here), RSSI, status 0x80 (CRC OK).
 * @param frame rssi_dbm, t (device microseconds, low 48 bits).
 * @param mpdu MPDU without FCS or NULL. @param mpdu_len its length.
 * @param out buffer. @param cap capacity. @param out_len receives the length.
 */
trk_status_t trka_encode_ti(const trka_frame_t *frame, const uint8_t *mpdu, size_t mpdu_len, uint8_t *out,
                            size_t cap, size_t *out_len);

/**
 * @brief XBee RX frame: 0x81 (16-bit source) or 0x80 (64-bit), RSSI magnitude, options 0.
 * @param frame tag, tag_mode, rssi_dbm (-255..0).
 * @param payload RF data (NULL for none; it is not an MPDU here). @param payload_len length.
 * @param escaped 1 for API mode 2 escaping, 0 for mode 1.
 * @param out buffer. @param cap capacity. @param out_len receives the length.
 */
trk_status_t trka_encode_xbee(const trka_frame_t *frame, const uint8_t *payload, size_t payload_len,
                              int escaped, uint8_t *out, size_t cap, size_t *out_len);

/**
 * @brief candump log line `(sec.usec) can0 ID#DATA\n` of the CAN report for the frame.
 * @param frame needs has_ap (1..127); t is written when t_kind is not TRKA_T_NONE (a device
 *        time as a zero-based log's relative time), else 0.
 * @param out buffer. @param cap capacity. @param out_len receives the length.
 */
trk_status_t trka_encode_candump(const trka_frame_t *frame, uint8_t *out, size_t cap, size_t *out_len);

/**
 * @brief CSV data row `t,ap,tag,rssi,lqi,seq,channel\n` matching trka_csv_header() (absent
 *        optional values are empty fields; t in seconds with 6 decimals).
 * @param frame needs has_ap.
 * @param out buffer. @param cap capacity. @param out_len receives the length.
 */
trk_status_t trka_encode_csv(const trka_frame_t *frame, uint8_t *out, size_t cap, size_t *out_len);

/** @brief The CSV header line the csv encoder writes rows for. @return static string. */
const char *trka_csv_header(void);

/**
 * @brief One node-protocol packet with one report made from the frame.
 * @param frame needs has_ap; seq, lqi and t (low 32 bits) when present.
 * @param out buffer. @param cap capacity. @param out_len receives the length.
 */
trk_status_t trka_encode_node(const trka_frame_t *frame, uint8_t *out, size_t cap, size_t *out_len);

#ifdef __cplusplus
}
#endif
#endif /* TRKA_ENCODE_H */
