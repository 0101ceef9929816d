/* Internal interface between the generic parser driver and the adapters. Not installed. */
#ifndef TRKA_PRV_H
#define TRKA_PRV_H

#include <stddef.h>
#include <stdint.h>

#include "trka/adapter.h"

/* What an adapter's scan found at the start of the buffer. */
typedef enum trka_scan {
    TRKA_SCAN_NEED = 0, /* a unit may start here but is incomplete: wait for more bytes */
    TRKA_SCAN_SKIP,     /* *used bytes are outside any unit */
    TRKA_SCAN_BAD,      /* a unit started here and is broken; drop *used bytes */
    TRKA_SCAN_DONE,     /* a unit of *used bytes was decoded; its frames were emitted */
    TRKA_SCAN_IGNORED   /* a valid unit of *used bytes without tag measurements */
} trka_scan_t;

/* Scan the buffered bytes. eof is 1 when no more bytes will come (text adapters then treat
 * the rest as a last line). *used must be >= 1 for every result but NEED. On BAD, *why says
 * what failed. Frames go out through trka_emit_(). */
typedef trka_scan_t (*trka_scan_fn)(trka_parser_t *p, const uint8_t *buf, size_t len, int eof, size_t *used,
                                    trk_status_t *why);

typedef trk_status_t (*trka_encode_fn)(const trka_frame_t *frame, uint8_t *out, size_t cap, size_t *out_len);

/* Bytes a host sends after opening the port (see trka_adapter_start()). */
typedef size_t (*trka_start_fn)(int channel, uint8_t *buf, size_t cap);

struct trka_adapter {
    const char *name;
    const char *description;
    trka_scan_fn scan;
    trka_encode_fn encode;
    uint32_t default_baud; /* the firmware's serial speed (native-USB sniffers ignore it) */
    int names_ap;          /* 1: every frame says which AP heard it (node, CAN, CSV) */
    trka_start_fn start;   /* NULL: nothing to send */
};

size_t trka_start_nrf_(int channel, uint8_t *buf, size_t cap);
size_t trka_start_sensniff_(int channel, uint8_t *buf, size_t cap);
size_t trka_start_ti_(int channel, uint8_t *buf, size_t cap);

void trka_emit_(trka_parser_t *p, const trka_frame_t *f);
/* Extend a device timestamp across 32-bit counter wraps (values above 32 bits pass through). */
int64_t trka_device_time_(trka_parser_t *p, uint64_t raw);
void trka_frame_clear_(trka_frame_t *f);

/* Scanners (one file each). */
trka_scan_t trka_scan_nrf_(trka_parser_t *p, const uint8_t *b, size_t n, int eof, size_t *used,
                           trk_status_t *why);
trka_scan_t trka_scan_sensniff_(trka_parser_t *p, const uint8_t *b, size_t n, int eof, size_t *used,
                                trk_status_t *why);
trka_scan_t trka_scan_ti_(trka_parser_t *p, const uint8_t *b, size_t n, int eof, size_t *used,
                          trk_status_t *why);
trka_scan_t trka_scan_xbee1_(trka_parser_t *p, const uint8_t *b, size_t n, int eof, size_t *used,
                             trk_status_t *why);
trka_scan_t trka_scan_xbee2_(trka_parser_t *p, const uint8_t *b, size_t n, int eof, size_t *used,
                             trk_status_t *why);
trka_scan_t trka_scan_node_(trka_parser_t *p, const uint8_t *b, size_t n, int eof, size_t *used,
                            trk_status_t *why);
trka_scan_t trka_scan_candump_(trka_parser_t *p, const uint8_t *b, size_t n, int eof, size_t *used,
                               trk_status_t *why);
trka_scan_t trka_scan_csv_(trka_parser_t *p, const uint8_t *b, size_t n, int eof, size_t *used,
                           trk_status_t *why);

/* Text helpers (text.c). All parse within [*i, n) and advance *i; return 0 on success. */
int trka_hexval_(uint8_t c);
/* The text line at the start of the buffer. Decisions depend only on the first
 * TRKA_LINE_MAX + 1 bytes, so any chunking of the input gives the same result.
 * Returns TRKA_LINE_OK with *len (terminator and trailing blanks removed) and *used (with the
 * terminator), TRKA_LINE_NEED, or TRKA_LINE_LONG with *used = TRKA_LINE_MAX + 1.
 * A partial line is not searched again from its start when more bytes arrive (one byte per
 * feed would otherwise cost a full rescan each time). */
enum { TRKA_LINE_OK, TRKA_LINE_NEED, TRKA_LINE_LONG };
int trka_line_(trka_parser_t *p, const uint8_t *b, size_t n, int eof, size_t *len, size_t *used);
int trka_parse_u64_(const uint8_t *s, size_t n, size_t *i, uint64_t *v);
int trka_parse_i64_(const uint8_t *s, size_t n, size_t *i, int64_t *v);
/* Decimal number with up to 6 fractional digits, as an integer in millionths. */
int trka_parse_micro_(const uint8_t *s, size_t n, size_t *i, int64_t *v);
void trka_skip_sp_(const uint8_t *s, size_t n, size_t *i);
int trka_expect_(const uint8_t *s, size_t n, size_t *i, const char *word);
/* Writers: return 0 on success, -1 when out of space. */
int trka_put_str_(uint8_t *out, size_t cap, size_t *pos, const char *s);
int trka_put_u64_(uint8_t *out, size_t cap, size_t *pos, uint64_t v);
int trka_put_i64_(uint8_t *out, size_t cap, size_t *pos, int64_t v);
int trka_put_hex_(uint8_t *out, size_t cap, size_t *pos, uint64_t v, unsigned digits, int upper);
/* Fixed-point with 6 decimals ("-12.500000"), from millionths. */
int trka_put_micro_(uint8_t *out, size_t cap, size_t *pos, int64_t v);
int trka_put_char_(uint8_t *out, size_t cap, size_t *pos, char c);

/* Encoders used by the adapter table (encode.c). */
trk_status_t trka_enc_nrf_(const trka_frame_t *f, uint8_t *out, size_t cap, size_t *len);
trk_status_t trka_enc_sensniff_(const trka_frame_t *f, uint8_t *out, size_t cap, size_t *len);
trk_status_t trka_enc_ti_(const trka_frame_t *f, uint8_t *out, size_t cap, size_t *len);
trk_status_t trka_enc_xbee1_(const trka_frame_t *f, uint8_t *out, size_t cap, size_t *len);
trk_status_t trka_enc_xbee2_(const trka_frame_t *f, uint8_t *out, size_t cap, size_t *len);

/* Decode an MPDU (len bytes without FCS; fcs_len 0 or 2 FCS bytes as heard follow it) into
 * f's tag fields and emit f, the bytes visible to trka_parser_mpdu() during the callback:
 * DONE, IGNORED when the MPDU names no source (an acknowledgement) or has a frame type the
 * MAC decoder does not know, BAD with *why set when its header is broken. */
trka_scan_t trka_emit_mpdu_(trka_parser_t *p, trka_frame_t *f, const uint8_t *mpdu, size_t len,
                            size_t fcs_len, trk_status_t *why);

/* Little-endian unsigned integer of n <= 8 bytes. */
uint64_t trka_le_(const uint8_t *b, size_t n);

#endif /* TRKA_PRV_H */
