/* The live map's /site.json (daemon/trackd/sitejson.c) for the trackd test site
 * (tests/trackd/site.json, compiled at start): name, cell size, every AP, the floor with its
 * outline and grid, the wall with its material, the door, both rooms and no obstacle, numbers
 * with 2 decimals; a site without its plan gives the APs only; the AP id list; a site of three
 * floors with its connectors. */
#include <cjson/cJSON.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "sitejson.h"
#include "track.h"

#define SITE_JSON TRK_TEST_DATA_DIR "/trackd/site.json"

static double num(const cJSON *o, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    assert_non_null(v);
    assert_true(cJSON_IsNumber(v));
    return v->valuedouble;
}

static void expect_pt(const cJSON *a, double x, double y)
{
    assert_true(cJSON_IsArray(a));
    assert_int_equal(cJSON_GetArraySize(a), 2);
    assert_true(cJSON_GetArrayItem(a, 0)->valuedouble == x);
    assert_true(cJSON_GetArrayItem(a, 1)->valuedouble == y);
}

static void test_site_json(void **state)
{
    trkd_track_t tr;
    trk_tracker_cfg_t cfg;
    trk_site_t bare;
    char err[256], *txt;
    cJSON *root, *a, *f, *w;
    uint32_t *ids;
    size_t n = 99;
    (void)state;
    trk_tracker_cfg_default(&cfg);
    assert_int_equal(trkd_track_init(&tr, SITE_JSON, &cfg, NULL, err, sizeof err), TRK_OK);
    txt = trkd_site_json(tr.site, "trackd-test");
    assert_non_null(txt);
    /* Two decimals, written as raw numbers. */
    assert_non_null(strstr(txt, "\"cell\":1.00,"));
    assert_non_null(strstr(txt, "\"x\":10.50,"));
    root = cJSON_Parse(txt);
    assert_non_null(root);
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(root, "name")->valuestring, "trackd-test");
    assert_true(num(root, "cell") == 1.0);
    a = cJSON_GetObjectItemCaseSensitive(root, "aps");
    assert_int_equal(cJSON_GetArraySize(a), 4);
    assert_true(num(cJSON_GetArrayItem(a, 3), "id") == 14);
    assert_true(num(cJSON_GetArrayItem(a, 3), "x") == 10.5);
    assert_true(num(cJSON_GetArrayItem(a, 3), "y") == 4.5);
    assert_true(num(cJSON_GetArrayItem(a, 3), "floor") == 0);
    f = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(root, "floors"), 0);
    assert_non_null(f);
    assert_true(num(f, "nx") == 12 && num(f, "ny") == 6);
    expect_pt(cJSON_GetObjectItemCaseSensitive(f, "grid_origin"), 0.0, 0.0);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(f, "outline")), 4);
    w = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(root, "walls"), 0);
    assert_non_null(w);
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(w, "material")->valuestring, "wood");
    expect_pt(cJSON_GetObjectItemCaseSensitive(w, "a"), 6.0, 0.0);
    expect_pt(cJSON_GetObjectItemCaseSensitive(w, "b"), 6.0, 6.0);
    w = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(root, "doors"), 0);
    assert_non_null(w);
    assert_null(cJSON_GetObjectItemCaseSensitive(w, "material"));
    expect_pt(cJSON_GetObjectItemCaseSensitive(w, "a"), 6.0, 2.0);
    a = cJSON_GetObjectItemCaseSensitive(root, "rooms");
    assert_int_equal(cJSON_GetArraySize(a), 2);
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(a, 1), "name")->valuestring,
                        "east");
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(a, 1), "poly")),
                     4);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(root, "obstacles")), 0);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(root, "connectors")), 0);
    cJSON_Delete(root);
    free(txt);
    /* Without the plan: name, cell and APs, no geometry. */
    bare = *tr.site;
    bare.plan = NULL;
    txt = trkd_site_json(&bare, NULL);
    assert_non_null(txt);
    root = cJSON_Parse(txt);
    assert_non_null(root);
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(root, "name")->valuestring, "");
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(root, "aps")), 4);
    assert_null(cJSON_GetObjectItemCaseSensitive(root, "floors"));
    cJSON_Delete(root);
    free(txt);
    assert_null(trkd_site_json(NULL, "x"));
    ids = trkd_site_ap_ids(tr.site, &n);
    assert_non_null(ids);
    assert_int_equal(n, 4);
    assert_int_equal(ids[0], 11);
    assert_int_equal(ids[3], 14);
    free(ids);
    assert_null(trkd_site_ap_ids(NULL, &n));
    assert_int_equal(n, 0);
    trkd_track_free(&tr);
}

/* Three floors joined by stairs, a lift and a ladder (tests/site/data/floors_site.json): every
 * floor and each connector with its ends, floors, kind and travel time. */
static void test_site_json_floors(void **state)
{
    trkd_track_t tr;
    trk_tracker_cfg_t cfg;
    char err[256], *txt;
    cJSON *root, *a, *c;
    (void)state;
    trk_tracker_cfg_default(&cfg);
    assert_int_equal(
        trkd_track_init(&tr, TRK_TEST_DATA_DIR "/site/data/floors_site.json", &cfg, NULL, err, sizeof err),
        TRK_OK);
    txt = trkd_site_json(tr.site, "floors");
    assert_non_null(txt);
    root = cJSON_Parse(txt);
    assert_non_null(root);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(root, "floors")), 3);
    a = cJSON_GetObjectItemCaseSensitive(root, "connectors");
    assert_int_equal(cJSON_GetArraySize(a), 3);
    c = cJSON_GetArrayItem(a, 0);
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(c, "name")->valuestring, "stairs");
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(c, "kind")->valuestring, "stairs");
    expect_pt(cJSON_GetObjectItemCaseSensitive(c, "a"), 1.5, 1.5);
    expect_pt(cJSON_GetObjectItemCaseSensitive(c, "b"), 8.5, 2.5);
    assert_true(num(c, "floor_a") == 0 && num(c, "floor_b") == 1);
    assert_true(num(c, "travel_s") == 16.79); /* (hypot(7, 1) + 3) / 0.6, two decimals */
    c = cJSON_GetArrayItem(a, 1);
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(c, "kind")->valuestring, "lift");
    assert_true(num(c, "floor_b") == 2 && num(c, "travel_s") == 11.0);
    cJSON_Delete(root);
    free(txt);
    trkd_track_free(&tr);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_site_json),
        cmocka_unit_test(test_site_json_floors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
