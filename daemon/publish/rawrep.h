/**
 * @file rawrep.h
 * @brief The raw-report payload: decoded frames of one gateway, batched into one MQTT
 *        message, so a tracking trackd elsewhere can aggregate them (docs/mqtt.md, "Raw
 *        reports"). Pure logic: caller-owned buffers, no I/O, no allocation.
 *
 * A message is ASCII text, one record per line ('\n'):
 *
 *     R1 <gateway> <t0> <sent>
 *     <ap> <tag> <rss> <seq> <dt> <sniffer time>
 *     ...
 *
 * - "R1": the format and its version. A reader refuses other versions by name.
 * - gateway: the publishing trackd's id, 1..63 of [A-Za-z0-9_-].
 * - t0: base of every dt, a gateway time [us since 1970, UTC] (its first report's).
 * - sent: gateway time at which the message was sent [us since 1970]. A tracker compares it
 *   with its own clock at arrival to learn the gateway's clock offset (the delay of the
 *   broker only, not how long a report waited in its batch).
 * - ap: AP id, decimal 0..4294967295.
 * - tag: the tag address in its one text form (trka_tag_format(): "0x11f4",
 *   "0x00124b0001020304", "aa:bb:cc:dd:ee:ff").
 * - rss: dBm, shortest decimal that reads back as the same float ("-67", "-67.5").
 * - seq: 802.15.4 sequence number 0..255, or "-" when the frame has none.
 * - dt: the frame's gateway time (after the gateway's own sniffer-clock mapping) minus t0
 *   [us], a signed decimal.
 * - sniffer time: "-" (none), "d<us>" (the sniffer's own clock, us since its boot) or
 *   "u<us>" (us since 1970, candump and CSV logs).
 */
#ifndef TRKD_RAWREP_H
#define TRKD_RAWREP_H

#include <stddef.h>
#include <stdint.h>

#include "trk/status.h"

/** Gateway id length at most (without the terminator). */
#define TRKD_RAWREP_GW_MAX 63
/** One record line at most, in bytes (its newline included). */
#define TRKD_RAWREP_LINE_MAX 112
/** The header line at most, in bytes (its newline and the terminator included). */
#define TRKD_RAWREP_HEADER_MAX (3 + TRKD_RAWREP_GW_MAX + 2 * 21 + 2)

/** Sniffer time kinds (trka_time_kind_t values). */
#define TRKD_RAWREP_T_NONE 0
#define TRKD_RAWREP_T_DEVICE 1
#define TRKD_RAWREP_T_UNIX 2

/** One decoded frame as a gateway reports it. */
typedef struct trkd_rawrep {
    uint32_t ap;
    uint64_t tag;
    uint8_t tag_mode; /**< trka_addr_mode_t: 16, 48 or 64 */
    uint8_t has_seq;
    uint8_t seq;
    uint8_t t_kind; /**< TRKD_RAWREP_T_* */
    float rss_dbm;
    int64_t t_sniffer; /**< meaning by t_kind; 0 when TRKD_RAWREP_T_NONE */
    int64_t t_gw_us;   /**< gateway time [us since 1970] */
} trkd_rawrep_t;

/**
 * @brief Whether @p id is a valid gateway id (1..63 of [A-Za-z0-9_-]).
 * @return 1 or 0 (also for NULL).
 */
int trkd_rawrep_gw_ok(const char *id);

/**
 * @brief Writes a message's header line into @p buf; the records (trkd_rawrep_append())
 *        follow it in the message.
 * @param buf, cap caller buffer (TRKD_RAWREP_HEADER_MAX bytes always suffice)
 * @param gateway gateway id (trkd_rawrep_gw_ok())
 * @param t0_us   base time of the records' dt [us since 1970]
 * @param sent_us gateway time the message is sent at [us since 1970]
 * @param len     receives the header's length
 * @return TRK_OK; TRK_E_ARG (NULL, or an invalid gateway id); TRK_E_NOMEM (@p cap too small)
 */
trk_status_t trkd_rawrep_header(char *buf, size_t cap, const char *gateway, int64_t t0_us, int64_t sent_us,
                                size_t *len);

/**
 * @brief Appends one record line to the records of a message (a buffer of its own, or the
 *        message after its header).
 * @param buf, cap the buffer
 * @param len   in: the length so far; out: the new length (unchanged on error)
 * @param t0_us the base time the message's header gives
 * @param r     the record
 * @return TRK_OK; TRK_E_ARG (NULL, bad tag mode or time kind, non-finite rss);
 *         TRK_E_NOMEM when the record does not fit (the message is left as it was)
 */
trk_status_t trkd_rawrep_append(char *buf, size_t cap, size_t *len, int64_t t0_us, const trkd_rawrep_t *r);

/** A message being read (trkd_rawrep_open()). */
typedef struct trkd_rawrep_reader {
    const char *p; /**< the message */
    size_t len;
    size_t pos;    /**< byte offset of the next line */
    unsigned line; /**< 1-based number of the line last read */
    char gateway[TRKD_RAWREP_GW_MAX + 1];
    int64_t t0_us;
    int64_t sent_us; /**< when the gateway sent it, on its clock */
} trkd_rawrep_reader_t;

/**
 * @brief Reads a message's header line.
 * @param rd the reader (caller memory); @p msg must outlive it
 * @param msg, len the message (not NUL-terminated)
 * @param err, errlen receive "line 1, byte <offset>: field '<name>': <what>" on error
 * @return TRK_OK; TRK_E_ARG for NULLs; TRK_E_FORMAT (not "R1", bad gateway id, t0 or sent);
 *         TRK_E_UNSUPPORTED (an "R<n>" of another version)
 */
trk_status_t trkd_rawrep_open(trkd_rawrep_reader_t *rd, const char *msg, size_t len, char *err,
                              size_t errlen);

/**
 * @brief Reads the next record. After an error the reader is at the next line, so the
 *        caller may count the bad line and go on.
 * @param rd the reader
 * @param r  receives the record (t_gw_us = t0 + dt)
 * @param err, errlen receive "line <n>, byte <offset>: field '<name>': <what>" on error
 * @return TRK_OK; TRK_E_EMPTY at the end; TRK_E_FORMAT for a bad line; TRK_E_ARG for NULLs
 */
trk_status_t trkd_rawrep_next(trkd_rawrep_reader_t *rd, trkd_rawrep_t *r, char *err, size_t errlen);

/**
 * @brief The shard of a tag (docs/trackd.md, "Sharding"): FNV-1a 64 of the tag's text form,
 *        modulo @p count, so every gateway and tracker agree without sharing a table.
 * @param tag, tag_mode the tag
 * @param count shards (>= 1)
 * @return 0..count-1 (0 for count 0 or a bad tag mode)
 */
unsigned trkd_rawrep_shard(uint64_t tag, uint8_t tag_mode, unsigned count);

#endif /* TRKD_RAWREP_H */
