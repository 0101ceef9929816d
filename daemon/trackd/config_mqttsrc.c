/* The MQTT source entries and output.mqtt.raw_reports of the config (docs/config.md): their
 * own file, so config.c stays one parser per concern. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "config_int.h"
#include "doc.h"
#include "rawrep.h"

/* Optional string member into a fixed array; absent leaves @p out as it is. */
static trk_status_t prv_copy(trkd_ctx_t *cx, const trkd_node_t *n, const char *key, char *out, size_t cap)
{
    const char *s = NULL;
    trk_status_t st = trkd_get_string(cx, n, key, 0, NULL, &s);

    if (st == TRK_OK && s != NULL) {
        if (strlen(s) >= cap)
            return trkd_fail(cx, trkd_map_get(n, key), "longer than %zu characters", cap - 1);
        memcpy(out, s, strlen(s) + 1);
    }
    return st;
}

/* Seconds in (lo, hi]. */
static trk_status_t prv_seconds(trkd_ctx_t *cx, const trkd_node_t *n, const char *key, double lo, double hi,
                                double *v)
{
    trk_status_t st = trkd_get_double(cx, n, key, 0, *v, v);

    if (st == TRK_OK && !(*v > lo && *v <= hi))
        return trkd_fail(cx, trkd_map_get(n, key), "expected seconds in (%g, %g], got %g", lo, hi, *v);
    return st;
}

/* Source names go into logs, capture headers and client ids: the alphabet config.c allows
 * (1..31 of A-Z a-z 0-9 _ . : -). */
static int prv_source_name_ok(const char *s)
{
    size_t n = strlen(s);

    return n > 0 && n < TRKD_NAME_MAX &&
           strspn(s, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_.:-") == n;
}

/* An int member in [lo, hi] (default def) into *out. */
static trk_status_t prv_int(trkd_ctx_t *cx, const trkd_node_t *n, const char *key, int64_t lo, int64_t hi,
                            int64_t def, int *out)
{
    int64_t v;
    trk_status_t st = trkd_get_int(cx, n, key, 0, lo, hi, def, &v);

    if (st == TRK_OK)
        *out = (int)v;
    return st;
}

static trk_status_t prv_shard(trkd_ctx_t *cx, trkd_mqttsrc_cfg_t *m, const trkd_node_t *n)
{
    static const char *const keys[] = {"index", "count", NULL};
    int64_t v;
    trk_status_t st;

    if ((st = trkd_expect(cx, n, TRKD_MAP)) != TRK_OK || (st = trkd_check_keys(cx, n, keys)) != TRK_OK ||
        (st = trkd_get_int(cx, n, "count", 1, 1, 4096, 1, &v)) != TRK_OK)
        return st;
    m->shard_count = (unsigned)v;
    if ((st = trkd_get_int(cx, n, "index", 1, 0, 4095, 0, &v)) != TRK_OK)
        return st;
    if (v >= (int64_t)m->shard_count)
        return trkd_fail(cx, trkd_map_get(n, "index"), "must be below count (%u)", m->shard_count);
    m->shard_index = (unsigned)v;
    return TRK_OK;
}

trk_status_t trkd_config_mqtt_source(trkd_ctx_t *cx, trkd_config_t *c, const trkd_node_t *n, unsigned idx)
{
    static const char *const keys[] = {"name",      "type",     "host",         "port",      "topic",
                                       "username",  "password", "cafile",       "client_id", "qos",
                                       "keepalive", "clock",    "silent_after", "shard",     NULL};
    trkd_source_cfg_t *s = &c->sources[idx];
    trkd_mqttsrc_cfg_t *m = &s->mqtt;
    const trkd_node_t *k;
    const char *clk = "map", *name = NULL;
    trk_status_t st;

    memset(s, 0, sizeof *s);
    s->line = n->line;
    s->type = TRKD_SRC_MQTT;
    snprintf(m->host, sizeof m->host, "127.0.0.1");
    snprintf(m->topic, sizeof m->topic, "trackd/raw/#");
    m->silent_s = 5.0;
    m->shard_count = 1;
    if ((st = trkd_check_keys(cx, n, keys)) != TRK_OK ||
        (st = trkd_get_string(cx, n, "name", 1, NULL, &name)) != TRK_OK ||
        (st = prv_copy(cx, n, "name", s->name, sizeof s->name)) != TRK_OK)
        return st;
    if (!prv_source_name_ok(s->name))
        return trkd_fail(cx, trkd_map_get(n, "name"),
                         "'%s' is not a valid name (1..31 of A-Z a-z 0-9 _ . : -)", s->name);
    for (unsigned i = 0; i < idx; i++)
        if (strcmp(c->sources[i].name, s->name) == 0)
            return trkd_fail(cx, trkd_map_get(n, "name"), "source name '%s' is used twice", s->name);
    if ((st = prv_copy(cx, n, "host", m->host, sizeof m->host)) != TRK_OK ||
        (st = prv_copy(cx, n, "topic", m->topic, sizeof m->topic)) != TRK_OK ||
        (st = prv_copy(cx, n, "username", m->username, sizeof m->username)) != TRK_OK ||
        (st = prv_copy(cx, n, "password", m->password, sizeof m->password)) != TRK_OK ||
        (st = prv_copy(cx, n, "cafile", m->cafile, sizeof m->cafile)) != TRK_OK ||
        (st = prv_copy(cx, n, "client_id", m->client_id, sizeof m->client_id)) != TRK_OK)
        return st;
    if (!m->host[0] || !m->topic[0])
        return trkd_fail(cx, trkd_map_get(n, m->host[0] ? "topic" : "host"), "must not be empty");
    if (m->password[0] && !m->username[0])
        return trkd_fail(cx, trkd_map_get(n, "password"), "a password needs a username");
    if ((st = prv_int(cx, n, "port", 1, 65535, m->cafile[0] ? 8883 : 1883, &m->port)) != TRK_OK ||
        (st = prv_int(cx, n, "qos", 0, 1, 0, &m->qos)) != TRK_OK ||
        (st = prv_int(cx, n, "keepalive", 5, 3600, 15, &m->keepalive_s)) != TRK_OK ||
        (st = trkd_get_string(cx, n, "clock", 0, "map", &clk)) != TRK_OK)
        return st;
    if (strcmp(clk, "map") != 0 && strcmp(clk, "synced") != 0)
        return trkd_fail(cx, trkd_map_get(n, "clock"), "expected map or synced, got '%s'", clk);
    m->synced = strcmp(clk, "synced") == 0;
    if ((st = prv_seconds(cx, n, "silent_after", 0.0, 3600.0, &m->silent_s)) != TRK_OK)
        return st;
    k = trkd_map_get(n, "shard");
    if (k && !trkd_is_null(k) && (st = prv_shard(cx, m, k)) != TRK_OK)
        return st;
    return TRK_OK;
}

trk_status_t trkd_config_raw_reports(trkd_ctx_t *cx, trkd_config_t *c, const trkd_node_t *n)
{
    static const char *const keys[] = {"enable", "gateway", "batch", "shards", "qos", NULL};
    trkd_rawpub_cfg_t *r = &c->raw;
    double batch = 0.1;
    int64_t v;
    trk_status_t st;

    r->enable = 0;
    r->batch_ms = 100;
    r->shards = 1;
    if (!n || trkd_is_null(n))
        return TRK_OK;
    if ((st = trkd_expect(cx, n, TRKD_MAP)) != TRK_OK || (st = trkd_check_keys(cx, n, keys)) != TRK_OK ||
        (st = trkd_get_bool(cx, n, "enable", 0, 1, &r->enable)) != TRK_OK ||
        (st = prv_copy(cx, n, "gateway", r->gateway, sizeof r->gateway)) != TRK_OK)
        return st;
    if (r->gateway[0] && !trkd_rawrep_gw_ok(r->gateway))
        return trkd_fail(cx, trkd_map_get(n, "gateway"), "'%s': expected 1..63 of A-Z a-z 0-9 _ -",
                         r->gateway);
    /* Reports wait at most this long at the gateway; the tracker's aggregator.grace must
     * cover it plus the broker's delay, or the last reports of a window arrive late. */
    if ((st = prv_seconds(cx, n, "batch", 0.0, 10.0, &batch)) != TRK_OK)
        return st;
    r->batch_ms = (unsigned)lround(batch * 1000.0);
    if (r->batch_ms == 0)
        r->batch_ms = 1;
    if ((st = trkd_get_int(cx, n, "shards", 0, 1, TRKD_RAWPUB_SHARDS_MAX, 1, &v)) != TRK_OK)
        return st;
    r->shards = (unsigned)v;
    return prv_int(cx, n, "qos", 0, 1, 0, &r->qos);
}
