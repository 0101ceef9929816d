/**
 * @file emit.h
 * @brief Where trackd's results go: positions to the publishers (stdout JSON lines by
 *        default), and, for debugging and tests, the aggregator's measurements.
 */
#ifndef TRKD_EMIT_H
#define TRKD_EMIT_H

#include <stdint.h>
#include <stdio.h>
#include "position.h"
#include "registry.h"
#include "trk/meas.h"

typedef struct trkd_emit {
    FILE *out;            /**< JSON lines stream (stdout), NULL = no stdout output */
    int measurements;     /**< also write MEASUREMENT objects */
    int rt, smoothed;     /**< kinds published */
    uint64_t positions;   /**< positions published */
    uint64_t meas;        /**< measurements written */
    uint64_t errors;      /**< lines that could not be written */
} trkd_emit_t;

/** @brief Publishes one position (if its kind is enabled). */
void trkd_emit_position(trkd_emit_t *em, const trkd_position_t *p);

/**
 * @brief Writes {"class":"MEASUREMENT","entity":..,"t":..,"tags":[{"tag":..,"body":..,
 *        "aps":[[ap,rss],..]},..]} with RSS to 2 decimals, strongest AP first.
 */
void trkd_emit_meas(trkd_emit_t *em, const trkd_entity_t *e, int64_t t_us, const trk_meas_t *m);

#endif /* TRKD_EMIT_H */
