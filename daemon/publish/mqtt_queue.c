#include "mqtt_queue.h"

#include <stdlib.h>
#include <string.h>

trk_status_t trkd_mqtt_queue_init(trkd_mqtt_queue_t *q, size_t cap)
{
    if (q == NULL || cap == 0)
        return TRK_E_ARG;
    memset(q, 0, sizeof *q);
    q->slots = calloc(cap, sizeof *q->slots);
    if (q->slots == NULL)
        return TRK_E_NOMEM;
    q->cap = cap;
    return TRK_OK;
}

void trkd_mqtt_queue_free(trkd_mqtt_queue_t *q)
{
    if (q == NULL)
        return;
    free(q->slots);
    q->slots = NULL;
    q->cap = q->count = q->head = 0;
}

trk_status_t trkd_mqtt_queue_push(trkd_mqtt_queue_t *q, const char *topic, const void *payload,
                                  size_t len, int retain)
{
    trkd_mqtt_msg_t *m;
    size_t i;

    if (q == NULL || q->slots == NULL || topic == NULL || (payload == NULL && len > 0))
        return TRK_E_ARG;
    if (strlen(topic) >= TRKD_MQTT_TOPIC_MAX || len > TRKD_MQTT_PAYLOAD_MAX)
        return TRK_E_RANGE;
    for (i = 0; retain && i < q->count; i++) {
        m = &q->slots[(q->head + i) % q->cap];
        if (m->retain && strcmp(m->topic, topic) == 0) {
            if (len > 0)
                memcpy(m->payload, payload, len);
            m->len = len;
            q->superseded++;
            return TRK_OK;
        }
    }
    if (q->count == q->cap) {
        trkd_mqtt_queue_pop(q);
        q->dropped++;
    }
    m = &q->slots[(q->head + q->count) % q->cap];
    strcpy(m->topic, topic);
    if (len > 0)
        memcpy(m->payload, payload, len);
    m->len = len;
    m->retain = retain ? 1 : 0;
    q->count++;
    return TRK_OK;
}

const trkd_mqtt_msg_t *trkd_mqtt_queue_front(const trkd_mqtt_queue_t *q)
{
    if (q == NULL || q->count == 0)
        return NULL;
    return &q->slots[q->head];
}

void trkd_mqtt_queue_pop(trkd_mqtt_queue_t *q)
{
    if (q == NULL || q->count == 0)
        return;
    q->head = (q->head + 1) % q->cap;
    q->count--;
}
