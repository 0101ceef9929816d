/**
 * @file json.h
 * @brief The JSON objects trackd publishes (docs/output-format.md), one per line.
 *
 * gpsd's rules: every object has a "class" field; a value that is not known is omitted,
 * never null; keys are the C field names. Numbers are written with a fixed number of decimals
 * (t: 3, x/y: 2, heading: 1, cost: 2) so that the output is the same on every machine and
 * diffable against expected files. The objects contain no newline.
 */
#ifndef TRKD_JSON_H
#define TRKD_JSON_H

#include <stddef.h>
#include <stdint.h>

#include "position.h"
#include "trk/status.h"

/** Protocol version in the VERSION banner: major changes break clients, minor adds fields. */
#define TRKD_PROTO_MAJOR 1
#define TRKD_PROTO_MINOR 1

/** Every object this module writes fits in this many bytes, terminating NUL included. */
#define TRKD_JSON_MAX 1024

/** Text of the longest number trkd_json_time_text() / trkd_json_fixed_text() write, NUL included. */
#define TRKD_JSON_NUM_MAX 48

/**
 * @brief A time as JSON number text: seconds with 3 decimals, rounded to the nearest
 *        millisecond ("-1.500" for -1.5 s), the form of every "t" this module writes.
 *        For other writers of trackd's JSON (MEASUREMENT objects).
 * @param t_us time [us]
 * @param buf  receives the text; TRKD_JSON_NUM_MAX bytes suffice
 * @param cap  its size (text truncated if smaller)
 */
void trkd_json_time_text(int64_t t_us, char *buf, size_t cap);

/**
 * @brief A finite value as JSON number text with a fixed number of decimals ("-0.00" is
 *        written "0.00").
 * @param v        the value (finite)
 * @param decimals digits after the point (0..9)
 * @param buf      receives the text; TRKD_JSON_NUM_MAX bytes suffice for |v| < 1e30
 * @param cap      its size (text truncated if smaller)
 */
void trkd_json_fixed_text(double v, int decimals, char *buf, size_t cap);

/**
 * @brief {"class":"POSITION","entity":..,"t":..,"kind":"rt"|"smoothed","x":..,"y":..,
 *        "floor":..,"room":..,"heading":..,"cost":..,"n_tags":..,"n_aps":..}.
 *        room is omitted when "", x/y/heading/cost when not finite.
 * @param p the position.
 * @param buf receives the NUL-terminated object.
 * @param cap capacity of buf (TRKD_JSON_MAX always suffices).
 * @param len receives strlen(buf); may be NULL.
 * @return TRK_OK; TRK_E_ARG on NULL, an unknown kind, or entity/room not NUL-terminated
 *         within their arrays; TRK_E_NOMEM if cap is too small
 *         (buf then holds ""); TRK_E_IO if cJSON cannot allocate.
 */
trk_status_t trkd_json_position(const trkd_position_t *p, char *buf, size_t cap, size_t *len);

/**
 * @brief The banner sent to each socket client on connect:
 *        {"class":"VERSION","release":..,"proto_major":1,"proto_minor":1}.
 * @param release the program version, e.g. "0.1.0".
 * @param buf, cap, len as for trkd_json_position().
 * @return TRK_OK; TRK_E_ARG on NULL; TRK_E_NOMEM; TRK_E_IO.
 */
trk_status_t trkd_json_version(const char *release, char *buf, size_t cap, size_t *len);

/**
 * @brief {"class":"TAG","entity":..,"tag":"0x11f4","state":"reporting"|"silent"|"never_seen",
 *        "t":..,"last_seen":..}. entity is omitted when "", last_seen when never seen.
 *        A short address is written as 0x + 4 hex digits, an extended one as 0x + 16.
 * @param s the status.
 * @param buf, cap, len as for trkd_json_position().
 * @return TRK_OK; TRK_E_ARG on NULL, unknown state, a tag_mode other than 16/64, or an entity
 *         not NUL-terminated within its array;
 *         TRK_E_NOMEM; TRK_E_IO.
 */
trk_status_t trkd_json_tag(const trkd_tag_status_t *s, char *buf, size_t cap, size_t *len);

/**
 * @brief The name of a kind as it appears in JSON ("rt", "smoothed").
 * @param kind a kind.
 * @return the name; NULL for an unknown value.
 */
const char *trkd_kind_name(trkd_kind_t kind);

#endif /* TRKD_JSON_H */
