/* The RSS term of the tracker's cost: truncated squared differences between the measured
 * pairs and the radio map, with the compensation hook (seed eq. 3.9) applied wherever the
 * measurement meets the map, so every correction reaches the start as well as the updates. */
#include <math.h>
#include <string.h>
#include "tracker_int.h"

/* Copies pairs with each measured value shifted by the hook at (cell, prev_cell). */
static void prv_shift(const trk_tracker_cfg_t *cfg, const trk_site_t *site, uint32_t cell, uint32_t prev_cell,
                      const trk_prv_pair_t *pairs, uint32_t np, trk_prv_pair_t *out)
{
    uint32_t i;
    if (cfg->comp_cell_fn != NULL) {
        memcpy(out, pairs, np * sizeof(*out));
        cfg->comp_cell_fn(cfg->comp_user, site, cell, prev_cell, out, np);
        return;
    }
    for (i = 0; i < np; i++) {
        out[i] = pairs[i];
        out[i].m_c -= cfg->comp_fn(cfg->comp_user, site, cell, prev_cell, pairs[i].tag, pairs[i].ap) *
                      (float)TRK_RSS_SCALE;
    }
}

float trk_prv_cost_sse(const trk_tracker_cfg_t *cfg, const trk_site_t *site, uint32_t cell,
                       uint32_t prev_cell, const trk_prv_pair_t *pairs, uint32_t np, float missing_c,
                       float floor_c, float clip2_c)
{
    trk_prv_pair_t shifted[TRK_PRV_MAX_PAIRS];
    if (cfg->comp_fn == NULL) {
        return trk_prv_sse_clip_c(site, cell, pairs, np, missing_c, floor_c, clip2_c);
    }
    prv_shift(cfg, site, cell, prev_cell, pairs, np, shifted);
    return trk_prv_sse_clip_c(site, cell, shifted, np, missing_c, floor_c, clip2_c);
}

uint32_t trk_prv_cost_clipped(const trk_tracker_cfg_t *cfg, const trk_site_t *site, uint32_t cell,
                              uint32_t prev_cell, const trk_prv_pair_t *pairs, uint32_t np, float missing_c,
                              float floor_c, float clip2_c, float *sse)
{
    trk_prv_pair_t shifted[TRK_PRV_MAX_PAIRS];
    const trk_prv_pair_t *p = pairs;
    const int16_t *row = site->rss + (size_t)cell * site->n_aps;
    uint32_t i, n = 0;
    if (cfg->comp_fn != NULL) {
        prv_shift(cfg, site, cell, prev_cell, pairs, np, shifted);
        p = shifted;
    }
    for (i = 0; i < np; i++) {
        n += trk_prv_sq_floor(row, &p[i], missing_c, floor_c) > clip2_c;
    }
    if (sse != NULL) {
        /* the kernel of trk_prv_cost_sse(), so the sum is bit for bit the same */
        *sse = trk_prv_sse_clip_c(site, cell, p, np, missing_c, floor_c, clip2_c);
    }
    return n;
}

uint32_t trk_prv_cost_fix(const trk_tracker_cfg_t *cfg, const trk_site_t *site, const trk_prv_pair_t *pairs,
                          uint32_t np, float missing_c, float floor_c, float clip2_c)
{
    uint32_t c, best = 0;
    float best_sse = INFINITY;
    for (c = 0; c < site->n_cells; c++) {
        float sse = trk_prv_cost_sse(cfg, site, c, c, pairs, np, missing_c, floor_c, clip2_c);
        if (sse < best_sse) {
            best_sse = sse;
            best = c;
        }
    }
    return best;
}
