/* The fixed-memory Viterbi tracker (seed Algorithm 1) with a backpointer ring for fixed-lag
 * smoothing. All state is in the caller's buffer; per-cell work tables are in the scratch. */
#include <math.h>
#include <string.h>
#include "tracker_int.h"

#define PRV_NO_PARENT 0xFFFFu
#define PRV_MAX_START (1u + 8u * TRK_TRACKER_MAX_START_LEVELS)

/* ---- settings and memory ---------------------------------------------------------------- */

void trk_tracker_cfg_default(trk_tracker_cfg_t *cfg)
{
    memset(cfg, 0, sizeof(*cfg));
    cfg->max_paths = TRK_TRACKER_DEFAULT_PATHS;
    cfg->lag = TRK_TRACKER_DEFAULT_LAG;
    cfg->n_strongest = TRK_TRACKER_DEFAULT_STRONGEST;
    cfg->n_nearest = TRK_TRACKER_DEFAULT_NEAREST;
    cfg->start_levels = TRK_TRACKER_DEFAULT_START_LEVELS;
    cfg->start_spacing_m = TRK_TRACKER_DEFAULT_START_SPACING_M;
    cfg->restart_gap_s = TRK_TRACKER_DEFAULT_RESTART_GAP_S;
    cfg->gate_mse_db2 = 0.0f;
    cfg->missing_rss_dbm = TRK_TRACKER_DEFAULT_MISSING_RSS_DBM;
    cfg->rss_sigma_db = TRK_TRACKER_DEFAULT_RSS_SIGMA_DB;
    cfg->rss_sigma_auto = TRK_TRACKER_DEFAULT_RSS_SIGMA_AUTO;
    cfg->rss_clip_sigma = TRK_TRACKER_DEFAULT_RSS_CLIP_SIGMA;
    cfg->motion_sigma_m = TRK_TRACKER_DEFAULT_MOTION_SIGMA_M;
    cfg->motion_persistence = TRK_TRACKER_DEFAULT_MOTION_PERSISTENCE;
    cfg->rss_min_dbm = TRK_TRACKER_DEFAULT_RSS_MIN_DBM;
    cfg->rss_floor_dbm = TRK_TRACKER_DEFAULT_RSS_FLOOR_DBM;
    cfg->rss_span_db = TRK_TRACKER_DEFAULT_RSS_SPAN_DB;
    cfg->rss_max_dbm = TRK_TRACKER_DEFAULT_RSS_MAX_DBM;
    cfg->rss_norm = TRK_TRACKER_DEFAULT_RSS_NORM;
    cfg->soft_rt = 1;
    cfg->soft_smoothed = TRK_TRACKER_DEFAULT_SOFT_SMOOTHED;
    cfg->comp_fn = NULL;
    cfg->comp_cell_fn = NULL;
    cfg->comp_user = NULL;
}

trk_status_t trk_tracker_cfg_check(const trk_tracker_cfg_t *cfg)
{
    if (cfg == NULL || cfg->max_paths == 0 || cfg->soft_rt > 1u || cfg->soft_smoothed > 1u ||
        cfg->rss_sigma_auto > 1u || cfg->rss_norm > TRK_RSS_NORM_SUM) {
        return TRK_E_ARG;
    }
    if (!isfinite(cfg->start_spacing_m) || cfg->start_spacing_m <= 0.0f || !isfinite(cfg->restart_gap_s) ||
        cfg->restart_gap_s < 0.0f || !isfinite(cfg->gate_mse_db2) || cfg->gate_mse_db2 < 0.0f ||
        !isfinite(cfg->missing_rss_dbm) || !isfinite(cfg->rss_sigma_db) || cfg->rss_sigma_db <= 0.0f ||
        !isfinite(cfg->rss_clip_sigma) || cfg->rss_clip_sigma < 0.0f || !isfinite(cfg->motion_sigma_m) ||
        cfg->motion_sigma_m < 0.0f || !(cfg->motion_persistence >= 0.0f && cfg->motion_persistence <= 1.0f) ||
        !isfinite(cfg->rss_min_dbm) || !isfinite(cfg->rss_max_dbm) || !isfinite(cfg->rss_floor_dbm) ||
        !isfinite(cfg->rss_span_db) || cfg->rss_span_db < 0.0f || cfg->rss_min_dbm >= cfg->rss_max_dbm) {
        return TRK_E_ARG;
    }
    if (cfg->max_paths > TRK_TRACKER_MAX_PATHS || cfg->lag > TRK_TRACKER_MAX_LAG ||
        cfg->start_levels > TRK_TRACKER_MAX_START_LEVELS) {
        return TRK_E_RANGE;
    }
    return TRK_OK;
}

/* ---- the update ------------------------------------------------------------------------------ */

/* The per-update scales of the cost (docs/tracker.md, "The cost"); the RSS term's own
 * constants are in the query (cost.c). */
typedef struct prv_costs {
    float to_mse;  /* sum of squares [centi-dB^2] -> mean [dB^2] */
    float to_nats; /* mean [dB^2] -> nats: 1 / (2 sigma^2) */
} prv_costs_t;

static void prv_costs(const trk_tracker_cfg_t *cfg, float sigma_db, uint32_t np, prv_costs_t *c)
{
    c->to_mse = 1.0f / ((float)TRK_RSS_SCALE * (float)TRK_RSS_SCALE * (float)np);
    c->to_nats = 1.0f / (2.0f * sigma_db * sigma_db);
    if (cfg->rss_norm == TRK_RSS_NORM_SQRT) {
        c->to_nats *= sqrtf((float)np);
    } else if (cfg->rss_norm == TRK_RSS_NORM_SUM) {
        c->to_nats *= (float)np;
    }
}

/* Makes the first kept[0..n) candidates the newest ring slot (n <= MP, already selected).
 * prev[i] is the cell of candidate i's parent (the cell itself at a start). */
static void prv_commit(trk_tracker_t *t, const trk_prv_entry_t *kept, const uint32_t *prev, uint32_t n,
                       double time, int first)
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
        uint32_t par = first ? PRV_NO_PARENT : kept[i].origin;
        if (t->parent8 != NULL) {
            t->parent8[base + i] = (uint8_t)par;
        } else {
            t->parent16[base + i] = (uint16_t)par;
        }
        t->cost[i] = kept[i].cost - min_c;
    }
    if (t->cell16) {
        for (i = 0; i < n; i++) {
            t->cells16[base + i] = (uint16_t)kept[i].cell;
            t->prev16[i] = (uint16_t)prev[i];
        }
    } else {
        for (i = 0; i < n; i++) {
            t->cells32[base + i] = kept[i].cell;
            t->prev32[i] = prev[i];
        }
    }
    t->slot_n[slot] = n;
    t->slot_t[slot] = time;
    t->head = slot;
    t->best = best;
    t->cost_offset = (first ? 0.0 : t->cost_offset) + (double)min_c;
    t->n_pending++;
}

static void prv_start(trk_tracker_t *t, trk_scratch_t *s, const trk_prv_pair_t *pairs,
                      const trk_prv_query_t *q, double time, trk_update_out_t *out)
{
    uint32_t cells[PRV_MAX_START], n, i, keep, fix;
    trk_prv_entry_t *e = s->fa;
    prv_costs_t k;
    prv_costs(&t->cfg, t->sigma_db, q->np, &k);
    /* The fix sees the same corrected, robust cost as the updates: a tag offset or a body
     * model that moves the track must move its start too. */
    fix = trk_prv_cost_fix(&t->cfg, t->site, pairs, q);
    n = trk_prv_start_around(t->site, fix, t->cfg.start_levels, t->cfg.start_spacing_m, cells);
    for (i = 0; i < n; i++) {
        e[i].cell = cells[i];
        e[i].origin = 0;
        e[i].cost = trk_prv_cost_sse(&t->cfg, t->site, cells[i], cells[i], pairs, q) * k.to_mse * k.to_nats;
    }
    keep = n < t->cfg.max_paths ? n : t->cfg.max_paths;
    e = trk_prv_select(e, n, keep, s->fb);
    for (i = 0; i < keep; i++) {
        s->prev[i] = e[i].cell;
    }
    t->n_pending = 0;
    t->banked_s = 0.0;
    t->last_k = 0;
    trk_prv_heading_reset(&t->h_rt);
    trk_prv_heading_reset(&t->h_sm);
    prv_commit(t, e, s->prev, keep, time, 1);
    t->started = 1;
    out->restarted = 1;
    out->steps = 0;
    trk_prv_publish(t, out);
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

/* rss_sigma_auto: how far the readings are from the map where the track is tells how much
 * one reading can be trusted against the motion prior. A low-noise site (many packets per
 * window, a surveyed map) then follows its readings cell by cell; a noisy one leans on the
 * motion model. A running mean over ~10 updates, so one bad window moves it little; it
 * starts from rss_sigma_db and is a plain mean until 10 updates are in. */
static void prv_sigma_follow(trk_tracker_t *t, float sse, const prv_costs_t *kc)
{
    float mse = sse * kc->to_mse;
    float s;
    /* a plain mean over the first 10 updates, then a running mean over about 10 */
    t->n_resid += t->n_resid < 10u;
    t->resid_db2 += ((double)mse - t->resid_db2) / (double)t->n_resid;
    s = TRK_TRACKER_SIGMA_AUTO_GAIN * sqrtf((float)t->resid_db2);
    if (s < TRK_TRACKER_SIGMA_AUTO_MIN_DB) {
        s = TRK_TRACKER_SIGMA_AUTO_MIN_DB;
    }
    t->sigma_db = s < t->cfg.rss_sigma_db ? s : t->cfg.rss_sigma_db;
}

trk_status_t trk_tracker_update(trk_tracker_t *t, trk_scratch_t *s, const trk_meas_t *m, double dt_s,
                                trk_update_out_t *out)
{
    trk_prv_pair_t pairs[TRK_PRV_MAX_PAIRS];
    trk_prv_query_t q;
    uint32_t np, unknown = 0, implausible = 0, k, step, nin, nc = 0, i, keep;
    const trk_site_t *site;
    trk_prv_entry_t *in, *ob;
    prv_costs_t kc;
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
    out->n_clipped = 0;
    out->n_paths = t->started ? t->slot_n[t->head] : 0u;
    np = trk_prv_readings(&t->cfg, site, m,
                          t->started ? trk_prv_ring_cell(t, (size_t)t->head * t->cfg.max_paths + t->best)
                                     : TRK_CELL_NONE,
                          pairs, &unknown, &implausible);
    out->n_pairs = np;
    out->n_unknown_aps = unknown;
    out->n_implausible = implausible;

    if (np == 0) {
        if (t->started) {
            t->banked_s += dt_s;
        }
        return TRK_OK;
    }
    prv_costs(&t->cfg, t->sigma_db, np, &kc);
    trk_prv_query_build(&t->cfg, t->sigma_db, pairs, np, &q);
    if (!t->started) {
        prv_start(t, s, pairs, &q, m->t, out);
        goto done;
    }
    total = t->banked_s + dt_s;
    if (t->cfg.restart_gap_s > 0.0f && total >= (double)t->cfg.restart_gap_s) {
        out->n_smoothed = trk_prv_flush_into(t, out->smoothed);
        prv_start(t, s, pairs, &q, m->t, out);
        goto done;
    }
    t->banked_s = 0.0;

    k = prv_steps(site, total);
    mp = t->cfg.max_paths;
    base = (size_t)t->head * mp;
    in = s->fa;
    nin = t->slot_n[t->head];
    for (i = 0; i < nin; i++) {
        in[i].cost = t->cost[i];
        in[i].origin = i;
    }
    if (t->cell16) {
        for (i = 0; i < nin; i++) {
            in[i].cell = t->cells16[base + i];
        }
    } else {
        for (i = 0; i < nin; i++) {
            in[i].cell = t->cells32[base + i];
        }
    }
    trk_prv_predict(t, s, k);
    ob = s->fb;
    for (step = 1; step <= k; step++) {
        uint32_t nt = trk_prv_expand(site, s, in, nin, step == k);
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
            /* without a hook the kernel directly: no call and copy per candidate */
            float sse = t->cfg.comp_fn == NULL
                            ? trk_prv_term_cell(site, r, &q)
                            : trk_prv_cost_sse(&t->cfg, site, r, trk_prv_ring_cell(t, base + o), pairs, &q);
            float mse = sse * kc.to_mse;
            if (t->cfg.gate_mse_db2 > 0.0f && mse > t->cfg.gate_mse_db2) {
                continue;
            }
            ob[nc].cost = cell[r].best + mse * kc.to_nats;
            ob[nc].cell = r;
            ob[nc].origin = o;
            nc++;
        }
        trk_prv_scratch_release(s, nt);
    }
    out->steps = k;
    if (nc == 0) {
        /* No path survived the gate: the track is lost, start over from this measurement. */
        out->n_smoothed = trk_prv_flush_into(t, out->smoothed);
        prv_start(t, s, pairs, &q, m->t, out);
        out->steps = k;
        goto done;
    }
    keep = nc < t->cfg.max_paths ? nc : t->cfg.max_paths;
    ob = trk_prv_select(ob, nc, keep, ob == s->fa ? s->fb : s->fa);
    if (t->cell16) {
        for (i = 0; i < keep; i++) {
            s->prev[i] = t->cells16[base + ob[i].origin];
        }
    } else {
        for (i = 0; i < keep; i++) {
            s->prev[i] = t->cells32[base + ob[i].origin];
        }
    }
    prv_commit(t, ob, s->prev, keep, m->t, 0);
    t->last_k = k;
    trk_prv_publish(t, out);
done:
    if (t->cfg.rss_clip_sigma > 0.0f || t->cfg.rss_sigma_auto) {
        float sse = 0.0f;
        uint32_t n = trk_prv_cost_clipped(&t->cfg, site, out->best.cell, trk_prv_prev_cell(t, t->best), pairs,
                                          &q, t->cfg.rss_sigma_auto ? &sse : NULL);
        out->n_clipped = t->cfg.rss_clip_sigma > 0.0f ? n : 0u;
        if (t->cfg.rss_sigma_auto) {
            prv_sigma_follow(t, sse, &kc);
        }
    }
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
    *n = t->started ? trk_prv_flush_into(t, pos) : 0u;
    trk_tracker_reset(t);
    return TRK_OK;
}

trk_status_t trk_tracker_start_cells(const trk_site_t *site, const trk_tracker_cfg_t *cfg,
                                     const trk_meas_t *m, uint32_t *cells, uint32_t cap, uint32_t *n)
{
    trk_prv_pair_t pairs[TRK_PRV_MAX_PAIRS];
    trk_prv_query_t q;
    uint32_t tmp[PRV_MAX_START], np, unknown, implausible, cnt, i, fix;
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
    np = trk_prv_readings(cfg, site, m, TRK_CELL_NONE, pairs, &unknown, &implausible);
    if (np == 0) {
        return TRK_E_EMPTY;
    }
    trk_prv_query_build(cfg, cfg->rss_sigma_db, pairs, np, &q);
    fix = trk_prv_cost_fix(cfg, site, pairs, &q);
    cnt = trk_prv_start_around(site, fix, cfg->start_levels, cfg->start_spacing_m, tmp);
    if (cap < cnt) {
        return TRK_E_NOMEM;
    }
    for (i = 0; i < cnt; i++) {
        cells[i] = tmp[i];
    }
    *n = cnt;
    return TRK_OK;
}
