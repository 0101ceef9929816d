/* What a tracker publishes: the real-time position (soft: the cost-weighted mean of the kept
 * paths' ends; or the end of the cheapest path), the cheapest path's end, and the fixed-lag
 * smoothed position read back through the ring of backpointers. */
#include <math.h>
#include "tracker_int.h"
#include "exp_neg.h"

/* Paths more than this many nats above the best weigh < 6.2e-6 of it in a soft mean: skipped.
 * The ~50 such paths of a typical update (of 100) would move a mean over 10 m by at most
 * 3 mm, and skipping them halves the work of both soft outputs (30 nats before: 97 paths). */
#define PRV_SOFT_MAX_NATS 12.0f

void trk_prv_heading_reset(trk_prv_heading_t *h)
{
    h->n = 0;
    h->pos = 0;
    h->h = NAN;
}

static float prv_heading_push(trk_prv_heading_t *h, float x, float y)
{
    if (h->n > 0) {
        float mx = 0.0f, my = 0.0f, dx, dy;
        uint32_t i;
        for (i = 0; i < h->n; i++) {
            mx += h->x[i];
            my += h->y[i];
        }
        dx = x - mx / (float)h->n;
        dy = y - my / (float)h->n;
        if (dx * dx + dy * dy > 1e-12f) {
            h->h = atan2f(dy, dx);
        }
    }
    h->x[h->pos] = x;
    h->y[h->pos] = y;
    h->pos = (h->pos + 1u) % TRK_TRACKER_HEADING_K;
    if (h->n < TRK_TRACKER_HEADING_K) {
        h->n++;
    }
    return h->h;
}

static void prv_position(const trk_tracker_t *t, uint32_t cell, double time, uint8_t kind, trk_position_t *p)
{
    const trk_cell_t *c = &t->site->cells[cell];
    p->t = time;
    p->cost = t->cost_offset + (double)t->cost[t->best];
    p->entity = t->cfg.entity;
    p->cell = cell;
    p->x = c->x;
    p->y = c->y;
    p->heading = NAN;
    p->room = c->room;
    p->kind = kind;
    p->floor = c->floor;
}

/* Turns p (a cell position on the best path) into the weighted mean of the end cells of
 * slot's paths t->widx[0..n_w) with weights t->wa, over the cells on the best path's floor only
 * (a mean of two floors' points is on neither). The mean of several modes can fall on a wall or
 * outside the plan: it is then placed on the nearest walkable cell's centre (same floor as the
 * best path), so a published position is always somewhere a person can be. */
static void prv_soften(const trk_tracker_t *t, uint32_t slot, trk_position_t *p)
{
    const trk_site_t *site = t->site;
    size_t base = (size_t)slot * t->cfg.max_paths;
    const uint16_t *idx = t->widx;
    const float *w = t->wa;
    double sx = 0.0, sy = 0.0, sw = 0.0;
    uint32_t j, c, n = t->n_w;
    int inside = 0;
    for (j = 0; j < n; j++) {
        const trk_cell_t *cl = &site->cells[trk_prv_ring_cell(t, base + idx[j])];
        if (cl->floor != p->floor)
            continue;
        sx += (double)w[j] * cl->x;
        sy += (double)w[j] * cl->y;
        sw += (double)w[j];
    }
    if (!(sw > 0.0)) {
        return;
    }
    c = trk_prv_locate(site, (float)(sx / sw), (float)(sy / sw), p->floor, &inside);
    p->cell = c;
    p->room = site->cells[c].room;
    if (inside) {
        p->x = (float)(sx / sw);
        p->y = (float)(sy / sw);
    } else {
        p->x = site->cells[c].x;
        p->y = site->cells[c].y;
    }
}

/* The weights exp(-(cost - best)) of the newest slot's paths that count (the others weigh less
 * than 6.2e-6 of the best), in path order: t->wa, t->widx, t->n_w. All weights first (four at a time where
 * there are vectors; the costs clamped to the range trk_prv_exp_neg() takes), then the list. */
static void prv_head_weights(trk_tracker_t *t)
{
    uint32_t i = 0, n = t->slot_n[t->head], k = 0;
    const float *cost = t->cost; /* relative to the best: >= 0 */
    float *w = t->wa;
    uint16_t *idx = t->widx;
#if TRK_PRV_EXP4
    for (; i + 4u <= n; i += 4u) {
        __m128 c = _mm_min_ps(_mm_loadu_ps(&cost[i]), _mm_set1_ps(PRV_SOFT_MAX_NATS));
        _mm_storeu_ps(&w[i], trk_prv_exp_neg4(c));
    }
#endif
    for (; i < n; i++) {
        w[i] = trk_prv_exp_neg(cost[i] < PRV_SOFT_MAX_NATS ? cost[i] : PRV_SOFT_MAX_NATS);
    }
    for (i = 0; i < n; i++) {
        /* always written, kept by the count: about half the paths weigh, in no order a
         * predictor could learn (k <= i: in place) */
        w[k] = w[i];
        idx[k] = (uint16_t)i;
        k += (uint32_t)(cost[i] < PRV_SOFT_MAX_NATS);
    }
    t->n_w = k;
}

/* Moves the weighted paths of slot to their parents in the slot before: a position d updates
 * back weighs the paths descending from it. Each entry keeps its own weight (a parent with
 * several weighted children appears once per child): one lookup per entry, instead of clearing
 * and summing per path of every slot back. Merging the entries that reach the same parent
 * shrinks the list as the paths coalesce (82 000 instead of 84 600 instructions per update),
 * but its branch mispredicts: 6.9 instead of 6.2 us (docs/tracker.md, "Fourth round"). */
static void prv_weights_back(trk_tracker_t *t, uint32_t slot)
{
    size_t base = (size_t)slot * t->cfg.max_paths;
    uint16_t *idx = t->widx; /* a local: a store through it could alias the uint8 parents */
    uint32_t j, n = t->n_w;
    if (t->parent8 != NULL) {
        const uint8_t *par = &t->parent8[base];
        for (j = 0; j < n; j++) {
            idx[j] = par[idx[j]];
        }
    } else {
        const uint16_t *par = &t->parent16[base];
        for (j = 0; j < n; j++) {
            idx[j] = par[idx[j]];
        }
    }
}

static uint32_t prv_prev_slot(const trk_tracker_t *t, uint32_t slot)
{
    return slot == 0 ? t->n_slots - 1u : slot - 1u;
}

uint32_t trk_prv_flush_into(trk_tracker_t *t, trk_position_t *pos)
{
    uint32_t n = t->n_pending, d, slot = t->head, idx = t->best;
    size_t mp = t->cfg.max_paths;
    if (t->cfg.soft_smoothed) {
        prv_head_weights(t);
    }
    for (d = 0; d < n; d++) {
        trk_position_t *p = &pos[n - 1u - d];
        prv_position(t, trk_prv_ring_cell(t, slot * mp + idx), t->slot_t[slot], TRK_KIND_SMOOTHED, p);
        if (t->cfg.soft_smoothed) {
            prv_soften(t, slot, p);
        }
        if (d + 1u < n) {
            if (t->cfg.soft_smoothed) {
                prv_weights_back(t, slot);
            }
            idx = trk_prv_parent(t, slot * mp + idx);
            slot = prv_prev_slot(t, slot);
        }
    }
    for (d = 0; d < n; d++) {
        pos[d].heading = prv_heading_push(&t->h_sm, pos[d].x, pos[d].y);
    }
    t->n_pending = 0;
    return n;
}

void trk_prv_publish(trk_tracker_t *t, trk_update_out_t *out)
{
    size_t mp = t->cfg.max_paths;
    uint32_t head = t->head;
    int weights = t->cfg.soft_rt || t->cfg.soft_smoothed;
    prv_position(t, trk_prv_ring_cell(t, head * mp + t->best), t->slot_t[head], TRK_KIND_RT, &out->best);
    out->rt = out->best;
    if (weights) {
        prv_head_weights(t);
    }
    if (t->cfg.soft_rt) {
        prv_soften(t, head, &out->rt);
    }
    out->rt.heading = prv_heading_push(&t->h_rt, out->rt.x, out->rt.y);
    out->best.heading = out->rt.heading;
    out->has_rt = 1;
    out->n_paths = t->slot_n[head];
    if (t->n_pending > t->cfg.lag) {
        uint32_t d, slot = head, idx = t->best;
        trk_position_t *p = &out->smoothed[out->n_smoothed++];
        for (d = 0; d < t->cfg.lag; d++) {
            if (t->cfg.soft_smoothed) {
                prv_weights_back(t, slot);
            }
            idx = trk_prv_parent(t, slot * mp + idx);
            slot = prv_prev_slot(t, slot);
        }
        prv_position(t, trk_prv_ring_cell(t, slot * mp + idx), t->slot_t[slot], TRK_KIND_SMOOTHED, p);
        if (t->cfg.soft_smoothed) {
            prv_soften(t, slot, p);
        }
        p->heading = prv_heading_push(&t->h_sm, p->x, p->y);
        t->n_pending--;
    }
}
