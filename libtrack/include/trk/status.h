/**
 * @file trk/status.h
 * @brief The one status enum of the whole project (libtrack, firmware-adapters, trackd).
 *
 * Every fallible call returns a trk_status_t. 0 is success; errors are negative.
 * TRK_E_ARG means the caller broke the contract (NULL pointer, out-of-range value);
 * the others describe the data or the environment. New codes are appended at the end so
 * numeric values stay stable across versions (they appear in logs and in Python).
 */
#ifndef TRK_STATUS_H
#define TRK_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum trk_status {
    TRK_OK = 0,             /**< success */
    TRK_E_ARG = -1,         /**< invalid argument: a caller bug (NULL, out of range, bad size) */
    TRK_E_NOMEM = -2,       /**< the caller-provided buffer is too small */
    TRK_E_RANGE = -3,       /**< a value exceeds a compile-time maximum (trk/opt.h) */
    TRK_E_FORMAT = -4,      /**< malformed input data */
    TRK_E_VERSION = -5,     /**< unsupported format version */
    TRK_E_CHECKSUM = -6,    /**< checksum / CRC mismatch */
    TRK_E_STATE = -7,       /**< call not valid in the object's current state */
    TRK_E_NOTFOUND = -8,    /**< a named item (AP, room, tag, key) does not exist */
    TRK_E_EMPTY = -9,       /**< no data: nothing to output, or no candidate survived */
    TRK_E_IO = -10,         /**< operating-system I/O error (daemon and CLIs only) */
    TRK_E_CONFIG = -11,     /**< invalid configuration (daemon and CLIs only) */
    TRK_E_UNSUPPORTED = -12 /**< valid request that this build or platform cannot serve */
} trk_status_t;

/**
 * @brief Short, stable, human-readable name of a status ("ok", "invalid argument", ...).
 * @param st any value; unknown values give "unknown status".
 * @return a static string; never NULL.
 */
const char *trk_status_str(trk_status_t st);

#ifdef __cplusplus
}
#endif
#endif /* TRK_STATUS_H */
