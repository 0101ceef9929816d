/**
 * @file trka/adapter.h
 * @brief Streaming parsers for sniffer and ceiling-node protocols, behind one interface.
 *
 * An adapter is a constant descriptor found by name (see trka_adapter_find()):
 *
 * | name       | input                                                                 |
 * |------------|-----------------------------------------------------------------------|
 * | `nrf`      | nRF Sniffer for 802.15.4 text lines (`received: <hex> power: ..`)     |
 * | `sensniff` | sensniff frames, version 2 (`C1 1F FE 72 02`) and legacy (length byte) |
 * | `ti`       | TI SmartRF Packet Sniffer 2 serial packets (`40 53` .. `40 45`)        |
 * | `xbee`     | XBee 802.15.4 API frames 0x80..0x83, API mode 1 (unescaped)            |
 * | `xbee2`    | the same in API mode 2 (escaped with 0x7D)                             |
 * | `node`     | the project's ceiling-node report protocol (docs/node-protocol.md)     |
 * | `candump`  | candump log lines `(sec.usec) can0 ID#DATA` (docs/can-reports.md)      |
 * | `csv`      | measurement log CSV `t,ap,tag,rssi[,lqi,seq,channel]` with a header     |
 *
 * A parser (trka_parser_t) lives in caller memory; trka_parser_feed() takes any chunk size and
 * calls the frame callback once per decoded frame, in stream order. After garbage or a broken
 * packet it resynchronises on the next sync pattern / line.
 *
 * Counters: frames_good (frames delivered), frames_bad (packets that started like a packet
 * but failed a check: checksum, length, terminator, field syntax; a packet cut by garbage
 * counts here), frames_ignored (valid packets that carry no tag measurement: sniffer status
 * replies, acknowledgements without a source address, CAN traffic that is not a report),
 * bytes_skipped (bytes outside any packet: garbage, shell echo, comment lines, and the bytes
 * of a bad packet after its first byte, which are rescanned).
 *
 * Thread safety: a parser is used by one thread at a time; descriptors are immutable.
 */
#ifndef TRKA_ADAPTER_H
#define TRKA_ADAPTER_H

#include <stddef.h>
#include <stdint.h>

#include "trk/status.h"
#include "trka/frame.h"
#include "trka/opt.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Size of the text of trka_parser_error_detail(), NUL included. */
#define TRKA_DETAIL_MAX 64

/** Most frames one packet can yield (a node packet carries up to 15 reports). */
#define TRKA_MAX_FRAMES_PER_PACKET 15

/** Parser options (bit flags for trka_parser_set_options()). */
enum {
    /** Do not verify the 802.15.4 FCS delivered by the `ti` firmware (for builds that do not
        deliver a valid one); the firmware's CRC-OK status bit is still required. */
    TRKA_OPT_NO_FCS = 1u << 0,
    /** Accept frames the radio flagged with a failed CRC (ti, legacy sensniff) instead of
        counting them bad. */
    TRKA_OPT_KEEP_BAD_CRC = 1u << 1
};

/** Counters of one parser (monotonic since init). */
typedef struct trka_counters {
    uint64_t frames_good;    /**< frames delivered to the callback / pull buffer */
    uint64_t frames_bad;     /**< broken packets / lines */
    uint64_t frames_ignored; /**< valid packets without a tag measurement */
    uint64_t bytes_skipped;  /**< bytes outside any packet */
} trka_counters_t;

/** A receiver (AP) name and the numeric id it stands for (site JSON `aps[].name`). */
typedef struct trka_ap_name {
    const char *name; /**< NUL-terminated, compared byte for byte */
    uint32_t id;      /**< the AP's numeric id (trka_frame_t::ap) */
} trka_ap_name_t;

/** Opaque adapter descriptor (constant table entry). */
typedef struct trka_adapter trka_adapter_t;

/**
 * @brief Frame callback.
 * @param user the pointer given to trka_parser_init().
 * @param frame the decoded frame; valid only during the call.
 */
typedef void (*trka_frame_fn)(void *user, const trka_frame_t *frame);

/**
 * @brief Error callback, called once per bad packet (optional).
 * @param user the pointer given to trka_parser_init().
 * @param offset stream offset (bytes fed since init) of the first byte of the bad packet.
 * @param why TRK_E_FORMAT, TRK_E_CHECKSUM, TRK_E_VERSION, TRK_E_RANGE or TRK_E_UNSUPPORTED.
 */
typedef void (*trka_error_fn)(void *user, uint64_t offset, trk_status_t why);

/** Parser handle: caller-allocated; fields under priv are private. */
typedef struct trka_parser {
    const trka_adapter_t *adapter;           /**< the adapter this parser runs */
    trka_counters_t counters;                /**< read with trka_parser_counters() */
    uint64_t offset;                         /**< bytes fed since init */
    trk_status_t last_error;                 /**< why the latest bad packet was bad (TRK_OK if none) */
    uint64_t last_error_offset;              /**< stream offset of the latest bad packet */
    char last_error_detail[TRKA_DETAIL_MAX]; /**< trka_parser_error_detail() */
    struct {
        trka_frame_fn on_frame;
        trka_error_fn on_error;
        void *user;
        trka_frame_t *pull_out;
        size_t pull_cap;
        size_t pull_n;
        size_t len;          /* bytes in buf */
        size_t line_scanned; /* bytes of a partial line already known to hold no '\n' */
        uint32_t options;
        const trka_ap_name_t *ap_names; /* caller's table for named APs (csv), may be NULL */
        size_t n_ap_names;
        uint8_t channel;     /* current channel, valid when has_channel */
        uint8_t has_channel; /* 0: unknown (channel 0, 868.3 MHz, is a real one) */
        uint8_t csv_ncols;   /* 0 until the header (or first row) fixed the columns */
        uint8_t csv_col[TRKA_CSV_MAX_COLS];
        uint32_t t_last; /* last raw 32-bit device timestamp */
        uint64_t t_high; /* added to raw device timestamps (counter wraps) */
        uint8_t t_seen;
        uint8_t mpdu_len;             /* bytes at mpdu during a frame callback, 0 = none */
        uint8_t mpdu_fcs;             /* 1 when the last 2 of them are the FCS as heard */
        const uint8_t *mpdu;          /* the MPDU being emitted (in buf or on the scanner's stack) */
        char detail[TRKA_DETAIL_MAX]; /* what the unit being scanned got wrong, "" if unknown */
        uint8_t buf[TRKA_BUF_SIZE];
    } priv;
} trka_parser_t;

/**
 * @brief Find an adapter by name.
 * @param name one of the names in the table above (case-sensitive); NULL allowed.
 * @return the descriptor, or NULL if unknown.
 */
const trka_adapter_t *trka_adapter_find(const char *name);

/** @brief Number of adapters (for listing). @return the count. */
size_t trka_adapter_count(void);

/**
 * @brief Adapter by index.
 * @param i 0 .. trka_adapter_count()-1.
 * @return the descriptor, or NULL when i is out of range.
 */
const trka_adapter_t *trka_adapter_at(size_t i);

/** @brief Name of an adapter. @param a descriptor (NULL gives ""). @return static string. */
const char *trka_adapter_name(const trka_adapter_t *a);

/** @brief One-line description. @param a descriptor (NULL gives ""). @return static string. */
const char *trka_adapter_description(const trka_adapter_t *a);

/** Bytes trka_adapter_start() writes at most. */
#define TRKA_START_MAX 64

/**
 * @brief The serial speed the sniffer's firmware talks at, for a port configured without one.
 * @param a descriptor (NULL gives 115200)
 * @return baud (native-USB sniffers ignore it)
 */
uint32_t trka_adapter_default_baud(const trka_adapter_t *a);

/**
 * @brief Whether every frame of this protocol says which AP heard it (the node protocol, CAN
 *        reports, CSV logs); sniffer protocols report only what they heard, so a host must give
 *        their port's AP id.
 * @param a descriptor (NULL gives 0)
 * @return 1 or 0
 */
int trka_adapter_names_ap(const trka_adapter_t *a);

/**
 * @brief What a host sends after opening the port: the nRF shell's channel and receive
 *        commands, sensniff's set-channel command, the TI sniffer's start command.
 * @param a descriptor; @param channel 802.15.4 channel 11..26, or 0 to leave the sniffer's
 * @param buf receives the bytes; @param cap its size (TRKA_START_MAX is always enough)
 * @return bytes written; 0 when there is nothing to send, @p cap is short, or @p a or @p buf is NULL
 */
size_t trka_adapter_start(const trka_adapter_t *a, int channel, uint8_t *buf, size_t cap);

/**
 * @brief sizeof(trka_parser_t) of this build, for callers that treat the handle as opaque
 *        bytes (cffi in ABI mode); the size follows TRKA_BUF_SIZE and friends.
 * @return the size in bytes.
 */
size_t trka_parser_size(void);

/**
 * @brief Initialise a parser in caller memory (trka_parser_size() bytes, aligned for uint64_t).
 * @param p the handle.
 * @param a the adapter.
 * @param on_frame frame callback; may be NULL when only trka_parser_pull() is used.
 * @param user passed to the callbacks.
 * @return TRK_OK; TRK_E_ARG if p or a is NULL.
 */
trk_status_t trka_parser_init(trka_parser_t *p, const trka_adapter_t *a, trka_frame_fn on_frame, void *user);

/**
 * @brief Set the error callback (optional, NULL to remove).
 * @param p the handle.
 * @param on_error called once per bad packet with its stream offset.
 * @return TRK_OK; TRK_E_ARG if p is NULL.
 */
trk_status_t trka_parser_set_error_fn(trka_parser_t *p, trka_error_fn on_error);

/**
 * @brief Set option flags (TRKA_OPT_*).
 * @param p the handle.
 * @param options bitwise or of TRKA_OPT_* values; unknown bits are rejected.
 * @return TRK_OK; TRK_E_ARG if p is NULL or options has unknown bits.
 */
trk_status_t trka_parser_set_options(trka_parser_t *p, uint32_t options);

/**
 * @brief Give the names that AP fields may use instead of numbers (csv: an `ap` value that is
 *        not a number is looked up here; an unknown name makes the row bad, naming it).
 * @param p the handle.
 * @param names the table; it stays in the caller's memory and must outlive the parsing (the
 *        parser keeps the pointer); NULL with n 0 removes it.
 * @param n its entries.
 * @return TRK_OK; TRK_E_ARG if p is NULL, or names is NULL with n > 0.
 */
trk_status_t trka_parser_set_ap_names(trka_parser_t *p, const trka_ap_name_t *names, size_t n);

/**
 * @brief Set the channel the sniffer listens on, for adapters whose frames do not say it
 *        (nrf, xbee, csv without a channel column). sensniff and ti update it themselves from
 *        their channel messages.
 * @param p the handle.
 * @param channel 11..26 (2.4 GHz), 0..10 (sub-GHz pages), or 0 to mark it unknown.
 * @return TRK_OK; TRK_E_ARG if p is NULL or channel > 26.
 */
trk_status_t trka_parser_set_channel(trka_parser_t *p, uint8_t channel);

/**
 * @brief Feed bytes; decoded frames go to the frame callback before this returns.
 * @param p the handle.
 * @param data bytes (may be NULL when len is 0).
 * @param len any length.
 * @return TRK_OK (bad packets are counted, not returned); TRK_E_ARG if p is NULL, or data is
 *         NULL with len > 0; TRK_E_STATE if no frame callback was given.
 */
trk_status_t trka_parser_feed(trka_parser_t *p, const uint8_t *data, size_t len);

/**
 * @brief Pull variant of feed for callers without callbacks (Python through cffi).
 *
 * Consumes input until out cannot take the frames of another packet, then stops. Call again
 * with the rest of the input; at the end call with len 0 until *n_out is 0 to drain packets
 * already buffered.
 * @param p the handle.
 * @param data bytes (may be NULL when len is 0).
 * @param len bytes available.
 * @param consumed receives how many of them were taken (they are buffered or decoded).
 * @param out frame array.
 * @param cap its capacity, at least TRKA_MAX_FRAMES_PER_PACKET.
 * @param n_out receives the number of frames written.
 * @return TRK_OK; TRK_E_ARG on NULL pointers (data may be NULL when len is 0) or
 *         cap < TRKA_MAX_FRAMES_PER_PACKET.
 */
trk_status_t trka_parser_pull(trka_parser_t *p, const uint8_t *data, size_t len, size_t *consumed,
                              trka_frame_t *out, size_t cap, size_t *n_out);

/**
 * @brief trka_parser_finish() for pull users: decodes a last unterminated text line into out.
 * @param p the handle.
 * @param out frame array.
 * @param cap its capacity, at least TRKA_MAX_FRAMES_PER_PACKET.
 * @param n_out receives the number of frames written; call again until it is 0.
 * @return TRK_OK; TRK_E_ARG on NULL pointers or cap < TRKA_MAX_FRAMES_PER_PACKET.
 */
trk_status_t trka_parser_pull_finish(trka_parser_t *p, trka_frame_t *out, size_t cap, size_t *n_out);

/**
 * @brief Signal the end of the stream: a last text line without a terminator is decoded;
 *        an incomplete binary packet counts as bad (packets inside its bytes are still
 *        found). The parser can then be fed again (a new stream).
 * @param p the handle.
 * @return TRK_OK; TRK_E_ARG if p is NULL; TRK_E_STATE if no frame callback was given.
 */
trk_status_t trka_parser_finish(trka_parser_t *p);

/**
 * @brief What the latest bad packet got wrong, in words, where the adapter can say more than
 *        its status: the csv adapter names the column and the value (`column 3 (tag): 'zz'`).
 *        Set before the error callback runs; kept until the next bad packet.
 * @param p the handle.
 * @return a NUL-terminated text of at most TRKA_DETAIL_MAX - 1 bytes; "" when there is
 *         nothing to add (or p is NULL).
 */
const char *trka_parser_error_detail(const trka_parser_t *p);

/**
 * @brief The MPDU of the frame being delivered, as the sniffer reported it, for exports that
 *        must show the frame as heard (pcapng). Call it from the frame callback only.
 *
 * Sniffer adapters that carry the captured frame (nrf, sensniff, ti) give it; adapters that
 * carry decoded fields only (xbee, node, candump, csv) do not. ti gives the MPDU with its FCS
 * as received; nrf and sensniff give it without FCS (the 2 bytes in its place are radio
 * metadata, not an FCS: the Nordic host drops them, sensniff puts RSSI and LQI there).
 * @param p the handle.
 * @param mpdu receives a pointer to the bytes, valid until the callback returns.
 * @param len receives their number (1..127), the FCS included when *has_fcs is 1.
 * @param has_fcs receives 1 when the last 2 bytes are the 802.15.4 FCS as the sniffer gave it
 *        (not checked here: with TRKA_OPT_NO_FCS it may be wrong), else 0.
 * @return TRK_OK; TRK_E_EMPTY outside a frame callback, in pull mode, or when the adapter
 *         gives decoded fields only; TRK_E_ARG on NULL pointers.
 */
trk_status_t trka_parser_mpdu(const trka_parser_t *p, const uint8_t **mpdu, size_t *len, int *has_fcs);

/**
 * @brief Read the counters.
 * @param p the handle.
 * @param out receives a copy.
 * @return TRK_OK; TRK_E_ARG on NULL.
 */
trk_status_t trka_parser_counters(const trka_parser_t *p, trka_counters_t *out);

/**
 * @brief Whether a stream looks like the input of another adapter: bytes were fed, every one
 *        of them was skipped, and nothing (good, bad or ignored) was recognised. Tools say so
 *        and fail instead of printing an empty result.
 * @param p the handle, after trka_parser_finish().
 * @return 1 when so, 0 otherwise (also for NULL or an empty stream).
 */
int trka_parser_wrong_adapter(const trka_parser_t *p);

/**
 * @brief Encode one frame in an adapter's wire format (what that sniffer / node would send for
 *        it), for tests, sample captures and the Python simulator. Sniffer formats carry a
 *        synthesized MPDU (trka_mac_build_data()); see trka/encode.h for encoders taking your
 *        own MPDU.
 * @param a the adapter.
 * @param frame the frame; fields the format cannot carry are dropped.
 * @param out output buffer; TRKA_BUF_SIZE bytes always suffice.
 * @param cap its capacity.
 * @param out_len receives the number of bytes written.
 * @return TRK_OK; TRK_E_ARG on NULL or a frame the format cannot express (for example a 64-bit
 *         tag in a candump standard-id report is fine, but has_ap = 0 in `node` is not);
 *         TRK_E_NOMEM when cap is too small; TRK_E_RANGE when a value does not fit the format.
 */
trk_status_t trka_encode(const trka_adapter_t *a, const trka_frame_t *frame, uint8_t *out, size_t cap,
                         size_t *out_len);

#ifdef __cplusplus
}
#endif
#endif /* TRKA_ADAPTER_H */
