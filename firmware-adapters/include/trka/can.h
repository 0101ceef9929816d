/**
 * @file trka/can.h
 * @brief Ceiling-node reports on a CAN bus (layout: docs/can-reports.md).
 *
 * Short-tag report, classic standard frame: id = 0x480 + node (node 1..127; CANopen-style
 * function code 0x9 in id bits 10..7), DLC 5..8:
 *   [0..1] tag (16-bit, LE) [2] seq [3] RSS int8 dBm [4] LQI [5] channel (DLC >= 6, 0 unknown)
 *   [6..7] reserved (0).
 * Long-tag report, extended frame: 29-bit id = 0x15 << 23 | node (7 bits) << 16 | seq << 8 |
 * (uint8_t)RSS, DLC 8: tag (64-bit, LE). Classic CAN has no room for the LQI next to a 64-bit
 * address, so long-tag reports carry none.
 *
 * The bytes of a SocketCAN `struct can_frame` are decoded without <linux/can.h> (this code
 * builds for Cortex-M): 16 bytes, can_id u32 in host byte order (bit 31 extended frame,
 * bit 30 remote request, bit 29 error frame), dlc u8, 3 pad bytes, data[8].
 */
#ifndef TRKA_CAN_H
#define TRKA_CAN_H

#include <stddef.h>
#include <stdint.h>

#include "trk/status.h"
#include "trka/frame.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TRKA_CAN_FRAME_SIZE 16u       /**< sizeof(struct can_frame) */
#define TRKA_CAN_EFF_FLAG 0x80000000u /**< extended frame format */
#define TRKA_CAN_RTR_FLAG 0x40000000u /**< remote transmission request */
#define TRKA_CAN_ERR_FLAG 0x20000000u /**< error frame */
#define TRKA_CAN_SHORT_BASE 0x480u    /**< short-tag report id = base + node */
#define TRKA_CAN_LONG_MARK 0x15u      /**< bits 28..23 of a long-tag report id */

/** A CAN frame in portable form. */
typedef struct trka_can_msg {
    uint32_t id;     /**< 11- or 29-bit identifier, without flags */
    uint8_t ext;     /**< 1 for an extended (29-bit) id */
    uint8_t rtr;     /**< 1 for a remote request */
    uint8_t dlc;     /**< 0..8 */
    uint8_t data[8]; /**< payload */
} trka_can_msg_t;

/**
 * @brief Decode a report from a portable CAN message.
 * @param msg the message.
 * @param frame receives the frame (ap = node id, has_ap = 1; no timestamp: set t from the
 *        socket's receive time).
 * @return TRK_OK; TRK_E_ARG on NULL; TRK_E_EMPTY when the message is not a report (other
 *         traffic on the bus, remote requests); TRK_E_FORMAT for a report id with a wrong DLC
 *         or a node id of 0.
 */
trk_status_t trka_can_decode(const trka_can_msg_t *msg, trka_frame_t *frame);

/**
 * @brief Decode a report from the bytes of a SocketCAN struct can_frame.
 * @param bytes the frame as read from a CAN_RAW socket.
 * @param len number of bytes, at least TRKA_CAN_FRAME_SIZE (extra bytes are ignored).
 * @param frame receives the frame.
 * @return as trka_can_decode(); also TRK_E_ARG if len < 16; TRK_E_EMPTY for error frames;
 *         TRK_E_FORMAT if dlc > 8.
 */
trk_status_t trka_can_decode_raw(const uint8_t *bytes, size_t len, trka_frame_t *frame);

/**
 * @brief Encode a frame as a CAN report (short tags as standard frames, long tags as extended).
 * @param frame the frame; needs has_ap with ap 1..127; lqi and channel are optional.
 * @param msg receives the message.
 * @return TRK_OK; TRK_E_ARG on NULL, has_ap == 0, or bad tag_mode; TRK_E_RANGE if ap is not
 *         1..127 or the RSS is outside -128..127 dBm.
 */
trk_status_t trka_can_encode(const trka_frame_t *frame, trka_can_msg_t *msg);

/**
 * @brief Write a portable message as struct can_frame bytes (host byte order id).
 * @param msg the message.
 * @param out 16 bytes.
 * @param cap capacity of out.
 * @return TRK_OK; TRK_E_ARG on NULL or dlc > 8; TRK_E_NOMEM if cap < 16.
 */
trk_status_t trka_can_to_raw(const trka_can_msg_t *msg, uint8_t *out, size_t cap);

#ifdef __cplusplus
}
#endif
#endif /* TRKA_CAN_H */
