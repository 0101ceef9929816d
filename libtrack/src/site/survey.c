/* Survey radio map: per-AP least-squares log-distance fit, residuals kept per point and
 * interpolated later by inverse distance weighting (radio.c). */
#include <math.h>
#include "site_int.h"

static double prv_pt_ap_dist(const trk_plan_t *p, const trk_ap_t *a, uint32_t i)
{
    const trk_survey_t *s = p->survey;
    double dx = (double)s->pts[i].x - a->x, dy = (double)s->pts[i].y - a->y;
    double dz = (double)a->z - p->radio.rx_height_m, d;
    d = sqrt(dx * dx + dy * dy + dz * dz);
    return d < p->radio.d_min_m ? p->radio.d_min_m : d;
}

trk_status_t trk__survey_fit(const trk_plan_t *p, trk_ap_fit_t *fit, float *resid)
{
    const trk_survey_t *s = p->survey;
    const trk_radio_params_t *r = &p->radio;
    uint32_t a, i, na = p->n_aps;

    for (a = 0; a < na; a++) {
        const trk_ap_t *ap = &p->aps[a];
        double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0, var, g, pl0, se = 0;
        for (i = 0; i < s->n_points; i++) {
            float v = s->rss[(size_t)i * na + a];
            double x, y;
            if (v != v || s->floors[i] != ap->floor)
                continue;
            x = 10.0 * log10(prv_pt_ap_dist(p, ap, i) / r->d0_m);
            y = (double)r->tx_dbm - v;
            sx += x;
            sy += y;
            sxx += x * x;
            sxy += x * y;
            n += 1.0;
        }
        var = n > 0 ? sxx - sx * sx / n : 0.0;
        if (n >= 2.0 && var > 1e-6 * n) {
            g = (sxy - sx * sy / n) / var;
            pl0 = (sy - g * sx) / n;
        } else if (n >= 1.0) {
            /* One distance only: keep the site's exponent, fit the intercept. */
            g = r->gamma;
            pl0 = (sy - g * sx) / n;
        } else {
            g = r->gamma;
            pl0 = r->pl0_db;
        }
        fit[a].pl0_db = (float)pl0;
        fit[a].gamma = (float)g;
        fit[a].n_used = (uint32_t)n;
        for (i = 0; i < s->n_points; i++) {
            float v = s->rss[(size_t)i * na + a];
            double pl;
            if (v != v || s->floors[i] != ap->floor) {
                resid[(size_t)i * na + a] = NAN;
                continue;
            }
            pl = pl0 + 10.0 * g * log10(prv_pt_ap_dist(p, ap, i) / r->d0_m);
            /* RSS residual: measured minus fitted model RSS. */
            resid[(size_t)i * na + a] = (float)(v - ((double)r->tx_dbm - pl));
            se += (double)resid[(size_t)i * na + a] * resid[(size_t)i * na + a];
        }
        fit[a].rmse_db = n > 0 ? (float)sqrt(se / n) : 0.0f;
    }
    return TRK_OK;
}
