/* The v2 parts of the tracker at their defaults (docs/tracker.md, "The cost"): a wild reading
 * is clipped, implausible readings are dropped and counted, the constant-velocity term keeps
 * a person who stops and walks back, the soft real-time output stays on the walkable grid,
 * and a per-tag offset reaches the robust start. The Viterbi machinery itself (gaps,
 * restarts, offline equivalence) is tested in test_tracker.c with the seed's cost. */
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

static synth_site_t g_site;
static trk_scratch_t *g_scratch;
static void *g_scratch_buf;
static trk_position_t g_sm[TRK_TRACKER_MAX_LAG + 1];

static int setup(void **state)
{
    size_t sz;
    (void)state;
    if (synth_build_test_site(&g_site) != 0 || trk_scratch_size(&g_site.site, &sz) != TRK_OK)
        return -1;
    g_scratch_buf = malloc(sz);
    return trk_scratch_init(g_scratch_buf, sz, &g_site.site, &g_scratch) == TRK_OK ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    free(g_scratch_buf);
    synth_free(&g_site);
    return 0;
}

static trk_tracker_t *make(const trk_tracker_cfg_t *cfg, void **buf)
{
    size_t sz;
    trk_tracker_t *t;
    assert_int_equal(trk_tracker_mem_size(cfg, &sz), TRK_OK);
    *buf = malloc(sz);
    assert_non_null(*buf);
    assert_int_equal(trk_tracker_init(*buf, sz, cfg, &g_site.site, &t), TRK_OK);
    return t;
}

static void upd(trk_tracker_t *t, const trk_meas_t *m, double dt, trk_update_out_t *o)
{
    memset(o, 0, sizeof(*o));
    o->smoothed = g_sm;
    o->smoothed_cap = TRK_TRACKER_MAX_LAG + 1;
    assert_int_equal(trk_tracker_update(t, g_scratch, m, dt, o), TRK_OK);
}

/* East along y = 3.5 in the west room, three stops there, back west: 1 m per update. */
static const float k_back[][2] = {{0.5f, 3.5f}, {1.5f, 3.5f}, {2.5f, 3.5f}, {3.5f, 3.5f}, {3.5f, 3.5f},
                                  {3.5f, 3.5f}, {3.5f, 3.5f}, {2.5f, 3.5f}, {1.5f, 3.5f}, {0.5f, 3.5f},
                                  {0.5f, 3.5f}, {1.5f, 3.5f}, {2.5f, 3.5f}, {3.5f, 3.5f}};
#define BACK_N (sizeof(k_back) / sizeof(k_back[0]))

static void test_defaults_are_v2(void **state)
{
    trk_tracker_cfg_t cfg;
    (void)state;
    trk_tracker_cfg_default(&cfg);
    assert_int_equal(cfg.n_strongest, 10);  /* the 10 strongest readings ... */
    assert_int_equal(cfg.n_nearest, 5);     /* ... and the map's 5 strongest at the track */
    assert_true(cfg.motion_sigma_m > 0.0f); /* constant-velocity term on */
    assert_true(cfg.rss_clip_sigma > 0.0f); /* bounded per-reading penalty */
    assert_int_equal(cfg.soft_rt, 1);
    assert_int_equal(cfg.rss_norm, TRK_RSS_NORM_SUM);
    assert_int_equal(trk_tracker_cfg_check(&cfg), TRK_OK);
}

/* One reading 40 dB above the map (a reflection, a sniffer glitch) moves the RT output by at
 * most one cell against the same walk without it. */
static void test_single_outlier_moves_rt_at_most_a_cell(void **state)
{
    trk_tracker_cfg_t cfg;
    void *ba, *bb;
    trk_tracker_t *a, *b;
    uint32_t i, k;
    (void)state;
    trk_tracker_cfg_default(&cfg);
    a = make(&cfg, &ba);
    b = make(&cfg, &bb);
    for (k = 0; k < 6; k++) { /* the outlier on each AP in turn, at update 5 */
        rng_t ra = {11u + k}, rb = {11u + k};
        trk_tracker_reset(a);
        trk_tracker_reset(b);
        for (i = 0; i < BACK_N; i++) {
            trk_meas_t m;
            trk_update_out_t oa, ob;
            meas_at(&g_site, k_back[i][0], k_back[i][1], 2.0, &ra, (double)i, &m);
            upd(a, &m, 1.0, &oa);
            meas_at(&g_site, k_back[i][0], k_back[i][1], 2.0, &rb, (double)i, &m);
            if (i == 5)
                m.tags[0].ap[k].rss_dbm += 40.0f;
            upd(b, &m, 1.0, &ob);
            assert_true(hypotf(oa.rt.x - ob.rt.x, oa.rt.y - ob.rt.y) <= 1.0f + 1e-4f);
            if (i == 5)
                assert_true(ob.n_clipped >= 1);
        }
    }
    free(ba);
    free(bb);
}

static void test_implausible_reading_dropped_and_counted(void **state)
{
    trk_tracker_cfg_t cfg;
    trk_update_out_t o;
    trk_meas_t m;
    void *buf;
    trk_tracker_t *t;
    (void)state;
    trk_tracker_cfg_default(&cfg);
    t = make(&cfg, &buf);
    meas_cell(&g_site, synth_cell_at(&g_site, 2.5f, 2.5f), 0.0, &m);
    m.tags[0].ap[1].rss_dbm = 45.0f;   /* above rss_max_dbm (10) */
    m.tags[0].ap[2].rss_dbm = -150.0f; /* below rss_min_dbm (-120) */
    upd(t, &m, 1.0, &o);
    assert_int_equal(o.n_implausible, 2);
    assert_int_equal(o.n_pairs, g_site.site.n_aps - 2u);
    assert_true(o.has_rt);
    assert_true(hypotf(o.rt.x - 2.5f, o.rt.y - 2.5f) <= 1.0f);
    free(buf);
}

/* A person who stops and walks back is followed: the motion term predicts straight on, but
 * the readings win within a couple of updates. */
static void test_stop_and_reverse_tracked(void **state)
{
    trk_tracker_cfg_t cfg;
    void *buf;
    trk_tracker_t *t;
    rng_t r = {2026};
    double sum_rt = 0.0, sum_sm = 0.0;
    uint32_t i, n_sm = 0, j, nf = 0;
    trk_position_t fl[TRK_TRACKER_MAX_LAG + 1];
    (void)state;
    trk_tracker_cfg_default(&cfg);
    cfg.lag = 3;
    t = make(&cfg, &buf);
    for (i = 0; i < BACK_N; i++) {
        trk_meas_t m;
        trk_update_out_t o;
        meas_at(&g_site, k_back[i][0], k_back[i][1], 3.0, &r, (double)i, &m);
        upd(t, &m, 1.0, &o);
        sum_rt += hypotf(o.rt.x - k_back[i][0], o.rt.y - k_back[i][1]);
        for (j = 0; j < o.n_smoothed; j++) {
            uint32_t u = (uint32_t)g_sm[j].t;
            sum_sm += hypotf(g_sm[j].x - k_back[u][0], g_sm[j].y - k_back[u][1]);
            n_sm++;
        }
    }
    assert_int_equal(trk_tracker_flush(t, fl, cfg.lag + 1, &nf), TRK_OK);
    for (j = 0; j < nf; j++) {
        uint32_t u = (uint32_t)fl[j].t;
        sum_sm += hypotf(fl[j].x - k_back[u][0], fl[j].y - k_back[u][1]);
        n_sm++;
    }
    assert_int_equal(n_sm, BACK_N);
    assert_true(sum_rt / BACK_N < 1.0);
    assert_true(sum_sm / BACK_N < 0.8);
    free(buf);
}

/* The soft RT output always lies on a walkable cell's square (never in a wall or outside),
 * `best` is the cheapest path's cell centre, and without soft_rt the two are the same. */
static void test_soft_rt_on_the_walkable_grid(void **state)
{
    trk_tracker_cfg_t cfg;
    void *buf;
    trk_tracker_t *t;
    uint32_t i, pass;
    float half = 0.5f * g_site.site.cell_size_m;
    (void)state;
    for (pass = 0; pass < 2; pass++) {
        rng_t r = {7};
        trk_tracker_cfg_default(&cfg);
        cfg.soft_rt = pass == 0;
        t = make(&cfg, &buf);
        for (i = 0; i < BACK_N; i++) {
            trk_meas_t m;
            trk_update_out_t o;
            const trk_cell_t *c, *bc;
            meas_at(&g_site, k_back[i][0], k_back[i][1], 6.0, &r, (double)i, &m);
            upd(t, &m, 1.0, &o);
            c = &g_site.site.cells[o.rt.cell];
            bc = &g_site.site.cells[o.best.cell];
            assert_true(fabsf(o.rt.x - c->x) <= half + 1e-4f && fabsf(o.rt.y - c->y) <= half + 1e-4f);
            assert_int_equal(o.rt.room, c->room);
            assert_float_equal(o.best.x, bc->x, 1e-6);
            assert_float_equal(o.best.y, bc->y, 1e-6);
            if (pass == 1) {
                assert_int_equal(o.rt.cell, o.best.cell);
                assert_float_equal(o.rt.x, o.best.x, 1e-6);
            }
        }
        free(buf);
    }
}

/* A gap of k updates is k steps of the reach relation, and the velocity prediction spans it:
 * the walk is found again right after the gap. */
static void test_gap_with_velocity(void **state)
{
    trk_tracker_cfg_t cfg;
    void *buf;
    trk_tracker_t *t;
    trk_meas_t m;
    trk_update_out_t o;
    rng_t r = {5};
    uint32_t i;
    (void)state;
    trk_tracker_cfg_default(&cfg);
    t = make(&cfg, &buf);
    for (i = 0; i < 3; i++) {
        meas_at(&g_site, 0.5f + (float)i, 4.5f, 2.0, &r, (double)i, &m);
        upd(t, &m, 1.0, &o);
    }
    meas_at(&g_site, 4.5f, 4.5f, 2.0, &r, 4.0, &m); /* 2 s later, 2 m further east */
    upd(t, &m, 2.0, &o);
    assert_int_equal(o.steps, 2);
    assert_int_equal(o.restarted, 0);
    assert_true(hypotf(o.rt.x - 4.5f, o.rt.y - 4.5f) <= 1.5f);
    free(buf);
}

/* A tag whose readings are all 12 dB low starts where it is only when its offset is known:
 * the offset (a body with no model, offset only) reaches the robust start's fix. */
static void test_tag_offset_reaches_the_start(void **state)
{
    trk_tracker_cfg_t cfg;
    trk_body_t body;
    void *buf;
    trk_tracker_t *t;
    trk_meas_t m;
    trk_update_out_t o;
    uint32_t i, c = synth_cell_at(&g_site, 8.5f, 1.5f), moved = 0, k;
    static const float spots[][2] = {{8.5f, 1.5f}, {1.5f, 4.5f}, {6.5f, 4.5f}, {2.5f, 0.5f}};
    (void)state;
    for (k = 0; k < 4; k++) {
        c = synth_cell_at(&g_site, spots[k][0], spots[k][1]);
        meas_cell(&g_site, c, 0.0, &m);
        for (i = 0; i < m.tags[0].n_aps; i++)
            m.tags[0].ap[i].rss_dbm -= 12.0f;
        /* without the offset */
        trk_tracker_cfg_default(&cfg);
        t = make(&cfg, &buf);
        upd(t, &m, 1.0, &o);
        moved += o.best.cell != c;
        free(buf);
        /* with it: body model none, tag offset -12 dB (subtracted from the readings) */
        trk_tracker_cfg_default(&cfg);
        trk_body_init(&body);
        assert_int_equal(trk_body_add_tag(&body, 1, TRK_MOUNT_CHEST, NULL), TRK_OK);
        body.tags[0].offset_db = -12.0f;
        assert_int_equal(trk_body_install(&body, &cfg), TRK_OK);
        assert_non_null(cfg.comp_fn);
        t = make(&cfg, &buf);
        assert_int_equal(trk_body_prepare(&body, &m), TRK_OK);
        upd(t, &m, 1.0, &o);
        assert_int_equal(o.best.cell, c);
        free(buf);
    }
    assert_true(moved >= 1); /* the offset matters for the start on this site */
}

/* n_nearest alone takes the APs the map puts strongest where the track is, not the strongest
 * readings: a far AP that suddenly reads strong (a reflection at the other end of the
 * building) is not even used, so it cannot move the output. */
static void test_nearest_ignores_a_strong_far_reading(void **state)
{
    synth_site_t office;
    trk_tracker_cfg_t cfg;
    trk_scratch_t *sc;
    void *sbuf, *ba, *bb;
    trk_tracker_t *a, *b;
    size_t sz;
    uint32_t i, far = 0;
    float best_d = 0.0f;
    rng_t ra = {3}, rb = {3};
    (void)state;
    assert_int_equal(synth_build_office(1.0f, &office), 0);
    assert_int_equal(trk_scratch_size(&office.site, &sz), TRK_OK);
    sbuf = malloc(sz);
    assert_int_equal(trk_scratch_init(sbuf, sz, &office.site, &sc), TRK_OK);
    trk_tracker_cfg_default(&cfg);
    cfg.n_strongest = 0;
    cfg.n_nearest = 10;
    assert_int_equal(trk_tracker_mem_size(&cfg, &sz), TRK_OK);
    ba = malloc(sz);
    bb = malloc(sz);
    assert_int_equal(trk_tracker_init(ba, sz, &cfg, &office.site, &a), TRK_OK);
    assert_int_equal(trk_tracker_init(bb, sz, &cfg, &office.site, &b), TRK_OK);
    for (i = 0; i < office.site.n_aps && i < TRK_MAX_MEAS_APS; i++) { /* the AP farthest from x 10 */
        float d = fabsf(office.site.aps[i].x - 10.0f);
        if (d > best_d) {
            best_d = d;
            far = i;
        }
    }
    for (i = 0; i < 8; i++) {
        trk_meas_t m;
        trk_update_out_t oa, ob;
        float x = 8.5f + (float)i * 0.5f;
        meas_at(&office, x, 8.5f, 2.0, &ra, (double)i, &m);
        memset(&oa, 0, sizeof oa);
        oa.smoothed = g_sm;
        oa.smoothed_cap = TRK_TRACKER_MAX_LAG + 1;
        assert_int_equal(trk_tracker_update(a, sc, &m, 1.0, &oa), TRK_OK);
        meas_at(&office, x, 8.5f, 2.0, &rb, (double)i, &m);
        if (i >= 4)
            m.tags[0].ap[far].rss_dbm = -30.0f;
        memset(&ob, 0, sizeof ob);
        ob.smoothed = g_sm;
        ob.smoothed_cap = TRK_TRACKER_MAX_LAG + 1;
        assert_int_equal(trk_tracker_update(b, sc, &m, 1.0, &ob), TRK_OK);
        assert_int_equal(ob.n_pairs, 10);
        if (i >= 4) {
            /* the far AP is not among the pairs: same pairs, same output */
            assert_float_equal(oa.rt.x, ob.rt.x, 1e-6);
            assert_float_equal(oa.rt.y, ob.rt.y, 1e-6);
        }
    }
    free(ba);
    free(bb);
    free(sbuf);
    synth_free(&office);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_are_v2),
        cmocka_unit_test(test_single_outlier_moves_rt_at_most_a_cell),
        cmocka_unit_test(test_implausible_reading_dropped_and_counted),
        cmocka_unit_test(test_stop_and_reverse_tracked),
        cmocka_unit_test(test_soft_rt_on_the_walkable_grid),
        cmocka_unit_test(test_gap_with_velocity),
        cmocka_unit_test(test_tag_offset_reaches_the_start),
        cmocka_unit_test(test_nearest_ignores_a_strong_far_reading),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
