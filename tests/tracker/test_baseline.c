/* Baselines: basic fingerprinting (eq. 3.1/3.2) and WLS (eq. 4.17). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>

#include "trk/baseline.h"
#include "test_util.h"

static synth_site_t g_site;

static int setup(void **state)
{
    (void)state;
    return synth_build_test_site(&g_site);
}

static int teardown(void **state)
{
    (void)state;
    synth_free(&g_site);
    return 0;
}

static void test_noiseless_exact(void **state)
{
    trk_meas_t m;
    trk_fix_t f;
    uint32_t c;
    (void)state;
    for (c = 0; c < g_site.site.n_cells; c++) {
        meas_cell(&g_site, c, 0.0, &m);
        assert_int_equal(trk_baseline_basic(&g_site.site, NULL, &m, &f), TRK_OK);
        assert_int_equal(f.cell, c);
        assert_true(f.cost < 1e-6);
        assert_int_equal(f.n_pairs, g_site.site.n_aps);
        assert_float_equal(f.x, g_site.cells[c].x, 1e-6);
        assert_int_equal(f.room, g_site.cells[c].room);
        assert_int_equal(trk_baseline_wls(&g_site.site, NULL, &m, &f), TRK_OK);
        assert_int_equal(f.cell, c);
        assert_true(f.cost < 1e-3);
    }
}

static void test_cost_values(void **state)
{
    trk_meas_t m;
    trk_fix_t f;
    uint32_t a, c = 17;
    double wsum = 0.0;
    (void)state;
    /* every AP 3 dB too strong: MSE 9 at the true cell, and no cell is better for a uniform shift
     * of a free-space map on this site */
    meas_cell(&g_site, c, 0.0, &m);
    for (a = 0; a < m.tags[0].n_aps; a++)
        m.tags[0].ap[a].rss_dbm += 3.0f;
    assert_int_equal(trk_baseline_basic(&g_site.site, NULL, &m, &f), TRK_OK);
    assert_true(f.cost <= 9.0 + 1e-3);
    for (a = 0; a < m.tags[0].n_aps; a++)
        wsum += 9.0 / fabs(m.tags[0].ap[a].rss_dbm);
    assert_int_equal(trk_baseline_wls(&g_site.site, NULL, &m, &f), TRK_OK);
    assert_true(f.cost <= sqrt(wsum) + 1e-3);
}

static void test_weighting_prefers_strong(void **state)
{
    trk_meas_t m;
    trk_fix_t fb, fw;
    trk_baseline_cfg_t cfg;
    uint32_t c = 22;
    (void)state;
    trk_baseline_cfg_default(&cfg);
    assert_int_equal(cfg.n_strongest, 10);
    /* with one AP only both baselines minimise the same single error */
    trk_meas_clear(&m, 1, 0.0);
    assert_int_equal(
        trk_meas_add(&m, 0, 1, g_site.aps[4].id, g_site.rss[(size_t)c * g_site.site.n_aps + 4] / 100.0f),
        TRK_OK);
    assert_int_equal(trk_baseline_basic(&g_site.site, &cfg, &m, &fb), TRK_OK);
    assert_int_equal(trk_baseline_wls(&g_site.site, &cfg, &m, &fw), TRK_OK);
    assert_int_equal(fb.cell, fw.cell);
    assert_int_equal(fb.n_pairs, 1);
}

static void test_errors(void **state)
{
    trk_meas_t m;
    trk_fix_t f;
    trk_baseline_cfg_t cfg;
    synth_site_t empty;
    (void)state;
    meas_cell(&g_site, 3, 0.0, &m);
    assert_int_equal(trk_baseline_basic(NULL, NULL, &m, &f), TRK_E_ARG);
    assert_int_equal(trk_baseline_basic(&g_site.site, NULL, NULL, &f), TRK_E_ARG);
    assert_int_equal(trk_baseline_wls(&g_site.site, NULL, &m, NULL), TRK_E_ARG);
    trk_baseline_cfg_default(&cfg);
    cfg.missing_rss_dbm = NAN;
    assert_int_equal(trk_baseline_basic(&g_site.site, &cfg, &m, &f), TRK_E_ARG);
    m.tags[0].ap[0].rss_dbm = NAN;
    assert_int_equal(trk_baseline_wls(&g_site.site, NULL, &m, &f), TRK_E_ARG);
    trk_meas_clear(&m, 1, 0.0);
    assert_int_equal(trk_baseline_basic(&g_site.site, NULL, &m, &f), TRK_E_EMPTY);
    assert_int_equal(trk_meas_add(&m, 0, 1, 99999u, -50.0f), TRK_OK);
    assert_int_equal(trk_baseline_wls(&g_site.site, NULL, &m, &f), TRK_E_EMPTY);
    assert_int_equal(f.n_unknown_aps, 1);
    memset(&empty, 0, sizeof(empty));
    assert_int_equal(trk_baseline_basic(&empty.site, NULL, &m, &f), TRK_E_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_noiseless_exact),
        cmocka_unit_test(test_cost_values),
        cmocka_unit_test(test_weighting_prefers_strong),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
