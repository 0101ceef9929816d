/**
 * @file trka/frame.h
 * @brief The one frame every adapter yields: who heard which tag, how loud, when.
 *
 * Field names are the project's names for these concepts; C, Python (cffi), the docs and the
 * JSON output of track-decode all use them. Absent values have their presence flag at 0 and
 * their value at 0. The struct is plain data (no pointers) so it can be copied and passed
 * through cffi as is.
 */
#ifndef TRKA_FRAME_H
#define TRKA_FRAME_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** How trka_frame_t::t is to be read. */
typedef enum trka_time_kind {
    TRKA_T_NONE = 0,   /**< no timestamp; t is 0 */
    TRKA_T_DEVICE = 1, /**< microseconds on the sniffer's / node's own clock (since its boot),
                            extended to 64 bits across 32-bit counter wraps by the parser */
    TRKA_T_UNIX = 2    /**< microseconds since 1970-01-01 UTC (candump, CSV) */
} trka_time_kind_t;

/** Address mode of trka_frame_t::tag (the values are the address sizes in bits). */
typedef enum trka_addr_mode {
    TRKA_ADDR_NONE = 0,   /**< no source address (never in a yielded frame) */
    TRKA_ADDR_SHORT = 16, /**< 16-bit short address in the low 16 bits of tag */
    TRKA_ADDR_BLE = 48,   /**< 48-bit BLE device address (MAC-48) in the low 48 bits of tag
                              (CSV logs; no 802.15.4 frame carries one) */
    TRKA_ADDR_EXT = 64    /**< 64-bit extended address (EUI-64), most significant octet first
                              when printed */
} trka_addr_mode_t;

/** One received tag packet as reported by a sniffer or ceiling node. */
typedef struct trka_frame {
    uint64_t tag;        /**< tag address (802.15.4 source address), see tag_mode */
    int64_t t;           /**< timestamp in microseconds, meaning given by t_kind */
    float rssi_dbm;      /**< received signal strength in dBm (always present) */
    uint32_t ap;         /**< id of the node that heard the packet; valid when has_ap */
    uint16_t pan;        /**< source PAN id of the MAC frame; valid when has_pan */
    uint8_t tag_mode;    /**< trka_addr_mode_t: 16, 48 or 64 */
    uint8_t seq;         /**< 802.15.4 sequence number; valid when has_seq */
    uint8_t lqi;         /**< link quality indicator 0..255; valid when has_lqi */
    uint8_t channel;     /**< 802.15.4 channel (11..26 on 2.4 GHz); valid when has_channel */
    uint8_t t_kind;      /**< trka_time_kind_t */
    uint8_t has_ap;      /**< 1 when the protocol names the node; else the daemon uses the
                            port's fixed AP id */
    uint8_t has_seq;     /**< 0 only for 2015 frames with sequence-number suppression, or CSV
                            rows without a seq column */
    uint8_t has_lqi;     /**< 1 when lqi is valid */
    uint8_t has_channel; /**< 1 when channel is valid */
    uint8_t has_pan;     /**< 1 when pan is valid */
} trka_frame_t;

#ifdef __cplusplus
}
#endif
#endif /* TRKA_FRAME_H */
