/* Unsupervised radio map learning (seed sec. 4.4, eq. 4.16) on the tracker's smoothed output. */
#include <math.h>
#include <string.h>
#include "trk/learn.h"

/* Workspace layout; every block starts 8-byte aligned. */
typedef struct layout {
    size_t tracker, scratch, pos, sum, cnt, total;
    size_t tracker_len, scratch_len;
} layout_t;

static size_t prv_up8(size_t n)
{
    return (n + 7u) & ~(size_t)7u;
}

/* Zones of a learning: cfg->zones (automatic zones, trk_learn_zones()) or the rooms. */
static uint32_t prv_n_zones_of(const trk_site_t *site, const trk_learn_cfg_t *cfg)
{
    return cfg->zones ? cfg->n_zones : site->n_rooms;
}

static uint16_t prv_zone_of(const trk_site_t *site, const trk_learn_cfg_t *cfg, uint32_t cell)
{
    return cfg->zones ? cfg->zones[cell] : site->cells[cell].room;
}

void trk_learn_cfg_default(trk_learn_cfg_t *cfg)
{
    if (!cfg)
        return;
    memset(cfg, 0, sizeof *cfg);
    trk_tracker_cfg_default(&cfg->tracker);
    cfg->max_iter = TRK_LEARN_DEFAULT_MAX_ITER;
    cfg->tol_db = TRK_LEARN_DEFAULT_TOL_DB;
    cfg->min_samples = TRK_LEARN_DEFAULT_MIN_SAMPLES;
    cfg->max_abs_db = TRK_LEARN_DEFAULT_MAX_ABS_DB;
}

trk_status_t trk_learn_cfg_check(const trk_learn_cfg_t *cfg)
{
    if (!cfg || cfg->max_iter < 1 || cfg->max_iter > TRK_LEARN_MAX_ITER || !(cfg->tol_db >= 0.0f) ||
        !isfinite(cfg->tol_db) || cfg->min_samples < 1 || !(cfg->max_abs_db > 0.0f) ||
        !isfinite(cfg->max_abs_db) || (cfg->zones && cfg->n_zones > TRK_MAX_ROOMS))
        return TRK_E_ARG;
    return trk_tracker_cfg_check(&cfg->tracker);
}

static trk_status_t prv_plan_ws(const trk_site_t *site, const trk_learn_cfg_t *cfg, layout_t *L)
{
    size_t n_pairs;
    trk_status_t st;
    if (!site || !cfg)
        return TRK_E_ARG;
    st = trk_learn_cfg_check(cfg);
    if (st == TRK_OK)
        st = trk_tracker_mem_size(&cfg->tracker, &L->tracker_len);
    if (st == TRK_OK)
        st = trk_scratch_size(site, &L->scratch_len);
    if (st != TRK_OK)
        return st;
    n_pairs = (size_t)prv_n_zones_of(site, cfg) * site->n_aps;
    L->tracker = 0;
    L->scratch = prv_up8(L->tracker_len);
    L->pos = L->scratch + prv_up8(L->scratch_len);
    L->sum = L->pos + prv_up8(sizeof(trk_position_t) * (cfg->tracker.lag + 1u));
    L->cnt = L->sum + prv_up8(sizeof(double) * n_pairs);
    L->total = L->cnt + prv_up8(sizeof(uint32_t) * n_pairs);
    return TRK_OK;
}

trk_status_t trk_learn_ws_size(const trk_site_t *site, const trk_learn_cfg_t *cfg, size_t *bytes)
{
    layout_t L;
    trk_status_t st;
    if (!bytes)
        return TRK_E_ARG;
    st = prv_plan_ws(site, cfg, &L);
    if (st == TRK_OK)
        *bytes = L.total;
    return st;
}

trk_status_t trk_learn_apply(const trk_site_t *base, const float *offsets, int16_t *rss)
{
    return trk_learn_apply_zones(base, NULL, 0, offsets, rss);
}

/* One pass over all walks: the tracker runs on `site`; each smoothed position's readings are
 * compared with `site`'s map (score) and, when sum/cnt are set, with `base`'s map (learn). */
typedef struct pass {
    const trk_site_t *site;
    const trk_site_t *base;
    const trk_learn_cfg_t *cfg;
    double *sum;
    uint32_t *cnt;
    double sq;
    uint64_t n_read;
    uint32_t n_pos;
} pass_t;

static int prv_ap_index(const trk_site_t *s, uint32_t id, uint16_t *a)
{
    uint16_t i;
    for (i = 0; i < s->n_aps; i++)
        if (s->aps[i].id == id) {
            *a = i;
            return 1;
        }
    return 0;
}

/* The readings of one tag the tracker would match: the n_strongest (0 = all) known ones. */
static void prv_use_tag(pass_t *p, const trk_meas_tag_t *tg, uint32_t cell)
{
    const trk_site_t *s = p->site;
    uint16_t room = prv_zone_of(s, p->cfg, cell);
    uint32_t n_zones = prv_n_zones_of(s, p->cfg);
    uint32_t k, n = tg->n_aps < TRK_MAX_MEAS_APS ? tg->n_aps : TRK_MAX_MEAS_APS;
    uint32_t want = p->cfg->tracker.n_strongest ? p->cfg->tracker.n_strongest : n;
    uint64_t taken = 0;
    for (k = 0; k < want; k++) {
        uint32_t i, best = UINT32_MAX;
        uint16_t a = 0, best_a = 0;
        float v, ref;
        for (i = 0; i < n; i++) {
            if ((taken >> i) & 1u || !prv_ap_index(s, tg->ap[i].ap_id, &a))
                continue;
            if (best == UINT32_MAX || tg->ap[i].rss_dbm > tg->ap[best].rss_dbm) {
                best = i;
                best_a = a;
            }
        }
        if (best == UINT32_MAX)
            return;
        taken |= (uint64_t)1u << best;
        v = tg->ap[best].rss_dbm + s->aps[best_a].offset_db;
        if (p->sum) {
            int16_t b = trk_site_rss_raw(p->base, cell, best_a);
            int16_t cur = trk_site_rss_raw(s, cell, best_a);
            size_t j;
            if (room == TRK_ROOM_NONE || room >= n_zones || b == TRK_RSS_NONE || cur == TRK_RSS_NONE)
                continue;
            j = (size_t)room * s->n_aps + best_a;
            p->sum[j] += (double)v - (double)b / TRK_RSS_SCALE;
            p->cnt[j]++;
            ref = (float)cur / TRK_RSS_SCALE;
        } else {
            int16_t cur = trk_site_rss_raw(s, cell, best_a);
            ref = cur == TRK_RSS_NONE ? p->cfg->tracker.missing_rss_dbm : (float)cur / TRK_RSS_SCALE;
        }
        p->sq += ((double)v - ref) * ((double)v - ref);
        p->n_read++;
    }
}

/* Positions come in time order; *cursor walks the measurements alongside. */
static void prv_use_positions(pass_t *p, const trk_learn_walk_t *w, uint32_t *cursor,
                              const trk_position_t *pos, uint32_t n)
{
    uint32_t i, t;
    for (i = 0; i < n; i++) {
        while (*cursor < w->n && w->meas[*cursor].t < pos[i].t)
            (*cursor)++;
        if (*cursor >= w->n || w->meas[*cursor].t != pos[i].t || pos[i].cell >= p->site->n_cells)
            continue;
        p->n_pos++;
        for (t = 0; t < w->meas[*cursor].n_tags && t < TRK_MAX_TAGS; t++)
            prv_use_tag(p, &w->meas[*cursor].tags[t], pos[i].cell);
        (*cursor)++;
    }
}

static trk_status_t prv_run_pass(pass_t *p, const layout_t *L, unsigned char *ws,
                                 const trk_learn_walk_t *walks, uint32_t n_walks)
{
    trk_scratch_t *scr;
    trk_position_t *pos = (trk_position_t *)(void *)(ws + L->pos);
    uint32_t cap = p->cfg->tracker.lag + 1u, w;
    trk_status_t st = trk_scratch_init(ws + L->scratch, L->scratch_len, p->site, &scr);
    if (st != TRK_OK)
        return st;
    for (w = 0; w < n_walks; w++) {
        const trk_learn_walk_t *wk = &walks[w];
        trk_tracker_t *tr;
        trk_tracker_cfg_t tc = p->cfg->tracker;
        uint32_t i, cursor = 0, nf = 0;
        /* Each reading is credited to one cell of one consistent path: the best path's, not
         * the soft (weighted-mean) output, which may sit between the modes. And without the
         * motion term: it rounds the corners of a walk, and the readings of the corner cells
         * then bias the learned offsets (tests/learn/cli_test.sh, noiseless serpentine, AP 11
         * planted -2 dB: -0.53 dB learned with the term, -1.57 dB without). */
        tc.soft_rt = 0;
        tc.soft_smoothed = 0;
        tc.motion_sigma_m = 0.0f;
        st = trk_tracker_init(ws + L->tracker, L->tracker_len, &tc, p->site, &tr);
        if (st != TRK_OK)
            return st;
        for (i = 0; i < wk->n; i++) {
            trk_update_out_t out;
            double dt = i ? wk->meas[i].t - wk->meas[i - 1].t : 0.0;
            memset(&out, 0, sizeof out);
            out.smoothed = pos;
            out.smoothed_cap = cap;
            st = trk_tracker_update(tr, scr, &wk->meas[i], dt, &out);
            if (st != TRK_OK)
                return st;
            prv_use_positions(p, wk, &cursor, pos, out.n_smoothed);
        }
        st = trk_tracker_flush(tr, pos, cap, &nf);
        if (st != TRK_OK)
            return st;
        prv_use_positions(p, wk, &cursor, pos, nf);
    }
    return TRK_OK;
}

static trk_status_t prv_check_common(const trk_site_t *site, const trk_learn_cfg_t *cfg,
                                     const trk_learn_walk_t *walks, uint32_t n_walks, void *ws, size_t ws_len,
                                     layout_t *L)
{
    uint32_t w;
    trk_status_t st;
    if (!site || !cfg || (n_walks && !walks) || !ws || ((uintptr_t)ws & (TRK_ALIGN - 1u)) ||
        site->n_cells == 0 || !site->rss)
        return TRK_E_ARG;
    for (w = 0; w < n_walks; w++)
        if (walks[w].n && !walks[w].meas)
            return TRK_E_ARG;
    st = prv_plan_ws(site, cfg, L);
    if (st != TRK_OK)
        return st;
    return ws_len < L->total ? TRK_E_NOMEM : TRK_OK;
}

trk_status_t trk_learn_run(const trk_site_t *base, const trk_learn_cfg_t *cfg, const trk_learn_walk_t *walks,
                           uint32_t n_walks, void *ws, size_t ws_len, float *offsets, int16_t *rss,
                           trk_learn_stats_t *stats)
{
    layout_t L;
    trk_site_t cur;
    trk_learn_stats_t S;
    unsigned char *b = (unsigned char *)ws;
    size_t n_pairs, j;
    uint32_t it;
    trk_status_t st;

    if (!offsets || !rss)
        return TRK_E_ARG;
    st = prv_check_common(base, cfg, walks, n_walks, ws, ws_len, &L);
    if (st != TRK_OK)
        return st;
    st = trk_learn_apply_zones(base, cfg->zones, cfg->n_zones, offsets, rss);
    if (st != TRK_OK)
        return st;
    n_pairs = (size_t)prv_n_zones_of(base, cfg) * base->n_aps;
    cur = *base;
    cur.rss = rss;
    memset(&S, 0, sizeof S);
    S.mse_db2 = NAN;
    for (it = 1; it <= cfg->max_iter; it++) {
        pass_t p;
        float change = 0.0f;
        memset(&p, 0, sizeof p);
        p.site = &cur;
        p.base = base;
        p.cfg = cfg;
        p.sum = (double *)(void *)(b + L.sum);
        p.cnt = (uint32_t *)(void *)(b + L.cnt);
        for (j = 0; j < n_pairs; j++) {
            p.sum[j] = 0.0;
            p.cnt[j] = 0;
        }
        st = prv_run_pass(&p, &L, b, walks, n_walks);
        if (st != TRK_OK)
            return st;
        S.n_learned = 0;
        for (j = 0; j < n_pairs; j++) {
            float v, d;
            if (p.cnt[j] < cfg->min_samples)
                continue;
            v = (float)(p.sum[j] / p.cnt[j]);
            if (v > cfg->max_abs_db)
                v = cfg->max_abs_db;
            if (v < -cfg->max_abs_db)
                v = -cfg->max_abs_db;
            d = fabsf(v - offsets[j]);
            if (d > change)
                change = d;
            offsets[j] = v;
            S.n_learned++;
        }
        S.n_rooms = 0;
        {
            uint32_t r, a;
            for (r = 0; r < prv_n_zones_of(base, cfg); r++)
                for (a = 0; a < base->n_aps; a++)
                    if (p.cnt[(size_t)r * base->n_aps + a] >= cfg->min_samples) {
                        S.n_rooms++;
                        break;
                    }
        }
        st = trk_learn_apply_zones(base, cfg->zones, cfg->n_zones, offsets, rss);
        if (st != TRK_OK)
            return st;
        S.iterations = it;
        S.last_change_db = change;
        S.n_positions = p.n_pos;
        S.n_readings = p.n_read;
        S.mse_db2 = p.n_read ? p.sq / (double)p.n_read : NAN;
        if (change <= cfg->tol_db) {
            S.converged = 1;
            break;
        }
    }
    if (stats)
        *stats = S;
    return TRK_OK;
}

trk_status_t trk_learn_score(const trk_site_t *site, const trk_learn_cfg_t *cfg,
                             const trk_learn_walk_t *walks, uint32_t n_walks, void *ws, size_t ws_len,
                             trk_learn_stats_t *stats)
{
    layout_t L;
    pass_t p;
    trk_status_t st;
    if (!stats)
        return TRK_E_ARG;
    st = prv_check_common(site, cfg, walks, n_walks, ws, ws_len, &L);
    if (st != TRK_OK)
        return st;
    memset(&p, 0, sizeof p);
    p.site = site;
    p.cfg = cfg;
    st = prv_run_pass(&p, &L, (unsigned char *)ws, walks, n_walks);
    if (st != TRK_OK)
        return st;
    memset(stats, 0, sizeof *stats);
    stats->n_positions = p.n_pos;
    stats->n_readings = p.n_read;
    stats->mse_db2 = p.n_read ? p.sq / (double)p.n_read : NAN;
    return p.n_read ? TRK_OK : TRK_E_EMPTY;
}
