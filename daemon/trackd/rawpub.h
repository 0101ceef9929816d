/**
 * @file rawpub.h
 * @brief An edge gateway's raw reports (output.mqtt.raw_reports): every decoded frame with an
 *        AP id, batched into messages of the rawrep.h payload and published, not retained,
 *        on <prefix>/raw/<gateway> -- or, with shards: n, on <prefix>/raw/<gateway>/<k>
 *        where k = trkd_rawrep_shard(tag, n), so each tracker subscribes to its shard only
 *        (docs/mqtt.md, "Raw reports"; docs/trackd.md, "Several gateways").
 *
 * A message goes out when it is full (TRKD_MQTT_PAYLOAD_MAX bytes, about 25 reports) or
 * when its first report has waited batch_ms of gateway time.
 */
#ifndef TRKD_RAWPUB_H
#define TRKD_RAWPUB_H

#include <stddef.h>
#include <stdint.h>

#include "config.h"
#include "mqtt.h"
#include "mqtt_queue.h"
#include "rawrep.h"

/** The records of one message being filled; its header (with the send time) is put in front
 *  when it is sent. */
typedef struct trkd_rawpub_batch {
    char buf[TRKD_MQTT_PAYLOAD_MAX - TRKD_RAWREP_HEADER_MAX];
    size_t len;    /**< 0: no message started */
    int64_t t0_us; /**< its base time = gateway time of its first report */
} trkd_rawpub_batch_t;

typedef struct trkd_rawpub {
    int on;
    char gateway[TRKD_RAWREP_GW_MAX + 1];
    char topic[TRKD_MQTT_TOPIC_MAX]; /**< <prefix>/raw/<gateway> */
    unsigned shards;
    int64_t batch_us;
    int qos;
    trkd_rawpub_batch_t *b; /**< [shards], heap */
    uint64_t reports;       /**< reports put into messages */
    uint64_t messages;      /**< messages handed to the publisher */
    uint64_t refused;       /**< reports the codec refused (a tag mode it cannot write) */
} trkd_rawpub_t;

/**
 * @brief Sets up raw publishing from the config (off unless output.mqtt.host and
 *        output.mqtt.raw_reports.enable).
 * @return TRK_OK; TRK_E_NOMEM; TRK_E_CONFIG (a topic that does not fit)
 */
trk_status_t trkd_rawpub_init(trkd_rawpub_t *rp, const trkd_config_t *cfg);

/**
 * @brief Adds one decoded frame; sends its shard's message when full.
 * @param rp the publisher state
 * @param m  the MQTT publisher (NULL: nothing is sent)
 * @param r  the report (r->t_gw_us: the frame's gateway time)
 * @param now_us gateway clock
 */
void trkd_rawpub_add(trkd_rawpub_t *rp, trkd_mqtt_t *m, const trkd_rawrep_t *r, int64_t now_us);

/** @brief Sends every message whose first report waited batch_us by @p now_us (all of them
 *         when @p all), stamped sent at @p now_us. */
void trkd_rawpub_tick(trkd_rawpub_t *rp, trkd_mqtt_t *m, int64_t now_us, int all);

/** @brief Milliseconds until the next message is due, -1 when none waits. */
int trkd_rawpub_timeout_ms(const trkd_rawpub_t *rp, int64_t now_us);

/** @brief Frees the batches. */
void trkd_rawpub_free(trkd_rawpub_t *rp);

#endif /* TRKD_RAWPUB_H */
