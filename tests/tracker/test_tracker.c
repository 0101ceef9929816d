/* Tracker tests on synthetic sites built here (tests/tracker/synth_site.c). */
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
#include "test_util.h"

typedef struct ctx {
    synth_site_t site;
    trk_scratch_t *scratch;
    void *scratch_buf;
    void *buf;
    trk_tracker_t *t;
    trk_tracker_cfg_t cfg;
    trk_position_t sm[TRK_TRACKER_MAX_LAG + 1];
} ctx_t;

static ctx_t *g;

static int setup(void **state)
{
    size_t sz;
    g = calloc(1, sizeof(*g));
    if (g == NULL || synth_build_test_site(&g->site) != 0)
        return -1;
    if (trk_scratch_size(&g->site.site, &sz) != TRK_OK)
        return -1;
    g->scratch_buf = malloc(sz);
    if (trk_scratch_init(g->scratch_buf, sz, &g->site.site, &g->scratch) != TRK_OK)
        return -1;
    *state = g;
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    free(g->buf);
    free(g->scratch_buf);
    synth_free(&g->site);
    free(g);
    return 0;
}

/* (Re)creates the tracker of the fixture with cfg. */
static void make(const trk_tracker_cfg_t *cfg)
{
    size_t sz;
    free(g->buf);
    g->cfg = *cfg;
    assert_int_equal(trk_tracker_mem_size(cfg, &sz), TRK_OK);
    g->buf = malloc(sz);
    assert_int_equal(trk_tracker_init(g->buf, sz, cfg, &g->site.site, &g->t), TRK_OK);
}

static void upd(const trk_meas_t *m, double dt, trk_update_out_t *o)
{
    memset(o, 0, sizeof(*o));
    o->smoothed = g->sm;
    o->smoothed_cap = TRK_TRACKER_MAX_LAG + 1;
    assert_int_equal(trk_tracker_update(g->t, g->scratch, m, dt, o), TRK_OK);
}

static uint32_t cell(float x, float y)
{
    return synth_cell_at(&g->site, x, y);
}

/* A walk through the door: west room top, down to the door (y 0.5), into the east room. */
static const float k_walk[][2] = {{1.5f, 4.5f}, {2.5f, 3.5f}, {3.5f, 2.5f}, {3.5f, 1.5f},
                                  {4.5f, 0.5f}, {5.5f, 0.5f}, {6.5f, 1.5f}, {7.5f, 2.5f},
                                  {8.5f, 3.5f}, {8.5f, 4.5f}, {7.5f, 5.5f}, {6.5f, 5.5f}};
#define WALK_N (sizeof(k_walk) / sizeof(k_walk[0]))

static void test_noiseless_walk_exact(void **state)
{
    trk_tracker_cfg_t cfg;
    trk_update_out_t o;
    trk_meas_t m;
    trk_position_t fl[TRK_TRACKER_MAX_LAG + 1];
    uint32_t i, n, got = 0;
    (void)state;
    cfg_classic(&cfg);
    make(&cfg);
    for (i = 0; i < WALK_N; i++) {
        meas_cell(&g->site, cell(k_walk[i][0], k_walk[i][1]), (double)i, &m);
        upd(&m, 1.0, &o);
        assert_true(o.has_rt);
        assert_int_equal(o.rt.kind, TRK_KIND_RT);
        assert_int_equal(o.rt.cell, cell(k_walk[i][0], k_walk[i][1]));
        assert_float_equal(o.rt.x, k_walk[i][0], 1e-6);
        assert_float_equal(o.rt.y, k_walk[i][1], 1e-6);
        assert_int_equal(o.rt.room, k_walk[i][0] < 5.0f ? 0 : 1);
        assert_int_equal(o.rt.entity, cfg.entity);
        if (i < cfg.lag) {
            assert_int_equal(o.n_smoothed, 0);
        } else {
            assert_int_equal(o.n_smoothed, 1);
            assert_int_equal(g->sm[0].kind, TRK_KIND_SMOOTHED);
            assert_int_equal(g->sm[0].cell, cell(k_walk[got][0], k_walk[got][1]));
            assert_true(g->sm[0].t == (double)got);
            got++;
        }
    }
    assert_int_equal(trk_tracker_flush(g->t, fl, TRK_TRACKER_MAX_LAG + 1, &n), TRK_OK);
    assert_int_equal(n, WALK_N - got);
    for (i = 0; i < n; i++, got++) {
        assert_int_equal(fl[i].cell, cell(k_walk[got][0], k_walk[got][1]));
    }
    assert_int_equal(got, WALK_N);
}

/* Reference: unpruned Viterbi over all cells (double costs) from the same start cells. */
static void offline_viterbi(const trk_meas_t *ms, uint32_t T, const uint32_t *start, uint32_t ns,
                            uint32_t *path)
{
    const trk_site_t *s = &g->site.site;
    uint32_t n = s->n_cells, t, c, j;
    double *cost = malloc(n * sizeof(double)), *nc = malloc(n * sizeof(double));
    uint32_t *bp = malloc((size_t)T * n * sizeof(uint32_t));
    for (c = 0; c < n; c++)
        cost[c] = INFINITY;
    for (t = 0; t < T; t++) {
        const trk_meas_tag_t *tg = &ms[t].tags[0];
        double *e = malloc(n * sizeof(double));
        for (c = 0; c < n; c++) {
            double sum = 0.0;
            for (j = 0; j < tg->n_aps; j++) {
                double d =
                    tg->ap[j].rss_dbm - s->rss[(size_t)c * s->n_aps + (tg->ap[j].ap_id - 1000u)] / 100.0;
                sum += d * d;
            }
            e[c] = sum / tg->n_aps;
        }
        if (t == 0) {
            for (j = 0; j < ns; j++)
                cost[start[j]] = e[start[j]];
        } else {
            for (c = 0; c < n; c++)
                nc[c] = INFINITY;
            for (c = 0; c < n; c++) {
                if (!isfinite(cost[c]))
                    continue;
                for (j = s->reach_off[c]; j < s->reach_off[c + 1]; j++) {
                    uint32_t r = s->reach_idx[j];
                    if (cost[c] + e[r] < nc[r]) {
                        nc[r] = cost[c] + e[r];
                        bp[(size_t)t * n + r] = c;
                    }
                }
            }
            memcpy(cost, nc, n * sizeof(double));
        }
        free(e);
    }
    c = 0;
    for (j = 1; j < n; j++)
        if (cost[j] < cost[c])
            c = j;
    for (t = T; t-- > 0;) {
        path[t] = c;
        if (t > 0)
            c = bp[(size_t)t * n + c];
    }
    free(cost);
    free(nc);
    free(bp);
}

static void test_smoothed_equals_offline(void **state)
{
    trk_tracker_cfg_t cfg;
    trk_update_out_t o;
    trk_meas_t ms[30];
    uint32_t ref[30], start[64], ns, i, n, seed;
    trk_position_t fl[TRK_TRACKER_MAX_LAG + 1];
    (void)state;
    for (seed = 1; seed <= 3; seed++) {
        rng_t r = {0};
        r.s = seed;
        cfg_classic(&cfg);
        cfg.max_paths = g->site.site.n_cells;
        cfg.lag = 30;
        make(&cfg);
        for (i = 0; i < 30; i++) {
            const float *p = k_walk[i % WALK_N];
            meas_at(&g->site, p[0], p[1], 4.0, &r, (double)i, &ms[i]);
        }
        assert_int_equal(trk_tracker_start_cells(&g->site.site, &cfg, &ms[0], start, 64, &ns), TRK_OK);
        offline_viterbi(ms, 30, start, ns, ref);
        for (i = 0; i < 30; i++) {
            upd(&ms[i], 1.0, &o);
            assert_int_equal(o.n_smoothed, 0);
        }
        assert_int_equal(trk_tracker_flush(g->t, fl, TRK_TRACKER_MAX_LAG + 1, &n), TRK_OK);
        assert_int_equal(n, 30);
        for (i = 0; i < 30; i++) {
            assert_int_equal(fl[i].cell, ref[i]);
            assert_true(fl[i].t == (double)i);
        }
    }
}

static void test_paths_respect_walls_and_vmax(void **state)
{
    trk_tracker_cfg_t cfg;
    trk_update_out_t o;
    trk_meas_t m;
    trk_position_t fl[TRK_TRACKER_MAX_LAG + 1];
    uint32_t i, n, seed, crossings = 0;
    (void)state;
    for (seed = 11; seed <= 15; seed++) {
        rng_t r = {0};
        r.s = seed;
        cfg_classic(&cfg);
        cfg.max_paths = 20;
        cfg.lag = 40;
        make(&cfg);
        for (i = 0; i < 40; i++) {
            const float *p = k_walk[i % WALK_N];
            /* heavy noise pulls the estimate around: the path must still be walkable */
            meas_at(&g->site, p[0], p[1], 8.0, &r, (double)i, &m);
            upd(&m, 1.0, &o);
        }
        assert_int_equal(trk_tracker_flush(g->t, fl, TRK_TRACKER_MAX_LAG + 1, &n), TRK_OK);
        assert_int_equal(n, 40);
        for (i = 1; i < n; i++) {
            const trk_cell_t *a = &g->site.cells[fl[i - 1].cell], *b = &g->site.cells[fl[i].cell];
            float d = hypotf(a->x - b->x, a->y - b->y);
            assert_true(synth_reachable(&g->site, fl[i - 1].cell, fl[i].cell));
            assert_true(d <= g->site.site.step_m + 1e-4f);
            assert_false(a->room != b->room && synth_crosses_wall(&g->site.spec, a->x, a->y, b->x, b->y) &&
                         fminf(a->y, b->y) > 1.0f);
            if (a->room != b->room) {
                /* independent of the reach table: a room change must fit through the door
                 * (x = 5, y in [0, 1]) within one step */
                float yd, via = INFINITY;
                for (yd = 0.0f; yd <= 1.0f; yd += 0.01f) {
                    float v = hypotf(a->x - 5.0f, a->y - yd) + hypotf(b->x - 5.0f, b->y - yd);
                    if (v < via)
                        via = v;
                }
                assert_true(via <= g->site.site.step_m + 1e-3f);
                crossings++;
            }
        }
    }
    assert_true(crossings > 0); /* the walk goes through the door, so the check was exercised */
}

static void test_robust_start_recovers_wrong_room(void **state)
{
    static const float truth[][2] = {{1.5f, 4.5f}, {1.5f, 4.5f}, {2.5f, 4.5f}, {2.5f, 5.5f},
                                     {1.5f, 5.5f}, {1.5f, 4.5f}, {2.5f, 4.5f}, {2.5f, 5.5f}};
    trk_tracker_cfg_t cfg;
    trk_update_out_t o;
    trk_meas_t m;
    trk_position_t fl[TRK_TRACKER_MAX_LAG + 1];
    uint32_t i, n, levels;
    (void)state;
    for (levels = 0; levels <= 5; levels += 5) {
        cfg_classic(&cfg);
        cfg.start_levels = levels;
        cfg.lag = 20;
        make(&cfg);
        /* The first window looks like the east room (a reflection): the basic fix is wrong. */
        meas_cell(&g->site, cell(6.5f, 4.5f), 0.0, &m);
        upd(&m, 1.0, &o);
        assert_int_equal(o.rt.room, 1);
        for (i = 1; i < 8; i++) {
            meas_cell(&g->site, cell(truth[i][0], truth[i][1]), (double)i, &m);
            upd(&m, 1.0, &o);
            if (levels == 0 && i <= 2) {
                /* without extra starts the walls hold the track in the east room */
                assert_int_equal(o.rt.room, 1);
            }
            if (levels == 5 && i >= 3) {
                assert_int_equal(o.rt.room, 0);
                assert_int_equal(o.rt.cell, cell(truth[i][0], truth[i][1]));
            }
        }
        assert_int_equal(trk_tracker_flush(g->t, fl, TRK_TRACKER_MAX_LAG + 1, &n), TRK_OK);
        assert_int_equal(n, 8);
        if (levels == 5) {
            for (i = 1; i < 8; i++)
                assert_int_equal(fl[i].room, 0);
        }
    }
}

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

static void test_start_cells_geometry(void **state)
{
    trk_tracker_cfg_t cfg;
    trk_meas_t m;
    uint32_t cells[64], n, i, j, fix = cell(4.5f, 2.5f);
    synth_site_t office;
    (void)state;
    cfg_classic(&cfg);
    meas_cell(&g->site, fix, 0.0, &m);
    assert_int_equal(trk_tracker_start_cells(&g->site.site, &cfg, &m, cells, 64, &n), TRK_OK);
    assert_int_equal(cells[0], fix);
    for (i = 0; i < n; i++)
        for (j = i + 1; j < n; j++)
            assert_int_not_equal(cells[i], cells[j]);
    /* on a large site all 41 starts (5 levels x 8 + fix) are distinct cells */
    assert_int_equal(synth_build_office(0.5f, &office), 0);
    fix = synth_cell_at(&office, 45.25f, 7.25f);
    meas_cell(&office, fix, 0.0, &m);
    assert_int_equal(trk_tracker_start_cells(&office.site, &cfg, &m, cells, 64, &n), TRK_OK);
    assert_int_equal(n, 41);
    assert_int_equal(cells[0], fix);
    synth_free(&office);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_noiseless_walk_exact),
        cmocka_unit_test(test_smoothed_equals_offline),
        cmocka_unit_test(test_paths_respect_walls_and_vmax),
        cmocka_unit_test(test_robust_start_recovers_wrong_room),
        cmocka_unit_test(test_deterministic),
        cmocka_unit_test(test_memory_equals_size_query),
        cmocka_unit_test(test_shared_scratch),
        cmocka_unit_test(test_gap_applies_k_steps),
        cmocka_unit_test(test_empty_measurement_banks_time),
        cmocka_unit_test(test_huge_gap_without_restart),
        cmocka_unit_test(test_unknown_aps_and_single_ap),
        cmocka_unit_test(test_long_silence_restarts),
        cmocka_unit_test(test_no_survivor_restarts),
        cmocka_unit_test(test_fixed_lag_emission),
        cmocka_unit_test(test_compensation_hook),
        cmocka_unit_test(test_multi_tag_and_large_mp),
        cmocka_unit_test(test_heading),
        cmocka_unit_test(test_bad_arguments),
        cmocka_unit_test(test_start_cells_geometry),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
