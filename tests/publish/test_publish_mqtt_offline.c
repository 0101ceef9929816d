/* The MQTT publisher without a broker: configuration errors, the bounded queue while nobody
 * listens (drops, replacements, a bounded timeout), and entity names as MQTT object ids. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include <signal.h>

#include "mqtt_harness.h"

static void test_mqtt_bad_config(void **state)
{
    trkd_mqtt_cfg_t cfg;
    trkd_mqtt_t *m = (trkd_mqtt_t *)1;

    (void)state;
    memset(&cfg, 0, sizeof cfg);
    cfg.qos = 2;
    assert_int_equal(trkd_mqtt_open(&cfg, &m), TRK_E_CONFIG);
    assert_null(m);
    cfg.qos = 0;
    cfg.node_id = "bad/id";
    assert_int_equal(trkd_mqtt_open(&cfg, &m), TRK_E_CONFIG);
    cfg.node_id = NULL;
    cfg.base_topic = "trackd/+";
    assert_int_equal(trkd_mqtt_open(&cfg, &m), TRK_E_CONFIG);
    cfg.base_topic = NULL;
    cfg.cert_file = "/nonexistent.pem"; /* without key_file */
    assert_int_equal(trkd_mqtt_open(&cfg, &m), TRK_E_CONFIG);
    cfg.cert_file = NULL;
    cfg.ca_file = "/nonexistent/ca.pem";
    assert_int_equal(trkd_mqtt_open(&cfg, &m), TRK_E_CONFIG);
    assert_int_equal(trkd_mqtt_open(NULL, &m), TRK_E_ARG);
}

static void test_mqtt_no_broker(void **state)
{
    trkd_mqtt_cfg_t cfg;
    trkd_mqtt_t *m = NULL;
    trkd_position_t p = pos("alice", "hall", TRKD_KIND_RT);
    int i;

    (void)state;
    memset(&cfg, 0, sizeof cfg);
    cfg.port = free_port(); /* nobody listens */
    cfg.backoff_min_ms = 10;
    cfg.backoff_max_ms = 40;
    cfg.queue_max = 8;
    assert_int_equal(trkd_mqtt_open(&cfg, &m), TRK_OK);
    for (i = 0; i < 20; i++) {
        snprintf(p.entity, sizeof p.entity, "e%d", i); /* 40 distinct topics */
        assert_int_equal(trkd_mqtt_position(m, &p), TRK_OK);
        pump(m, NULL, NULL);
        assert_true(trkd_mqtt_timeout_ms(m) <= 1000);
    }
    assert_int_equal(stats(m).connected, 0);
    assert_int_equal(stats(m).queued, 8);
    assert_int_equal(stats(m).dropped, 40 - 8);
    assert_int_equal(stats(m).published, 0);
    /* newer positions of a queued entity replace its queued ones */
    for (i = 0; i < 5; i++)
        assert_int_equal(trkd_mqtt_position(m, &p), TRK_OK);
    assert_int_equal(stats(m).queued, 8);
    assert_int_equal(stats(m).dropped, 40 - 8);
    assert_int_equal(stats(m).superseded, 10);
    assert_int_equal(stats(m).entities, 20);
    trkd_mqtt_close(m);
}

static void test_object_id(void **state)
{
    char out[16];

    (void)state;
    assert_int_equal(trkd_mqtt_object_id("Anna-Lena M./2", out, sizeof out), TRK_OK);
    assert_string_equal(out, "Anna-Lena_M__2");
    assert_int_equal(trkd_mqtt_object_id("0123456789abcdef", out, sizeof out), TRK_E_NOMEM);
    assert_int_equal(trkd_mqtt_object_id("", out, sizeof out), TRK_E_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mqtt_bad_config),
        cmocka_unit_test(test_mqtt_no_broker),
        cmocka_unit_test(test_object_id),
    };
    signal(SIGPIPE, SIG_IGN);
    return cmocka_run_group_tests(tests, NULL, NULL);
}
