#include "mqtt.h"

#include <errno.h>
#include <inttypes.h>
#include <mosquitto.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "json.h"
#include "mqtt_int.h"

#ifndef TRKD_RELEASE
#define TRKD_RELEASE "unknown"
#endif

static int64_t prv_now_ms(void)
{
    struct timespec ts;

    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000 + ts.tv_nsec / 1000000;
}

/* Hand one message to libmosquitto, remembering QoS 1 ids until the broker acknowledges. */
int trkd_mqtt_publish_now_(trkd_mqtt_t *m, const char *topic, const void *payload, size_t len, int qos,
                           int retain)
{
    int mid = 0;

    if (mosquitto_publish(m->mosq, &mid, topic, (int)len, payload, qos, retain != 0) != MOSQ_ERR_SUCCESS)
        return -1;
    m->st.published++;
    if (qos > 0 && m->n_inflight < INFLIGHT_MAX) {
        for (unsigned i = 0; i < INFLIGHT_MAX; i++)
            if (m->inflight[i] == 0) {
                m->inflight[i] = mid;
                m->n_inflight++;
                break;
            }
    }
    return 0;
}

/* The connection takes a message now: connected, socket not backed up, not too many
 * unacknowledged ones (a hung broker stops acknowledging long before TCP notices). */
static int prv_can_send(const trkd_mqtt_t *m)
{
    return m->state == ST_CONNECTED && !mosquitto_want_write(m->mosq) && m->n_inflight < INFLIGHT_MAX;
}

/* Losses in the queue are logged, at most every QUEUE_LOG_MS, with the counts since. */
static void prv_log_queue(trkd_mqtt_t *m)
{
    uint64_t d = m->queue.dropped - m->dropped_logged, r = m->queue.superseded - m->superseded_logged;
    int64_t now = prv_now_ms();

    if (d == 0 && r == 0)
        return;
    if (m->queue_logged_ms != 0 && now - m->queue_logged_ms < QUEUE_LOG_MS)
        return;
    if (d > 0)
        trkd_pub_logf(&m->log, TRKD_LOG_WARN,
                      "mqtt: queue full (%zu messages): %" PRIu64 " oldest messages "
                      "dropped, %" PRIu64
                      " replaced by newer ones of their topic (reported at most every %d s)",
                      m->queue.cap, d, r, QUEUE_LOG_MS / 1000);
    else
        trkd_pub_logf(&m->log, TRKD_LOG_INFO,
                      "mqtt: broker not taking messages: %" PRIu64 " queued retained "
                      "messages replaced by newer ones of their topic (nothing lost)",
                      r);
    m->dropped_logged = m->queue.dropped;
    m->superseded_logged = m->queue.superseded;
    m->queue_logged_ms = now;
}

/* Hand a message to libmosquitto if the connection takes it now, else queue it. */
void trkd_mqtt_send_or_queue_(trkd_mqtt_t *m, const char *topic, const char *payload, size_t len, int qos,
                              int retain)
{
    if (prv_can_send(m) && m->queue.count == 0 &&
        trkd_mqtt_publish_now_(m, topic, payload, len, qos, retain) == 0)
        return;
    if (trkd_mqtt_queue_push(&m->queue, topic, payload, len, qos, retain) != TRK_OK)
        trkd_pub_logf(&m->log, TRKD_LOG_WARN, "mqtt: message for %s too long, not sent", topic);
    prv_log_queue(m);
}

/* Send queued messages while the connection takes them. */
static void prv_drain_queue(trkd_mqtt_t *m)
{
    const trkd_mqtt_msg_t *q;

    while (prv_can_send(m) && (q = trkd_mqtt_queue_front(&m->queue)) != NULL) {
        if (trkd_mqtt_publish_now_(m, q->topic, q->payload, q->len, q->qos, q->retain) != 0)
            return;
        trkd_mqtt_queue_pop(&m->queue);
    }
}

static void prv_on_publish(struct mosquitto *mosq, void *obj, int mid)
{
    trkd_mqtt_t *m = obj;

    (void)mosq;
    for (unsigned i = 0; i < INFLIGHT_MAX && m->n_inflight > 0; i++)
        if (m->inflight[i] == mid) {
            m->inflight[i] = 0;
            m->n_inflight--;
            return;
        }
}

/* The delay doubles up to backoff_max; each wait is drawn from [delay/2, delay] so that
 * gateways that lost the same broker do not all come back in the same millisecond. */
static void prv_schedule_retry(trkd_mqtt_t *m)
{
    unsigned wait;

    m->rng ^= m->rng << 13;
    m->rng ^= m->rng >> 17;
    m->rng ^= m->rng << 5;
    wait = m->backoff / 2 + (m->backoff / 2 ? m->rng % (m->backoff / 2 + 1) : 0);
    m->state = ST_WAIT;
    m->retry_at_ms = prv_now_ms() + wait;
    trkd_pub_logf(&m->log, TRKD_LOG_INFO, "mqtt: retrying in %u ms", wait);
    m->backoff = m->backoff >= m->backoff_max / 2 ? m->backoff_max : m->backoff * 2;
}

static void prv_on_connect(struct mosquitto *mosq, void *obj, int rc)
{
    trkd_mqtt_t *m = obj;

    if (rc != 0) {
        /* The library closes the socket and reports a disconnect next; only explain why. */
        trkd_pub_logf(&m->log, TRKD_LOG_ERROR, "mqtt: broker refused the connection: %s",
                      mosquitto_connack_string(rc));
        return;
    }
    m->state = ST_CONNECTED;
    m->backoff = m->backoff_min;
    m->st.connected = 1;
    m->st.connects++;
    /* A new connection opens the window again: with a clean session the broker forgot what
     * it had not acknowledged; with a persistent one libmosquitto resends those, and an ack
     * that never comes must not close the window for good. */
    memset(m->inflight, 0, sizeof m->inflight);
    m->n_inflight = 0;
    trkd_pub_logf(&m->log, TRKD_LOG_INFO, "mqtt: connected%s", m->persistent ? " (persistent session)" : "");
    (void)trkd_mqtt_publish_now_(m, m->avail_topic, "online", 6, 1, 1);
    if (m->disc[0] != '\0')
        mosquitto_subscribe(mosq, NULL, m->status_topic, 1);
    trkd_mqtt_send_all_discovery_(m);
    prv_drain_queue(m);
}

static void prv_on_disconnect(struct mosquitto *mosq, void *obj, int rc)
{
    trkd_mqtt_t *m = obj;

    (void)mosq;
    if (m->state == ST_WAIT)
        return;
    m->st.connected = 0;
    m->st.disconnects++;
    trkd_pub_logf(&m->log, TRKD_LOG_WARN, "mqtt: connection lost (%s)",
                  rc == MOSQ_ERR_ERRNO ? strerror(errno) : mosquitto_strerror(rc));
    prv_schedule_retry(m);
}

static void prv_on_message(struct mosquitto *mosq, void *obj, const struct mosquitto_message *msg)
{
    trkd_mqtt_t *m = obj;

    (void)mosq;
    if (strcmp(msg->topic, m->status_topic) == 0 && msg->payloadlen == 6 &&
        memcmp(msg->payload, "online", 6) == 0) {
        trkd_pub_logf(&m->log, TRKD_LOG_INFO, "mqtt: Home Assistant online, resending discovery");
        trkd_mqtt_send_all_discovery_(m);
    }
}

static void prv_try_connect(trkd_mqtt_t *m, int first, const char *host, int port, int keepalive)
{
    int rc =
        first ? mosquitto_connect_async(m->mosq, host, port, keepalive) : mosquitto_reconnect_async(m->mosq);

    if (rc == MOSQ_ERR_SUCCESS) {
        m->state = ST_CONNECTING;
        return;
    }
    trkd_pub_logf(&m->log, TRKD_LOG_WARN, "mqtt: cannot connect: %s",
                  rc == MOSQ_ERR_ERRNO ? strerror(errno) : mosquitto_strerror(rc));
    prv_schedule_retry(m);
}

static trk_status_t prv_copy_str(char *dst, size_t cap, const char *src, const char *dflt)
{
    const char *s = src != NULL ? src : dflt;

    if (strlen(s) >= cap)
        return TRK_E_CONFIG;
    strcpy(dst, s);
    return TRK_OK;
}

static trk_status_t prv_configure(trkd_mqtt_t *m, const trkd_mqtt_cfg_t *cfg)
{
    int tls = cfg->ca_file != NULL || cfg->ca_path != NULL;
    int rc;

    if (cfg->qos < 0 || cfg->qos > 1 || cfg->port < 0 || cfg->port > 65535 ||
        (cfg->cert_file != NULL) != (cfg->key_file != NULL) ||
        (cfg->password != NULL && cfg->username == NULL) ||
        (cfg->kinds & ~(TRKD_MQTT_KIND_RT | TRKD_MQTT_KIND_SMOOTHED)) != 0)
        return TRK_E_CONFIG;
    if (prv_copy_str(m->base, sizeof m->base, cfg->base_topic, "trackd") != TRK_OK ||
        prv_copy_str(m->node, sizeof m->node, cfg->node_id, "trackd") != TRK_OK ||
        prv_copy_str(m->disc, sizeof m->disc, cfg->discovery_prefix, "homeassistant") != TRK_OK ||
        prv_copy_str(m->release, sizeof m->release, cfg->release, TRKD_RELEASE) != TRK_OK ||
        m->base[0] == '\0' || !trkd_mqtt_clean_prefix(m->base, sizeof m->base) ||
        !trkd_mqtt_clean_prefix(m->disc, sizeof m->disc) || !trkd_mqtt_clean_id(m->node))
        return TRK_E_CONFIG;
    snprintf(m->avail_topic, sizeof m->avail_topic, "%s/availability", m->base);
    snprintf(m->status_topic, sizeof m->status_topic, "%s/status", m->disc);
    m->qos = cfg->qos;
    m->kinds = cfg->kinds ? cfg->kinds : TRKD_MQTT_KIND_RT;
    m->backoff_min = cfg->backoff_min_ms ? cfg->backoff_min_ms : 1000;
    m->backoff_max = cfg->backoff_max_ms ? cfg->backoff_max_ms : 15000;
    if (m->backoff_max < m->backoff_min)
        m->backoff_max = m->backoff_min;
    m->backoff = m->backoff_min;
    mosquitto_int_option(m->mosq, MOSQ_OPT_PROTOCOL_VERSION, MQTT_PROTOCOL_V311);
    (void)mosquitto_max_inflight_messages_set(m->mosq, INFLIGHT_MAX);
    if (cfg->username != NULL &&
        mosquitto_username_pw_set(m->mosq, cfg->username, cfg->password) != MOSQ_ERR_SUCCESS)
        return TRK_E_CONFIG;
    if (tls) {
        rc = mosquitto_tls_set(m->mosq, cfg->ca_file, cfg->ca_path, cfg->cert_file, cfg->key_file, NULL);
        if (rc == MOSQ_ERR_NOT_SUPPORTED)
            return TRK_E_UNSUPPORTED;
        if (rc != MOSQ_ERR_SUCCESS) {
            trkd_pub_logf(&m->log, TRKD_LOG_ERROR, "mqtt: TLS settings rejected: %s", mosquitto_strerror(rc));
            return TRK_E_CONFIG;
        }
    } else if (cfg->cert_file != NULL) {
        return TRK_E_CONFIG;
    }
    if (mosquitto_will_set(m->mosq, m->avail_topic, 7, "offline", 1, true) != MOSQ_ERR_SUCCESS)
        return TRK_E_CONFIG;
    return TRK_OK;
}

trk_status_t trkd_mqtt_open(const trkd_mqtt_cfg_t *cfg, trkd_mqtt_t **out)
{
    trkd_mqtt_t *m;
    char client_id[NAME_MAX_ + 8];
    trk_status_t st;
    int tls;

    if (cfg == NULL || out == NULL)
        return TRK_E_ARG;
    *out = NULL;
    m = calloc(1, sizeof *m);
    if (m == NULL)
        return TRK_E_NOMEM;
    m->log = cfg->log;
    m->max_entities = cfg->max_entities ? cfg->max_entities : 256;
    m->entities = calloc(m->max_entities, sizeof *m->entities);
    st = m->entities != NULL ? trkd_mqtt_queue_init(&m->queue, cfg->queue_max ? cfg->queue_max : 256)
                             : TRK_E_NOMEM;
    if (st == TRK_OK) {
        mosquitto_lib_init();
        snprintf(client_id, sizeof client_id, "trackd-%.*s", NAME_MAX_ - 1,
                 cfg->node_id ? cfg->node_id : "trackd");
        /* A persistent session needs the same client id at every connect: the configured
         * one, or trackd-<node_id>, never a random one. */
        m->persistent = cfg->persistent != 0;
        m->rng = (uint32_t)prv_now_ms() | 1u;
        m->mosq = mosquitto_new(cfg->client_id ? cfg->client_id : client_id, !m->persistent, m);
        st = m->mosq != NULL ? prv_configure(m, cfg) : TRK_E_NOMEM;
    }
    if (st != TRK_OK) {
        if (st == TRK_E_CONFIG)
            trkd_pub_logf(&m->log, TRKD_LOG_ERROR, "mqtt: invalid settings");
        trkd_mqtt_close(m);
        return st;
    }
    mosquitto_connect_callback_set(m->mosq, prv_on_connect);
    mosquitto_disconnect_callback_set(m->mosq, prv_on_disconnect);
    mosquitto_message_callback_set(m->mosq, prv_on_message);
    mosquitto_publish_callback_set(m->mosq, prv_on_publish);
    tls = cfg->ca_file != NULL || cfg->ca_path != NULL;
    m->state = ST_WAIT;
    prv_try_connect(m, 1, cfg->host ? cfg->host : "127.0.0.1", cfg->port ? cfg->port : (tls ? 8883 : 1883),
                    cfg->keepalive_s > 0 ? cfg->keepalive_s : 15);
    *out = m;
    return TRK_OK;
}

/* At shutdown only: hand the queue to the connection and wait until the broker has
 * acknowledged every QoS 1 message, for at most 10 x 50 ms; the last positions are the
 * ones a consumer keeps (retained), so they are worth this wait. (Disconnecting right after
 * the last QoS 1 PUBLISH was seen to lose it with libmosquitto 2.0.11.) */
static void prv_drain_bounded(trkd_mqtt_t *m)
{
    for (int i = 0; i < 10 && m->state == ST_CONNECTED; i++) {
        struct pollfd p = {mosquitto_socket(m->mosq), POLLIN, 0};

        prv_drain_queue(m);
        if (m->queue.count == 0 && !mosquitto_want_write(m->mosq) && m->n_inflight == 0)
            return;
        if (mosquitto_want_write(m->mosq))
            p.events |= POLLOUT;
        if (poll(&p, 1, 50) <= 0)
            continue;
        if (p.revents & (POLLIN | POLLHUP | POLLERR))
            mosquitto_loop_read(m->mosq, 1);
        if (m->state == ST_CONNECTED && (p.revents & POLLOUT))
            mosquitto_loop_write(m->mosq, 1);
    }
    if (m->queue.count > 0)
        trkd_pub_logf(&m->log, TRKD_LOG_WARN, "mqtt: %zu queued messages not sent at exit", m->queue.count);
}

/* At shutdown only: wait up to 10 x 50 ms for the socket to take what is pending. */
static void prv_flush_bounded(trkd_mqtt_t *m)
{
    int i;

    for (i = 0; i < 10 && mosquitto_want_write(m->mosq); i++) {
        struct pollfd p = {mosquitto_socket(m->mosq), POLLOUT, 0};
        if (poll(&p, 1, 50) > 0)
            mosquitto_loop_write(m->mosq, 1);
    }
}

void trkd_mqtt_close(trkd_mqtt_t *m)
{

    if (m == NULL)
        return;
    if (m->mosq != NULL) {
        prv_drain_bounded(m);
        if (m->state == ST_CONNECTED) {
            (void)trkd_mqtt_publish_now_(m, m->avail_topic, "offline", 7, 1, 1);
            /* Give the socket a bounded chance to take "offline" before DISCONNECT (after
             * which the broker no longer sends the will). */
            prv_flush_bounded(m);
            m->state = ST_WAIT;
            mosquitto_disconnect(m->mosq);
            prv_flush_bounded(m);
        }
        mosquitto_destroy(m->mosq);
    }
    trkd_mqtt_queue_free(&m->queue);
    free(m->entities);
    free(m);
}

trk_status_t trkd_mqtt_send(trkd_mqtt_t *m, const char *topic, const void *payload, size_t len, int qos)
{
    if (m == NULL || topic == NULL || payload == NULL || qos < 0 || qos > 1 ||
        strlen(topic) >= TRKD_MQTT_TOPIC_MAX || len > TRKD_MQTT_PAYLOAD_MAX)
        return TRK_E_ARG;
    trkd_mqtt_send_or_queue_(m, topic, (const char *)payload, len, qos, 0);
    return TRK_OK;
}

size_t trkd_mqtt_pollfds(const trkd_mqtt_t *m, struct pollfd *fds, size_t cap)
{
    int fd;

    if (m == NULL || m->state == ST_WAIT)
        return 0;
    fd = mosquitto_socket(m->mosq);
    if (fd < 0)
        return 0;
    if (cap > 0) {
        fds[0].fd = fd;
        fds[0].events = (short)(POLLIN | (mosquitto_want_write(m->mosq) ? POLLOUT : 0));
        fds[0].revents = 0;
    }
    return 1;
}

int trkd_mqtt_timeout_ms(const trkd_mqtt_t *m)
{
    int64_t d;

    if (m == NULL)
        return 1000;
    if (m->state != ST_WAIT)
        return 1000; /* keepalive is checked by mosquitto_loop_misc() at this pace */
    d = m->retry_at_ms - prv_now_ms();
    return d < 0 ? 0 : d > 1000 ? 1000 : (int)d;
}

void trkd_mqtt_handle(trkd_mqtt_t *m, const struct pollfd *fds, size_t n)
{
    size_t k;
    int fd;

    if (m == NULL)
        return;
    if (m->state == ST_WAIT) {
        if (prv_now_ms() >= m->retry_at_ms)
            prv_try_connect(m, 0, NULL, 0, 0);
        return;
    }
    fd = mosquitto_socket(m->mosq);
    for (k = 0; fds != NULL && k < n && m->state != ST_WAIT; k++) {
        if (fds[k].fd != fd || fd < 0 || fds[k].revents == 0)
            continue;
        if (fds[k].revents & (POLLIN | POLLHUP | POLLERR))
            mosquitto_loop_read(m->mosq, 1);
        if (m->state != ST_WAIT && (fds[k].revents & POLLOUT))
            mosquitto_loop_write(m->mosq, 1);
    }
    if (m->state != ST_WAIT)
        mosquitto_loop_misc(m->mosq);
    if (m->state == ST_CONNECTED)
        prv_drain_queue(m);
}

trk_status_t trkd_mqtt_stats(const trkd_mqtt_t *m, trkd_mqtt_stats_t *st)
{
    if (m == NULL || st == NULL)
        return TRK_E_ARG;
    *st = m->st;
    st->queued = m->queue.count;
    st->dropped = m->queue.dropped;
    st->superseded = m->queue.superseded;
    st->entities = m->n_entities;
    return TRK_OK;
}
