/* The MQTT publisher tests' harness (mqtt_harness.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include <arpa/inet.h>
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

#include "mqtt_harness.h"

char g_dir[64], g_conf[128];
int g_port;
static pid_t g_broker = -1;

int free_port(void)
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
void start_broker(void)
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

void stop_broker(void)
{
    if (g_broker > 0) {
        kill(g_broker, SIGTERM);
        waitpid(g_broker, NULL, 0);
        g_broker = -1;
    }
}

int setup(void **state)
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

int teardown(void **state)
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

sub_t *sub_new_opts(const char *id, const char *ca, const char *user, const char *pw)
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

sub_t *sub_new(const char *id)
{
    return sub_new_opts(id, NULL, NULL, NULL);
}

void sub_free(sub_t *s)
{
    mosquitto_disconnect(s->mosq);
    mosquitto_destroy(s->mosq);
    free(s);
}

int sub_find(const sub_t *s, size_t from, const char *topic, const char *payload)
{
    int found = -1;
    size_t i;

    for (i = from; i < s->n; i++)
        if (strcmp(s->msgs[i].topic, topic) == 0 &&
            (payload == NULL || strcmp(s->msgs[i].payload, payload) == 0))
            found = (int)i;
    return found;
}

size_t sub_count(const sub_t *s, const char *topic)
{
    size_t i, c = 0;

    for (i = 0; i < s->n; i++)
        c += strcmp(s->msgs[i].topic, topic) == 0;
    return c;
}

void pump(trkd_mqtt_t *m, sub_t *a, sub_t *b)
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

void log_fn(void *user, trkd_log_level_t prio, const char *msg)
{
    (void)user;
    if (getenv("TRKD_TEST_VERBOSE") != NULL)
        fprintf(stderr, "log<%d> %s\n", prio, msg);
}

trkd_mqtt_stats_t stats(const trkd_mqtt_t *m)
{
    trkd_mqtt_stats_t st;

    assert_int_equal(trkd_mqtt_stats(m, &st), TRK_OK);
    return st;
}

trkd_position_t pos(const char *entity, const char *room, trkd_kind_t kind)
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
