/**
 * @file mqtt.h
 * @brief The MQTT publisher (libmosquitto), Home Assistant friendly. Topics: docs/mqtt.md.
 *
 * Per entity (its name with every character outside [A-Za-z0-9_-] replaced by '_', the
 * "object id"):
 *   <base>/<object id>/state       retained: the room name, or "not_home" when not in a room
 *                                  or no longer tracked (trkd_mqtt_away())
 *   <base>/<object id>/attributes  retained: the POSITION object (json.h)
 *   <base>/<object id>/tag         retained: the latest TAG object of one of its tags
 *   <base>/availability            retained: "online"; the last will sets "offline"
 *   <discovery>/device_tracker/<node id>/<object id>/config   retained discovery config
 * Discovery is sent for every known entity on each connect and whenever
 * <discovery>/status says "online" (Home Assistant restarted).
 *
 * Never blocks tracking. The client runs inside the caller's poll() loop (no thread, so no
 * locking and no callbacks arriving at odd times): trkd_mqtt_pollfds() gives the broker
 * socket, trkd_mqtt_handle() must be called after every poll() return (timeouts included)
 * and trkd_mqtt_timeout_ms() bounds the poll timeout. Connecting is non-blocking except for
 * the host name lookup (getaddrinfo): give an IP address, or a name in /etc/hosts, where a
 * DNS outage must not stall the daemon. When the broker is away, or the connection does not
 * take more data, messages wait in a bounded queue where a newer retained message replaces
 * the queued one of its topic; when it is full the oldest is dropped and counted (and
 * logged, at most every 10 s). At most 64 QoS 1 messages are handed to libmosquitto without
 * an acknowledgement, so a broker that hangs without closing the connection cannot grow
 * libmosquitto's unbounded queue. Reconnects back off exponentially from backoff_min_ms to
 * backoff_max_ms, each wait jittered.
 */
#ifndef TRKD_MQTT_H
#define TRKD_MQTT_H

#include <poll.h>
#include <stddef.h>
#include <stdint.h>

#include "position.h"
#include "publog.h"
#include "trk/status.h"

/** Bits for trkd_mqtt_cfg_t::kinds. */
#define TRKD_MQTT_KIND_RT (1u << TRKD_KIND_RT)
#define TRKD_MQTT_KIND_SMOOTHED (1u << TRKD_KIND_SMOOTHED)

typedef struct trkd_mqtt_cfg {
    const char *host;             /**< broker host; NULL = "127.0.0.1" */
    int port;                     /**< 0 = 1883, or 8883 with TLS */
    const char *client_id;        /**< NULL = "trackd-<node_id>" */
    const char *username;         /**< NULL = none */
    const char *password;         /**< NULL = none (only with username) */
    const char *ca_file;          /**< TLS: CA certificate file; TLS is on when ca_file or ca_path
                                    is set */
    const char *ca_path;          /**< TLS: directory of CA certificates */
    const char *cert_file;        /**< TLS client certificate (PEM); needs key_file */
    const char *key_file;         /**< TLS client key (PEM) */
    const char *base_topic;       /**< NULL = "trackd" */
    const char *node_id;          /**< gateway id in discovery topics and unique ids; NULL =
                                    "trackd"; [A-Za-z0-9_-] */
    const char *discovery_prefix; /**< NULL = "homeassistant"; "" = no discovery */
    int keepalive_s;              /**< 0 = 15: a dead connection is noticed within 1.5 x this */
    int persistent;               /**< 1: clean_session false with a stable client id, so the
                                    broker keeps (and libmosquitto resends) QoS 1 messages
                                    not yet acknowledged when the connection died */
    int qos;                      /**< QoS of state/attributes/tag messages, 0 or 1 (0 default);
                                    availability and discovery always use 1 */
    unsigned kinds;               /**< which position kinds are published: TRKD_MQTT_KIND_* bits;
                                    0 = RT only (Home Assistant wants the freshest room) */
    unsigned backoff_min_ms;      /**< first reconnect delay; 0 = 1000 */
    unsigned backoff_max_ms;      /**< delay cap; 0 = 15000. Each wait is jittered to [d/2, d] */
    size_t queue_max;             /**< messages held while the broker is away; 0 = 256 */
    size_t max_entities;          /**< entities remembered for discovery; 0 = 256 */
    const char *release;          /**< sw_version in discovery; NULL = this build's */
    trkd_pub_log_t log;
} trkd_mqtt_cfg_t;

typedef struct trkd_mqtt_stats {
    int connected;             /**< 1 when the broker has accepted the connection */
    uint64_t connects;         /**< accepted connections (CONNACK 0) */
    uint64_t disconnects;      /**< connections lost or refused */
    uint64_t published;        /**< messages handed to libmosquitto */
    uint64_t dropped;          /**< messages dropped from the full queue (oldest first) */
    uint64_t superseded;       /**< queued retained messages replaced by a newer one of the
                                 same topic (not lost: the broker keeps only the last) */
    size_t queued;             /**< messages waiting in the queue now */
    uint64_t discoveries;      /**< discovery config messages sent */
    size_t entities;           /**< entities known */
    uint64_t entities_refused; /**< entities not remembered because max_entities was reached
                                    (their positions are still published) */
} trkd_mqtt_stats_t;

typedef struct trkd_mqtt trkd_mqtt_t;

/**
 * @brief Create the client and start the first connection attempt (non-blocking; an
 *        unreachable broker only schedules a retry).
 * @param cfg the settings (strings are copied).
 * @param out receives the publisher.
 * @return TRK_OK; TRK_E_ARG on NULL; TRK_E_CONFIG for a bad setting (qos, port, cert_file
 *         without key_file, names with characters MQTT topics or Home Assistant ids do not
 *         allow, a TLS file libmosquitto rejects); TRK_E_UNSUPPORTED when libmosquitto lacks
 *         TLS; TRK_E_NOMEM.
 */
trk_status_t trkd_mqtt_open(const trkd_mqtt_cfg_t *cfg, trkd_mqtt_t **out);

/**
 * @brief Hand the queue to the broker and wait for the acknowledgements of QoS 1 messages
 *        (at most 0.5 s), publish "offline" on the availability topic, disconnect cleanly
 *        and free: at most about 1.5 s in all, also when the broker hangs.
 * @param m the publisher; NULL is ignored.
 */
void trkd_mqtt_close(trkd_mqtt_t *m);

/**
 * @brief Make an entity known before its first position, so that Home Assistant lists it
 *        (trackd calls this for each configured entity). Sends its discovery config when
 *        connected.
 * @param m the publisher.
 * @param entity the entity name.
 * @return TRK_OK (also when already known); TRK_E_ARG on NULL or ""; TRK_E_RANGE when
 *         max_entities are known already.
 */
trk_status_t trkd_mqtt_announce(trkd_mqtt_t *m, const char *entity);

/**
 * @brief Publish a position (state + attributes) if its kind is selected; the entity is
 *        announced first if new.
 * @param m the publisher.
 * @param p the position.
 * @return TRK_OK (also when queued, or when the kind is not selected); TRK_E_ARG on NULL or an
 *         invalid position.
 */
trk_status_t trkd_mqtt_position(trkd_mqtt_t *m, const trkd_position_t *p);

/**
 * @brief Say that an entity is no longer tracked (its tracker was dropped after the silence
 *        timeout): state "not_home" (retained), so Home Assistant does not show the last room
 *        forever. The attributes keep the last position.
 * @param m the publisher.
 * @param entity the entity name.
 * @return TRK_OK (also when queued); TRK_E_ARG on NULL, "" or an over-long name.
 */
trk_status_t trkd_mqtt_away(trkd_mqtt_t *m, const char *entity);

/**
 * @brief Publish a tag status on the entity's tag topic (not for tags of no entity).
 * @param m the publisher.
 * @param s the status.
 * @return TRK_OK (also when queued or when s->entity is ""); TRK_E_ARG on NULL or an invalid
 *         status.
 */
trk_status_t trkd_mqtt_tag(trkd_mqtt_t *m, const trkd_tag_status_t *s);

/**
 * @brief Publish a message that is not retained (raw reports, daemon/trackd/rawpub.h), through
 *        the same bounded queue as positions when the broker is away.
 * @param m the publisher.
 * @param topic full topic (shorter than TRKD_MQTT_TOPIC_MAX).
 * @param payload, len the message (at most TRKD_MQTT_PAYLOAD_MAX bytes).
 * @param qos 0 or 1.
 * @return TRK_OK (also when queued); TRK_E_ARG on NULL, a bad qos or an over-long topic or
 *         payload.
 */
trk_status_t trkd_mqtt_send(trkd_mqtt_t *m, const char *topic, const void *payload, size_t len, int qos);

/**
 * @brief The pollfd entry for the broker socket (none while disconnected).
 * @param m the publisher.
 * @param fds where to write; may be NULL when cap is 0.
 * @param cap entries available; 1 always suffices.
 * @return entries wanted (0 or 1).
 */
size_t trkd_mqtt_pollfds(const trkd_mqtt_t *m, struct pollfd *fds, size_t cap);

/**
 * @brief Longest time the caller may wait in poll() before calling trkd_mqtt_handle()
 *        (reconnect timer, keepalive).
 * @param m the publisher.
 * @return milliseconds (>= 0).
 */
int trkd_mqtt_timeout_ms(const trkd_mqtt_t *m);

/**
 * @brief Read and write the broker socket, run keepalive and the reconnect timer, send the
 *        queue. Call after every poll() return.
 * @param m the publisher.
 * @param fds the array given to poll() (may hold other modules' entries; may be NULL).
 * @param n its length.
 */
void trkd_mqtt_handle(trkd_mqtt_t *m, const struct pollfd *fds, size_t n);

/**
 * @brief Counters.
 * @param m the publisher.
 * @param st receives them.
 * @return TRK_OK; TRK_E_ARG on NULL.
 */
trk_status_t trkd_mqtt_stats(const trkd_mqtt_t *m, trkd_mqtt_stats_t *st);

/**
 * @brief The object id used for an entity in topics and discovery ids.
 * @param entity the entity name.
 * @param out receives it (same length as entity).
 * @param cap capacity of out.
 * @return TRK_OK; TRK_E_ARG on NULL or ""; TRK_E_NOMEM when cap <= strlen(entity).
 */
trk_status_t trkd_mqtt_object_id(const char *entity, char *out, size_t cap);

#endif /* TRKD_MQTT_H */
