/**
 * @file config_mqtt.h
 * @brief The configuration of trackd's gateway-to-tracker path over MQTT (docs/config.md):
 *        `output.mqtt.raw_reports` (publish every decoded frame) and `sources:` entries of
 *        `type: mqtt` (track on the reports of other gateways). Parsed by config_mqttsrc.c.
 */
#ifndef TRKD_CONFIG_MQTT_H
#define TRKD_CONFIG_MQTT_H

#include <stdint.h>

/** Shards an edge can split its reports into at most. */
#define TRKD_RAWPUB_SHARDS_MAX 64

/** `output.mqtt.raw_reports`: an edge gateway's decoded frames to the broker. */
typedef struct trkd_rawpub_cfg {
    int enable;
    char gateway[64];  /**< gateway id in payloads and topics; "" = output.mqtt.node_id or "trackd" */
    unsigned batch_ms; /**< a message waits at most this long for more reports [ms] */
    unsigned shards;   /**< 1: <prefix>/raw/<gateway>; n: <prefix>/raw/<gateway>/<shard of the tag> */
    int qos;           /**< 0 or 1 */
} trkd_rawpub_cfg_t;

/** A `sources:` entry of `type: mqtt`. */
typedef struct trkd_mqttsrc_cfg {
    char host[256];  /**< broker ("127.0.0.1") */
    int port;        /**< 1883, or 8883 with cafile */
    char topic[256]; /**< subscription, wildcards allowed ("trackd/raw/#"; $share/<group>/...) */
    char username[64], password[128];
    char cafile[512];   /**< TLS when set */
    char client_id[64]; /**< "" = trackd-<source name>-<pid> */
    int qos;            /**< subscription QoS, 0 or 1 */
    int keepalive_s;
    int synced;                        /**< clock: synced (1) or map (0) */
    double silent_s;                   /**< a gateway unheard this long is logged silent */
    unsigned shard_index, shard_count; /**< keep only tags of this shard (count 1: all) */
} trkd_mqttsrc_cfg_t;

#endif /* TRKD_CONFIG_MQTT_H */
