/* The MQTT source: see mqttsrc.h. */
#include "mqttsrc.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <mosquitto.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "app.h"
#include "gwtab.h"
#include "log.h"
#include "rawrep.h"
#include "source.h"

struct trkd_mqttsrc {
    struct mosquitto *mosq;
    int connected;    /* CONNACK 0 seen on this connection */
    const char *lost; /* why the connection ended, NULL while it lives */
    char lost_buf[128];
    char how[300]; /* "broker <host>:<port>" for the log */
    trkd_gwtab_t gw;
    trkd_xdedup_t dd;
    trkd_ratelimit_t rl_bad;
    uint64_t messages, bad_messages, bad_lines, reports, duplicates, other_shard;
};

static void prv_lost(struct trkd_mqttsrc *q, const char *what, int rc)
{
    if (q->lost)
        return;
    snprintf(q->lost_buf, sizeof q->lost_buf, "%s: %s", what,
             rc == MOSQ_ERR_ERRNO ? strerror(errno) : mosquitto_strerror(rc));
    q->lost = q->lost_buf;
}

static void prv_on_connect(struct mosquitto *mosq, void *obj, int rc)
{
    trkd_source_t *s = obj;
    struct trkd_mqttsrc *q = s->mq;

    if (rc != 0) {
        snprintf(q->lost_buf, sizeof q->lost_buf, "broker refused the connection: %s",
                 mosquitto_connack_string(rc));
        q->lost = q->lost_buf;
        return;
    }
    q->connected = 1;
    /* The gateways could not be heard while the broker was away: their silence counts anew. */
    for (unsigned i = 0; i < q->gw.n; i++)
        q->gw.gw[i].last_us = s->app->now_us;
    rc = mosquitto_subscribe(mosq, NULL, s->cfg.mqtt.topic, s->cfg.mqtt.qos);
    if (rc != MOSQ_ERR_SUCCESS)
        prv_lost(q, "subscribe", rc);
    else
        trkd_log(TRKD_LOG_INFO, "%s: connected to %s:%d, subscribed to %s", s->cfg.name, s->cfg.mqtt.host,
                 s->cfg.mqtt.port, s->cfg.mqtt.topic);
}

static void prv_on_disconnect(struct mosquitto *mosq, void *obj, int rc)
{
    trkd_source_t *s = obj;

    (void)mosq;
    prv_lost(s->mq, "connection lost", rc == 0 ? MOSQ_ERR_CONN_LOST : rc);
}

static void prv_gateway_news(trkd_source_t *s, const trkd_gw_t *g, int how)
{
    if (how == 2)
        trkd_log(TRKD_LOG_INFO, "%s: gateway %s heard (%u gateways)", s->cfg.name, g->id, s->mq->gw.n);
    else if (how == 1)
        trkd_log(TRKD_LOG_INFO, "%s: gateway %s heard again", s->cfg.name, g->id);
}

static void prv_report(trkd_source_t *s, trkd_gw_t *g, const trkd_rawrep_t *r)
{
    struct trkd_mqttsrc *q = s->mq;
    trkd_app_t *a = s->app;
    const trkd_mqttsrc_cfg_t *mc = &s->cfg.mqtt;
    trka_frame_t f;

    if (mc->shard_count > 1 && trkd_rawrep_shard(r->tag, r->tag_mode, mc->shard_count) != mc->shard_index) {
        q->other_shard++;
        return;
    }
    if (trkd_xdedup_check(&q->dd, r, a->now_us)) {
        q->duplicates++;
        g->duplicates++;
        return;
    }
    memset(&f, 0, sizeof f);
    f.tag = r->tag;
    f.tag_mode = r->tag_mode;
    f.rssi_dbm = r->rss_dbm;
    f.ap = r->ap;
    f.has_ap = 1;
    f.seq = r->seq;
    f.has_seq = r->has_seq;
    q->reports++;
    g->reports++;
    trkd_app_report(a, s, &f, trkd_gwtab_map(&q->gw, g, r->t_gw_us, a->now_us));
}

static void prv_bad(trkd_source_t *s, const char *topic, const char *err)
{
    struct trkd_mqttsrc *q = s->mq;
    uint64_t n = trkd_ratelimit_hit(&q->rl_bad, s->app->now_us);

    if (n)
        trkd_log(TRKD_LOG_WARN,
                 "%s: bad raw report on %s: %s (%" PRIu64 " bad lines or messages since the last "
                 "report; reported at most every %d s)",
                 s->cfg.name, topic, err, n, TRKD_GARBAGE_LOG_US / 1000000);
}

static void prv_on_message(struct mosquitto *mosq, void *obj, const struct mosquitto_message *msg)
{
    trkd_source_t *s = obj;
    struct trkd_mqttsrc *q = s->mq;
    trkd_rawrep_reader_t rd;
    trkd_rawrep_t r;
    trkd_gw_t *g;
    char err[160];
    int how = 0;
    trk_status_t st;

    (void)mosq;
    q->messages++;
    s->bytes += (uint64_t)msg->payloadlen;
    if (trkd_rawrep_open(&rd, msg->payload ? msg->payload : "", (size_t)msg->payloadlen, err, sizeof err) !=
        TRK_OK) {
        q->bad_messages++;
        prv_bad(s, msg->topic, err);
        return;
    }
    g = trkd_gwtab_heard(&q->gw, rd.gateway, s->app->now_us, &how);
    if (!g)
        return; /* more gateways than TRKD_GW_MAX: counted in the table */
    prv_gateway_news(s, g, how);
    trkd_gwtab_sent(&q->gw, g, rd.sent_us, s->app->now_us);
    trkd_registry_advance(&s->app->reg, s->app->now_us);
    while ((st = trkd_rawrep_next(&rd, &r, err, sizeof err)) != TRK_E_EMPTY) {
        if (st == TRK_OK) {
            prv_report(s, g, &r);
            continue;
        }
        q->bad_lines++;
        prv_bad(s, msg->topic, err);
    }
}

static trk_status_t prv_open(trkd_app_t *a, trkd_source_t *s, char *err, size_t errlen)
{
    const trkd_mqttsrc_cfg_t *mc = &s->cfg.mqtt;
    struct trkd_mqttsrc *q = s->mq;
    char id[TRKD_NAME_MAX + 32];
    int rc;

    if (!q) {
        q = s->mq = calloc(1, sizeof *q);
        if (!q) {
            snprintf(err, errlen, "out of memory");
            return TRK_E_NOMEM;
        }
        trkd_gwtab_init(&q->gw, mc->synced, (int64_t)llround(mc->silent_s * 1e6));
        trkd_xdedup_init(&q->dd, (int64_t)llround(a->cfg.dedup_s * 1e6));
        trkd_ratelimit_init(&q->rl_bad, TRKD_GARBAGE_LOG_US);
        mosquitto_lib_init();
    }
    q->connected = 0;
    q->lost = NULL;
    /* With the pid: two trackers of one source name (shards, a test) must not take each
     * other's session over, which a broker does for equal client ids. */
    snprintf(id, sizeof id, "trackd-%s-%ld", s->cfg.name, (long)getpid());
    q->mosq = mosquitto_new(mc->client_id[0] ? mc->client_id : id, true, s);
    if (!q->mosq) {
        snprintf(err, errlen, "mosquitto_new: %s", strerror(errno));
        return TRK_E_NOMEM;
    }
    mosquitto_connect_callback_set(q->mosq, prv_on_connect);
    mosquitto_disconnect_callback_set(q->mosq, prv_on_disconnect);
    mosquitto_message_callback_set(q->mosq, prv_on_message);
    /* MQTT 5 is what $share/<group>/<topic> subscriptions are specified for (mosquitto
     * >= 1.6 also serves them to 3.1.1 clients); nothing here needs v5 properties. */
    mosquitto_int_option(q->mosq, MOSQ_OPT_PROTOCOL_VERSION, MQTT_PROTOCOL_V311);
    rc = mc->username[0]
             ? mosquitto_username_pw_set(q->mosq, mc->username, mc->password[0] ? mc->password : NULL)
             : MOSQ_ERR_SUCCESS;
    if (rc == MOSQ_ERR_SUCCESS && mc->cafile[0])
        rc = mosquitto_tls_set(q->mosq, mc->cafile, NULL, NULL, NULL, NULL);
    if (rc == MOSQ_ERR_SUCCESS)
        rc = mosquitto_connect_async(q->mosq, mc->host, mc->port, mc->keepalive_s);
    if (rc != MOSQ_ERR_SUCCESS || mosquitto_socket(q->mosq) < 0) {
        snprintf(err, errlen, "broker %s:%d: %s", mc->host, mc->port,
                 rc == MOSQ_ERR_ERRNO ? strerror(errno) : mosquitto_strerror(rc));
        mosquitto_destroy(q->mosq);
        q->mosq = NULL;
        return TRK_E_IO;
    }
    s->fd = mosquitto_socket(q->mosq);
    snprintf(q->how, sizeof q->how, "broker %s:%d", mc->host, mc->port);
    s->how = q->how;
    return TRK_OK;
}

static short prv_events(const trkd_source_t *s)
{
    return (short)(POLLIN | (s->mq && s->mq->mosq && mosquitto_want_write(s->mq->mosq) ? POLLOUT : 0));
}

static const char *prv_service(trkd_source_t *s, short revents, int64_t now_us)
{
    struct trkd_mqttsrc *q = s->mq;
    trkd_gw_t *g;
    int rc = MOSQ_ERR_SUCCESS;

    if (!q || !q->mosq)
        return "no client";
    if (revents & (POLLIN | POLLHUP | POLLERR))
        rc = mosquitto_loop_read(q->mosq, 64);
    if (rc == MOSQ_ERR_SUCCESS && !q->lost && (revents & POLLOUT))
        rc = mosquitto_loop_write(q->mosq, 1);
    if (rc == MOSQ_ERR_SUCCESS && !q->lost)
        rc = mosquitto_loop_misc(q->mosq);
    if (rc != MOSQ_ERR_SUCCESS)
        prv_lost(q, "connection", rc);
    if (q->lost)
        return q->lost;
    s->fd = mosquitto_socket(q->mosq);
    /* A silent gateway is an unplugged port: its APs stop, which the tracker sees as such. */
    while (q->connected && (g = trkd_gwtab_silence(&q->gw, now_us)) != NULL)
        trkd_log(TRKD_LOG_WARN, "%s: gateway %s silent for %g s; its readings resume when it is heard again",
                 s->cfg.name, g->id, (double)q->gw.silent_us / 1e6);
    return NULL;
}

static void prv_close(trkd_source_t *s)
{
    struct trkd_mqttsrc *q = s->mq;

    if (q && q->mosq) {
        if (!q->lost)
            (void)mosquitto_disconnect(q->mosq);
        mosquitto_destroy(q->mosq);
        q->mosq = NULL;
    }
    s->fd = -1;
}

static void prv_destroy(trkd_source_t *s)
{
    prv_close(s);
    free(s->mq);
    s->mq = NULL;
}

static void prv_stats(const trkd_source_t *s)
{
    const struct trkd_mqttsrc *q = s->mq;

    if (!q)
        return;
    trkd_log(TRKD_LOG_INFO,
             "%s: %" PRIu64 " messages (%" PRIu64 " bytes, %" PRIu64 " bad), %" PRIu64 " reports, %" PRIu64
             " bad lines, %" PRIu64 " copies via another gateway, %" PRIu64
             " of other shards; %u gateways (%" PRIu64 " refused)",
             s->cfg.name, q->messages, s->bytes, q->bad_messages, q->reports, q->bad_lines, q->duplicates,
             q->other_shard, q->gw.n, q->gw.refused);
    for (unsigned i = 0; i < q->gw.n; i++) {
        const trkd_gw_t *g = &q->gw.gw[i];
        trkd_log(TRKD_LOG_INFO,
                 "%s: gateway %s: %" PRIu64 " messages, %" PRIu64 " reports, %" PRIu64 " copies, %" PRIu64
                 " silences%s",
                 s->cfg.name, g->id, g->messages, g->reports, g->duplicates, g->silences,
                 g->silent ? " (silent now)" : "");
    }
}

static const trkd_source_ops_t k_mqtt = {"mqtt",      TRKD_SRCF_REOPEN | TRKD_SRCF_REPORTS,
                                         1,           prv_open,
                                         NULL,        NULL,
                                         prv_close,   prv_events,
                                         prv_service, prv_destroy,
                                         prv_stats};

void trkd_mqttsrc_json(const trkd_source_t *s, cJSON *so)
{
    const struct trkd_mqttsrc *q = s->mq;
    cJSON *arr;

    if (!q || !so)
        return;
    cJSON_AddNumberToObject(so, "messages", (double)q->messages);
    cJSON_AddNumberToObject(so, "bad_messages", (double)q->bad_messages);
    cJSON_AddNumberToObject(so, "bad_lines", (double)q->bad_lines);
    cJSON_AddNumberToObject(so, "copies", (double)q->duplicates);
    cJSON_AddNumberToObject(so, "other_shard", (double)q->other_shard);
    arr = cJSON_AddArrayToObject(so, "gateways");
    for (unsigned i = 0; arr && i < q->gw.n; i++) {
        const trkd_gw_t *g = &q->gw.gw[i];
        cJSON *go = cJSON_CreateObject();
        if (!go || !cJSON_AddItemToArray(arr, go)) {
            cJSON_Delete(go);
            return;
        }
        cJSON_AddStringToObject(go, "id", g->id);
        cJSON_AddBoolToObject(go, "silent", g->silent);
        cJSON_AddNumberToObject(go, "messages", (double)g->messages);
        cJSON_AddNumberToObject(go, "reports", (double)g->reports);
        cJSON_AddNumberToObject(go, "copies", (double)g->duplicates);
        cJSON_AddNumberToObject(go, "silences", (double)g->silences);
    }
}

size_t trkd_mqttsrc_mem(void)
{
    return sizeof(struct trkd_mqttsrc);
}

const trkd_source_ops_t *trkd_mqttsrc_ops(void)
{
    return &k_mqtt;
}
