/* trk_plan_check(): each inconsistency of a plan, one at a time on the two-room fixture,
 * gives its own status and message; trk_site_compile_size() / trk_site_compile() pass the
 * check's status on and add their own argument, workspace and size errors. Also the model
 * names and the built-in tables. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "compile_util.h"
#include "fixture.h"
#include "trk/plan.h"

typedef void (*mutate_fn)(fixture_t *f);

typedef struct bad_case {
    const char *name;
    mutate_fn mutate;
    trk_status_t st;
    const char *what;
} bad_case_t;

static trk_occmap_t g_occ;
static uint8_t g_walk[4] = {1, 1, 1, 1};
static trk_survey_t g_survey;
static trk_pt_t g_spts[2];
static uint8_t g_sfloors[2];
static float g_srss[4];

#define MUT(id, ...)                                                                                         \
    static void mut_##id(fixture_t *f)                                                                       \
    {                                                                                                        \
        __VA_ARGS__;                                                                                         \
    }
MUT(no_floor, f->plan.n_floors = 0)
MUT(floors_null, f->plan.floors = NULL)
MUT(many_floors, f->plan.n_floors = TRK_MAX_FLOORS + 1)
MUT(many_aps, f->plan.n_aps = TRK_MAX_APS + 1)
MUT(many_rooms, f->plan.n_rooms = TRK_MAX_ROOMS + 1)
MUT(many_materials, f->plan.n_materials = 0x10000u)
MUT(many_apsets, f->plan.n_apsets = 0x10000u)
MUT(null_verts, f->plan.verts = NULL)
MUT(null_walls, f->plan.walls = NULL)
MUT(null_doors, f->plan.doors = NULL)
MUT(null_rooms, f->plan.rooms = NULL)
MUT(null_obst, f->plan.n_obstacles = 1; f->plan.obstacles = NULL)
MUT(null_aps, f->plan.aps = NULL)
MUT(null_apsets, f->plan.n_apsets = 1; f->plan.apsets = NULL)
MUT(null_members, f->plan.n_apset_members = 1; f->plan.apset_members = NULL)
MUT(null_materials, f->plan.materials = NULL)
MUT(cell0, f->plan.grid.cell_m = 0.0f)
MUT(vmax_nan, f->plan.grid.vmax_mps = NAN)
MUT(dt_huge, f->plan.grid.dt_s = 1e7f)
MUT(freq0, f->plan.radio.freq_mhz = 0.0f)
MUT(d0_neg, f->plan.radio.d0_m = -1.0f)
MUT(dbr0, f->plan.radio.d_br_m = 0.0f)
MUT(tgn0, f->plan.radio.tgn_bp_m = 0.0f)
MUT(dmin0, f->plan.radio.d_min_m = 0.0f)
MUT(gamma0, f->plan.radio.gamma = 0.0f)
MUT(idwp_neg, f->plan.radio.survey_idw_power = -1.0f)
MUT(idwr0, f->plan.radio.survey_idw_radius_m = 0.0f)
MUT(model_bad, f->plan.radio.model = TRK_RADIO_SURVEY + 1)
MUT(floor_name, memset(f->floors[0].name, 'x', TRK_NAME_MAX))
MUT(floor_outline, f->floors[0].outline.count = 2)
MUT(mat_name, memset(f->mats[1].name, 'x', TRK_NAME_MAX))
MUT(mat_loss, f->mats[2].loss_db = -0.5f)
MUT(mat_nan, f->mats[2].loss_db = NAN)
MUT(wall_mat, f->walls[0].material = 4)
MUT(wall_floor, f->walls[0].floor = 1)
MUT(door_mat, f->doors[0].material = 9)
MUT(door_floor, f->doors[0].floor = 3)
MUT(room_name, memset(f->rooms[1].name, 'y', TRK_NAME_MAX))
MUT(room_poly_count, f->rooms[0].poly.count = 0)
MUT(room_poly_first, f->rooms[0].poly.first = f->plan.n_verts)
MUT(room_poly_len, f->rooms[1].poly.count = 5)
MUT(room_poly_floor, f->rooms[1].poly.floor = 1)
MUT(obst_poly, f->plan.n_obstacles = 1; f->obst[0].first = 0; f->obst[0].count = 2)
MUT(ap_floor, f->aps[1].floor = 1)
MUT(ap_dup, f->aps[1].id = f->aps[0].id)
MUT(set_name, f->plan.n_apsets = 1; memset(f->sets[0].name, 'z', TRK_NAME_MAX))
MUT(set_first, f->plan.n_apsets = 1; strcpy(f->sets[0].name, "s"); f->sets[0].first = 1)
MUT(set_count, f->plan.n_apsets = 1; f->plan.n_apset_members = 1; strcpy(f->sets[0].name, "s");
    f->sets[0].count = 2)
MUT(member, f->plan.n_apset_members = 1; f->members[0] = 2)
MUT(occ_null, g_occ = (trk_occmap_t){2, 2, 1.0f, 0, 0, 0, {0}, NULL}; f->plan.occ = &g_occ)
MUT(occ_width, g_occ = (trk_occmap_t){0, 2, 1.0f, 0, 0, 0, {0}, g_walk}; f->plan.occ = &g_occ)
MUT(occ_height, g_occ = (trk_occmap_t){2, 0, 1.0f, 0, 0, 0, {0}, g_walk}; f->plan.occ = &g_occ)
MUT(occ_res, g_occ = (trk_occmap_t){2, 2, 0.0f, 0, 0, 0, {0}, g_walk}; f->plan.occ = &g_occ)
MUT(occ_floor, g_occ = (trk_occmap_t){2, 2, 1.0f, 0, 0, 1, {0}, g_walk}; f->plan.occ = &g_occ)
MUT(survey_none, f->plan.radio.model = TRK_RADIO_SURVEY)
MUT(survey_empty, g_survey = (trk_survey_t){0, g_spts, g_sfloors, g_srss}; f->plan.survey = &g_survey;
    f->plan.radio.model = TRK_RADIO_SURVEY)
MUT(survey_pts, g_survey = (trk_survey_t){2, NULL, g_sfloors, g_srss}; f->plan.survey = &g_survey;
    f->plan.radio.model = TRK_RADIO_SURVEY)
MUT(survey_rss, g_survey = (trk_survey_t){2, g_spts, g_sfloors, NULL}; f->plan.survey = &g_survey;
    f->plan.radio.model = TRK_RADIO_SURVEY)
MUT(survey_floors, g_survey = (trk_survey_t){2, g_spts, NULL, g_srss}; f->plan.survey = &g_survey;
    f->plan.radio.model = TRK_RADIO_SURVEY)
MUT(survey_floor, g_sfloors[1] = 1; g_survey = (trk_survey_t){2, g_spts, g_sfloors, g_srss};
    f->plan.survey = &g_survey)
MUT(no_area, f->plan.n_rooms = 0)

static const bad_case_t k_bad[] = {
    {"no floors", mut_no_floor, TRK_E_FORMAT, "no floor"},
    {"floors NULL", mut_floors_null, TRK_E_FORMAT, "no floor"},
    {"floors", mut_many_floors, TRK_E_RANGE, "more floors, APs or rooms than trk/opt.h allows"},
    {"aps", mut_many_aps, TRK_E_RANGE, "more floors, APs or rooms than trk/opt.h allows"},
    {"rooms", mut_many_rooms, TRK_E_RANGE, "more floors, APs or rooms than trk/opt.h allows"},
    {"materials", mut_many_materials, TRK_E_RANGE, "too many materials or AP sets"},
    {"apsets", mut_many_apsets, TRK_E_RANGE, "too many materials or AP sets"},
    {"verts", mut_null_verts, TRK_E_ARG, "NULL array with a non-zero count"},
    {"walls", mut_null_walls, TRK_E_ARG, "NULL array with a non-zero count"},
    {"doors", mut_null_doors, TRK_E_ARG, "NULL array with a non-zero count"},
    {"rooms NULL", mut_null_rooms, TRK_E_ARG, "NULL array with a non-zero count"},
    {"obstacles", mut_null_obst, TRK_E_ARG, "NULL array with a non-zero count"},
    {"aps NULL", mut_null_aps, TRK_E_ARG, "NULL array with a non-zero count"},
    {"apsets NULL", mut_null_apsets, TRK_E_ARG, "NULL array with a non-zero count"},
    {"members", mut_null_members, TRK_E_ARG, "NULL array with a non-zero count"},
    {"materials NULL", mut_null_materials, TRK_E_ARG, "NULL array with a non-zero count"},
    {"cell", mut_cell0, TRK_E_FORMAT, "grid settings must be positive"},
    {"vmax", mut_vmax_nan, TRK_E_FORMAT, "grid settings must be positive"},
    {"dt", mut_dt_huge, TRK_E_FORMAT, "grid settings must be positive"},
    {"freq", mut_freq0, TRK_E_FORMAT, "radio settings out of range"},
    {"d0", mut_d0_neg, TRK_E_FORMAT, "radio settings out of range"},
    {"d_br", mut_dbr0, TRK_E_FORMAT, "radio settings out of range"},
    {"tgn", mut_tgn0, TRK_E_FORMAT, "radio settings out of range"},
    {"d_min", mut_dmin0, TRK_E_FORMAT, "radio settings out of range"},
    {"gamma", mut_gamma0, TRK_E_FORMAT, "radio settings out of range"},
    {"idw power", mut_idwp_neg, TRK_E_FORMAT, "radio settings out of range"},
    {"idw radius", mut_idwr0, TRK_E_FORMAT, "radio settings out of range"},
    {"model", mut_model_bad, TRK_E_FORMAT, "unknown radio model"},
    {"floor name", mut_floor_name, TRK_E_FORMAT, "bad floor outline"},
    {"outline", mut_floor_outline, TRK_E_FORMAT, "bad floor outline"},
    {"material name", mut_mat_name, TRK_E_FORMAT, "bad material"},
    {"material loss", mut_mat_loss, TRK_E_FORMAT, "bad material"},
    {"material NaN", mut_mat_nan, TRK_E_FORMAT, "bad material"},
    {"wall material", mut_wall_mat, TRK_E_FORMAT, "wall material or floor out of range"},
    {"wall floor", mut_wall_floor, TRK_E_FORMAT, "wall material or floor out of range"},
    {"door material", mut_door_mat, TRK_E_FORMAT, "door material or floor out of range"},
    {"door floor", mut_door_floor, TRK_E_FORMAT, "door material or floor out of range"},
    {"room name", mut_room_name, TRK_E_FORMAT, "bad room polygon"},
    {"room count", mut_room_poly_count, TRK_E_FORMAT, "bad room polygon"},
    {"room first", mut_room_poly_first, TRK_E_FORMAT, "bad room polygon"},
    {"room len", mut_room_poly_len, TRK_E_FORMAT, "bad room polygon"},
    {"room floor", mut_room_poly_floor, TRK_E_FORMAT, "bad room polygon"},
    {"obstacle", mut_obst_poly, TRK_E_FORMAT, "bad obstacle polygon"},
    {"ap floor", mut_ap_floor, TRK_E_FORMAT, "AP floor out of range"},
    {"ap dup", mut_ap_dup, TRK_E_FORMAT, "duplicate AP id"},
    {"set name", mut_set_name, TRK_E_FORMAT, "bad AP set"},
    {"set first", mut_set_first, TRK_E_FORMAT, "bad AP set"},
    {"set count", mut_set_count, TRK_E_FORMAT, "bad AP set"},
    {"member", mut_member, TRK_E_FORMAT, "AP set member out of range"},
    {"occ NULL", mut_occ_null, TRK_E_FORMAT, "bad occupancy map"},
    {"occ width", mut_occ_width, TRK_E_FORMAT, "bad occupancy map"},
    {"occ height", mut_occ_height, TRK_E_FORMAT, "bad occupancy map"},
    {"occ res", mut_occ_res, TRK_E_FORMAT, "bad occupancy map"},
    {"occ floor", mut_occ_floor, TRK_E_FORMAT, "bad occupancy map"},
    {"survey none", mut_survey_none, TRK_E_FORMAT, "survey model without survey points"},
    {"survey empty", mut_survey_empty, TRK_E_FORMAT, "survey model without survey points"},
    {"survey pts", mut_survey_pts, TRK_E_FORMAT, "survey model without survey points"},
    {"survey rss", mut_survey_rss, TRK_E_FORMAT, "survey model without survey points"},
    {"survey floors", mut_survey_floors, TRK_E_FORMAT, "survey model without survey points"},
    {"survey floor", mut_survey_floor, TRK_E_FORMAT, "survey point floor out of range"},
    {"no area", mut_no_area, TRK_E_FORMAT, "no walkable area: no rooms, no outline, no occupancy map"},
};

static void test_each_inconsistency(void **state)
{
    fixture_t f;
    const char *what = NULL;
    size_t i, bytes;
    (void)state;
    fx_two_rooms(&f);
    assert_int_equal(trk_plan_check(&f.plan, &what), TRK_OK);
    assert_string_equal(what, "ok");
    assert_int_equal(trk_plan_check(&f.plan, NULL), TRK_OK);
    assert_int_equal(trk_plan_check(NULL, &what), TRK_E_ARG);
    for (i = 0; i < sizeof(k_bad) / sizeof(k_bad[0]); i++) {
        memset(g_sfloors, 0, sizeof(g_sfloors));
        fx_two_rooms(&f);
        k_bad[i].mutate(&f);
        what = NULL;
        if (trk_plan_check(&f.plan, &what) != k_bad[i].st || what == NULL ||
            strcmp(what, k_bad[i].what) != 0) {
            fail_msg("case '%s': status %d, '%s'", k_bad[i].name, (int)trk_plan_check(&f.plan, NULL),
                     what ? what : "(null)");
        }
        /* The compiler refuses the plan with the same status, before touching memory. */
        assert_int_equal(trk_site_compile_size(&f.plan, &bytes), k_bad[i].st);
    }
}

/* An outline alone makes a walkable area; an occupancy map alone too. */
static void test_walkable_alternatives(void **state)
{
    fixture_t f;
    trk_site_store_t st;
    void *ws;
    (void)state;
    fx_two_rooms(&f);
    f.plan.n_rooms = 0;
    f.floors[0].outline.first = fx_rect(&f, 0, 0, 10, 6);
    f.floors[0].outline.count = 4;
    assert_int_equal(trk_plan_check(&f.plan, NULL), TRK_OK);
    ws = compile_or_die(&f.plan, &st);
    assert_non_null(ws);
    assert_int_equal(st.site.n_rooms, 0);
    assert_int_equal(st.site.n_cells, 60);
    free(ws);
    fx_two_rooms(&f);
    f.plan.n_rooms = 0;
    g_occ = (trk_occmap_t){2, 2, 1.0f, 0, 0, 0, {0}, g_walk};
    f.plan.occ = &g_occ;
    assert_int_equal(trk_plan_check(&f.plan, NULL), TRK_OK);
}

static void test_compile_args(void **state)
{
    fixture_t f;
    trk_site_store_t st;
    size_t need = 0;
    uint64_t *ws;
    (void)state;
    fx_two_rooms(&f);
    assert_int_equal(trk_site_compile_size(NULL, &need), TRK_E_ARG);
    assert_int_equal(trk_site_compile_size(&f.plan, NULL), TRK_E_ARG);
    assert_int_equal(trk_site_compile_size(&f.plan, &need), TRK_OK);
    ws = malloc(need + 8);
    assert_non_null(ws);
    assert_int_equal(trk_site_compile(NULL, ws, need, &st, NULL), TRK_E_ARG);
    assert_int_equal(trk_site_compile(&f.plan, NULL, need, &st, NULL), TRK_E_ARG);
    assert_int_equal(trk_site_compile(&f.plan, ws, need, NULL, NULL), TRK_E_ARG);
    assert_int_equal(trk_site_compile(&f.plan, (char *)ws + 4, need, &st, NULL), TRK_E_ARG);
    assert_int_equal(trk_site_compile(&f.plan, ws, need - 1, &st, NULL), TRK_E_NOMEM);
    f.plan.n_floors = 0;
    assert_int_equal(trk_site_compile(&f.plan, ws, need, &st, NULL), TRK_E_FORMAT);
    fx_two_rooms(&f);
    assert_int_equal(trk_site_compile(&f.plan, ws, need, &st, NULL), TRK_OK);
    free(ws);
    /* A grid of more cells than 32 bits index: refused as a range error, not allocated. */
    fx_two_rooms(&f);
    f.plan.grid.cell_m = 1e-4f;
    assert_int_equal(trk_site_compile_size(&f.plan, &need), TRK_E_RANGE);
    /* Rooms that cover no cell centre: nothing walkable. */
    fx_init(&f);
    fx_room(&f, "sliver", 0.1f, 0.1f, 0.2f, 0.2f);
    assert_int_equal(trk_site_compile_size(&f.plan, &need), TRK_E_EMPTY);
}

/* The radio map saturates at the int16 range of centi-dBm instead of wrapping. */
static void test_rss_saturates(void **state)
{
    fixture_t f;
    trk_site_store_t st;
    void *ws;
    (void)state;
    fx_two_rooms(&f);
    f.plan.radio.tx_dbm = 900.0f;
    ws = compile_or_die(&f.plan, &st);
    assert_non_null(ws);
    assert_int_equal(st.site.rss[0], INT16_MAX);
    free(ws);
    fx_two_rooms(&f);
    f.plan.radio.tx_dbm = -900.0f;
    f.plan.radio.none_below_dbm = -2000.0f;
    ws = compile_or_die(&f.plan, &st);
    assert_non_null(ws);
    assert_int_equal(st.site.rss[0], INT16_MIN + 1);
    free(ws);
}

/* Levels below none_below_dbm are stored as "not heard"; a survey fits every AP (one
 * distance: the site's gamma with a fitted intercept; no point: the site's values); a reach
 * table beyond 32-bit indices is refused. */
static void test_compile_limits(void **state)
{
    static fixture_t f;
    trk_site_store_t st;
    trk_pt_t pts[3] = {{1.0f, 1.0f}, {3.0f, 2.0f}, {8.0f, 2.0f}};
    uint8_t floors[3] = {0, 0, 0};
    float rss[6];
    trk_survey_t sv;
    size_t need, i, none = 0, heard = 0;
    void *ws;
    (void)state;
    fx_two_rooms(&f);
    f.plan.radio.none_below_dbm = -55.0f;
    ws = compile_or_die(&f.plan, &st);
    assert_non_null(ws);
    for (i = 0; i < (size_t)st.site.n_cells * st.site.n_aps; i++) {
        if (st.site.rss[i] == TRK_RSS_NONE) {
            none++;
        } else {
            assert_true(st.site.rss[i] >= -5500);
            heard++;
        }
    }
    assert_true(none > 0 && heard > 0);
    free(ws);
    /* Survey: AP 1 heard at three points, AP 2 at one (and then at none). */
    fx_two_rooms(&f);
    rss[0] = -40.0f;
    rss[1] = -70.0f;
    rss[2] = -50.0f;
    rss[3] = NAN;
    rss[4] = -60.0f;
    rss[5] = NAN;
    sv.n_points = 3;
    sv.pts = pts;
    sv.floors = floors;
    sv.rss = rss;
    f.plan.survey = &sv;
    f.plan.radio.model = TRK_RADIO_SURVEY;
    assert_int_equal(trk_site_compile_size(&f.plan, &need), TRK_OK);
    ws = malloc(need);
    assert_non_null(ws);
    assert_int_equal(trk_site_compile(&f.plan, ws, need, &st, NULL), TRK_OK);
    assert_int_equal(st.aux.fit[0].n_used, 3);
    assert_int_equal(st.aux.fit[1].n_used, 1);
    assert_true(st.aux.fit[1].gamma == f.plan.radio.gamma);
    assert_true(st.aux.fit[1].rmse_db < 1e-4f); /* one point: the intercept fits it exactly */
    rss[1] = NAN;
    assert_int_equal(trk_site_compile(&f.plan, ws, need, &st, NULL), TRK_OK);
    assert_int_equal(st.aux.fit[1].n_used, 0);
    assert_true(st.aux.fit[1].gamma == f.plan.radio.gamma);
    assert_true(st.aux.fit[1].pl0_db == f.plan.radio.pl0_db);
    free(ws);
    /* A 60 m step on a 10 cm grid: 6000 cells, each reaching about a million: more reach
     * entries than 32 bits index. */
    fx_two_rooms(&f);
    f.plan.grid.cell_m = 0.1f;
    f.plan.grid.vmax_mps = 60.0f;
    assert_int_equal(trk_site_compile_size(&f.plan, &need), TRK_E_RANGE);
}

static void test_names_and_tables(void **state)
{
    uint32_t m = 99, n = 0, i;
    const trk_material_t *mats;
    (void)state;
    for (i = 0; i <= TRK_RADIO_SURVEY; i++) {
        assert_int_equal(trk_radio_model_parse(trk_radio_model_name(i), &m), TRK_OK);
        assert_int_equal(m, i);
    }
    assert_string_equal(trk_radio_model_name(TRK_RADIO_SURVEY + 1), "unknown");
    assert_int_equal(trk_radio_model_parse("unknown", &m), TRK_E_NOTFOUND);
    assert_int_equal(trk_radio_model_parse(NULL, &m), TRK_E_ARG);
    assert_int_equal(trk_radio_model_parse("tgn", NULL), TRK_E_ARG);
    mats = trk_material_defaults(&n);
    assert_true(n >= 10);
    assert_string_equal(mats[0].name, "air");
    assert_ptr_equal(trk_material_defaults(NULL), mats);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_each_inconsistency), cmocka_unit_test(test_walkable_alternatives),
        cmocka_unit_test(test_compile_args),       cmocka_unit_test(test_rss_saturates),
        cmocka_unit_test(test_compile_limits),     cmocka_unit_test(test_names_and_tables),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
