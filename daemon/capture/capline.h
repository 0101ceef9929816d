/**
 * @file capline.h
 * @brief The capture format's lines (docs/capture-format.md) as pure functions: parse one
 *        line, or write one record's or the header's text into a caller's buffer.
 *
 * No I/O and no heap: capture.c reads and writes files with these, and the Python tools
 * (tools/trktools/capfile.py) call the same functions through cffi (libtrkd_capline.so), so
 * the two sides cannot disagree about a rule or a message.
 *
 * Parse errors are written to @p what as the bare description ("bad time '1x' (seconds with
 * up to 6 decimals)"); the reader prefixes "file:line: ".
 */
#ifndef TRKD_CAPLINE_H
#define TRKD_CAPLINE_H

#include <stddef.h>
#include <stdint.h>
#include "capture_types.h"

/** A buffer of this many bytes holds every message the parsers write to @p what. */
#define TRKD_CAPLINE_WHAT_MAX (TRKD_CAPTURE_LINE_MAX + 128)

/**
 * @brief Checks the first line ("# trk-capture <version>").
 * @param line    the line without its newline, NUL-terminated
 * @param version receives the version on TRK_OK
 * @return TRK_OK; TRK_E_FORMAT (not the magic, or an unreadable version: @p what says which);
 *         TRK_E_VERSION (another version); TRK_E_ARG for NULL.
 */
trk_status_t trkd_capline_magic(const char *line, int *version, char *what, size_t whatlen);

/** @brief Whether a first line is the capture magic at all (a CSV log is not). */
int trkd_capline_is_magic(const char *line);

/**
 * @brief Applies one header line ('#' first) to @p h: created, command, site, notes (joined
 *        with '\n', truncated at the field's size) and source lines; other "key: value" lines
 *        are left to the caller (the simulator's `entity:` lines, kept by the Python tools).
 * @param h       the header being read
 * @param line    the line without its newline; modified (key and value are NUL-terminated)
 * @param other   receives 1 when the line is "key: value" with a key @p h does not hold, else
 *                0 (may be NULL)
 * @param key_off receives the key's offset in @p line for any "key: value" line, else 0 (the
 *                fields of @p h are cut at their sizes; a caller that keeps whole values
 *                reads them here; may be NULL)
 * @param val_off the same for the value (may be NULL)
 * @return TRK_OK (also for plain comments); TRK_E_FORMAT for a bad source line (bad or missing
 *         name, duplicate name, bad key=value, adapter, ap or baud, missing adapter=);
 *         TRK_E_RANGE for more than TRKD_CAPTURE_MAX_SOURCES sources; TRK_E_ARG for NULL.
 */
trk_status_t trkd_capline_header(trkd_capture_header_t *h, char *line, int *other, size_t *key_off,
                                 size_t *val_off, char *what, size_t whatlen);

/**
 * @brief Parses a record line ("<time> <source> <hex>" or "<time> <source> !<event> [text]").
 * @param h         the header (its sources)
 * @param line      the line without its newline; modified
 * @param last_t_us the previous record's time (a record may not go back in time)
 * @param rec       receives the record (rec->line is the caller's)
 * @return TRK_OK; TRK_E_FORMAT (bad time, time going back, missing payload, undeclared source,
 *         unknown event, odd or bad hex: @p what names the column of a bad digit); TRK_E_ARG.
 */
trk_status_t trkd_capline_record(const trkd_capture_header_t *h, char *line, int64_t last_t_us,
                                 trkd_capture_rec_t *rec, char *what, size_t whatlen);

/**
 * @brief A record time: seconds since the epoch with up to 6 decimals, no sign or exponent.
 * @return TRK_OK with *t_us set; TRK_E_FORMAT; TRK_E_ARG for NULL.
 */
trk_status_t trkd_capline_time(const char *text, int64_t *t_us);

/**
 * @brief A time as the writers write it ("1700000000.000001"), NUL-terminated; 24 bytes hold
 *        any time.
 * @return TRK_OK; TRK_E_ARG (NULL, negative time); TRK_E_NOMEM.
 */
trk_status_t trkd_capline_time_text(int64_t t_us, char *buf, size_t cap);

/** @brief Index of the source called @p name in @p h, or -1. */
int trkd_capline_find_source(const trkd_capture_header_t *h, const char *name);

/**
 * @brief The header's text: the magic line, created / command / site / notes lines, then, if
 *        @p with_sources, one line per source; each line ends in '\n'.
 * @param buf  receives the text, NUL-terminated
 * @param cap  its size
 * @param len  receives the text's length without the NUL (also on TRK_E_NOMEM: the size needed
 *             is *len + 1)
 * @return TRK_OK; TRK_E_NOMEM when @p cap is too small; TRK_E_ARG for NULL.
 */
trk_status_t trkd_capline_header_text(const trkd_capture_header_t *h, int with_sources, char *buf, size_t cap,
                                      size_t *len);

/** @brief One source's header line ("# source: ..." and '\n'), as trkd_capline_header_text(). */
trk_status_t trkd_capline_source_text(const trkd_capture_source_t *s, char *buf, size_t cap, size_t *len);

/**
 * @brief One other header line ("# <key>: <value>\n", e.g. the simulator's entity lines), as
 *        trkd_capline_header_text(); the magic line is trkd_capline_header_text() of an empty
 *        header.
 * @return TRK_OK; TRK_E_ARG for NULL, an empty key or a key or value holding a newline, a key
 *         holding ": "; TRK_E_NOMEM.
 */
trk_status_t trkd_capline_field_text(const char *key, const char *value, char *buf, size_t cap, size_t *len);

/**
 * @brief A data record's text: lines of at most TRKD_CAPTURE_CHUNK bytes each, '\n' after each.
 *        Needs at most TRKD_CAPLINE_DATA_MAX(len, strlen(src)) bytes.
 * @return TRK_OK; TRK_E_ARG (NULL, len 0, negative time); TRK_E_NOMEM (as above).
 */
trk_status_t trkd_capline_data_text(int64_t t_us, const char *src, const uint8_t *data, size_t len, char *buf,
                                    size_t cap, size_t *out_len);

/** Bytes trkd_capline_data_text() needs at most: per line 20 (time) + 2 + name + 128 hex + 1. */
#define TRKD_CAPLINE_DATA_MAX(len, name_len)                                                                 \
    ((((len) + TRKD_CAPTURE_CHUNK - 1) / TRKD_CAPTURE_CHUNK) *                                               \
         (24u + (name_len) + 2u * TRKD_CAPTURE_CHUNK) +                                                      \
     1u)

/**
 * @brief An event record's text ("<time> <src> !<event>[ <text>]\n").
 * @param text may be NULL or empty
 * @return TRK_OK; TRK_E_ARG (NULL, negative time, an event other than open/close/error);
 *         TRK_E_NOMEM (as trkd_capline_header_text()).
 */
trk_status_t trkd_capline_event_text(int64_t t_us, const char *src, const char *event, const char *text,
                                     char *buf, size_t cap, size_t *out_len);

/** @brief Size of a capline type for the bindings' layout check ("header", "source", "rec"),
 *  0 for another name. */
size_t trkd_capline_abi_sizeof(const char *name);

#endif /* TRKD_CAPLINE_H */
