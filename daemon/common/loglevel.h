/**
 * @file loglevel.h
 * @brief The one set of log levels of the daemon side: trackd's log (daemon/trackd/log.h),
 *        the publishers' sinks (daemon/publish/publog.h) and the learning module's
 *        (daemon/learn/relearn.h) all speak it, so a message keeps its level end to end.
 *        Header only, no code: the publishers include it without linking daemon/common.
 */
#ifndef TRKD_LOGLEVEL_H
#define TRKD_LOGLEVEL_H

typedef enum trkd_log_level {
    TRKD_LOG_ERROR = 0, /**< something did not work (an output stopped, a file not written) */
    TRKD_LOG_WARN = 1,  /**< degraded but going on (a port lost, drops, a guard that refused) */
    TRKD_LOG_INFO = 2,  /**< what an operator wants to see (opened, switched, reloaded) */
    TRKD_LOG_DEBUG = 3  /**< detail (per fit, per re-learn start) */
} trkd_log_level_t;

#endif /* TRKD_LOGLEVEL_H */
