/* Raw-report publishing of an edge gateway: see rawpub.h. */
#include "rawpub.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

trk_status_t trkd_rawpub_init(trkd_rawpub_t *rp, const trkd_config_t *cfg)
{
    const trkd_rawpub_cfg_t *rc = &cfg->raw;
    const char *gw = rc->gateway[0] ? rc->gateway : cfg->mqtt_node_id[0] ? cfg->mqtt_node_id : "trackd";
    int n;

    memset(rp, 0, sizeof *rp);
    if (!cfg->mqtt_host[0] || !rc->enable)
        return TRK_OK;
    if (!trkd_rawrep_gw_ok(gw))
        return TRK_E_CONFIG;
    memcpy(rp->gateway, gw, strlen(gw) + 1);
    n = snprintf(rp->topic, sizeof rp->topic, "%s/raw/%s", cfg->mqtt_prefix, gw);
    /* "/<shard>" is added to it: keep room for 3 more characters. */
    if (n < 0 || (size_t)n + 4 >= sizeof rp->topic)
        return TRK_E_CONFIG;
    rp->shards = rc->shards ? rc->shards : 1;
    rp->batch_us = (int64_t)(rc->batch_ms ? rc->batch_ms : 100) * 1000;
    rp->qos = rc->qos;
    rp->b = calloc(rp->shards, sizeof *rp->b);
    if (!rp->b)
        return TRK_E_NOMEM;
    rp->on = 1;
    return TRK_OK;
}

static void prv_send(trkd_rawpub_t *rp, trkd_mqtt_t *m, unsigned k, int64_t now_us)
{
    trkd_rawpub_batch_t *b = &rp->b[k];
    char topic[TRKD_MQTT_TOPIC_MAX + 8], msg[TRKD_MQTT_PAYLOAD_MAX];
    size_t n = strlen(rp->topic), hl;

    if (b->len == 0)
        return;
    /* trkd_rawpub_init() left room for "/<shard>" (shards <= TRKD_RAWPUB_SHARDS_MAX). */
    memcpy(topic, rp->topic, n + 1);
    if (rp->shards > 1)
        snprintf(topic + n, sizeof topic - n, "/%u", k % 100u);
    if (trkd_rawrep_header(msg, sizeof msg, rp->gateway, b->t0_us, now_us, &hl) == TRK_OK) {
        memcpy(msg + hl, b->buf, b->len);
        if (m && trkd_mqtt_send(m, topic, msg, hl + b->len, rp->qos) == TRK_OK)
            rp->messages++;
    }
    b->len = 0;
}

void trkd_rawpub_add(trkd_rawpub_t *rp, trkd_mqtt_t *m, const trkd_rawrep_t *r, int64_t now_us)
{
    unsigned k;
    trkd_rawpub_batch_t *b;
    trk_status_t st;

    if (!rp->on)
        return;
    k = trkd_rawrep_shard(r->tag, r->tag_mode, rp->shards);
    b = &rp->b[k];
    for (int attempt = 0; attempt < 2; attempt++) {
        if (b->len == 0)
            b->t0_us = now_us;
        st = trkd_rawrep_append(b->buf, sizeof b->buf, &b->len, b->t0_us, r);
        if (st == TRK_OK) {
            rp->reports++;
            return;
        }
        if (st != TRK_E_NOMEM || b->len == 0)
            break;
        prv_send(rp, m, k, now_us); /* full: this report starts the next message */
    }
    rp->refused++;
}

void trkd_rawpub_tick(trkd_rawpub_t *rp, trkd_mqtt_t *m, int64_t now_us, int all)
{
    if (!rp->on)
        return;
    for (unsigned k = 0; k < rp->shards; k++)
        if (rp->b[k].len && (all || now_us - rp->b[k].t0_us >= rp->batch_us))
            prv_send(rp, m, k, now_us);
}

int trkd_rawpub_timeout_ms(const trkd_rawpub_t *rp, int64_t now_us)
{
    int64_t best = -1;

    for (unsigned k = 0; rp->on && k < rp->shards; k++)
        if (rp->b[k].len) {
            int64_t d = rp->b[k].t0_us + rp->batch_us - now_us;
            if (d < 0)
                d = 0;
            if (best < 0 || d < best)
                best = d;
        }
    return best < 0 ? -1 : (int)((best + 999) / 1000);
}

void trkd_rawpub_free(trkd_rawpub_t *rp)
{
    free(rp->b);
    rp->b = NULL;
    rp->on = 0;
}
