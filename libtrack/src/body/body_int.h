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
    const trk_cell_t *cells; /* the site it was built for: its cells and APs arrays */
    const trk_ap_t *aps;
    uint32_t n_cells, n_aps, n_heights, reserved;
    float height_m[TRK_BODY_GEOM_MAX_HEIGHTS];
    const float *az; /* [cell * n_aps + ap] atan2f(dy, dx); NaN where dx == dy == 0 */
    const float *el; /* [h][cell * n_aps + ap] elevation for height_m[h] */
};

/* Fine grids (fine.c): each table sampled at TRK_PRV_FINE_AZ azimuths (a power of two) x
 * TRK_PRV_FINE_EL elevations (1 degree, -90..90), and the site's angles quantised to them.
 * Only the elevation rows some (cell, AP, height) of the site falls on are stored, each
 * twice over (TRK_PRV_FINE_ROW values: azimuth bin j mod TRK_PRV_FINE_AZ at j), so that the
 * wrap of the azimuth needs no mask: one word w per (height, cell, AP) holds the stored row
 * and the azimuth as a binary angle, w = row * 2^17 + 2^16 + az, and the grid index of a tag
 * whose normal is nq = normal - 2^5 (a binary angle, trk_prv_fine_nq()) is (w - nq) >> 6:
 * row * TRK_PRV_FINE_ROW + j, j = (2^16 + az - nq) >> 6 < TRK_PRV_FINE_ROW, whose value is
 * that of bin ((uint16_t)(az - normal) + 2^5) >> 6 mod TRK_PRV_FINE_AZ -- the nearest bin. */
#define TRK_PRV_FINE_AZ 1024u
#define TRK_PRV_FINE_EL 181u
#define TRK_PRV_FINE_AZ_SHIFT 6u /* 65536 / TRK_PRV_FINE_AZ = 2^6 */
#define TRK_PRV_FINE_ROW (2u * TRK_PRV_FINE_AZ)
#define TRK_PRV_FINE_W_ROW_SHIFT 17u /* log2(TRK_PRV_FINE_ROW) + TRK_PRV_FINE_AZ_SHIFT */

struct trk_body_fine {
    const trk_body_geom_t *geom; /* the site and heights it was built from */
    uint32_t n_tables;
    uint32_t n_undef; /* (cell, AP) pairs without an azimuth (AP straight above) */
    uint32_t n_rows;  /* stored elevation rows */
    const trk_body_table_t *table[TRK_BODY_FINE_MAX_TABLES];
    const float *grid[TRK_BODY_FINE_MAX_TABLES];  /* [stored row * TRK_PRV_FINE_ROW + j] [dB] */
    const uint32_t *w[TRK_BODY_GEOM_MAX_HEIGHTS]; /* h < geom->n_heights: [cell * n_aps + ap] row and
                                                      azimuth, as above; NULL beyond */
    const uint8_t *undef;                         /* [cell * n_aps + ap] 1: no azimuth (counts as in front) */
};

/* A binary angle (65536 per turn) of a finite angle [rad], rounded. */
static inline uint16_t trk_prv_bang(float a_rad)
{
    float x = a_rad * (float)(65536.0 / (2.0 * TRK_PRV_PI));
    if (!(fabsf(x) < 16777216.0f)) {
        x = fmodf(x, 65536.0f);
    }
    return (uint16_t)(int32_t)(x < 0.0f ? x - 0.5f : x + 0.5f);
}

/* The subtrahend of a tag's grid indices for its normal as a binary angle: the normal less
 * half a bin, so that the shift rounds to the nearest bin. */
static inline uint32_t trk_prv_fine_nq(uint16_t normal_q)
{
    return (uint16_t)(normal_q - (1u << (TRK_PRV_FINE_AZ_SHIFT - 1u)));
}

/* The fine grid's value for the pair at index i of the site (cell * n_aps + ap), height h,
 * the tag's normal as a binary angle: nearest grid point. An undefined azimuth is bin 0. */
static inline float trk_prv_fine_at(const trk_body_fine_t *f, const float *grid, size_t i, uint32_t h,
                                    uint16_t normal_q)
{
    uint32_t w = f->w[h][i];
    uint32_t j = f->n_undef != 0 && f->undef[i] ? (w >> TRK_PRV_FINE_W_ROW_SHIFT) * TRK_PRV_FINE_ROW
                                                : (w - trk_prv_fine_nq(normal_q)) >> TRK_PRV_FINE_AZ_SHIFT;
    return grid[j];
}

/* Eq. 3.8 by the side of the AP (o/u model) for a tag whose normal has direction (n_cos,
 * n_sin): cos(alpha) = d . n, sin(alpha) = n x d; an AP straight above the tag counts as in
 * front (alpha = 0, as atan2(0, 0)). */
static inline float trk_prv_ou_term(const trk_site_t *site, uint32_t cell, uint32_t ap, float n_cos,
                                    float n_sin, float comp_db)
{
    float dx = site->aps[ap].x - site->cells[cell].x, dy = site->aps[ap].y - site->cells[cell].y;
    float ca = dx * n_cos + dy * n_sin, sa = n_cos * dy - n_sin * dx;
    int front = ca > 0.0f || (ca == 0.0f && sa >= 0.0f);
    return front ? 0.5f * comp_db : -0.5f * comp_db;
}

/* Sets b->fine_table / fine_h / fine_normal of every tag (prepare, observe, set_heading). */
void trk_prv_fine_refresh(trk_body_t *b);

/* 1 when b's fine grids apply on site (model TABLE, heading known, the geometry of this
 * site): then a tag k with b->fine_table[k] >= 0 takes its term from them. */
static inline int trk_prv_fine_on(const trk_body_t *b, const trk_site_t *site)
{
    const trk_body_fine_t *f = b->fine;
    const trk_body_geom_t *g = b->geom;
    return f != NULL && g != NULL && f->geom == g && b->model == TRK_BODY_MODEL_TABLE &&
           isfinite(b->heading) && g->cells == site->cells && g->aps == site->aps &&
           g->n_cells == site->n_cells && g->n_aps == site->n_aps;
}

/* The grid of tag k, or NULL when fine does not cover it. trk_prv_fine_refresh() matched the
 * tag's table and height to the grids; the bounds keep a b->fine swapped since inside its
 * arrays. */
static inline const float *trk_prv_fine_grid(const trk_body_t *b, uint32_t k)
{
    uint32_t j = (uint32_t)(int32_t)b->fine_table[k], h = b->fine_h[k]; /* -1: not covered */
    return j < b->fine->n_tables && h < TRK_BODY_GEOM_MAX_HEIGHTS && b->fine->w[h] != NULL ? b->fine->grid[j]
                                                                                           : NULL;
}

/* The table model's term of trk_body_comp(): c + C_b(az, el), c alone when the angles are
 * undefined; the angles from b->geom where it covers the site and height (geom.c). */
float trk_prv_body_table(const trk_body_t *b, const trk_body_tag_t *t, const trk_site_t *site, uint32_t cell,
                         uint32_t ap, float c);

#endif /* TRK_BODY_INT_H */
