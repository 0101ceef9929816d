/* Argument contracts of the histograms and calibrations (trk/calib.h, trk/devcal.h): every
 * NULL, invalid setting and boundary value returns its documented status and leaves the object
 * usable; plus histogram merge and saturation and devcal with a receiver floor. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "args_fixture.h"
#include "trk/calib.h"
#include "trk/devcal.h"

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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hist_args),
        cmocka_unit_test(test_calib_args),
        cmocka_unit_test(test_devcal_args),
        cmocka_unit_test(test_devcal_floor),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
