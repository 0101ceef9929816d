/* Output of positions (through daemon/publish) and measurements. */
#include "emit.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <inttypes.h>
#include <stdlib.h>
#include <string.h>

#include "emitweb.h"
#include "log.h"
#include "publish.h"

_Static_assert(TRKD_REG_NAME_MAX == TRKD_ENTITY_NAME_MAX, "entity name sizes differ");

void trkd_emit_publog(void *user, trkd_log_level_t level, const char *msg)
{
    (void)user;
    trkd_log(level, "%s", msg);
}

void trkd_emit_mqtt_cfg(const trkd_config_t *cfg, trkd_mqtt_cfg_t *mc)
{
    memset(mc, 0, sizeof *mc);
    mc->host = cfg->mqtt_host;
    mc->port = cfg->mqtt_port;
    mc->client_id = cfg->mqtt_client_id[0] ? cfg->mqtt_client_id : NULL;
    mc->node_id = cfg->mqtt_node_id[0] ? cfg->mqtt_node_id : NULL;
    mc->username = cfg->mqtt_user[0] ? cfg->mqtt_user : NULL;
    mc->password = cfg->mqtt_password[0] ? cfg->mqtt_password : NULL;
    mc->ca_file = cfg->mqtt_cafile[0] ? cfg->mqtt_cafile : NULL;
    mc->ca_path = cfg->mqtt_capath[0] ? cfg->mqtt_capath : NULL;
    mc->cert_file = cfg->mqtt_certfile[0] ? cfg->mqtt_certfile : NULL;
    mc->key_file = cfg->mqtt_keyfile[0] ? cfg->mqtt_keyfile : NULL;
    mc->base_topic = cfg->mqtt_prefix;
    mc->discovery_prefix = cfg->mqtt_discovery ? NULL : "";
    mc->qos = cfg->mqtt_qos;
    mc->keepalive_s = cfg->mqtt_keepalive_s;
    mc->persistent = cfg->mqtt_persistent;
    mc->queue_max = cfg->mqtt_queue_max;
    mc->backoff_min_ms = cfg->mqtt_backoff_min_ms;
    mc->backoff_max_ms = cfg->mqtt_backoff_max_ms;
    /* 0 would mean "RT only" to the publisher, so an empty kinds list sends RT, as before;
     * trkd_emit_position() has already filtered the disabled kinds. */
    mc->kinds = (cfg->out_rt ? TRKD_MQTT_KIND_RT : 0u) | (cfg->out_smoothed ? TRKD_MQTT_KIND_SMOOTHED : 0u);
}

void trkd_emit_sock_cfg(const trkd_config_t *cfg, trkd_sock_cfg_t *sc)
{
    memset(sc, 0, sizeof *sc);
    sc->unix_path = cfg->sock_path[0] ? cfg->sock_path : NULL;
    sc->tcp_addr = cfg->sock_tcp_addr[0] ? cfg->sock_tcp_addr : NULL;
    sc->tcp_port = cfg->sock_tcp_port > 0 ? cfg->sock_tcp_port : -1;
    sc->max_clients = cfg->sock_max_clients;
    sc->client_buf = cfg->sock_client_buf;
}

trk_status_t trkd_emit_open(trkd_emit_t *em, const trkd_config_t *cfg)
{
    trkd_publish_cfg_t pc;
    trkd_sock_cfg_t sc;
    trkd_mqtt_cfg_t mc;
    trkd_emit_web_t ew;
    trk_status_t st;

    memset(&pc, 0, sizeof pc);
    memset(&ew, 0, sizeof ew);
    pc.out = em->out;
    pc.out_buf = em->out_buf;
    pc.close_wait_ms = em->close_wait_ms;
    pc.log.fn = trkd_emit_publog;
    if (cfg->sock_path[0] || cfg->sock_tcp_port > 0) {
        trkd_emit_sock_cfg(cfg, &sc);
        sc.log.fn = trkd_emit_publog;
        sc.stats_fn = em->stats_fn;
        sc.stats_user = em->stats_user;
        pc.sock = &sc;
    }
    if (cfg->mqtt_host[0]) {
        trkd_emit_mqtt_cfg(cfg, &mc);
        mc.log.fn = trkd_emit_publog;
        pc.mqtt = &mc;
    }
    if (cfg->web.enable) {
        if ((st = trkd_emit_web_cfg(cfg, em->site, &ew)) != TRK_OK)
            return st;
        ew.wc.log.fn = trkd_emit_publog;
        ew.wc.stats_fn = em->stats_fn;
        ew.wc.stats_user = em->stats_user;
        pc.web = &ew.wc;
    }
    st = trkd_publish_open(&pc, &em->pub);
    trkd_emit_web_free(&ew); /* the server copied what it needs */
    if (st != TRK_OK) {
        trkd_log(TRKD_LOG_ERROR, "publishers: %s", trk_status_str(st));
        em->pub = NULL;
        return st;
    }
    for (unsigned i = 0; i < cfg->n_entities; i++)
        (void)trkd_publish_announce(em->pub, cfg->entities[i].name);
    if (cfg->pcap[0])
        return trkd_emit_pcap_open(em, cfg->pcap);
    return TRK_OK;
}

trk_status_t trkd_emit_pcap_open(trkd_emit_t *em, const char *path)
{
    const trkd_pub_log_t log = {trkd_emit_publog, NULL};
    FILE *f;

    em->pcap = calloc(1, sizeof *em->pcap);
    if (!em->pcap || trkd_recfile_open(em->pcap, path, "pcap", 0, &log) != TRK_OK) {
        trkd_log(TRKD_LOG_ERROR, "pcap: %s: %s", path, em->pcap ? strerror(errno) : "out of memory");
        free(em->pcap);
        em->pcap = NULL;
        return TRK_E_IO;
    }
    f = trkd_recfile_begin(em->pcap);
    if (trkd_pcapng_open(&em->pcapw, f) != TRK_OK || trkd_recfile_end(em->pcap) != TRK_OK) {
        trkd_log(TRKD_LOG_ERROR, "pcap: %s: cannot write", path);
        (void)trkd_recfile_close(em->pcap, 0);
        free(em->pcap);
        em->pcap = NULL;
        return TRK_E_IO;
    }
    return TRK_OK;
}

int trkd_emit_pcap_on(const trkd_emit_t *em)
{
    return trkd_recfile_on(em->pcap);
}

void trkd_emit_frame(trkd_emit_t *em, const trka_parser_t *p, const trka_frame_t *f, int64_t now_us)
{
    trk_status_t st;
    FILE *mem = trkd_recfile_begin(em->pcap);

    if (!mem)
        return;
    /* The writer keeps its stream; each block is formatted into the record stream and goes
     * to the file whole (a write error is logged by the sink and stops the export). The
     * MPDU is the one the sniffer reported when the adapter has it. */
    em->pcapw.f = mem;
    st = trkd_pcapng_write_heard(&em->pcapw, p, f, now_us);
    if (st == TRK_OK)
        st = trkd_recfile_end(em->pcap);
    if (st != TRK_OK)
        em->errors++; /* a frame the TAP format cannot carry (no tag address), or dropped */
}

void trkd_emit_tick(trkd_emit_t *em, int64_t now_us)
{
    trkd_recfile_tick(em->pcap, now_us);
}

void trkd_emit_away(trkd_emit_t *em, const char *entity)
{
    if (em->pub && trkd_publish_away(em->pub, entity) != TRK_OK)
        em->errors++;
}

void trkd_emit_close(trkd_emit_t *em)
{
    trkd_publish_close(em->pub);
    em->pub = NULL;
    if (em->pcap) {
        (void)trkd_recfile_close(em->pcap, em->close_wait_ms); /* losses are logged there */
        free(em->pcap);
    }
    em->pcap = NULL;
}

void trkd_emit_ap_heard(trkd_emit_t *em, uint32_t ap, int64_t now_us)
{
    trkd_publish_ap_heard(em->pub, ap, now_us);
}

void trkd_emit_position(trkd_emit_t *em, const trkd_position_t *p)
{
    if ((p->kind == TRKD_KIND_RT && !em->rt) || (p->kind == TRKD_KIND_SMOOTHED && !em->smoothed))
        return;
    em->positions++;
    if (em->pub && trkd_publish_position(em->pub, p) != TRK_OK)
        em->errors++;
}

void trkd_emit_tag(trkd_emit_t *em, const trkd_entity_t *e, unsigned slot, int state, int64_t now_us)
{
    trkd_tag_status_t ts;

    memset(&ts, 0, sizeof ts);
    snprintf(ts.entity, sizeof ts.entity, "%s", e->name);
    ts.tag = e->keys[slot].tag;
    ts.tag_mode = e->keys[slot].mode;
    ts.state = (trkd_tag_state_t)state;
    ts.t_us = now_us;
    ts.last_seen_us = e->tag_seen_us[slot];
    if (em->pub && trkd_publish_tag(em->pub, &ts) != TRK_OK)
        em->errors++;
}

size_t trkd_emit_out_pending(const trkd_emit_t *em, size_t *cap)
{
    return trkd_publish_out_pending(em->pub, cap);
}

size_t trkd_emit_pollfds(const trkd_emit_t *em, struct pollfd *fds, size_t cap)
{
    return em->pub ? trkd_publish_pollfds(em->pub, fds, cap) : 0;
}

int trkd_emit_timeout_ms(const trkd_emit_t *em)
{
    return em->pub ? trkd_publish_timeout_ms(em->pub) : -1;
}

void trkd_emit_handle(trkd_emit_t *em, const struct pollfd *fds, size_t n)
{
    if (em->pub)
        trkd_publish_handle(em->pub, fds, n);
}

static int prv_add_num(cJSON *arr_or_obj, const char *key, const char *txt)
{
    if (key)
        return cJSON_AddRawToObject(arr_or_obj, key, txt) != NULL;
    {
        cJSON *v = cJSON_CreateRaw(txt);
        return v && cJSON_AddItemToArray(arr_or_obj, v);
    }
}

/* The measurement as a cJSON tree (strings escaped by cJSON), or NULL when out of memory. */
static cJSON *prv_meas_json(const trkd_entity_t *e, int64_t t_us, const trk_meas_t *m)
{
    cJSON *o = cJSON_CreateObject(), *tags;
    char num[TRKD_JSON_NUM_MAX];
    int ok;

    trkd_json_time_text(t_us, num, sizeof num);
    ok = o && cJSON_AddStringToObject(o, "class", "MEASUREMENT") &&
         cJSON_AddStringToObject(o, "entity", e->name) && prv_add_num(o, "t", num) &&
         (tags = cJSON_AddArrayToObject(o, "tags")) != NULL;
    for (uint32_t i = 0; ok && i < m->n_tags && i < e->n_tags; i++) {
        cJSON *t = cJSON_CreateObject(), *aps;
        char tag[32];
        ok = t && cJSON_AddItemToArray(tags, t);
        if (!ok) {
            cJSON_Delete(t);
            break;
        }
        trkd_tagkey_format(e->keys[i], tag, sizeof tag);
        ok = cJSON_AddStringToObject(t, "tag", tag) != NULL;
        if (ok && e->body[i][0])
            ok = cJSON_AddStringToObject(t, "body", e->body[i]) != NULL;
        ok = ok && (aps = cJSON_AddArrayToObject(t, "aps")) != NULL;
        for (uint32_t j = 0; ok && j < m->tags[i].n_aps; j++) {
            cJSON *pair = cJSON_CreateArray();
            ok = pair && cJSON_AddItemToArray(aps, pair);
            if (!ok) {
                cJSON_Delete(pair);
                break;
            }
            snprintf(num, sizeof num, "%" PRIu32, m->tags[i].ap[j].ap_id);
            ok = prv_add_num(pair, NULL, num);
            trkd_json_fixed_text((double)m->tags[i].ap[j].rss_dbm, 2, num, sizeof num);
            ok = ok && prv_add_num(pair, NULL, num);
        }
    }
    if (!ok) {
        cJSON_Delete(o);
        return NULL;
    }
    return o;
}

void trkd_emit_meas(trkd_emit_t *em, const trkd_entity_t *e, int64_t t_us, const trk_meas_t *m)
{
    cJSON *o;
    char *txt;
    size_t n;

    if (!em->measurements || !em->out || !em->pub)
        return;
    o = prv_meas_json(e, t_us, m);
    txt = o ? cJSON_PrintUnformatted(o) : NULL;
    cJSON_Delete(o);
    em->meas++;
    if (!txt) {
        em->errors++;
        return;
    }
    n = strlen(txt);
    if (trkd_publish_line(em->pub, txt, n) != TRK_OK)
        em->errors++;
    cJSON_free(txt);
}
