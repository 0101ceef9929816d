/* The MQTT publisher's bounded queue (mqtt_queue.h) against a plain model: replacement of a
 * queued retained message of the same topic, oldest-first drops, order, and the hash index
 * staying right through wrap-around and deletions. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "mqtt_queue.h"

#define CAP 32
#define MODEL_MAX 4096

typedef struct {
    char topic[32];
    char payload[32];
    int retain;
} model_msg_t;

static model_msg_t model[MODEL_MAX];
static size_t model_n;
static uint64_t model_dropped, model_superseded;

static void model_push(const char *topic, const char *payload, int retain)
{
    for (size_t i = 0; retain && i < model_n; i++)
        if (model[i].retain && strcmp(model[i].topic, topic) == 0) {
            snprintf(model[i].payload, sizeof model[i].payload, "%s", payload);
            model_superseded++;
            return;
        }
    if (model_n == CAP) {
        memmove(model, model + 1, (model_n - 1) * sizeof model[0]);
        model_n--;
        model_dropped++;
    }
    snprintf(model[model_n].topic, sizeof model[0].topic, "%s", topic);
    snprintf(model[model_n].payload, sizeof model[0].payload, "%s", payload);
    model[model_n++].retain = retain;
}

static void model_pop(void)
{
    if (model_n > 0) {
        memmove(model, model + 1, (model_n - 1) * sizeof model[0]);
        model_n--;
    }
}

static void test_against_model(void **state)
{
    trkd_mqtt_queue_t q;
    uint32_t r = 12345;

    (void)state;
    assert_int_equal(trkd_mqtt_queue_init(&q, CAP), TRK_OK);
    for (int step = 0; step < 200000; step++) {
        char topic[32], payload[32];
        unsigned op;

        r = r * 1103515245u + 12345u;
        op = (r >> 16) % 10;
        /* 80 topics for a queue of 32: replacements, drops and index collisions all happen. */
        snprintf(topic, sizeof topic, "trackd/e%u/state", (r >> 4) % 80);
        snprintf(payload, sizeof payload, "p%d", step);
        if (op < 7) {
            int retain = op != 0;
            assert_int_equal(trkd_mqtt_queue_push(&q, topic, payload, strlen(payload), 1, retain), TRK_OK);
            model_push(topic, payload, retain);
        } else {
            const trkd_mqtt_msg_t *f = trkd_mqtt_queue_front(&q);
            if (model_n == 0) {
                assert_null(f);
            } else {
                assert_non_null(f);
                assert_string_equal(f->topic, model[0].topic);
                assert_int_equal(f->len, strlen(model[0].payload));
                assert_memory_equal(f->payload, model[0].payload, f->len);
                assert_int_equal(f->retain, model[0].retain);
            }
            trkd_mqtt_queue_pop(&q);
            model_pop();
        }
        assert_int_equal(q.count, model_n);
        assert_int_equal(q.dropped, model_dropped);
        assert_int_equal(q.superseded, model_superseded);
    }
    assert_true(model_dropped > 0 && model_superseded > 0);
    /* Drain: the whole order matches. */
    while (model_n > 0) {
        const trkd_mqtt_msg_t *f = trkd_mqtt_queue_front(&q);
        assert_non_null(f);
        assert_string_equal(f->topic, model[0].topic);
        trkd_mqtt_queue_pop(&q);
        model_pop();
    }
    assert_null(trkd_mqtt_queue_front(&q));
    trkd_mqtt_queue_free(&q);
}

static void test_limits(void **state)
{
    trkd_mqtt_queue_t q;
    char topic[TRKD_MQTT_TOPIC_MAX + 1];

    (void)state;
    assert_int_equal(trkd_mqtt_queue_init(&q, 0), TRK_E_ARG);
    assert_int_equal(trkd_mqtt_queue_init(&q, 4), TRK_OK);
    memset(topic, 'a', sizeof topic - 1);
    topic[sizeof topic - 1] = '\0';
    assert_int_equal(trkd_mqtt_queue_push(&q, topic, "x", 1, 0, 1), TRK_E_RANGE);
    assert_int_equal(trkd_mqtt_queue_push(&q, "t", "x", TRKD_MQTT_PAYLOAD_MAX + 1, 0, 1), TRK_E_RANGE);
    assert_true(trkd_mqtt_queue_mem(1000) >= 1000 * sizeof(trkd_mqtt_msg_t));
    trkd_mqtt_queue_free(&q);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_against_model),
        cmocka_unit_test(test_limits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
