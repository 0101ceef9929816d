#include "mqtt_queue.h"

#include <stdlib.h>
#include <string.h>

static size_t prv_index_size(size_t cap)
{
    size_t n = 16;

    while (n < 2 * cap)
        n *= 2;
    return n;
}

size_t trkd_mqtt_queue_mem(size_t cap)
{
    return cap * sizeof(trkd_mqtt_msg_t) + prv_index_size(cap) * sizeof(int32_t);
}

trk_status_t trkd_mqtt_queue_init(trkd_mqtt_queue_t *q, size_t cap)
{
    size_t n;

    if (q == NULL || cap == 0 || cap > INT32_MAX / 2)
        return TRK_E_ARG;
    memset(q, 0, sizeof *q);
    n = prv_index_size(cap);
    q->slots = calloc(cap, sizeof *q->slots);
    q->index = malloc(n * sizeof *q->index);
    if (q->slots == NULL || q->index == NULL) {
        free(q->slots);
        free(q->index);
        q->slots = NULL;
        q->index = NULL;
        return TRK_E_NOMEM;
    }
    memset(q->index, 0xff, n * sizeof *q->index);
    q->index_mask = n - 1;
    q->cap = cap;
    return TRK_OK;
}

void trkd_mqtt_queue_free(trkd_mqtt_queue_t *q)
{
    if (q == NULL)
        return;
    free(q->slots);
    free(q->index);
    q->slots = NULL;
    q->index = NULL;
    q->cap = q->count = q->head = 0;
}

/* FNV-1a: topics differ in the entity part, which any byte hash spreads well enough. */
static size_t prv_topic_hash(const char *t)
{
    uint32_t h = 2166136261u;

    for (; *t; t++)
        h = (h ^ (uint8_t)*t) * 16777619u;
    return h;
}

/* Index position of a topic: where it is, or the empty entry where it would go. */
static size_t prv_find(const trkd_mqtt_queue_t *q, const char *topic)
{
    size_t i = prv_topic_hash(topic) & q->index_mask;

    while (q->index[i] >= 0 && strcmp(q->slots[q->index[i]].topic, topic) != 0)
        i = (i + 1) & q->index_mask;
    return i;
}

/* Linear probing deletion without tombstones: later entries of the run move back into the
 * hole when their home position allows it. */
static void prv_unindex(trkd_mqtt_queue_t *q, const char *topic)
{
    size_t i = prv_find(q, topic), j = i;

    if (q->index[i] < 0)
        return;
    for (;;) {
        size_t home;

        j = (j + 1) & q->index_mask;
        if (q->index[j] < 0)
            break;
        home = prv_topic_hash(q->slots[q->index[j]].topic) & q->index_mask;
        /* Entry j may fill hole i unless its home lies cyclically in (i, j]. */
        if ((j > i && (home <= i || home > j)) || (j < i && home <= i && home > j)) {
            q->index[i] = q->index[j];
            i = j;
        }
    }
    q->index[i] = -1;
}

trk_status_t trkd_mqtt_queue_push(trkd_mqtt_queue_t *q, const char *topic, const void *payload, size_t len,
                                  int qos, int retain)
{
    trkd_mqtt_msg_t *m;
    size_t at, slot;

    if (q == NULL || q->slots == NULL || topic == NULL || (payload == NULL && len > 0))
        return TRK_E_ARG;
    if (strlen(topic) >= TRKD_MQTT_TOPIC_MAX || len > TRKD_MQTT_PAYLOAD_MAX)
        return TRK_E_RANGE;
    if (retain) {
        at = prv_find(q, topic);
        if (q->index[at] >= 0) {
            m = &q->slots[q->index[at]];
            if (len > 0)
                memcpy(m->payload, payload, len);
            m->len = len;
            m->qos = (uint8_t)(qos > m->qos ? qos : m->qos);
            q->superseded++;
            return TRK_OK;
        }
    }
    if (q->count == q->cap) {
        trkd_mqtt_queue_pop(q);
        q->dropped++;
    }
    slot = (q->head + q->count) % q->cap;
    m = &q->slots[slot];
    strcpy(m->topic, topic);
    if (len > 0)
        memcpy(m->payload, payload, len);
    m->len = len;
    m->retain = retain ? 1 : 0;
    m->qos = (uint8_t)qos;
    q->count++;
    if (retain)
        q->index[prv_find(q, topic)] = (int32_t)slot;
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
    if (q->slots[q->head].retain)
        prv_unindex(q, q->slots[q->head].topic);
    q->head = (q->head + 1) % q->cap;
    q->count--;
}
