/* The MQTT publisher against a real mosquitto broker started here on a free loopback port,
 * read back by a libmosquitto subscriber: discovery config, retained state and attributes,
 * availability with the last will, Home Assistant restart, the bounded queue during a broker
 * restart, and reconnection. Every wait is bounded (WAIT_ROUNDS x 10 ms). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include <arpa/inet.h>
#include <cjson/cJSON.h>
#include <fcntl.h>
#include <mosquitto.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "json.h"
#include "mqtt.h"

#define MOSQUITTO_BIN "/usr/sbin/mosquitto"
#define WAIT_ROUNDS 1000
#define MAX_MSGS 512

typedef struct rx_msg {
    char topic[256];
    char payload[1100];
    int retain;
} rx_msg_t;

typedef struct sub {
    struct mosquitto *mosq;
    int connected;
    size_t n;
    rx_msg_t msgs[MAX_MSGS];
} sub_t;

static char g_dir[64], g_conf[128];
static int g_port;
static pid_t g_broker = -1;
extern char **environ;

static int free_port(void)
{
    struct sockaddr_in sa;
    socklen_t sl = sizeof sa;
    int fd = socket(AF_INET, SOCK_STREAM, 0), port;

    memset(&sa, 0, sizeof sa);
    sa.sin_family = AF_INET;
    sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (fd < 0 || bind(fd, (struct sockaddr *)&sa, sizeof sa) != 0 ||
        getsockname(fd, (struct sockaddr *)&sa, &sl) != 0)
        return -1;
    port = ntohs(sa.sin_port);
    close(fd);
    return port;
}

static int port_open(void)
{
    struct sockaddr_in sa;
    int fd = socket(AF_INET, SOCK_STREAM, 0), ok;

    memset(&sa, 0, sizeof sa);
    sa.sin_family = AF_INET;
    sa.sin_port = htons((uint16_t)g_port);
    sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ok = connect(fd, (struct sockaddr *)&sa, sizeof sa) == 0;
    close(fd);
    return ok;
}

/* posix_spawn, not fork: a forked child hangs under qemu-user 7.2 (the cross test runs), while
 * posix_spawn's vfork-style clone works. mosquitto itself is a native program. */
static void start_broker(void)
{
    posix_spawn_file_actions_t fa;
    char log[160];
    char *argv[] = {"mosquitto", "-c", g_conf, NULL};
    int i;

    snprintf(log, sizeof log, "%s/broker.log", g_dir);
    assert_int_equal(posix_spawn_file_actions_init(&fa), 0);
    posix_spawn_file_actions_addopen(&fa, 1, log, O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    assert_int_equal(posix_spawn(&g_broker, MOSQUITTO_BIN, &fa, NULL, argv, environ), 0);
    posix_spawn_file_actions_destroy(&fa);
    for (i = 0; i < 500 && !port_open(); i++)
        usleep(10000);
    if (!port_open()) {
        char line[256];
        FILE *f = fopen(log, "r");

        while (f != NULL && fgets(line, sizeof line, f) != NULL)
            fprintf(stderr, "mosquitto: %s", line);
        if (f != NULL)
            fclose(f);
    }
    assert_true(port_open());
}

static void stop_broker(void)
{
    if (g_broker > 0) {
        kill(g_broker, SIGTERM);
        waitpid(g_broker, NULL, 0);
        g_broker = -1;
    }
}

static int setup(void **state)
{
    FILE *f;

    (void)state;
    if (access(MOSQUITTO_BIN, X_OK) != 0)
        return 0; /* the test skips */
    snprintf(g_dir, sizeof g_dir, "/tmp/trkd-mqtt-XXXXXX");
    if (mkdtemp(g_dir) == NULL)
        return -1;
    snprintf(g_conf, sizeof g_conf, "%s/mosquitto.conf", g_dir);
    g_port = free_port();
    f = fopen(g_conf, "w");
    if (f == NULL || g_port <= 0)
        return -1;
    fprintf(f, "listener %d 127.0.0.1\nallow_anonymous true\npersistence false\n", g_port);
    fclose(f);
    mosquitto_lib_init();
    return 0;
}

static int teardown(void **state)
{
    char p[160];

    (void)state;
    stop_broker();
    snprintf(p, sizeof p, "%s/broker.log", g_dir);
    unlink(p);
    unlink(g_conf);
    rmdir(g_dir);
    return 0;
}

static void sub_on_message(struct mosquitto *m, void *obj, const struct mosquitto_message *msg)
{
    sub_t *s = obj;
    rx_msg_t *r;

    (void)m;
    if (s->n == MAX_MSGS)
        return;
    r = &s->msgs[s->n++];
    snprintf(r->topic, sizeof r->topic, "%s", msg->topic);
    snprintf(r->payload, sizeof r->payload, "%.*s", msg->payloadlen, (const char *)msg->payload);
    r->retain = msg->retain;
}

static void sub_on_connect(struct mosquitto *m, void *obj, int rc)
{
    sub_t *s = obj;

    if (rc == 0) {
        mosquitto_subscribe(m, NULL, "trackd/#", 1);
        mosquitto_subscribe(m, NULL, "homeassistant/device_tracker/#", 1);
        s->connected = 1;
    }
}

static void sub_on_disconnect(struct mosquitto *m, void *obj, int rc)
{
    (void)m;
    (void)rc;
    ((sub_t *)obj)->connected = 0;
}

/* A subscriber; ca and user may be NULL (plain, anonymous). */
static sub_t *sub_new_opts(const char *id, const char *ca, const char *user, const char *pw)
{
    sub_t *s = calloc(1, sizeof *s);

    assert_non_null(s);
    s->mosq = mosquitto_new(id, true, s);
    assert_non_null(s->mosq);
    mosquitto_connect_callback_set(s->mosq, sub_on_connect);
    mosquitto_disconnect_callback_set(s->mosq, sub_on_disconnect);
    mosquitto_message_callback_set(s->mosq, sub_on_message);
    if (ca != NULL)
        assert_int_equal(mosquitto_tls_set(s->mosq, ca, NULL, NULL, NULL, NULL), MOSQ_ERR_SUCCESS);
    if (user != NULL)
        assert_int_equal(mosquitto_username_pw_set(s->mosq, user, pw), MOSQ_ERR_SUCCESS);
    assert_int_equal(mosquitto_connect(s->mosq, "127.0.0.1", g_port, 30), MOSQ_ERR_SUCCESS);
    return s;
}

static sub_t *sub_new(const char *id)
{
    return sub_new_opts(id, NULL, NULL, NULL);
}

static void sub_free(sub_t *s)
{
    mosquitto_disconnect(s->mosq);
    mosquitto_destroy(s->mosq);
    free(s);
}

/* Index of the last message on topic (with payload if not NULL) at or after from; -1. */
static int sub_find(const sub_t *s, size_t from, const char *topic, const char *payload)
{
    int found = -1;
    size_t i;

    for (i = from; i < s->n; i++)
        if (strcmp(s->msgs[i].topic, topic) == 0 &&
            (payload == NULL || strcmp(s->msgs[i].payload, payload) == 0))
            found = (int)i;
    return found;
}

static size_t sub_count(const sub_t *s, const char *topic)
{
    size_t i, c = 0;

    for (i = 0; i < s->n; i++)
        c += strcmp(s->msgs[i].topic, topic) == 0;
    return c;
}

/* One round: the publisher's poll()/handle, then the subscribers' loops. */
static void pump(trkd_mqtt_t *m, sub_t *a, sub_t *b)
{
    struct pollfd fds[1];
    size_t n = m != NULL ? trkd_mqtt_pollfds(m, fds, 1) : 0;
    int t = m != NULL ? trkd_mqtt_timeout_ms(m) : 10;

    poll(fds, (nfds_t)n, t < 10 ? t : 10);
    if (m != NULL)
        trkd_mqtt_handle(m, fds, n);
    if (a != NULL)
        mosquitto_loop(a->mosq, 0, 1);
    if (b != NULL)
        mosquitto_loop(b->mosq, 0, 1);
}

#define WAIT_UNTIL(cond, m, a, b)                                                                            \
    do {                                                                                                     \
        int r_;                                                                                              \
        for (r_ = 0; r_ < WAIT_ROUNDS && !(cond); r_++)                                                      \
            pump((m), (a), (b));                                                                             \
        assert_true(cond);                                                                                   \
    } while (0)

/* TRKD_TEST_VERBOSE=1 shows what the publisher logs. */
static void log_fn(void *user, trkd_log_level_t prio, const char *msg)
{
    (void)user;
    if (getenv("TRKD_TEST_VERBOSE") != NULL)
        fprintf(stderr, "log<%d> %s\n", prio, msg);
}

static trkd_mqtt_stats_t stats(const trkd_mqtt_t *m)
{
    trkd_mqtt_stats_t st;

    assert_int_equal(trkd_mqtt_stats(m, &st), TRK_OK);
    return st;
}

static trkd_position_t pos(const char *entity, const char *room, trkd_kind_t kind)
{
    trkd_position_t p;

    memset(&p, 0, sizeof p);
    snprintf(p.entity, sizeof p.entity, "%s", entity);
    snprintf(p.room, sizeof p.room, "%s", room);
    p.kind = kind;
    p.t_us = INT64_C(1765615384000000);
    p.x = 1.5f;
    p.y = 2.0f;
    p.heading_deg = 45.0f;
    p.n_tags = 1;
    p.n_aps = 4;
    return p;
}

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

/* Run a shell command (native tools: openssl, mosquitto_passwd); 0 on success. */
static int run_sh(char *cmd)
{
    char *argv[] = {"sh", "-c", cmd, NULL};
    pid_t pid;
    int st = -1;

    if (posix_spawn(&pid, "/bin/sh", NULL, NULL, argv, environ) != 0)
        return -1;
    waitpid(pid, &st, 0);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* TLS (the broker's self-signed certificate for 127.0.0.1 is the CA) and a password file:
 * a wrong password is refused and retried without blocking, the right one connects. */
static void test_mqtt_tls_password(void **state)
{
    char cmd[1024], ca[128], key[128], pwfile[128];
    trkd_mqtt_cfg_t cfg;
    trkd_mqtt_t *m = NULL;
    trkd_position_t p = pos("alice", "lab", TRKD_KIND_RT);
    sub_t *a;
    FILE *f;
    int i;

    (void)state;
    if (access(MOSQUITTO_BIN, X_OK) != 0 || access("/usr/bin/openssl", X_OK) != 0 ||
        access("/usr/bin/mosquitto_passwd", X_OK) != 0)
        skip();
    snprintf(ca, sizeof ca, "%s/server.crt", g_dir);
    snprintf(key, sizeof key, "%s/server.key", g_dir);
    snprintf(pwfile, sizeof pwfile, "%s/passwd", g_dir);
    snprintf(cmd, sizeof cmd,
             "openssl req -x509 -newkey rsa:2048 -nodes -days 2 -subj /CN=127.0.0.1 "
             "-addext subjectAltName=IP:127.0.0.1 -keyout %s -out %s >/dev/null 2>&1 && "
             "touch %s && mosquitto_passwd -b %s trackd s3cret >/dev/null 2>&1",
             key, ca, pwfile, pwfile);
    assert_int_equal(run_sh(cmd), 0);
    /* mosquitto started as root drops to its own user, which must read these test files */
    chmod(g_dir, 0755);
    chmod(ca, 0644);
    chmod(key, 0644);
    chmod(pwfile, 0644);
    f = fopen(g_conf, "w");
    assert_non_null(f);
    fprintf(f,
            "listener %d 127.0.0.1\ncafile %s\ncertfile %s\nkeyfile %s\n"
            "allow_anonymous false\npassword_file %s\npersistence false\n",
            g_port, ca, ca, key, pwfile);
    fclose(f);
    start_broker();

    memset(&cfg, 0, sizeof cfg);
    cfg.port = g_port;
    cfg.ca_file = ca;
    cfg.username = "trackd";
    cfg.password = "wrong";
    cfg.backoff_min_ms = 20;
    cfg.backoff_max_ms = 40;
    cfg.log.fn = log_fn;
    assert_int_equal(trkd_mqtt_open(&cfg, &m), TRK_OK);
    WAIT_UNTIL(stats(m).disconnects >= 2, m, NULL, NULL); /* refused, retried, refused */
    assert_int_equal(stats(m).connects, 0);
    trkd_mqtt_close(m);

    cfg.password = "s3cret";
    assert_int_equal(trkd_mqtt_open(&cfg, &m), TRK_OK);
    WAIT_UNTIL(stats(m).connected, m, NULL, NULL);
    a = sub_new_opts("test-sub-tls", ca, "trackd", "s3cret");
    assert_int_equal(trkd_mqtt_position(m, &p), TRK_OK);
    WAIT_UNTIL(sub_find(a, 0, "trackd/alice/state", "lab") >= 0, m, a, NULL);
    for (i = 0; i < 5; i++)
        pump(m, a, NULL);
    trkd_mqtt_close(m);
    sub_free(a);
    stop_broker();
    unlink(ca);
    unlink(key);
    unlink(pwfile);
}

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
        cmocka_unit_test_setup_teardown(test_mqtt_broker_roundtrip, setup, teardown),
        cmocka_unit_test_setup_teardown(test_mqtt_tls_password, setup, teardown),
        cmocka_unit_test(test_mqtt_bad_config),
        cmocka_unit_test(test_mqtt_no_broker),
        cmocka_unit_test(test_object_id),
    };
    signal(SIGPIPE, SIG_IGN);
    return cmocka_run_group_tests(tests, NULL, NULL);
}
