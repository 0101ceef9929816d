/* Direction tables C_b(azimuth, elevation): shape checks, bilinear lookup, the parametric
 * default and the seed's normalisation (zero mean, fixed range). */
#include <math.h>
#include "trk/body.h"
#include "body_int.h"

trk_status_t trk_body_table_check(const trk_body_table_t *t)
{
    uint32_t j, n;
    if (t == NULL) {
        return TRK_E_ARG;
    }
    if (t->n_az < 4 || t->n_az > TRK_BODY_TABLE_MAX_AZ || t->n_el < 1 || t->n_el > TRK_BODY_TABLE_MAX_EL) {
        return TRK_E_FORMAT;
    }
    for (j = 0; j < t->n_el; j++) {
        float e = t->el_deg[j];
        if (!isfinite(e) || e < -90.0f || e > 90.0f || (j > 0 && !(e > t->el_deg[j - 1]))) {
            return TRK_E_FORMAT;
        }
    }
    n = (uint32_t)t->n_el * t->n_az;
    for (j = 0; j < n; j++) {
        if (!isfinite(t->gain_db[j])) {
            return TRK_E_FORMAT;
        }
    }
    return TRK_OK;
}

/* Azimuth interpolation at fractional sample u in [0, n_az): samples i0 = floor(u) and the
 * next one (wrapping to 0), weight f of the second. u < n_az, so i0 < n_az needs no modulo. */
typedef struct prv_az {
    uint32_t i0, i1;
    float f;
} prv_az_t;

static prv_az_t prv_az_at(const trk_body_table_t *t, float u)
{
    prv_az_t a;
    float fl = floorf(u);
    a.f = u - fl;
    a.i0 = (uint32_t)fl;
    a.i1 = a.i0 + 1u == t->n_az ? 0u : a.i0 + 1u;
    return a;
}

/* Value of row j at the azimuth a. */
static float prv_row(const trk_body_table_t *t, uint32_t j, prv_az_t a)
{
    const float *row = &t->gain_db[(size_t)j * t->n_az];
    return row[a.i0] + a.f * (row[a.i1] - row[a.i0]);
}

float trk_body_table_eval(const trk_body_table_t *t, float az_rad, float el_rad)
{
    float az, el, u, f, r0;
    uint32_t lo, hi;
    prv_az_t a;
    if (t == NULL || t->n_az == 0 || t->n_el == 0 || !isfinite(az_rad) || !isfinite(el_rad)) {
        return 0.0f;
    }
    az = trk_prv_fmodf_pos(az_rad / TRK_PRV_DEG, 360.0f);
    if (az < 0.0f) {
        az += 360.0f;
    }
    u = az * (float)t->n_az / 360.0f;
    if (u >= (float)t->n_az) {
        u = 0.0f; /* rounding of values just below 360 */
    }
    a = prv_az_at(t, u);
    el = el_rad / TRK_PRV_DEG;
    if (t->n_el == 1 || el <= t->el_deg[0]) {
        return prv_row(t, 0, a);
    }
    if (el >= t->el_deg[t->n_el - 1u]) {
        return prv_row(t, t->n_el - 1u, a);
    }
    /* The lower row j: the first j in [0, n_el - 2] with el <= el_deg[j + 1] (rows strictly
     * increase, so "el > el_deg[j + 1]" holds up to some j and then never again: a binary
     * search finds the same row as a scan, in log2(n_el) steps instead of up to n_el). */
    lo = 0;
    hi = t->n_el - 2u;
    while (lo < hi) {
        uint32_t mid = lo + (hi - lo) / 2u;
        if (el > t->el_deg[mid + 1u]) {
            lo = mid + 1u;
        } else {
            hi = mid;
        }
    }
    f = (el - t->el_deg[lo]) / (t->el_deg[lo + 1u] - t->el_deg[lo]);
    r0 = prv_row(t, lo, a);
    return r0 + f * (prv_row(t, lo + 1u, a) - r0);
}

trk_status_t trk_body_table_parametric(trk_body_table_t *t, float a_max_db, float k, float m, uint32_t n_az,
                                       uint32_t n_el)
{
    uint32_t i, j;
    if (t == NULL || !isfinite(a_max_db) || a_max_db < 0.0f || !isfinite(k) || k <= 0.0f || !isfinite(m) ||
        m < 0.0f || n_az < 4 || n_az > TRK_BODY_TABLE_MAX_AZ || n_el < 2 || n_el > TRK_BODY_TABLE_MAX_EL) {
        return TRK_E_ARG;
    }
    t->n_az = (uint16_t)n_az;
    t->n_el = (uint16_t)n_el;
    for (j = 0; j < n_el; j++) {
        double e = -90.0 + 180.0 * (double)j / (double)(n_el - 1u);
        t->el_deg[j] = (float)e;
        for (i = 0; i < n_az; i++) {
            double az = 2.0 * TRK_PRV_PI * (double)i / (double)n_az;
            t->gain_db[(size_t)j * n_az + i] = (float)trk_body_param_gain(
                (double)a_max_db, (double)k, (double)m, az, e * TRK_PRV_PI / 180.0);
        }
    }
    return TRK_OK;
}

double trk_body_param_gain(double a_max_db, double k, double m, double az_rad, double el_rad)
{
    double ce = cos(el_rad);
    double w = pow(ce < 0.0 ? 0.0 : ce, m);
    double s = (1.0 - cos(az_rad)) / 2.0;
    return -a_max_db * pow(s, k) * w;
}

trk_status_t trk_body_param_gains(double a_max_db, double k, double m, const double *az_rad,
                                  const double *el_rad, size_t n, double *out_db)
{
    size_t i;
    if ((n > 0 && (az_rad == NULL || el_rad == NULL || out_db == NULL)) || !isfinite(a_max_db) ||
        a_max_db < 0.0 || !isfinite(k) || k <= 0.0 || !isfinite(m) || m < 0.0) {
        return TRK_E_ARG;
    }
    for (i = 0; i < n; i++)
        out_db[i] = trk_body_param_gain(a_max_db, k, m, az_rad[i], el_rad[i]);
    return TRK_OK;
}

trk_status_t trk_body_table_normalize(trk_body_table_t *t, float range_db)
{
    uint32_t i, j, n;
    float lo, hi;
    trk_status_t st;
    if (t == NULL || !isfinite(range_db) || range_db < 0.0f) {
        return TRK_E_ARG;
    }
    st = trk_body_table_check(t);
    if (st != TRK_OK) {
        return st;
    }
    for (j = 0; j < t->n_el; j++) {
        float *row = &t->gain_db[(size_t)j * t->n_az];
        double sum = 0.0;
        for (i = 0; i < t->n_az; i++) {
            sum += row[i];
        }
        for (i = 0; i < t->n_az; i++) {
            row[i] = (float)((double)row[i] - sum / (double)t->n_az);
        }
    }
    if (range_db == 0.0f) {
        return TRK_OK;
    }
    n = (uint32_t)t->n_el * t->n_az;
    lo = hi = t->gain_db[0];
    for (i = 1; i < n; i++) {
        lo = fminf(lo, t->gain_db[i]);
        hi = fmaxf(hi, t->gain_db[i]);
    }
    if (hi - lo > 1e-6f) {
        float s = range_db / (hi - lo);
        for (i = 0; i < n; i++) {
            t->gain_db[i] *= s;
        }
    } else {
        for (i = 0; i < n; i++) {
            t->gain_db[i] = 0.0f;
        }
    }
    return TRK_OK;
}
