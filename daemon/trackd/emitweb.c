/* The live map's settings: see emitweb.h. */
#include "emitweb.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "log.h"
#include "sitejson.h"

/* The site as the page names it: the file name without directory and extension. */
static void prv_site_name(const char *path, char *out, size_t cap)
{
    const char *b = strrchr(path, '/');
    const char *dot;

    b = b != NULL ? b + 1 : path;
    dot = strrchr(b, '.');
    snprintf(out, cap, "%.*s", (int)(dot != NULL && dot != b ? (size_t)(dot - b) : strlen(b)), b);
}

trk_status_t trkd_emit_web_cfg(const trkd_config_t *cfg, const trk_site_t *site, trkd_emit_web_t *ew)
{
    const trkd_web_conf_t *w = &cfg->web;
    char index[TRKD_PATH_MAX + 16], name[64];
    struct stat sb;
    size_t n = 0;

    memset(ew, 0, sizeof *ew);
    if (w->root[0]) {
        snprintf(ew->root, sizeof ew->root, "%s", w->root);
        snprintf(index, sizeof index, "%s/index.html", w->root);
        if (stat(index, &sb) != 0) {
            trkd_log(TRKD_LOG_ERROR, "%s:%lu: key 'web.root': %s has no index.html", cfg->path, w->line,
                     w->root);
            return TRK_E_CONFIG;
        }
    } else if (trkd_web_find_root(ew->root, sizeof ew->root) != 0) {
        trkd_log(
            TRKD_LOG_ERROR,
            "%s:%lu: key 'web': the live map's page was not found (looked next to the "
            "program in ../share/trackd/www, in the source tree and in the install prefix); set web.root",
            cfg->path, w->line);
        return TRK_E_CONFIG;
    }
    trkd_log(TRKD_LOG_INFO, "web: page files from %s", ew->root);
    if (site != NULL) {
        prv_site_name(cfg->site, name, sizeof name);
        ew->site_json = trkd_site_json(site, name);
        ew->ap_ids = trkd_site_ap_ids(site, &n);
        if (ew->site_json == NULL || (site->n_aps > 0 && ew->ap_ids == NULL)) {
            trkd_emit_web_free(ew);
            return TRK_E_NOMEM;
        }
    }
    ew->wc.addr = w->addr;
    ew->wc.port = w->port;
    ew->wc.token = w->token;
    ew->wc.root = ew->root;
    ew->wc.max_clients = w->max_clients;
    ew->wc.client_buf = w->client_buf;
    ew->wc.site_json = ew->site_json;
    ew->wc.ap_ids = ew->ap_ids;
    ew->wc.n_aps = n;
    return TRK_OK;
}

void trkd_emit_web_free(trkd_emit_web_t *ew)
{
    free(ew->site_json);
    free(ew->ap_ids);
    ew->site_json = NULL;
    ew->ap_ids = NULL;
}

trk_status_t trkd_emit_web_check(const trkd_config_t *cfg, const trk_site_t *site)
{
    trkd_emit_web_t ew;
    trk_status_t st;

    if (!cfg->web.enable)
        return TRK_OK;
    st = trkd_emit_web_cfg(cfg, site, &ew);
    if (st == TRK_OK)
        trkd_emit_web_free(&ew);
    return st;
}
