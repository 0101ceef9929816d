/* Node-to-node calibration: per-AP level and slope corrections fitted from what the ceiling
 * nodes hear of each other (trk/n2n.h). */
#include <math.h>
#include <string.h>
#include "trk/compile.h"
#include "trk/meas.h"
#include "trk/n2n.h"
#include "trk/plan.h"
#include "trk/radio.h"

typedef struct pair_acc {
    float sum; /* sum of readings [dBm]; the fit needs only the pair's mean */
    uint32_t n;
} pair_acc_t;

struct trk_n2n {
    const trk_site_t *site;
    uint64_t count;
    pair_acc_t acc[1]; /* [n_aps * n_aps], receiver-major */
};

void trk_n2n_cfg_default(trk_n2n_cfg_t *cfg)
{
    if (!cfg)
        return;
    cfg->min_reports = 3;
    cfg->min_nodes = 2;
    cfg->min_slope_nodes = 5;
    cfg->min_log_spread = 0.3f;
    cfg->max_dgamma = 1.5f;
    cfg->max_offset_db = 30.0f;
}

trk_status_t trk_n2n_size(const trk_site_t *site, size_t *bytes)
{
    size_t pairs;
    if (!site || !bytes)
        return TRK_E_ARG;
    pairs = (size_t)site->n_aps * site->n_aps;
    *bytes = offsetof(trk_n2n_t, acc) + (pairs ? pairs : 1) * sizeof(pair_acc_t);
    return TRK_OK;
}

trk_status_t trk_n2n_init(void *buf, size_t len, const trk_site_t *site, trk_n2n_t **out)
{
    size_t need;
    trk_n2n_t *n;
    if (!buf || !site || !out || ((uintptr_t)buf & 7u) || site->n_aps == 0 || !site->aps)
        return TRK_E_ARG;
    (void)trk_n2n_size(site, &need);
    if (len < need)
        return TRK_E_NOMEM;
    memset(buf, 0, need);
    n = (trk_n2n_t *)buf;
    n->site = site;
    *out = n;
    return TRK_OK;
}

trk_status_t trk_n2n_add(trk_n2n_t *n, uint32_t rx_id, uint32_t tx_id, float rss_dbm)
{
    uint32_t r, t;
    pair_acc_t *p;
    if (!n || !(fabsf(rss_dbm) <= TRK_MEAS_MAX_ABS_DBM))
        return TRK_E_ARG;
    if (rx_id == tx_id || trk_site_ap_index(n->site, rx_id, &r) != TRK_OK ||
        trk_site_ap_index(n->site, tx_id, &t) != TRK_OK)
        return TRK_E_NOTFOUND;
    p = &n->acc[(size_t)r * n->site->n_aps + t];
    p->sum += rss_dbm;
    p->n++;
    n->count++;
    return TRK_OK;
}

uint64_t trk_n2n_count(const trk_n2n_t *n)
{
    return n ? n->count : 0;
}

static float prv_ap_z(const trk_site_t *s, const trk_ap_t *a)
{
    return a->z + (a->floor < s->n_floors ? s->floors[a->floor].z_m : 0.0f);
}

/* log10(d / d0) of the 3-D distance, clamped as the models clamp it. */
static float prv_log_dist(const trk_site_t *s, float dx, float dy, float dz)
{
    const trk_radio_params_t *p = &s->plan->radio;
    float d = sqrtf(dx * dx + dy * dy + dz * dz);
    if (d < p->d_min_m)
        d = p->d_min_m;
    return log10f(d / p->d0_m);
}

static float prv_clampf(float v, float lim)
{
    return v > lim ? lim : v < -lim ? -lim : v;
}

static int prv_cfg_ok(const trk_n2n_cfg_t *cfg)
{
    return cfg->min_reports >= 1 && cfg->min_nodes >= 1 && cfg->min_slope_nodes >= 3 &&
           cfg->min_log_spread >= 0.0f && cfg->max_dgamma >= 0.0f && cfg->max_offset_db > 0.0f;
}

trk_status_t trk_n2n_fit(const trk_n2n_t *n, const trk_n2n_cfg_t *cfg, trk_n2n_fit_t *fits,
                         uint32_t *n_fitted)
{
    const trk_site_t *s;
    uint32_t r, t, done = 0;
    if (!n || !cfg || !fits || !prv_cfg_ok(cfg))
        return TRK_E_ARG;
    s = n->site;
    if (!s->plan)
        return TRK_E_ARG;
    for (r = 0; r < s->n_aps; r++) {
        const trk_ap_t *ar = &s->aps[r];
        double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
        float lo = INFINITY, hi = -INFINITY;
        uint32_t k = 0;
        trk_n2n_fit_t *f = &fits[r];
        memset(f, 0, sizeof *f);
        f->rmse_db = NAN;
        for (t = 0; t < s->n_aps; t++) {
            const pair_acc_t *p = &n->acc[(size_t)r * s->n_aps + t];
            const trk_ap_t *at = &s->aps[t];
            float model, x, e;
            trk_status_t st;
            if (t == r || p->n < cfg->min_reports)
                continue;
            st = trk_site_model_rss(s, r, at->x, at->y, at->z, at->floor, &model);
            if (st != TRK_OK)
                return st;
            e = p->sum / (float)p->n - model;
            /* x = -10 log10(d / d0): e = offset + dgamma * x */
            x = -10.0f * prv_log_dist(s, at->x - ar->x, at->y - ar->y, prv_ap_z(s, at) - prv_ap_z(s, ar));
            sx += x;
            sy += e;
            sxx += (double)x * x;
            sxy += (double)x * e;
            syy += (double)e * e;
            if (x < lo)
                lo = x;
            if (x > hi)
                hi = x;
            k++;
        }
        f->n_nodes = k;
        if (k < cfg->min_nodes)
            continue;
        {
            double mx = sx / k, my = sy / k, vxx = sxx / k - mx * mx, vxy = sxy / k - mx * my;
            double a = my, b = 0.0, res;
            /* The spread is in units of 10 log10 d. */
            if (k >= cfg->min_slope_nodes && (hi - lo) >= 10.0f * cfg->min_log_spread && vxx > 0.0) {
                b = prv_clampf((float)(vxy / vxx), cfg->max_dgamma);
                a = my - b * mx;
                f->slope = 1;
            }
            /* Residual of e - (a + b x) over the nodes, from the sums. */
            res = syy / k - 2.0 * a * my - 2.0 * b * (sxy / k) + a * a + 2.0 * a * b * mx + b * b * (sxx / k);
            f->rmse_db = (float)sqrt(res > 0.0 ? res : 0.0);
            f->offset_db = prv_clampf((float)a, cfg->max_offset_db);
            f->dgamma = (float)b;
            f->fitted = 1;
            done++;
        }
    }
    if (n_fitted)
        *n_fitted = done;
    return TRK_OK;
}

trk_status_t trk_n2n_room_offsets(const trk_n2n_t *n, const trk_n2n_cfg_t *cfg, float *room_off,
                                  uint32_t *n_set)
{
    /* Room of each node and, per receiver, nodes counted per room: fixed tables (1.5 KiB of
     * stack at the maxima, once per fit). */
    uint16_t node_room[TRK_MAX_APS], cnt[TRK_MAX_ROOMS];
    const trk_site_t *s;
    uint32_t r, t, set = 0;
    if (!n || !cfg || !room_off || !prv_cfg_ok(cfg))
        return TRK_E_ARG;
    s = n->site;
    if (!s->plan)
        return TRK_E_ARG;
    for (t = 0; t < s->n_aps; t++) {
        const trk_ap_t *at = &s->aps[t];
        uint32_t c = trk_site_cell_at(s, at->floor, at->x, at->y);
        node_room[t] = c == TRK_CELL_NONE ? TRK_ROOM_NONE : s->cells[c].room;
    }
    for (r = 0; r < s->n_aps; r++) {
        uint32_t k;
        for (k = 0; k < s->n_rooms; k++) {
            room_off[(size_t)k * s->n_aps + r] = 0.0f;
            cnt[k] = 0;
        }
        for (t = 0; t < s->n_aps; t++) {
            const pair_acc_t *p = &n->acc[(size_t)r * s->n_aps + t];
            const trk_ap_t *at = &s->aps[t];
            float model;
            trk_status_t st;
            if (t == r || p->n < cfg->min_reports || node_room[t] >= s->n_rooms)
                continue;
            st = trk_site_model_rss(s, r, at->x, at->y, at->z, at->floor, &model);
            if (st != TRK_OK)
                return st;
            room_off[(size_t)node_room[t] * s->n_aps + r] += p->sum / (float)p->n - model;
            cnt[node_room[t]]++;
        }
        for (k = 0; k < s->n_rooms; k++) {
            float *o = &room_off[(size_t)k * s->n_aps + r];
            if (cnt[k]) {
                *o = prv_clampf(*o / (float)cnt[k], cfg->max_offset_db);
                set++;
            } else {
                *o = NAN;
            }
        }
    }
    if (n_set)
        *n_set = set;
    return TRK_OK;
}

trk_status_t trk_n2n_apply(const trk_site_t *site, const trk_n2n_fit_t *fits, const float *room_off,
                           int16_t *rss)
{
    uint32_t c, a;
    if (!site || !fits || !rss || !site->rss || rss == site->rss || !site->plan || !site->floors)
        return TRK_E_ARG;
    for (a = 0; a < site->n_aps; a++)
        if (!isfinite(fits[a].offset_db) || !isfinite(fits[a].dgamma))
            return TRK_E_ARG;
    for (c = 0; c < site->n_cells; c++) {
        const trk_cell_t *cl = &site->cells[c];
        float cz =
            site->plan->radio.rx_height_m + (cl->floor < site->n_floors ? site->floors[cl->floor].z_m : 0.0f);
        for (a = 0; a < site->n_aps; a++) {
            size_t i = (size_t)c * site->n_aps + a;
            int16_t v = site->rss[i];
            const trk_ap_t *ap = &site->aps[a];
            float ro =
                room_off && cl->room < site->n_rooms ? room_off[(size_t)cl->room * site->n_aps + a] : NAN;
            if (v != TRK_RSS_NONE && (fits[a].fitted || !isnan(ro))) {
                float corr = !isnan(ro)
                                 ? ro
                                 : fits[a].offset_db - 10.0f * fits[a].dgamma *
                                                           prv_log_dist(site, cl->x - ap->x, cl->y - ap->y,
                                                                        cz - prv_ap_z(site, ap));
                float w = floorf((float)v + corr * TRK_RSS_SCALE + 0.5f);
                if (w > (float)INT16_MAX)
                    w = (float)INT16_MAX;
                if (w < (float)(INT16_MIN + 1))
                    w = (float)(INT16_MIN + 1);
                v = (int16_t)w;
            }
            rss[i] = v;
        }
    }
    return TRK_OK;
}
