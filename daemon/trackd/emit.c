/* Output of positions (through daemon/publish) and measurements. */
#include "emit.h"

#include <inttypes.h>
#include <string.h>
#include <syslog.h>

#include "log.h"
#include "publish.h"

_Static_assert(TRKD_REG_NAME_MAX == TRKD_ENTITY_NAME_MAX, "entity name sizes differ");

static void prv_publog(void *user, int prio, const char *msg)
{
    (void)user;
    trkd_log(prio <= LOG_ERR ? TRKD_LOG_ERROR : prio == LOG_WARNING ? TRKD_LOG_WARN
             : prio == LOG_DEBUG ? TRKD_LOG_DEBUG : TRKD_LOG_INFO, "%s", msg);
}

trk_status_t trkd_emit_open(trkd_emit_t *em, const trkd_config_t *cfg)
{
    trkd_publish_cfg_t pc;
    trkd_sock_cfg_t sc;
    trkd_mqtt_cfg_t mc;
    trk_status_t st;

    memset(&pc, 0, sizeof pc);
    pc.out = em->out;
    pc.log.fn = prv_publog;
    if (cfg->sock_path[0] || cfg->sock_tcp_port > 0) {
        memset(&sc, 0, sizeof sc);
        sc.unix_path = cfg->sock_path[0] ? cfg->sock_path : NULL;
        sc.tcp_port = cfg->sock_tcp_port > 0 ? cfg->sock_tcp_port : -1;
        sc.log.fn = prv_publog;
        pc.sock = &sc;
    }
    if (cfg->mqtt_host[0]) {
        memset(&mc, 0, sizeof mc);
        mc.host = cfg->mqtt_host;
        mc.port = cfg->mqtt_port;
        mc.username = cfg->mqtt_user[0] ? cfg->mqtt_user : NULL;
        mc.password = cfg->mqtt_password[0] ? cfg->mqtt_password : NULL;
        mc.ca_file = cfg->mqtt_cafile[0] ? cfg->mqtt_cafile : NULL;
        mc.base_topic = cfg->mqtt_prefix;
        mc.discovery_prefix = cfg->mqtt_discovery ? NULL : "";
        mc.kinds = (cfg->out_rt ? TRKD_MQTT_KIND_RT : 0u);
        mc.log.fn = prv_publog;
        pc.mqtt = &mc;
    }
    st = trkd_publish_open(&pc, &em->pub);
    if (st != TRK_OK) {
        trkd_log(TRKD_LOG_ERROR, "publishers: %s", trk_status_str(st));
        em->pub = NULL;
        return st;
    }
    for (unsigned i = 0; i < cfg->n_entities; i++)
        (void)trkd_publish_announce(em->pub, cfg->entities[i].name);
    return TRK_OK;
}

void trkd_emit_close(trkd_emit_t *em)
{
    trkd_publish_close(em->pub);
    em->pub = NULL;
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

void trkd_emit_meas(trkd_emit_t *em, const trkd_entity_t *e, int64_t t_us, const trk_meas_t *m)
{
    /* 4 tags x 32 APs x ~16 characters fit easily. */
    char buf[8192];
    size_t n = 0;

    if (!em->measurements || !em->out)
        return;
    n += (size_t)snprintf(buf + n, sizeof buf - n,
                          "{\"class\":\"MEASUREMENT\",\"entity\":\"%s\",\"t\":%" PRId64 ".%03" PRId64 ",\"tags\":[",
                          e->name, t_us / 1000000, (t_us % 1000000) / 1000);
    for (uint32_t i = 0; i < m->n_tags && i < e->n_tags; i++) {
        char tag[32];
        trkd_tagkey_format(e->keys[i], tag, sizeof tag);
        n += (size_t)snprintf(buf + n, sizeof buf - n, "%s{\"tag\":\"%s\"", i ? "," : "", tag);
        if (e->body[i][0])
            n += (size_t)snprintf(buf + n, sizeof buf - n, ",\"body\":\"%s\"", e->body[i]);
        n += (size_t)snprintf(buf + n, sizeof buf - n, ",\"aps\":[");
        for (uint32_t j = 0; j < m->tags[i].n_aps; j++)
            n += (size_t)snprintf(buf + n, sizeof buf - n, "%s[%" PRIu32 ",%.2f]", j ? "," : "",
                                  m->tags[i].ap[j].ap_id, (double)m->tags[i].ap[j].rss_dbm);
        n += (size_t)snprintf(buf + n, sizeof buf - n, "]}");
    }
    n += (size_t)snprintf(buf + n, sizeof buf - n, "]}\n");
    em->meas++;
    if (fwrite(buf, 1, n, em->out) != n || fflush(em->out) != 0) {
        em->errors++;
        clearerr(em->out);
    }
}
