/* Argument contracts of the learning API (trk/learn.h, trk/n2n.h, trk/devcal.h,
 * trk/calib.h): every NULL, invalid setting and boundary value returns its documented status
 * and leaves the object usable; plus the edge behaviours the success tests do not reach
 * (histogram merge and saturation, devcal with a receiver floor, clamped n2n offsets). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "learn_fixture.h"
#include "trk/calib.h"
#include "trk/devcal.h"
#include "trk/learn.h"
#include "trk/n2n.h"

static lf_site_t g_site;

/* The site's own map as a writable pointer: the functions must refuse to write in place. */
static int16_t *map_alias(const trk_site_t *s)
{
    int16_t *p;
    memcpy(&p, &s->rss, sizeof p);
    return p;
}

static int setup(void **state)
{
    (void)state;
    return lf_site_build(&g_site);
}

static int teardown(void **state)
{
    (void)state;
    lf_site_free(&g_site);
    return 0;
}

static void test_hist_args(void **state)
{
    trk_hist_t a, b;
    trk_meas_t m;
    uint32_t added = 7;
    float q;
    (void)state;
    trk_hist_clear(&a);
    trk_hist_clear(NULL); /* no-op */
    trk_hist_clear(&b);
    assert_int_equal(trk_hist_add(NULL, -50.0f), TRK_E_ARG);
    assert_int_equal(trk_hist_add(&a, INFINITY), TRK_E_ARG);
    assert_int_equal(trk_hist_add(&a, -50.0f), TRK_OK);
    assert_int_equal(trk_hist_add(&b, -70.0f), TRK_OK);
    assert_int_equal(trk_hist_merge(NULL, &b), TRK_E_ARG);
    assert_int_equal(trk_hist_merge(&a, NULL), TRK_E_ARG);
    assert_int_equal(trk_hist_merge(&a, &b), TRK_OK);
    assert_int_equal(a.n, 2);
    assert_int_equal(a.count[-70 - TRK_HIST_MIN_DBM], 1);
    assert_int_equal(trk_hist_quantile(NULL, 0.5f, &q), TRK_E_ARG);
    assert_int_equal(trk_hist_quantile(&a, 0.5f, NULL), TRK_E_ARG);
    assert_int_equal(trk_hist_quantile(&a, -0.1f, &q), TRK_E_ARG);
    assert_int_equal(trk_hist_quantile(&a, NAN, &q), TRK_E_ARG);
    assert_int_equal(trk_hist_quantile(&a, 0.0f, &q), TRK_OK);
    /* A full counter refuses more rather than wrapping; so does a merge past it. */
    a.n = UINT32_MAX;
    assert_int_equal(trk_hist_add(&a, -50.0f), TRK_E_RANGE);
    assert_int_equal(trk_hist_merge(&a, &b), TRK_E_RANGE);
    trk_hist_clear(&a);
    trk_meas_clear(&m, 1, 0.0);
    assert_int_equal(trk_hist_add_meas(NULL, &g_site.store.site, &m, 0, 0, &added), TRK_E_ARG);
    assert_int_equal(trk_hist_add_meas(&a, NULL, &m, 0, 0, &added), TRK_E_ARG);
    assert_int_equal(trk_hist_add_meas(&a, &g_site.store.site, NULL, 0, 0, &added), TRK_E_ARG);
    assert_int_equal(trk_hist_add_meas(&a, &g_site.store.site, &m, 0, 0, &added), TRK_E_ARG);
    assert_int_equal(trk_hist_from_map(NULL, 0, -100.0f, &a), TRK_E_ARG);
    assert_int_equal(trk_hist_from_map(&g_site.store.site, 0, -100.0f, NULL), TRK_E_ARG);
    assert_int_equal(trk_hist_from_map(&g_site.store.site, 0, NAN, &a), TRK_E_ARG);
}

static void test_calib_args(void **state)
{
    trk_hist_t ref, meas;
    trk_calib_t c;
    trk_meas_t m;
    uint32_t i;
    (void)state;
    trk_hist_clear(&ref);
    trk_hist_clear(&meas);
    assert_int_equal(trk_calib_shift(NULL, &meas, 1, &c), TRK_E_ARG);
    assert_int_equal(trk_calib_shift(&ref, NULL, 1, &c), TRK_E_ARG);
    assert_int_equal(trk_calib_shift(&ref, &meas, 1, NULL), TRK_E_ARG);
    assert_int_equal(trk_calib_linear(&ref, &meas, 1, NULL), TRK_E_ARG);
    /* Empty histograms, or fewer readings than min_count: no calibration. */
    assert_int_equal(trk_calib_shift(&ref, &meas, 1, &c), TRK_E_EMPTY);
    for (i = 0; i < 50; i++) {
        assert_int_equal(trk_hist_add(&ref, -60.0f - (float)(i % 20)), TRK_OK);
        assert_int_equal(trk_hist_add(&meas, -70.0f), TRK_OK);
    }
    assert_int_equal(trk_calib_shift(&ref, &meas, 51, &c), TRK_E_EMPTY);
    assert_int_equal(trk_calib_shift(&ref, &meas, 50, &c), TRK_OK);
    /* A measured histogram within 1 dB has no spread to fit a slope to: the linear fit
     * falls back to the shift (slope 1, the same offset). */
    {
        trk_calib_t shift;
        assert_int_equal(trk_calib_shift(&ref, &meas, 50, &shift), TRK_OK);
        assert_int_equal(trk_calib_linear(&ref, &meas, 50, &c), TRK_OK);
        assert_true(c.a == 1.0f);
        assert_true(c.b == shift.b);
    }
    c.a = 1.0f;
    c.b = 2000.0f;
    trk_meas_clear(&m, 1, 0.0);
    m.n_tags = 1;
    m.tags[0].n_aps = 2;
    m.tags[0].ap[0].ap_id = 1;
    m.tags[0].ap[0].rss_dbm = -50.0f;
    m.tags[0].ap[1].ap_id = 2;
    m.tags[0].ap[1].rss_dbm = -90.0f;
    assert_int_equal(trk_calib_apply(NULL, &m, 0), TRK_E_ARG);
    assert_int_equal(trk_calib_apply(&c, NULL, 0), TRK_E_ARG);
    assert_int_equal(trk_calib_apply(&c, &m, 1), TRK_E_ARG);
    /* The corrected readings stay valid measurements: clamped to +-TRK_MEAS_MAX_ABS_DBM. */
    assert_int_equal(trk_calib_apply(&c, &m, 0), TRK_OK);
    assert_true(m.tags[0].ap[0].rss_dbm == TRK_MEAS_MAX_ABS_DBM);
    c.b = -3000.0f;
    assert_int_equal(trk_calib_apply(&c, &m, 0), TRK_OK);
    assert_true(m.tags[0].ap[1].rss_dbm == -TRK_MEAS_MAX_ABS_DBM);
    c.a = NAN;
    assert_int_equal(trk_calib_apply(&c, &m, 0), TRK_E_ARG);
}

typedef void (*devcal_mut)(trk_devcal_cfg_t *c);
#define DMUT(id, body)                                                                                       \
    static void dm_##id(trk_devcal_cfg_t *c)                                                                 \
    {                                                                                                        \
        body;                                                                                                \
    }
DMUT(min_nan, c->min_db = NAN)
DMUT(max_inf, c->max_db = INFINITY)
DMUT(max_le_min, c->max_db = c->min_db)
DMUT(step0, c->step_db = 0.0f)
DMUT(sigma0, c->sigma_db = 0.0f)
DMUT(sigma_inf, c->sigma_db = INFINITY)
DMUT(clip_neg, c->clip_db = -1.0f)
DMUT(clip_inf, c->clip_db = INFINITY)
DMUT(missing_nan, c->missing_rss_dbm = NAN)
DMUT(pairs1, c->min_pairs = 1)
DMUT(floor_nan, c->floor_dbm = NAN)
DMUT(forget0, c->forget = 0.0f)
DMUT(forget_big, c->forget = 1.01f)

static void test_devcal_args(void **state)
{
    static const devcal_mut bad[] = {dm_min_nan,   dm_max_inf,  dm_max_le_min, dm_step0,       dm_sigma0,
                                     dm_sigma_inf, dm_clip_neg, dm_clip_inf,   dm_missing_nan, dm_pairs1,
                                     dm_floor_nan, dm_forget0,  dm_forget_big};
    trk_devcal_cfg_t cfg;
    trk_devcal_t d;
    trk_devcal_est_t e;
    trk_meas_t m;
    size_t i;
    uint8_t used = 9;
    (void)state;
    trk_devcal_cfg_default(NULL); /* no-op */
    trk_devcal_reset(NULL);       /* no-op */
    for (i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
        trk_devcal_cfg_default(&cfg);
        bad[i](&cfg);
        if (trk_devcal_init(&d, &cfg) != TRK_E_ARG) {
            fail_msg("devcal setting %zu accepted", i);
        }
    }
    trk_devcal_cfg_default(&cfg);
    assert_int_equal(trk_devcal_init(NULL, &cfg), TRK_E_ARG);
    assert_int_equal(trk_devcal_init(&d, NULL), TRK_E_ARG);
    cfg.step_db = 0.001f; /* more candidates than TRK_DEVCAL_MAX_CAND */
    assert_int_equal(trk_devcal_init(&d, &cfg), TRK_E_RANGE);
    trk_devcal_cfg_default(&cfg);
    assert_int_equal(trk_devcal_init(&d, &cfg), TRK_OK);
    assert_int_equal(trk_devcal_get(&d, &e), TRK_E_EMPTY);
    assert_int_equal(trk_devcal_get(NULL, &e), TRK_E_ARG);
    assert_int_equal(trk_devcal_get(&d, NULL), TRK_E_ARG);
    assert_int_equal(trk_devcal_prior(NULL, 0.0f, 1.0f), TRK_E_ARG);
    assert_int_equal(trk_devcal_prior(&d, NAN, 1.0f), TRK_E_ARG);
    assert_int_equal(trk_devcal_prior(&d, 0.0f, INFINITY), TRK_E_ARG);
    assert_int_equal(trk_devcal_prior(&d, 0.0f, 0.0f), TRK_E_ARG);
    /* A prior alone is an estimate: its centre and spread. */
    assert_int_equal(trk_devcal_prior(&d, 5.0f, 2.0f), TRK_OK);
    assert_int_equal(trk_devcal_get(&d, &e), TRK_OK);
    assert_true(fabsf(e.offset_db - 5.0f) < 1e-3f);
    assert_true(fabsf(e.spread_db - 2.0f) < 1e-2f);
    assert_int_equal(e.at_edge, 0);
    /* A prior outside the grid puts the minimum on its edge, with no curvature there. */
    assert_int_equal(trk_devcal_prior(&d, 100.0f, 2.0f), TRK_OK);
    assert_int_equal(trk_devcal_get(&d, &e), TRK_OK);
    assert_int_equal(e.at_edge, 1);
    assert_true(e.offset_db == cfg.max_db);
    assert_true(isinf(e.spread_db));
    trk_meas_clear(&m, 1, 0.0);
    assert_int_equal(trk_devcal_add(NULL, &g_site.store.site, &m, 0, &used), TRK_E_ARG);
    assert_int_equal(trk_devcal_add(&d, NULL, &m, 0, &used), TRK_E_ARG);
    assert_int_equal(trk_devcal_add(&d, &g_site.store.site, NULL, 0, &used), TRK_E_ARG);
    assert_int_equal(trk_devcal_add(&d, &g_site.store.site, &m, 0, &used), TRK_E_ARG);
    m.n_tags = 1;
    m.tags[0].n_aps = TRK_MAX_MEAS_APS + 1;
    assert_int_equal(trk_devcal_add(&d, &g_site.store.site, &m, 0, &used), TRK_E_ARG);
    m.tags[0].n_aps = 1;
    m.tags[0].ap[0].ap_id = g_site.store.site.aps[0].id;
    m.tags[0].ap[0].rss_dbm = NAN;
    assert_int_equal(trk_devcal_add(&d, &g_site.store.site, &m, 0, &used), TRK_E_ARG);
    /* One known AP is below min_pairs: skipped and counted, used says so. */
    m.tags[0].ap[0].rss_dbm = -60.0f;
    assert_int_equal(trk_devcal_add(&d, &g_site.store.site, &m, 0, &used), TRK_OK);
    assert_int_equal(used, 0);
    assert_int_equal(d.n_skipped, 1);
}

/* With a receiver floor (readings below it are never reported), the map values under the
 * floor count as the floor: a window recorded with a planted offset still finds it. */
static void test_devcal_floor(void **state)
{
    const trk_site_t *s = &g_site.store.site;
    trk_devcal_cfg_t cfg;
    trk_devcal_t d;
    trk_devcal_est_t e;
    trk_meas_t m;
    uint32_t cells[40], n, w, a;
    trk_meas_t *walk = calloc(40, sizeof(trk_meas_t));
    uint8_t used;
    (void)state;
    assert_non_null(walk);
    n = lf_walk(s, 1, 0.0f, walk, cells, 40);
    assert_true(n > 10);
    trk_devcal_cfg_default(&cfg);
    cfg.floor_dbm = -95.0f;
    cfg.n_strongest = 4;
    cfg.min_db = -10.0f;
    cfg.max_db = 10.0f;
    assert_int_equal(trk_devcal_init(&d, &cfg), TRK_OK);
    for (w = 0; w < n; w++) {
        m = walk[w];
        for (a = 0; a < m.tags[0].n_aps; a++) {
            m.tags[0].ap[a].rss_dbm -= 6.0f;
        }
        assert_int_equal(trk_devcal_add(&d, s, &m, 0, &used), TRK_OK);
        assert_int_equal(used, 1);
    }
    assert_int_equal(trk_devcal_get(&d, &e), TRK_OK);
    assert_int_equal(e.n_windows, n);
    /* The planted room offsets are within +-3 dB: the device offset is near +6. */
    assert_true(fabsf(e.offset_db - 6.0f) < 3.0f);
    free(walk);
}

static void test_n2n_args(void **state)
{
    const trk_site_t *s = &g_site.store.site;
    trk_site_t empty;
    trk_n2n_cfg_t cfg, bad;
    trk_n2n_fit_t fits[LF_APS];
    float room_off[LF_ROOMS * LF_APS];
    int16_t *rss;
    uint64_t *buf;
    trk_n2n_t *n;
    size_t bytes;
    uint32_t k, nf;
    (void)state;
    trk_n2n_cfg_default(NULL);
    trk_n2n_cfg_default(&cfg);
    assert_int_equal(trk_n2n_size(NULL, &bytes), TRK_E_ARG);
    assert_int_equal(trk_n2n_size(s, NULL), TRK_E_ARG);
    assert_int_equal(trk_n2n_size(s, &bytes), TRK_OK);
    buf = malloc(bytes + 8);
    assert_non_null(buf);
    assert_int_equal(trk_n2n_init(NULL, bytes, s, &n), TRK_E_ARG);
    assert_int_equal(trk_n2n_init(buf, bytes, NULL, &n), TRK_E_ARG);
    assert_int_equal(trk_n2n_init(buf, bytes, s, NULL), TRK_E_ARG);
    assert_int_equal(trk_n2n_init((char *)buf + 1, bytes, s, &n), TRK_E_ARG);
    memset(&empty, 0, sizeof(empty));
    assert_int_equal(trk_n2n_init(buf, bytes, &empty, &n), TRK_E_ARG);
    assert_int_equal(trk_n2n_init(buf, bytes - 1, s, &n), TRK_E_NOMEM);
    assert_int_equal(trk_n2n_init(buf, bytes, s, &n), TRK_OK);
    assert_int_equal(trk_n2n_count(NULL), 0);
    assert_int_equal(trk_n2n_add(NULL, 1, 2, -50.0f), TRK_E_ARG);
    assert_int_equal(trk_n2n_add(n, s->aps[0].id, s->aps[1].id, NAN), TRK_E_ARG);
    assert_int_equal(trk_n2n_add(n, s->aps[0].id, s->aps[0].id, -50.0f), TRK_E_NOTFOUND);
    assert_int_equal(trk_n2n_add(n, 999999, s->aps[0].id, -50.0f), TRK_E_NOTFOUND);
    assert_int_equal(trk_n2n_add(n, s->aps[0].id, 999999, -50.0f), TRK_E_NOTFOUND);
    assert_int_equal(trk_n2n_count(n), 0);
    bad = cfg;
    bad.min_slope_nodes = 2;
    assert_int_equal(trk_n2n_fit(n, &bad, fits, &nf), TRK_E_ARG);
    bad = cfg;
    bad.max_offset_db = 0.0f;
    assert_int_equal(trk_n2n_fit(n, &bad, fits, &nf), TRK_E_ARG);
    bad = cfg;
    bad.min_log_spread = -1.0f;
    assert_int_equal(trk_n2n_room_offsets(n, &bad, room_off, &nf), TRK_E_ARG);
    bad = cfg;
    bad.max_dgamma = NAN;
    assert_int_equal(trk_n2n_room_offsets(n, &bad, room_off, &nf), TRK_E_ARG);
    assert_int_equal(trk_n2n_fit(NULL, &cfg, fits, &nf), TRK_E_ARG);
    assert_int_equal(trk_n2n_fit(n, NULL, fits, &nf), TRK_E_ARG);
    assert_int_equal(trk_n2n_fit(n, &cfg, NULL, &nf), TRK_E_ARG);
    assert_int_equal(trk_n2n_room_offsets(NULL, &cfg, room_off, &nf), TRK_E_ARG);
    assert_int_equal(trk_n2n_room_offsets(n, &cfg, NULL, &nf), TRK_E_ARG);
    /* Every AP heard by every other 10 dB louder than the map says: clamped to 4 dB. */
    for (k = 0; k < s->n_aps * s->n_aps; k++) {
        uint32_t r = k / s->n_aps, t = k % s->n_aps, c;
        int i;
        if (r == t) {
            continue;
        }
        c = trk_site_cell_at(s, s->aps[t].floor, s->aps[t].x, s->aps[t].y);
        for (i = 0; i < 3; i++) {
            float v = c == TRK_CELL_NONE ? -60.0f : trk_site_rss_raw(s, c, (uint16_t)r) / 100.0f;
            assert_int_equal(trk_n2n_add(n, s->aps[r].id, s->aps[t].id, v + 10.0f), TRK_OK);
        }
    }
    cfg.max_offset_db = 4.0f;
    assert_int_equal(trk_n2n_fit(n, &cfg, fits, &nf), TRK_OK);
    assert_int_equal(nf, s->n_aps);
    for (k = 0; k < s->n_aps; k++) {
        assert_int_equal(fits[k].fitted, 1);
        assert_true(fabsf(fits[k].offset_db) <= 4.0f + 1e-4f);
    }
    rss = malloc((size_t)s->n_cells * s->n_aps * sizeof(int16_t));
    assert_non_null(rss);
    assert_int_equal(trk_n2n_apply(NULL, fits, NULL, rss), TRK_E_ARG);
    assert_int_equal(trk_n2n_apply(s, NULL, NULL, rss), TRK_E_ARG);
    assert_int_equal(trk_n2n_apply(s, fits, NULL, NULL), TRK_E_ARG);
    assert_int_equal(trk_n2n_apply(s, fits, NULL, map_alias(s)), TRK_E_ARG);
    fits[0].offset_db = NAN;
    assert_int_equal(trk_n2n_apply(s, fits, NULL, rss), TRK_E_ARG);
    fits[0].offset_db = 0.0f;
    assert_int_equal(trk_n2n_apply(s, fits, NULL, rss), TRK_OK);
    free(rss);
    free(buf);
}

/* Room residuals from node-to-node readings 3 dB above the model (50 dB above: clamped to
 * max_offset_db), applied to the map where set and nowhere else. */
static void test_n2n_room_offsets(void **state)
{
    const trk_site_t *s = &g_site.store.site;
    trk_n2n_cfg_t cfg;
    trk_n2n_fit_t fits[LF_APS];
    float room_off[LF_ROOMS * LF_APS];
    int16_t *rss;
    uint64_t *buf;
    trk_n2n_t *n;
    size_t bytes;
    uint32_t r, t, k, c, n_set = 0, changed = 0;
    int pass;
    (void)state;
    trk_n2n_cfg_default(&cfg);
    assert_int_equal(trk_n2n_size(s, &bytes), TRK_OK);
    buf = malloc(bytes);
    rss = malloc((size_t)s->n_cells * s->n_aps * sizeof(int16_t));
    assert_non_null(buf);
    assert_non_null(rss);
    for (pass = 0; pass < 2; pass++) {
        float extra = pass == 0 ? 3.0f : 50.0f;
        assert_int_equal(trk_n2n_init(buf, bytes, s, &n), TRK_OK);
        for (r = 0; r < s->n_aps; r++) {
            for (t = 0; t < s->n_aps; t++) {
                float model;
                if (r == t) {
                    continue;
                }
                assert_int_equal(
                    trk_site_model_rss(s, r, s->aps[t].x, s->aps[t].y, s->aps[t].z, s->aps[t].floor, &model),
                    TRK_OK);
                for (k = 0; k < cfg.min_reports; k++) {
                    assert_int_equal(trk_n2n_add(n, s->aps[r].id, s->aps[t].id, model + extra), TRK_OK);
                }
            }
        }
        cfg.max_offset_db = 30.0f;
        assert_int_equal(trk_n2n_room_offsets(n, &cfg, room_off, &n_set), TRK_OK);
        assert_true(n_set > 0);
        for (k = 0; k < LF_ROOMS * LF_APS; k++) {
            float want = extra > cfg.max_offset_db ? cfg.max_offset_db : extra;
            assert_true(isnan(room_off[k]) || fabsf(room_off[k] - want) < 1e-3f);
        }
        assert_int_equal(trk_n2n_room_offsets(n, &cfg, room_off, NULL), TRK_OK);
    }
    /* No AP fitted: only the (room, AP) pairs with a residual move, by 30 dB (clamped). */
    memset(fits, 0, sizeof(fits));
    assert_int_equal(trk_n2n_apply(s, fits, room_off, rss), TRK_OK);
    for (c = 0; c < s->n_cells; c++) {
        for (k = 0; k < s->n_aps; k++) {
            int16_t v = s->rss[(size_t)c * s->n_aps + k], w = rss[(size_t)c * s->n_aps + k];
            uint16_t room = s->cells[c].room;
            float ro = room < s->n_rooms ? room_off[(size_t)room * s->n_aps + k] : NAN;
            if (v == TRK_RSS_NONE || isnan(ro)) {
                assert_int_equal(w, v);
            } else {
                assert_int_equal(w, v + 3000);
                changed++;
            }
        }
    }
    assert_true(changed > 0);
    free(rss);
    free(buf);
}

/* A site without its plan, floors, map or APs is refused by every n2n call that needs
 * them; fits beyond the int16 centi-dBm range saturate the corrected map. */
static void test_n2n_site_parts(void **state)
{
    const trk_site_t *s = &g_site.store.site;
    trk_site_t part;
    trk_n2n_cfg_t cfg;
    trk_n2n_fit_t fits[LF_APS];
    float room_off[LF_ROOMS * LF_APS];
    uint64_t *buf;
    int16_t *rss;
    trk_n2n_t *n;
    size_t bytes;
    uint32_t k, nf;
    (void)state;
    trk_n2n_cfg_default(&cfg);
    assert_int_equal(trk_n2n_size(s, &bytes), TRK_OK);
    buf = malloc(bytes);
    rss = malloc((size_t)s->n_cells * s->n_aps * sizeof(int16_t));
    assert_non_null(buf);
    assert_non_null(rss);
    part = *s;
    part.aps = NULL;
    assert_int_equal(trk_n2n_init(buf, bytes, &part, &n), TRK_E_ARG);
    part = *s;
    part.plan = NULL;
    assert_int_equal(trk_n2n_init(buf, bytes, &part, &n), TRK_OK);
    assert_int_equal(trk_n2n_fit(n, &cfg, fits, &nf), TRK_E_ARG);
    assert_int_equal(trk_n2n_room_offsets(n, &cfg, room_off, &nf), TRK_E_ARG);
    cfg.max_dgamma = -1.0f;
    assert_int_equal(trk_n2n_fit(n, &cfg, fits, &nf), TRK_E_ARG);
    trk_n2n_cfg_default(&cfg);
    memset(fits, 0, sizeof(fits));
    assert_int_equal(trk_n2n_apply(&part, fits, NULL, rss), TRK_E_ARG);
    part = *s;
    part.floors = NULL;
    assert_int_equal(trk_n2n_apply(&part, fits, NULL, rss), TRK_E_ARG);
    part = *s;
    part.rss = NULL;
    assert_int_equal(trk_n2n_apply(&part, fits, NULL, rss), TRK_E_ARG);
    fits[1].dgamma = INFINITY;
    assert_int_equal(trk_n2n_apply(s, fits, NULL, rss), TRK_E_ARG);
    /* +-1000 dB fits (no slope): every known value saturates. */
    memset(fits, 0, sizeof(fits));
    for (k = 0; k < s->n_aps; k++) {
        fits[k].fitted = 1;
        fits[k].offset_db = k % 2 ? 1000.0f : -1000.0f;
    }
    assert_int_equal(trk_n2n_apply(s, fits, NULL, rss), TRK_OK);
    for (k = 0; k < s->n_cells * s->n_aps; k++) {
        if (s->rss[k] != TRK_RSS_NONE) {
            assert_int_equal(rss[k], (k % s->n_aps) % 2 ? INT16_MAX : INT16_MIN + 1);
        }
    }
    free(rss);
    free(buf);
}

/* A site lacking a part each learning call reads: refused, not read. */
static void test_site_parts(void **state)
{
    const trk_site_t *s = &g_site.store.site;
    trk_site_t part;
    trk_hist_t h;
    trk_devcal_cfg_t dc;
    trk_devcal_t d;
    trk_meas_t m;
    trk_learn_cfg_t cfg;
    size_t bytes;
    uint64_t *ws;
    uint16_t *zones = malloc(s->n_cells * sizeof(uint16_t));
    float off[LF_ROOMS * LF_APS];
    int16_t *rss = malloc((size_t)s->n_cells * s->n_aps * sizeof(int16_t));
    uint32_t nz;
    uint8_t used;
    (void)state;
    assert_non_null(zones);
    assert_non_null(rss);
    memset(off, 0, sizeof(off));
    part = *s;
    part.rss = NULL;
    assert_int_equal(trk_hist_from_map(&part, 0, -100.0f, &h), TRK_E_ARG);
    assert_int_equal(trk_learn_apply(&part, off, rss), TRK_E_ARG);
    assert_int_equal(trk_learn_apply_zones(&part, NULL, 0, off, rss), TRK_E_ARG);
    trk_devcal_cfg_default(&dc);
    assert_int_equal(trk_devcal_init(&d, &dc), TRK_OK);
    trk_meas_clear(&m, 1, 0.0);
    m.n_tags = 1;
    assert_int_equal(trk_devcal_add(&d, &part, &m, 0, &used), TRK_E_ARG);
    trk_learn_cfg_default(&cfg);
    assert_int_equal(trk_learn_ws_size(s, &cfg, &bytes), TRK_OK);
    ws = malloc(bytes);
    assert_non_null(ws);
    assert_int_equal(trk_learn_run(&part, &cfg, NULL, 0, ws, bytes, off, rss, NULL), TRK_E_ARG);
    part = *s;
    part.n_cells = 0;
    assert_int_equal(trk_devcal_add(&d, &part, &m, 0, &used), TRK_E_ARG);
    part = *s;
    part.cells = NULL;
    assert_int_equal(trk_learn_zones(&part, 3.0f, zones, &nz), TRK_E_ARG);
    part = *s;
    part.floors = NULL;
    assert_int_equal(trk_learn_zones(&part, 3.0f, zones, &nz), TRK_E_ARG);
    part = *s;
    part.n_floors = 0;
    assert_int_equal(trk_learn_zones(&part, 3.0f, zones, &nz), TRK_E_ARG);
    assert_int_equal(trk_learn_apply_zones(s, NULL, 0, off, map_alias(s)), TRK_E_ARG);
    /* Histograms of a tag slot beyond the measurement, and beyond TRK_MAX_TAGS. */
    trk_hist_clear(&h);
    assert_int_equal(trk_hist_add_meas(&h, s, &m, 1, 0, NULL), TRK_E_ARG);
    assert_int_equal(trk_hist_add_meas(&h, s, &m, TRK_MAX_TAGS, 0, NULL), TRK_E_ARG);
    free(ws);
    free(rss);
    free(zones);
}

/* Learning on the fixture's walk with every reading used (n_strongest 0), a reading from an
 * AP the site does not know in each measurement (ignored), and offsets clamped to
 * max_abs_db 0.5 dB; then a walk with an invalid measurement fails with the tracker's
 * status. */
static void test_learn_run_variants(void **state)
{
    const trk_site_t *s = &g_site.store.site;
    trk_learn_cfg_t cfg;
    trk_learn_walk_t walk;
    trk_learn_stats_t st;
    trk_meas_t *m = calloc(400, sizeof(trk_meas_t));
    float off[LF_ROOMS * LF_APS];
    int16_t *rss = malloc((size_t)s->n_cells * s->n_aps * sizeof(int16_t));
    uint64_t *ws;
    size_t bytes;
    uint32_t n, i, k, at_limit = 0;
    (void)state;
    assert_non_null(m);
    assert_non_null(rss);
    n = lf_walk(s, 2, 0.0f, m, NULL, 400);
    assert_true(n > 50);
    for (i = 0; i < n; i++) {
        assert_int_equal(trk_meas_add(&m[i], 0, m[i].tags[0].tag_id, 999999u, -50.0f), TRK_OK);
    }
    trk_learn_cfg_default(&cfg);
    cfg.tracker.n_strongest = 0;
    cfg.max_abs_db = 0.5f;
    cfg.min_samples = 1;
    assert_int_equal(trk_learn_ws_size(s, &cfg, &bytes), TRK_OK);
    ws = malloc(bytes);
    assert_non_null(ws);
    memset(off, 0, sizeof(off));
    walk.meas = m;
    walk.n = n;
    assert_int_equal(trk_learn_run(s, &cfg, &walk, 1, ws, bytes, off, rss, &st), TRK_OK);
    assert_true(st.n_learned > 0);
    for (k = 0; k < LF_ROOMS * LF_APS; k++) {
        assert_true(fabsf(off[k]) <= 0.5f + 1e-6f);
        at_limit += fabsf(off[k]) > 0.5f - 1e-6f;
    }
    assert_true(at_limit > 0); /* planted offsets reach 3 dB: some hit the clamp */
    /* An invalid measurement (more tags than the maximum) stops the pass with its status. */
    m[3].n_tags = TRK_MAX_TAGS + 1;
    memset(off, 0, sizeof(off));
    assert_int_not_equal(trk_learn_run(s, &cfg, &walk, 1, ws, bytes, off, rss, &st), TRK_OK);
    assert_int_not_equal(trk_learn_score(s, &cfg, &walk, 1, ws, bytes, &st), TRK_OK);
    free(ws);
    free(rss);
    free(m);
}

static void test_learn_cfg(void **state)
{
    trk_learn_cfg_t cfg, bad;
    size_t bytes;
    uint16_t zones[1] = {0};
    (void)state;
    trk_learn_cfg_default(NULL);
    trk_learn_cfg_default(&cfg);
    assert_int_equal(trk_learn_cfg_check(&cfg), TRK_OK);
    assert_int_equal(trk_learn_cfg_check(NULL), TRK_E_ARG);
#define BAD(field, value)                                                                                    \
    bad = cfg;                                                                                               \
    bad.field = value;                                                                                       \
    assert_int_equal(trk_learn_cfg_check(&bad), TRK_E_ARG);                                                  \
    assert_int_equal(trk_learn_ws_size(&g_site.store.site, &bad, &bytes), TRK_E_ARG)
    BAD(max_iter, 0);
    BAD(max_iter, TRK_LEARN_MAX_ITER + 1);
    BAD(tol_db, -0.1f);
    BAD(tol_db, INFINITY);
    BAD(min_samples, 0);
    BAD(max_abs_db, 0.0f);
    BAD(max_abs_db, INFINITY);
#undef BAD
    bad = cfg;
    bad.zones = zones;
    bad.n_zones = TRK_MAX_ROOMS + 1;
    assert_int_equal(trk_learn_cfg_check(&bad), TRK_E_ARG);
    assert_int_equal(trk_learn_ws_size(NULL, &cfg, &bytes), TRK_E_ARG);
    assert_int_equal(trk_learn_ws_size(&g_site.store.site, NULL, &bytes), TRK_E_ARG);
    assert_int_equal(trk_learn_ws_size(&g_site.store.site, &cfg, NULL), TRK_E_ARG);
    assert_int_equal(trk_learn_ws_size(&g_site.store.site, &cfg, &bytes), TRK_OK);
    assert_true(bytes > 0);
}

static void test_learn_run_args(void **state)
{
    const trk_site_t *s = &g_site.store.site;
    trk_learn_cfg_t cfg;
    trk_learn_walk_t walk = {NULL, 1};
    trk_learn_stats_t st;
    size_t bytes;
    uint64_t *ws;
    float off[LF_ROOMS * LF_APS];
    int16_t *rss;
    trk_site_t empty;
    (void)state;
    trk_learn_cfg_default(&cfg);
    assert_int_equal(trk_learn_ws_size(s, &cfg, &bytes), TRK_OK);
    ws = malloc(bytes + 16);
    rss = malloc((size_t)s->n_cells * s->n_aps * sizeof(int16_t));
    assert_non_null(ws);
    assert_non_null(rss);
    memset(off, 0, sizeof(off));
    assert_int_equal(trk_learn_run(NULL, &cfg, NULL, 0, ws, bytes, off, rss, &st), TRK_E_ARG);
    assert_int_equal(trk_learn_run(s, NULL, NULL, 0, ws, bytes, off, rss, &st), TRK_E_ARG);
    assert_int_equal(trk_learn_run(s, &cfg, NULL, 1, ws, bytes, off, rss, &st), TRK_E_ARG);
    assert_int_equal(trk_learn_run(s, &cfg, &walk, 1, ws, bytes, off, rss, &st), TRK_E_ARG);
    assert_int_equal(trk_learn_run(s, &cfg, NULL, 0, NULL, bytes, off, rss, &st), TRK_E_ARG);
    assert_int_equal(trk_learn_run(s, &cfg, NULL, 0, (char *)ws + 4, bytes, off, rss, &st), TRK_E_ARG);
    assert_int_equal(trk_learn_run(s, &cfg, NULL, 0, ws, bytes - 1, off, rss, &st), TRK_E_NOMEM);
    assert_int_equal(trk_learn_run(s, &cfg, NULL, 0, ws, bytes, NULL, rss, &st), TRK_E_ARG);
    assert_int_equal(trk_learn_run(s, &cfg, NULL, 0, ws, bytes, off, NULL, &st), TRK_E_ARG);
    memset(&empty, 0, sizeof(empty));
    assert_int_equal(trk_learn_run(&empty, &cfg, NULL, 0, ws, bytes, off, rss, &st), TRK_E_ARG);
    off[3] = NAN;
    assert_int_equal(trk_learn_run(s, &cfg, NULL, 0, ws, bytes, off, rss, &st), TRK_E_ARG);
    off[3] = 0.0f;
    /* No walks: nothing learned, the map is the base map plus the starting offsets. */
    assert_int_equal(trk_learn_run(s, &cfg, NULL, 0, ws, bytes, off, rss, NULL), TRK_OK);
    assert_memory_equal(rss, s->rss, (size_t)s->n_cells * s->n_aps * sizeof(int16_t));
    assert_int_equal(trk_learn_run(s, &cfg, NULL, 0, ws, bytes, off, rss, &st), TRK_OK);
    assert_int_equal(st.n_learned, 0);
    assert_int_equal(trk_learn_score(s, &cfg, NULL, 0, ws, bytes, &st), TRK_E_EMPTY);
    assert_int_equal(trk_learn_score(s, &cfg, NULL, 0, ws, bytes, NULL), TRK_E_ARG);
    assert_int_equal(trk_learn_apply(NULL, off, rss), TRK_E_ARG);
    assert_int_equal(trk_learn_apply(s, NULL, rss), TRK_E_ARG);
    assert_int_equal(trk_learn_apply(s, off, NULL), TRK_E_ARG);
    assert_int_equal(trk_learn_apply(s, off, map_alias(s)), TRK_E_ARG);
    /* Offsets beyond the int16 centi-dBm range saturate instead of wrapping. */
    off[0] = 1000.0f;
    off[1] = -1000.0f;
    assert_int_equal(trk_learn_apply(s, off, rss), TRK_OK);
    free(rss);
    free(ws);
}

static void test_zones_args(void **state)
{
    const trk_site_t *s = &g_site.store.site;
    uint16_t *zones = malloc(s->n_cells * sizeof(uint16_t));
    uint32_t nz = 0;
    (void)state;
    assert_non_null(zones);
    assert_int_equal(trk_learn_zones(NULL, 3.0f, zones, &nz), TRK_E_ARG);
    assert_int_equal(trk_learn_zones(s, 3.0f, NULL, &nz), TRK_E_ARG);
    assert_int_equal(trk_learn_zones(s, 3.0f, zones, NULL), TRK_E_ARG);
    assert_int_equal(trk_learn_zones(s, 0.0f, zones, &nz), TRK_E_ARG);
    assert_int_equal(trk_learn_zones(s, INFINITY, zones, &nz), TRK_E_ARG);
    assert_int_equal(trk_learn_zones(s, 3.0f, zones, &nz), TRK_OK);
    assert_true(nz >= LF_ROOMS);
    free(zones);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hist_args),      cmocka_unit_test(test_calib_args),
        cmocka_unit_test(test_devcal_args),    cmocka_unit_test(test_devcal_floor),
        cmocka_unit_test(test_n2n_args),       cmocka_unit_test(test_n2n_room_offsets),
        cmocka_unit_test(test_n2n_site_parts), cmocka_unit_test(test_site_parts),
        cmocka_unit_test(test_learn_cfg),      cmocka_unit_test(test_learn_run_variants),
        cmocka_unit_test(test_learn_run_args), cmocka_unit_test(test_zones_args),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
