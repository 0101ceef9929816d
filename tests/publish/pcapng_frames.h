/* The frames both the pcapng unit test and the tshark export test write. */
#ifndef TEST_PCAPNG_FRAMES_H
#define TEST_PCAPNG_FRAMES_H

#include <stdint.h>
#include <string.h>

#include "trka/frame.h"

/* The IEEE 802.15.4 FCS (CRC-16/KERMIT) check vector: MPDU + FCS D3 7F. */
static const uint8_t k_ref_mpdu[] = {0x41, 0x88, 0x5D, 0x34, 0x12, 0xFF, 0xFF,
                                     0x01, 0x00, 0x68, 0x69, 0xD3, 0x7F};

/* Short tag, everything known, AP named: synthesised MPDU. */
static inline trka_frame_t frame_short(void)
{
    trka_frame_t f;

    memset(&f, 0, sizeof f);
    f.tag = 0x1234;
    f.tag_mode = TRKA_ADDR_SHORT;
    f.seq = 0x5D;
    f.has_seq = 1;
    f.pan = 0x1234;
    f.has_pan = 1;
    f.rssi_dbm = -67.5f;
    f.lqi = 200;
    f.has_lqi = 1;
    f.channel = 15;
    f.has_channel = 1;
    f.t = INT64_C(1765615384123456);
    f.t_kind = TRKA_T_UNIX;
    f.ap = 3;
    f.has_ap = 1;
    return f;
}

/* Extended tag, sniffer clock, no LQI/channel/PAN/AP: synthesised MPDU. */
static inline trka_frame_t frame_ext(void)
{
    trka_frame_t f;

    memset(&f, 0, sizeof f);
    f.tag = UINT64_C(0x00124b0001020304);
    f.tag_mode = TRKA_ADDR_EXT;
    f.seq = 7;
    f.has_seq = 1;
    f.rssi_dbm = -80.25f;
    f.t = 5000000;
    f.t_kind = TRKA_T_DEVICE;
    return f;
}

/* The frame a sniffer reported together with k_ref_mpdu. */
static inline trka_frame_t frame_ref(void)
{
    trka_frame_t f;

    memset(&f, 0, sizeof f);
    f.tag = 0x0001;
    f.tag_mode = TRKA_ADDR_SHORT;
    f.seq = 0x5D;
    f.has_seq = 1;
    f.rssi_dbm = -50.0f;
    f.channel = 26;
    f.has_channel = 1;
    f.lqi = 255;
    f.has_lqi = 1;
    f.ap = 70000;
    f.has_ap = 1;
    return f;
}

#endif
