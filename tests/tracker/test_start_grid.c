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
    scan.grid_map = NULL;  /* forces the linear scan */
    trk_tracker_cfg_default(&cfg);
    for (k = 0; k < 6; k++) {
        cfg.start_spacing_m = spacing[k];
        for (c = 0; c < st.site.n_cells; c++) {
            trk_meas_t m;
            meas_of_cell(&st.site, c, &m);
            assert_int_equal(trk_tracker_start_cells(&st.site, &cfg, &m, a, 64, &na), TRK_OK);
            assert_int_equal(trk_tracker_start_cells(&scan, &cfg, &m, b, 64, &nb), TRK_OK);
            assert_int_equal(na, nb);
            for (i = 0; i < na; i++) assert_int_equal(a[i], b[i]);
            checked++;
        }
    }
    assert_true(checked > 50);
    free(ws);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_grid_snap_equals_scan),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
