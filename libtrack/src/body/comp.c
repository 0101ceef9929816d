/* The compensation term of eq. 3.9: calibration offset plus the body model's C_b(az, el),
 * evaluated per (candidate cell, tag, AP) through the tracker's hook. */
#include <math.h>
#include "trk/body.h"
#include "body_int.h"

float trk_body_ou(float az_rad, float comp_db)
{
    float a;
    if (!isfinite(az_rad)) {
        return 0.0f;
    }
    a = trk_prv_wrap_pi(az_rad);
    /* (-90, 90] is "in front"; exactly -90 belongs to the back half, as in eq. 3.8. */
    return (a > -(float)(TRK_PRV_PI / 2.0) && a <= (float)(TRK_PRV_PI / 2.0)) ? 0.5f * comp_db
                                                                              : -0.5f * comp_db;
}

trk_status_t trk_body_angles(const trk_site_t *site, uint32_t cell, uint32_t ap, float normal_rad,
                             float height_m, float *az_rad, float *el_rad)
{
    const trk_cell_t *c;
    const trk_ap_t *a;
    float dx, dy;
    if (site == NULL || az_rad == NULL || el_rad == NULL || cell >= site->n_cells || ap >= site->n_aps ||
        !isfinite(normal_rad) || !isfinite(height_m)) {
        return TRK_E_ARG;
    }
    c = &site->cells[cell];
    a = &site->aps[ap];
    dx = a->x - c->x;
    dy = a->y - c->y;
    /* Straight above or below the tag the azimuth is undefined: it counts as in front
     * (0), and the elevation (+-90 deg) then dominates any sensible table. */
    *az_rad = (dx == 0.0f && dy == 0.0f) ? 0.0f : trk_prv_wrap_pi(atan2f(dy, dx) - normal_rad);
    *el_rad = atan2f(a->z - height_m, sqrtf(dx * dx + dy * dy));
    return TRK_OK;
}

float trk_body_orientation_error_deg(float est_deg, float exact_deg)
{
    float d;
    if (!isfinite(est_deg) || !isfinite(exact_deg)) {
        return NAN;
    }
    d = fabsf(fmodf(est_deg - exact_deg, 360.0f));
    return d > 180.0f ? 360.0f - d : d;
}

float trk_body_comp(void *user, const trk_site_t *site, uint32_t cell, uint32_t prev_cell, uint32_t tag,
                    uint32_t ap)
{
    const trk_body_t *b = (const trk_body_t *)user;
    const trk_body_tag_t *t;
    float c;
    int k;
    (void)prev_cell;
    if (b == NULL || tag >= TRK_MAX_TAGS) {
        return 0.0f;
    }
    k = b->slot_tag[tag];
    if (k < 0 || (uint32_t)k >= b->n_tags) {
        return 0.0f;
    }
    t = &b->tags[k];
    c = t->offset_db;
    if (b->model == TRK_BODY_MODEL_NONE || !isfinite(b->heading)) {
        return c;
    }
    if (site == NULL || cell >= site->n_cells || ap >= site->n_aps) {
        return c;
    }
    if (b->model == TRK_BODY_MODEL_OU) {
        return c + trk_prv_ou_term(site, cell, ap, b->n_cos[k], b->n_sin[k], b->comp_db);
    }
    /* in geom.c: inlined here it made every call of this hook 12 instructions dearer */
    return trk_prv_body_table(b, t, site, cell, ap, c);
}
