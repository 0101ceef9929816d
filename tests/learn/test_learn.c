/* Unsupervised learning (seed sec. 4.4): planted room offsets, untouched rooms, convergence,
 * learned site files with provenance. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "trk/learn.h"
#include "trk/sitefile.h"
#include "learn_fixture.h"

#define WALK_CAP 1000

typedef struct ctx {
    lf_site_t s;
    trk_meas_t *meas;
    uint32_t n;
    trk_learn_cfg_t cfg;
    void *ws;
    float off[LF_ROOMS * LF_APS];
    int16_t *rss;
} ctx_t;

static int setup(void **state)
{
    ctx_t *c = calloc(1, sizeof *c);
    size_t need = 0;
    if (!c || lf_site_build(&c->s) != 0)
        return -1;
    c->meas = calloc(WALK_CAP, sizeof *c->meas);
    if (!c->meas)
        return -1;
    c->n = lf_walk(&c->s.store.site, 3, 0.0f, c->meas, NULL, WALK_CAP);
    trk_learn_cfg_default(&c->cfg);
    if (trk_learn_ws_size(&c->s.store.site, &c->cfg, &need) != TRK_OK)
        return -1;
    c->ws = malloc(need);
    c->rss = calloc((size_t)c->s.store.site.n_cells * LF_APS, sizeof *c->rss);
    if (!c->ws || !c->rss)
        return -1;
    *state = c;
    return 0;
}

static int teardown(void **state)
{
    ctx_t *c = *state;
    lf_site_free(&c->s);
    free(c->meas);
    free(c->ws);
    free(c->rss);
    free(c);
    return 0;
}

static size_t ws_len(const ctx_t *c)
{
    size_t need = 0;
    assert_int_equal(trk_learn_ws_size(&c->s.store.site, &c->cfg, &need), TRK_OK);
    return need;
}

static void test_fixture_walk(void **state)
{
    ctx_t *c = *state;
    const trk_site_t *s = &c->s.store.site;
    assert_int_equal(s->n_rooms, LF_ROOMS);
    assert_int_equal(s->n_aps, LF_APS);
    assert_true(c->n > 90);
    assert_true(c->n < WALK_CAP);
}

static void test_recovers_planted_offsets(void **state)
{
    ctx_t *c = *state;
    const trk_site_t *s = &c->s.store.site;
    trk_learn_walk_t w = {c->meas, c->n};
    trk_learn_stats_t st;
    uint32_t r, a;
    memset(c->off, 0, sizeof c->off);
    assert_int_equal(trk_learn_run(s, &c->cfg, &w, 1, c->ws, ws_len(c), c->off, c->rss, &st), TRK_OK);
    for (r = 0; r < LF_ROOMS; r++) {
        if (r == 2)
            continue;
        for (a = 0; a < LF_APS; a++)
            assert_true(fabsf(c->off[r * LF_APS + a] - lf_planted(r, a)) < 0.3f);
    }
    assert_int_equal(st.n_rooms, 3);
    assert_int_equal(st.n_learned, 3 * LF_APS);
    assert_true(st.n_positions >= c->n - 1);
    /* Noiseless: the learned map explains the walk (the last pass ran on the learned map). */
    assert_true(st.mse_db2 < 0.05);
}

static void test_room_without_data_untouched(void **state)
{
    ctx_t *c = *state;
    const trk_site_t *s = &c->s.store.site;
    trk_learn_walk_t w = {c->meas, c->n};
    uint32_t a, cell;
    for (a = 0; a < LF_ROOMS * LF_APS; a++)
        c->off[a] = 0.0f;
    for (a = 0; a < LF_APS; a++)
        c->off[2 * LF_APS + a] = 1.25f * (float)a - 2.0f; /* an earlier learning of room c */
    assert_int_equal(trk_learn_run(s, &c->cfg, &w, 1, c->ws, ws_len(c), c->off, c->rss, NULL), TRK_OK);
    for (a = 0; a < LF_APS; a++)
        assert_true(c->off[2 * LF_APS + a] == 1.25f * (float)a - 2.0f);
    /* The map of room c is base + its old offsets, nothing else. */
    for (cell = 0; cell < s->n_cells; cell++) {
        if (s->cells[cell].room != 2)
            continue;
        for (a = 0; a < LF_APS; a++) {
            int16_t b = trk_site_rss_raw(s, cell, (uint16_t)a);
            int16_t v = c->rss[cell * LF_APS + a];
            if (b == TRK_RSS_NONE)
                assert_int_equal(v, TRK_RSS_NONE);
            else
                assert_int_equal(v, b + (int)lroundf((1.25f * (float)a - 2.0f) * 100.0f));
        }
    }
}

static void test_no_walks_changes_nothing(void **state)
{
    ctx_t *c = *state;
    const trk_site_t *s = &c->s.store.site;
    trk_learn_stats_t st;
    uint32_t i;
    memset(c->off, 0, sizeof c->off);
    assert_int_equal(trk_learn_run(s, &c->cfg, NULL, 0, c->ws, ws_len(c), c->off, c->rss, &st), TRK_OK);
    assert_int_equal(st.iterations, 1);
    assert_int_equal(st.converged, 1);
    assert_int_equal(st.n_learned, 0);
    for (i = 0; i < LF_ROOMS * LF_APS; i++)
        assert_true(c->off[i] == 0.0f);
    assert_memory_equal(c->rss, s->rss, (size_t)s->n_cells * LF_APS * sizeof *c->rss);
}

static void test_stops_on_convergence(void **state)
{
    ctx_t *c = *state;
    const trk_site_t *s = &c->s.store.site;
    trk_learn_walk_t w = {c->meas, c->n};
    trk_learn_stats_t st, st1;
    float off1[LF_ROOMS * LF_APS];
    memset(c->off, 0, sizeof c->off);
    assert_int_equal(trk_learn_run(s, &c->cfg, &w, 1, c->ws, ws_len(c), c->off, c->rss, &st), TRK_OK);
    print_message("walk %u updates: %u iterations, last change %.3f dB, mse %.4f dB^2\n", c->n, st.iterations,
                  (double)st.last_change_db, st.mse_db2);
    assert_int_equal(st.converged, 1);
    assert_true(st.iterations >= 2); /* the first change is the planted offsets */
    assert_true(st.iterations < c->cfg.max_iter);
    assert_true(st.last_change_db <= c->cfg.tol_db);
    /* A second run starting from the result converges at once and keeps it. */
    memcpy(off1, c->off, sizeof off1);
    assert_int_equal(trk_learn_run(s, &c->cfg, &w, 1, c->ws, ws_len(c), c->off, c->rss, &st1), TRK_OK);
    assert_int_equal(st1.iterations, 1);
    assert_int_equal(st1.converged, 1);
    /* max_iter bounds the loop. */
    memset(c->off, 0, sizeof c->off);
    c->cfg.max_iter = 1;
    assert_int_equal(trk_learn_run(s, &c->cfg, &w, 1, c->ws, ws_len(c), c->off, c->rss, &st1), TRK_OK);
    c->cfg.max_iter = TRK_LEARN_DEFAULT_MAX_ITER;
    assert_int_equal(st1.iterations, 1);
    assert_int_equal(st1.converged, 0);
    assert_true(st1.last_change_db > 1.0f);
}

static void test_score_prefers_learned_map(void **state)
{
    ctx_t *c = *state;
    trk_site_t learned = c->s.store.site;
    trk_learn_walk_t w = {c->meas, c->n};
    trk_learn_stats_t before, after;
    memset(c->off, 0, sizeof c->off);
    assert_int_equal(trk_learn_run(&c->s.store.site, &c->cfg, &w, 1, c->ws, ws_len(c), c->off, c->rss, NULL),
                     TRK_OK);
    learned.rss = c->rss;
    assert_int_equal(trk_learn_score(&c->s.store.site, &c->cfg, &w, 1, c->ws, ws_len(c), &before), TRK_OK);
    assert_int_equal(trk_learn_score(&learned, &c->cfg, &w, 1, c->ws, ws_len(c), &after), TRK_OK);
    assert_true(before.mse_db2 > 1.0);
    assert_true(after.mse_db2 < 0.05);
    assert_int_equal(before.n_readings, after.n_readings);
    assert_int_equal(trk_learn_score(&learned, &c->cfg, NULL, 0, c->ws, ws_len(c), &after), TRK_E_EMPTY);
}

static void test_args(void **state)
{
    ctx_t *c = *state;
    const trk_site_t *s = &c->s.store.site;
    trk_learn_walk_t w = {c->meas, c->n};
    trk_learn_cfg_t bad = c->cfg;
    size_t need = ws_len(c);
    assert_int_equal(trk_learn_run(s, &c->cfg, &w, 1, c->ws, need - 8, c->off, c->rss, NULL), TRK_E_NOMEM);
    assert_int_equal(trk_learn_run(s, &c->cfg, &w, 1, (char *)c->ws + 4, need, c->off, c->rss, NULL),
                     TRK_E_ARG);
    bad.max_iter = 0;
    assert_int_equal(trk_learn_cfg_check(&bad), TRK_E_ARG);
    bad = c->cfg;
    bad.tol_db = -1.0f;
    assert_int_equal(trk_learn_cfg_check(&bad), TRK_E_ARG);
    c->off[0] = NAN;
    assert_int_equal(trk_learn_apply(s, c->off, c->rss), TRK_E_ARG);
    c->off[0] = 0.0f;
    assert_int_equal(trk_learn_apply(s, c->off, (int16_t *)(uintptr_t)s->rss), TRK_E_ARG);
}

static void test_sitefile_provenance(void **state)
{
    ctx_t *c = *state;
    trk_site_t learned = c->s.store.site;
    trk_learn_walk_t w = {c->meas, c->n};
    trk_learn_prov_t prov, back;
    trk_site_store_t st;
    size_t need = 0, plain = 0, wr = 0;
    uint64_t *buf;
    float offs[LF_ROOMS * LF_APS];
    uint32_t n_off = 0;
    memset(c->off, 0, sizeof c->off);
    assert_int_equal(trk_learn_run(&c->s.store.site, &c->cfg, &w, 1, c->ws, ws_len(c), c->off, c->rss, NULL),
                     TRK_OK);
    learned.rss = c->rss;
    memset(&prov, 0, sizeof prov);
    prov.base_crc = 0x12345678u;
    prov.iterations = 3;
    prov.converged = 1;
    prov.n_walks = 1;
    prov.n_readings = 4242;
    prov.created_unix_s = 1765620000;
    prov.calib_a = 1.0f;
    prov.calib_b = -3.5f;
    prov.mse_before_db2 = 9.0f;
    prov.mse_after_db2 = 0.01f;
    strcpy(prov.tool, "test_learn");
    strcpy(prov.base, "fixture.trksite");
    memset(prov.source, 'x', sizeof prov.source); /* no NUL: must be cut, not overrun */
    assert_int_equal(trk_learn_sitefile_size(&learned, 1, &need), TRK_OK);
    assert_int_equal(trk_sitefile_size(&learned, &plain), TRK_OK);
    assert_true(need > plain);
    buf = calloc(need / 8 + 1, 8);
    assert_non_null(buf);
    assert_int_equal(trk_learn_sitefile_write(&learned, &prov, c->off, buf, need - 1, &wr), TRK_E_NOMEM);
    assert_int_equal(trk_learn_sitefile_write(&learned, &prov, c->off, buf, need, &wr), TRK_OK);
    assert_int_equal(wr, need);
    /* The ordinary loader accepts it and maps the learned map. */
    assert_int_equal(trk_sitefile_load(buf, wr, &st), TRK_OK);
    assert_int_equal(st.site.n_cells, learned.n_cells);
    assert_memory_equal(st.site.rss, c->rss, (size_t)learned.n_cells * LF_APS * sizeof(int16_t));
    assert_int_equal(((const unsigned char *)buf)[10], 1); /* minor version 1 */
    assert_int_equal(trk_learn_prov_read(buf, wr, &back, offs, LF_ROOMS * LF_APS, &n_off), TRK_OK);
    assert_int_equal(n_off, LF_ROOMS * LF_APS);
    assert_memory_equal(offs, c->off, sizeof offs);
    assert_int_equal(back.base_crc, 0x12345678u);
    assert_int_equal(back.iterations, 3);
    assert_int_equal(back.n_readings, 4242);
    assert_int_equal(back.created_unix_s, 1765620000);
    assert_true(back.calib_b == -3.5f);
    assert_string_equal(back.tool, "test_learn");
    assert_string_equal(back.base, "fixture.trksite");
    assert_int_equal(strlen(back.source), TRK_PROV_TEXT_MAX - 1);
    assert_int_equal(trk_learn_prov_read(buf, wr, &back, offs, 3, &n_off), TRK_E_NOMEM);
    /* Damage is caught by the site file's CRC. */
    ((unsigned char *)buf)[wr - 20] ^= 0x40;
    assert_int_equal(trk_sitefile_load(buf, wr, &st), TRK_E_CHECKSUM);
    /* A compiled (not learned) file has no provenance. */
    assert_int_equal(trk_sitefile_write(&c->s.store.site, buf, need, &wr), TRK_OK);
    assert_int_equal(trk_learn_prov_read(buf, wr, &back, NULL, 0, NULL), TRK_E_NOTFOUND);
    /* Without offsets: one section only. */
    assert_int_equal(trk_learn_sitefile_size(&learned, 0, &need), TRK_OK);
    assert_int_equal(trk_learn_sitefile_write(&learned, &prov, NULL, buf, need, &wr), TRK_OK);
    assert_int_equal(trk_sitefile_load(buf, wr, &st), TRK_OK);
    assert_int_equal(trk_learn_prov_read(buf, wr, &back, offs, 0, &n_off), TRK_OK);
    assert_int_equal(n_off, 0);
    free(buf);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fixture_walk),
        cmocka_unit_test(test_recovers_planted_offsets),
        cmocka_unit_test(test_room_without_data_untouched),
        cmocka_unit_test(test_no_walks_changes_nothing),
        cmocka_unit_test(test_stops_on_convergence),
        cmocka_unit_test(test_score_prefers_learned_map),
        cmocka_unit_test(test_args),
        cmocka_unit_test(test_sitefile_provenance),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
