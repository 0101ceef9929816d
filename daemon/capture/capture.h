/**
 * @file capture.h
 * @brief Reader and writer of the capture format (docs/capture-format.md), host side.
 *
 * Used by trackd (replay, recording) and track-decode. Errors are reported as text in a
 * caller-supplied buffer naming "file:line: what" (no global error state).
 */
#ifndef TRKD_CAPTURE_H
#define TRKD_CAPTURE_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include "trk/status.h"
#include "trka/adapter.h"

#include "capture_types.h"

/** Name of the one source a CSV measurement log is read as (adapter csv). */
#define TRKD_CAPTURE_CSV_SOURCE "csv0"

/** Byte the line reader keeps in the unused part of buf: neither '\n' nor NUL. */
#define TRKD_CAPTURE_FILLER 0x01

typedef struct trkd_capture_reader {
    FILE *f;
    int owns_f;
    char path[512];
    unsigned long line;
    int64_t last_t_us;
    int pending;           /**< a data line was read while scanning the header */
    int unterminated;      /**< the line in buf had no newline (the last of the file) */
    int truncated;         /**< the file ends in the middle of a record (see _next()) */
    unsigned long nul_col; /**< column of a NUL byte in the line just read */
    /** The line just read. Its reader may change it up to its terminator, not beyond: the
     *  line reader (capture.c) keeps TRKD_CAPTURE_FILLER in the rest. */
    char buf[TRKD_CAPTURE_LINE_MAX + 2];
    size_t buf_used; /**< bytes of buf from 0 that may hold other than the filler */
    int buf_ready;   /**< 0 after open: buf gets the filler in full first */
    trkd_capture_header_t hdr;
    /* CSV measurement log mode (csvlog.c): the file is a t,ap,tag,rssi log, not a capture. */
    int csv;      /**< 1: each row is one record of source csv0, at the row's own t */
    int csv_head; /**< the CSV header line is in csv_headbuf, not yet returned */
    unsigned long csv_head_line;
    char csv_headbuf[TRKD_CAPTURE_LINE_MAX + 2];
    int csv_fed;              /**< buf holds a row already fed to csv_parser (csv_t is its time) */
    int64_t csv_t;            /**< t of the latest row's frame [us] */
    unsigned long csv_rows;   /**< rows returned so far */
    unsigned csv_frames;      /**< frames the latest row gave */
    trka_parser_t csv_parser; /**< the csv adapter, to read each row's t as trackd will */
} trkd_capture_reader_t;

/**
 * @brief Opens a capture (or a CSV measurement log) and reads its header.
 *
 * A file whose first line is not the capture magic is read as a CSV measurement log
 * (docs/capture-format.md "CSV logs") when its name ends in ".csv" or its first line holds a
 * comma: one source csv0 with adapter csv, each row one data record (the row's bytes and its
 * LF) stamped with the row's own t, as the csv adapter reads it (epoch, or relative seconds
 * since 1970-01-01 so a relative log replays on its own clock). Rows must not go back in time.
 * @param r      reader to initialise (caller memory)
 * @param path   file path, or "-" for stdin
 * @param err    buffer for a message "file:line: what" on error (may be NULL)
 * @param errlen size of err
 * @return TRK_OK; TRK_E_IO (cannot open), TRK_E_FORMAT (bad magic or header line),
 *         TRK_E_VERSION (other major version), TRK_E_RANGE (too many sources), TRK_E_ARG.
 */
trk_status_t trkd_capture_open(trkd_capture_reader_t *r, const char *path, char *err, size_t errlen);

/** @brief Same, on an already open stream (not closed by trkd_capture_close()). @p name is
 *  used in messages. */
trk_status_t trkd_capture_open_stream(trkd_capture_reader_t *r, FILE *f, const char *name, char *err,
                                      size_t errlen);

/**
 * @brief Reads the next record.
 * @return TRK_OK with @p rec filled; TRK_E_EMPTY at end of file, also when the file was cut
 *         in the middle of its last record: then r->truncated is set and @p err says so (a
 *         warning: every record before is good); TRK_E_FORMAT for a malformed line (bad time,
 *         unknown source, odd or bad hex, time going back, unknown event, a NUL byte),
 *         TRK_E_IO on a read error. The message names file:line.
 */
trk_status_t trkd_capture_next(trkd_capture_reader_t *r, trkd_capture_rec_t *rec, char *err, size_t errlen);

/** @brief Index of the source called @p name, or -1. */
int trkd_capture_find_source(const trkd_capture_header_t *h, const char *name);

/** @brief Closes the file if the reader opened it. Safe on a zeroed reader. */
void trkd_capture_close(trkd_capture_reader_t *r);

/** @brief Writes the header (magic line, keys, one line per source). @return TRK_OK or TRK_E_IO. */
trk_status_t trkd_capture_write_header(FILE *f, const trkd_capture_header_t *h);

/** @brief Writes @p len bytes of source @p src read at gateway time @p t_us
 *  (microseconds since epoch), split into lines of at most
 *  TRKD_CAPTURE_CHUNK bytes. @return TRK_OK, TRK_E_ARG (len 0), TRK_E_IO. */
trk_status_t trkd_capture_write_data(FILE *f, int64_t t_us, const char *src, const uint8_t *data, size_t len);

/** @brief Writes an event record ("open", "close", "error") with optional text (may be NULL).
 *  @return TRK_OK, TRK_E_ARG (unknown event), TRK_E_IO. */
trk_status_t trkd_capture_write_event(FILE *f, int64_t t_us, const char *src, const char *event,
                                      const char *text);

#endif /* TRKD_CAPTURE_H */
