/* Path loss formulas, straight-line wall losses and the point model (map and cffi). */
#include <math.h>
#include <string.h>
#include "trk/radio.h"
#include "site_int.h"

float trk_pl_free_space(float d_m, float freq_mhz)
{
    double d = d_m < 1e-3f ? 1e-3 : (double)d_m;
    return (float)(20.0 * log10(d) + 20.0 * log10((double)freq_mhz) - 27.55);
}

float trk_pl_seed_two_slope(float d_m, const trk_radio_params_t *p)
{
    double d = d_m < 1e-3f ? 1e-3 : (double)d_m;
    if (d <= p->d_br_m)
        return (float)(p->pl0_db + 10.0 * p->n1 * log10(d));
    return (float)(p->pl0_db + 10.0 * p->n2 * log10(d) +
                   10.0 * ((double)p->n1 - p->n2) * log10((double)p->d_br_m));
}

float trk_pl_tgn(float d_m, const trk_radio_params_t *p)
{
    if (d_m <= p->tgn_bp_m)
        return trk_pl_free_space(d_m, p->freq_mhz);
    return (float)(trk_pl_free_space(p->tgn_bp_m, p->freq_mhz) + 35.0 * log10((double)d_m / p->tgn_bp_m));
}

float trk_pl_log_distance(float d_m, const trk_radio_params_t *p)
{
    double d = d_m < 1e-3f ? 1e-3 : (double)d_m;
    return (float)(p->pl0_db + 10.0 * p->gamma * log10(d / p->d0_m));
}

int trk__in_door(const trk_plan_t *p, uint32_t floor, const trk_pt_t *q)
{
    uint32_t i;
    for (i = 0; i < p->n_doors; i++) {
        const trk_door_t *d = &p->doors[i];
        const float t = TRK_DOOR_TOL_M;
        if (d->floor != floor || q->x < (d->a.x < d->b.x ? d->a.x : d->b.x) - t ||
            q->x > (d->a.x > d->b.x ? d->a.x : d->b.x) + t ||
            q->y < (d->a.y < d->b.y ? d->a.y : d->b.y) - t || q->y > (d->a.y > d->b.y ? d->a.y : d->b.y) + t)
            continue;
        if (trk_point_seg_dist(q, &d->a, &d->b) <= t)
            return 1;
    }
    return 0;
}

static int prv_bbox_miss(const trk_pt_t *a, const trk_pt_t *b, const trk_pt_t *c, const trk_pt_t *d)
{
    float ax0 = a->x < b->x ? a->x : b->x, ax1 = a->x < b->x ? b->x : a->x;
    float ay0 = a->y < b->y ? a->y : b->y, ay1 = a->y < b->y ? b->y : a->y;
    float cx0 = c->x < d->x ? c->x : d->x, cx1 = c->x < d->x ? d->x : c->x;
    float cy0 = c->y < d->y ? c->y : d->y, cy1 = c->y < d->y ? d->y : c->y;
    const float e = 1e-4f;
    return ax1 < cx0 - e || cx1 < ax0 - e || ay1 < cy0 - e || cy1 < ay0 - e;
}

/* Does a->b cross wall w outside every door opening? */
static int prv_wall_crossed(const trk_plan_t *p, const trk_wall_t *w, uint32_t floor, const trk_pt_t *a,
                            const trk_pt_t *b)
{
    float u;
    trk_pt_t q;
    if (w->floor != floor || prv_bbox_miss(a, b, &w->a, &w->b) ||
        !trk_seg_intersect(a, b, &w->a, &w->b, NULL, &u))
        return 0;
    q.x = w->a.x + u * (w->b.x - w->a.x);
    q.y = w->a.y + u * (w->b.y - w->a.y);
    return !trk__in_door(p, floor, &q);
}

float trk__segment_loss(const trk_plan_t *p, uint32_t floor, const trk_pt_t *a, const trk_pt_t *b,
                        uint32_t skip_a, uint32_t skip_b)
{
    uint32_t i;
    float loss = 0.0f;

    for (i = 0; i < p->n_walls; i++) {
        if (prv_wall_crossed(p, &p->walls[i], floor, a, b))
            loss += p->materials[p->walls[i].material].loss_db;
    }
    for (i = 0; i < p->n_doors; i++) {
        const trk_door_t *d = &p->doors[i];
        if (i == skip_a || i == skip_b || d->floor != floor || prv_bbox_miss(a, b, &d->a, &d->b))
            continue;
        if (trk_seg_intersect(a, b, &d->a, &d->b, NULL, NULL))
            loss += p->materials[d->material].loss_db;
    }
    return loss;
}

float trk_plan_segment_loss(const trk_plan_t *plan, uint32_t floor, const trk_pt_t *a, const trk_pt_t *b)
{
    if (!plan || !a || !b)
        return 0.0f;
    return trk__segment_loss(plan, floor, a, b, TRK_NO_DOOR, TRK_NO_DOOR);
}

/* Walk the segment through the occupancy map in steps of a quarter pixel: a move between two
 * free cell centres must not jump over a thin occupied line (a 5 cm wall in a 1 m grid). */
static int prv_occ_segment_blocked(const trk_occmap_t *o, const trk_pt_t *a, const trk_pt_t *b)
{
    double dx = (double)b->x - a->x, dy = (double)b->y - a->y;
    double len = sqrt(dx * dx + dy * dy), step = 0.25 * o->resolution_m;
    uint32_t n = (uint32_t)ceil(len / step), i;
    for (i = 0; i <= n; i++) {
        double t = n ? (double)i / n : 0.0;
        double cx = floor(((double)a->x + t * dx - o->x0) / o->resolution_m);
        double cy = floor(((double)a->y + t * dy - o->y0) / o->resolution_m);
        if (cx < 0 || cy < 0 || cx >= o->width || cy >= o->height ||
            !o->walkable[(size_t)cy * o->width + (size_t)cx])
            return 1;
    }
    return 0;
}

int trk__move_blocked(const trk_plan_t *p, uint32_t floor, const trk_pt_t *a, const trk_pt_t *b)
{
    uint32_t i, k;

    if (p->occ && p->occ->floor == floor && prv_occ_segment_blocked(p->occ, a, b))
        return 1;

    for (i = 0; i < p->n_walls; i++) {
        if (prv_wall_crossed(p, &p->walls[i], floor, a, b))
            return 1;
    }
    for (i = 0; i < p->n_obstacles; i++) {
        const trk_poly_t *g = &p->obstacles[i];
        if (g->floor != floor)
            continue;
        for (k = 0; k < g->count; k++) {
            const trk_pt_t *c = &p->verts[g->first + k];
            const trk_pt_t *d = &p->verts[g->first + (k + 1) % g->count];
            if (!prv_bbox_miss(a, b, c, d) && trk_seg_intersect(a, b, c, d, NULL, NULL))
                return 1;
        }
    }
    return 0;
}

trk_pt_t trk__door_mid(const trk_door_t *d)
{
    trk_pt_t m;
    m.x = 0.5f * (d->a.x + d->b.x);
    m.y = 0.5f * (d->a.y + d->b.y);
    return m;
}

float trk__interaction(const trk_radio_params_t *r, float ax, float ay, float bx, float by)
{
    double c = (double)ax * bx + (double)ay * by;
    if (c > 1.0)
        c = 1.0;
    else if (c < -1.0)
        c = -1.0;
    /* acos in degrees / 90 */
    return (float)(r->interaction_db_per_90 * acos(c) * (2.0 / 3.14159265358979323846));
}

float trk__dp_lambda(const trk_radio_params_t *r, uint32_t k)
{
    /* d/dlen of 10 gamma log10(len) is 4.343 gamma / len: sweep the slopes of paths
     * from 1 m to 300 m, geometrically spaced. */
    double len = pow(300.0, (double)k / (TRK_DP_LAMBDAS - 1));
    return (float)(10.0 * r->gamma / log(10.0) / len);
}

static float prv_floor_z(const trk_plan_t *p, uint32_t f)
{
    return f < p->n_floors ? p->floors[f].z_m : 0.0f;
}

float trk__slab_loss(const trk_plan_t *p, uint32_t fa, uint32_t fb)
{
    uint32_t lo = fa < fb ? fa : fb, hi = fa < fb ? fb : fa, f;
    float sum = 0.0f;
    for (f = lo + 1u; f <= hi; f++)
        sum += (p->slab_loss_db && f < p->n_floors) ? p->slab_loss_db[f] : p->radio.floor_loss_db;
    return sum;
}

static float prv_survey_resid(const trk_site_t *s, uint32_t ap, const trk_pt_t *q, uint32_t floor)
{
    const trk_radio_aux_t *ax = s->aux;
    const trk_radio_params_t *r = &s->plan->radio;
    double sw = 0.0, swr = 0.0;
    uint32_t i;

    if (!ax->survey || !ax->resid)
        return 0.0f;
    for (i = 0; i < ax->survey->n_points; i++) {
        float v = ax->resid[(size_t)i * s->n_aps + ap];
        float d;
        double w;
        if (ax->survey->floors[i] != floor || v != v)
            continue;
        d = trk_pt_dist(q, &ax->survey->pts[i]);
        if (d > r->survey_idw_radius_m)
            continue;
        if (d < 1e-3f)
            return v; /* IDW is exact at its data points */
        w = pow((double)d, -(double)r->survey_idw_power);
        sw += w;
        swr += w * v;
    }
    return sw > 0.0 ? (float)(swr / sw) : 0.0f;
}

float trk__model_pl(const trk_site_t *s, uint32_t ap, const trk_pt_t *q, float z, uint32_t floor,
                    const float *leg_loss)
{
    const trk_plan_t *p = s->plan;
    const trk_radio_params_t *r = &p->radio;
    const trk_ap_t *a = &s->aps[ap];
    trk_pt_t apt;
    double dx = (double)q->x - a->x, dy = (double)q->y - a->y;
    double dz = ((double)prv_floor_z(p, a->floor) + a->z) - ((double)prv_floor_z(p, floor) + z);
    float d = (float)sqrt(dx * dx + dy * dy + dz * dz);
    /* Floors between AP and tag: the slabs' losses (the ray's walls on other floors are not
     * traced; seed sec. 2.5 / ITU-R P.1238's floor penetration factor). */
    float slabs = a->floor == floor ? 0.0f : trk__slab_loss(p, a->floor, floor);
    float best, base;
    uint32_t n, k;

    if (d < r->d_min_m)
        d = r->d_min_m;
    apt.x = a->x;
    apt.y = a->y;
    switch (r->model) {
    case TRK_RADIO_FREE_SPACE: return trk_pl_free_space(d, r->freq_mhz);
    case TRK_RADIO_SEED_TWO_SLOPE: return trk_pl_seed_two_slope(d, r);
    case TRK_RADIO_TGN: return trk_pl_tgn(d, r);
    case TRK_RADIO_SURVEY: {
        const trk_ap_fit_t *f = &s->aux->fit[ap];
        float pl = (float)(f->pl0_db + 10.0 * f->gamma * log10((double)d / r->d0_m));
        if (slabs > 0.0f)
            return pl + slabs; /* the fit and its residuals are of the AP's own floor */
        return pl - prv_survey_resid(s, ap, q, floor);
    }
    case TRK_RADIO_MULTI_WALL:
        if (slabs > 0.0f)
            return trk_pl_log_distance(d, r) + slabs;
        return trk_pl_log_distance(d, r) + trk__segment_loss(p, floor, &apt, q, TRK_NO_DOOR, TRK_NO_DOOR);
    default: break;
    }
    /* Dominant path: the direct ray, or a bent path through door nodes; every leg, the last
     * one included, may pass walls (see docs/site.md). */
    if (slabs > 0.0f)
        return trk_pl_log_distance(d, r) + slabs;
    base = trk_pl_log_distance(d, r);
    best = base + trk__segment_loss(p, floor, &apt, q, TRK_NO_DOOR, TRK_NO_DOOR);
    if (!s->aux || !s->aux->dp_labels)
        return best;
    for (n = 0; n < s->aux->n_dp_nodes; n++) {
        const trk_door_t *door = &p->doors[n];
        trk_pt_t m;
        float lx, ly, leg, wall;
        if (door->floor != floor)
            continue;
        m = trk__door_mid(door);
        wall = leg_loss ? leg_loss[n] : trk__segment_loss(p, floor, &m, q, n, TRK_NO_DOOR);
        lx = q->x - m.x;
        ly = q->y - m.y;
        leg = (float)sqrt((double)lx * lx + (double)ly * ly);
        if (leg > 1e-6f) {
            lx /= leg;
            ly /= leg;
        }
        for (k = 0; k < TRK_DP_LAMBDAS; k++) {
            const trk_dp_label_t *lb =
                &s->aux->dp_labels[((size_t)ap * s->aux->n_dp_nodes + n) * TRK_DP_LAMBDAS + k];
            float len, pl;
            double l3;
            if (lb->len_m < 0.0f)
                continue;
            /* Neighbouring lambdas usually find the same path: evaluate it once. */
            if (k > 0 && lb[-1].len_m == lb->len_m && lb[-1].add_db == lb->add_db &&
                lb[-1].dir_x == lb->dir_x && lb[-1].dir_y == lb->dir_y)
                continue;
            /* A bent path is never shorter than the straight line: lower bound without the
             * log and the turn. */
            if (base + lb->add_db + wall >= best)
                continue;
            len = lb->len_m + leg;
            l3 = sqrt((double)len * len + dz * dz);
            if (l3 < r->d_min_m)
                l3 = r->d_min_m;
            pl = trk_pl_log_distance((float)l3, r) + lb->add_db + wall +
                 (leg > 1e-6f ? trk__interaction(r, lb->dir_x, lb->dir_y, lx, ly) : 0.0f);
            if (pl < best)
                best = pl;
        }
    }
    return best;
}

trk_status_t trk_site_model_rss(const trk_site_t *site, uint32_t ap, float x, float y, float z,
                                uint32_t floor, float *rss_dbm)
{
    trk_pt_t q;
    if (!site || !rss_dbm || !site->plan || !site->aps || ap >= site->n_aps || floor >= site->n_floors)
        return TRK_E_ARG;
    if (site->plan->radio.model == TRK_RADIO_SURVEY && (!site->aux || !site->aux->fit))
        return TRK_E_ARG;
    q.x = x;
    q.y = y;
    *rss_dbm = site->plan->radio.tx_dbm - trk__model_pl(site, ap, &q, z, floor, NULL);
    return TRK_OK;
}
