/* Node-to-node readings to per-AP map corrections, for trackd (nodecal.h). */
#include "nodecal.h"

#include <stdlib.h>
#include <string.h>

#include "log.h"
#include "trk/compile.h"

trk_status_t trkd_nodecal_init(trkd_nodecal_t *n, trk_site_t *site, double every_s, int slope)
{
    size_t need, cells = (size_t)site->n_cells * site->n_aps;
    trk_status_t st;
    memset(n, 0, sizeof *n);
    if (trk_n2n_size(site, &need) != TRK_OK || !(every_s > 0))
        return TRK_E_ARG;
    n->buf = malloc(need);
    n->rss = malloc((cells ? cells : 1) * sizeof *n->rss);
    n->fits = calloc(site->n_aps ? site->n_aps : 1, sizeof *n->fits);
    n->room_off = calloc((size_t)site->n_rooms * site->n_aps + 1, sizeof *n->room_off);
    if (!n->buf || !n->rss || !n->fits || !n->room_off) {
        trkd_nodecal_free(n);
        return TRK_E_NOMEM;
    }
    st = trk_n2n_init(n->buf, need, site, &n->acc);
    if (st != TRK_OK) {
        trkd_nodecal_free(n);
        return st;
    }
    n->site = site;
    n->base_rss = site->rss;
    n->every_us = (int64_t)(every_s * 1e6);
    n->slope = slope;
    return TRK_OK;
}

int trkd_nodecal_frame(trkd_nodecal_t *n, uint32_t ap, uint64_t tag, float rss_dbm)
{
    uint32_t idx;
    if (!n->acc || tag > 0xFFFFFFFFull || trk_site_ap_index(n->site, (uint32_t)tag, &idx) != TRK_OK)
        return 0;
    /* A node's own transmission heard by itself or by a receiver outside the site is still a
     * node, not a tag: taken (and dropped by the accumulator), never tracked. */
    if (trk_n2n_add(n->acc, ap, (uint32_t)tag, rss_dbm) == TRK_OK)
        n->readings++;
    return 1;
}

int trkd_nodecal_tick(trkd_nodecal_t *n, trk_site_t *site, int64_t now_us, int apply)
{
    trk_n2n_cfg_t cfg;
    uint32_t fitted = 0, rooms = 0, a;
    trk_site_t base;
    if (!n->acc)
        return 0;
    if (n->next_us == 0) {
        if (now_us > 0)
            n->next_us = now_us + n->every_us;
        return 0;
    }
    if (now_us < n->next_us || trk_n2n_count(n->acc) == n->fitted_count)
        return 0;
    while (n->next_us <= now_us)
        n->next_us += n->every_us;
    /* The fit compares with the model (geometry), the correction applies to the uncorrected
     * map: each fit replaces the previous one instead of stacking on it. */
    base = *site;
    base.rss = n->base_rss;
    trk_n2n_cfg_default(&cfg);
    if (!n->slope)
        cfg.min_slope_nodes = UINT32_MAX;
    if (trk_n2n_fit(n->acc, &cfg, n->fits, &fitted) != TRK_OK ||
        trk_n2n_room_offsets(n->acc, &cfg, n->room_off, &rooms) != TRK_OK ||
        ((fitted || rooms) && trk_n2n_apply(&base, n->fits, n->room_off, n->rss) != TRK_OK)) {
        trkd_log(TRKD_LOG_WARN, "node-to-node: the fit failed; map unchanged");
        return 0;
    }
    n->fitted_count = trk_n2n_count(n->acc);
    if (!fitted && !rooms) {
        trkd_log(TRKD_LOG_INFO, "node-to-node: %llu readings, no AP heard %u nodes with %u readings each yet",
                 (unsigned long long)n->fitted_count, (unsigned)cfg.min_nodes, (unsigned)cfg.min_reports);
        return 0;
    }
    if (apply)
        site->rss = n->rss;
    trkd_log(TRKD_LOG_INFO,
             "node-to-node: map corrected for %u of %u APs and %u (room, AP) pairs "
             "seen through the nodes in them, from %llu readings",
             (unsigned)fitted, (unsigned)site->n_aps, (unsigned)rooms, (unsigned long long)n->fitted_count);
    for (a = 0; a < site->n_aps; a++)
        if (n->fits[a].fitted)
            trkd_log(TRKD_LOG_DEBUG, "node-to-node: AP %u: %+.1f dB, gamma %+.2f%s (%u nodes, rmse %.1f dB)",
                     (unsigned)site->aps[a].id, (double)n->fits[a].offset_db, (double)n->fits[a].dgamma,
                     n->fits[a].slope ? "" : " (not fitted)", (unsigned)n->fits[a].n_nodes,
                     (double)n->fits[a].rmse_db);
    return 1;
}

void trkd_nodecal_free(trkd_nodecal_t *n)
{
    free(n->buf);
    free(n->rss);
    free(n->fits);
    free(n->room_off);
    memset(n, 0, sizeof *n);
}
