/**
 * @file out.h
 * @brief The stdout publisher: one JSON object per line, each line handed to the
 *        descriptor at once, through a bounded non-blocking buffer (sink.h).
 *
 * The embedded default: `trackd | consumer`. A reader that stops reading no longer stops
 * trackd: lines wait in the buffer (TRKD_SINK_DEFAULT_BUF, `output.stdout_buffer`), and
 * when it is full new lines are dropped and counted (sink.h has the policy). A reader that
 * goes away (EPIPE) or a full disk stops the output with one log line. trackd must ignore
 * SIGPIPE (and SIGXFSZ) so such errors come back here instead of killing it.
 */
#ifndef TRKD_OUT_H
#define TRKD_OUT_H

#include <stddef.h>
#include <stdint.h>

#include "publog.h"
#include "sink.h"
#include "trk/status.h"

/** Longest line trkd_out_line() takes (MEASUREMENT objects exceed TRKD_JSON_MAX). */
#define TRKD_OUT_LINE_MAX 8192

/** A line publisher on a descriptor. */
typedef struct trkd_out {
    trkd_sink_t sink;
    uint64_t lines;  /**< lines accepted */
    uint64_t errors; /**< lines lost: dropped (buffer full), output stopped, too long */
} trkd_out_t;

/**
 * @brief Set up the publisher on a descriptor (stdout in trackd, a file in tests).
 * @param o the publisher.
 * @param fd the descriptor (not closed by trkd_out_close()).
 * @param cap buffer size [bytes]; 0 = TRKD_SINK_DEFAULT_BUF.
 * @param log where drops and errors are reported (may be NULL).
 * @return as trkd_sink_init().
 */
trk_status_t trkd_out_open(trkd_out_t *o, int fd, size_t cap, const trkd_pub_log_t *log);

/**
 * @brief Queue one line (a newline is appended) and write what the descriptor takes now.
 * @param o the publisher.
 * @param line the JSON object, without newline.
 * @param len its length (at most TRKD_OUT_LINE_MAX - 1).
 * @return TRK_OK; TRK_E_ARG on NULL or a line that is too long; TRK_E_NOMEM when dropped
 *         because the buffer is full; TRK_E_IO when the output has stopped.
 */
trk_status_t trkd_out_line(trkd_out_t *o, const char *line, size_t len);

/**
 * @brief Write what is pending, waiting at most @p wait_ms for the reader, and release the
 *        buffer. @param o the publisher. @param wait_ms the bound.
 */
void trkd_out_close(trkd_out_t *o, int wait_ms);

#endif /* TRKD_OUT_H */
