/* 1 dB RSS histograms and their quantile function (trk/calib.h). */
#include <math.h>
#include <string.h>
#include "trk/calib.h"

void trk_hist_clear(trk_hist_t *h)
{
    if (h)
        memset(h, 0, sizeof *h);
}

static uint32_t prv_bin_of(float dbm)
{
    float r = floorf(dbm + 0.5f);
    if (r <= (float)TRK_HIST_MIN_DBM)
        return 0;
    if (r >= (float)TRK_HIST_MAX_DBM)
        return TRK_HIST_BINS - 1;
    return (uint32_t)((int)r - TRK_HIST_MIN_DBM);
}

trk_status_t trk_hist_add(trk_hist_t *h, float dbm)
{
    if (!h || !isfinite(dbm))
        return TRK_E_ARG;
    if (h->n == UINT32_MAX)
        return TRK_E_RANGE;
    h->count[prv_bin_of(dbm)]++;
    h->n++;
    return TRK_OK;
}

trk_status_t trk_hist_merge(trk_hist_t *dst, const trk_hist_t *src)
{
    uint32_t i;
    if (!dst || !src)
        return TRK_E_ARG;
    if (src->n > UINT32_MAX - dst->n)
        return TRK_E_RANGE;
    for (i = 0; i < TRK_HIST_BINS; i++)
        dst->count[i] += src->count[i];
    dst->n += src->n;
    return TRK_OK;
}

trk_status_t trk_hist_quantile(const trk_hist_t *h, float y, float *q)
{
    double target, cum = 0.0;
    uint32_t i;
    if (!h || !q || !(y >= 0.0f && y <= 1.0f))
        return TRK_E_ARG;
    if (h->n == 0)
        return TRK_E_EMPTY;
    target = (double)y * h->n;
    for (i = 0; i < TRK_HIST_BINS; i++) {
        uint32_t c = h->count[i];
        if (c && cum + c >= target) {
            /* Spread the bin's values evenly over its 1 dB width. */
            double frac = (target - cum) / c;
            *q = (float)((double)TRK_HIST_MIN_DBM + i - 0.5 + frac);
            return TRK_OK;
        }
        cum += c;
    }
    /* Only reached through rounding at y = 1: the top of the last non-empty bin. */
    for (i = TRK_HIST_BINS; i-- > 0;)
        if (h->count[i]) {
            *q = (float)TRK_HIST_MIN_DBM + (float)i + 0.5f;
            return TRK_OK;
        }
    return TRK_E_EMPTY;
}

static int prv_known_ap(const trk_site_t *site, uint32_t id, uint16_t *a)
{
    uint16_t i;
    for (i = 0; i < site->n_aps; i++)
        if (site->aps[i].id == id) {
            *a = i;
            return 1;
        }
    return 0;
}

trk_status_t trk_hist_add_meas(trk_hist_t *h, const trk_site_t *site, const trk_meas_t *m, uint32_t tag,
                               uint32_t n_strongest, uint32_t *n_added)
{
    const trk_meas_tag_t *tg;
    uint32_t taken = 0, n = 0, k, na;
    if (n_added)
        *n_added = 0;
    if (!h || !site || !m || tag >= m->n_tags || tag >= TRK_MAX_TAGS)
        return TRK_E_ARG;
    tg = &m->tags[tag];
    na = tg->n_aps < TRK_MAX_MEAS_APS ? tg->n_aps : TRK_MAX_MEAS_APS;
    if (n_strongest == 0 || n_strongest > na)
        n_strongest = na;
    /* Strongest first, by repeated maximum over at most 32 readings. */
    for (k = 0; k < n_strongest; k++) {
        uint32_t i, best = UINT32_MAX;
        uint16_t a = 0, best_a = 0;
        trk_status_t st;
        for (i = 0; i < na; i++) {
            if ((taken >> i) & 1u || !isfinite(tg->ap[i].rss_dbm) || !prv_known_ap(site, tg->ap[i].ap_id, &a))
                continue;
            if (best == UINT32_MAX || tg->ap[i].rss_dbm > tg->ap[best].rss_dbm) {
                best = i;
                best_a = a;
            }
        }
        if (best == UINT32_MAX)
            break;
        taken |= 1u << best;
        st = trk_hist_add(h, tg->ap[best].rss_dbm + site->aps[best_a].offset_db);
        if (st != TRK_OK)
            return st;
        n++;
        if (n_added)
            *n_added = n;
    }
    return TRK_OK;
}
