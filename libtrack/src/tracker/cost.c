/* The RSS term of the tracker's cost: truncated squared differences between the measured
 * pairs and the radio map (kernels in rss_term.h), with the compensation hook (seed eq. 3.9)
 * applied wherever the measurement meets the map, so every correction reaches the start as
 * well as the updates. */
#include <math.h>
#include <string.h>
#include "tracker_int.h"

static void prv_rssk(const trk_tracker_cfg_t *cfg, float sigma_db, trk_prv_rssk_t *k)
{
    float clip_c = cfg->rss_clip_sigma * sigma_db * (float)TRK_RSS_SCALE;
    k->miss = trk_prv_round_c(cfg->missing_rss_dbm * (float)TRK_RSS_SCALE);
    k->floor = cfg->rss_floor_dbm > -1000.0f ? trk_prv_round_c(cfg->rss_floor_dbm * (float)TRK_RSS_SCALE)
                                             : (int32_t)INT16_MIN;
    k->clip = cfg->rss_clip_sigma > 0.0f ? trk_prv_round_c(clip_c) : (int32_t)INT16_MAX;
}

#if TRK_PRV_PACKED
/* The readings in groups of eight lanes for trk_prv_term_packed(). */
static void prv_pack(trk_prv_query_t *q)
{
    int16_t *gm = (int16_t *)(void *)q->gm, *gk = (int16_t *)(void *)q->gk;
    uint32_t i, n = (q->np + 7u) & ~7u;
    for (i = 0; i < n; i++) {
        gm[i] = i < q->np ? q->m[i] : 0;
        gk[i] = i < q->np ? -1 : 0;
        q->gap[i] = i < q->np ? q->ap[i] : 0;
    }
    q->n_groups = n / 8u;
    q->vmiss = _mm_set1_epi16((int16_t)q->k.miss);
    q->vfloor = _mm_set1_epi16((int16_t)q->k.floor);
    q->vclip = _mm_set1_epi16((int16_t)q->k.clip);
    /* each group adds at most 2 clip^2 to a 32-bit lane, and the four lanes are summed in
     * 32 bits: the total, at most 8 clip^2 a group, must fit */
    q->wide = (uint64_t)q->n_groups * 8u * (uint64_t)q->k.clip * (uint64_t)q->k.clip > UINT32_MAX;
}
#endif

void trk_prv_query_build(const trk_tracker_cfg_t *cfg, float sigma_db, const trk_prv_pair_t *pairs,
                         uint32_t np, trk_prv_query_t *q)
{
    uint32_t i;
    prv_rssk(cfg, sigma_db, &q->k);
    q->np = np;
    for (i = 0; i < np; i++) {
        q->ap[i] = pairs[i].ap;
        q->m[i] = (int16_t)trk_prv_round_c(pairs[i].m_c);
    }
#if TRK_PRV_PACKED
    prv_pack(q);
#endif
}

/* out (a copy of pairs) with each measured value shifted by the hook at (cell, prev_cell). */
static void prv_hook(const trk_tracker_cfg_t *cfg, const trk_site_t *site, uint32_t cell, uint32_t prev_cell,
                     const trk_prv_pair_t *pairs, uint32_t np, trk_prv_pair_t *out)
{
    uint32_t i;
    if (cfg->comp_cell_fn != NULL) {
        cfg->comp_cell_fn(cfg->comp_user, site, cell, prev_cell, out, np);
        return;
    }
    for (i = 0; i < np; i++) {
        out[i].m_c -= cfg->comp_fn(cfg->comp_user, site, cell, prev_cell, pairs[i].tag, pairs[i].ap) *
                      (float)TRK_RSS_SCALE;
    }
}

/* Pairs shifted by the hook at (cell, prev_cell), as the per-reading kernel takes them: AP
 * indices into ap, rounded values into m. */
static void prv_shift(const trk_tracker_cfg_t *cfg, const trk_site_t *site, uint32_t cell, uint32_t prev_cell,
                      const trk_prv_pair_t *pairs, uint32_t np, uint16_t *ap, int16_t *m)
{
    trk_prv_pair_t out[TRK_PRV_MAX_PAIRS];
    uint32_t i;
    memcpy(out, pairs, np * sizeof(*out));
    prv_hook(cfg, site, cell, prev_cell, pairs, np, out);
    for (i = 0; i < np; i++) {
        ap[i] = out[i].ap;
        m[i] = (int16_t)trk_prv_round_c(out[i].m_c);
    }
}

float trk_prv_cost_sse(const trk_tracker_cfg_t *cfg, const trk_site_t *site, uint32_t cell,
                       uint32_t prev_cell, const trk_prv_pair_t *pairs, const trk_prv_query_t *q)
{
    const int16_t *row = site->rss + (size_t)cell * site->n_aps;
#if TRK_PRV_PACKED
    trk_prv_pair_t out[TRK_PRV_MAX_PAIRS + 8u];
    __m128i gm[TRK_PRV_MAX_PAIRS / 8u];
    uint32_t n8 = (q->np + 7u) & ~7u;
    if (cfg->comp_fn == NULL) {
        return trk_prv_term_cell(site, cell, q);
    }
    /* the hook's shifted values straight into the packed kernel's lanes: no per-pair rounding
     * loop and no scalar sum for the hooked updates */
    memcpy(out, pairs, q->np * sizeof(*out));
    memset(&out[q->np], 0, (n8 - q->np) * sizeof(*out));
    prv_hook(cfg, site, cell, prev_cell, pairs, q->np, out);
    trk_prv_pack_values(out, n8, gm);
    return (float)trk_prv_term_packed_m(row, q, gm);
#else
    uint16_t ap[TRK_PRV_MAX_PAIRS];
    int16_t m[TRK_PRV_MAX_PAIRS];
    if (cfg->comp_fn == NULL) {
        return trk_prv_term_cell(site, cell, q);
    }
    prv_shift(cfg, site, cell, prev_cell, pairs, q->np, ap, m);
    return (float)trk_prv_term_pairs(row, ap, m, q->np, &q->k);
#endif
}

uint32_t trk_prv_cost_clipped(const trk_tracker_cfg_t *cfg, const trk_site_t *site, uint32_t cell,
                              uint32_t prev_cell, const trk_prv_pair_t *pairs, const trk_prv_query_t *q,
                              float *sse)
{
    uint16_t sap[TRK_PRV_MAX_PAIRS];
    int16_t sm[TRK_PRV_MAX_PAIRS];
    const uint16_t *ap = q->ap;
    const int16_t *m = q->m;
    const int16_t *row = site->rss + (size_t)cell * site->n_aps;
    trk_prv_rssk_t open = q->k;
    uint32_t i, n = 0;
    if (cfg->comp_fn != NULL) {
        prv_shift(cfg, site, cell, prev_cell, pairs, q->np, sap, sm);
        ap = sap;
        m = sm;
    }
    /* truncated where the untruncated difference is beyond the clip */
    open.clip = INT16_MAX;
    for (i = 0; i < q->np; i++) {
        n += trk_prv_term_abs(row[ap[i]], m[i], &open) > q->k.clip;
    }
    if (sse != NULL) {
        /* the sum trk_prv_cost_sse() gives (exact: any kernel gives the same) */
        *sse = (float)trk_prv_term_pairs(row, ap, m, q->np, &q->k);
    }
    return n;
}

uint32_t trk_prv_cost_fix(const trk_tracker_cfg_t *cfg, const trk_site_t *site, const trk_prv_pair_t *pairs,
                          const trk_prv_query_t *q)
{
    uint32_t c, best = 0;
    float best_sse = INFINITY;
    for (c = 0; c < site->n_cells; c++) {
        float sse = trk_prv_cost_sse(cfg, site, c, c, pairs, q);
        if (sse < best_sse) {
            best_sse = sse;
            best = c;
        }
    }
    return best;
}
