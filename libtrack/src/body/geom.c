/* Precomputed geometry for the direction-table compensation: the azimuth and elevation of
 * every (cell, AP), which trk_body_comp() would otherwise compute with two atan2f and a sqrtf
 * per (candidate cell, tag, AP) and update. The expressions are those of trk_body_angles(), so
 * the values are bit-identical; only the heading-dependent part is left per call. */
#include <math.h>
#include <string.h>
#include "body_int.h"

static size_t prv_round(size_t v)
{
    return (v + (TRK_ALIGN - 1u)) & ~(size_t)(TRK_ALIGN - 1u);
}

trk_status_t trk_body_geom_size(const trk_site_t *site, uint32_t n_heights, size_t *bytes)
{
    size_t n;
    if (site == NULL || bytes == NULL || n_heights == 0 || n_heights > TRK_BODY_GEOM_MAX_HEIGHTS) {
        return TRK_E_ARG;
    }
    n = (size_t)site->n_cells * site->n_aps;
    if (site->n_aps != 0 && n / site->n_aps != site->n_cells) {
        return TRK_E_RANGE;
    }
    if (n > ((size_t)-1 - 64u) / sizeof(float) / (1u + n_heights)) {
        return TRK_E_RANGE;
    }
    *bytes = prv_round(sizeof(trk_body_geom_t)) + prv_round(n * sizeof(float) * (1u + n_heights));
    return TRK_OK;
}

trk_status_t trk_body_geom_init(void *buf, size_t len, const trk_site_t *site, const float *heights_m,
                                uint32_t n_heights, const trk_body_geom_t **out)
{
    trk_body_geom_t *g;
    float *az, *el;
    size_t need, n;
    uint32_t c, a, h;
    trk_status_t st;
    if (buf == NULL || heights_m == NULL || out == NULL || ((uintptr_t)buf % TRK_ALIGN) != 0) {
        return TRK_E_ARG;
    }
    st = trk_body_geom_size(site, n_heights, &need);
    if (st != TRK_OK) {
        return st;
    }
    for (h = 0; h < n_heights; h++) {
        if (!isfinite(heights_m[h])) {
            return TRK_E_ARG;
        }
    }
    if (len < need) {
        return TRK_E_NOMEM;
    }
    g = (trk_body_geom_t *)buf;
    memset(g, 0, sizeof(*g));
    n = (size_t)site->n_cells * site->n_aps;
    az = (float *)(void *)((unsigned char *)buf + prv_round(sizeof(trk_body_geom_t)));
    el = az + n;
    g->cells = site->cells;
    g->aps = site->aps;
    g->n_cells = site->n_cells;
    g->n_aps = site->n_aps;
    g->n_heights = n_heights;
    for (h = 0; h < n_heights; h++) {
        g->height_m[h] = heights_m[h];
    }
    for (c = 0; c < site->n_cells; c++) {
        const trk_cell_t *cl = &site->cells[c];
        for (a = 0; a < site->n_aps; a++) {
            const trk_ap_t *ap = &site->aps[a];
            size_t i = (size_t)c * site->n_aps + a;
            float dx = ap->x - cl->x, dy = ap->y - cl->y, hd = sqrtf(dx * dx + dy * dy);
            /* straight above or below: the per-call code uses azimuth 0 without the heading */
            az[i] = (dx == 0.0f && dy == 0.0f) ? NAN : atan2f(dy, dx);
            for (h = 0; h < n_heights; h++) {
                el[(size_t)h * n + i] = atan2f(ap->z - heights_m[h], hd);
            }
        }
    }
    g->az = az;
    g->el = el;
    *out = g;
    return TRK_OK;
}

/* trk_body_angles() from the precomputed geometry: 1 with *az_rad and *el_rad set to exactly
 * what it would compute, 0 when the geometry does not cover this site or height (the caller
 * computes them then; a non-finite normal makes both paths leave the term out). */
static int prv_geom_angles(const trk_body_geom_t *g, const trk_site_t *site, uint32_t cell, uint32_t ap,
                           float normal_rad, float height_m, float *az_rad, float *el_rad)
{
    size_t i;
    uint32_t h;
    float a;
    if (g->cells != site->cells || g->aps != site->aps || g->n_cells != site->n_cells ||
        g->n_aps != site->n_aps || !isfinite(normal_rad)) {
        return 0;
    }
    for (h = 0; h < g->n_heights && g->height_m[h] != height_m; h++) {
    }
    if (h == g->n_heights) {
        return 0;
    }
    i = (size_t)cell * g->n_aps + ap;
    a = g->az[i];
    *az_rad = isnan(a) ? 0.0f : trk_prv_wrap_pi(a - normal_rad);
    *el_rad = g->el[(size_t)h * g->n_cells * g->n_aps + i];
    return 1;
}

float trk_prv_body_table(const trk_body_t *b, const trk_body_tag_t *t, const trk_site_t *site, uint32_t cell,
                         uint32_t ap, float c)
{
    float az, el, normal_rad = b->heading + t->normal_deg * TRK_PRV_DEG;
    uint32_t k = (uint32_t)(t - b->tags);
    const float *grid;
    if (trk_prv_fine_on(b, site) && (grid = trk_prv_fine_grid(b, k)) != NULL) {
        /* the value trk_body_comp_cell() uses, so the two hooks agree bit for bit */
        return c + trk_prv_fine_at(b->fine, grid, (size_t)cell * site->n_aps + ap, b->fine_h[k],
                                   b->fine_normal[k]);
    }
    if (b->geom != NULL && prv_geom_angles(b->geom, site, cell, ap, normal_rad, t->height_m, &az, &el)) {
        return c + trk_body_table_eval(t->table, az, el);
    }
    if (trk_body_angles(site, cell, ap, normal_rad, t->height_m, &az, &el) != TRK_OK) {
        return c;
    }
    return c + trk_body_table_eval(t->table, az, el);
}
