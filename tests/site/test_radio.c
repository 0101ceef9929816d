/* Radio models against hand-computed numbers; dominant path; survey fit. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include "trk/radio.h"
#include "fixture.h"
#include "compile_util.h"

static void test_free_space_hand_numbers(void **state)
{
    (void)state;
    /* 20 log10(2400) - 27.55 = 40.054 dB at 1 m; +20 dB per decade. */
    assert_float_equal(trk_pl_free_space(1.0f, 2400.0f), 40.054f, 0.001f);
    assert_float_equal(trk_pl_free_space(10.0f, 2400.0f), 60.054f, 0.001f);
    assert_float_equal(trk_pl_free_space(1.0f, 5200.0f), 46.77f, 0.01f);
}

static void test_seed_two_slope(void **state)
{
    trk_radio_params_t p = trk_radio_defaults();
    (void)state;
    /* Below the breakpoint it is free space with PL0 = 40.05. */
    assert_float_equal(trk_pl_seed_two_slope(5.0f, &p), 40.05f + 20.0f * log10f(5.0f), 1e-3f);
    /* Continuous at 10 m: both branches give 60.05 dB. */
    assert_float_equal(trk_pl_seed_two_slope(10.0f, &p), 60.05f, 1e-3f);
    assert_float_equal(trk_pl_seed_two_slope(10.0001f, &p), 60.05f, 2e-3f);
    /* 20 m: 40.05 + 52 log10(20) - 32 = 75.70 dB (seed eq. 4.3). */
    assert_float_equal(trk_pl_seed_two_slope(20.0f, &p), 75.704f, 2e-3f);
}

static void test_tgn(void **state)
{
    trk_radio_params_t p = trk_radio_defaults();
    (void)state;
    assert_float_equal(trk_pl_tgn(10.0f, &p), 60.054f, 1e-3f);
    /* FS(10 m) + 35 log10(2) = 60.054 + 10.536 */
    assert_float_equal(trk_pl_tgn(20.0f, &p), 70.590f, 2e-3f);
    p.tgn_bp_m = 5.0f; /* models A-C */
    assert_float_equal(trk_pl_tgn(10.0f, &p), 54.033f + 10.536f, 2e-3f);
}

static void test_multi_wall_adds_exactly_the_wall(void **state)
{
    fixture_t f;
    trk_site_store_t st;
    void *ws;
    float same, behind;
    (void)state;
    fx_two_rooms(&f);
    f.walls[0].material = 3; /* 7.3 dB */
    f.plan.n_doors = 0;
    f.plan.radio.model = TRK_RADIO_MULTI_WALL;
    ws = compile_or_die(&f.plan, &st);
    assert_non_null(ws);
    /* AP 1 at (2.5, 1): (2.5, 4) is 3 m away in the same room, (5.5, 1) 3 m away behind
     * the wall at x = 5. */
    assert_int_equal(trk_site_model_rss(&st.site, 0, 2.5f, 4.0f, 1.5f, 0, &same), TRK_OK);
    assert_int_equal(trk_site_model_rss(&st.site, 0, 5.5f, 1.0f, 1.5f, 0, &behind), TRK_OK);
    assert_float_equal(same - behind, 7.3f, 1e-4f);
    /* 3 m with gamma 2: -(40.05 + 20 log10 3) */
    assert_float_equal(same, -(40.05f + 20.0f * log10f(3.0f)), 1e-3f);
    free(ws);
}

static void test_radio_map_matches_point_model(void **state)
{
    fixture_t f;
    trk_site_store_t st;
    void *ws;
    uint32_t c, a;
    (void)state;
    fx_two_rooms(&f);
    f.plan.radio.model = TRK_RADIO_DOMINANT_PATH;
    ws = compile_or_die(&f.plan, &st);
    assert_non_null(ws);
    for (c = 0; c < st.site.n_cells; c++) {
        for (a = 0; a < st.site.n_aps; a++) {
            float v;
            assert_int_equal(
                trk_site_model_rss(&st.site, a, st.site.cells[c].x, st.site.cells[c].y, 1.5f, 0, &v), TRK_OK);
            assert_int_equal(trk_site_rss_raw(&st.site, c, (uint16_t)a), (int16_t)floor(v * 100.0 + 0.5));
        }
    }
    free(ws);
}

static void test_dominant_path_takes_the_door(void **state)
{
    fixture_t f;
    trk_site_store_t st;
    void *ws;
    float v, direct, via;
    double leg = sqrt(2.5 * 2.5 + 4.0 * 4.0), turn;
    (void)state;
    fx_two_rooms(&f);
    f.plan.radio.model = TRK_RADIO_DOMINANT_PATH;
    ws = compile_or_die(&f.plan, &st);
    assert_non_null(ws);
    /* AP 1 (2.5, 1) -> point (7.5, 1) behind the 40 dB wall. Direct: 5 m + 40 dB.
     * Via the door centre (5, 5): 2 legs of sqrt(2.5^2 + 4^2), 3 dB door, and a turn of
     * acos((2.5^2 - 4^2) / leg^2) costing 5 dB per 90 degrees. */
    turn = acos((2.5 * 2.5 - 16.0) / (leg * leg)) * 180.0 / 3.14159265358979;
    direct = 40.05f + 20.0f * log10f(5.0f) + 40.0f;
    via = (float)(40.05 + 20.0 * log10(2.0 * leg) + 3.0 + 5.0 * turn / 90.0);
    assert_true(via < direct);
    assert_int_equal(trk_site_model_rss(&st.site, 0, 7.5f, 1.0f, 1.5f, 0, &v), TRK_OK);
    assert_float_equal(-v, via, 0.01f);
    /* With a cheap wall the straight line wins again. */
    free(ws);
    f.mats[1].loss_db = 2.0f;
    ws = compile_or_die(&f.plan, &st);
    assert_non_null(ws);
    assert_int_equal(trk_site_model_rss(&st.site, 0, 7.5f, 1.0f, 1.5f, 0, &v), TRK_OK);
    assert_float_equal(-v, 40.05f + 20.0f * log10f(5.0f) + 2.0f, 0.01f);
    free(ws);
}

/* Brute force over door sequences of a 3-room plan: the sweep must find the minimum. */
static double path_pl(const fixture_t *f, const trk_pt_t *pts, int n, double add)
{
    double len = 0.0, loss = add;
    int i;
    for (i = 0; i + 1 < n; i++) {
        double dx = pts[i + 1].x - pts[i].x, dy = pts[i + 1].y - pts[i].y;
        len += sqrt(dx * dx + dy * dy);
        if (i > 0) {
            double ax = pts[i].x - pts[i - 1].x, ay = pts[i].y - pts[i - 1].y;
            double c = (ax * dx + ay * dy) / (sqrt(ax * ax + ay * ay) * sqrt(dx * dx + dy * dy));
            if (c > 1)
                c = 1;
            if (c < -1)
                c = -1;
            loss += f->plan.radio.interaction_db_per_90 * acos(c) * 2.0 / 3.14159265358979;
        }
    }
    return f->plan.radio.pl0_db + 20.0 * log10(len) + loss;
}

static void test_dominant_path_two_doors_global_minimum(void **state)
{
    fixture_t f;
    trk_site_store_t st;
    void *ws;
    trk_pt_t seq[4];
    float v;
    double best;
    (void)state;
    /* Rooms [0,5] [5,10] [10,15] x [0,6]; thick walls at x=5 and x=10 with doors near the
     * top (y 4.5..5.5) and the bottom (y 0.5..1.5) respectively. AP in the west room at
     * (2.5, 3), target in the east room at (12.5, 3). */
    fx_init(&f);
    fx_room(&f, "w", 0, 0, 5, 6);
    fx_room(&f, "m", 5, 0, 10, 6);
    fx_room(&f, "e", 10, 0, 15, 6);
    fx_wall(&f, 5, 0, 5, 6, 1);
    fx_wall(&f, 10, 0, 10, 6, 1);
    fx_door(&f, 5, 4.5f, 5, 5.5f, 2);
    fx_door(&f, 10, 0.5f, 10, 1.5f, 2);
    fx_ap(&f, 1, 2.5f, 3.0f, 1.5f);
    f.plan.radio.model = TRK_RADIO_DOMINANT_PATH;
    ws = compile_or_die(&f.plan, &st);
    assert_non_null(ws);
    seq[0].x = 2.5f;
    seq[0].y = 3.0f;
    seq[1].x = 5.0f;
    seq[1].y = 5.0f;
    seq[2].x = 10.0f;
    seq[2].y = 1.0f;
    seq[3].x = 12.5f;
    seq[3].y = 3.0f;
    best = path_pl(&f, seq, 4, 6.0); /* both doors */
    {
        trk_pt_t direct[2];
        direct[0] = seq[0];
        direct[1] = seq[3];
        if (path_pl(&f, direct, 2, 80.0) < best) /* through both walls */
            best = path_pl(&f, direct, 2, 80.0);
    }
    assert_int_equal(trk_site_model_rss(&st.site, 0, 12.5f, 3.0f, 1.5f, 0, &v), TRK_OK);
    assert_float_equal(-v, best, 0.01f);
    free(ws);
}

static void test_survey_reproduces_planted_model(void **state)
{
    fixture_t f;
    trk_site_store_t st;
    trk_survey_t sv;
    trk_pt_t pts[60];
    uint8_t fl[60];
    float rss[60 * 2];
    void *ws;
    uint32_t i, a, c;
    const float pl0[2] = {45.0f, 38.0f}, g[2] = {2.7f, 3.3f};
    (void)state;
    fx_two_rooms(&f);
    f.plan.radio.model = TRK_RADIO_SURVEY;
    for (i = 0; i < 60; i++) {
        pts[i].x = 0.5f + (float)(i % 10);
        pts[i].y = 0.5f + (float)(i / 10);
        fl[i] = 0;
        for (a = 0; a < 2; a++) {
            double d = sqrt(pow(pts[i].x - f.aps[a].x, 2) + pow(pts[i].y - f.aps[a].y, 2));
            if (d < 0.1)
                d = 0.1;
            rss[i * 2 + a] = (float)(-(pl0[a] + 10.0 * g[a] * log10(d)));
        }
    }
    rss[5 * 2 + 1] = NAN; /* a point that did not hear AP 2 */
    sv.n_points = 60;
    sv.pts = pts;
    sv.floors = fl;
    sv.rss = rss;
    f.plan.survey = &sv;
    ws = compile_or_die(&f.plan, &st);
    assert_non_null(ws);
    for (a = 0; a < 2; a++) {
        assert_float_equal(st.aux.fit[a].pl0_db, pl0[a], 0.01f);
        assert_float_equal(st.aux.fit[a].gamma, g[a], 0.001f);
        assert_true(st.aux.fit[a].rmse_db < 0.01f);
    }
    assert_int_equal(st.aux.fit[1].n_used, 59);
    for (c = 0; c < st.site.n_cells; c++) {
        for (a = 0; a < 2; a++) {
            double d =
                sqrt(pow(st.site.cells[c].x - f.aps[a].x, 2) + pow(st.site.cells[c].y - f.aps[a].y, 2));
            double want = -(pl0[a] + 10.0 * g[a] * log10(d < 0.1 ? 0.1 : d));
            assert_float_equal(trk_site_rss_raw(&st.site, c, (uint16_t)a) / 100.0, want, 0.02);
        }
    }
    free(ws);
}

static void test_survey_residuals_are_interpolated(void **state)
{
    fixture_t f;
    trk_site_store_t st;
    trk_survey_t sv;
    trk_pt_t pts[40];
    uint8_t fl[40];
    float rss[40 * 2], v;
    void *ws;
    uint32_t i, a;
    (void)state;
    fx_two_rooms(&f);
    f.plan.radio.model = TRK_RADIO_SURVEY;
    f.plan.radio.survey_idw_radius_m = 1.2f;
    for (i = 0; i < 40; i++) {
        pts[i].x = 0.25f + 0.25f * (float)(i % 40) * 1.0f;
        pts[i].y = 3.0f;
        fl[i] = 0;
        for (a = 0; a < 2; a++) {
            double d = fabs(pts[i].x - f.aps[a].x) + 2.0;
            rss[i * 2 + a] = (float)(-(40.0 + 20.0 * log10(d)));
        }
    }
    /* One point measured 6 dB stronger than the model: the map reproduces it there. */
    rss[20 * 2 + 0] += 6.0f;
    sv.n_points = 40;
    sv.pts = pts;
    sv.floors = fl;
    sv.rss = rss;
    f.plan.survey = &sv;
    ws = compile_or_die(&f.plan, &st);
    assert_non_null(ws);
    assert_int_equal(trk_site_model_rss(&st.site, 0, pts[20].x, pts[20].y, 1.5f, 0, &v), TRK_OK);
    assert_float_equal(v, rss[20 * 2 + 0], 0.05f);
    free(ws);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_free_space_hand_numbers),
        cmocka_unit_test(test_seed_two_slope),
        cmocka_unit_test(test_tgn),
        cmocka_unit_test(test_multi_wall_adds_exactly_the_wall),
        cmocka_unit_test(test_radio_map_matches_point_model),
        cmocka_unit_test(test_dominant_path_takes_the_door),
        cmocka_unit_test(test_dominant_path_two_doors_global_minimum),
        cmocka_unit_test(test_survey_reproduces_planted_model),
        cmocka_unit_test(test_survey_residuals_are_interpolated),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
