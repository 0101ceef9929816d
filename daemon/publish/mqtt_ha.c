/* MQTT publisher: Home Assistant naming and discovery (see mqtt_ha.h, mqtt.h). */
#include <cjson/cJSON.h>
#include <stdio.h>
#include <string.h>

#include "mqtt.h"
#include "mqtt_ha.h"
#include "mqtt_queue.h"

#define NAME_MAX_ 64

trk_status_t trkd_mqtt_object_id(const char *entity, char *out, size_t cap)
{
    size_t i, n;

    if (entity == NULL || out == NULL || entity[0] == '\0')
        return TRK_E_ARG;
    n = strlen(entity);
    if (cap <= n)
        return TRK_E_NOMEM;
    for (i = 0; i < n; i++) {
        char c = entity[i];
        int ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                 c == '-';
        out[i] = ok ? c : '_';
    }
    out[n] = '\0';
    return TRK_OK;
}

/* A configured id goes into topics and unique ids unchanged, so it must already be clean. */
int trkd_mqtt_clean_id(const char *s)
{
    char tmp[NAME_MAX_];

    return trkd_mqtt_object_id(s, tmp, sizeof tmp) == TRK_OK && strcmp(tmp, s) == 0;
}

/* A topic prefix may hold '/' levels but no wildcards. */
int trkd_mqtt_clean_prefix(const char *s, size_t cap)
{
    return strlen(s) < cap && strpbrk(s, "+#") == NULL;
}

trk_status_t trkd_mqtt_ha_config(const trkd_mqtt_ha_t *ha, const char *name, const char *obj, char *topic,
                                 size_t tcap, char **json)
{
    char t_state[TRKD_MQTT_TOPIC_MAX], t_attr[TRKD_MQTT_TOPIC_MAX];
    char uid[2 * NAME_MAX_ + 2], dev_id[NAME_MAX_ + 8], dev_name[NAME_MAX_ + 8];
    cJSON *o, *dev, *ids;

    snprintf(topic, tcap, "%s/device_tracker/%s/%s/config", ha->disc, ha->node, obj);
    snprintf(t_state, sizeof t_state, "%s/%s/state", ha->base, obj);
    snprintf(t_attr, sizeof t_attr, "%s/%s/attributes", ha->base, obj);
    snprintf(uid, sizeof uid, "%s_%s", ha->node, obj);
    snprintf(dev_id, sizeof dev_id, "trackd_%s", ha->node);
    snprintf(dev_name, sizeof dev_name, "trackd %s", ha->node);
    o = cJSON_CreateObject();
    dev = cJSON_CreateObject();
    ids = cJSON_CreateArray();
    if (o == NULL || dev == NULL || ids == NULL) {
        cJSON_Delete(o);
        cJSON_Delete(dev);
        cJSON_Delete(ids);
        return TRK_E_NOMEM;
    }
    cJSON_AddItemToArray(ids, cJSON_CreateString(dev_id));
    cJSON_AddItemToObject(dev, "identifiers", ids);
    cJSON_AddStringToObject(dev, "name", dev_name);
    cJSON_AddStringToObject(dev, "model", "trackd");
    cJSON_AddStringToObject(dev, "sw_version", ha->release);
    cJSON_AddStringToObject(o, "name", name);
    cJSON_AddStringToObject(o, "unique_id", uid);
    cJSON_AddStringToObject(o, "object_id", obj);
    cJSON_AddStringToObject(o, "state_topic", t_state);
    cJSON_AddStringToObject(o, "json_attributes_topic", t_attr);
    cJSON_AddStringToObject(o, "availability_topic", ha->avail_topic);
    cJSON_AddStringToObject(o, "payload_available", "online");
    cJSON_AddStringToObject(o, "payload_not_available", "offline");
    cJSON_AddStringToObject(o, "payload_not_home", "not_home");
    cJSON_AddStringToObject(o, "source_type", "router");
    cJSON_AddItemToObject(o, "device", dev);
    *json = cJSON_PrintUnformatted(o);
    cJSON_Delete(o);
    return *json ? TRK_OK : TRK_E_NOMEM;
}
