/* CAN report layout (trka/can.h, docs/can-reports.md) and struct can_frame bytes. */
#include <string.h>

#include "trka/can.h"

enum { PRV_NODE_MAX = 127 };

trk_status_t trka_can_decode(const trka_can_msg_t *msg, trka_frame_t *frame)
{
    uint32_t node;
    unsigned i;

    if (msg == NULL || frame == NULL) {
        return TRK_E_ARG;
    }
    if (msg->rtr) {
        return TRK_E_EMPTY;
    }
    memset(frame, 0, sizeof(*frame));
    if (!msg->ext) {
        if ((msg->id & ~(uint32_t)PRV_NODE_MAX) != TRKA_CAN_SHORT_BASE) {
            return TRK_E_EMPTY;
        }
        node = msg->id & PRV_NODE_MAX;
        if (node == 0 || msg->dlc < 5 || msg->dlc > 8) {
            return TRK_E_FORMAT;
        }
        frame->tag = (uint64_t)msg->data[0] | (uint64_t)msg->data[1] << 8;
        frame->tag_mode = TRKA_ADDR_SHORT;
        frame->seq = msg->data[2];
        frame->rssi_dbm = (float)(int8_t)msg->data[3];
        frame->lqi = msg->data[4];
        frame->has_lqi = 1;
        if (msg->dlc >= 6 && msg->data[5] != 0 && msg->data[5] <= 26) {
            frame->channel = msg->data[5];
            frame->has_channel = 1;
        }
    } else {
        if ((msg->id >> 23) != TRKA_CAN_LONG_MARK) {
            return TRK_E_EMPTY;
        }
        node = (msg->id >> 16) & PRV_NODE_MAX;
        if (node == 0 || msg->dlc != 8) {
            return TRK_E_FORMAT;
        }
        for (i = 0; i < 8; i++) {
            frame->tag |= (uint64_t)msg->data[i] << (8u * i);
        }
        frame->tag_mode = TRKA_ADDR_EXT;
        frame->seq = (uint8_t)(msg->id >> 8);
        frame->rssi_dbm = (float)(int8_t)(uint8_t)msg->id;
    }
    frame->has_seq = 1;
    frame->ap = node;
    frame->has_ap = 1;
    return TRK_OK;
}

trk_status_t trka_can_decode_raw(const uint8_t *bytes, size_t len, trka_frame_t *frame)
{
    trka_can_msg_t m;
    uint32_t id;

    if (bytes == NULL || frame == NULL || len < TRKA_CAN_FRAME_SIZE) {
        return TRK_E_ARG;
    }
    memcpy(&id, bytes, sizeof(id)); /* host byte order, as the kernel writes it */
    if (id & TRKA_CAN_ERR_FLAG) {
        return TRK_E_EMPTY;
    }
    if (bytes[4] > 8) {
        return TRK_E_FORMAT;
    }
    memset(&m, 0, sizeof(m));
    m.ext = (uint8_t)((id & TRKA_CAN_EFF_FLAG) != 0);
    m.rtr = (uint8_t)((id & TRKA_CAN_RTR_FLAG) != 0);
    m.id = id & (m.ext ? 0x1FFFFFFFu : 0x7FFu);
    m.dlc = bytes[4];
    memcpy(m.data, bytes + 8, 8);
    return trka_can_decode(&m, frame);
}

trk_status_t trka_can_encode(const trka_frame_t *frame, trka_can_msg_t *msg)
{
    float r;
    int8_t rssi;
    unsigned i;

    if (frame == NULL || msg == NULL || !frame->has_ap) {
        return TRK_E_ARG;
    }
    if (frame->tag_mode != TRKA_ADDR_SHORT && frame->tag_mode != TRKA_ADDR_EXT) {
        return TRK_E_ARG;
    }
    if (frame->ap == 0 || frame->ap > PRV_NODE_MAX) {
        return TRK_E_RANGE;
    }
    r = frame->rssi_dbm;
    if (!(r >= -128.0f && r <= 127.0f)) {
        return TRK_E_RANGE;
    }
    rssi = (int8_t)(r < 0 ? r - 0.5f : r + 0.5f);
    memset(msg, 0, sizeof(*msg));
    if (frame->tag_mode == TRKA_ADDR_SHORT) {
        if (frame->tag > 0xFFFFu) {
            return TRK_E_RANGE;
        }
        msg->id = TRKA_CAN_SHORT_BASE + frame->ap;
        msg->data[0] = (uint8_t)frame->tag;
        msg->data[1] = (uint8_t)(frame->tag >> 8);
        msg->data[2] = frame->seq;
        msg->data[3] = (uint8_t)rssi;
        msg->data[4] = frame->has_lqi ? frame->lqi : 0;
        msg->dlc = 5;
        if (frame->has_channel) {
            msg->data[5] = frame->channel;
            msg->dlc = 6;
        }
    } else {
        msg->ext = 1;
        msg->id =
            (uint32_t)TRKA_CAN_LONG_MARK << 23 | frame->ap << 16 | (uint32_t)frame->seq << 8 | (uint8_t)rssi;
        for (i = 0; i < 8; i++) {
            msg->data[i] = (uint8_t)(frame->tag >> (8u * i));
        }
        msg->dlc = 8;
    }
    return TRK_OK;
}

trk_status_t trka_can_to_raw(const trka_can_msg_t *msg, uint8_t *out, size_t cap)
{
    uint32_t id;

    if (msg == NULL || out == NULL || msg->dlc > 8) {
        return TRK_E_ARG;
    }
    if (cap < TRKA_CAN_FRAME_SIZE) {
        return TRK_E_NOMEM;
    }
    id = msg->id | (msg->ext ? TRKA_CAN_EFF_FLAG : 0u) | (msg->rtr ? TRKA_CAN_RTR_FLAG : 0u);
    memset(out, 0, TRKA_CAN_FRAME_SIZE);
    memcpy(out, &id, sizeof(id));
    out[4] = msg->dlc;
    memcpy(out + 8, msg->data, 8);
    return TRK_OK;
}
