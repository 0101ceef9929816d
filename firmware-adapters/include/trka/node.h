/**
 * @file trka/node.h
 * @brief The project's ceiling-node report protocol: encoder for node firmware, and decoder.
 *
 * Wire format (docs/node-protocol.md has the byte-by-byte table):
 *   A5 5A | version 01 | len | node id u32 LE | channel | n | 00 00 | n x 16-byte report | CRC
 * len counts the bytes from node id to the end of the last report (8 + 16 n, n = 1..15).
 * CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, not reflected, no final xor; check value
 * "123456789" -> 0x29B1) over version .. last report, appended least significant byte first.
 *
 * The encoder (trka_node_encode(), trka_crc16_ccitt()) is in its own translation unit that
 * needs nothing but a C99 freestanding compiler (no libc call at all), so node firmware can
 * link it alone: see firmware-adapters/examples/node-m4.
 */
#ifndef TRKA_NODE_H
#define TRKA_NODE_H

#include <stddef.h>
#include <stdint.h>

#include "trk/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TRKA_NODE_SYNC0 0xA5u     /**< first sync byte */
#define TRKA_NODE_SYNC1 0x5Au     /**< second sync byte */
#define TRKA_NODE_VERSION 1u      /**< protocol version this code speaks */
#define TRKA_NODE_MAX_REPORTS 15u /**< reports per packet (len fits one byte) */
#define TRKA_NODE_REPORT_SIZE 16u /**< bytes per report */
#define TRKA_NODE_OVERHEAD 14u    /**< sync 2 + version + len + 8-byte body header + CRC 2 */
/** Bytes of a packet with n reports. */
#define TRKA_NODE_PACKET_SIZE(n) (TRKA_NODE_OVERHEAD + TRKA_NODE_REPORT_SIZE * (n))

/** Report flag bits. */
enum {
    TRKA_NODE_F_EXT = 1u << 0,  /**< tag is a 64-bit extended address (else 16-bit short) */
    TRKA_NODE_F_LQI = 1u << 1,  /**< lqi is valid */
    TRKA_NODE_F_TIME = 1u << 2, /**< t_us is valid */
    TRKA_NODE_F_SEQ = 1u << 3   /**< seq is valid */
};

/** One heard packet, as the node firmware fills it in. */
typedef struct trka_node_report {
    uint64_t tag;    /**< source address of the tag (short address in the low 16 bits) */
    uint32_t t_us;   /**< node clock in microseconds when the packet was received (wraps) */
    int8_t rssi_dbm; /**< RSS in dBm */
    uint8_t seq;     /**< 802.15.4 sequence number */
    uint8_t lqi;     /**< LQI 0..255 */
    uint8_t flags;   /**< TRKA_NODE_F_* */
} trka_node_report_t;

/**
 * @brief CRC-16/CCITT-FALSE.
 * @param crc start value: 0xFFFF for a new computation, or a previous result to continue.
 * @param data bytes (may be NULL when len is 0).
 * @param len number of bytes.
 * @return the updated CRC.
 */
uint16_t trka_crc16_ccitt(uint16_t crc, const uint8_t *data, size_t len);

/**
 * @brief Encode one packet.
 * @param node_id the node's id (the AP id in the site file).
 * @param channel the channel the node listens on, 0 if unknown.
 * @param reports n reports.
 * @param n 1 .. TRKA_NODE_MAX_REPORTS.
 * @param out buffer of at least TRKA_NODE_PACKET_SIZE(n) bytes.
 * @param cap its capacity.
 * @param out_len receives TRKA_NODE_PACKET_SIZE(n).
 * @return TRK_OK; TRK_E_ARG on NULL pointers, n == 0, or unknown flag bits; TRK_E_RANGE if
 *         n > TRKA_NODE_MAX_REPORTS, or a short tag does not fit 16 bits; TRK_E_NOMEM if cap
 *         is too small.
 */
trk_status_t trka_node_encode(uint32_t node_id, uint8_t channel, const trka_node_report_t *reports, size_t n,
                              uint8_t *out, size_t cap, size_t *out_len);

#ifdef __cplusplus
}
#endif
#endif /* TRKA_NODE_H */
