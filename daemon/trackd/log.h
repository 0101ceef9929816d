/**
 * @file log.h
 * @brief trackd's log: levels, stderr (journald-aware), and a per-source rate limiter.
 *
 * Messages go to stderr, one line each. When stderr is the systemd journal (JOURNAL_STREAM
 * is set), each line starts with the syslog priority "<N>" so journald files it at the right
 * level; otherwise lines read "trackd: <level>: <text>".
 */
#ifndef TRKD_LOG_H
#define TRKD_LOG_H

#include <stdint.h>

#include "loglevel.h"

/** @brief Sets the most verbose level written (default TRKD_LOG_INFO). */
void trkd_log_set_level(trkd_log_level_t level);

/** @brief Current level. */
trkd_log_level_t trkd_log_get_level(void);

/**
 * @brief Parses "error", "warn"/"warning", "info", "debug".
 * @param s    the name
 * @param out  receives the level
 * @return 0 on success, -1 for an unknown name.
 */
int trkd_log_parse_level(const char *s, trkd_log_level_t *out);

/** @brief Writes one line at @p level (printf format; a trailing newline is added). */
void trkd_log(trkd_log_level_t level, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/**
 * Rate limiter for repeated conditions (a port that floods garbage): at most one line per
 * period; occurrences in between are counted and summarised in the next line.
 */
typedef struct trkd_ratelimit {
    int64_t period_us;   /**< minimum time between two lines */
    int64_t last_us;     /**< time of the last line, INT64_MIN before the first */
    uint64_t suppressed; /**< occurrences not logged since the last line */
} trkd_ratelimit_t;

/** @brief Initialises @p rl with @p period_us between lines. */
void trkd_ratelimit_init(trkd_ratelimit_t *rl, int64_t period_us);

/**
 * @brief Records one occurrence at time @p now_us.
 * @return the number of occurrences the caller should report now (this one plus those
 *         suppressed since the last line), or 0 when this one is to be suppressed.
 */
uint64_t trkd_ratelimit_hit(trkd_ratelimit_t *rl, int64_t now_us);

#endif /* TRKD_LOG_H */
