/* Internal helpers of the body component (not installed). */
#ifndef TRK_BODY_INT_H
#define TRK_BODY_INT_H

#include <math.h>
#include "trk/body.h"

#define TRK_PRV_PI 3.14159265358979323846
#define TRK_PRV_DEG ((float)(TRK_PRV_PI / 180.0))

/* fmodf(x, y) for y > 0 without the library call when |x| < y: the remainder is then x itself
 * (fmod is exact, sign of x kept, -0 stays -0), so the result is bit-identical; NaN and
 * larger values take fmodf. The compensation calls this twice per (cell, tag, AP). */
static inline float trk_prv_fmodf_pos(float x, float y)
{
    return fabsf(x) < y ? x : fmodf(x, y);
}

/* Wraps an angle [rad] into (-pi, pi]. */
static inline float trk_prv_wrap_pi(float a)
{
    const float two_pi = (float)(2.0 * TRK_PRV_PI);
    a = trk_prv_fmodf_pos(a, two_pi);
    if (a <= -(float)TRK_PRV_PI) {
        a += two_pi;
    } else if (a > (float)TRK_PRV_PI) {
        a -= two_pi;
    }
    return a;
}

/* The precomputed geometry (geom.c). */
struct trk_body_geom {
    const trk_cell_t *cells;  /* the site it was built for: its cells and APs arrays */
    const trk_ap_t *aps;
    uint32_t n_cells, n_aps, n_heights, reserved;
    float height_m[TRK_BODY_GEOM_MAX_HEIGHTS];
    const float *az;          /* [cell * n_aps + ap] atan2f(dy, dx); NaN where dx == dy == 0 */
    const float *el;          /* [h][cell * n_aps + ap] elevation for height_m[h] */
};

/* The table model's term of trk_body_comp(): c + C_b(az, el), c alone when the angles are
 * undefined; the angles from b->geom where it covers the site and height (geom.c). */
float trk_prv_body_table(const trk_body_t *b, const trk_body_tag_t *t, const trk_site_t *site,
                         uint32_t cell, uint32_t ap, float c);

#endif /* TRK_BODY_INT_H */
