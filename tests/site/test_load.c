/* Host loaders (daemon/common): exact error messages for bad site JSON, bad PGM/YAML maps;
 * an occupancy-map site compiled end to end. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "doc.h"
#include "siteload.h"
#include "trk/compile.h"
#include "compile_util.h"

#define DATA TRK_TEST_DATA_DIR "/site/data/"

/* The message must be exactly: file name, then @p want_rest. */
static void expect_site_error(const char *file, trk_status_t want_st, const char *want_rest)
{
    trkd_site_plan_t sp;
    char err[512] = "", want[512];
    trk_status_t st = trkd_site_load(file, &sp, err, sizeof err);
    snprintf(want, sizeof want, "%s%s", file, want_rest);
    assert_int_equal(st, want_st);
    assert_string_equal(err, want);
    trkd_site_plan_free(&sp);
}

static void test_unknown_material(void **state)
{
    (void)state;
    expect_site_error(DATA "bad_material.json", TRK_E_FORMAT,
                      ":9: key 'walls[3].material': unknown material 'brik'");
}

static void test_syntax_error(void **state)
{
    (void)state;
    expect_site_error(DATA "bad_syntax.json", TRK_E_FORMAT,
                      ":4:10: syntax error: did not find expected ',' or '}' "
                      "while parsing a flow mapping");
}

static void test_missing_key(void **state)
{
    (void)state;
    expect_site_error(DATA "bad_missing.json", TRK_E_FORMAT, ":4: key 'doors[0].to': required key missing");
}

static void test_not_a_number(void **state)
{
    (void)state;
    expect_site_error(DATA "bad_number.json", TRK_E_FORMAT,
                      ":5: key 'aps[1].x': expected a number, got 'far'");
}

static void test_unknown_key(void **state)
{
    (void)state;
    expect_site_error(DATA "bad_key.json", TRK_E_FORMAT,
                      ":3: key 'grid': unknown key 'vmax' (known: cell_m, vmax_mps, dt_s)");
}

static void test_unknown_ap_in_set(void **state)
{
    (void)state;
    expect_site_error(DATA "bad_apset.json", TRK_E_FORMAT, ":4: key 'ap_sets.few[1]': unknown AP id 99");
}

/* AP names (aps[].name): kept with their ids for CSV logs that name APs; unique; never
 * read as numbers. */
static void test_ap_names(void **state)
{
    trkd_site_plan_t sp;
    char err[512] = "";
    (void)state;
    assert_int_equal(trkd_site_load(DATA "ap_names.json", &sp, err, sizeof err), TRK_OK);
    assert_int_equal(sp.n_ap_names, 2);
    assert_string_equal(sp.ap_names[0].name, "hall-north");
    assert_int_equal(sp.ap_names[0].id, 12);
    assert_string_equal(sp.ap_names[1].name, "kitchen");
    assert_int_equal(sp.ap_names[1].id, 14);
    trkd_site_plan_free(&sp);
    expect_site_error(DATA "bad_ap_name.json", TRK_E_FORMAT,
                      ":4: key 'aps[1].name': duplicate AP name 'kitchen'");
    expect_site_error(DATA "bad_ap_name_digit.json", TRK_E_FORMAT,
                      ":3: key 'aps[0].name': AP name '12b' must not start with a digit or "
                      "hold ',' or blanks");
}

static void test_unknown_model(void **state)
{
    (void)state;
    expect_site_error(DATA "bad_model.json", TRK_E_FORMAT,
                      ":3: key 'radio.model': expected free_space, seed_two_slope, tgn, "
                      "multi_wall, dominant_path or survey, got 'whipp'");
}

static void test_bad_cell_size(void **state)
{
    (void)state;
    expect_site_error(DATA "bad_cell.json", TRK_E_FORMAT,
                      ":3: key 'grid.cell_m': expected a value in (0, 1000] m, got '-1'");
}

static void test_door_off_wall(void **state)
{
    (void)state;
    expect_site_error(DATA "bad_door.json", TRK_E_FORMAT,
                      ":6: key 'doors[1]': door does not lie on a wall (within 0.05 m)");
}

static void test_missing_file(void **state)
{
    (void)state;
    expect_site_error(DATA "nope.json", TRK_E_IO, ": cannot open: No such file or directory");
}

static void test_pgm_errors(void **state)
{
    static const unsigned char p6[] = "P6\n2 2\n255\n\0\0\0\0\0\0\0\0\0\0\0\0";
    static const unsigned char deep[] = "P5\n2 2\n65535\n\0\0\0\0\0\0\0\0";
    static const unsigned char trunc[] = "P5\n4 4\n255\n\1\2\3";
    static const unsigned char nohdr[] = "P5\n4\n";
    static const unsigned char ascii[] = "P2\n2 1\n15\n0 15\n";
    char err[256];
    uint32_t w, h;
    uint8_t *pix;
    (void)state;
    assert_int_equal(trkd_pgm_decode("m.pgm", p6, sizeof p6 - 1, &w, &h, &pix, err, sizeof err),
                     TRK_E_FORMAT);
    assert_string_equal(err, "m.pgm: not a PGM file (magic 'P6', expected 'P5' or 'P2')");
    assert_int_equal(trkd_pgm_decode("m.pgm", deep, sizeof deep - 1, &w, &h, &pix, err, sizeof err),
                     TRK_E_FORMAT);
    assert_string_equal(err, "m.pgm: maxval 65535 not supported (8-bit PGM only)");
    assert_int_equal(trkd_pgm_decode("m.pgm", trunc, sizeof trunc - 1, &w, &h, &pix, err, sizeof err),
                     TRK_E_FORMAT);
    assert_string_equal(err, "m.pgm: truncated pixel data: 3 of 16 bytes");
    assert_int_equal(trkd_pgm_decode("m.pgm", nohdr, sizeof nohdr - 1, &w, &h, &pix, err, sizeof err),
                     TRK_E_FORMAT);
    assert_string_equal(err, "m.pgm: bad PGM header (expected width, height and maxval)");
    assert_int_equal(trkd_pgm_decode("m.pgm", ascii, sizeof ascii - 1, &w, &h, &pix, err, sizeof err),
                     TRK_OK);
    assert_int_equal(w, 2);
    assert_int_equal(h, 1);
    assert_int_equal(pix[0], 0);
    assert_int_equal(pix[1], 255);
    free(pix);
}

static void test_occ_yaml_errors(void **state)
{
    trk_occmap_t occ;
    uint8_t *pix = NULL;
    char err[256];
    (void)state;
    assert_int_equal(trkd_occ_load(DATA "occ_rotated.yaml", &occ, &pix, err, sizeof err), TRK_E_UNSUPPORTED);
    assert_string_equal(err, DATA "occ_rotated.yaml:3: key 'origin[2]': rotated maps "
                                  "(yaw 0.5) are not supported");
    assert_int_equal(trkd_occ_load(DATA "occ_trunc.yaml", &occ, &pix, err, sizeof err), TRK_E_FORMAT);
    assert_string_equal(err, DATA "trunc.pgm: truncated pixel data: 100 of 240 bytes");
    assert_null(pix);
}

/* Radio presets (issue 14 item 4): the preset's level, ref_dbm over it, a per-AP reference
 * level folded into the AP's offset, a key next to the preset overriding it; the errors. */
static void test_radio_presets(void **state)
{
    trkd_site_plan_t sp;
    char err[512] = "";
    (void)state;
    assert_int_equal(trkd_site_load(DATA "preset_site.json", &sp, err, sizeof err), TRK_OK);
    /* ble, then ref_dbm -65: tx = -65 + 40.05 */
    assert_float_equal(sp.plan.radio.tx_dbm - sp.plan.radio.pl0_db, -65.0f, 1e-4f);
    assert_float_equal(sp.plan.radio.pl0_db, 40.05f, 1e-4f);
    assert_float_equal(sp.plan.radio.gamma, 2.0f, 1e-6f);
    assert_int_equal(sp.plan.n_aps, 2);
    assert_float_equal(sp.plan.aps[0].offset_db, 0.0f, 1e-6f);
    /* AP 2 hears its tags 5 dB stronger than the site's level: readings -5 dB, plus 1.5. */
    assert_float_equal(sp.plan.aps[1].offset_db, 1.5f - 5.0f, 1e-4f);
    trkd_site_plan_free(&sp);
    assert_int_equal(trkd_site_load(DATA "preset_zigbee_site.json", &sp, err, sizeof err), TRK_OK);
    assert_float_equal(sp.plan.radio.tx_dbm, 0.0f, 1e-4f);
    assert_float_equal(sp.plan.radio.gamma, 2.5f, 1e-6f);
    trkd_site_plan_free(&sp);
    expect_site_error(DATA "bad_preset.json", TRK_E_FORMAT,
                      ":3: key 'radio.preset': expected zigbee, 802.15.4 or ble, got 'lora'");
    expect_site_error(DATA "bad_ref_tx.json", TRK_E_FORMAT,
                      ":3: key 'radio.ref_dbm': give either tx_dbm or ref_dbm (ref_dbm = tx_dbm - pl0_db)");
}

static void test_occupancy_site(void **state)
{
    trkd_site_plan_t sp;
    trk_site_store_t st;
    char err[512] = "";
    void *ws;
    uint32_t a, b;
    (void)state;
    assert_int_equal(trkd_site_load(DATA "occ_site.json", &sp, err, sizeof err), TRK_OK);
    assert_int_equal(sp.occ.width, 20);
    assert_int_equal(sp.occ.height, 12);
    ws = compile_or_die(&sp.plan, &st);
    assert_non_null(ws);
    /* West 10 x 12 pixels free, minus the wall column (12 px) plus its 2-px door gap. */
    assert_int_equal(st.site.n_cells, 110);
    /* Free pixels outside every room are walkable but have no room. */
    a = trk_site_cell_at(&st.site, 0, 4.75f, 0.25f);
    assert_true(a != TRK_CELL_NONE);
    assert_int_equal(st.site.cells[a].room, 0);
    assert_int_equal(trk_site_cell_at(&st.site, 0, 2.75f, 0.25f), TRK_CELL_NONE);
    assert_int_equal(trk_site_cell_at(&st.site, 0, 7.25f, 3.0f), TRK_CELL_NONE);
    /* Across the occupied column: blocked at the bottom, open at the door gap (y 4..5). */
    a = trk_site_cell_at(&st.site, 0, 2.25f, 0.25f);
    b = trk_site_cell_at(&st.site, 0, 3.25f, 0.25f);
    assert_false(reaches(&st.site, a, b));
    a = trk_site_cell_at(&st.site, 0, 2.25f, 4.25f);
    b = trk_site_cell_at(&st.site, 0, 3.25f, 4.25f);
    assert_true(reaches(&st.site, a, b));
    free(ws);
    trkd_site_plan_free(&sp);
}

static void test_thin_occupied_line_blocks_moves(void **state)
{
    trkd_site_plan_t sp;
    trk_site_store_t st;
    char err[512] = "";
    void *ws;
    uint32_t a, b;
    (void)state;
    /* A 10 cm occupied line at x 5.0..5.1 with a gap at y 4..5, mapped at 0.1 m, gridded at
     * 1 m: every cell centre is free, but moves across the line are blocked outside the gap. */
    assert_int_equal(trkd_site_load(DATA "thin_wall_site.json", &sp, err, sizeof err), TRK_OK);
    ws = compile_or_die(&sp.plan, &st);
    assert_non_null(ws);
    assert_int_equal(st.site.n_cells, 60);
    a = trk_site_cell_at(&st.site, 0, 4.5f, 0.5f);
    b = trk_site_cell_at(&st.site, 0, 5.5f, 0.5f);
    assert_false(reaches(&st.site, a, b));
    a = trk_site_cell_at(&st.site, 0, 4.5f, 4.5f);
    b = trk_site_cell_at(&st.site, 0, 5.5f, 4.5f);
    assert_true(reaches(&st.site, a, b));
    free(ws);
    trkd_site_plan_free(&sp);
}

static void test_survey_csv(void **state)
{
    trkd_site_plan_t sp;
    trk_site_store_t st;
    char err[512] = "";
    void *ws;
    (void)state;
    assert_int_equal(trkd_site_load(DATA "survey_site.json", &sp, err, sizeof err), TRK_OK);
    assert_int_equal(sp.survey.n_points, 60);
    ws = compile_or_die(&sp.plan, &st);
    assert_non_null(ws);
    /* The +-0.5 dB rows average out: the planted model comes back. */
    assert_float_equal(st.aux.fit[0].pl0_db, 45.0f, 0.01f);
    assert_float_equal(st.aux.fit[0].gamma, 2.7f, 0.001f);
    assert_float_equal(st.aux.fit[1].pl0_db, 38.0f, 0.01f);
    assert_float_equal(st.aux.fit[1].gamma, 3.3f, 0.001f);
    free(ws);
    trkd_site_plan_free(&sp);
    assert_int_equal(trkd_site_load(DATA "survey_bad_site.json", &sp, err, sizeof err), TRK_E_FORMAT);
    assert_string_equal(err, DATA "survey_bad.csv:3: column 'rss_dbm': expected a number");
    trkd_site_plan_free(&sp);
}

/* Floors with slabs and the connectors between them (docs/site-format.md "Connectors"). */
static void test_floors_and_connectors(void **state)
{
    trkd_site_plan_t sp;
    trk_site_store_t st;
    char err[512] = "";
    const trk_connector_t *c;
    void *ws;
    (void)state;
    assert_int_equal(trkd_site_load(DATA "floors_site.json", &sp, err, sizeof err), TRK_OK);
    assert_int_equal(sp.plan.n_floors, 3);
    assert_non_null(sp.plan.slab_loss_db);
    assert_float_equal(sp.plan.slab_loss_db[1], 22.0f, 0); /* a material */
    assert_float_equal(sp.plan.slab_loss_db[2], 12.5f, 0); /* dB */
    assert_int_equal(sp.plan.n_connectors, 3);
    c = sp.plan.connectors;
    assert_string_equal(c[0].name, "stairs");
    assert_int_equal(c[0].kind, TRK_CONNECTOR_STAIRS);
    assert_int_equal(c[0].floor_a, 0);
    assert_int_equal(c[0].floor_b, 1);
    /* Default stairs time: run (hypot(7, 1) m) plus rise (3 m) at 0.6 m/s. */
    assert_float_equal(c[0].travel_s, (float)((sqrt(50.0) + 3.0) / 0.6), 1e-3);
    assert_int_equal(c[1].kind, TRK_CONNECTOR_LIFT);
    assert_int_equal(c[1].floor_b, 2);
    assert_float_equal(c[1].travel_s, 5.0f + 6.0f, 1e-4); /* doors + 6 m at 1 m/s */
    assert_float_equal(c[2].travel_s, 6.0f, 0);           /* given */
    ws = compile_or_die(&sp.plan, &st);
    assert_non_null(ws);
    assert_int_equal(st.site.n_cells, 3 * 40 + 16 + 10 + 5);
    assert_int_equal(st.plan.connectors[2].n_cells, 5);
    free(ws);
    trkd_site_plan_free(&sp);
}

static void test_connector_errors(void **state)
{
    trkd_site_plan_t sp;
    trk_site_store_t st;
    trk_compile_stats_t stats;
    char err[512] = "";
    size_t need = 0;
    void *ws;
    (void)state;
    expect_site_error(DATA "bad_connector_floor.json", TRK_E_FORMAT,
                      ":5: key 'connectors[0].to': a connector joins two different floors");
    expect_site_error(DATA "bad_connector_kind.json", TRK_E_FORMAT,
                      ":5: key 'connectors[0].kind': expected stairs or lift, got 'escalator'");
    expect_site_error(DATA "bad_slab.json", TRK_E_FORMAT,
                      ":2: key 'floors[0].slab': the lowest floor has no slab under it (give 'slab' on the "
                      "floors above)");
    /* An end off the grid loads (the loader has no grid) and is named by the compiler. */
    assert_int_equal(trkd_site_load(DATA "bad_connector_end.json", &sp, err, sizeof err), TRK_OK);
    assert_int_equal(trk_site_compile_size(&sp.plan, &need), TRK_OK);
    ws = malloc(need);
    assert_non_null(ws);
    assert_int_equal(trk_site_compile(&sp.plan, ws, need, &st, &stats), TRK_E_FORMAT);
    assert_int_equal(stats.bad_connector, 1);
    free(ws);
    trkd_site_plan_free(&sp);
}

static void test_doc_tree_yaml_and_getters(void **state)
{
    static const char y[] = "a: 1.5\nb:\n  - x\n  - 'y'\nc: {d: true}\nn: null\n";
    trkd_doc_t *d = NULL;
    trkd_ctx_t cx;
    char err[256];
    double v;
    int bl;
    const char *s;
    (void)state;
    assert_int_equal(trkd_doc_parse("t.yaml", y, sizeof y - 1, &d, err, sizeof err), TRK_OK);
    cx.doc = d;
    cx.err = err;
    cx.errlen = sizeof err;
    assert_int_equal(trkd_get_double(&cx, d->root, "a", 1, 0, &v), TRK_OK);
    assert_float_equal(v, 1.5, 0.0);
    assert_int_equal(trkd_get_double(&cx, d->root, "n", 0, 7.0, &v), TRK_OK);
    assert_float_equal(v, 7.0, 0.0);
    assert_string_equal(trkd_map_get(d->root, "b")->items[1]->path, "b[1]");
    assert_int_equal(trkd_map_get(d->root, "b")->items[1]->line, 4);
    assert_int_equal(trkd_get_bool(&cx, trkd_map_get(d->root, "c"), "d", 1, 0, &bl), TRK_OK);
    assert_int_equal(bl, 1);
    assert_int_equal(trkd_get_string(&cx, d->root, "z", 1, NULL, &s), TRK_E_FORMAT);
    assert_string_equal(err, "t.yaml:1: key 'z': required key missing");
    assert_int_equal(trkd_node_double(&cx, trkd_map_get(d->root, "b"), &v), TRK_E_FORMAT);
    assert_string_equal(err, "t.yaml:3: key 'b': expected a number, got a list");
    trkd_doc_free(d);
    assert_int_equal(trkd_doc_parse("t.yaml", "a: 1\na: 2\n", 10, &d, err, sizeof err), TRK_E_FORMAT);
    assert_string_equal(err, "t.yaml:2: key 'a': duplicate key");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_unknown_material),
        cmocka_unit_test(test_syntax_error),
        cmocka_unit_test(test_missing_key),
        cmocka_unit_test(test_not_a_number),
        cmocka_unit_test(test_unknown_key),
        cmocka_unit_test(test_unknown_ap_in_set),
        cmocka_unit_test(test_ap_names),
        cmocka_unit_test(test_unknown_model),
        cmocka_unit_test(test_bad_cell_size),
        cmocka_unit_test(test_door_off_wall),
        cmocka_unit_test(test_missing_file),
        cmocka_unit_test(test_pgm_errors),
        cmocka_unit_test(test_occ_yaml_errors),
        cmocka_unit_test(test_occupancy_site),
        cmocka_unit_test(test_thin_occupied_line_blocks_moves),
        cmocka_unit_test(test_survey_csv),
        cmocka_unit_test(test_floors_and_connectors),
        cmocka_unit_test(test_connector_errors),
        cmocka_unit_test(test_radio_presets),
        cmocka_unit_test(test_doc_tree_yaml_and_getters),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
