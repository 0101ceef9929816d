/* Tracker measurements on the synthetic test site (tracker_fixture.h, the seed's settings):
 * unknown APs, a single AP and the N strongest, the compensation hook, two tags with many
 * paths, and the heading. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>

#include "trk/tracker.h"
#include "tracker_fixture.h"

static void test_unknown_aps_and_single_ap(void **state)
{
    trk_tracker_cfg_t cfg;
    trk_update_out_t o;
    trk_meas_t m, m2;
    uint32_t c = cell(2.5f, 2.5f), a;
    (void)state;
    cfg_classic(&cfg);
    make(&cfg);
    meas_cell(&g->site, c, 0.0, &m);
    m2 = m;
    assert_int_equal(trk_meas_add(&m2, 0, 1, 424242u, -40.0f), TRK_OK);
    assert_int_equal(trk_meas_add(&m2, 0, 1, 5u, -41.0f), TRK_OK);
    upd(&m2, 1.0, &o);
    assert_int_equal(o.n_unknown_aps, 2);
    assert_int_equal(o.n_pairs, g->site.site.n_aps);
    assert_int_equal(o.rt.cell, c);
    /* only unknown APs: an empty measurement */
    trk_meas_clear(&m2, 7, 1.0);
    assert_int_equal(trk_meas_add(&m2, 0, 1, 424242u, -40.0f), TRK_OK);
    upd(&m2, 1.0, &o);
    assert_false(o.has_rt);
    assert_int_equal(o.n_unknown_aps, 1);
    /* a single AP still gives a position, inside the reach of the previous one */
    trk_meas_clear(&m2, 7, 2.0);
    a = 4;
    assert_int_equal(trk_meas_add(&m2, 0, 1, g->site.aps[a].id,
                                  (float)g->site.rss[(size_t)c * g->site.site.n_aps + a] / 100.0f),
                     TRK_OK);
    upd(&m2, 1.0, &o);
    assert_true(o.has_rt);
    assert_int_equal(o.n_pairs, 1);
    assert_int_equal(o.steps, 2);
    /* N strongest: with n_strongest 3 only three pairs are used */
    cfg.n_strongest = 3;
    make(&cfg);
    upd(&m, 1.0, &o);
    assert_int_equal(o.n_pairs, 3);
}

static float comp_const(void *user, const trk_site_t *site, uint32_t c, uint32_t prev, uint32_t tag,
                        uint32_t ap)
{
    (void)site;
    (void)c;
    (void)prev;
    (void)tag;
    (void)ap;
    return *(const float *)user;
}

static void test_compensation_hook(void **state)
{
    trk_tracker_cfg_t cfg;
    trk_update_out_t o1, o2;
    trk_meas_t m;
    float shift = 4.0f;
    uint32_t i, a;
    (void)state;
    /* A hook that removes a known +4 dB body effect gives the uncompensated clean result. */
    for (i = 0; i < 6; i++) {
        cfg_classic(&cfg);
        make(&cfg);
        meas_cell(&g->site, cell(k_walk[i][0], k_walk[i][1]), 0.0, &m);
        upd(&m, 1.0, &o1);
        cfg.comp_fn = comp_const;
        cfg.comp_user = &shift;
        make(&cfg);
        for (a = 0; a < m.tags[0].n_aps; a++)
            m.tags[0].ap[a].rss_dbm += shift;
        upd(&m, 1.0, &o2);
        assert_int_equal(o1.rt.cell, o2.rt.cell);
        assert_float_equal(o2.rt.cost, o1.rt.cost, 1e-3);
    }
}

static void test_multi_tag_and_large_mp(void **state)
{
    trk_tracker_cfg_t cfg;
    trk_update_out_t o;
    trk_meas_t m;
    uint32_t i, a;
    rng_t r = {77};
    (void)state;
    cfg_classic(&cfg);
    cfg.max_paths = 2000;
    make(&cfg);
    for (i = 0; i < WALK_N; i++) {
        uint32_t c = cell(k_walk[i][0], k_walk[i][1]);
        meas_cell(&g->site, c, (double)i, &m);
        /* a second tag on the same body, heard by the same APs with its own noise */
        for (a = 0; a < g->site.site.n_aps; a++) {
            float v = m.tags[0].ap[a].rss_dbm + (float)(2.0 * rng_gauss(&r));
            assert_int_equal(trk_meas_add(&m, 1, 2, g->site.aps[a].id, v), TRK_OK);
        }
        upd(&m, 1.0, &o);
        assert_int_equal(o.n_pairs, 2 * g->site.site.n_aps);
        assert_true(o.n_paths <= g->site.site.n_cells);
        assert_true(hypotf(o.rt.x - k_walk[i][0], o.rt.y - k_walk[i][1]) <= 1.5f);
    }
}

static void test_heading(void **state)
{
    trk_tracker_cfg_t cfg;
    trk_update_out_t o;
    trk_meas_t m;
    uint32_t i;
    (void)state;
    cfg_classic(&cfg);
    make(&cfg);
    for (i = 0; i < 5; i++) {
        meas_cell(&g->site, cell(0.5f + (float)i, 3.5f), (double)i, &m);
        upd(&m, 1.0, &o);
        if (i == 0) {
            assert_true(isnan(o.rt.heading));
        } else {
            assert_float_equal(o.rt.heading, 0.0, 1e-5); /* walking east */
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_unknown_aps_and_single_ap),
        cmocka_unit_test(test_compensation_hook),
        cmocka_unit_test(test_multi_tag_and_large_mp),
        cmocka_unit_test(test_heading),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
