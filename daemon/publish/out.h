/**
 * @file out.h
 * @brief The stdout publisher: one JSON object per line, flushed per line.
 *
 * The embedded default: `trackd | consumer`. Writes are blocking, as for any pipe: a reader
 * that stops reading stops trackd once the pipe buffer is full. A reader that cannot be
 * trusted to keep up should use the socket publisher (sock.h), which drops slow clients.
 * trackd must ignore SIGPIPE so that a reader that exits gives TRK_E_IO here, not death.
 */
#ifndef TRKD_OUT_H
#define TRKD_OUT_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "trk/status.h"

/** A line publisher on a stdio stream. Plain data; zero-initialise, then set f. */
typedef struct trkd_out {
    FILE *f;          /**< the stream (stdout in trackd, a temporary file in tests) */
    uint64_t lines;   /**< lines written and flushed */
    uint64_t errors;  /**< lines that could not be written (reader gone, disk full) */
} trkd_out_t;

/**
 * @brief Write one line and flush it.
 * @param o the publisher.
 * @param line the JSON object, without newline (a newline is appended).
 * @param len its length.
 * @return TRK_OK; TRK_E_ARG on NULL; TRK_E_IO when the write or flush fails (the stream's
 *         error flag is cleared so later lines are tried again).
 */
trk_status_t trkd_out_line(trkd_out_t *o, const char *line, size_t len);

#endif /* TRKD_OUT_H */
