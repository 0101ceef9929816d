/**
 * @file trka/tag.h
 * @brief The one text form of a tag address, and the one parser of tag addresses written by
 *        people (configs, CSV logs). Used by the csv adapter, trackd, track-decode and every
 *        output, so a tag reads the same everywhere.
 *
 * Canonical form (trka_tag_format()):
 * | mode                 | form                   | example               |
 * |----------------------|------------------------|-----------------------|
 * | TRKA_ADDR_SHORT (16) | `0x` + 4 hex digits    | `0x11f4`              |
 * | TRKA_ADDR_EXT (64)   | `0x` + 16 hex digits   | `0x0011223344556677`  |
 * | TRKA_ADDR_BLE (48)   | 6 octets with `:`      | `aa:bb:cc:dd:ee:ff`   |
 * Hex digits are lowercase, the most significant octet first.
 *
 * Accepted input (trka_tag_parse(), case-insensitive hex):
 * - `0x` + 1..4 hex digits: short; `0x` + 16 hex digits: extended;
 * - 8 octets separated by `:` or 16 hex digits without prefix: extended (EUI-64);
 * - 6 octets separated by `:` or 12 hex digits without prefix: BLE device address (MAC-48);
 * - with TRKA_TAG_LOOSE (CSV logs, which write numbers as they come): `0x` + 5..15 hex
 *   digits is extended, and any other decimal number is short when <= 65535, else extended.
 *   Without it (configs) those forms are errors: `4596` or `0x12345` is more likely a typo
 *   than a decision.
 */
#ifndef TRKA_TAG_H
#define TRKA_TAG_H

#include <stddef.h>
#include <stdint.h>

#include "trk/status.h"
#include "trka/frame.h"

#ifdef __cplusplus
extern "C" {
#endif

/** trka_tag_parse() flag: also accept the looser forms of CSV logs (decimal, 0x + 5..15). */
#define TRKA_TAG_LOOSE 1u

/** Longest canonical form with its NUL ("0x" + 16 digits, or 17 characters + NUL). */
#define TRKA_TAG_TEXT_MAX 19

/**
 * @brief Write the canonical form of a tag address.
 * @param tag the address (the low 16 / 48 bits for short / BLE addresses).
 * @param mode TRKA_ADDR_SHORT, TRKA_ADDR_EXT or TRKA_ADDR_BLE.
 * @param buf receives the NUL-terminated text.
 * @param cap its capacity; TRKA_TAG_TEXT_MAX always suffices.
 * @return TRK_OK; TRK_E_ARG for NULL or an unknown mode; TRK_E_NOMEM when cap is too small
 *         (buf then holds "" if cap > 0).
 */
trk_status_t trka_tag_format(uint64_t tag, uint8_t mode, char *buf, size_t cap);

/**
 * @brief trka_tag_format() for an id without its address mode (trk_meas_tag_t::tag_id, which
 *        keeps all 64 bits but not the mode): short when it fits 16 bits, else extended.
 * @param id the tag id.
 * @param buf receives the NUL-terminated text.
 * @param cap its capacity; TRKA_TAG_TEXT_MAX always suffices.
 * @return as trka_tag_format().
 */
trk_status_t trka_tag_format_id(uint64_t id, char *buf, size_t cap);

/**
 * @brief Parse a tag address in any accepted form (see the file comment).
 * @param s the text (need not be NUL-terminated); no blanks around it.
 * @param n its length.
 * @param flags 0 or TRKA_TAG_LOOSE.
 * @param tag receives the address.
 * @param mode receives TRKA_ADDR_SHORT, TRKA_ADDR_EXT or TRKA_ADDR_BLE.
 * @return TRK_OK; TRK_E_ARG for NULL pointers; TRK_E_FORMAT when the text is no tag address
 *         (then *tag and *mode are unchanged).
 */
trk_status_t trka_tag_parse(const char *s, size_t n, unsigned flags, uint64_t *tag, uint8_t *mode);

#ifdef __cplusplus
}
#endif
#endif /* TRKA_TAG_H */
