#include "publish.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

struct trkd_publish {
    int has_out;
    int close_wait_ms;
    trkd_out_t out;
    trkd_sock_t *sock;
    trkd_mqtt_t *mqtt;
    trkd_web_t *web;
    size_t sock_fds;
};

trk_status_t trkd_publish_open(const trkd_publish_cfg_t *cfg, trkd_publish_t **out)
{
    trkd_publish_t *p;
    trk_status_t st = TRK_OK;

    if (cfg == NULL || out == NULL)
        return TRK_E_ARG;
    *out = NULL;
    p = calloc(1, sizeof *p);
    if (p == NULL)
        return TRK_E_NOMEM;
    p->close_wait_ms = cfg->close_wait_ms;
    if (cfg->out != NULL) {
        st = trkd_out_open(&p->out, fileno(cfg->out), cfg->out_buf, &cfg->log);
        if (st == TRK_E_IO) {
            /* Started with stdout closed: the other outputs still work. */
            trkd_pub_logf(&cfg->log, TRKD_LOG_WARN, "stdout: not open (%s); no JSON lines on stdout",
                          strerror(errno));
            st = TRK_OK;
        } else if (st != TRK_OK) {
            free(p);
            return st;
        } else {
            p->has_out = 1;
        }
    }
    if (cfg->sock != NULL) {
        trkd_sock_cfg_t sc = *cfg->sock;

        if (sc.log.fn == NULL)
            sc.log = cfg->log;
        st = trkd_sock_open(&sc, &p->sock);
        p->sock_fds = 2 + (sc.max_clients ? sc.max_clients : TRKD_SOCK_DEFAULT_CLIENTS);
    }
    if (st == TRK_OK && cfg->mqtt != NULL) {
        trkd_mqtt_cfg_t mc = *cfg->mqtt;

        if (mc.log.fn == NULL)
            mc.log = cfg->log;
        st = trkd_mqtt_open(&mc, &p->mqtt);
    }
    if (st == TRK_OK && cfg->web != NULL) {
        trkd_web_cfg_t wc = *cfg->web;

        if (wc.log.fn == NULL)
            wc.log = cfg->log;
        st = trkd_web_open(&wc, &p->web);
    }
    if (st != TRK_OK) {
        trkd_publish_close(p);
        return st;
    }
    *out = p;
    return TRK_OK;
}

void trkd_publish_close(trkd_publish_t *p)
{
    if (p == NULL)
        return;
    trkd_mqtt_close(p->mqtt);
    (void)trkd_web_drain_wait(p->web, p->close_wait_ms);
    trkd_web_close(p->web);
    (void)trkd_sock_drain_wait(p->sock, p->close_wait_ms);
    trkd_sock_close(p->sock);
    if (p->has_out)
        trkd_out_close(&p->out, p->close_wait_ms);
    free(p);
}

trk_status_t trkd_publish_announce(trkd_publish_t *p, const char *entity)
{
    if (p == NULL || entity == NULL)
        return TRK_E_ARG;
    return p->mqtt != NULL ? trkd_mqtt_announce(p->mqtt, entity) : TRK_OK;
}

trk_status_t trkd_publish_away(trkd_publish_t *p, const char *entity)
{
    if (p == NULL || entity == NULL)
        return TRK_E_ARG;
    return p->mqtt != NULL ? trkd_mqtt_away(p->mqtt, entity) : TRK_OK;
}

/* The same line to the stream and the socket clients. */
static trk_status_t prv_lines(trkd_publish_t *p, const char *json, size_t len)
{
    trk_status_t st = TRK_OK;

    if (p->has_out)
        st = trkd_out_line(&p->out, json, len);
    if (p->sock != NULL)
        trkd_sock_send(p->sock, json, len);
    if (p->web != NULL)
        trkd_web_send(p->web, json, len);
    return st;
}

trk_status_t trkd_publish_position(trkd_publish_t *p, const trkd_position_t *pos)
{
    char json[TRKD_JSON_MAX];
    size_t len;
    trk_status_t st;

    if (p == NULL || pos == NULL)
        return TRK_E_ARG;
    st = trkd_json_position(pos, json, sizeof json, &len);
    if (st != TRK_OK)
        return st;
    if (p->mqtt != NULL)
        trkd_mqtt_position(p->mqtt, pos);
    return prv_lines(p, json, len);
}

trk_status_t trkd_publish_line(trkd_publish_t *p, const char *line, size_t len)
{
    if (p == NULL || line == NULL)
        return TRK_E_ARG;
    return p->has_out ? trkd_out_line(&p->out, line, len) : TRK_OK;
}

size_t trkd_publish_out_pending(const trkd_publish_t *p, size_t *cap)
{
    if (cap != NULL)
        *cap = p != NULL && p->has_out ? p->out.sink.cap : 0;
    return p != NULL && p->has_out ? trkd_sink_pending(&p->out.sink) : 0;
}

trk_status_t trkd_publish_tag(trkd_publish_t *p, const trkd_tag_status_t *s)
{
    char json[TRKD_JSON_MAX];
    size_t len;
    trk_status_t st;

    if (p == NULL || s == NULL)
        return TRK_E_ARG;
    st = trkd_json_tag(s, json, sizeof json, &len);
    if (st != TRK_OK)
        return st;
    if (p->mqtt != NULL)
        trkd_mqtt_tag(p->mqtt, s);
    return prv_lines(p, json, len);
}

size_t trkd_publish_pollfds(const trkd_publish_t *p, struct pollfd *fds, size_t cap)
{
    size_t n = 0, k;

    if (p == NULL)
        return 0;
    if (p->has_out)
        n += trkd_sink_pollfds(&p->out.sink, fds, cap);
    if (p->sock != NULL) {
        k = trkd_sock_pollfds(p->sock, n < cap ? fds + n : NULL, n < cap ? cap - n : 0);
        n += k;
    }
    if (p->mqtt != NULL)
        n += trkd_mqtt_pollfds(p->mqtt, n < cap ? fds + n : NULL, n < cap ? cap - n : 0);
    if (p->web != NULL)
        n += trkd_web_pollfds(p->web, n < cap ? fds + n : NULL, n < cap ? cap - n : 0);
    return n;
}

size_t trkd_publish_max_fds(const trkd_publish_t *p)
{
    return p == NULL
               ? 0
               : (size_t)p->has_out + p->sock_fds + (p->mqtt != NULL ? 1 : 0) + (p->web != NULL ? 1 : 0);
}

int trkd_publish_timeout_ms(const trkd_publish_t *p)
{
    int t = p != NULL && p->mqtt != NULL ? trkd_mqtt_timeout_ms(p->mqtt) : -1;
    int tw = p != NULL ? trkd_web_timeout_ms(p->web) : -1;

    return tw >= 0 && (t < 0 || tw < t) ? tw : t;
}

void trkd_publish_handle(trkd_publish_t *p, const struct pollfd *fds, size_t n)
{
    if (p == NULL)
        return;
    if (p->has_out)
        trkd_sink_handle(&p->out.sink, fds, n);
    if (p->sock != NULL)
        trkd_sock_handle(p->sock, fds, n);
    if (p->mqtt != NULL)
        trkd_mqtt_handle(p->mqtt, fds, n);
    if (p->web != NULL)
        trkd_web_handle(p->web, fds, n);
}

trkd_sock_t *trkd_publish_sock(trkd_publish_t *p)
{
    return p != NULL ? p->sock : NULL;
}

trkd_web_t *trkd_publish_web(trkd_publish_t *p)
{
    return p != NULL ? p->web : NULL;
}

void trkd_publish_ap_heard(trkd_publish_t *p, uint32_t ap, int64_t t_us)
{
    if (p != NULL && p->web != NULL)
        trkd_web_ap_heard(p->web, ap, t_us);
}

trkd_mqtt_t *trkd_publish_mqtt(trkd_publish_t *p)
{
    return p != NULL ? p->mqtt : NULL;
}

const trkd_out_t *trkd_publish_out(const trkd_publish_t *p)
{
    return p != NULL && p->has_out ? &p->out : NULL;
}
