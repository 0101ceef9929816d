/* 1 dB RSS histograms and their quantile function (trk/calib.h). */
#include <math.h>
#include <string.h>
#include "trk/calib.h"

void trk_hist_clear(trk_hist_t *h)
{
    if (h)
        memset(h, 0, sizeof *h);
}

static uint32_t bin_of(float dbm)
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
    h->count[bin_of(dbm)]++;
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

trk_status_t trk_hist_add_meas(trk_hist_t *h, const trk_site_t *site, const trk_meas_t *m,
                               uint32_t tag, uint32_t *n_added)
{
    const trk_meas_tag_t *tg;
    uint32_t i, n = 0;
    if (n_added)
        *n_added = 0;
    if (!h || !site || !m || tag >= m->n_tags || tag >= TRK_MAX_TAGS)
        return TRK_E_ARG;
    tg = &m->tags[tag];
    for (i = 0; i < tg->n_aps && i < TRK_MAX_MEAS_APS; i++) {
        uint16_t a;
        for (a = 0; a < site->n_aps; a++)
            if (site->aps[a].id == tg->ap[i].ap_id)
                break;
        if (a == site->n_aps)
            continue;
        {
            trk_status_t st = trk_hist_add(h, tg->ap[i].rss_dbm + site->aps[a].offset_db);
            if (st == TRK_E_ARG)
                continue; /* a NaN reading is the tracker's error to report, not ours */
            if (st != TRK_OK)
                return st;
        }
        n++;
        if (n_added)
            *n_added = n;
    }
    return TRK_OK;
}
