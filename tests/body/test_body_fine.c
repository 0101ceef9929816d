/* The batch hook trk_body_comp_cell() against trk_body_comp() per pair, bit for bit, in every
 * case (no model, o/u, table per call, table with the geometry, table with the fine grids,
 * unknown slots, heading unknown); the fine grids against the exact table term (within the
 * documented bound); their size and argument errors; and a tracker run with the batch hook
 * installed against the same run through the per-pair hook. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "trk/body.h"
#include "trk/tracker.h"
#include "../tracker/synth_site.h"
#include "../tracker/test_util.h"

static synth_site_t g_office;
static trk_body_table_t g_tab[2];
static void *g_geom_buf, *g_fine_buf;
static const trk_body_geom_t *g_geom;
static const trk_body_fine_t *g_fine;

static const uint32_t k_mounts[3] = {TRK_MOUNT_CHEST, TRK_MOUNT_BACK, TRK_MOUNT_RIGHT_WRIST};

static int setup(void **state)
{
    float h[2];
    size_t sz;
    const trk_body_table_t *tabs[2];
    (void)state;
    if (synth_build_office(1.0f, &g_office) != 0 ||
        trk_body_table_parametric(&g_tab[0], 12.0f, 1.5f, 1.0f, 72, 19) != TRK_OK ||
        trk_body_table_parametric(&g_tab[1], 6.0f, 1.5f, 1.0f, 36, 7) != TRK_OK ||
        trk_body_mount_defaults(TRK_MOUNT_CHEST, NULL, &h[0], NULL) != TRK_OK ||
        trk_body_mount_defaults(TRK_MOUNT_RIGHT_WRIST, NULL, &h[1], NULL) != TRK_OK ||
        trk_body_geom_size(&g_office.site, 2, &sz) != TRK_OK || (g_geom_buf = malloc(sz)) == NULL ||
        trk_body_geom_init(g_geom_buf, sz, &g_office.site, h, 2, &g_geom) != TRK_OK) {
        return -1;
    }
    tabs[0] = &g_tab[0];
    tabs[1] = &g_tab[1];
    if (trk_body_fine_size(g_geom, 2, &sz) != TRK_OK || (g_fine_buf = malloc(sz)) == NULL ||
        trk_body_fine_init(g_fine_buf, sz, g_geom, tabs, 2, &g_fine) != TRK_OK) {
        return -1;
    }
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    free(g_geom_buf);
    free(g_fine_buf);
    synth_free(&g_office);
    return 0;
}

/* Three tags (chest and back on table 0, the wrist on table 1) in slots 0..2; slot 3 empty. */
static void body3(trk_body_t *b, uint32_t model, int geom, int fine)
{
    uint32_t i, idx;
    trk_body_init(b);
    b->model = model;
    for (i = 0; i < 3; i++) {
        assert_int_equal(trk_body_add_tag(b, 101 + i, k_mounts[i], &idx), TRK_OK);
        b->tags[idx].table = &g_tab[i == 2 ? 1 : 0];
        b->tags[idx].offset_db = 1.5f - (float)i;
        b->slot_tag[i] = (int16_t)idx;
    }
    b->geom = geom ? g_geom : NULL;
    b->fine = fine ? g_fine : NULL;
}

/* Every third cell, readings of the APs for each slot 0..3 in slot order (runs of every
 * length, an AP index outside the site in slot 1's run, a slot beyond TRK_MAX_TAGS), then the
 * same readings interleaved (no runs): the batch hook's shift equals the per-pair hook's, bit
 * for bit. */
static void check_batch(trk_body_t *b)
{
    static trk_comp_pair_t p[5 * 64], q[5 * 64];
    uint32_t c, a, s, n, i, j, na = g_office.site.n_aps < 64 ? g_office.site.n_aps : 64;
    for (c = 0; c < 2 * g_office.site.n_cells; c += 3) {
        uint32_t cell = c % g_office.site.n_cells;
        n = 0;
        for (s = 0; s < 5; s++) {
            uint32_t slot = s < 4 ? s : TRK_MAX_TAGS + 1u;
            for (a = 0, j = 0; a < na; a += 1 + (c + s) % 3 + (c % 7 == 0 ? c % 11 : 0), j++) {
                p[n].m_c = -6000.0f - 10.0f * (float)a;
                p[n].ap = (uint16_t)(s == 1 && j == 2 ? g_office.site.n_aps + 2u : a);
                p[n].tag = (uint16_t)slot;
                n++;
            }
        }
        if (c >= g_office.site.n_cells && n % 7u != 0) {
            /* interleaved: pair (i * 7) mod n of the list above at i (a permutation, 7 and n coprime) */
            memcpy(q, p, n * sizeof(p[0]));
            for (i = 0; i < n; i++) {
                p[i] = q[(i * 7u) % n];
            }
        }
        memcpy(q, p, n * sizeof(p[0]));
        trk_body_comp_cell(b, &g_office.site, cell, cell, q, n);
        for (i = 0; i < n; i++) {
            float want = p[i].m_c - trk_body_comp(b, &g_office.site, cell, cell, p[i].tag, p[i].ap) *
                                        (float)TRK_RSS_SCALE;
            assert_memory_equal(&q[i].m_c, &want, sizeof want);
            assert_int_equal(q[i].ap, p[i].ap);
            assert_int_equal(q[i].tag, p[i].tag);
        }
    }
}

static void test_batch_equals_per_pair(void **state)
{
    static const float headings[] = {0.0f, 0.7f, -2.9f, 3.14159265f, 11.3f};
    trk_body_t b;
    uint32_t model, v, h;
    (void)state;
    for (model = TRK_BODY_MODEL_NONE; model <= TRK_BODY_MODEL_TABLE; model++) {
        for (v = 0; v < 3; v++) {
            body3(&b, model, v >= 1, v == 2);
            assert_int_equal(trk_body_prepare(&b, &(trk_meas_t){0}), TRK_OK);
            b.slot_tag[0] = 0;
            b.slot_tag[1] = 1;
            b.slot_tag[2] = 2;
            check_batch(&b); /* heading unknown: offsets only */
            for (h = 0; h < sizeof headings / sizeof headings[0]; h++) {
                b.heading_src = TRK_BODY_HEADING_EXTERNAL;
                assert_int_equal(trk_body_set_heading(&b, headings[h]), TRK_OK);
                check_batch(&b);
            }
        }
    }
    /* the wrong site: the geometry and the grids are not used, both hooks compute alike */
    {
        synth_site_t other;
        assert_int_equal(synth_build_test_site(&other), 0);
        body3(&b, TRK_BODY_MODEL_TABLE, 1, 1);
        b.heading_src = TRK_BODY_HEADING_EXTERNAL;
        assert_int_equal(trk_body_set_heading(&b, 0.3f), TRK_OK);
        {
            trk_comp_pair_t p = {-5000.0f, 1, 0};
            float want = p.m_c - trk_body_comp(&b, &other.site, 3, 3, 0, 1) * (float)TRK_RSS_SCALE;
            trk_body_comp_cell(&b, &other.site, 3, 3, &p, 1);
            assert_memory_equal(&p.m_c, &want, sizeof want);
        }
        synth_free(&other);
    }
}

/* The grid value against the exact term: the parametric tables' slopes are below 0.3 dB per
 * degree, the grid's half steps 0.18 degrees in azimuth and 0.5 in elevation. */
static void test_fine_close_to_exact(void **state)
{
    trk_body_t exact, fine;
    uint32_t c, a, k, t;
    double max_d = 0.0, sum_d = 0.0;
    uint64_t n = 0;
    (void)state;
    body3(&exact, TRK_BODY_MODEL_TABLE, 1, 0);
    body3(&fine, TRK_BODY_MODEL_TABLE, 1, 1);
    exact.heading_src = fine.heading_src = TRK_BODY_HEADING_EXTERNAL;
    for (k = 0; k < 24; k++) {
        float h = -3.0f + 0.26f * (float)k;
        assert_int_equal(trk_body_set_heading(&exact, h), TRK_OK);
        assert_int_equal(trk_body_set_heading(&fine, h), TRK_OK);
        for (c = 0; c < g_office.site.n_cells; c += 5) {
            for (a = 0; a < g_office.site.n_aps; a++) {
                for (t = 0; t < 3; t++) {
                    float x = trk_body_comp(&exact, &g_office.site, c, c, t, a);
                    float y = trk_body_comp(&fine, &g_office.site, c, c, t, a);
                    double d = fabs((double)x - (double)y);
                    max_d = d > max_d ? d : max_d;
                    sum_d += d;
                    n++;
                }
            }
        }
    }
    print_message("fine grids vs the exact term: max %.4f dB, mean %.5f dB over %lu terms\n", max_d,
                  sum_d / (double)n, (unsigned long)n);
    assert_true(n > 100000);
    assert_true(max_d <= 0.1); /* docs/body.md */
    assert_true(sum_d / (double)n < 0.02);
    assert_true(max_d > 0.0); /* the grid is used: it is not the exact term */
}

/* A tag whose table is not among the grids' keeps the exact term. */
static void test_uncovered_table_exact(void **state)
{
    static trk_body_table_t other;
    trk_body_t exact, fine;
    uint32_t c, a;
    (void)state;
    assert_int_equal(trk_body_table_parametric(&other, 9.0f, 1.5f, 1.0f, 36, 7), TRK_OK);
    body3(&exact, TRK_BODY_MODEL_TABLE, 1, 0);
    body3(&fine, TRK_BODY_MODEL_TABLE, 1, 1);
    exact.tags[0].table = fine.tags[0].table = &other;
    exact.heading_src = fine.heading_src = TRK_BODY_HEADING_EXTERNAL;
    assert_int_equal(trk_body_set_heading(&exact, 1.1f), TRK_OK);
    assert_int_equal(trk_body_set_heading(&fine, 1.1f), TRK_OK);
    assert_int_equal(fine.fine_table[0], -1);
    assert_true(fine.fine_table[1] >= 0);
    for (c = 0; c < g_office.site.n_cells; c += 7) {
        for (a = 0; a < g_office.site.n_aps; a++) {
            float x = trk_body_comp(&exact, &g_office.site, c, c, 0, a);
            float y = trk_body_comp(&fine, &g_office.site, c, c, 0, a);
            assert_memory_equal(&x, &y, sizeof x);
        }
    }
}

/* Distinct elevation rows (nearest whole degree) from the office's cells to its APs for the
 * two mount heights of setup(). */
static uint32_t office_rows(void)
{
    uint8_t used[181] = {0};
    uint32_t c, a, h, n = 0;
    float hm[2];
    (void)trk_body_mount_defaults(TRK_MOUNT_CHEST, NULL, &hm[0], NULL);
    (void)trk_body_mount_defaults(TRK_MOUNT_RIGHT_WRIST, NULL, &hm[1], NULL);
    for (c = 0; c < g_office.site.n_cells; c++) {
        for (a = 0; a < g_office.site.n_aps; a++) {
            for (h = 0; h < 2; h++) {
                float az, el, r;
                assert_int_equal(trk_body_angles(&g_office.site, c, a, 0.0f, hm[h], &az, &el), TRK_OK);
                r = el / (float)(3.14159265358979323846 / 180.0) + 90.0f + 0.5f;
                used[r <= 0.0f ? 0 : r >= 180.0f ? 180 : (uint32_t)r] = 1;
            }
        }
    }
    for (c = 0; c < 181; c++) {
        n += used[c];
    }
    return n;
}

static void test_fine_args(void **state)
{
    const trk_body_table_t *tabs[2] = {&g_tab[0], NULL};
    trk_body_table_t bad = g_tab[0];
    const trk_body_table_t *badp = &bad;
    const trk_body_fine_t *f;
    size_t sz1, sz2;
    void *buf;
    (void)state;
    assert_int_equal(trk_body_fine_size(g_geom, 1, &sz1), TRK_OK);
    assert_int_equal(trk_body_fine_size(g_geom, 2, &sz2), TRK_OK);
    /* a table stores the elevation rows (whole degrees) the site's (cell, AP, height) fall
     * on, 2 x 1024 values each */
    assert_true(sz2 - sz1 == office_rows() * 2048u * sizeof(float));
    assert_true(office_rows() < 181u);
    assert_int_equal(trk_body_fine_size(NULL, 1, &sz1), TRK_E_ARG);
    assert_int_equal(trk_body_fine_size(g_geom, 0, &sz1), TRK_E_ARG);
    assert_int_equal(trk_body_fine_size(g_geom, TRK_BODY_FINE_MAX_TABLES + 1, &sz1), TRK_E_ARG);
    buf = malloc(sz2);
    assert_non_null(buf);
    assert_int_equal(trk_body_fine_init(buf, sz1 - 1, g_geom, tabs, 1, &f), TRK_E_NOMEM);
    assert_int_equal(trk_body_fine_init(buf, sz2, g_geom, tabs, 2, &f), TRK_E_ARG);
    assert_int_equal(trk_body_fine_init((char *)buf + 1, sz1, g_geom, tabs, 1, &f), TRK_E_ARG);
    bad.n_az = 2;
    assert_int_equal(trk_body_fine_init(buf, sz1, g_geom, &badp, 1, &f), TRK_E_FORMAT);
    assert_int_equal(trk_body_fine_init(buf, sz1, g_geom, tabs, 1, &f), TRK_OK);
    free(buf);
}

/* A tracker with the batch hook installed (what trk_body_install() does) tracks exactly as
 * with the per-pair hook only, with the grids and without. */
static void test_tracker_batch_equals_per_pair(void **state)
{
    static trk_meas_t ms[60];
    trk_position_t sm1[TRK_TRACKER_MAX_LAG + 1], sm2[TRK_TRACKER_MAX_LAG + 1];
    rng_t rng = {3};
    uint32_t k, b, a, v;
    (void)state;
    for (k = 0; k < 60; k++) {
        uint32_t c = synth_cell_at(&g_office, 2.0f + 1.3f * (float)k, 7.0f);
        trk_meas_clear(&ms[k], 7, (double)k);
        for (b = 0; b < 3; b++) {
            for (a = 0; a < g_office.site.n_aps && a < TRK_MAX_MEAS_APS; a++) {
                float r = (float)g_office.rss[(size_t)c * g_office.site.n_aps + a] / TRK_RSS_SCALE;
                (void)trk_meas_add(&ms[k], b, 101 + b, g_office.aps[a].id, r + 4.0f * (float)rng_gauss(&rng));
            }
        }
    }
    for (v = 0; v < 2; v++) {
        trk_body_t b1, b2;
        trk_tracker_cfg_t c1, c2;
        trk_tracker_t *t1, *t2;
        trk_scratch_t *s;
        size_t tsz, ssz;
        void *tb1, *tb2, *sb;
        body3(&b1, TRK_BODY_MODEL_TABLE, 1, v);
        body3(&b2, TRK_BODY_MODEL_TABLE, 1, v);
        trk_tracker_cfg_default(&c1);
        trk_tracker_cfg_default(&c2);
        assert_int_equal(trk_body_install(&b1, &c1), TRK_OK);
        assert_int_equal(trk_body_install(&b2, &c2), TRK_OK);
        assert_true(c1.comp_cell_fn == trk_body_comp_cell);
        c2.comp_cell_fn = NULL;
        assert_int_equal(trk_tracker_mem_size(&c1, &tsz), TRK_OK);
        assert_int_equal(trk_scratch_size(&g_office.site, &ssz), TRK_OK);
        tb1 = malloc(tsz);
        tb2 = malloc(tsz);
        sb = malloc(ssz);
        assert_true(tb1 && tb2 && sb);
        assert_int_equal(trk_tracker_init(tb1, tsz, &c1, &g_office.site, &t1), TRK_OK);
        assert_int_equal(trk_tracker_init(tb2, tsz, &c2, &g_office.site, &t2), TRK_OK);
        assert_int_equal(trk_scratch_init(sb, ssz, &g_office.site, &s), TRK_OK);
        for (k = 0; k < 60; k++) {
            trk_update_out_t o1, o2;
            uint32_t i;
            memset(&o1, 0, sizeof o1);
            memset(&o2, 0, sizeof o2);
            o1.smoothed = sm1;
            o2.smoothed = sm2;
            o1.smoothed_cap = o2.smoothed_cap = TRK_TRACKER_MAX_LAG + 1;
            assert_int_equal(trk_body_prepare(&b1, &ms[k]), TRK_OK);
            assert_int_equal(trk_body_prepare(&b2, &ms[k]), TRK_OK);
            assert_int_equal(trk_tracker_update(t1, s, &ms[k], 1.0, &o1), TRK_OK);
            assert_int_equal(trk_tracker_update(t2, s, &ms[k], 1.0, &o2), TRK_OK);
            trk_body_observe(&b1, &o1);
            trk_body_observe(&b2, &o2);
            assert_true(o1.rt.x == o2.rt.x && o1.rt.y == o2.rt.y && o1.rt.cost == o2.rt.cost);
            assert_int_equal(o1.n_smoothed, o2.n_smoothed);
            for (i = 0; i < o1.n_smoothed; i++)
                assert_true(sm1[i].x == sm2[i].x && sm1[i].y == sm2[i].y && sm1[i].cost == sm2[i].cost);
        }
        free(tb1);
        free(tb2);
        free(sb);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_batch_equals_per_pair),         cmocka_unit_test(test_fine_close_to_exact),
        cmocka_unit_test(test_uncovered_table_exact),         cmocka_unit_test(test_fine_args),
        cmocka_unit_test(test_tracker_batch_equals_per_pair),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
