/**
 * @file trka/mac.h
 * @brief IEEE 802.15.4 MAC header decoder and FCS (CRC-16/KERMIT).
 *
 * Decodes the MAC header (MHR) of an MPDU far enough to name the sender: frame type, frame
 * version, addressing modes, PAN ids (with the PAN-ID compression rules of frame versions
 * 0/1 and the 2015 table for version 2), sequence number (or its suppression), and the length
 * of the auxiliary security header, which is skipped. Header IEs and the payload are not
 * interpreted. Multipurpose frames (type 5, short and long frame control) are decoded too.
 *
 * Pure functions of their arguments: no state, reentrant.
 */
#ifndef TRKA_MAC_H
#define TRKA_MAC_H

#include <stddef.h>
#include <stdint.h>

#include "trk/status.h"
#include "trka/frame.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Frame types (frame control bits 0..2). */
enum {
    TRKA_MAC_BEACON = 0,
    TRKA_MAC_DATA = 1,
    TRKA_MAC_ACK = 2,
    TRKA_MAC_CMD = 3,
    TRKA_MAC_MULTIPURPOSE = 5
};

/** Addressing modes as coded on the air (frame control bits 10..11 / 14..15). */
enum { TRKA_MAC_AM_NONE = 0, TRKA_MAC_AM_SHORT = 2, TRKA_MAC_AM_EXT = 3 };

/** A decoded MAC header. Absent fields are 0 with their has_ flag 0. */
typedef struct trka_mac_hdr {
    uint64_t dst_addr;       /**< destination address (short in the low 16 bits) */
    uint64_t src_addr;       /**< source address (short in the low 16 bits) */
    uint16_t fcf;            /**< raw frame control (1 byte for short multipurpose FCF) */
    uint16_t dst_pan;        /**< destination PAN id; valid when has_dst_pan */
    uint16_t src_pan;        /**< source PAN id as carried or implied by compression;
                                valid when has_src_pan */
    uint8_t type;            /**< TRKA_MAC_BEACON.. */
    uint8_t version;         /**< 0 (2003), 1 (2006), 2 (2015) */
    uint8_t security;        /**< security enabled bit */
    uint8_t pan_compress;    /**< PAN-ID compression bit (multipurpose: PAN-ID present bit) */
    uint8_t ie_present;      /**< IE present bit (version 2) */
    uint8_t has_seq;         /**< 0 when the sequence number is suppressed (version 2) */
    uint8_t seq;             /**< sequence number; valid when has_seq */
    uint8_t dst_mode;        /**< TRKA_MAC_AM_* */
    uint8_t src_mode;        /**< TRKA_MAC_AM_* */
    uint8_t has_dst_pan;     /**< 1 when the dst PAN id field is present */
    uint8_t has_src_pan;     /**< 1 when src_pan is known (carried, or equal to dst PAN) */
    uint8_t src_pan_carried; /**< 1 when the src PAN id field itself is present */
    uint8_t sec_len;         /**< length of the auxiliary security header (0 when none) */
    uint8_t hdr_len;         /**< bytes from the frame control up to the end of the auxiliary
                                security header (header IEs, if any, follow) */
} trka_mac_hdr_t;

/**
 * @brief Decode the MAC header at the start of an MPDU.
 * @param mpdu the MPDU (FCS may or may not follow; it is not looked at).
 * @param len bytes available at mpdu.
 * @param out receives the header; zeroed first.
 * @return TRK_OK; TRK_E_ARG if mpdu or out is NULL; TRK_E_FORMAT if the header does not fit
 *         in len bytes or uses a reserved addressing mode or security key-id combination;
 *         TRK_E_VERSION for frame version 3 (reserved); TRK_E_UNSUPPORTED for frame types 4, 6
 *         and 7 (reserved / fragment / extended), whose headers this decoder does not know.
 */
trk_status_t trka_mac_decode(const uint8_t *mpdu, size_t len, trka_mac_hdr_t *out);

/**
 * @brief Fill the tag fields of a frame (tag, tag_mode, seq, has_seq, pan, has_pan) from a
 *        decoded header.
 * @param hdr a header from trka_mac_decode().
 * @param frame receives the fields; other fields are left unchanged.
 * @return TRK_OK; TRK_E_ARG on NULL; TRK_E_EMPTY when the frame has no source address (an
 *         acknowledgement, or a frame the coordinator sent), so it names no tag.
 */
trk_status_t trka_mac_to_frame(const trka_mac_hdr_t *hdr, trka_frame_t *frame);

/**
 * @brief CRC-16/KERMIT as used for the 802.15.4 FCS: reflected polynomial 0x8408 (0x1021),
 *        init 0x0000, no final xor. Check value: "123456789" gives 0x2189.
 * @param data bytes (may be NULL when len is 0).
 * @param len number of bytes.
 * @return the CRC; sent on the air least significant byte first.
 */
uint16_t trka_crc16_kermit(const uint8_t *data, size_t len);

/**
 * @brief Check the 2-byte FCS at the end of an MPDU.
 * @param mpdu the MPDU including its FCS.
 * @param len length including the FCS.
 * @return TRK_OK; TRK_E_ARG on NULL; TRK_E_FORMAT if len < 5; TRK_E_CHECKSUM on mismatch.
 */
trk_status_t trka_mac_check_fcs(const uint8_t *mpdu, size_t len);

/**
 * @brief Build a minimal data frame that a tag would send, from a frame: version 2006,
 *        PAN-ID compression, destination broadcast 0xFFFF, source = frame->tag in its mode,
 *        PAN = frame->pan (0xFFFF when absent), sequence = frame->seq, a 2-byte payload
 *        "hi". No FCS. Used by the encoders when the caller has no MPDU of its own.
 * @param frame the frame (tag_mode must be 16 or 64).
 * @param out buffer; 30 bytes always suffice.
 * @param cap capacity of out.
 * @param out_len receives the MPDU length.
 * @return TRK_OK; TRK_E_ARG on NULL or bad tag_mode; TRK_E_NOMEM if cap is too small.
 */
trk_status_t trka_mac_build_data(const trka_frame_t *frame, uint8_t *out, size_t cap, size_t *out_len);

#ifdef __cplusplus
}
#endif
#endif /* TRKA_MAC_H */
