/* trackd's config: the rules between keys of one section, and the two keys (log.level,
 * output.kinds) that no row type of cfgtab.h describes. The single keys are rows of
 * config_tab.c. */
#include <arpa/inet.h>
#include <ctype.h>
#include <netinet/in.h>
#include <string.h>

#include "agg.h"
#include "config_int.h"
#include "log.h"

trk_status_t trkd_config_log_level(trkd_ctx_t *cx, const trkd_node_t *n, void *base,
                                   const trkd_cfg_row_t *row)
{
    trkd_log_level_t l;

    if (n->kind != TRKD_SCALAR || trkd_log_parse_level(n->text, &l) != 0)
        return trkd_cfg_fail(cx, row, n);
    ((trkd_config_t *)base)->log_level = (int)l;
    return TRK_OK;
}

trk_status_t trkd_config_kinds(trkd_ctx_t *cx, const trkd_node_t *n, void *base, const trkd_cfg_row_t *row)
{
    trkd_config_t *c = base;
    trk_status_t st;

    if ((st = trkd_expect(cx, n, TRKD_SEQ)) != TRK_OK)
        return st;
    c->out_rt = c->out_smoothed = 0;
    for (size_t i = 0; i < n->n; i++) {
        const trkd_node_t *it = n->items[i];
        if (it->kind == TRKD_SCALAR && strcmp(it->text, "rt") == 0)
            c->out_rt = 1;
        else if (it->kind == TRKD_SCALAR && strcmp(it->text, "smoothed") == 0)
            c->out_smoothed = 1;
        else
            return trkd_cfg_fail(cx, row, it);
    }
    return TRK_OK;
}

trk_status_t trkd_config_check_aggregator(trkd_ctx_t *cx, const trkd_node_t *map, void *base)
{
    const trkd_config_t *c = base;

    if (c->grace_s >= (TRKD_AGG_NWIN - 1) * c->window_s)
        return trkd_fail(cx, trkd_map_get(map, "grace"), "must be shorter than %d windows",
                         TRKD_AGG_NWIN - 1);
    return TRK_OK;
}

trk_status_t trkd_config_check_tracker(trkd_ctx_t *cx, const trkd_node_t *map, void *base)
{
    const trkd_config_t *c = base;
    const trkd_node_t *at =
        trkd_map_get(map, "rss_min") ? trkd_map_get(map, "rss_min") : trkd_map_get(map, "rss_max");

    if (c->tracker.rss_min_dbm >= c->tracker.rss_max_dbm)
        return trkd_fail(cx, at, "expected rss_min < rss_max, got %g >= %g", (double)c->tracker.rss_min_dbm,
                         (double)c->tracker.rss_max_dbm);
    return TRK_OK;
}

/* The publishers bind an IPv4 literal; a host name would fail only at start. */
static int prv_ipv4(const char *s)
{
    struct in_addr ia;
    return inet_pton(AF_INET, s, &ia) == 1;
}

trk_status_t trkd_config_check_socket(trkd_ctx_t *cx, const trkd_node_t *map, void *base)
{
    const trkd_config_t *c = base;

    if (c->sock_tcp_addr[0] && !prv_ipv4(c->sock_tcp_addr))
        return trkd_fail(cx, trkd_map_get(map, "tcp_addr"),
                         "expected an IPv4 address like 127.0.0.1, got '%s'", c->sock_tcp_addr);
    if (c->sock_tcp_addr[0] && c->sock_tcp_port == 0)
        return trkd_fail(cx, trkd_map_get(map, "tcp_addr"), "tcp_addr needs tcp_port");
    return TRK_OK;
}

/* Characters the publisher accepts in a node id (discovery topics, unique ids). */
static int prv_node_id_ok(const char *s)
{
    for (; *s; s++)
        if (!isalnum((unsigned char)*s) && *s != '_' && *s != '-')
            return 0;
    return 1;
}

trk_status_t trkd_config_check_mqtt(trkd_ctx_t *cx, const trkd_node_t *m, void *base)
{
    const trkd_config_t *c = base;

    if (!c->mqtt_certfile[0] != !c->mqtt_keyfile[0])
        return trkd_fail(cx, trkd_map_get(m, c->mqtt_certfile[0] ? "certfile" : "keyfile"),
                         "a TLS client certificate needs both certfile and keyfile");
    if (c->mqtt_certfile[0] && !c->mqtt_cafile[0] && !c->mqtt_capath[0])
        return trkd_fail(cx, trkd_map_get(m, "certfile"),
                         "a client certificate needs TLS: give cafile or capath");
    if (c->mqtt_password[0] && !c->mqtt_user[0])
        return trkd_fail(cx, trkd_map_get(m, "password"), "a password needs a username");
    if (c->mqtt_node_id[0] && !prv_node_id_ok(c->mqtt_node_id))
        return trkd_fail(cx, trkd_map_get(m, "node_id"), "'%s' is not a valid node id (A-Z a-z 0-9 _ -)",
                         c->mqtt_node_id);
    if (c->mqtt_backoff_max_ms < c->mqtt_backoff_min_ms)
        return trkd_fail(cx, trkd_map_get(m, trkd_map_get(m, "backoff_max") ? "backoff_max" : "backoff_min"),
                         "backoff_max (%g s) is shorter than backoff_min (%g s)",
                         c->mqtt_backoff_max_ms / 1000.0, c->mqtt_backoff_min_ms / 1000.0);
    return TRK_OK;
}

trk_status_t trkd_config_check_learning(trkd_ctx_t *cx, const trkd_node_t *map, void *base)
{
    const trkd_learn_cfg_t *l = base;

    if (l->min_meas >= l->max_meas)
        return trkd_fail(cx, trkd_map_get(map, "min_measurements"), "must be below max_measurements (%u)",
                         l->max_meas);
    return TRK_OK;
}

trk_status_t trkd_config_check_web(trkd_ctx_t *cx, const trkd_node_t *map, void *base)
{
    const trkd_web_conf_t *w = base;

    if (!prv_ipv4(w->addr))
        return trkd_fail(cx, trkd_map_get(map, "addr"), "expected an IPv4 address like 127.0.0.1, got '%s'",
                         w->addr);
    /* It travels in a URL (?token=): only characters that need no escaping. */
    if (strspn(w->token, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-._~") !=
        strlen(w->token))
        return trkd_fail(cx, trkd_map_get(map, "token"),
                         "use letters, digits and -._~ only (it goes into a URL)");
    return TRK_OK;
}
