/* Stateless baselines: basic fingerprinting (seed eq. 3.1/3.2) and WLS (eq. 4.17). */
#include <math.h>
#include "trk/baseline.h"
#include "tracker_int.h"

void trk_baseline_cfg_default(trk_baseline_cfg_t *cfg)
{
    cfg->n_strongest = TRK_BASELINE_DEFAULT_STRONGEST;
    cfg->missing_rss_dbm = TRK_TRACKER_DEFAULT_MISSING_RSS_DBM;
}

uint32_t trk_prv_basic_cell(const trk_site_t *site, const trk_prv_pair_t *pairs, uint32_t n, float missing_c,
                            double *mse)
{
    uint32_t c, best = 0;
    float best_sse = INFINITY;
    for (c = 0; c < site->n_cells; c++) {
        float sse = trk_prv_sse_c(site, c, pairs, n, missing_c);
        if (sse < best_sse) {
            best_sse = sse;
            best = c;
        }
    }
    *mse = (double)best_sse / ((double)TRK_RSS_SCALE * TRK_RSS_SCALE) / (double)n;
    return best;
}

static trk_status_t prv_prepare(const trk_site_t *site, const trk_baseline_cfg_t *cfg, const trk_meas_t *m,
                                trk_fix_t *out, trk_baseline_cfg_t *use, trk_prv_pair_t *pairs, uint32_t *np)
{
    uint32_t implausible = 0;
    trk_status_t st;
    if (site == NULL || m == NULL || out == NULL || site->n_cells == 0) {
        return TRK_E_ARG;
    }
    if (cfg != NULL) {
        *use = *cfg;
    } else {
        trk_baseline_cfg_default(use);
    }
    if (!isfinite(use->missing_rss_dbm)) {
        return TRK_E_ARG;
    }
    st = trk_prv_meas_check(m);
    if (st != TRK_OK) {
        return st;
    }
    /* The baselines see every reading as measured (no plausibility range): they are the
     * seed's methods, kept for comparison. */
    *np = trk_prv_pairs_build(site, m, use->n_strongest, -INFINITY, INFINITY, INFINITY, pairs,
                              &out->n_unknown_aps, &implausible);
    out->n_pairs = *np;
    return *np == 0 ? TRK_E_EMPTY : TRK_OK;
}

static void prv_fill(const trk_site_t *site, uint32_t cell, double cost, trk_fix_t *out)
{
    const trk_cell_t *c = &site->cells[cell];
    out->cell = cell;
    out->cost = cost;
    out->x = c->x;
    out->y = c->y;
    out->room = c->room;
    out->floor = c->floor;
    out->reserved = 0;
}

trk_status_t trk_baseline_basic(const trk_site_t *site, const trk_baseline_cfg_t *cfg, const trk_meas_t *m,
                                trk_fix_t *out)
{
    trk_baseline_cfg_t use;
    trk_prv_pair_t pairs[TRK_PRV_MAX_PAIRS];
    uint32_t np = 0, cell;
    double mse;
    trk_status_t st = prv_prepare(site, cfg, m, out, &use, pairs, &np);
    if (st != TRK_OK) {
        return st;
    }
    cell = trk_prv_basic_cell(site, pairs, np, use.missing_rss_dbm * (float)TRK_RSS_SCALE, &mse);
    prv_fill(site, cell, mse, out);
    return TRK_OK;
}

trk_status_t trk_baseline_wls(const trk_site_t *site, const trk_baseline_cfg_t *cfg, const trk_meas_t *m,
                              trk_fix_t *out)
{
    trk_baseline_cfg_t use;
    trk_prv_pair_t pairs[TRK_PRV_MAX_PAIRS];
    float w[TRK_PRV_MAX_PAIRS];
    uint32_t np = 0, i, c, best = 0;
    float missing_c, best_cost = INFINITY;
    trk_status_t st = prv_prepare(site, cfg, m, out, &use, pairs, &np);
    if (st != TRK_OK) {
        return st;
    }
    missing_c = use.missing_rss_dbm * (float)TRK_RSS_SCALE;
    for (i = 0; i < np; i++) {
        /* The seed's weighting for negative dBm: divide by |RSS| (eq. 4.17 note). */
        float a = fabsf(pairs[i].m_c) / (float)TRK_RSS_SCALE;
        w[i] = 1.0f / (a < 1.0f ? 1.0f : a);
    }
    for (c = 0; c < site->n_cells; c++) {
        const int16_t *row = site->rss + (size_t)c * site->n_aps;
        float sum = 0.0f;
        for (i = 0; i < np; i++) {
            int16_t r = row[pairs[i].ap];
            float ref = (r == TRK_RSS_NONE) ? missing_c : (float)r;
            float d = pairs[i].m_c - ref;
            sum += w[i] * d * d;
        }
        if (sum < best_cost) {
            best_cost = sum;
            best = c;
        }
    }
    prv_fill(site, best, sqrt((double)best_cost) / (double)TRK_RSS_SCALE, out);
    return TRK_OK;
}
