/* Device offset estimated jointly with the position: a profile likelihood over a grid of
 * candidate offsets, the position re-optimised per window (trk/devcal.h). */
#include <math.h>
#include <string.h>
#include "trk/compile.h"
#include "trk/devcal.h"

void trk_devcal_cfg_default(trk_devcal_cfg_t *cfg)
{
    if (!cfg)
        return;
    memset(cfg, 0, sizeof *cfg);
    cfg->min_db = -40.0f;
    cfg->max_db = 40.0f;
    cfg->step_db = 1.0f;
    cfg->sigma_db = 4.0f;
    cfg->clip_db = 12.0f;
    cfg->missing_rss_dbm = -100.0f;
    cfg->min_pairs = 3;
    cfg->n_strongest = 0;
    cfg->floor_dbm = -1000.0f;
    cfg->forget = 1.0f;
}

static int prv_fin(float v)
{
    return isfinite(v) != 0;
}

trk_status_t trk_devcal_init(trk_devcal_t *d, const trk_devcal_cfg_t *cfg)
{
    float span;
    if (!d || !cfg || !prv_fin(cfg->min_db) || !prv_fin(cfg->max_db) || !(cfg->max_db > cfg->min_db) ||
        !(cfg->step_db > 0.0f) || !prv_fin(cfg->step_db) || !(cfg->sigma_db > 0.0f) ||
        !prv_fin(cfg->sigma_db) || !(cfg->clip_db >= 0.0f) || !prv_fin(cfg->clip_db) ||
        !prv_fin(cfg->missing_rss_dbm) || cfg->min_pairs < 2 || !prv_fin(cfg->floor_dbm) ||
        !(cfg->forget > 0.0f) || !(cfg->forget <= 1.0f))
        return TRK_E_ARG;
    span = (cfg->max_db - cfg->min_db) / cfg->step_db;
    if (!(span < (float)TRK_DEVCAL_MAX_CAND - 0.5f))
        return TRK_E_RANGE;
    memset(d, 0, sizeof *d);
    d->cfg = *cfg;
    /* Rounded, so (max - min) / step that is an integer up to float error gets its end point. */
    d->n_cand = (uint32_t)floorf(span + 1e-3f) + 1u;
    return TRK_OK;
}

void trk_devcal_reset(trk_devcal_t *d)
{
    if (!d)
        return;
    d->n_windows = 0;
    d->n_skipped = 0;
    d->has_prior = 0;
    memset(d->prof, 0, sizeof d->prof);
}

trk_status_t trk_devcal_prior(trk_devcal_t *d, float offset_db, float spread_db)
{
    uint32_t k;
    if (!d || !prv_fin(offset_db) || !prv_fin(spread_db) || !(spread_db > 0.0f))
        return TRK_E_ARG;
    trk_devcal_reset(d);
    for (k = 0; k < d->n_cand; k++) {
        float e = (d->cfg.min_db + (float)k * d->cfg.step_db - offset_db) / spread_db;
        d->prof[k] = 0.5f * e * e;
    }
    d->has_prior = 1;
    return TRK_OK;
}

/* Candidates are scored PRV_GROUP at a time, a fixed count the compiler turns into vector
 * lanes; PRV_LANES: the grid rounded up to whole groups. */
#define PRV_GROUP 8u
#define PRV_LANES ((TRK_DEVCAL_MAX_CAND + PRV_GROUP - 1u) / PRV_GROUP * PRV_GROUP)

/* A group of PRV_GROUP candidates is scored together: best[j] = min(best[j], one cell's
 * clipped cost at the candidate b[j]), each lane the same float operations, in the same
 * order, as one candidate at a time. The group's sums run term by term, in registers, until
 * none is below its best[j] (checked every 4 terms): a sum stopped there ends >= best[j]
 * anyway, as the terms are >= 0, so best[] ends as the minimum a sum per candidate, stopped
 * as soon as it reaches best[k], gives. */
static int prv_open(const float *acc, const float *best)
{
    int open = 0;
    for (uint32_t j = 0; j < PRV_GROUP; j++)
        open |= acc[j] < best[j];
    return open;
}

static void prv_keep(const float *acc, float *best)
{
    for (uint32_t j = 0; j < PRV_GROUP; j++)
        best[j] = acc[j] < best[j] ? acc[j] : best[j];
}

/* The cost without a floor: sum of min((diff_i + b)^2, clip2). */
static void prv_group_clip(const float *diff, uint32_t n, float clip2, const float *restrict b,
                           float *restrict best)
{
    float acc[PRV_GROUP] = {0.0f};
    for (uint32_t i = 0; i < n; i++) {
        float df = diff[i];
        for (uint32_t j = 0; j < PRV_GROUP; j++) {
            float e = df + b[j];
            e *= e;
            acc[j] += e < clip2 ? e : clip2;
        }
        if (i % 4u == 3u && i + 1 < n && !prv_open(acc, best))
            return;
    }
    prv_keep(acc, best);
}

/* With the floor: the reference of candidate b is max(ref, floor_dbm + b). */
static void prv_group_floor(const float *rss, const float *ref, uint32_t n, float floor_dbm, float clip2,
                            const float *restrict b, float *restrict best)
{
    float acc[PRV_GROUP] = {0.0f};
    for (uint32_t i = 0; i < n; i++) {
        float r = rss[i], f = ref[i];
        for (uint32_t j = 0; j < PRV_GROUP; j++) {
            float fl = floor_dbm + b[j];
            float e = r + b[j] - (f > fl ? f : fl);
            e *= e;
            acc[j] += clip2 > 0.0f && e > clip2 ? clip2 : e;
        }
        if (i % 4u == 3u && i + 1 < n && !prv_open(acc, best))
            return;
    }
    prv_keep(acc, best);
}

trk_status_t trk_devcal_add(trk_devcal_t *d, const trk_site_t *site, const trk_meas_t *m, uint32_t tag,
                            uint8_t *used)
{
    float rss[TRK_MAX_MEAS_APS], best[PRV_LANES], b_k[PRV_LANES];
    uint16_t ap[TRK_MAX_MEAS_APS];
    const trk_meas_tag_t *tg;
    uint32_t i, k, c, n = 0, n_groups;
    float clip2, inv;
    int floor_on;

    if (!d || !site || !m || tag >= m->n_tags || tag >= TRK_MAX_TAGS || !site->rss || site->n_cells == 0)
        return TRK_E_ARG;
    tg = &m->tags[tag];
    if (tg->n_aps > TRK_MAX_MEAS_APS)
        return TRK_E_ARG;
    for (i = 0; i < tg->n_aps; i++) {
        uint32_t a;
        if (!(fabsf(tg->ap[i].rss_dbm) <= TRK_MEAS_MAX_ABS_DBM))
            return TRK_E_ARG;
        if (trk_site_ap_index(site, tg->ap[i].ap_id, &a) != TRK_OK)
            continue;
        {
            /* Strongest first (insertion; equal values keep input order). */
            uint32_t j = n;
            float v = tg->ap[i].rss_dbm + site->aps[a].offset_db;
            while (j > 0 && rss[j - 1] < v) {
                rss[j] = rss[j - 1];
                ap[j] = ap[j - 1];
                j--;
            }
            rss[j] = v;
            ap[j] = (uint16_t)a;
            n++;
        }
    }
    if (d->cfg.n_strongest && n > d->cfg.n_strongest)
        n = d->cfg.n_strongest;
    if (used)
        *used = 0;
    if (n < d->cfg.min_pairs) {
        d->n_skipped++;
        return TRK_OK;
    }
    clip2 = d->cfg.clip_db * d->cfg.clip_db;
    floor_on = d->cfg.floor_dbm > -1000.0f;
    for (k = 0; k < d->n_cand; k++)
        best[k] = INFINITY;
    /* Lanes past the grid: a finite offset, and a best no sum goes below, so they never count
     * as open and never take a value. */
    for (k = 0; k < PRV_LANES; k++) {
        b_k[k] = d->cfg.min_db + (float)(k < d->n_cand ? k : 0u) * d->cfg.step_db;
        if (k >= d->n_cand)
            best[k] = -INFINITY;
    }
    n_groups = (d->n_cand + PRV_GROUP - 1u) / PRV_GROUP;
    for (c = 0; c < site->n_cells; c++) {
        float diff[TRK_MAX_MEAS_APS], ref[TRK_MAX_MEAS_APS];
        double s1 = 0.0, s2 = 0.0;
        for (i = 0; i < n; i++) {
            int16_t v = trk_site_rss_raw(site, c, ap[i]);
            ref[i] = v == TRK_RSS_NONE ? d->cfg.missing_rss_dbm : (float)v / TRK_RSS_SCALE;
            diff[i] = rss[i] - ref[i];
            s1 += diff[i];
            s2 += (double)diff[i] * diff[i];
        }
        if (floor_on || clip2 > 0.0f) {
            for (k = 0; k < n_groups * PRV_GROUP; k += PRV_GROUP) {
                if (floor_on)
                    prv_group_floor(rss, ref, n, d->cfg.floor_dbm, clip2, b_k + k, best + k);
                else
                    prv_group_clip(diff, n, clip2, b_k + k, best + k);
            }
            continue;
        }
        for (k = 0; k < d->n_cand; k++) {
            /* sum (diff + b)^2 = S2 + 2 b S1 + n b^2: O(1) per candidate. */
            float b = b_k[k], cost1 = (float)(s2 + 2.0 * b * s1 + (double)n * b * b);
            if (cost1 < best[k])
                best[k] = cost1;
        }
    }
    inv = 1.0f / (2.0f * d->cfg.sigma_db * d->cfg.sigma_db);
    for (k = 0; k < d->n_cand; k++)
        d->prof[k] = d->prof[k] * d->cfg.forget + best[k] * inv;
    d->n_windows++;
    if (used)
        *used = 1;
    return TRK_OK;
}

trk_status_t trk_devcal_get(const trk_devcal_t *d, trk_devcal_est_t *out)
{
    uint32_t k, kb = 0;
    float off, spread = INFINITY;
    if (!d || !out)
        return TRK_E_ARG;
    if (d->n_windows == 0 && !d->has_prior)
        return TRK_E_EMPTY;
    for (k = 1; k < d->n_cand; k++)
        if (d->prof[k] < d->prof[kb])
            kb = k;
    off = d->cfg.min_db + (float)kb * d->cfg.step_db;
    if (kb > 0 && kb + 1 < d->n_cand) {
        /* Parabola through the minimum and its neighbours: sub-grid offset and curvature. */
        float ym = d->prof[kb - 1], y0 = d->prof[kb], yp = d->prof[kb + 1];
        float curv = ym - 2.0f * y0 + yp;
        if (curv > 0.0f) {
            float h = 0.5f * (ym - yp) / curv;
            off += h * d->cfg.step_db;
            /* P(b) ~ curv / (2 step^2) (b - b0)^2 is a negative log-likelihood in nats:
             * the variance of b is step^2 / curv. */
            spread = d->cfg.step_db / sqrtf(curv);
        }
    }
    out->offset_db = off;
    out->spread_db = spread;
    out->n_windows = d->n_windows;
    out->at_edge = (uint8_t)(kb == 0 || kb + 1 == d->n_cand);
    return TRK_OK;
}
