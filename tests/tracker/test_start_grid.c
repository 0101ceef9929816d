/* The robust start's snap through the compiled grid map equals the linear scan, on a site
 * compiled by the site compiler (two rooms, a door, an obstacle that leaves holes in the
 * grid). Uses the site tests' plan fixture. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "trk/tracker.h"
#include "../site/fixture.h"
#include "../site/compile_util.h"

static void meas_of_cell(const trk_site_t *s, uint32_t c, trk_meas_t *m)
{
    uint32_t a;
    trk_meas_clear(m, 1, 0.0);
    for (a = 0; a < s->n_aps; a++) {
        int16_t r = s->rss[(size_t)c * s->n_aps + a];
        if (r != TRK_RSS_NONE) {
            assert_int_equal(trk_meas_add(m, 0, 1, s->aps[a].id, (float)r / 100.0f), TRK_OK);
        }
    }
}

static void test_grid_snap_equals_scan(void **state)
{
    static fixture_t f;
    trk_site_store_t st;
    trk_site_t scan;
    trk_tracker_cfg_t cfg;
    void *ws;
    uint32_t c, a[64], b[64], na, nb, i, checked = 0;
    float spacing[6] = {1.0f, 0.7f, 0.33f, 0.45f, 1.3f, 0.6f};
    int k;
    (void)state;
    fx_two_rooms(&f);
    fx_ap(&f, 3, 9.0f, 5.5f, 2.5f);
    f.obst[0].first = fx_rect(&f, 7, 2, 9, 4);
    f.obst[0].count = 4;
    f.plan.n_obstacles = 1;
    f.plan.grid.cell_m = 0.5f;
    ws = compile_or_die(&f.plan, &st);
    assert_non_null(ws);
    assert_non_null(st.site.grid_map);
    scan = st.site;
    scan.grid_map = NULL; /* forces the linear scan */
    trk_tracker_cfg_default(&cfg);
    for (k = 0; k < 6; k++) {
        cfg.start_spacing_m = spacing[k];
        for (c = 0; c < st.site.n_cells; c++) {
            trk_meas_t m;
            meas_of_cell(&st.site, c, &m);
            assert_int_equal(trk_tracker_start_cells(&st.site, &cfg, &m, a, 64, &na), TRK_OK);
            assert_int_equal(trk_tracker_start_cells(&scan, &cfg, &m, b, 64, &nb), TRK_OK);
            assert_int_equal(na, nb);
            for (i = 0; i < na; i++)
                assert_int_equal(a[i], b[i]);
            checked++;
        }
    }
    assert_true(checked > 50);
    free(ws);
}

/* Two floors and a start spacing far beyond the grid: the snap (ring search, or the scan
 * when the circle is off the grid) stays on the fix's floor and equals the linear scan. */
static void test_far_and_floors(void **state)
{
    static fixture_t f;
    trk_site_store_t st;
    trk_site_t scan;
    trk_tracker_cfg_t cfg;
    void *ws;
    uint32_t c, a[64], b[64], na, nb, i, on_upper = 0;
    float spacing[3] = {1.0f, 1e7f, 3.0f};
    int k;
    (void)state;
    fx_two_rooms(&f);
    f.plan.n_floors = 2;
    strcpy(f.floors[1].name, "1");
    f.floors[1].z_m = 3.5f;
    f.rooms[1].poly.floor = 1;
    f.aps[1].floor = 1;
    fx_ap(&f, 3, 9.0f, 5.5f, 2.5f);
    f.aps[2].floor = 1;
    ws = compile_or_die(&f.plan, &st);
    assert_non_null(ws);
    scan = st.site;
    scan.grid_map = NULL;
    trk_tracker_cfg_default(&cfg);
    cfg.start_levels = 2;
    for (k = 0; k < 3; k++) {
        cfg.start_spacing_m = spacing[k];
        for (c = 0; c < st.site.n_cells; c++) {
            trk_meas_t m;
            meas_of_cell(&st.site, c, &m);
            if (m.n_tags == 0 || m.tags[0].n_aps == 0)
                continue;
            assert_int_equal(trk_tracker_start_cells(&st.site, &cfg, &m, a, 64, &na), TRK_OK);
            assert_int_equal(trk_tracker_start_cells(&scan, &cfg, &m, b, 64, &nb), TRK_OK);
            assert_int_equal(na, nb);
            for (i = 0; i < na; i++) {
                assert_int_equal(a[i], b[i]);
                assert_int_equal(st.site.cells[a[i]].floor, st.site.cells[a[0]].floor);
            }
            on_upper += st.site.cells[a[0]].floor == 1;
        }
    }
    assert_true(on_upper > 0);
    free(ws);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_grid_snap_equals_scan),
        cmocka_unit_test(test_far_and_floors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
