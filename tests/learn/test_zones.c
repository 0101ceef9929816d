/* Learning without rooms: automatic zones (trk_learn_zones(), issue 14 item 3). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "trk/learn.h"
#include "learn_fixture.h"

#define WALK_CAP 1000
#define ZONE_M 4.0f

/* Expected partition of the open site's [0,12]x[0,8] grid (origin 0,0) in 4 m squares:
 * rows of cells are numbered bottom-up, so the squares of the first row come first. */
static uint16_t expected_zone(float x, float y)
{
    return (uint16_t)((y >= 4.0f ? 3 : 0) + (uint16_t)floorf(x / ZONE_M));
}

static void test_partition(void **state)
{
    lf_site_t s, r;
    uint16_t *z;
    uint32_t n = 0, c;
    (void)state;
    assert_int_equal(lf_site_build_open(&s), 0);
    assert_int_equal(s.store.site.n_rooms, 0);
    assert_int_equal(s.store.site.n_cells, 96);
    z = calloc(s.store.site.n_cells, sizeof *z);
    assert_non_null(z);
    assert_int_equal(trk_learn_zones(&s.store.site, ZONE_M, z, &n), TRK_OK);
    assert_int_equal(n, 6);
    for (c = 0; c < s.store.site.n_cells; c++)
        assert_int_equal(z[c], expected_zone(s.store.site.cells[c].x, s.store.site.cells[c].y));
    /* One zone for the whole floor. */
    assert_int_equal(trk_learn_zones(&s.store.site, 100.0f, z, &n), TRK_OK);
    assert_int_equal(n, 1);
    /* Squares smaller than a cell: one zone per cell. */
    assert_int_equal(trk_learn_zones(&s.store.site, 0.25f, z, &n), TRK_OK);
    assert_int_equal(n, s.store.site.n_cells);
    assert_int_equal(trk_learn_zones(&s.store.site, 0.0f, z, &n), TRK_E_ARG);
    assert_int_equal(trk_learn_zones(&s.store.site, NAN, z, &n), TRK_E_ARG);
    assert_int_equal(trk_learn_zones(NULL, ZONE_M, z, &n), TRK_E_ARG);
    /* A site whose cells all have rooms: the zones are its rooms. */
    assert_int_equal(lf_site_build(&r), 0);
    {
        uint16_t *zr = calloc(r.store.site.n_cells, sizeof *zr);
        assert_non_null(zr);
        assert_int_equal(trk_learn_zones(&r.store.site, ZONE_M, zr, &n), TRK_OK);
        assert_int_equal(n, LF_ROOMS);
        for (c = 0; c < r.store.site.n_cells; c++)
            assert_int_equal(zr[c], r.store.site.cells[c].room);
        free(zr);
    }
    lf_site_free(&r);
    free(z);
    lf_site_free(&s);
}

/* Planted per-zone offsets on the open site are recovered; the zone without data (x < 4,
 * y >= 4: the walk never goes there) keeps its offsets; without zones nothing is learned. */
static void test_recovers_zone_offsets(void **state)
{
    lf_site_t s;
    trk_meas_t *m = calloc(WALK_CAP, sizeof *m);
    uint32_t *cells = calloc(WALK_CAP, sizeof *cells);
    uint16_t *z;
    int16_t *rss;
    float off[6 * LF_APS];
    trk_learn_cfg_t cfg;
    trk_learn_stats_t st;
    trk_learn_walk_t w;
    void *ws;
    size_t need;
    uint32_t n, nz = 0, i, k, a;
    (void)state;
    assert_non_null(m);
    assert_non_null(cells);
    assert_int_equal(lf_site_build_open(&s), 0);
    z = calloc(s.store.site.n_cells, sizeof *z);
    rss = calloc((size_t)s.store.site.n_cells * LF_APS, sizeof *rss);
    assert_non_null(z);
    assert_non_null(rss);
    assert_int_equal(trk_learn_zones(&s.store.site, ZONE_M, z, &nz), TRK_OK);
    assert_int_equal(nz, 6);
    n = lf_walk(&s.store.site, 3, 0.0f, m, cells, WALK_CAP);
    assert_true(n > 90);
    for (i = 0; i < n; i++)
        for (k = 0; k < m[i].tags[0].n_aps; k++) {
            uint32_t ai;
            assert_int_equal(trk_site_ap_index(&s.store.site, m[i].tags[0].ap[k].ap_id, &ai), TRK_OK);
            m[i].tags[0].ap[k].rss_dbm += lf_planted(z[cells[i]], ai);
        }
    w.meas = m;
    w.n = n;
    /* Rooms only: the open site has none, so nothing can be learned. */
    trk_learn_cfg_default(&cfg);
    assert_int_equal(trk_learn_ws_size(&s.store.site, &cfg, &need), TRK_OK);
    ws = malloc(need);
    assert_non_null(ws);
    assert_int_equal(trk_learn_run(&s.store.site, &cfg, &w, 1, ws, need, off, rss, &st), TRK_OK);
    assert_int_equal(st.n_learned, 0);
    free(ws);
    /* Automatic zones. */
    cfg.zones = z;
    cfg.n_zones = nz;
    assert_int_equal(trk_learn_ws_size(&s.store.site, &cfg, &need), TRK_OK);
    ws = malloc(need);
    assert_non_null(ws);
    for (i = 0; i < 6 * LF_APS; i++)
        off[i] = i >= 3 * LF_APS && i < 4 * LF_APS ? 1.25f : 0.0f; /* zone 3: no data */
    assert_int_equal(trk_learn_run(&s.store.site, &cfg, &w, 1, ws, need, off, rss, &st), TRK_OK);
    assert_int_equal(st.n_rooms, 5);
    assert_int_equal(st.n_learned, 5 * LF_APS);
    for (i = 0; i < 6; i++)
        for (a = 0; a < LF_APS; a++) {
            if (i == 3)
                assert_true(off[i * LF_APS + a] == 1.25f);
            else
                assert_true(fabsf(off[i * LF_APS + a] - lf_planted(i, a)) < 0.5f);
        }
    /* The learned map is base + the zone's offset. */
    for (i = 0; i < s.store.site.n_cells; i++)
        for (a = 0; a < LF_APS; a++) {
            float want = (float)trk_site_rss_raw(&s.store.site, i, (uint16_t)a) +
                         off[z[i] * LF_APS + a] * TRK_RSS_SCALE;
            assert_true(fabsf((float)rss[(size_t)i * LF_APS + a] - want) <= 0.5f + 1e-3f);
        }
    /* A zone index out of range is an argument error. */
    z[0] = 6;
    assert_int_equal(trk_learn_apply_zones(&s.store.site, z, nz, off, rss), TRK_E_ARG);
    free(ws);
    free(z);
    free(rss);
    free(m);
    free(cells);
    lf_site_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_partition),
        cmocka_unit_test(test_recovers_zone_offsets),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
