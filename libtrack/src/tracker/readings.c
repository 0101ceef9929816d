/* Which readings an update matches (docs/tracker.md, "Which readings"): the pair builder's
 * id mapping, plausibility range and span, then the n_strongest readings and the n_nearest
 * APs of the map at the track's best cell. One place, so a start, an update and
 * trk_tracker_start_cells() choose alike. */
#include <math.h>
#include "tracker_int.h"

/* n_nearest: per tag, the readings of the APs the map puts strongest at the track's best cell
 * (chosen without this update's readings, so no winner's curse), together with the
 * n_strongest strongest readings when that is set too. pairs come grouped by tag, strongest
 * reading first; the kept ones stay in that order. */
static uint32_t prv_nearest(const trk_tracker_cfg_t *cfg, const trk_site_t *site, uint32_t cell,
                            trk_prv_pair_t *pairs, uint32_t np)
{
    const int16_t *row = site->rss + (size_t)cell * site->n_aps;
    uint32_t i = 0, out = 0;
    while (i < np) {
        uint8_t keep[TRK_MAX_MEAS_APS];
        uint32_t j = i, a, k;
        while (j < np && pairs[j].tag == pairs[i].tag) {
            j++;
        }
        for (a = i; a < j; a++) {
            keep[a - i] = (a - i) < cfg->n_strongest; /* bit 0: among the strongest */
        }
        for (k = 0; k < cfg->n_nearest; k++) { /* bit 1: k-th strongest by the map */
            uint32_t best = j;
            for (a = i; a < j; a++) {
                if (!(keep[a - i] & 2u) && (best == j || row[pairs[a].ap] > row[pairs[best].ap])) {
                    best = a;
                }
            }
            if (best == j) {
                break;
            }
            keep[best - i] |= 2u;
        }
        for (a = i; a < j; a++) {
            if (keep[a - i]) {
                pairs[out++] = pairs[a];
            }
        }
        i = j;
    }
    return out;
}

/* How many readings per tag the pair builder keeps by their measured strength: all when the
 * map's choice (n_nearest) follows, which needs a track; a start has none, so it takes the
 * larger of the two counts by strength. */
static uint32_t prv_first_n(const trk_tracker_cfg_t *cfg, uint32_t started)
{
    if (cfg->n_nearest == 0) {
        return cfg->n_strongest;
    }
    if (started) {
        return 0;
    }
    return cfg->n_strongest > cfg->n_nearest ? cfg->n_strongest : cfg->n_nearest;
}

/* rss_span_db as the pair builder takes it: +inf when off. */
static float prv_span(const trk_tracker_cfg_t *cfg)
{
    return cfg->rss_span_db > 0.0f ? cfg->rss_span_db : INFINITY;
}

uint32_t trk_prv_readings(const trk_tracker_cfg_t *cfg, const trk_site_t *site, const trk_meas_t *m,
                          uint32_t best_cell, trk_prv_pair_t *pairs, uint32_t *n_unknown,
                          uint32_t *n_implausible)
{
    int started = best_cell != TRK_CELL_NONE;
    uint32_t np = trk_prv_pairs_build(site, m, prv_first_n(cfg, (uint32_t)started), cfg->rss_min_dbm,
                                      cfg->rss_max_dbm, prv_span(cfg), pairs, n_unknown, n_implausible);
    if (cfg->n_nearest && started) {
        np = prv_nearest(cfg, site, best_cell, pairs, np);
    }
    return np;
}
