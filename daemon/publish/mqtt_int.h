/* Inside the MQTT publisher: the state shared by mqtt.c (connection, queue, loop) and
 * mqtt_entity.c (the messages per entity). */
#ifndef TRKD_MQTT_INT_H
#define TRKD_MQTT_INT_H

#include <mosquitto.h>
#include <stdint.h>

#include "json.h"
#include "mqtt.h"
#include "mqtt_ha.h"
#include "mqtt_queue.h"

#define NAME_MAX_ 64
/** QoS 1 messages handed to libmosquitto and not yet acknowledged, at most: beyond this
 * they wait in our bounded queue, since libmosquitto's own queue has no bound (a broker that
 * hangs without closing the connection would otherwise grow it without limit). */
#define INFLIGHT_MAX 64
/** Queue drops and replacements are reported at most this often. */
#define QUEUE_LOG_MS 10000

_Static_assert(TRKD_MQTT_PAYLOAD_MAX >= TRKD_JSON_MAX, "a published object must fit a queue slot");

typedef struct entity {
    char name[TRKD_ENTITY_NAME_MAX];
    char obj[TRKD_ENTITY_NAME_MAX];
} entity_t;

typedef enum conn_state {
    ST_WAIT = 0,   /* no socket; next attempt at retry_at_ms */
    ST_CONNECTING, /* socket open, CONNACK not yet received */
    ST_CONNECTED
} conn_state_t;

struct trkd_mqtt {
    struct mosquitto *mosq;
    char base[96], node[NAME_MAX_], disc[96], release[32];
    char avail_topic[TRKD_MQTT_TOPIC_MAX], status_topic[TRKD_MQTT_TOPIC_MAX];
    int qos;
    unsigned kinds, backoff_min, backoff_max, backoff;
    int64_t retry_at_ms;
    conn_state_t state;
    entity_t *entities;
    size_t n_entities, max_entities;
    trkd_mqtt_queue_t queue;
    trkd_mqtt_stats_t st;
    trkd_pub_log_t log;
    int persistent;             /* clean_session false: the broker keeps our QoS 1 messages */
    int inflight[INFLIGHT_MAX]; /* message ids of unacknowledged QoS 1 messages; 0 = free */
    unsigned n_inflight;
    uint64_t dropped_logged, superseded_logged; /* queue counters at the last report */
    int64_t queue_logged_ms;
    uint32_t rng; /* backoff jitter (xorshift; quality does not matter) */
};

/* mqtt.c: publishes now (0) or fails (libmosquitto's error); with QoS 1 it is counted in
 * flight until acknowledged. */
int trkd_mqtt_publish_now_(trkd_mqtt_t *m, const char *topic, const void *payload, size_t len, int qos,
                           int retain);
/* mqtt.c: publishes now when the connection takes it and nothing waits, else queues it. */
void trkd_mqtt_send_or_queue_(trkd_mqtt_t *m, const char *topic, const char *payload, size_t len, int qos,
                              int retain);
/* mqtt_entity.c: the discovery message of every entity known so far (after a (re)connect). */
void trkd_mqtt_send_all_discovery_(trkd_mqtt_t *m);

#endif /* TRKD_MQTT_INT_H */
