/**
 * @file publog.h
 * @brief How the publishers report what happens to them (client dropped, broker lost, ...).
 *
 * The publishers do not own a logger: trackd has one (levels, syslog or stderr), so each
 * publisher takes a callback and hands it finished lines. Levels are syslog's LOG_ERR ..
 * LOG_DEBUG so the daemon can pass them through unchanged.
 */
#ifndef TRKD_PUBLOG_H
#define TRKD_PUBLOG_H

/**
 * @brief Receives one log line (no trailing newline).
 * @param user the pointer given in trkd_pub_log_t.
 * @param prio syslog priority (LOG_ERR, LOG_WARNING, LOG_NOTICE, LOG_INFO, LOG_DEBUG).
 * @param msg the message; valid only during the call.
 */
typedef void (*trkd_pub_log_fn)(void *user, int prio, const char *msg);

/** A log sink. fn NULL means: say nothing. */
typedef struct trkd_pub_log {
    trkd_pub_log_fn fn;
    void *user;
} trkd_pub_log_t;

/**
 * @brief Format and hand one line to a sink (no-op when log or log->fn is NULL).
 * @param log the sink.
 * @param prio syslog priority.
 * @param fmt printf format.
 */
void trkd_pub_logf(const trkd_pub_log_t *log, int prio, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

#endif /* TRKD_PUBLOG_H */
