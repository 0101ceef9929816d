/* Histogram self-calibration: shift (seed eq. 4.6) and linear (Laoudias et al.) variants. */
#include <math.h>
#include <string.h>
#include "trk/calib.h"

/* Slopes outside this range mean the histograms do not describe the same radio. */
#define SLOPE_MIN 0.5f
#define SLOPE_MAX 2.0f

trk_status_t trk_hist_from_map(const trk_site_t *site, uint32_t n_strongest, float min_dbm, trk_hist_t *h)
{
    uint32_t c;
    if (!site || !h || !isfinite(min_dbm) || (site->n_cells && !site->rss))
        return TRK_E_ARG;
    trk_hist_clear(h);
    for (c = 0; c < site->n_cells; c++) {
        uint32_t taken[(TRK_MAX_APS + 31) / 32];
        uint32_t k, want = n_strongest ? n_strongest : site->n_aps;
        memset(taken, 0, sizeof taken);
        /* Selection by repeated maximum: k is small (the daemon keeps ~10 APs). */
        for (k = 0; k < want; k++) {
            int32_t best = INT32_MIN;
            uint32_t a, best_a = UINT32_MAX;
            for (a = 0; a < site->n_aps && a < TRK_MAX_APS; a++) {
                int16_t v = trk_site_rss_raw(site, c, (uint16_t)a);
                if (v == TRK_RSS_NONE || (taken[a / 32] >> (a % 32)) & 1u)
                    continue;
                if (v > best) {
                    best = v;
                    best_a = a;
                }
            }
            if (best_a == UINT32_MAX || (float)best / TRK_RSS_SCALE < min_dbm)
                break;
            taken[best_a / 32] |= 1u << (best_a % 32);
            if (trk_hist_add(h, (float)best / TRK_RSS_SCALE) != TRK_OK)
                return TRK_E_RANGE;
        }
    }
    return h->n ? TRK_OK : TRK_E_EMPTY;
}

static trk_status_t prv_quantiles(const trk_hist_t *ref, const trk_hist_t *meas, uint32_t min_count,
                                  float *qr, float *qm)
{
    uint32_t i;
    if (!ref || !meas)
        return TRK_E_ARG;
    if (min_count == 0)
        min_count = TRK_CALIB_DEFAULT_MIN_COUNT;
    if (ref->n == 0 || meas->n < min_count)
        return TRK_E_EMPTY;
    for (i = 0; i < TRK_CALIB_QUANTILES; i++) {
        float y = 0.1f * (float)(i + 1);
        trk_status_t st = trk_hist_quantile(ref, y, &qr[i]);
        if (st == TRK_OK)
            st = trk_hist_quantile(meas, y, &qm[i]);
        if (st != TRK_OK)
            return st;
    }
    return TRK_OK;
}

static float prv_median9(const float *v)
{
    float s[TRK_CALIB_QUANTILES];
    uint32_t i, j;
    memcpy(s, v, sizeof s);
    for (i = 1; i < TRK_CALIB_QUANTILES; i++) {
        float x = s[i];
        for (j = i; j > 0 && s[j - 1] > x; j--)
            s[j] = s[j - 1];
        s[j] = x;
    }
    return s[TRK_CALIB_QUANTILES / 2];
}

static float prv_resid_rms(const float *qr, const float *qm, float a, float b)
{
    double acc = 0.0;
    uint32_t i;
    for (i = 0; i < TRK_CALIB_QUANTILES; i++) {
        double e = qr[i] - (a * qm[i] + b);
        acc += e * e;
    }
    return (float)sqrt(acc / TRK_CALIB_QUANTILES);
}

trk_status_t trk_calib_shift(const trk_hist_t *ref, const trk_hist_t *meas, uint32_t min_count,
                             trk_calib_t *out)
{
    float qr[TRK_CALIB_QUANTILES], qm[TRK_CALIB_QUANTILES], d[TRK_CALIB_QUANTILES];
    uint32_t i;
    trk_status_t st;
    if (!out)
        return TRK_E_ARG;
    st = prv_quantiles(ref, meas, min_count, qr, qm);
    if (st != TRK_OK)
        return st;
    for (i = 0; i < TRK_CALIB_QUANTILES; i++)
        d[i] = qr[i] - qm[i];
    out->a = 1.0f;
    out->b = prv_median9(d);
    out->resid_db = prv_resid_rms(qr, qm, 1.0f, out->b);
    out->n = meas->n;
    return TRK_OK;
}

trk_status_t trk_calib_linear(const trk_hist_t *ref, const trk_hist_t *meas, uint32_t min_count,
                              trk_calib_t *out)
{
    float qr[TRK_CALIB_QUANTILES], qm[TRK_CALIB_QUANTILES];
    double mr = 0.0, mm = 0.0, sxy = 0.0, sxx = 0.0;
    uint32_t i;
    trk_status_t st;
    float a, b;
    if (!out)
        return TRK_E_ARG;
    st = prv_quantiles(ref, meas, min_count, qr, qm);
    if (st != TRK_OK)
        return st;
    for (i = 0; i < TRK_CALIB_QUANTILES; i++) {
        mr += qr[i];
        mm += qm[i];
    }
    mr /= TRK_CALIB_QUANTILES;
    mm /= TRK_CALIB_QUANTILES;
    for (i = 0; i < TRK_CALIB_QUANTILES; i++) {
        sxy += (qm[i] - mm) * (qr[i] - mr);
        sxx += (qm[i] - mm) * (qm[i] - mm);
    }
    a = (float)(sxx > 0.0 ? sxy / sxx : 0.0);
    if (qm[TRK_CALIB_QUANTILES - 1] - qm[0] < 1.0f || !(a >= SLOPE_MIN && a <= SLOPE_MAX))
        return trk_calib_shift(ref, meas, min_count, out);
    b = (float)(mr - a * mm);
    out->a = a;
    out->b = b;
    out->resid_db = prv_resid_rms(qr, qm, a, b);
    out->n = meas->n;
    return TRK_OK;
}

trk_status_t trk_calib_apply(const trk_calib_t *c, trk_meas_t *m, uint32_t tag)
{
    trk_meas_tag_t *tg;
    uint32_t i;
    if (!c || !m || tag >= m->n_tags || tag >= TRK_MAX_TAGS || !isfinite(c->a) || !isfinite(c->b))
        return TRK_E_ARG;
    tg = &m->tags[tag];
    for (i = 0; i < tg->n_aps && i < TRK_MAX_MEAS_APS; i++) {
        float v = c->a * tg->ap[i].rss_dbm + c->b;
        if (v > TRK_MEAS_MAX_ABS_DBM)
            v = TRK_MEAS_MAX_ABS_DBM;
        if (v < -TRK_MEAS_MAX_ABS_DBM)
            v = -TRK_MEAS_MAX_ABS_DBM;
        tg->ap[i].rss_dbm = v;
    }
    return TRK_OK;
}
