/* MQTT publisher, internal: Home Assistant's naming and its device_tracker discovery
 * message (docs/mqtt.md), as pure functions of the publisher's settings. */
#ifndef TRKD_MQTT_HA_H
#define TRKD_MQTT_HA_H

#include <stddef.h>
#include "trk/status.h"

/** The publisher's names a discovery message refers to. */
typedef struct trkd_mqtt_ha {
    const char *base;        /**< base topic of the states and attributes */
    const char *node;        /**< node id (a clean id) */
    const char *disc;        /**< discovery prefix ("homeassistant") */
    const char *release;     /**< trackd's version */
    const char *avail_topic; /**< the availability topic */
} trkd_mqtt_ha_t;

/** 1 if @p s is already an object id (trkd_mqtt_object_id() leaves it unchanged). */
int trkd_mqtt_clean_id(const char *s);

/** 1 if @p s fits @p cap and holds no MQTT wildcard ('/' levels are fine). */
int trkd_mqtt_clean_prefix(const char *s, size_t cap);

/**
 * @brief The retained discovery message of one entity.
 * @param topic receives "<disc>/device_tracker/<node>/<obj>/config"
 * @param json receives the payload (cJSON_free() it)
 * @return TRK_OK; TRK_E_NOMEM
 */
trk_status_t trkd_mqtt_ha_config(const trkd_mqtt_ha_t *ha, const char *name, const char *obj, char *topic,
                                 size_t tcap, char **json);

#endif
