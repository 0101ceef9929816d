/* trackd's outputs (emit.c): the publisher settings a config gives, the MEASUREMENT object,
 * and the MQTT away state when the registry drops a silent entity. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <arpa/inet.h>
#include <cjson/cJSON.h>
#include <netinet/in.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "app.h"
#include "config.h"
#include "emit.h"
#include "publish.h"

/* The MQTT defaults must let smoothed positions through when output.kinds has them. */
static void test_mqtt_kinds(void **state)
{
    trkd_config_t c;
    trkd_mqtt_cfg_t mc;

    (void)state;
    trkd_config_defaults(&c);
    snprintf(c.mqtt_host, sizeof c.mqtt_host, "127.0.0.1");
    trkd_emit_mqtt_cfg(&c, &mc);
    assert_int_equal(mc.kinds, TRKD_MQTT_KIND_RT | TRKD_MQTT_KIND_SMOOTHED);
    c.out_rt = 0;
    trkd_emit_mqtt_cfg(&c, &mc);
    assert_int_equal(mc.kinds, TRKD_MQTT_KIND_SMOOTHED);
    c.out_rt = 1;
    c.out_smoothed = 0;
    trkd_emit_mqtt_cfg(&c, &mc);
    assert_int_equal(mc.kinds, TRKD_MQTT_KIND_RT);
}

static void test_config_publisher_keys(void **state)
{
    trkd_config_t c;
    trkd_mqtt_cfg_t mc;
    trkd_sock_cfg_t sc;
    char err[1024];

    (void)state;
    assert_int_equal(trkd_config_load(&c, TRK_TEST_DATA_DIR "/trackd/emit/publishers.yaml", err, sizeof err),
                     TRK_OK);
    trkd_emit_mqtt_cfg(&c, &mc);
    assert_string_equal(mc.host, "broker.example");
    assert_int_equal(mc.port, 8883);
    assert_string_equal(mc.username, "gw");
    assert_string_equal(mc.password, "secret");
    assert_string_equal(mc.ca_file, "/etc/ssl/ca.pem");
    assert_string_equal(mc.ca_path, "/etc/ssl/certs");
    assert_string_equal(mc.cert_file, "/etc/trackd/client.pem");
    assert_string_equal(mc.key_file, "/etc/trackd/client.key");
    assert_string_equal(mc.node_id, "gw-hall_1");
    assert_string_equal(mc.client_id, "trackd-hall-1");
    assert_int_equal(mc.qos, 1);
    assert_int_equal(mc.keepalive_s, 30);
    assert_int_equal(mc.persistent, 1);
    assert_int_equal(mc.queue_max, 1000);
    assert_int_equal(mc.backoff_min_ms, 500);
    assert_int_equal(mc.backoff_max_ms, 120000);
    assert_int_equal(mc.kinds, TRKD_MQTT_KIND_SMOOTHED);
    trkd_emit_sock_cfg(&c, &sc);
    assert_string_equal(sc.unix_path, "/run/trackd/test.sock");
    assert_string_equal(sc.tcp_addr, "127.0.0.2");
    assert_int_equal(sc.tcp_port, 2950);
    assert_int_equal(sc.max_clients, 5);
    assert_int_equal(sc.client_buf, 8192);
    /* relative to the config file's directory */
    assert_string_equal(c.pcap, TRK_TEST_DATA_DIR "/trackd/emit/out/frames.pcapng");
    trkd_config_free(&c);

    /* Unset keys leave the publishers' own defaults (0 / NULL). */
    trkd_config_defaults(&c);
    trkd_emit_mqtt_cfg(&c, &mc);
    assert_null(mc.client_id);
    assert_null(mc.node_id);
    assert_null(mc.cert_file);
    assert_int_equal(mc.qos, 0);
    assert_int_equal(mc.keepalive_s, 0);
    assert_int_equal(mc.persistent, 0);
    trkd_emit_sock_cfg(&c, &sc);
    assert_null(sc.tcp_addr);
    assert_int_equal(sc.tcp_port, -1);
    assert_int_equal(sc.max_clients, 0);
}

/* Reads what was written to f since the start, NUL-terminated. The publishers write its
 * descriptor, not the stdio stream, so the size comes from the file itself. */
static char *slurp(FILE *f)
{
    off_t n;
    char *buf;

    n = lseek(fileno(f), 0, SEEK_END);
    assert_true(n > 0);
    buf = calloc(1, (size_t)n + 1);
    assert_non_null(buf);
    assert_int_equal(pread(fileno(f), buf, (size_t)n, 0), (ssize_t)n);
    return buf;
}

static void test_meas_json(void **state)
{
    trkd_emit_t em;
    trkd_entity_t *e = calloc(1, sizeof *e);
    trk_meas_t *m = calloc(1, sizeof *m);
    FILE *f = tmpfile();
    char *txt;
    cJSON *o, *tag, *aps;

    (void)state;
    assert_non_null(e);
    assert_non_null(m);
    assert_non_null(f);
    memset(&em, 0, sizeof em);
    em.out = f;
    em.measurements = 1;
    {
        /* MEASUREMENT lines go through the stdout publisher's buffer like every line. */
        trkd_publish_cfg_t pc;
        memset(&pc, 0, sizeof pc);
        pc.out = f;
        assert_int_equal(trkd_publish_open(&pc, &em.pub), TRK_OK);
    }
    /* Config ids are a safe alphabet, but the writer must not rely on its callers. */
    snprintf(e->name, sizeof e->name, "a\"b\\c\n");
    e->n_tags = 1;
    e->keys[0].tag = 0x11f4;
    e->keys[0].mode = 16;
    snprintf(e->body[0], sizeof e->body[0], "chest\"");
    m->n_tags = 1;
    m->tags[0].n_aps = 2;
    m->tags[0].ap[0].ap_id = 7;
    m->tags[0].ap[0].rss_dbm = -61.25f;
    m->tags[0].ap[1].ap_id = 4000000000u;
    m->tags[0].ap[1].rss_dbm = -80.0f;
    trkd_emit_meas(&em, e, INT64_C(-1500000), m);
    txt = slurp(f);
    assert_int_equal(em.errors, 0);
    assert_int_equal(em.meas, 1);
    assert_int_equal(txt[strlen(txt) - 1], '\n');
    assert_ptr_equal(strchr(txt, '\n'), txt + strlen(txt) - 1); /* one line: the name's newline is escaped */
    assert_non_null(strstr(txt, "\"t\":-1.500"));
    assert_non_null(strstr(txt, "[7,-61.25],[4000000000,-80.00]"));
    o = cJSON_Parse(txt);
    assert_non_null(o);
    assert_string_equal(cJSON_GetObjectItem(o, "class")->valuestring, "MEASUREMENT");
    assert_string_equal(cJSON_GetObjectItem(o, "entity")->valuestring, "a\"b\\c\n");
    assert_true(cJSON_GetObjectItem(o, "t")->valuedouble == -1.5);
    tag = cJSON_GetArrayItem(cJSON_GetObjectItem(o, "tags"), 0);
    assert_non_null(tag);
    assert_string_equal(cJSON_GetObjectItem(tag, "tag")->valuestring, "0x11f4");
    assert_string_equal(cJSON_GetObjectItem(tag, "body")->valuestring, "chest\"");
    aps = cJSON_GetObjectItem(tag, "aps");
    assert_int_equal(cJSON_GetArraySize(aps), 2);
    cJSON_Delete(o);
    free(txt);

    /* -0.4 ms rounds to 0, not to "-0.000"; positive times keep 3 decimals. */
    assert_int_equal(ftruncate(fileno(f), 0), 0);
    assert_int_equal(lseek(fileno(f), 0, SEEK_SET), 0);
    trkd_emit_meas(&em, e, INT64_C(-400), m);
    trkd_emit_meas(&em, e, INT64_C(1700000000123456), m);
    txt = slurp(f);
    assert_non_null(strstr(txt, "\"t\":0.000,"));
    assert_non_null(strstr(txt, "\"t\":1700000000.123,"));
    free(txt);
    trkd_publish_close(em.pub);
    fclose(f);
    free(e);
    free(m);
}

/* Messages the MQTT publisher has taken so far (sent, waiting, or replaced while waiting). */
static uint64_t mqtt_messages(trkd_app_t *a)
{
    trkd_mqtt_stats_t st;

    assert_int_equal(trkd_mqtt_stats(trkd_publish_mqtt(a->emit.pub), &st), TRK_OK);
    return st.published + st.queued + st.dropped + st.superseded;
}

/* A loopback port nobody listens on: the publisher keeps retrying and queues meanwhile. */
static int closed_port(void)
{
    struct sockaddr_in sa;
    socklen_t len = sizeof sa;
    int fd = socket(AF_INET, SOCK_STREAM, 0);

    assert_true(fd >= 0);
    memset(&sa, 0, sizeof sa);
    sa.sin_family = AF_INET;
    sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    assert_int_equal(bind(fd, (struct sockaddr *)&sa, sizeof sa), 0);
    assert_int_equal(getsockname(fd, (struct sockaddr *)&sa, &len), 0);
    close(fd);
    return ntohs(sa.sin_port);
}

/* The silence timeout drops the entity: besides the TAG "silent" message, MQTT must get the
 * entity's state "not_home" (trkd_publish_away). */
static void test_away_on_drop(void **state)
{
    trkd_config_t *c = calloc(1, sizeof *c);
    trkd_app_t *a = calloc(1, sizeof *a);
    trkd_entity_cfg_t ent;
    trkd_tagkey_t key = {0x11f4, 16};
    int64_t t0;
    uint64_t before, after;

    (void)state;
    assert_non_null(c);
    assert_non_null(a);
    trkd_config_defaults(c);
    c->out_stdout = 0;
    c->timeout_s = 5;
    snprintf(c->mqtt_host, sizeof c->mqtt_host, "127.0.0.1");
    c->mqtt_port = closed_port();
    c->mqtt_discovery = 0;
    memset(&ent, 0, sizeof ent);
    snprintf(ent.name, sizeof ent.name, "alice");
    ent.n_tags = 1;
    ent.tags[0].key = key;
    c->n_entities = 1;
    c->entities = &ent;
    assert_int_equal(trkd_app_init(a, c, 1), TRK_OK);
    assert_non_null(trkd_publish_mqtt(a->emit.pub));
    t0 = a->now_us;
    for (int i = 0; i < 20; i++)
        (void)trkd_registry_frame(&a->reg, key, 1, 1, (uint8_t)i, -60.0f, t0 + i * 100000, t0 + i * 100000);
    trkd_app_advance(a, t0 + 4000000);
    assert_int_equal(a->reg.stats.windows > 0, 1);
    before = mqtt_messages(a);
    trkd_app_advance(a, t0 + 12000000);
    after = mqtt_messages(a);
    assert_int_equal(after - before, 2); /* TAG silent + state not_home */
    trkd_app_free(a);
    free(a);
    free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mqtt_kinds),
        cmocka_unit_test(test_config_publisher_keys),
        cmocka_unit_test(test_meas_json),
        cmocka_unit_test(test_away_on_drop),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
