/**
 * @file emit.h
 * @brief Where trackd's results go: positions through the publishers of daemon/publish
 *        (JSON lines on stdout by default, the local socket, MQTT), and, for debugging and
 *        the regression tests, the aggregator's measurements on stdout.
 */
#ifndef TRKD_EMIT_H
#define TRKD_EMIT_H

#include <poll.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include "config.h"
#include "registry.h"
#include "trk/meas.h"

struct trkd_publish;
struct trkd_position;

typedef struct trkd_emit {
    FILE *out;            /**< JSON lines stream (stdout), NULL = no stdout output */
    int measurements;     /**< also write MEASUREMENT objects */
    int rt, smoothed;     /**< kinds published */
    struct trkd_publish *pub;
    uint64_t positions;   /**< positions published */
    uint64_t meas;        /**< measurements written */
    uint64_t errors;      /**< lines that could not be written */
} trkd_emit_t;

/**
 * @brief Opens the publishers the config enables and announces the configured entities
 *        (MQTT discovery).
 * @return TRK_OK or the publisher's error (logged).
 */
trk_status_t trkd_emit_open(trkd_emit_t *em, const trkd_config_t *cfg);

/** @brief Closes the publishers (MQTT says offline). */
void trkd_emit_close(trkd_emit_t *em);

/** @brief Publishes one position (if its kind is enabled). */
void trkd_emit_position(trkd_emit_t *em, const struct trkd_position *p);

/**
 * @brief Publishes a configured tag's new state (TAG object, MQTT).
 * @param state trkd_tag_state_t value (reporting, silent, never_seen).
 */
void trkd_emit_tag(trkd_emit_t *em, const trkd_entity_t *e, unsigned slot, int state, int64_t now_us);

/**
 * @brief Writes {"class":"MEASUREMENT","entity":..,"t":..,"tags":[{"tag":..,"body":..,
 *        "aps":[[ap,rss],..]},..]} with RSS to 2 decimals, strongest AP first.
 */
void trkd_emit_meas(trkd_emit_t *em, const trkd_entity_t *e, int64_t t_us, const trk_meas_t *m);

/** @brief The publishers' poll entries (see publish.h); @return entries written. */
size_t trkd_emit_pollfds(const trkd_emit_t *em, struct pollfd *fds, size_t cap);

/** @brief Longest poll wait the publishers allow [ms], -1 for none. */
int trkd_emit_timeout_ms(const trkd_emit_t *em);

/** @brief Lets the publishers act on poll results and their timers. */
void trkd_emit_handle(trkd_emit_t *em, const struct pollfd *fds, size_t n);

#endif /* TRKD_EMIT_H */
