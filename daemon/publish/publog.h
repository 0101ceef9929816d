/**
 * @file publog.h
 * @brief How the publishers report what happens to them (client dropped, broker lost, ...).
 *
 * The publishers do not own a logger: trackd has one (levels, journald-aware stderr), so each
 * publisher takes a callback and hands it finished lines, with the daemon's one set of levels
 * (daemon/common/loglevel.h), which trackd passes through unchanged.
 */
#ifndef TRKD_PUBLOG_H
#define TRKD_PUBLOG_H

#include "loglevel.h"

/**
 * @brief Receives one log line (no trailing newline).
 * @param user the pointer given in trkd_pub_log_t.
 * @param level TRKD_LOG_ERROR .. TRKD_LOG_DEBUG.
 * @param msg the message; valid only during the call.
 */
typedef void (*trkd_pub_log_fn)(void *user, trkd_log_level_t level, const char *msg);

/** A log sink. fn NULL means: say nothing. */
typedef struct trkd_pub_log {
    trkd_pub_log_fn fn;
    void *user;
} trkd_pub_log_t;

/**
 * @brief Format and hand one line to a sink (no-op when log or log->fn is NULL).
 * @param log the sink.
 * @param level the line's level.
 * @param fmt printf format.
 */
void trkd_pub_logf(const trkd_pub_log_t *log, trkd_log_level_t level, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

#endif /* TRKD_PUBLOG_H */
