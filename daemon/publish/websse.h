/**
 * @file websse.h
 * @brief One Server-Sent Events client's output: a bounded buffer of whole events.
 *
 * The policy of sink.h: an event that does not fit is dropped (counted), the events already
 * buffered stay whole and in order. The HTTP server takes bytes from the front as the
 * browser's socket accepts them (trkd_websse_take()). No allocation after init.
 */
#ifndef TRKD_WEBSSE_H
#define TRKD_WEBSSE_H

#include <stddef.h>
#include <stdint.h>

#include "trk/status.h"

typedef struct trkd_websse {
    char *buf;
    size_t cap, off, len; /**< pending bytes are buf[off .. len) */
    uint64_t events;      /**< events queued */
    uint64_t dropped;     /**< events refused: the buffer was full */
} trkd_websse_t;

/**
 * @brief Allocate the buffer.
 * @param c the client (caller memory); @param cap its size [bytes].
 * @return TRK_OK; TRK_E_ARG; TRK_E_NOMEM.
 */
trk_status_t trkd_websse_init(trkd_websse_t *c, size_t cap);

/** @brief Free the buffer (NULL and a freed client are fine). */
void trkd_websse_free(trkd_websse_t *c);

/**
 * @brief Queue "data: <json>\n\n" whole, or nothing.
 * @param c the client; @param json the object (no newline); @param len its length.
 * @return TRK_OK; TRK_E_NOMEM when it was dropped (buffer full); TRK_E_ARG.
 */
trk_status_t trkd_websse_event(trkd_websse_t *c, const char *json, size_t len);

/**
 * @brief Queue raw stream text (the "retry:" line, a ":" keep-alive comment) whole, or
 *        nothing; not counted as an event.
 * @return TRK_OK; TRK_E_NOMEM when it does not fit; TRK_E_ARG.
 */
trk_status_t trkd_websse_raw(trkd_websse_t *c, const char *text, size_t len);

/**
 * @brief Move up to @p max pending bytes to @p out.
 * @return the bytes moved (0: nothing pending).
 */
size_t trkd_websse_take(trkd_websse_t *c, char *out, size_t max);

/** @brief Bytes pending. */
size_t trkd_websse_pending(const trkd_websse_t *c);

#endif /* TRKD_WEBSSE_H */
