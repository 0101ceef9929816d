/**
 * @file mqtt_queue.h
 * @brief Internal to the MQTT publisher: the bounded queue of messages waiting for the broker.
 *
 * libmosquitto's own queue has no bound, so messages go there only while the connection
 * takes them; otherwise they wait here. A retained message replaces a queued retained message
 * of the same topic (the broker would keep only the last one anyway), so an outage costs one
 * slot per topic, not one per update. When the queue is still full the OLDEST message is
 * dropped and counted. The queued retained message of a topic is found through a hash
 * table (open addressing, linear probing), so replacing costs the same whatever queue_max.
 * Memory: about 1.3 KiB per slot (topic 256 + payload 1024 + index), allocated with calloc
 * at start, so pages are only touched as slots fill.
 */
#ifndef TRKD_MQTT_QUEUE_H
#define TRKD_MQTT_QUEUE_H

#include <stddef.h>
#include <stdint.h>

#include "trk/status.h"

#define TRKD_MQTT_TOPIC_MAX 256
#define TRKD_MQTT_PAYLOAD_MAX 1024

typedef struct trkd_mqtt_msg {
    char topic[TRKD_MQTT_TOPIC_MAX];
    char payload[TRKD_MQTT_PAYLOAD_MAX];
    size_t len;
    uint8_t retain;
    uint8_t qos;
} trkd_mqtt_msg_t;

typedef struct trkd_mqtt_queue {
    trkd_mqtt_msg_t *slots;  /**< cap slots */
    size_t cap, head, count; /**< head: index of the oldest message */
    int32_t *index;          /**< hash of queued retained topics -> slot; -1 = empty */
    size_t index_mask;       /**< index size - 1 (a power of two >= 2 cap) */
    uint64_t dropped;        /**< messages dropped because the queue was full */
    uint64_t superseded;     /**< retained messages replaced by a newer one of their topic */
} trkd_mqtt_queue_t;

/**
 * @brief Allocate the slots.
 * @param q the queue (zeroed first).
 * @param cap number of messages it holds (>= 1).
 * @return TRK_OK; TRK_E_ARG on NULL or cap 0; TRK_E_NOMEM.
 */
trk_status_t trkd_mqtt_queue_init(trkd_mqtt_queue_t *q, size_t cap);

/** @brief Bytes trkd_mqtt_queue_init() allocates for @p cap slots (for the memory check). */
size_t trkd_mqtt_queue_mem(size_t cap);

/** @brief Free the slots. @param q the queue; NULL is ignored. */
void trkd_mqtt_queue_free(trkd_mqtt_queue_t *q);

/**
 * @brief Queue a message: replace the queued one of the same topic when both are retained,
 *        else append, dropping the oldest message when full.
 * @param q the queue.
 * @param topic the topic (shorter than TRKD_MQTT_TOPIC_MAX).
 * @param payload the payload bytes.
 * @param len payload length (at most TRKD_MQTT_PAYLOAD_MAX).
 * @param qos QoS it is to be published with.
 * @param retain retain flag.
 * @return TRK_OK; TRK_E_ARG on NULL; TRK_E_RANGE when topic or payload is too long.
 */
trk_status_t trkd_mqtt_queue_push(trkd_mqtt_queue_t *q, const char *topic, const void *payload, size_t len,
                                  int qos, int retain);

/**
 * @brief The oldest message, or NULL when empty. It stays queued until trkd_mqtt_queue_pop().
 * @param q the queue.
 */
const trkd_mqtt_msg_t *trkd_mqtt_queue_front(const trkd_mqtt_queue_t *q);

/** @brief Remove the oldest message (no-op when empty). @param q the queue. */
void trkd_mqtt_queue_pop(trkd_mqtt_queue_t *q);

#endif /* TRKD_MQTT_QUEUE_H */
