/* Tracker time handling on the synthetic test site (tracker_fixture.h, the seed's settings):
 * gaps applied as k steps, empty windows banking time, restarts after silence or when no path
 * survives. */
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

static void test_gap_applies_k_steps(void **state)
{
    trk_tracker_cfg_t cfg;
    trk_update_out_t o;
    trk_meas_t m;
    uint32_t target = cell(4.5f, 3.5f);
    double dts[2] = {1.0, 3.0};
    int i;
    (void)state;
    cfg_classic(&cfg);
    cfg.start_levels = 0;
    for (i = 0; i < 2; i++) {
        make(&cfg);
        meas_cell(&g->site, cell(0.5f, 1.5f), 0.0, &m);
        upd(&m, 1.0, &o);
        /* 4.5 m away: out of reach in one 2 m step, within reach of three */
        meas_cell(&g->site, target, dts[i], &m);
        upd(&m, dts[i], &o);
        assert_int_equal(o.steps, (uint32_t)dts[i]);
        if (i == 0) {
            assert_int_not_equal(o.rt.cell, target);
        } else {
            assert_int_equal(o.rt.cell, target);
        }
    }
}

/* A huge gap with restarts disabled: everything becomes reachable, and it stays cheap. */
static void test_huge_gap_without_restart(void **state)
{
    trk_tracker_cfg_t cfg;
    trk_update_out_t o;
    trk_meas_t m;
    (void)state;
    cfg_classic(&cfg);
    cfg.restart_gap_s = 0.0f;
    cfg.start_levels = 0;
    make(&cfg);
    meas_cell(&g->site, cell(0.5f, 5.5f), 0.0, &m);
    upd(&m, 1.0, &o);
    meas_cell(&g->site, cell(9.5f, 5.5f), 1e6, &m);
    upd(&m, 1e6, &o);
    assert_false(o.restarted);
    assert_int_equal(o.steps, g->site.site.n_cells);
    assert_int_equal(o.rt.cell, cell(9.5f, 5.5f));
    /* and the two-update track is a valid smoothed output */
    assert_int_equal(trk_tracker_flush(g->t, g->sm, TRK_TRACKER_MAX_LAG + 1, &o.n_smoothed), TRK_OK);
    assert_int_equal(o.n_smoothed, 2);
}

static void test_empty_measurement_banks_time(void **state)
{
    trk_tracker_cfg_t cfg;
    trk_update_out_t o;
    trk_meas_t m, empty;
    trk_position_t a[20], b[20];
    uint32_t na, nb, i;
    rng_t r1 = {3}, r2 = {3};
    (void)state;
    cfg_classic(&cfg);
    cfg.lag = 20;
    trk_meas_clear(&empty, 7, 0.0);
    /* A: m0, empty (dt 1), m1 (dt 1), ...   B: m0, m1 (dt 2), ... */
    make(&cfg);
    for (i = 0; i < 8; i++) {
        meas_at(&g->site, k_walk[i][0], k_walk[i][1], 3.0, &r1, (double)i, &m);
        if (i == 3) {
            empty.t = 2.5;
            upd(&empty, 1.0, &o);
            assert_false(o.has_rt);
            assert_int_equal(o.n_smoothed, 0);
            upd(&m, 1.0, &o);
            assert_int_equal(o.steps, 2);
        } else {
            upd(&m, 1.0, &o);
        }
        a[i] = o.rt;
    }
    assert_int_equal(trk_tracker_flush(g->t, &a[8], 12, &na), TRK_OK);
    make(&cfg);
    for (i = 0; i < 8; i++) {
        meas_at(&g->site, k_walk[i][0], k_walk[i][1], 3.0, &r2, (double)i, &m);
        upd(&m, i == 3 ? 2.0 : 1.0, &o);
        b[i] = o.rt;
    }
    assert_int_equal(trk_tracker_flush(g->t, &b[8], 12, &nb), TRK_OK);
    assert_int_equal(na, 8);
    assert_int_equal(nb, 8);
    for (i = 0; i < 16; i++) {
        assert_int_equal(a[i].cell, b[i].cell);
        assert_true(a[i].cost == b[i].cost);
    }
}

static void test_long_silence_restarts(void **state)
{
    trk_tracker_cfg_t cfg;
    trk_update_out_t o;
    trk_meas_t m;
    uint32_t i;
    (void)state;
    cfg_classic(&cfg);
    cfg.lag = 4;
    cfg.restart_gap_s = 10.0f;
    make(&cfg);
    for (i = 0; i < 6; i++) {
        meas_cell(&g->site, cell(k_walk[i][0], k_walk[i][1]), (double)i, &m);
        upd(&m, 1.0, &o);
        assert_int_equal(o.restarted, i == 0);
    }
    /* after 15 s of silence the person may be anywhere: restart, flushing the old track */
    meas_cell(&g->site, cell(8.5f, 5.5f), 20.0, &m);
    upd(&m, 15.0, &o);
    assert_true(o.restarted);
    assert_int_equal(o.steps, 0);
    assert_int_equal(o.n_smoothed, 4);
    for (i = 0; i < 4; i++) {
        assert_int_equal(g->sm[i].cell, cell(k_walk[2 + i][0], k_walk[2 + i][1]));
    }
    assert_int_equal(o.rt.cell, cell(8.5f, 5.5f));
    /* banked empty windows count as silence too */
    trk_meas_clear(&m, 7, 21.0);
    for (i = 0; i < 10; i++)
        upd(&m, 1.0, &o);
    meas_cell(&g->site, cell(1.5f, 1.5f), 31.0, &m);
    upd(&m, 1.0, &o);
    assert_true(o.restarted);
    assert_int_equal(o.n_smoothed, 1);
}

static void test_no_survivor_restarts(void **state)
{
    trk_tracker_cfg_t cfg;
    trk_update_out_t o;
    trk_meas_t m;
    uint32_t i, a;
    (void)state;
    cfg_classic(&cfg);
    cfg.gate_mse_db2 = 30.0f;
    make(&cfg);
    for (i = 0; i < 3; i++) {
        meas_cell(&g->site, cell(k_walk[i][0], k_walk[i][1]), (double)i, &m);
        upd(&m, 1.0, &o);
        assert_int_equal(o.restarted, i == 0);
    }
    /* a window that matches no reachable cell (every AP 25 dB too strong) */
    meas_cell(&g->site, cell(8.5f, 1.5f), 3.0, &m);
    for (a = 0; a < m.tags[0].n_aps; a++)
        m.tags[0].ap[a].rss_dbm += 25.0f;
    upd(&m, 1.0, &o);
    assert_true(o.restarted);
    assert_int_equal(o.n_smoothed, 3);
    assert_true(o.has_rt);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gap_applies_k_steps),      cmocka_unit_test(test_empty_measurement_banks_time),
        cmocka_unit_test(test_huge_gap_without_restart), cmocka_unit_test(test_long_silence_restarts),
        cmocka_unit_test(test_no_survivor_restarts),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
