/* See body_sim.h. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "body_sim.h"
#include "trk/tracker.h"
#include "../tracker/test_util.h"

#define SIM_PI 3.14159265358979323846

/* Corridor y in [5, 7] along the whole 24 m, four 6 m rooms on each side, 1 m doors. */
static const synth_wall_t k_walls[] = {
    {0, 5, 2, 5},   {3, 5, 8, 5},  {9, 5, 14, 5},   {15, 5, 20, 5},  {21, 5, 24, 5}, {0, 7, 2, 7},
    {3, 7, 8, 7},   {9, 7, 14, 7}, {15, 7, 20, 7},  {21, 7, 24, 7},  {6, 0, 6, 5},   {12, 0, 12, 5},
    {18, 0, 18, 5}, {6, 7, 6, 12}, {12, 7, 12, 12}, {18, 7, 18, 12},
};
static const float k_aps[10][2] = {
    {3, 2.5f}, {9, 2.5f},  {15, 2.5f}, {21, 2.5f}, {3, 9.5f},
    {9, 9.5f}, {15, 9.5f}, {21, 9.5f}, {6, 6},     {18, 6},
};
/* Through every door of the east half, into four rooms and back, with 90 and 180 deg turns. */
static const float k_walk[][2] = {
    {1.0f, 6.0f},  {8.5f, 6.0f},  {8.5f, 2.0f},   {11.0f, 2.0f},  {11.0f, 4.0f}, {8.5f, 4.0f},
    {8.5f, 6.0f},  {14.5f, 6.0f}, {14.5f, 10.5f}, {17.0f, 10.5f}, {17.0f, 8.5f}, {14.5f, 8.5f},
    {14.5f, 6.0f}, {20.5f, 6.0f}, {20.5f, 2.0f},  {23.0f, 2.0f},  {23.0f, 4.0f}, {20.5f, 4.0f},
    {20.5f, 6.0f}, {2.5f, 6.0f},  {2.5f, 10.0f},  {5.0f, 10.0f},
};
#define WALK_N (sizeof(k_walk) / sizeof(k_walk[0]))
static const uint32_t k_tag_ids[SIM_TAGS] = {101, 102, 103};
static const uint32_t k_mounts[SIM_TAGS] = {TRK_MOUNT_CHEST, TRK_MOUNT_BACK, TRK_MOUNT_RIGHT_WRIST};
#define SIM_AP_Z 2.5f
#define SIM_CAL_X 12.5f
#define SIM_CAL_Y 6.5f

static uint16_t room_of(float x, float y)
{
    uint16_t col = (uint16_t)(x < 6 ? 0 : x < 12 ? 1 : x < 18 ? 2 : 3);
    if (y < 5.0f)
        return col;
    if (y > 7.0f)
        return (uint16_t)(4u + col);
    return 8;
}

int sim_build_site(synth_site_t *s)
{
    synth_spec_t sp;
    memset(&sp, 0, sizeof(sp));
    sp.width = 24.0f;
    sp.height = 12.0f;
    sp.pitch = 1.0f;
    sp.step_m = 2.0f;
    sp.dt_s = 1.0f;
    sp.walls = k_walls;
    sp.n_walls = (uint32_t)(sizeof(k_walls) / sizeof(k_walls[0]));
    sp.ap_xy = k_aps;
    sp.n_aps = 10;
    sp.ap_z = SIM_AP_Z;
    sp.wall_loss_db = 5.0f;
    sp.room_of = room_of;
    sp.n_rooms = 9;
    return synth_build(&sp, s);
}

void sim_cfg_default(sim_cfg_t *c)
{
    memset(c, 0, sizeof(*c));
    c->seed = 1;
    c->noise_db = 4.0f;
    c->true_a_max[0] = 20.0f;
    c->true_a_max[1] = 20.0f;
    c->true_a_max[2] = 10.0f;
    c->true_k = 1.5f;
    c->true_m = 1.0f;
    c->tag_mask = 7;
    c->model = TRK_BODY_MODEL_NONE;
    c->calibrate = 0;
    c->comp_db = 6.0f;
    c->exact_heading = 0;
}

/* Position and heading along the walk at time t [s] (1 m/s); returns 0 past the end. */
static int walk_at(double t, float *x, float *y, float *h)
{
    double left = t;
    size_t i;
    for (i = 0; i + 1 < WALK_N; i++) {
        double dx = k_walk[i + 1][0] - k_walk[i][0], dy = k_walk[i + 1][1] - k_walk[i][1];
        double len = sqrt(dx * dx + dy * dy);
        if (left <= len || i + 2 == WALK_N) {
            if (left > len + 1e-9)
                return 0;
            *x = (float)(k_walk[i][0] + dx * left / len);
            *y = (float)(k_walk[i][1] + dy * left / len);
            *h = (float)atan2(dy, dx);
            return 1;
        }
        left -= len;
    }
    return 0;
}

/* The true body gain of tag b at (x, y) facing h, towards AP a. */
static float true_gain(const synth_site_t *s, const sim_cfg_t *c, uint32_t b, float x, float y, float h,
                       uint32_t a)
{
    float normal, height, dx, dy, az, el, sh;
    (void)trk_body_mount_defaults(k_mounts[b], &normal, &height, NULL);
    dx = s->aps[a].x - x;
    dy = s->aps[a].y - y;
    az = atan2f(dy, dx) - (h + normal * (float)(SIM_PI / 180.0));
    el = atan2f(fabsf(s->aps[a].z - height), sqrtf(dx * dx + dy * dy));
    sh = (1.0f - cosf(az)) / 2.0f;
    return -c->true_a_max[b] * powf(sh, c->true_k) * powf(cosf(el), c->true_m);
}

/* The measurement of the worn tags at (x, y) facing h. */
static void measure(const synth_site_t *s, const sim_cfg_t *c, float x, float y, float h, rng_t *r, double t,
                    trk_meas_t *m)
{
    uint32_t b, a, slot = 0;
    trk_meas_clear(m, 7, t);
    for (b = 0; b < SIM_TAGS; b++) {
        if (!(c->tag_mask & (1u << b)))
            continue;
        for (a = 0; a < s->site.n_aps; a++) {
            float v = synth_rss_dbm(s, a, x, y) + true_gain(s, c, b, x, y, h, a) +
                      c->noise_db * (float)rng_gauss(r);
            (void)trk_meas_add(m, slot, k_tag_ids[b], s->aps[a].id, v);
        }
        slot++;
    }
}

/* Sec. 3.6.2.2: the mean over a full turn in place of measured minus radio-map RSS. */
static float calibrate(const synth_site_t *s, const sim_cfg_t *c, uint32_t b, rng_t *r)
{
    uint32_t cell = synth_cell_at(s, SIM_CAL_X, SIM_CAL_Y), a, i;
    double sum = 0.0;
    uint32_t n = 0;
    for (i = 0; i < 72; i++) {
        float h = (float)(2.0 * SIM_PI * i / 72.0);
        for (a = 0; a < s->site.n_aps; a++) {
            float v = synth_rss_dbm(s, a, SIM_CAL_X, SIM_CAL_Y) +
                      true_gain(s, c, b, SIM_CAL_X, SIM_CAL_Y, h, a) + c->noise_db * (float)rng_gauss(r);
            sum += v - (double)s->rss[(size_t)cell * s->site.n_aps + a] / TRK_RSS_SCALE;
            n++;
        }
    }
    return (float)(sum / n);
}

uint32_t sim_walk_meas(const synth_site_t *s, const sim_cfg_t *c, trk_meas_t *m, float (*truth)[3],
                       uint32_t cap)
{
    uint32_t k;
    rng_t rng;
    rng.s = c->seed * 0x9E3779B97F4A7C15ull + 12345u;
    for (k = 0; k < cap; k++) {
        float x, y, h;
        if (!walk_at((double)k, &x, &y, &h))
            break;
        measure(s, c, x, y, h, &rng, (double)k, &m[k]);
        truth[k][0] = x;
        truth[k][1] = y;
        truth[k][2] = h;
    }
    return k;
}

static float dist_to(float x, float y, const float p[2])
{
    return sqrtf((x - p[0]) * (x - p[0]) + (y - p[1]) * (y - p[1]));
}

typedef struct prv_fine {
    void *geom_buf, *fine_buf;
} prv_fine_t;

/* The geometry of the worn tags' heights and the fine grids of their tables, as trackd
 * builds them for a site; the buffers are the caller's to free. */
static int prv_fine(const synth_site_t *s, trk_body_t *body, prv_fine_t *f)
{
    const trk_body_table_t *tabs[SIM_TAGS];
    float h[SIM_TAGS];
    const trk_body_geom_t *g;
    const trk_body_fine_t *fi;
    uint32_t i, j, nh = 0;
    size_t sz;
    for (i = 0; i < body->n_tags; i++) {
        tabs[i] = body->tags[i].table;
        for (j = 0; j < nh && h[j] != body->tags[i].height_m; j++) {
        }
        if (j == nh)
            h[nh++] = body->tags[i].height_m;
    }
    if (body->n_tags == 0 || trk_body_geom_size(&s->site, nh, &sz) != TRK_OK ||
        (f->geom_buf = malloc(sz)) == NULL ||
        trk_body_geom_init(f->geom_buf, sz, &s->site, h, nh, &g) != TRK_OK ||
        trk_body_fine_size(g, body->n_tags, &sz) != TRK_OK || (f->fine_buf = malloc(sz)) == NULL ||
        trk_body_fine_init(f->fine_buf, sz, g, tabs, body->n_tags, &fi) != TRK_OK) {
        free(f->geom_buf);
        free(f->fine_buf);
        f->geom_buf = f->fine_buf = NULL;
        return -1;
    }
    body->geom = g;
    body->fine = fi;
    return 0;
}

int sim_run(const synth_site_t *s, const sim_cfg_t *c, sim_result_t *r)
{
    static trk_body_table_t tables[SIM_TAGS];
    float truth[SIM_MAX_STEPS][2], th[SIM_MAX_STEPS];
    trk_position_t sm[TRK_TRACKER_DEFAULT_LAG + 1u];
    trk_tracker_cfg_t cfg;
    trk_baseline_cfg_t bcfg;
    trk_tracker_t *trk;
    trk_scratch_t *scr;
    trk_body_t body;
    prv_fine_t fine = {NULL, NULL};
    trk_meas_t m;
    size_t tsz, ssz;
    void *tbuf, *sbuf;
    uint32_t b, k, n = 0, i;
    rng_t rng;

    memset(r, 0, sizeof(*r));
    for (k = 0; k < SIM_MAX_STEPS; k++) {
        r->err_basic[k] = r->err_rt[k] = r->err_sm[k] = r->err_heading[k] = NAN;
    }
    rng.s = c->seed * 0x9E3779B97F4A7C15ull + 12345u;
    trk_body_init(&body);
    body.model = c->model;
    body.comp_db = c->comp_db;
    if (c->exact_heading)
        body.heading_src = TRK_BODY_HEADING_EXTERNAL;
    for (b = 0; b < SIM_TAGS; b++) {
        uint32_t idx;
        float a_max;
        if (!(c->tag_mask & (1u << b)))
            continue;
        if (trk_body_add_tag(&body, k_tag_ids[b], k_mounts[b], &idx) != TRK_OK)
            return -1;
        (void)trk_body_mount_defaults(k_mounts[b], NULL, NULL, &a_max);
        if (trk_body_table_parametric(&tables[b], a_max, 1.5f, 1.0f, 72, 19) != TRK_OK ||
            trk_body_table_normalize(&tables[b], c->comp_db) != TRK_OK) {
            return -1;
        }
        body.tags[idx].table = &tables[b];
        if (c->calibrate) {
            body.tags[idx].offset_db = calibrate(s, c, b, &rng);
        }
        r->offset_db[b] = body.tags[idx].offset_db;
    }
    if (c->fine && c->model == TRK_BODY_MODEL_TABLE && prv_fine(s, &body, &fine) != 0)
        return -1;
    trk_tracker_cfg_default(&cfg);
    if (trk_body_install(&body, &cfg) != TRK_OK)
        return -1;
    if (trk_tracker_mem_size(&cfg, &tsz) != TRK_OK || trk_scratch_size(&s->site, &ssz) != TRK_OK)
        return -1;
    tbuf = malloc(tsz);
    sbuf = malloc(ssz);
    if (tbuf == NULL || sbuf == NULL || trk_tracker_init(tbuf, tsz, &cfg, &s->site, &trk) != TRK_OK ||
        trk_scratch_init(sbuf, ssz, &s->site, &scr) != TRK_OK) {
        free(tbuf);
        free(sbuf);
        return -1;
    }
    trk_baseline_cfg_default(&bcfg);
    for (k = 0; k < SIM_MAX_STEPS; k++) {
        float x, y, h;
        trk_update_out_t out;
        trk_fix_t fix;
        if (!walk_at((double)k, &x, &y, &h))
            break;
        truth[k][0] = x;
        truth[k][1] = y;
        th[k] = h;
        measure(s, c, x, y, h, &rng, (double)k, &m);
        if (c->exact_heading)
            (void)trk_body_set_heading(&body, h);
        r->err_heading[k] = isfinite(body.heading) || c->exact_heading
                                ? trk_body_orientation_error_deg(body.heading * 57.2957795f, h * 57.2957795f)
                                : NAN;
        (void)trk_body_prepare(&body, &m);
        memset(&out, 0, sizeof(out));
        out.smoothed = sm;
        out.smoothed_cap = cfg.lag + 1u;
        if (trk_tracker_update(trk, scr, &m, 1.0, &out) != TRK_OK || !out.has_rt)
            break;
        trk_body_observe(&body, &out);
        r->err_rt[k] = dist_to(out.rt.x, out.rt.y, truth[k]);
        for (i = 0; i < out.n_smoothed; i++) {
            uint32_t j = (uint32_t)sm[i].t;
            if (j < SIM_MAX_STEPS)
                r->err_sm[j] = dist_to(sm[i].x, sm[i].y, truth[j]);
        }
        if (trk_baseline_basic(&s->site, &bcfg, &m, &fix) == TRK_OK) {
            r->err_basic[k] = dist_to(fix.x, fix.y, truth[k]);
        }
        n++;
    }
    if (trk_tracker_flush(trk, sm, cfg.lag + 1u, &i) == TRK_OK) {
        uint32_t q;
        for (q = 0; q < i; q++) {
            uint32_t j = (uint32_t)sm[q].t;
            if (j < SIM_MAX_STEPS)
                r->err_sm[j] = dist_to(sm[q].x, sm[q].y, truth[j]);
        }
    }
    (void)th;
    r->n = n;
    free(tbuf);
    free(sbuf);
    free(fine.geom_buf);
    free(fine.fine_buf);
    return n > 0 ? 0 : -1;
}

double sim_mean(const float *v, uint32_t n)
{
    double s = 0.0;
    uint32_t i, c = 0;
    for (i = 0; i < n; i++) {
        if (!isnan(v[i])) {
            s += v[i];
            c++;
        }
    }
    return c ? s / c : NAN;
}

double sim_std(const float *v, uint32_t n)
{
    double mu = sim_mean(v, n), s = 0.0;
    uint32_t i, c = 0;
    for (i = 0; i < n; i++) {
        if (!isnan(v[i])) {
            s += (v[i] - mu) * (v[i] - mu);
            c++;
        }
    }
    return c > 1 ? sqrt(s / (c - 1)) : 0.0;
}

static int cmp_f(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

double sim_pct(const float *v, uint32_t n, double p)
{
    float tmp[SIM_MAX_STEPS];
    uint32_t i, c = 0;
    double pos;
    for (i = 0; i < n && c < SIM_MAX_STEPS; i++) {
        if (!isnan(v[i]))
            tmp[c++] = v[i];
    }
    if (c == 0)
        return NAN;
    qsort(tmp, c, sizeof(float), cmp_f);
    pos = p / 100.0 * (c - 1);
    i = (uint32_t)pos;
    return i + 1 < c ? tmp[i] + (pos - i) * (tmp[i + 1] - tmp[i]) : tmp[c - 1];
}
