/* The expansion of the kept paths over the reach relation (docs/tracker.md, "One update",
 * step 2): the constant-velocity predictions of the motion term and one application of the
 * relation per call. The hottest loop of an update with the kernel of the RSS term. */
#include <math.h>
#include "tracker_int.h"

void trk_prv_predict(const trk_tracker_t *t, trk_scratch_t *s, uint32_t k)
{
    const trk_cell_t *cells = t->site->cells;
    size_t base = (size_t)t->head * t->cfg.max_paths;
    uint32_t i, n = t->slot_n[t->head];
    float sk = t->cfg.motion_sigma_m * (float)k;
    float w = (t->last_k > 0 && sk > 0.0f) ? 1.0f / (2.0f * sk * sk) : 0.0f;
    float f = t->last_k > 0 ? t->cfg.motion_persistence * (float)k / (float)t->last_k : 0.0f;
    for (i = 0; i < n; i++) {
        const trk_cell_t *c1 = &cells[trk_prv_ring_cell(t, base + i)], *c0 = &cells[trk_prv_prev_cell(t, i)];
        s->pred[i].x = c1->x + f * (c1->x - c0->x);
        s->pred[i].y = c1->y + f * (c1->y - c0->y);
        s->pred[i].w = w;
    }
}

/* One edge into cell r with cost v from path o: the cheapest incoming cost wins, the first
 * of equal ones (edges are offered in the order of the paths, then of the reach lists).
 * Without branches: about 3 edges in 10 win, in no order a predictor can learn, and the
 * mispredicted branch cost more than the stores that are now always made (the same values
 * when the edge loses): 9.6 -> 7.2 us per update at 1 m, MP 100. A cell not yet reached in
 * this step has from == TRK_PRV_FROM_NONE (and best +inf, so any finite v wins). */
static inline uint32_t prv_relax(trk_prv_cell_t *cell, uint32_t *touched, uint32_t nt, uint32_t r,
                                 float v, uint32_t o)
{
    trk_prv_cell_t *p = &cell[r];
    float b = p->best;
    uint32_t f = p->from, lose = (uint32_t)(v < b) - 1u;  /* all ones when the edge loses */
    touched[nt] = r;
    nt += (uint32_t)(f == TRK_PRV_FROM_NONE);
    p->best = v < b ? v : b;                                /* minss */
    p->from = o ^ ((o ^ f) & lose);
    return nt;
}

/* The motion edges idx[j..end) of one path. Tried and dropped: the costs of four edges at a
 * time in SSE2 with a four-wide test against the cells' bests (2 % fewer instructions, 1 %
 * slower; docs/tracker.md). */
static uint32_t prv_edges_motion(const trk_cell_t *cells, trk_prv_cell_t *cell, uint32_t *touched,
                                 uint32_t nt, const uint32_t *idx, uint32_t j, uint32_t end,
                                 float cc, float px, float py, float w, uint32_t o)
{
    for (; j < end; j++) {
        uint32_t r = idx[j];
        float dx = cells[r].x - px, dy = cells[r].y - py;
        nt = prv_relax(cell, touched, nt, r, cc + (dx * dx + dy * dy) * w, o);
    }
    return nt;
}

uint32_t trk_prv_expand(const trk_site_t *site, trk_scratch_t *s, const trk_prv_entry_t *in,
                        uint32_t nin, int motion)
{
    uint32_t nt = 0, i;
    uint32_t *touched = s->touched;
    trk_prv_cell_t *cell = s->cell;
    const uint32_t *off = site->reach_off, *idx = site->reach_idx;
    const trk_cell_t *cells = site->cells;
    for (i = 0; i < nin; i++) {
        uint32_t c = in[i].cell, o = in[i].origin, j, end = off[c + 1u];
        const float cc = in[i].cost;
        const trk_prv_pred_t *pr = &s->pred[o];
        if (motion && pr->w > 0.0f) {
            /* The prediction in locals: the stores into cell[] could alias it otherwise, and
             * every edge would reload it. */
            nt = prv_edges_motion(cells, cell, touched, nt, idx, off[c], end, cc, pr->x, pr->y, pr->w, o);
            continue;
        }
        for (j = off[c]; j < end; j++) {
            nt = prv_relax(cell, touched, nt, idx[j], cc, o);
        }
    }
    return nt;
}
