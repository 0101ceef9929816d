/* From a measurement to the (tag, AP) pairs the cost runs over: id mapping, per-AP offset,
 * plausibility range, optionally the N strongest per tag (seed sec. 2.5.1). */
#include <math.h>
#include "tracker_int.h"

trk_status_t trk_prv_meas_check(const trk_meas_t *m)
{
    uint32_t b, i;
    if (m->n_tags > TRK_MAX_TAGS) {
        return TRK_E_ARG;
    }
    for (b = 0; b < m->n_tags; b++) {
        const trk_meas_tag_t *tg = &m->tags[b];
        if (tg->n_aps > TRK_MAX_MEAS_APS) {
            return TRK_E_ARG;
        }
        for (i = 0; i < tg->n_aps; i++) {
            /* Bounded, not just finite, so squared differences can never overflow a float. */
            if (!(fabsf(tg->ap[i].rss_dbm) <= TRK_MEAS_MAX_ABS_DBM)) {
                return TRK_E_ARG;
            }
        }
    }
    return TRK_OK;
}

/* Sites usually number their APs contiguously, so the id's offset from the first id is tried
 * first; otherwise a linear scan (at most a few hundred APs; a sorted index would need
 * per-site memory that the site view does not have). */
static int prv_ap_index(const trk_site_t *site, uint32_t id)
{
    uint32_t a;
    if (site->n_aps > 0) {
        uint32_t guess = id - site->aps[0].id;
        if (guess < site->n_aps && site->aps[guess].id == id) {
            return (int)guess;
        }
    }
    for (a = 0; a < site->n_aps; a++) {
        if (site->aps[a].id == id) {
            return (int)a;
        }
    }
    return -1;
}

uint32_t trk_prv_pairs_build(const trk_site_t *site, const trk_meas_t *m, uint32_t n_strongest, float rss_min,
                             float rss_max, float span_db, trk_prv_pair_t *pairs, uint32_t *n_unknown,
                             uint32_t *n_implausible)
{
    uint32_t b, i, np = 0, unknown = 0, implausible = 0;
    for (b = 0; b < m->n_tags; b++) {
        const trk_meas_tag_t *tg = &m->tags[b];
        trk_prv_pair_t tmp[TRK_MAX_MEAS_APS];
        uint32_t nt = 0, keep;
        for (i = 0; i < tg->n_aps; i++) {
            int a = prv_ap_index(site, tg->ap[i].ap_id);
            trk_prv_pair_t p;
            uint32_t j;
            if (a < 0) {
                unknown++;
                continue;
            }
            /* A reading no radio can produce (a sniffer glitch) is not evidence of anything:
             * dropped before it can pull a path, and counted. */
            if (!(tg->ap[i].rss_dbm >= rss_min && tg->ap[i].rss_dbm <= rss_max)) {
                implausible++;
                continue;
            }
            p.ap = (uint16_t)a;
            p.tag = (uint16_t)b;
            p.m_c = (tg->ap[i].rss_dbm + site->aps[a].offset_db) * (float)TRK_RSS_SCALE;
            /* Insertion keeps the strongest first; equal values keep input order, so the
             * selection is deterministic. */
            j = nt;
            while (j > 0 && tmp[j - 1].m_c < p.m_c) {
                tmp[j] = tmp[j - 1];
                j--;
            }
            tmp[j] = p;
            nt++;
        }
        keep = (n_strongest == 0 || nt < n_strongest) ? nt : n_strongest;
        /* tmp is strongest first: keep the readings within span_db of the tag's strongest */
        while (keep > 1 && tmp[0].m_c - tmp[keep - 1].m_c > span_db * (float)TRK_RSS_SCALE) {
            keep--;
        }
        for (i = 0; i < keep; i++) {
            pairs[np++] = tmp[i];
        }
    }
    *n_unknown = unknown;
    *n_implausible = implausible;
    return np;
}
