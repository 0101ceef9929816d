/* Walkable grid counts and reachability (never through a wall, bounded by vmax * dt). */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include "trk/compile.h"
#include "fixture.h"
#include "compile_util.h"

static void test_grid_counts(void **state)
{
    fixture_t f;
    trk_site_store_t st;
    void *ws;
    static const float sizes[4] = {0.2f, 0.5f, 1.0f, 2.0f};
    int k;
    (void)state;
    for (k = 0; k < 4; k++) {
        uint32_t want = (uint32_t)lroundf(10.0f / sizes[k]) * (uint32_t)lroundf(6.0f / sizes[k]);
        fx_two_rooms(&f);
        f.plan.grid.cell_m = sizes[k];
        ws = compile_or_die(&f.plan, &st);
        assert_non_null(ws);
        assert_int_equal(st.site.n_cells, want);
        assert_int_equal(st.site.n_rooms, 2);
        assert_int_equal(st.site.cells[0].room, 0);
        assert_int_equal(st.site.cells[st.site.n_cells - 1].room, 1);
        free(ws);
    }
}

static void test_obstacle_removes_cells(void **state)
{
    fixture_t f;
    trk_site_store_t st;
    void *ws;
    (void)state;
    fx_two_rooms(&f);
    f.obst[0].first = fx_rect(&f, 7, 2, 9, 4); /* 2 x 2 m desk block */
    f.obst[0].count = 4;
    f.plan.n_obstacles = 1;
    ws = compile_or_die(&f.plan, &st);
    assert_non_null(ws);
    assert_int_equal(st.site.n_cells, 60 - 4);
    assert_int_equal(trk_site_cell_at(&st.site, 0, 7.5f, 2.5f), TRK_CELL_NONE);
    assert_true(trk_site_cell_at(&st.site, 0, 6.5f, 2.5f) != TRK_CELL_NONE);
    free(ws);
}

static void check_reach(const trk_site_t *s, const fixture_t *f)
{
    uint32_t c, k;
    const trk_door_t *d = &f->doors[0];
    for (c = 0; c < s->n_cells; c++) {
        const trk_cell_t *a = &s->cells[c];
        int self = 0;
        for (k = s->reach_off[c]; k < s->reach_off[c + 1]; k++) {
            uint32_t r = s->reach_idx[k];
            const trk_cell_t *b = &s->cells[r];
            trk_pt_t pa, pb;
            float dist = hypotf(b->x - a->x, b->y - a->y);
            if (k > s->reach_off[c])
                assert_true(r > s->reach_idx[k - 1]); /* sorted, no duplicates */
            self |= r == c;
            assert_true(dist <= s->step_m + 1e-4f); /* bounded by vmax * dt */
            assert_true(reaches(s, r, c));          /* walking is symmetric */
            if (a->room != b->room) {
                /* Crossing the wall: only through the door, so the walk is at least
                 * dist(a, door) + dist(door, b). */
                pa.x = a->x;
                pa.y = a->y;
                pb.x = b->x;
                pb.y = b->y;
                assert_true(trk_point_seg_dist(&pa, &d->a, &d->b) + trk_point_seg_dist(&pb, &d->a, &d->b) <=
                            s->step_m + 1e-4f);
            }
        }
        assert_true(self);
    }
}

static void test_reach_never_crosses_the_wall(void **state)
{
    fixture_t f;
    trk_site_store_t st;
    void *ws;
    uint32_t c;
    (void)state;
    fx_two_rooms(&f);
    ws = compile_or_die(&f.plan, &st);
    assert_non_null(ws);
    check_reach(&st.site, &f);
    /* (4.5, 0.5) and (5.5, 0.5) are 1 m apart but the wall is between them. */
    c = trk_site_cell_at(&st.site, 0, 4.5f, 0.5f);
    assert_false(reaches(&st.site, c, trk_site_cell_at(&st.site, 0, 5.5f, 0.5f)));
    /* At the door the neighbour across is reachable. */
    c = trk_site_cell_at(&st.site, 0, 4.5f, 4.5f);
    assert_true(reaches(&st.site, c, trk_site_cell_at(&st.site, 0, 5.5f, 4.5f)));
    free(ws);
    /* Finer grid, same properties. */
    fx_two_rooms(&f);
    f.plan.grid.cell_m = 0.5f;
    ws = compile_or_die(&f.plan, &st);
    assert_non_null(ws);
    check_reach(&st.site, &f);
    free(ws);
}

static void test_reach_open_floor_counts(void **state)
{
    fixture_t f;
    trk_site_store_t st;
    void *ws;
    uint32_t c;
    (void)state;
    /* One open room: an interior cell reaches every cell within octile distance 2 m at a
     * 1 m grid: itself, 4 at 1 m, 4 at 1.41 m, 4 at 2 m = 13. (2,1) is 2.41 m: out. */
    fx_init(&f);
    fx_room(&f, "open", 0, 0, 10, 10);
    ws = compile_or_die(&f.plan, &st);
    assert_non_null(ws);
    c = trk_site_cell_at(&st.site, 0, 5.5f, 5.5f);
    assert_int_equal(st.site.reach_off[c + 1] - st.site.reach_off[c], 13);
    /* A corner cell: (0,0) (1,0) (2,0) (0,1) (1,1) (0,2) = 6. */
    c = trk_site_cell_at(&st.site, 0, 0.5f, 0.5f);
    assert_int_equal(st.site.reach_off[c + 1] - st.site.reach_off[c], 6);
    free(ws);
    /* vmax 1.5 m/s, dt 2 s: step 3 m. */
    fx_init(&f);
    fx_room(&f, "open", 0, 0, 10, 10);
    f.plan.grid.vmax_mps = 1.5f;
    f.plan.grid.dt_s = 2.0f;
    ws = compile_or_die(&f.plan, &st);
    assert_non_null(ws);
    assert_float_equal(st.site.step_m, 3.0f, 1e-6f);
    c = trk_site_cell_at(&st.site, 0, 5.5f, 5.5f);
    /* offsets with octile <= 3: 1 + 4*3 (axis) + 4*2 (diag 1.41, 2.83) + 8 (2,1: 2.41) = 29 */
    assert_int_equal(st.site.reach_off[c + 1] - st.site.reach_off[c], 29);
    free(ws);
}

static void test_workspace_too_small(void **state)
{
    fixture_t f;
    trk_site_store_t st;
    size_t need;
    void *ws;
    (void)state;
    fx_two_rooms(&f);
    assert_int_equal(trk_site_compile_size(&f.plan, &need), TRK_OK);
    ws = malloc(need);
    assert_non_null(ws);
    assert_int_equal(trk_site_compile(&f.plan, ws, need - 8, &st, NULL), TRK_E_NOMEM);
    assert_int_equal(trk_site_compile(&f.plan, ws, need, &st, NULL), TRK_OK);
    assert_int_equal(trk_site_compile(&f.plan, (char *)ws + 4, need - 8, &st, NULL), TRK_E_ARG);
    free(ws);
}

static void test_apset_mask(void **state)
{
    fixture_t f;
    trk_site_store_t st;
    void *ws;
    uint32_t mask[2] = {0, 0}, n = 0, idx;
    (void)state;
    fx_two_rooms(&f);
    f.sets[0].first = 0;
    f.sets[0].count = 1;
    strcpy(f.sets[0].name, "east");
    f.members[0] = 1;
    f.plan.n_apsets = 1;
    f.plan.n_apset_members = 1;
    ws = compile_or_die(&f.plan, &st);
    assert_non_null(ws);
    assert_int_equal(trk_site_apset_mask(&st.site, "east", mask, 1, &n), TRK_OK);
    assert_int_equal(mask[0], 2u);
    assert_int_equal(n, 1);
    assert_int_equal(trk_site_apset_mask(&st.site, "all", mask, 1, &n), TRK_OK);
    assert_int_equal(mask[0], 3u);
    assert_int_equal(trk_site_apset_mask(&st.site, "west", mask, 1, &n), TRK_E_NOTFOUND);
    assert_int_equal(trk_site_apset_mask(&st.site, "all", mask, 0, &n), TRK_E_NOMEM);
    assert_int_equal(trk_site_ap_index(&st.site, 2, &idx), TRK_OK);
    assert_int_equal(idx, 1);
    assert_int_equal(trk_site_ap_index(&st.site, 9, &idx), TRK_E_NOTFOUND);
    free(ws);
}

static void test_two_floors(void **state)
{
    fixture_t f;
    trk_site_store_t st;
    void *ws;
    uint32_t c, k, up;
    float v;
    (void)state;
    fx_init(&f);
    f.plan.n_floors = 2;
    strcpy(f.floors[1].name, "1");
    f.floors[1].z_m = 3.5f;
    fx_room(&f, "ground", 0, 0, 10, 6);
    fx_room(&f, "upper", 0, 0, 10, 6);
    f.rooms[1].poly.floor = 1;
    fx_ap(&f, 1, 5.0f, 3.0f, 2.5f);
    f.plan.radio.model = TRK_RADIO_MULTI_WALL;
    ws = compile_or_die(&f.plan, &st);
    assert_non_null(ws);
    assert_int_equal(st.site.n_floors, 2);
    assert_int_equal(st.site.n_cells, 120);
    assert_int_equal(st.site.floors[1].map_first, 60);
    up = trk_site_cell_at(&st.site, 1, 5.5f, 3.5f);
    assert_true(up >= 60 && up != TRK_CELL_NONE);
    assert_int_equal(st.site.cells[up].floor, 1);
    assert_int_equal(st.site.cells[up].room, 1);
    /* Reachability never changes floors (no stairs are modelled). */
    for (c = 0; c < st.site.n_cells; c++)
        for (k = st.site.reach_off[c]; k < st.site.reach_off[c + 1]; k++)
            assert_int_equal(st.site.cells[st.site.reach_idx[k]].floor, st.site.cells[c].floor);
    /* Straight above the AP: |(0 + 2.5) - (3.5 + 1.5)| = 2.5 m and one floor of 18.3 dB. */
    assert_int_equal(trk_site_model_rss(&st.site, 0, 5.0f, 3.0f, 1.5f, 1, &v), TRK_OK);
    assert_float_equal(-v, 40.05f + 20.0f * log10f(2.5f) + 18.3f, 1e-3f);
    free(ws);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_grid_counts),
        cmocka_unit_test(test_obstacle_removes_cells),
        cmocka_unit_test(test_reach_never_crosses_the_wall),
        cmocka_unit_test(test_reach_open_floor_counts),
        cmocka_unit_test(test_workspace_too_small),
        cmocka_unit_test(test_apset_mask),
        cmocka_unit_test(test_two_floors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
