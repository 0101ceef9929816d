/* The `web:` section of the config (docs/config.md, the live map): its own file, so
 * config.c stays one parser per concern. */
#include <arpa/inet.h>
#include <netinet/in.h>
#include <stdio.h>
#include <string.h>

#include "config.h"
#include "doc.h"
#include "web.h"

/* A string key into a fixed array, refusing what does not fit. */
static trk_status_t prv_text(trkd_ctx_t *cx, const trkd_node_t *n, const char *key, char *out, size_t cap)
{
    const char *s = NULL;
    trk_status_t st = trkd_get_string(cx, n, key, 0, NULL, &s);

    if (st != TRK_OK || s == NULL)
        return st;
    if (strlen(s) >= cap)
        return trkd_fail(cx, trkd_map_get(n, key), "longer than %zu characters", cap - 1);
    snprintf(out, cap, "%s", s);
    return TRK_OK;
}

trk_status_t trkd_config_web(trkd_ctx_t *cx, trkd_config_t *c, const trkd_node_t *n)
{
    static const char *const keys[] = {"enable", "addr", "port", "token", "root", "max_clients", "client_buf",
                                       NULL};
    trkd_web_conf_t *w = &c->web;
    struct in_addr ia;
    int64_t v;
    trk_status_t st;

    if ((st = trkd_expect(cx, n, TRKD_MAP)) != TRK_OK || (st = trkd_check_keys(cx, n, keys)) != TRK_OK ||
        (st = trkd_get_bool(cx, n, "enable", 0, w->enable, &w->enable)) != TRK_OK ||
        (st = prv_text(cx, n, "addr", w->addr, sizeof w->addr)) != TRK_OK ||
        (st = prv_text(cx, n, "token", w->token, sizeof w->token)) != TRK_OK ||
        (st = prv_text(cx, n, "root", w->root, sizeof w->root)) != TRK_OK)
        return st;
    w->line = n->line;
    /* The server binds an IPv4 literal; a host name would fail only at start. */
    if (inet_pton(AF_INET, w->addr, &ia) != 1)
        return trkd_fail(cx, trkd_map_get(n, "addr"), "expected an IPv4 address like 127.0.0.1, got '%s'", w->addr);
    /* It travels in a URL (?token=): only characters that need no escaping. */
    if (strspn(w->token, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-._~") != strlen(w->token))
        return trkd_fail(cx, trkd_map_get(n, "token"), "use letters, digits and -._~ only (it goes into a URL)");
    if ((st = trkd_get_int(cx, n, "port", 0, 0, 65535, w->port, &v)) != TRK_OK)
        return st;
    w->port = (int)v;
    if ((st = trkd_get_int(cx, n, "max_clients", 0, 1, TRKD_WEB_MAX_CLIENTS, w->max_clients, &v)) != TRK_OK)
        return st;
    w->max_clients = (unsigned)v;
    if ((st = trkd_get_int(cx, n, "client_buf", 0, TRKD_WEB_MIN_BUF, 16777216, w->client_buf, &v)) != TRK_OK)
        return st;
    w->client_buf = (unsigned)v;
    return TRK_OK;
}
