/* The fixed-memory Viterbi tracker (seed Algorithm 1) with a backpointer ring for fixed-lag
 * smoothing. All state is in the caller's buffer; per-cell work tables are in the scratch. */
#include <math.h>
#include <string.h>
#include "tracker_int.h"

#define PRV_NO_PARENT 0xFFFFu
#define PRV_MAX_START (1u + 8u * TRK_TRACKER_MAX_START_LEVELS)

/* Heading from the last estimates (seed eq. 3.5): current position minus the mean of the
 * previous K. Standing still keeps the last heading. */
typedef struct prv_heading {
    float x[TRK_TRACKER_HEADING_K];
    float y[TRK_TRACKER_HEADING_K];
    uint32_t n;
    uint32_t pos;
    float h;
} prv_heading_t;

struct trk_tracker {
    trk_tracker_cfg_t cfg;
    const trk_site_t *site;
    double cost_offset;   /* the stored costs are relative to this, so float keeps precision */
    double banked_s;      /* silence banked by empty updates, applied at the next real one */
    double *slot_t;       /* [n_slots] time of the update held by each ring slot */
    float *cost;          /* [MP] costs of the newest slot's paths (relative) */
    uint32_t *slot_n;     /* [n_slots] paths in each slot */
    uint32_t *cells;      /* [n_slots * MP] end cell of every kept path */
    uint16_t *parent;     /* [n_slots * MP] index of its path in the previous slot */
    uint32_t n_slots;     /* lag + 1 */
    uint32_t head;        /* newest slot */
    uint32_t best;        /* cheapest path of the newest slot */
    uint32_t n_pending;   /* updates whose smoothed position has not been emitted */
    uint32_t started;
    prv_heading_t h_rt;
    prv_heading_t h_sm;
};

/* ---- settings and memory ---------------------------------------------------------------- */

void trk_tracker_cfg_default(trk_tracker_cfg_t *cfg)
{
    memset(cfg, 0, sizeof(*cfg));
    cfg->max_paths = TRK_TRACKER_DEFAULT_PATHS;
    cfg->lag = TRK_TRACKER_DEFAULT_LAG;
    cfg->n_strongest = TRK_TRACKER_DEFAULT_STRONGEST;
    cfg->start_levels = TRK_TRACKER_DEFAULT_START_LEVELS;
    cfg->start_spacing_m = TRK_TRACKER_DEFAULT_START_SPACING_M;
    cfg->restart_gap_s = TRK_TRACKER_DEFAULT_RESTART_GAP_S;
    cfg->gate_mse_db2 = 0.0f;
    cfg->missing_rss_dbm = TRK_TRACKER_DEFAULT_MISSING_RSS_DBM;
    cfg->comp_fn = NULL;
    cfg->comp_user = NULL;
}

trk_status_t trk_tracker_cfg_check(const trk_tracker_cfg_t *cfg)
{
    if (cfg == NULL || cfg->max_paths == 0 || cfg->n_strongest == 0) {
        return TRK_E_ARG;
    }
    if (!isfinite(cfg->start_spacing_m) || cfg->start_spacing_m <= 0.0f ||
        !isfinite(cfg->restart_gap_s) || cfg->restart_gap_s < 0.0f ||
        !isfinite(cfg->gate_mse_db2) || cfg->gate_mse_db2 < 0.0f ||
        !isfinite(cfg->missing_rss_dbm)) {
        return TRK_E_ARG;
    }
    if (cfg->max_paths > TRK_TRACKER_MAX_PATHS || cfg->lag > TRK_TRACKER_MAX_LAG ||
        cfg->start_levels > TRK_TRACKER_MAX_START_LEVELS) {
        return TRK_E_RANGE;
    }
    return TRK_OK;
}

static size_t prv_round(size_t v)
{
    return (v + (TRK_ALIGN - 1u)) & ~(size_t)(TRK_ALIGN - 1u);
}

/* One layout for the size query and init, so "memory used == size query" by construction. */
static size_t prv_layout(const trk_tracker_cfg_t *cfg, trk_tracker_t *t, unsigned char *base)
{
    size_t slots = (size_t)cfg->lag + 1u, mp = cfg->max_paths;
    size_t off = prv_round(sizeof(trk_tracker_t));
    if (t != NULL) t->slot_t = (double *)(void *)(base + off);
    off = prv_round(off + slots * sizeof(double));
    if (t != NULL) t->cost = (float *)(void *)(base + off);
    off = prv_round(off + mp * sizeof(float));
    if (t != NULL) t->slot_n = (uint32_t *)(void *)(base + off);
    off = prv_round(off + slots * sizeof(uint32_t));
    if (t != NULL) t->cells = (uint32_t *)(void *)(base + off);
    off = prv_round(off + slots * mp * sizeof(uint32_t));
    if (t != NULL) t->parent = (uint16_t *)(void *)(base + off);
    off = prv_round(off + slots * mp * sizeof(uint16_t));
    return off;
}

trk_status_t trk_tracker_mem_size(const trk_tracker_cfg_t *cfg, size_t *size)
{
    trk_status_t st;
    if (size == NULL) {
        return TRK_E_ARG;
    }
    st = trk_tracker_cfg_check(cfg);
    if (st != TRK_OK) {
        return st;
    }
    *size = prv_layout(cfg, NULL, NULL);
    return TRK_OK;
}

static void prv_heading_reset(prv_heading_t *h)
{
    h->n = 0;
    h->pos = 0;
    h->h = NAN;
}

static float prv_heading_push(prv_heading_t *h, float x, float y)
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

void trk_tracker_reset(trk_tracker_t *t)
{
    if (t == NULL) {
        return;
    }
    t->started = 0;
    t->n_pending = 0;
    t->banked_s = 0.0;
    t->cost_offset = 0.0;
    t->head = 0;
    t->best = 0;
    prv_heading_reset(&t->h_rt);
    prv_heading_reset(&t->h_sm);
}

trk_status_t trk_tracker_init(void *buf, size_t len, const trk_tracker_cfg_t *cfg,
                              const trk_site_t *site, trk_tracker_t **out)
{
    trk_tracker_t *t;
    trk_status_t st;
    if (buf == NULL || site == NULL || out == NULL || ((uintptr_t)buf % TRK_ALIGN) != 0 ||
        site->n_cells == 0) {
        return TRK_E_ARG;
    }
    st = trk_tracker_cfg_check(cfg);
    if (st != TRK_OK) {
        return st;
    }
    if (len < prv_layout(cfg, NULL, NULL)) {
        return TRK_E_NOMEM;
    }
    t = (trk_tracker_t *)buf;
    /* All of it, not just the header: no page faults and no stale bytes in later updates. */
    memset(buf, 0, prv_layout(cfg, NULL, NULL));
    prv_layout(cfg, t, (unsigned char *)buf);
    t->cfg = *cfg;
    t->site = site;
    t->n_slots = cfg->lag + 1u;
    trk_tracker_reset(t);
    *out = t;
    return TRK_OK;
}

/* ---- outputs ------------------------------------------------------------------------------ */

static void prv_position(const trk_tracker_t *t, uint32_t cell, double time, uint8_t kind,
                         trk_position_t *p)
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

static uint32_t prv_prev_slot(const trk_tracker_t *t, uint32_t slot)
{
    return slot == 0 ? t->n_slots - 1u : slot - 1u;
}

/* Writes the best path's positions for the n_pending oldest-unemitted updates, in time order. */
static uint32_t prv_flush_into(trk_tracker_t *t, trk_position_t *pos)
{
    uint32_t n = t->n_pending, d, slot = t->head, idx = t->best;
    size_t mp = t->cfg.max_paths;
    for (d = 0; d < n; d++) {
        prv_position(t, t->cells[slot * mp + idx], t->slot_t[slot], TRK_KIND_SMOOTHED, &pos[n - 1u - d]);
        if (d + 1u < n) {
            idx = t->parent[slot * mp + idx];
            slot = prv_prev_slot(t, slot);
        }
    }
    for (d = 0; d < n; d++) {
        pos[d].heading = prv_heading_push(&t->h_sm, pos[d].x, pos[d].y);
    }
    t->n_pending = 0;
    return n;
}

/* After every committed update: the RT output and, once L updates are pending, the smoothed
 * position of the oldest of them (read back through L backpointers). */
static void prv_publish(trk_tracker_t *t, trk_update_out_t *out)
{
    size_t mp = t->cfg.max_paths;
    uint32_t head = t->head;
    prv_position(t, t->cells[head * mp + t->best], t->slot_t[head], TRK_KIND_RT, &out->rt);
    out->rt.heading = prv_heading_push(&t->h_rt, out->rt.x, out->rt.y);
    out->has_rt = 1;
    out->n_paths = t->slot_n[head];
    if (t->n_pending > t->cfg.lag) {
        uint32_t d, slot = head, idx = t->best;
        trk_position_t *p = &out->smoothed[out->n_smoothed++];
        for (d = 0; d < t->cfg.lag; d++) {
            idx = t->parent[slot * mp + idx];
            slot = prv_prev_slot(t, slot);
        }
        prv_position(t, t->cells[slot * mp + idx], t->slot_t[slot], TRK_KIND_SMOOTHED, p);
        p->heading = prv_heading_push(&t->h_sm, p->x, p->y);
        t->n_pending--;
    }
}

/* ---- the update ------------------------------------------------------------------------------ */

/* MSE [dB^2] of one candidate; the compensation hook (eq. 3.9) shifts each measured value. */
static float prv_emission(const trk_tracker_t *t, uint32_t cell, uint32_t prev_cell,
                          const trk_prv_pair_t *pairs, uint32_t np, float missing_c, float scale)
{
    const trk_site_t *site = t->site;
    trk_prv_pair_t shifted[TRK_PRV_MAX_PAIRS];
    uint32_t i;
    if (t->cfg.comp_fn == NULL) {
        return trk_prv_sse_c(site, cell, pairs, np, missing_c) * scale;
    }
    for (i = 0; i < np; i++) {
        shifted[i] = pairs[i];
        shifted[i].m_c -= t->cfg.comp_fn(t->cfg.comp_user, site, cell, prev_cell, pairs[i].tag,
                                         pairs[i].ap) * (float)TRK_RSS_SCALE;
    }
    return trk_prv_sse_c(site, cell, shifted, np, missing_c) * scale;
}

/* Makes the first kept[0..n) candidates the newest ring slot (n <= MP, already selected). */
static void prv_commit(trk_tracker_t *t, const trk_prv_entry_t *kept, uint32_t n, double time,
                       int first)
{
    size_t mp = t->cfg.max_paths, base;
    uint32_t i, best = 0, slot;
    float min_c;
    for (i = 1; i < n; i++) {
        if (kept[i].cost < kept[best].cost ||
            (kept[i].cost == kept[best].cost && kept[i].cell < kept[best].cell)) {
            best = i;
        }
    }
    min_c = kept[best].cost;
    slot = first ? 0u : (t->head + 1u == t->n_slots ? 0u : t->head + 1u);
    base = slot * mp;
    for (i = 0; i < n; i++) {
        t->cells[base + i] = kept[i].cell;
        t->parent[base + i] = first ? (uint16_t)PRV_NO_PARENT : (uint16_t)kept[i].origin;
        t->cost[i] = kept[i].cost - min_c;
    }
    t->slot_n[slot] = n;
    t->slot_t[slot] = time;
    t->head = slot;
    t->best = best;
    t->cost_offset = (first ? 0.0 : t->cost_offset) + (double)min_c;
    t->n_pending++;
}

static void prv_start(trk_tracker_t *t, trk_scratch_t *s, const trk_prv_pair_t *pairs,
                      uint32_t np, double time, trk_update_out_t *out)
{
    uint32_t cells[PRV_MAX_START], n, i, keep;
    float missing_c = t->cfg.missing_rss_dbm * (float)TRK_RSS_SCALE;
    float scale = 1.0f / ((float)TRK_RSS_SCALE * (float)TRK_RSS_SCALE * (float)np);
    trk_prv_entry_t *e = s->fa;
    n = trk_prv_start_cells(t->site, pairs, np, missing_c, t->cfg.start_levels,
                            t->cfg.start_spacing_m, cells);
    for (i = 0; i < n; i++) {
        e[i].cell = cells[i];
        e[i].origin = 0;
        e[i].cost = prv_emission(t, cells[i], cells[i], pairs, np, missing_c, scale);
    }
    keep = n < t->cfg.max_paths ? n : t->cfg.max_paths;
    trk_prv_select(e, n, keep);
    t->n_pending = 0;
    t->banked_s = 0.0;
    prv_heading_reset(&t->h_rt);
    prv_heading_reset(&t->h_sm);
    prv_commit(t, e, keep, time, 1);
    t->started = 1;
    out->restarted = 1;
    out->steps = 0;
    prv_publish(t, out);
}

static uint32_t prv_steps(const trk_site_t *site, double dt)
{
    double k;
    if (!(site->dt_s > 0.0f)) {
        return 1;
    }
    k = floor(dt / (double)site->dt_s + 0.5);
    if (k < 1.0) {
        return 1;
    }
    /* More steps than cells cannot change anything: after the site's diameter in steps every
     * cell already holds the cheapest reachable origin (the expansion also stops early at
     * that fixed point). */
    if (k > (double)site->n_cells) {
        return site->n_cells;
    }
    return (uint32_t)k;
}

/* Applies the reach relation once to in[0..nin): per reached cell the cheapest incoming cost
 * and its origin (s->cell). Returns the reached count (cells in s->touched); the caller
 * releases them with trk_prv_scratch_release() once it has read them. */
static uint32_t prv_expand(const trk_site_t *site, trk_scratch_t *s, const trk_prv_entry_t *in,
                           uint32_t nin)
{
    uint32_t nt = 0, i;
    uint32_t *touched = s->touched;
    trk_prv_cell_t *cell = s->cell;
    const uint32_t *off = site->reach_off, *idx = site->reach_idx;
    for (i = 0; i < nin; i++) {
        uint32_t c = in[i].cell, o = in[i].origin, j, end = off[c + 1u];
        float cc = in[i].cost;
        for (j = off[c]; j < end; j++) {
            trk_prv_cell_t *p = &cell[idx[j]];
            if (cc < p->best) {
                if (p->best == INFINITY) {
                    touched[nt++] = idx[j];
                }
                p->best = cc;
                p->from = o;
            }
        }
    }
    return nt;
}

trk_status_t trk_tracker_update(trk_tracker_t *t, trk_scratch_t *s, const trk_meas_t *m,
                                double dt_s, trk_update_out_t *out)
{
    trk_prv_pair_t pairs[TRK_PRV_MAX_PAIRS];
    uint32_t np, unknown = 0, k, step, nin, nc = 0, i, keep;
    const trk_site_t *site;
    trk_prv_entry_t *in, *ob;
    float missing_c, scale, gate;
    size_t mp, base;
    double total;
    trk_status_t st;

    if (t == NULL || s == NULL || m == NULL || out == NULL || !isfinite(dt_s) || dt_s < 0.0 ||
        (out->smoothed == NULL && out->smoothed_cap > 0)) {
        return TRK_E_ARG;
    }
    st = trk_prv_meas_check(m);
    if (st != TRK_OK) {
        return st;
    }
    site = t->site;
    if (out->smoothed_cap < t->cfg.lag + 1u || s->cap_cells < site->n_cells) {
        return TRK_E_NOMEM;
    }
    out->n_smoothed = 0;
    out->has_rt = 0;
    out->restarted = 0;
    out->steps = 0;
    out->n_paths = t->started ? t->slot_n[t->head] : 0u;
    np = trk_prv_pairs_build(site, m, t->cfg.n_strongest, pairs, &unknown);
    out->n_pairs = np;
    out->n_unknown_aps = unknown;

    if (np == 0) {
        if (t->started) {
            t->banked_s += dt_s;
        }
        return TRK_OK;
    }
    if (!t->started) {
        prv_start(t, s, pairs, np, m->t, out);
        return TRK_OK;
    }
    total = t->banked_s + dt_s;
    if (t->cfg.restart_gap_s > 0.0f && total >= (double)t->cfg.restart_gap_s) {
        out->n_smoothed = prv_flush_into(t, out->smoothed);
        prv_start(t, s, pairs, np, m->t, out);
        return TRK_OK;
    }
    t->banked_s = 0.0;

    k = prv_steps(site, total);
    mp = t->cfg.max_paths;
    base = (size_t)t->head * mp;
    in = s->fa;
    nin = t->slot_n[t->head];
    for (i = 0; i < nin; i++) {
        in[i].cost = t->cost[i];
        in[i].cell = t->cells[base + i];
        in[i].origin = i;
    }
    missing_c = t->cfg.missing_rss_dbm * (float)TRK_RSS_SCALE;
    scale = 1.0f / ((float)TRK_RSS_SCALE * (float)TRK_RSS_SCALE * (float)np);
    gate = t->cfg.gate_mse_db2;
    ob = s->fb;
    for (step = 1; step <= k; step++) {
        uint32_t nt = prv_expand(site, s, in, nin);
        const uint32_t *touched = s->touched;
        const trk_prv_cell_t *cell = s->cell;
        ob = (in == s->fa) ? s->fb : s->fa;
        if (step < k) {
            /* Intermediate steps have no measurement: costs carry over unchanged. Once a
             * step reaches no new cell and lowers no cost, the rest would repeat it. */
            int changed = nt != nin;
            for (i = 0; !changed && i < nin; i++) {
                changed = cell[in[i].cell].best < in[i].cost;
            }
            for (i = 0; i < nt; i++) {
                uint32_t r = touched[i];
                ob[i].cost = cell[r].best;
                ob[i].cell = r;
                ob[i].origin = cell[r].from;
            }
            trk_prv_scratch_release(s, nt);
            in = ob;
            nin = nt;
            if (!changed) {
                step = k - 1u;
            }
            continue;
        }
        for (i = 0; i < nt; i++) {
            uint32_t r = touched[i], o = cell[r].from;
            float e = prv_emission(t, r, t->cells[base + o], pairs, np, missing_c, scale);
            if (gate > 0.0f && e > gate) {
                continue;
            }
            ob[nc].cost = cell[r].best + e;
            ob[nc].cell = r;
            ob[nc].origin = o;
            nc++;
        }
        trk_prv_scratch_release(s, nt);
    }
    out->steps = k;
    if (nc == 0) {
        /* No path survived the gate: the track is lost, start over from this measurement. */
        out->n_smoothed = prv_flush_into(t, out->smoothed);
        prv_start(t, s, pairs, np, m->t, out);
        out->steps = k;
        return TRK_OK;
    }
    keep = nc < t->cfg.max_paths ? nc : t->cfg.max_paths;
    trk_prv_select(ob, nc, keep);
    prv_commit(t, ob, keep, m->t, 0);
    prv_publish(t, out);
    return TRK_OK;
}

trk_status_t trk_tracker_flush(trk_tracker_t *t, trk_position_t *pos, uint32_t cap, uint32_t *n)
{
    if (t == NULL || n == NULL || (pos == NULL && cap > 0)) {
        return TRK_E_ARG;
    }
    if (t->started && cap < t->n_pending) {
        return TRK_E_NOMEM;
    }
    *n = t->started ? prv_flush_into(t, pos) : 0u;
    trk_tracker_reset(t);
    return TRK_OK;
}

trk_status_t trk_tracker_start_cells(const trk_site_t *site, const trk_tracker_cfg_t *cfg,
                                     const trk_meas_t *m, uint32_t *cells, uint32_t cap,
                                     uint32_t *n)
{
    trk_prv_pair_t pairs[TRK_PRV_MAX_PAIRS];
    uint32_t tmp[PRV_MAX_START], np, unknown, cnt, i;
    trk_status_t st;
    if (site == NULL || m == NULL || cells == NULL || n == NULL || site->n_cells == 0) {
        return TRK_E_ARG;
    }
    st = trk_tracker_cfg_check(cfg);
    if (st != TRK_OK) {
        return st == TRK_E_RANGE ? TRK_E_ARG : st;
    }
    st = trk_prv_meas_check(m);
    if (st != TRK_OK) {
        return st;
    }
    np = trk_prv_pairs_build(site, m, cfg->n_strongest, pairs, &unknown);
    if (np == 0) {
        return TRK_E_EMPTY;
    }
    cnt = trk_prv_start_cells(site, pairs, np, cfg->missing_rss_dbm * (float)TRK_RSS_SCALE,
                              cfg->start_levels, cfg->start_spacing_m, tmp);
    if (cap < cnt) {
        return TRK_E_NOMEM;
    }
    for (i = 0; i < cnt; i++) {
        cells[i] = tmp[i];
    }
    *n = cnt;
    return TRK_OK;
}
