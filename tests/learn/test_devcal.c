/* Fast device-offset calibration jointly with the position (trk/devcal.h, issue 14 item 1). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "trk/devcal.h"
#include "trk/tracker.h"
#include "learn_fixture.h"

#define WALK_CAP 1000
#define OFFSET_DB 16.0f

/* Deterministic noise, roughly N(0, sd): sum of 4 uniforms from an LCG. */
static float noise(uint32_t *s, float sd)
{
    float u = 0.0f;
    int i;
    for (i = 0; i < 4; i++) {
        *s = *s * 1664525u + 1013904223u;
        u += (float)(*s >> 8) / 16777216.0f - 0.5f;
    }
    return u * sd * 1.732f;
}

/* The fixture walk, readings OFFSET_DB low (a weak tag) plus 2 dB noise; room offsets of
 * +-3 dB come with the fixture. Returns the count; true cells in cells[]. */
static uint32_t weak_walk(const trk_site_t *site, trk_meas_t *m, uint32_t *cells)
{
    uint32_t n = lf_walk(site, 2, OFFSET_DB, m, cells, WALK_CAP), i, k, seed = 12345u;
    for (i = 0; i < n; i++)
        for (k = 0; k < m[i].tags[0].n_aps; k++)
            m[i].tags[0].ap[k].rss_dbm += noise(&seed, 2.0f);
    return n;
}

static void test_converges_within_20_windows(void **state)
{
    lf_site_t s;
    trk_meas_t *m = calloc(WALK_CAP, sizeof *m);
    uint32_t n, i;
    trk_devcal_t d;
    trk_devcal_cfg_t cfg;
    trk_devcal_est_t e;
    (void)state;
    assert_non_null(m);
    assert_int_equal(lf_site_build(&s), 0);
    n = weak_walk(&s.store.site, m, NULL);
    assert_true(n > 40);
    trk_devcal_cfg_default(&cfg);
    assert_int_equal(trk_devcal_init(&d, &cfg), TRK_OK);
    assert_int_equal(trk_devcal_get(&d, &e), TRK_E_EMPTY);
    for (i = 0; i < 20; i++) {
        uint8_t used = 0;
        assert_int_equal(trk_devcal_add(&d, &s.store.site, &m[i], 0, &used), TRK_OK);
        assert_int_equal(used, 1);
    }
    assert_int_equal(trk_devcal_get(&d, &e), TRK_OK);
    assert_int_equal(e.n_windows, 20);
    assert_int_equal(e.at_edge, 0);
    /* +-3 dB room offsets and 2 dB noise on 5 APs: within 1.5 dB after 20 windows. */
    assert_true(fabsf(e.offset_db - OFFSET_DB) < 1.5f);
    assert_true(e.spread_db > 0.0f && e.spread_db < 1.5f);
    /* The rest of the walk keeps it there. */
    for (; i < n; i++)
        assert_int_equal(trk_devcal_add(&d, &s.store.site, &m[i], 0, NULL), TRK_OK);
    assert_int_equal(trk_devcal_get(&d, &e), TRK_OK);
    assert_true(fabsf(e.offset_db - OFFSET_DB) < 1.0f);
    lf_site_free(&s);
    free(m);
}

/* Mean tracking error [m] over windows [from, n) with a calibration per window: mode 0 none,
 * 1 the true offset, 2 the online estimate (what trackd does: each window is corrected with
 * the estimate that includes it). */
static double track_err(const trk_site_t *site, const trk_meas_t *m, const uint32_t *cells, uint32_t n,
                        uint32_t from, int mode)
{
    trk_tracker_cfg_t tc;
    size_t tn, sn;
    void *tb, *sb;
    trk_tracker_t *t;
    trk_scratch_t *sc;
    trk_position_t sm[TRK_TRACKER_MAX_LAG + 1];
    trk_devcal_t d;
    trk_devcal_cfg_t dc;
    double sum = 0.0;
    uint32_t i, k, cnt = 0;
    trk_tracker_cfg_default(&tc);
    assert_int_equal(trk_tracker_mem_size(&tc, &tn), TRK_OK);
    assert_int_equal(trk_scratch_size(site, &sn), TRK_OK);
    tb = malloc(tn);
    sb = malloc(sn);
    assert_non_null(tb);
    assert_non_null(sb);
    assert_int_equal(trk_tracker_init(tb, tn, &tc, site, &t), TRK_OK);
    assert_int_equal(trk_scratch_init(sb, sn, site, &sc), TRK_OK);
    trk_devcal_cfg_default(&dc);
    assert_int_equal(trk_devcal_init(&d, &dc), TRK_OK);
    for (i = 0; i < n; i++) {
        trk_meas_t w = m[i];
        trk_update_out_t out;
        float b = 0.0f;
        if (mode == 1)
            b = OFFSET_DB;
        if (mode == 2) {
            trk_devcal_est_t e;
            assert_int_equal(trk_devcal_add(&d, site, &m[i], 0, NULL), TRK_OK);
            assert_int_equal(trk_devcal_get(&d, &e), TRK_OK);
            b = e.offset_db;
        }
        for (k = 0; k < w.tags[0].n_aps; k++)
            w.tags[0].ap[k].rss_dbm += b;
        memset(&out, 0, sizeof out);
        out.smoothed = sm;
        out.smoothed_cap = TRK_TRACKER_MAX_LAG + 1;
        assert_int_equal(trk_tracker_update(t, sc, &w, i ? 1.0 : 0.0, &out), TRK_OK);
        if (i >= from && out.has_rt) {
            double dx = out.rt.x - site->cells[cells[i]].x, dy = out.rt.y - site->cells[cells[i]].y;
            sum += sqrt(dx * dx + dy * dy);
            cnt++;
        }
    }
    free(tb);
    free(sb);
    assert_true(cnt > 0);
    return sum / cnt;
}

/* From window 20 on, tracking with the online estimate is as good as with the true offset. */
static void test_tracking_as_with_known_offset(void **state)
{
    lf_site_t s;
    trk_meas_t *m = calloc(WALK_CAP, sizeof *m);
    uint32_t *cells = calloc(WALK_CAP, sizeof *cells);
    uint32_t n;
    double e_none, e_known, e_est;
    (void)state;
    assert_non_null(m);
    assert_non_null(cells);
    assert_int_equal(lf_site_build(&s), 0);
    n = weak_walk(&s.store.site, m, cells);
    e_none = track_err(&s.store.site, m, cells, n, 20, 0);
    e_known = track_err(&s.store.site, m, cells, n, 20, 1);
    e_est = track_err(&s.store.site, m, cells, n, 20, 2);
    print_message("mean error from window 20: uncalibrated %.2f m, known offset %.2f m, "
                  "online estimate %.2f m\n",
                  e_none, e_known, e_est);
    /* The setup must show the problem: uncalibrated is clearly worse. */
    assert_true(e_none > e_known * 1.3);
    assert_true(e_est <= e_known * 1.10 + 0.05);
    lf_site_free(&s);
    free(m);
    free(cells);
}

static void test_grid_edge_forget_and_args(void **state)
{
    lf_site_t s;
    trk_meas_t *m = calloc(WALK_CAP, sizeof *m);
    trk_devcal_t d;
    trk_devcal_cfg_t cfg;
    trk_devcal_est_t e;
    trk_meas_t two;
    uint32_t n, i;
    uint8_t used = 9;
    (void)state;
    assert_non_null(m);
    assert_int_equal(lf_site_build(&s), 0);
    n = weak_walk(&s.store.site, m, NULL);
    /* A grid that does not contain the offset: the estimate sits on its edge and says so. */
    trk_devcal_cfg_default(&cfg);
    cfg.min_db = -10.0f;
    cfg.max_db = 10.0f;
    assert_int_equal(trk_devcal_init(&d, &cfg), TRK_OK);
    assert_int_equal(d.n_cand, 21);
    for (i = 0; i < 10; i++)
        assert_int_equal(trk_devcal_add(&d, &s.store.site, &m[i], 0, NULL), TRK_OK);
    assert_int_equal(trk_devcal_get(&d, &e), TRK_OK);
    assert_int_equal(e.at_edge, 1);
    assert_true(e.offset_db == 10.0f);
    /* Two known APs: skipped and counted. */
    trk_meas_clear(&two, 1, 0.0);
    assert_int_equal(trk_meas_add(&two, 0, 7, 101, -60.0f), TRK_OK);
    assert_int_equal(trk_meas_add(&two, 0, 7, 102, -70.0f), TRK_OK);
    assert_int_equal(trk_meas_add(&two, 0, 7, 9999, -50.0f), TRK_OK);
    trk_devcal_reset(&d);
    assert_int_equal(trk_devcal_add(&d, &s.store.site, &two, 0, &used), TRK_OK);
    assert_int_equal(used, 0);
    assert_int_equal(d.n_skipped, 1);
    assert_int_equal(trk_devcal_get(&d, &e), TRK_E_EMPTY);
    /* Forgetting: after the tag's offset changes by 8 dB, a forgetting profile follows. */
    trk_devcal_cfg_default(&cfg);
    cfg.forget = 0.8f;
    assert_int_equal(trk_devcal_init(&d, &cfg), TRK_OK);
    for (i = 0; i < n; i++) {
        trk_meas_t w = m[i];
        uint32_t k;
        if (i >= n / 2)
            for (k = 0; k < w.tags[0].n_aps; k++)
                w.tags[0].ap[k].rss_dbm -= 8.0f;
        assert_int_equal(trk_devcal_add(&d, &s.store.site, &w, 0, NULL), TRK_OK);
    }
    assert_int_equal(trk_devcal_get(&d, &e), TRK_OK);
    assert_true(fabsf(e.offset_db - (OFFSET_DB + 8.0f)) < 2.0f);
    /* A prior (a restored calibration) is the estimate before any window, and windows move it. */
    trk_devcal_cfg_default(&cfg);
    assert_int_equal(trk_devcal_init(&d, &cfg), TRK_OK);
    assert_int_equal(trk_devcal_prior(&d, 3.3f, 1.0f), TRK_OK);
    assert_int_equal(trk_devcal_get(&d, &e), TRK_OK);
    assert_true(fabsf(e.offset_db - 3.3f) < 0.05f);
    assert_true(fabsf(e.spread_db - 1.0f) < 0.05f);
    assert_int_equal(e.n_windows, 0);
    for (i = 0; i < 20; i++)
        assert_int_equal(trk_devcal_add(&d, &s.store.site, &m[i], 0, NULL), TRK_OK);
    assert_int_equal(trk_devcal_get(&d, &e), TRK_OK);
    assert_true(e.offset_db > 10.0f);
    assert_int_equal(trk_devcal_prior(&d, NAN, 1.0f), TRK_E_ARG);
    assert_int_equal(trk_devcal_prior(&d, 0.0f, 0.0f), TRK_E_ARG);
    /* Argument errors. */
    cfg.step_db = 0.0f;
    assert_int_equal(trk_devcal_init(&d, &cfg), TRK_E_ARG);
    trk_devcal_cfg_default(&cfg);
    cfg.step_db = 0.5f; /* 161 candidates */
    assert_int_equal(trk_devcal_init(&d, &cfg), TRK_E_RANGE);
    trk_devcal_cfg_default(&cfg);
    cfg.min_pairs = 1;
    assert_int_equal(trk_devcal_init(&d, &cfg), TRK_E_ARG);
    trk_devcal_cfg_default(&cfg);
    assert_int_equal(trk_devcal_init(&d, &cfg), TRK_OK);
    assert_int_equal(trk_devcal_add(&d, &s.store.site, &m[0], 1, NULL), TRK_E_ARG);
    assert_int_equal(trk_devcal_add(NULL, &s.store.site, &m[0], 0, NULL), TRK_E_ARG);
    two.tags[0].ap[0].rss_dbm = NAN;
    assert_int_equal(trk_devcal_add(&d, &s.store.site, &two, 0, NULL), TRK_E_ARG);
    assert_int_equal(trk_devcal_get(&d, NULL), TRK_E_ARG);
    lf_site_free(&s);
    free(m);
}

/* The profile by its definition, one candidate at a time, every sum in full: the estimator
 * (candidates in groups, sums stopped once no candidate of a group can improve) must give
 * the same floats, bit for bit, for the same readings. */
static void ref_add(const trk_devcal_t *d, const trk_site_t *site, const trk_meas_tag_t *tg, float *prof)
{
    float rss[TRK_MAX_MEAS_APS], clip2 = d->cfg.clip_db * d->cfg.clip_db;
    uint16_t ap[TRK_MAX_MEAS_APS];
    uint32_t n = 0, i, k, c;
    for (i = 0; i < tg->n_aps; i++) {
        uint32_t a, j;
        float v;
        if (trk_site_ap_index(site, tg->ap[i].ap_id, &a) != TRK_OK)
            continue;
        v = tg->ap[i].rss_dbm + site->aps[a].offset_db;
        for (j = n; j > 0 && rss[j - 1] < v; j--) {
            rss[j] = rss[j - 1];
            ap[j] = ap[j - 1];
        }
        rss[j] = v;
        ap[j] = (uint16_t)a;
        n++;
    }
    if (d->cfg.n_strongest && n > d->cfg.n_strongest)
        n = d->cfg.n_strongest;
    if (n < d->cfg.min_pairs)
        return;
    for (k = 0; k < d->n_cand; k++) {
        float b = d->cfg.min_db + (float)k * d->cfg.step_db, best = INFINITY;
        for (c = 0; c < site->n_cells; c++) {
            float cost = 0.0f;
            for (i = 0; i < n; i++) {
                int16_t v = trk_site_rss_raw(site, c, ap[i]);
                float ref = v == TRK_RSS_NONE ? d->cfg.missing_rss_dbm : (float)v / TRK_RSS_SCALE, e;
                if (d->cfg.floor_dbm > -1000.0f) {
                    float fl = d->cfg.floor_dbm + b;
                    e = rss[i] + b - (ref > fl ? ref : fl);
                    e *= e;
                    cost += clip2 > 0.0f && e > clip2 ? clip2 : e;
                } else {
                    e = (rss[i] - ref) + b;
                    e *= e;
                    cost += e < clip2 ? e : clip2;
                }
            }
            if (cost < best)
                best = cost;
        }
        prof[k] = prof[k] * d->cfg.forget + best * (1.0f / (2.0f * d->cfg.sigma_db * d->cfg.sigma_db));
    }
}

static void test_profile_as_defined(void **state)
{
    lf_site_t s;
    trk_meas_t *m = calloc(WALK_CAP, sizeof *m);
    uint32_t n, i, v;
    (void)state;
    assert_non_null(m);
    assert_int_equal(lf_site_build(&s), 0);
    n = weak_walk(&s.store.site, m, NULL);
    assert_true(n > 40);
    /* the default; a grid of 29 candidates (not whole groups) with forgetting; the floor with
     * and without the clip; the 3 strongest readings only */
    for (v = 0; v < 5; v++) {
        trk_devcal_t d;
        trk_devcal_cfg_t cfg;
        float prof[TRK_DEVCAL_MAX_CAND];
        trk_devcal_cfg_default(&cfg);
        if (v == 1) {
            cfg.min_db = -10.0f;
            cfg.max_db = 10.0f;
            cfg.step_db = 0.7f;
            cfg.forget = 0.9f;
        }
        if (v == 2 || v == 3)
            cfg.floor_dbm = -80.0f;
        if (v == 3)
            cfg.clip_db = 0.0f;
        if (v == 4)
            cfg.n_strongest = 3;
        assert_int_equal(trk_devcal_init(&d, &cfg), TRK_OK);
        memset(prof, 0, sizeof prof);
        for (i = 0; i < 40; i++) {
            assert_int_equal(trk_devcal_add(&d, &s.store.site, &m[i], 0, NULL), TRK_OK);
            ref_add(&d, &s.store.site, &m[i].tags[0], prof);
        }
        assert_memory_equal(d.prof, prof, d.n_cand * sizeof prof[0]);
    }
    lf_site_free(&s);
    free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_converges_within_20_windows),
        cmocka_unit_test(test_tracking_as_with_known_offset),
        cmocka_unit_test(test_grid_edge_forget_and_args),
        cmocka_unit_test(test_profile_as_defined),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
