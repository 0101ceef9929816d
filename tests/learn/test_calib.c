/* Histogram self-calibration (seed eq. 4.6) and the linear variant (Laoudias et al.). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "trk/calib.h"
#include "learn_fixture.h"

#define WALK_CAP 1000

static void test_hist_quantile(void **state)
{
    trk_hist_t h;
    float q = 0.0f;
    uint32_t i;
    (void)state;
    trk_hist_clear(&h);
    assert_int_equal(trk_hist_quantile(&h, 0.5f, &q), TRK_E_EMPTY);
    /* 100 values on -80 and 100 on -60: the median is the top of the -80 bin. */
    for (i = 0; i < 100; i++) {
        assert_int_equal(trk_hist_add(&h, -80.2f), TRK_OK);
        assert_int_equal(trk_hist_add(&h, -59.6f), TRK_OK);
    }
    assert_int_equal(h.n, 200);
    assert_int_equal(h.count[-80 - TRK_HIST_MIN_DBM], 100);
    assert_int_equal(h.count[-60 - TRK_HIST_MIN_DBM], 100);
    assert_int_equal(trk_hist_quantile(&h, 0.5f, &q), TRK_OK);
    assert_true(fabsf(q - (-79.5f)) < 1e-4f);
    assert_int_equal(trk_hist_quantile(&h, 0.25f, &q), TRK_OK);
    assert_true(fabsf(q - (-80.0f)) < 1e-4f);
    assert_int_equal(trk_hist_quantile(&h, 1.0f, &q), TRK_OK);
    assert_true(fabsf(q - (-59.5f)) < 1e-4f);
    assert_int_equal(trk_hist_quantile(&h, 1.5f, &q), TRK_E_ARG);
    /* Out-of-range values land in the edge bins. */
    assert_int_equal(trk_hist_add(&h, -400.0f), TRK_OK);
    assert_int_equal(trk_hist_add(&h, 99.0f), TRK_OK);
    assert_int_equal(h.count[0], 1);
    assert_int_equal(h.count[TRK_HIST_BINS - 1], 1);
    assert_int_equal(trk_hist_add(&h, NAN), TRK_E_ARG);
}

static void test_hist_from_map_strongest(void **state)
{
    lf_site_t s;
    trk_hist_t all, top1, sens;
    (void)state;
    assert_int_equal(lf_site_build(&s), 0);
    assert_int_equal(trk_hist_from_map(&s.store.site, 0, -300.0f, &all), TRK_OK);
    assert_int_equal(all.n, s.store.site.n_cells * LF_APS);
    assert_int_equal(trk_hist_from_map(&s.store.site, 1, -300.0f, &top1), TRK_OK);
    assert_int_equal(top1.n, s.store.site.n_cells);
    {
        /* The strongest value per cell is never below the overall median. */
        float qa, q1;
        assert_int_equal(trk_hist_quantile(&all, 0.5f, &qa), TRK_OK);
        assert_int_equal(trk_hist_quantile(&top1, 0.5f, &q1), TRK_OK);
        assert_true(q1 > qa);
    }
    assert_int_equal(trk_hist_from_map(&s.store.site, 0, -60.0f, &sens), TRK_OK);
    assert_true(sens.n < all.n);
    assert_int_equal(trk_hist_from_map(&s.store.site, 0, 100.0f, &sens), TRK_E_EMPTY);
    lf_site_free(&s);
}

/* A device reading `bias` dB low during the walk: the shift finds +bias. */
static void test_shift_recovers_bias(void **state)
{
    lf_site_t s;
    trk_meas_t *m = calloc(WALK_CAP, sizeof *m);
    trk_hist_t ref, meas;
    trk_calib_t cal;
    uint32_t n, i, added = 0;
    (void)state;
    assert_non_null(m);
    assert_int_equal(lf_site_build(&s), 0);
    n = lf_walk(&s.store.site, 2, 7.0f, m, NULL, WALK_CAP);
    assert_int_equal(trk_hist_from_map(&s.store.site, 0, -300.0f, &ref), TRK_OK);
    trk_hist_clear(&meas);
    for (i = 0; i < n; i++) {
        uint32_t k = 0;
        assert_int_equal(trk_hist_add_meas(&meas, &s.store.site, &m[i], 0, 0, &k), TRK_OK);
        added += k;
    }
    assert_int_equal(added, meas.n);
    assert_int_equal(meas.n, n * LF_APS);
    {
        /* Only the two strongest of each measurement. */
        trk_hist_t top2;
        uint32_t k = 0;
        trk_hist_clear(&top2);
        assert_int_equal(trk_hist_add_meas(&top2, &s.store.site, &m[0], 0, 2, &k), TRK_OK);
        assert_int_equal(k, 2);
        assert_int_equal(trk_hist_add_meas(&top2, &s.store.site, &m[0], 1, 2, &k), TRK_E_ARG);
    }
    assert_int_equal(trk_calib_shift(&ref, &meas, 0, &cal), TRK_OK);
    assert_true(cal.a == 1.0f);
    /* The walk skips room c and carries +-3 dB room offsets: a couple of dB is expected. */
    assert_true(fabsf(cal.b - 7.0f) < 2.5f);
    assert_int_equal(cal.n, meas.n);
    /* Applying it removes the bias from the readings. */
    {
        float before = m[0].tags[0].ap[0].rss_dbm;
        assert_int_equal(trk_calib_apply(&cal, &m[0], 0), TRK_OK);
        assert_true(fabsf(m[0].tags[0].ap[0].rss_dbm - (before + cal.b)) < 1e-4f);
        assert_int_equal(trk_calib_apply(&cal, &m[0], 3), TRK_E_ARG);
    }
    /* Too few readings: no answer. */
    assert_int_equal(trk_calib_shift(&ref, &meas, meas.n + 1, &cal), TRK_E_EMPTY);
    lf_site_free(&s);
    free(m);
}

/* Synthetic distributions: meas = (ref - b) / a exactly; both variants on the same data. */
static void test_linear_recovers_slope(void **state)
{
    trk_hist_t ref, meas;
    trk_calib_t lin, sh;
    uint32_t i;
    (void)state;
    trk_hist_clear(&ref);
    trk_hist_clear(&meas);
    for (i = 0; i < 4000; i++) {
        float v = -95.0f + 50.0f * (float)i / 4000.0f; /* uniform -95 .. -45 */
        assert_int_equal(trk_hist_add(&ref, v), TRK_OK);
        assert_int_equal(trk_hist_add(&meas, (v - 12.0f) / 1.25f), TRK_OK);
    }
    assert_int_equal(trk_calib_linear(&ref, &meas, 0, &lin), TRK_OK);
    assert_true(fabsf(lin.a - 1.25f) < 0.03f);
    assert_true(fabsf(lin.b - 12.0f) < 2.0f);
    assert_true(lin.resid_db < 0.5f);
    assert_int_equal(trk_calib_shift(&ref, &meas, 0, &sh), TRK_OK);
    assert_true(sh.resid_db > lin.resid_db);
    /* A flat device histogram cannot show a slope: the shift is returned. */
    trk_hist_clear(&meas);
    for (i = 0; i < 500; i++)
        assert_int_equal(trk_hist_add(&meas, -70.0f), TRK_OK);
    assert_int_equal(trk_calib_linear(&ref, &meas, 0, &lin), TRK_OK);
    assert_true(lin.a == 1.0f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hist_quantile),
        cmocka_unit_test(test_hist_from_map_strongest),
        cmocka_unit_test(test_shift_recovers_bias),
        cmocka_unit_test(test_linear_recovers_slope),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
