/* The MQTT publisher tests' harness (test_publish_mqtt*.c): a real mosquitto broker on a free
 * loopback port, libmosquitto subscribers that record what they receive, and the pump that
 * drives publisher and subscribers. Every wait is bounded (WAIT_ROUNDS x 10 ms). */
#ifndef TRKD_TEST_MQTT_HARNESS_H
#define TRKD_TEST_MQTT_HARNESS_H

#include <stddef.h>
#include <sys/types.h>

#include <mosquitto.h>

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

/* The test's directory, its broker configuration file and the broker's port (set by setup). */
extern char g_dir[64], g_conf[128];
extern int g_port;
extern char **environ;

/* A free loopback TCP port; -1 on error. */
int free_port(void);
/* Starts mosquitto with g_conf (asserts that it listens on g_port); stops it if running. */
void start_broker(void);
void stop_broker(void);
/* cmocka per-test setup (a directory and a plain anonymous broker configuration; nothing
 * when mosquitto is not installed: the test skips) and teardown (stops the broker). */
int setup(void **state);
int teardown(void **state);

/* A subscriber to trackd/# and homeassistant/device_tracker/#; ca and user may be NULL
 * (plain, anonymous). */
sub_t *sub_new_opts(const char *id, const char *ca, const char *user, const char *pw);
sub_t *sub_new(const char *id);
void sub_free(sub_t *s);
/* Index of the last message on topic (with payload if not NULL) at or after from; -1. */
int sub_find(const sub_t *s, size_t from, const char *topic, const char *payload);
size_t sub_count(const sub_t *s, const char *topic);

/* One round: the publisher's poll()/handle, then the subscribers' loops (each may be NULL). */
void pump(trkd_mqtt_t *m, sub_t *a, sub_t *b);

#define WAIT_UNTIL(cond, m, a, b)                                                                            \
    do {                                                                                                     \
        int r_;                                                                                              \
        for (r_ = 0; r_ < WAIT_ROUNDS && !(cond); r_++)                                                      \
            pump((m), (a), (b));                                                                             \
        assert_true(cond);                                                                                   \
    } while (0)

/* The publisher's log; TRKD_TEST_VERBOSE=1 shows it. */
void log_fn(void *user, trkd_log_level_t prio, const char *msg);
/* The publisher's counters (asserts TRK_OK). */
trkd_mqtt_stats_t stats(const trkd_mqtt_t *m);
/* A position of entity in room (empty: outside any room) of the given kind. */
trkd_position_t pos(const char *entity, const char *room, trkd_kind_t kind);

#endif
