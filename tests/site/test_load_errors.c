/* trkd_site_load() on one malformed site JSON per case: the status and the exact message
 * (file:line: key '...': what), for every section of the format (floors, materials, walls
 * with points, doors, rooms, obstacles, APs and names, AP sets, grid and radio ranges).
 * The documents are written to the build tree by the test itself. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "siteload.h"

/* Rooms and APs every case may reuse; each case adds or replaces one key. */
#define HEAD "{\"format\": \"trk-site\", \"version\": 1,\n"
#define ROOM "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}]"
#define AP "\"aps\": [{\"id\": 1, \"x\": 1, \"y\": 1}]"

typedef struct load_case {
    const char *body; /* the document after HEAD */
    trk_status_t st;
    const char *msg; /* after "<file>" */
} load_case_t;

static const load_case_t k_cases[] = {
    {"\"floors\": [],\n" ROOM ", " AP "}", TRK_OK, ""},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\", \"z_m\": 3}],\n"
     "\"rooms\": [{\"name\": \"a\", \"floor\": \"up\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}],\n"
     "\"aps\": [{\"id\": 1, \"x\": 1, \"y\": 1, \"floor\": 1}],\n"
     "\"outline\": [[0,0],[5,0],[5,5]]}",
     TRK_OK, ""},
    {"\"floors\": [{\"name\": \"g\"}],\n\"rooms\": [{\"name\": \"a\", \"floor\": \"roof\", "
     "\"polygon\": [[0,0],[4,0],[4,3]]}], " AP "}",
     TRK_E_FORMAT, ":3: key 'rooms[0].floor': unknown floor 'roof'"},
    {"\"floors\": [{\"name\": \"g\"}],\n" ROOM ",\n\"aps\": [{\"id\": 1, \"x\": 1, \"y\": 1, "
     "\"floor\": 1}]}",
     TRK_E_FORMAT,
     ":4: key 'aps[0].floor': expected an integer in [0, 0], got '1'"},
    {"\"floors\": [{\"z_m\": 0}],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'floors[0].name': required key missing"},
    {"\"floors\": [{\"name\": \"\"}],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'floors[0].name': name '' must have 1 to 31 bytes"},
    {"\"floors\": [{\"name\": \"g\", \"height\": 1}],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'floors[0]': unknown key 'height'"},
    {"\"floors\": [1],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'floors[0]': expected a map, got a scalar"},
    {"\"floors\": [{\"name\": \"0\"},{\"name\": \"1\"},{\"name\": \"2\"},{\"name\": \"3\"},"
     "{\"name\": \"4\"},{\"name\": \"5\"},{\"name\": \"6\"},{\"name\": \"7\"},{\"name\": \"8\"}],\n"
     ROOM ", " AP "}",
     TRK_E_FORMAT,
     ":2: key 'floors': at most 8 floors"},
    {"\"floors\": [{\"name\": \"g\", \"outline\": [[0,0],[1,1]]}],\n" ROOM ", " AP "}",
     TRK_E_FORMAT,
     ":2: key 'floors[0].outline': a polygon needs at least 3 points, got 2"},
    {"\"materials\": {\"steel\": {\"loss_db\": 25}, \"air\": 0.5},\n"
     "\"walls\": [{\"from\": [2,0], \"to\": [2,3], \"material\": \"steel\"}],\n" ROOM ", " AP "}",
     TRK_OK, ""},
    {"\"materials\": {\"steel\": {\"loss\": 25}},\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'materials.steel': unknown key 'loss'"},
    {"\"materials\": {\"steel\": 250},\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'materials.steel': loss must be in [0, 200] dB, got 250"},
    {"\"materials\": {\"steel\": -1},\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'materials.steel': loss must be in [0, 200] dB, got -1"},
    {"\"materials\": {\"a_name_that_is_much_too_long_for_it\": 1},\n" ROOM ", " AP "}",
     TRK_E_FORMAT,
     ":2: key 'materials.a_name_that_is_much_too_long_for_it': name 'a_name_that_is_much_too_long_for_it' must have 1 to 31 bytes"},
    {"\"materials\": [1],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'materials': expected a map, got a list"},
    {"\"walls\": [{\"material\": \"brick\", \"points\": [[0,0],[4,0],[4,3]], \"closed\": true}],\n" ROOM ", " AP "}",
     TRK_OK, ""},
    {"\"walls\": [{\"material\": \"brick\", \"points\": [[0,0],[4,0]], \"from\": [0,0]}],\n" ROOM ", " AP "}",
     TRK_E_FORMAT,
     ":2: key 'walls[0]': give either 'points' or 'from'/'to'"},
    {"\"walls\": [{\"material\": \"brick\", \"points\": [[0,0]]}],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'walls[0].points': a wall polyline needs at least 2 points"},
    {"\"walls\": [{\"material\": \"brick\", \"points\": [[0,0],[1]]}],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'walls[0].points[1]': expected a point [x, y]"},
    {"\"walls\": [{\"material\": \"brick\", \"points\": [[0,0],[1,1]], \"closed\": 3}],\n" ROOM ", " AP "}",
     TRK_E_FORMAT,
     ":2: key 'walls[0].closed': expected true or false, got '3'"},
    {"\"walls\": [{\"material\": \"brick\", \"from\": [0,0]}],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'walls[0].to': required key missing"},
    {"\"walls\": [{\"material\": \"brick\", \"from\": [0,\"a\"], \"to\": [1,1]}],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'walls[0].from[1]': expected a number, got 'a'"},
    {"\"walls\": [5],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'walls[0]': expected a map, got a scalar"},
    {"\"walls\": [{\"material\": \"brick\", \"from\": [0,0], \"to\": [1,1], \"floor\": 2}],\n" ROOM ", " AP "}",
     TRK_E_FORMAT,
     ":2: key 'walls[0].floor': expected an integer in [0, 0], got '2'"},
    {"\"doors\": [3],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'doors[0]': expected a map, got a scalar"},
    {"\"doors\": [{\"from\": [0,0], \"to\": [1,1], \"width\": 1}],\n" ROOM ", " AP "}",
     TRK_E_FORMAT,
     ":2: key 'doors[0]': unknown key 'width'"},
    {"\"doors\": [{\"from\": [0,0], \"to\": [1,1], \"material\": \"cheese\"}],\n" ROOM ", " AP "}",
     TRK_E_FORMAT,
     ":2: key 'doors[0].material': unknown material 'cheese'"},
    {"\"doors\": [{\"from\": [0,0], \"to\": 1}],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'doors[0].to': expected a list, got a scalar"},
    {"\"rooms\": [7], " AP "}", TRK_E_FORMAT,
     ":2: key 'rooms[0]': expected a map, got a scalar"},
    {"\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3]], \"area\": 1}], " AP "}",
     TRK_E_FORMAT,
     ":2: key 'rooms[0]': unknown key 'area'"},
    {"\"rooms\": [{\"polygon\": [[0,0],[4,0],[4,3]]}], " AP "}", TRK_E_FORMAT,
     ":2: key 'rooms[0].name': required key missing"},
    {"\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3]]},\n"
     "{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3]]}], " AP "}",
     TRK_E_FORMAT,
     ":3: key 'rooms[1].name': duplicate room name 'a'"},
    {"\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0]]}], " AP "}", TRK_E_FORMAT,
     ":2: key 'rooms[0].polygon': a polygon needs at least 3 points, got 2"},
    {"\"rooms\": [{\"name\": \"a\", \"polygon\": {\"x\": 1}}], " AP "}", TRK_E_FORMAT,
     ":2: key 'rooms[0].polygon': expected a list, got a map"},
    {"\"rooms\": [{\"name\": \"a\"}], " AP "}", TRK_E_FORMAT,
     ":2: key 'rooms[0].polygon': required key missing"},
    {"\"obstacles\": [1],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'obstacles[0]': expected a map, got a scalar"},
    {"\"obstacles\": [{\"polygon\": [[0,0],[1,0],[1,1]], \"h\": 1}],\n" ROOM ", " AP "}",
     TRK_E_FORMAT,
     ":2: key 'obstacles[0]': unknown key 'h'"},
    {"\"obstacles\": [{}],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'obstacles[0].polygon': required key missing"},
    {ROOM ",\n\"aps\": [3]}", TRK_E_FORMAT,
     ":3: key 'aps[0]': expected a map, got a scalar"},
    {ROOM ",\n\"aps\": [{\"id\": 1, \"x\": 1, \"y\": 1, \"power\": 3}]}", TRK_E_FORMAT,
     ":3: key 'aps[0]': unknown key 'power'"},
    {ROOM ",\n\"aps\": [{\"id\": -1, \"x\": 1, \"y\": 1}]}", TRK_E_FORMAT,
     ":3: key 'aps[0].id': expected an integer in [0, 4294967295], got '-1'"},
    {ROOM ",\n\"aps\": [{\"id\": 1, \"x\": 1, \"y\": 1}, {\"id\": 1, \"x\": 2, \"y\": 1}]}",
     TRK_E_FORMAT,
     ":3: key 'aps[1].id': duplicate AP id 1"},
    {ROOM ",\n\"aps\": [{\"id\": 1, \"x\": 1}]}", TRK_E_FORMAT,
     ":3: key 'aps[0].y': required key missing"},
    {ROOM ",\n\"aps\": [{\"id\": 1, \"x\": 1, \"y\": 1, \"z\": \"high\"}]}", TRK_E_FORMAT,
     ":3: key 'aps[0].z': expected a number, got 'high'"},
    {ROOM ",\n\"aps\": [{\"id\": 1, \"x\": 1, \"y\": 1, \"offset_db\": \"x\"}]}", TRK_E_FORMAT,
     ":3: key 'aps[0].offset_db': expected a number, got 'x'"},
    {ROOM ",\n\"aps\": [{\"id\": 1, \"x\": 1, \"y\": 1, \"name\": \"hall way\"}]}", TRK_E_FORMAT,
     ":3: key 'aps[0].name': AP name 'hall way' must not start with a digit or hold ',' or blanks"},
    {ROOM ",\n\"aps\": [{\"id\": 1, \"x\": 1, \"y\": 1, \"name\": \"\"}]}", TRK_E_FORMAT,
     ":3: key 'aps[0].name': name '' must have 1 to 31 bytes"},
    {ROOM ", " AP ",\n\"ap_sets\": {\"s\": 1}}", TRK_E_FORMAT,
     ":3: key 'ap_sets.s': expected a list, got a scalar"},
    {ROOM ", " AP ",\n\"ap_sets\": {\"s\": [\"x\"]}}", TRK_E_FORMAT,
     ":3: key 'ap_sets.s[0]': expected an integer in [0, 4294967295], got 'x'"},
    {ROOM ", " AP ",\n\"ap_sets\": [1]}", TRK_E_FORMAT,
     ":3: key 'ap_sets': expected a map, got a list"},
    {ROOM ", " AP ",\n\"grid\": {\"cell_m\": 0}}", TRK_E_FORMAT,
     ":3: key 'grid.cell_m': must be in (0, 1000], got 0"},
    {ROOM ", " AP ",\n\"grid\": {\"vmax_mps\": 2000}}", TRK_E_FORMAT,
     ":3: key 'grid.vmax_mps': must be in (0, 1000], got 2000"},
    {ROOM ", " AP ",\n\"grid\": {\"dt_s\": \"x\"}}", TRK_E_FORMAT,
     ":3: key 'grid.dt_s': expected a number, got 'x'"},
    {ROOM ", " AP ",\n\"grid\": 1}", TRK_E_FORMAT,
     ":3: key 'grid': expected a map, got a scalar"},
    {ROOM ", " AP ",\n\"radio\": {\"freq_mhz\": 0}}", TRK_E_FORMAT,
     ":3: key 'radio.freq_mhz': must be in [1, 100000], got 0"},
    {ROOM ", " AP ",\n\"radio\": {\"tx_dbm\": 101}}", TRK_E_FORMAT,
     ":3: key 'radio.tx_dbm': must be in [-100, 100], got 101"},
    {ROOM ", " AP ",\n\"radio\": {\"pl0_db\": -101}}", TRK_E_FORMAT,
     ":3: key 'radio.pl0_db': must be in [-100, 200], got -101"},
    {ROOM ", " AP ",\n\"radio\": {\"d0_m\": 0}}", TRK_E_FORMAT,
     ":3: key 'radio.d0_m': must be in [0.01, 100], got 0"},
    {ROOM ", " AP ",\n\"radio\": {\"gamma\": 11}}", TRK_E_FORMAT,
     ":3: key 'radio.gamma': must be in [0.1, 10], got 11"},
    {ROOM ", " AP ",\n\"radio\": {\"n1\": 0}}", TRK_E_FORMAT,
     ":3: key 'radio.n1': must be in [0.1, 10], got 0"},
    {ROOM ", " AP ",\n\"radio\": {\"n2\": 0}}", TRK_E_FORMAT,
     ":3: key 'radio.n2': must be in [0.1, 10], got 0"},
    {ROOM ", " AP ",\n\"radio\": {\"d_br_m\": 0}}", TRK_E_FORMAT,
     ":3: key 'radio.d_br_m': must be in [0.01, 10000], got 0"},
    {ROOM ", " AP ",\n\"radio\": {\"tgn_breakpoint_m\": 0}}", TRK_E_FORMAT,
     ":3: key 'radio.tgn_breakpoint_m': must be in [0.01, 10000], got 0"},
    {ROOM ", " AP ",\n\"radio\": {\"interaction_db_per_90\": -1}}", TRK_E_FORMAT,
     ":3: key 'radio.interaction_db_per_90': must be in [0, 100], got -1"},
    {ROOM ", " AP ",\n\"radio\": {\"floor_loss_db\": 201}}", TRK_E_FORMAT,
     ":3: key 'radio.floor_loss_db': must be in [0, 200], got 201"},
    {ROOM ", " AP ",\n\"radio\": {\"rx_height_m\": -11}}", TRK_E_FORMAT,
     ":3: key 'radio.rx_height_m': must be in [-10, 100], got -11"},
    {ROOM ", " AP ",\n\"radio\": {\"d_min_m\": 0}}", TRK_E_FORMAT,
     ":3: key 'radio.d_min_m': must be in [0.001, 100], got 0"},
    {ROOM ", " AP ",\n\"radio\": {\"none_below_dbm\": -301}}", TRK_E_FORMAT,
     ":3: key 'radio.none_below_dbm': must be in [-300, 100], got -301"},
    {ROOM ", " AP ",\n\"radio\": {\"survey_idw_power\": 11}}", TRK_E_FORMAT,
     ":3: key 'radio.survey_idw_power': must be in [0, 10], got 11"},
    {ROOM ", " AP ",\n\"radio\": {\"survey_idw_radius_m\": 0}}", TRK_E_FORMAT,
     ":3: key 'radio.survey_idw_radius_m': must be in [0.01, 10000], got 0"},
    {ROOM ", " AP ",\n\"radio\": {\"wavelength\": 1}}", TRK_E_FORMAT,
     ":3: key 'radio': unknown key 'wavelength'"},
    {ROOM ", " AP ",\n\"radio\": {\"model\": 3}}", TRK_E_FORMAT,
     ":3: key 'radio.model': unknown model '3' (free_space, seed_two_slope, tgn, multi_wall, dominant_path, survey)"},
};

static void test_each_case(void **state)
{
    char path[512], want[768], err[512];
    size_t i;
    int bad = 0;
    (void)state;
    snprintf(path, sizeof path, "%s/test_load_errors.json", TRK_TEST_BUILD_DIR);
    for (i = 0; i < sizeof(k_cases) / sizeof(k_cases[0]); i++) {
        trkd_site_plan_t sp;
        trk_status_t st;
        FILE *f = fopen(path, "w");
        assert_non_null(f);
        fprintf(f, "%s%s\n", HEAD, k_cases[i].body);
        fclose(f);
        err[0] = '\0';
        st = trkd_site_load(path, &sp, err, sizeof err);
        snprintf(want, sizeof want, "%s%s", st == TRK_OK ? "" : path, k_cases[i].msg);
        if (st != k_cases[i].st || strcmp(err, want) != 0) {
            print_message("case %zu: status %d, message '%s'\n", i, (int)st,
                          strncmp(err, path, strlen(path)) == 0 ? err + strlen(path) : err);
            bad++;
        }
        trkd_site_plan_free(&sp);
    }
    assert_int_equal(bad, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_each_case),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
