/* Tracker contracts on the synthetic test site (tracker_fixture.h, the seed's settings): the
 * same outputs on every run and for trackers sharing one scratch, memory equal to the size query,
 * the fixed-lag emission and flush of the smoothed output, and every argument error of the
 * configuration, init, update, flush and start cells. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>

#include "trk/tracker.h"
#include "trk/body.h"
#include "tracker_fixture.h"

static void run_noisy(uint64_t seed, trk_position_t *out, uint32_t *n_out, double *costs)
{
    trk_update_out_t o;
    trk_meas_t m;
    rng_t r = {0};
    uint32_t i, k = 0, n;
    r.s = seed;
    for (i = 0; i < 50; i++) {
        const float *p = k_walk[i % WALK_N];
        meas_at(&g->site, p[0], p[1], 5.0, &r, (double)i, &m);
        upd(&m, 1.0, &o);
        out[k++] = o.rt;
        costs[i] = o.rt.cost;
        memcpy(&out[k], g->sm, o.n_smoothed * sizeof(trk_position_t));
        k += o.n_smoothed;
    }
    assert_int_equal(trk_tracker_flush(g->t, &out[k], TRK_TRACKER_MAX_LAG + 1, &n), TRK_OK);
    *n_out = k + n;
}

static void test_deterministic(void **state)
{
    trk_tracker_cfg_t cfg;
    trk_position_t a[200], b[200];
    double ca[50], cb[50];
    uint32_t na, nb;
    (void)state;
    cfg_classic(&cfg);
    cfg.max_paths = 15;
    make(&cfg);
    memset(a, 0, sizeof(a));
    memset(b, 0, sizeof(b));
    run_noisy(99, a, &na, ca);
    make(&cfg);
    run_noisy(99, b, &nb, cb);
    assert_int_equal(na, nb);
    assert_int_equal(na, 100);
    assert_memory_equal(ca, cb, sizeof(ca));
    assert_memory_equal(a, b, na * sizeof(trk_position_t));
    /* costs accumulate (relative storage must not lose the running sum) */
    assert_true(ca[49] > ca[10]);
}

/* Two trackers interleaved on one scratch give the same outputs as each run alone. */
static void test_shared_scratch(void **state)
{
    trk_tracker_cfg_t cfg;
    trk_tracker_t *t2;
    trk_update_out_t o1, o2;
    trk_position_t sm2[TRK_TRACKER_MAX_LAG + 1];
    trk_position_t alone[2][40], mixed[2][40];
    trk_meas_t m;
    size_t sz;
    void *buf2;
    uint32_t i, k;
    (void)state;
    cfg_classic(&cfg);
    cfg.max_paths = 12;
    assert_int_equal(trk_tracker_mem_size(&cfg, &sz), TRK_OK);
    buf2 = malloc(sz);
    for (k = 0; k < 2; k++) {
        rng_t r = {0};
        r.s = 100 + k;
        make(&cfg);
        for (i = 0; i < 40; i++) {
            const float *p = k_walk[(i + 5 * k) % WALK_N];
            meas_at(&g->site, p[0], p[1], 5.0, &r, (double)i, &m);
            upd(&m, i % 7 == 3 ? 2.0 : 1.0, &o1);
            alone[k][i] = o1.rt;
        }
    }
    {
        rng_t r1 = {100}, r2 = {101};
        make(&cfg);
        assert_int_equal(trk_tracker_init(buf2, sz, &cfg, &g->site.site, &t2), TRK_OK);
        for (i = 0; i < 40; i++) {
            const float *p = k_walk[i % WALK_N], *q = k_walk[(i + 5) % WALK_N];
            double dt = i % 7 == 3 ? 2.0 : 1.0;
            meas_at(&g->site, p[0], p[1], 5.0, &r1, (double)i, &m);
            upd(&m, dt, &o1);
            mixed[0][i] = o1.rt;
            meas_at(&g->site, q[0], q[1], 5.0, &r2, (double)i, &m);
            memset(&o2, 0, sizeof(o2));
            o2.smoothed = sm2;
            o2.smoothed_cap = TRK_TRACKER_MAX_LAG + 1;
            assert_int_equal(trk_tracker_update(t2, g->scratch, &m, dt, &o2), TRK_OK);
            mixed[1][i] = o2.rt;
        }
    }
    assert_memory_equal(alone, mixed, sizeof(alone));
    free(buf2);
}

static void test_memory_equals_size_query(void **state)
{
    trk_tracker_cfg_t cfg;
    trk_tracker_t *t;
    trk_update_out_t o;
    trk_meas_t m;
    size_t sz, i;
    unsigned char *buf;
    uint32_t k;
    rng_t r = {5};
    (void)state;
    cfg_classic(&cfg);
    assert_int_equal(trk_tracker_mem_size_site(&cfg, &g->site.site, &sz), TRK_OK);
    assert_true(sz <= 16384); /* design target: <= 16 KiB per tracker at the defaults */
    buf = malloc(sz + 256);
    memset(buf, 0xA5, sz + 256);
    assert_int_equal(trk_tracker_init(buf, sz - 1, &cfg, &g->site.site, &t), TRK_E_NOMEM);
    assert_int_equal(trk_tracker_init(buf + 4, sz, &cfg, &g->site.site, &t), TRK_E_ARG);
    for (i = 0; i < sz + 256; i++)
        assert_int_equal(buf[i], 0xA5);
    assert_int_equal(trk_tracker_init(buf, sz, &cfg, &g->site.site, &t), TRK_OK);
    for (k = 0; k < 60; k++) {
        meas_at(&g->site, k_walk[k % WALK_N][0], k_walk[k % WALK_N][1], 4.0, &r, k, &m);
        memset(&o, 0, sizeof(o));
        o.smoothed = g->sm;
        o.smoothed_cap = cfg.lag + 1;
        assert_int_equal(trk_tracker_update(t, g->scratch, &m, 1.0, &o), TRK_OK);
    }
    assert_int_equal(trk_tracker_flush(t, g->sm, cfg.lag + 1, &k), TRK_OK);
    for (i = sz; i < sz + 256; i++)
        assert_int_equal(buf[i], 0xA5);
    free(buf);
    /* and sizes grow with MP and L as documented */
    {
        size_t s1, s2;
        cfg.max_paths = 1000;
        assert_int_equal(trk_tracker_mem_size(&cfg, &s1), TRK_OK);
        cfg.lag = 19;
        assert_int_equal(trk_tracker_mem_size(&cfg, &s2), TRK_OK);
        assert_true(s1 > sz && s2 > s1);
    }
}

static void test_fixed_lag_emission(void **state)
{
    trk_tracker_cfg_t cfg;
    trk_update_out_t o;
    trk_meas_t m;
    trk_position_t fl[8];
    uint32_t i, n;
    (void)state;
    cfg_classic(&cfg);
    cfg.lag = 3;
    make(&cfg);
    for (i = 0; i < 10; i++) {
        meas_cell(&g->site, cell(k_walk[i][0], k_walk[i][1]), 100.0 + i, &m);
        upd(&m, 1.0, &o);
        assert_int_equal(o.n_smoothed, i >= 3 ? 1u : 0u);
        if (i >= 3) {
            assert_true(g->sm[0].t == 100.0 + (i - 3));
        }
    }
    assert_int_equal(trk_tracker_flush(g->t, fl, 2, &n), TRK_E_NOMEM);
    assert_int_equal(trk_tracker_flush(g->t, fl, 4, &n), TRK_OK);
    assert_int_equal(n, 3);
    assert_true(fl[0].t == 107.0 && fl[2].t == 109.0);
    /* after a flush the tracker starts over */
    assert_int_equal(trk_tracker_flush(g->t, fl, 4, &n), TRK_OK);
    assert_int_equal(n, 0);
    upd(&m, 1.0, &o);
    assert_true(o.restarted);
    /* lag 0: the smoothed output is emitted with the update itself */
    cfg.lag = 0;
    make(&cfg);
    upd(&m, 1.0, &o);
    assert_int_equal(o.n_smoothed, 1);
    assert_int_equal(g->sm[0].cell, o.rt.cell);
}

static void test_bad_arguments(void **state)
{
    trk_tracker_cfg_t cfg, bad;
    trk_update_out_t o;
    trk_meas_t m;
    trk_scratch_t *sc;
    size_t sz;
    uint32_t cells[64], n;
    synth_site_t small;
    void *sbuf;
    (void)state;
    cfg_classic(&cfg);
    make(&cfg);
    assert_int_equal(trk_tracker_cfg_check(NULL), TRK_E_ARG);
    assert_int_equal(trk_tracker_mem_size(&cfg, NULL), TRK_E_ARG);
    bad = cfg;
    bad.max_paths = 0;
    assert_int_equal(trk_tracker_mem_size(&bad, &sz), TRK_E_ARG);
    bad = cfg;
    bad.max_paths = TRK_TRACKER_MAX_PATHS + 1u;
    assert_int_equal(trk_tracker_mem_size(&bad, &sz), TRK_E_RANGE);
    bad = cfg;
    bad.lag = TRK_TRACKER_MAX_LAG + 1u;
    assert_int_equal(trk_tracker_mem_size(&bad, &sz), TRK_E_RANGE);
    bad = cfg;
    bad.start_levels = TRK_TRACKER_MAX_START_LEVELS + 1u;
    assert_int_equal(trk_tracker_cfg_check(&bad), TRK_E_RANGE);
    bad = cfg;
    bad.rss_sigma_db = 0.0f;
    assert_int_equal(trk_tracker_cfg_check(&bad), TRK_E_ARG);
    bad = cfg;
    bad.motion_sigma_m = -1.0f;
    assert_int_equal(trk_tracker_cfg_check(&bad), TRK_E_ARG);
    bad = cfg;
    bad.rss_clip_sigma = NAN;
    assert_int_equal(trk_tracker_cfg_check(&bad), TRK_E_ARG);
    bad = cfg;
    bad.rss_min_dbm = bad.rss_max_dbm;
    assert_int_equal(trk_tracker_cfg_check(&bad), TRK_E_ARG);
    bad = cfg;
    bad.rss_norm = TRK_RSS_NORM_SUM + 1u;
    assert_int_equal(trk_tracker_cfg_check(&bad), TRK_E_ARG);
    bad = cfg;
    bad.soft_rt = 2;
    assert_int_equal(trk_tracker_cfg_check(&bad), TRK_E_ARG);
    bad = cfg;
    bad.start_spacing_m = 0.0f;
    assert_int_equal(trk_tracker_cfg_check(&bad), TRK_E_ARG);
    bad = cfg;
    bad.gate_mse_db2 = -1.0f;
    assert_int_equal(trk_tracker_cfg_check(&bad), TRK_E_ARG);
    bad = cfg;
    bad.missing_rss_dbm = NAN;
    assert_int_equal(trk_tracker_cfg_check(&bad), TRK_E_ARG);
    assert_int_equal(trk_tracker_init(NULL, 100, &cfg, &g->site.site, &g->t), TRK_E_ARG);
    assert_int_equal(trk_tracker_init(g->buf, 100000, &cfg, NULL, &g->t), TRK_E_ARG);
    assert_int_equal(trk_scratch_size(NULL, &sz), TRK_E_ARG);
    assert_int_equal(trk_scratch_init(g->scratch_buf, 8, &g->site.site, &sc), TRK_E_NOMEM);
    make(&cfg);

    meas_cell(&g->site, 3, 0.0, &m);
    memset(&o, 0, sizeof(o));
    o.smoothed = g->sm;
    o.smoothed_cap = cfg.lag + 1;
    assert_int_equal(trk_tracker_update(NULL, g->scratch, &m, 1.0, &o), TRK_E_ARG);
    assert_int_equal(trk_tracker_update(g->t, NULL, &m, 1.0, &o), TRK_E_ARG);
    assert_int_equal(trk_tracker_update(g->t, g->scratch, NULL, 1.0, &o), TRK_E_ARG);
    assert_int_equal(trk_tracker_update(g->t, g->scratch, &m, 1.0, NULL), TRK_E_ARG);
    assert_int_equal(trk_tracker_update(g->t, g->scratch, &m, -1.0, &o), TRK_E_ARG);
    assert_int_equal(trk_tracker_update(g->t, g->scratch, &m, NAN, &o), TRK_E_ARG);
    o.smoothed_cap = cfg.lag;
    assert_int_equal(trk_tracker_update(g->t, g->scratch, &m, 1.0, &o), TRK_E_NOMEM);
    o.smoothed = NULL;
    assert_int_equal(trk_tracker_update(g->t, g->scratch, &m, 1.0, &o), TRK_E_ARG);
    o.smoothed = g->sm;
    o.smoothed_cap = cfg.lag + 1;
    m.tags[0].ap[1].rss_dbm = NAN;
    assert_int_equal(trk_tracker_update(g->t, g->scratch, &m, 1.0, &o), TRK_E_ARG);
    m.tags[0].ap[1].rss_dbm = 2000.0f;
    assert_int_equal(trk_tracker_update(g->t, g->scratch, &m, 1.0, &o), TRK_E_ARG);
    m.tags[0].ap[1].rss_dbm = -50.0f;
    m.n_tags = TRK_MAX_TAGS + 1;
    assert_int_equal(trk_tracker_update(g->t, g->scratch, &m, 1.0, &o), TRK_E_ARG);
    m.n_tags = 1;
    m.tags[0].n_aps = TRK_MAX_MEAS_APS + 1;
    assert_int_equal(trk_tracker_update(g->t, g->scratch, &m, 1.0, &o), TRK_E_ARG);
    m.tags[0].n_aps = 3;
    /* a scratch sized for a smaller site */
    {
        trk_site_t tiny = g->site.site;
        tiny.n_cells = 4;
        assert_int_equal(trk_scratch_size(&tiny, &sz), TRK_OK);
        sbuf = malloc(sz);
        assert_int_equal(trk_scratch_init(sbuf, sz, &tiny, &sc), TRK_OK);
        assert_int_equal(trk_tracker_update(g->t, sc, &m, 1.0, &o), TRK_E_NOMEM);
        free(sbuf);
    }
    /* errors leave the tracker unstarted: the next good update is a start */
    assert_int_equal(trk_tracker_update(g->t, g->scratch, &m, 1.0, &o), TRK_OK);
    assert_true(o.restarted);
    assert_int_equal(trk_tracker_flush(NULL, g->sm, 4, &n), TRK_E_ARG);
    assert_int_equal(trk_tracker_flush(g->t, NULL, 4, &n), TRK_E_ARG);
    assert_int_equal(trk_tracker_flush(g->t, g->sm, 4, NULL), TRK_E_ARG);
    /* start cells */
    assert_int_equal(trk_tracker_start_cells(&g->site.site, &cfg, &m, cells, 2, &n), TRK_E_NOMEM);
    assert_int_equal(trk_tracker_start_cells(&g->site.site, &cfg, &m, cells, 64, &n), TRK_OK);
    assert_true(n >= 2 && n <= 41);
    trk_meas_clear(&m, 1, 0.0);
    assert_int_equal(trk_tracker_start_cells(&g->site.site, &cfg, &m, cells, 64, &n), TRK_E_EMPTY);
    assert_int_equal(trk_tracker_start_cells(NULL, &cfg, &m, cells, 64, &n), TRK_E_ARG);
    /* measurement helpers */
    assert_int_equal(trk_meas_add(NULL, 0, 0, 1, -50.0f), TRK_E_ARG);
    assert_int_equal(trk_meas_add(&m, TRK_MAX_TAGS, 0, 1, -50.0f), TRK_E_RANGE);
    assert_int_equal(trk_meas_add(&m, 0, 0, 1, INFINITY), TRK_E_ARG);
    /* an empty site */
    memset(&small, 0, sizeof(small));
    assert_int_equal(trk_tracker_init(g->buf, 100000, &cfg, &small.site, &g->t), TRK_E_ARG);
    make(&cfg);
    assert_int_equal(trk_abi_sizeof("trk_meas_t"), sizeof(trk_meas_t));
    assert_int_equal(trk_abi_sizeof("trk_body_t"), sizeof(trk_body_t));
    assert_int_equal(trk_abi_sizeof("trk_body_table_t"), sizeof(trk_body_table_t));
    assert_int_equal(trk_abi_sizeof("nope"), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_deterministic),  cmocka_unit_test(test_memory_equals_size_query),
        cmocka_unit_test(test_shared_scratch), cmocka_unit_test(test_fixed_lag_emission),
        cmocka_unit_test(test_bad_arguments),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
