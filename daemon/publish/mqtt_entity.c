/* What trackd publishes per entity over MQTT: Home Assistant discovery, state, attributes,
 * tag status (docs/mqtt.md); the connection, the queue and the loop are mqtt.c's. */
#include <cjson/cJSON.h>
#include <stdio.h>
#include <string.h>

#include "json.h"
#include "mqtt_int.h"

static void prv_send_discovery(trkd_mqtt_t *m, const entity_t *e)
{
    char topic[TRKD_MQTT_TOPIC_MAX], *txt;
    trkd_mqtt_ha_t ha;

    if (m->disc[0] == '\0' || m->state != ST_CONNECTED)
        return;
    ha.base = m->base;
    ha.node = m->node;
    ha.disc = m->disc;
    ha.release = m->release;
    ha.avail_topic = m->avail_topic;
    if (trkd_mqtt_ha_config(&ha, e->name, e->obj, topic, sizeof topic, &txt) != TRK_OK)
        return;
    if (trkd_mqtt_publish_now_(m, topic, txt, strlen(txt), 1, 1) == 0)
        m->st.discoveries++;
    cJSON_free(txt);
}

void trkd_mqtt_send_all_discovery_(trkd_mqtt_t *m)
{
    size_t i;

    for (i = 0; i < m->n_entities; i++)
        prv_send_discovery(m, &m->entities[i]);
}

static entity_t *prv_find_or_add(trkd_mqtt_t *m, const char *name, int *added)
{
    size_t i;
    entity_t *e;

    *added = 0;
    for (i = 0; i < m->n_entities; i++)
        if (strcmp(m->entities[i].name, name) == 0)
            return &m->entities[i];
    if (m->n_entities == m->max_entities) {
        m->st.entities_refused++;
        return NULL;
    }
    e = &m->entities[m->n_entities];
    if (strlen(name) >= sizeof e->name || trkd_mqtt_object_id(name, e->obj, sizeof e->obj) != TRK_OK)
        return NULL;
    strcpy(e->name, name);
    m->n_entities++;
    *added = 1;
    return e;
}

trk_status_t trkd_mqtt_announce(trkd_mqtt_t *m, const char *entity)
{
    entity_t *e;
    int added;

    if (m == NULL || entity == NULL || entity[0] == '\0' || strlen(entity) >= TRKD_ENTITY_NAME_MAX)
        return TRK_E_ARG;
    e = prv_find_or_add(m, entity, &added);
    if (e == NULL)
        return TRK_E_RANGE;
    if (added)
        prv_send_discovery(m, e);
    return TRK_OK;
}

/* Topic of an entity; entities beyond max_entities still get one (no discovery). */
static trk_status_t prv_entity_topic(trkd_mqtt_t *m, const char *entity, const char *leaf, char *topic,
                                     size_t cap)
{
    char obj[TRKD_ENTITY_NAME_MAX];

    if (memchr(entity, '\0', TRKD_ENTITY_NAME_MAX) == NULL || entity[0] == '\0')
        return TRK_E_ARG;
    (void)trkd_mqtt_announce(m, entity);
    if (trkd_mqtt_object_id(entity, obj, sizeof obj) != TRK_OK)
        return TRK_E_ARG;
    snprintf(topic, cap, "%s/%s/%s", m->base, obj, leaf);
    return TRK_OK;
}

trk_status_t trkd_mqtt_position(trkd_mqtt_t *m, const trkd_position_t *p)
{
    char topic[TRKD_MQTT_TOPIC_MAX], json[TRKD_JSON_MAX];
    const char *state;
    size_t len;
    trk_status_t st;

    if (m == NULL || p == NULL)
        return TRK_E_ARG;
    st = trkd_json_position(p, json, sizeof json, &len);
    if (st != TRK_OK)
        return st == TRK_E_IO ? TRK_OK : st;
    if ((m->kinds & (1u << p->kind)) == 0)
        return TRK_OK;
    st = prv_entity_topic(m, p->entity, "state", topic, sizeof topic);
    if (st != TRK_OK)
        return st;
    state = memchr(p->room, '\0', sizeof p->room) != NULL && p->room[0] != '\0' ? p->room : "not_home";
    trkd_mqtt_send_or_queue_(m, topic, state, strlen(state), m->qos, 1);
    if (prv_entity_topic(m, p->entity, "attributes", topic, sizeof topic) == TRK_OK)
        trkd_mqtt_send_or_queue_(m, topic, json, len, m->qos, 1);
    return TRK_OK;
}

trk_status_t trkd_mqtt_away(trkd_mqtt_t *m, const char *entity)
{
    char topic[TRKD_MQTT_TOPIC_MAX];
    trk_status_t st;

    if (m == NULL || entity == NULL)
        return TRK_E_ARG;
    st = prv_entity_topic(m, entity, "state", topic, sizeof topic);
    if (st == TRK_OK)
        trkd_mqtt_send_or_queue_(m, topic, "not_home", 8, m->qos, 1);
    return st;
}

trk_status_t trkd_mqtt_tag(trkd_mqtt_t *m, const trkd_tag_status_t *s)
{
    char topic[TRKD_MQTT_TOPIC_MAX], json[TRKD_JSON_MAX];
    size_t len;
    trk_status_t st;

    if (m == NULL || s == NULL)
        return TRK_E_ARG;
    st = trkd_json_tag(s, json, sizeof json, &len);
    if (st != TRK_OK)
        return st == TRK_E_IO ? TRK_OK : st;
    if (s->entity[0] == '\0')
        return TRK_OK;
    st = prv_entity_topic(m, s->entity, "tag", topic, sizeof topic);
    if (st != TRK_OK)
        return st;
    trkd_mqtt_send_or_queue_(m, topic, json, len, m->qos, 1);
    return TRK_OK;
}
