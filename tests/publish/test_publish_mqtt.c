/* The MQTT publisher against a real mosquitto broker started here on a free loopback port,
 * read back by a libmosquitto subscriber (mqtt_harness.h): discovery config, retained state and
 * attributes, availability with the last will, Home Assistant restart, the bounded queue during
 * a broker restart, and reconnection. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include <cjson/cJSON.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include "json.h"
#include "mqtt_harness.h"

static void check_discovery(const char *payload)
{
    cJSON *o = cJSON_Parse(payload);

    assert_non_null(o);
    assert_string_equal(cJSON_GetObjectItem(o, "state_topic")->valuestring, "trackd/alice/state");
    assert_string_equal(cJSON_GetObjectItem(o, "json_attributes_topic")->valuestring,
                        "trackd/alice/attributes");
    assert_string_equal(cJSON_GetObjectItem(o, "availability_topic")->valuestring, "trackd/availability");
    assert_string_equal(cJSON_GetObjectItem(o, "unique_id")->valuestring, "testgw_alice");
    assert_string_equal(cJSON_GetObjectItem(o, "name")->valuestring, "alice");
    assert_string_equal(cJSON_GetObjectItem(o, "payload_not_home")->valuestring, "not_home");
    assert_non_null(cJSON_GetObjectItem(cJSON_GetObjectItem(o, "device"), "identifiers"));
    cJSON_Delete(o);
}

#define T_AVAIL "trackd/availability"
#define T_CONF "homeassistant/device_tracker/testgw/alice/config"

static void test_mqtt_broker_roundtrip(void **state)
{
    trkd_mqtt_cfg_t cfg;
    trkd_mqtt_t *m = NULL;
    sub_t *a, *b;
    trkd_position_t p;
    char json[TRKD_JSON_MAX], room[8];
    struct pollfd fd;
    size_t mark, i;
    int idx;

    (void)state;
    if (access(MOSQUITTO_BIN, X_OK) != 0)
        skip();
    start_broker();
    memset(&cfg, 0, sizeof cfg);
    cfg.host = "127.0.0.1";
    cfg.port = g_port;
    cfg.node_id = "testgw";
    cfg.backoff_min_ms = 50;
    cfg.backoff_max_ms = 200;
    cfg.queue_max = 4;
    cfg.log.fn = log_fn;
    assert_int_equal(trkd_mqtt_open(&cfg, &m), TRK_OK);
    assert_int_equal(trkd_mqtt_announce(m, "alice"), TRK_OK);
    WAIT_UNTIL(stats(m).connected, m, NULL, NULL);

    /* retained availability and discovery reach a subscriber that comes later */
    a = sub_new("test-sub-a");
    WAIT_UNTIL(sub_find(a, 0, T_AVAIL, "online") >= 0 && sub_find(a, 0, T_CONF, NULL) >= 0, m, a, NULL);
    check_discovery(a->msgs[sub_find(a, 0, T_CONF, NULL)].payload);
    /* a may have subscribed before they arrived; once a has them the broker retains them */
    b = sub_new("test-sub-r");
    WAIT_UNTIL(sub_find(b, 0, T_AVAIL, "online") >= 0 && sub_find(b, 0, T_CONF, NULL) >= 0, m, a, b);
    assert_true(b->msgs[sub_find(b, 0, T_AVAIL, "online")].retain);
    assert_true(b->msgs[sub_find(b, 0, T_CONF, NULL)].retain);
    sub_free(b);

    /* state = room, attributes = the POSITION object; smoothed positions are not sent */
    p = pos("alice", "kitchen", TRKD_KIND_SMOOTHED);
    assert_int_equal(trkd_mqtt_position(m, &p), TRK_OK);
    p = pos("alice", "hall", TRKD_KIND_RT);
    assert_int_equal(trkd_mqtt_position(m, &p), TRK_OK);
    assert_int_equal(trkd_json_position(&p, json, sizeof json, NULL), TRK_OK);
    WAIT_UNTIL(sub_find(a, 0, "trackd/alice/attributes", json) >= 0, m, a, NULL);
    assert_true(sub_find(a, 0, "trackd/alice/state", "hall") >= 0);
    assert_int_equal(sub_find(a, 0, "trackd/alice/state", "kitchen"), -1);
    /* an unconfigured entity with a name that needs cleaning, outside any room */
    p = pos("Bob Smith", "", TRKD_KIND_RT);
    assert_int_equal(trkd_mqtt_position(m, &p), TRK_OK);
    WAIT_UNTIL(sub_find(a, 0, "trackd/Bob_Smith/state", "not_home") >= 0 &&
                   sub_find(a, 0, "homeassistant/device_tracker/testgw/Bob_Smith/config", NULL) >= 0,
               m, a, NULL);
    assert_int_equal(stats(m).entities, 2);
    assert_int_equal(stats(m).superseded, 0);

    /* Home Assistant restarts: discovery is sent again */
    mark = a->n;
    mosquitto_publish(a->mosq, NULL, "homeassistant/status", 6, "online", 1, false);
    WAIT_UNTIL(sub_find(a, mark, T_CONF, NULL) >= 0, m, a, NULL);
    assert_true(sub_count(a, T_CONF) >= 2);
    assert_false(a->msgs[sub_find(a, mark, T_CONF, NULL)].retain); /* live, not replayed */

    /* a late subscriber gets the retained attributes */
    b = sub_new("test-sub-b");
    WAIT_UNTIL(sub_find(b, 0, "trackd/alice/attributes", json) >= 0 &&
                   sub_find(b, 0, "trackd/alice/state", "hall") >= 0,
               m, a, b);
    assert_true(b->msgs[sub_find(b, 0, "trackd/alice/attributes", json)].retain);
    assert_true(b->msgs[sub_find(b, 0, "trackd/alice/state", "hall")].retain);
    sub_free(b);

    /* the connection dies without DISCONNECT: the broker publishes the will "offline", the
     * publisher reconnects and says "online" again */
    mark = a->n;
    assert_int_equal(trkd_mqtt_pollfds(m, &fd, 1), 1);
    shutdown(fd.fd, SHUT_RDWR);
    WAIT_UNTIL(sub_find(a, mark, T_AVAIL, "offline") >= 0, m, a, NULL);
    WAIT_UNTIL(sub_find(a, (size_t)sub_find(a, mark, T_AVAIL, "offline"), T_AVAIL, "online") >= 0, m, a,
               NULL);
    assert_true(stats(m).connects >= 2);
    assert_true(stats(m).disconnects >= 1);
    sub_free(a);

    /* broker outage: messages wait in the queue (4 slots); a newer retained message replaces
     * the queued one of its topic; beyond 4 topics the oldest message is dropped */
    stop_broker();
    WAIT_UNTIL(!stats(m).connected, m, NULL, NULL);
    p = pos("Bob Smith", "b0", TRKD_KIND_RT);
    assert_int_equal(trkd_mqtt_position(m, &p), TRK_OK);
    p = pos("carol", "c0", TRKD_KIND_RT);
    assert_int_equal(trkd_mqtt_position(m, &p), TRK_OK);
    assert_int_equal(stats(m).queued, 4);
    assert_int_equal(stats(m).dropped, 0);
    for (i = 0; i < 10; i++) {
        snprintf(room, sizeof room, "r%zu", i);
        p = pos("alice", room, TRKD_KIND_RT);
        assert_int_equal(trkd_mqtt_position(m, &p), TRK_OK);
    }
    assert_int_equal(stats(m).queued, 4);
    assert_int_equal(stats(m).dropped, 2);     /* Bob_Smith's state and attributes */
    assert_int_equal(stats(m).superseded, 18); /* alice r0..r8, state and attributes */
    for (i = 0; i < 30; i++)
        pump(m, NULL, NULL); /* retries against a closed port must not block or crash */
    start_broker();
    WAIT_UNTIL(stats(m).connected && stats(m).queued == 0, m, NULL, NULL);
    assert_true(stats(m).connects >= 3);

    /* the new broker (no persistence) learnt everything again from the publisher */
    a = sub_new("test-sub-c");
    assert_int_equal(trkd_json_position(&p, json, sizeof json, NULL), TRK_OK);
    WAIT_UNTIL(sub_find(a, 0, "trackd/alice/state", "r9") >= 0 &&
                   sub_find(a, 0, "trackd/alice/attributes", json) >= 0 &&
                   sub_find(a, 0, "trackd/carol/state", "c0") >= 0 &&
                   sub_find(a, 0, T_AVAIL, "online") >= 0 && sub_find(a, 0, T_CONF, NULL) >= 0 &&
                   /* still known: its discovery was sent to the new broker */
                   sub_find(a, 0, "homeassistant/device_tracker/testgw/Bob_Smith/config", NULL) >= 0,
               m, a, NULL);
    assert_int_equal(sub_find(a, 0, "trackd/Bob_Smith/state", "b0"), -1); /* dropped */

    /* alice's tracker is dropped: Home Assistant must not keep showing room r9 */
    mark = a->n;
    assert_int_equal(trkd_mqtt_away(m, "alice"), TRK_OK);
    WAIT_UNTIL(sub_find(a, mark, "trackd/alice/state", "not_home") >= 0, m, a, NULL);
    assert_int_equal(trkd_mqtt_away(m, ""), TRK_E_ARG);

    /* a clean stop publishes "offline" itself (no will on a clean DISCONNECT) */
    mark = a->n;
    trkd_mqtt_close(m);
    WAIT_UNTIL(sub_find(a, mark, T_AVAIL, "offline") >= 0, NULL, a, NULL);
    idx = sub_find(a, mark, T_AVAIL, "offline");
    assert_true(idx >= 0);
    sub_free(a);
    stop_broker();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_mqtt_broker_roundtrip, setup, teardown),
    };
    signal(SIGPIPE, SIG_IGN);
    return cmocka_run_group_tests(tests, NULL, NULL);
}
