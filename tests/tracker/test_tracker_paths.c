/* Tracker paths on the synthetic test site (tracker_fixture.h, the seed's settings): the exact
 * noiseless walk, equality with an unpruned offline Viterbi, walls and the step limit under heavy
 * noise, recovery from a wrong first room, and the start cells. */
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
        cmocka_unit_test(test_start_cells_geometry),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
