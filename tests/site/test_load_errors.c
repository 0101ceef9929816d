/* trkd_site_load() on one malformed site JSON per case: the status and the exact message
 * (file:line: key '...': what), for every section of the format (floors, materials, walls
 * with points, doors, rooms, obstacles, APs and names, AP sets, grid and radio ranges).
 * The documents (and the survey CSVs they name) are written to the build tree by the test. */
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
    const char *csv; /* survey CSV written beside the document, or NULL */
    int raw;         /* 1: body is the whole document (no HEAD) */
} load_case_t;

#define SURVEY_AP ROOM ",\n\"aps\": [{\"id\": 1, \"x\": 1, \"y\": 1}, {\"id\": 2, \"x\": 3, \"y\": 2}],\n"

static const load_case_t k_cases[] = {
    {"\"floors\": [],\n" ROOM ", " AP "}", TRK_OK, "", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\", \"z_m\": 3}],\n"
     "\"rooms\": [{\"name\": \"a\", \"floor\": \"up\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}],\n"
     "\"aps\": [{\"id\": 1, \"x\": 1, \"y\": 1, \"floor\": 1}],\n"
     "\"outline\": [[0,0],[5,0],[5,5]]}",
     TRK_OK, "", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}],\n\"rooms\": [{\"name\": \"a\", \"floor\": \"roof\", "
     "\"polygon\": [[0,0],[4,0],[4,3]]}], " AP "}",
     TRK_E_FORMAT, ":3: key 'rooms[0].floor': unknown floor 'roof'", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}],\n" ROOM ",\n\"aps\": [{\"id\": 1, \"x\": 1, \"y\": 1, "
     "\"floor\": 1}]}",
     TRK_E_FORMAT, ":4: key 'aps[0].floor': expected an integer in [0, 0], got '1'", NULL, 0},
    {"\"floors\": [{\"z_m\": 0}],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'floors[0].name': required key missing", NULL, 0},
    {"\"floors\": [{\"name\": \"\"}],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'floors[0].name': name '' must have 1 to 31 bytes", NULL, 0},
    {"\"floors\": [{\"name\": \"g\", \"height\": 1}],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'floors[0]': unknown key 'height' (known: name, z_m, outline, slab)", NULL, 0},
    {"\"floors\": [1],\n" ROOM ", " AP "}", TRK_E_FORMAT, ":2: key 'floors[0]': expected a map, got a scalar",
     NULL, 0},
    {"\"floors\": [{\"name\": \"0\"},{\"name\": \"1\"},{\"name\": \"2\"},{\"name\": \"3\"},"
     "{\"name\": \"4\"},{\"name\": \"5\"},{\"name\": \"6\"},{\"name\": \"7\"},{\"name\": \"8\"}],\n" ROOM
     ", " AP "}",
     TRK_E_FORMAT, ":2: key 'floors': at most 8 floors", NULL, 0},
    {"\"floors\": [{\"name\": \"g\", \"outline\": [[0,0],[1,1]]}],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'floors[0].outline': a polygon needs at least 3 points, got 2", NULL, 0},
    {"\"materials\": {\"steel\": {\"loss_db\": 25}, \"air\": 0.5},\n"
     "\"walls\": [{\"from\": [2,0], \"to\": [2,3], \"material\": \"steel\"}],\n" ROOM ", " AP "}",
     TRK_OK, "", NULL, 0},
    {"\"materials\": {\"steel\": {\"loss\": 25}},\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'materials.steel': unknown key 'loss' (known: loss_db)", NULL, 0},
    {"\"materials\": {\"steel\": 250},\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'materials.steel': expected a value in [0, 200] dB, got '250'", NULL, 0},
    {"\"materials\": {\"steel\": -1},\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'materials.steel': expected a value in [0, 200] dB, got '-1'", NULL, 0},
    {"\"materials\": {\"steel\": {\"loss_db\": 201}},\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'materials.steel.loss_db': expected a value in [0, 200] dB, got '201'", NULL, 0},
    {"\"materials\": {\"steel\": {}},\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'materials.steel.loss_db': required key missing", NULL, 0},
    {"\"materials\": {\"a_name_that_is_much_too_long_for_it\": 1},\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'materials.a_name_that_is_much_too_long_for_it': name 'a_name_that_is_much_too_long_for_it' "
     "must have 1 to 31 bytes",
     NULL, 0},
    {"\"materials\": [1],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'materials': expected a map, got a list", NULL, 0},
    {"\"walls\": [{\"material\": \"brick\", \"points\": [[0,0],[4,0],[4,3]], \"closed\": true}],\n" ROOM
     ", " AP "}",
     TRK_OK, "", NULL, 0},
    {"\"walls\": [{\"material\": \"brick\", \"points\": [[0,0],[4,0]], \"from\": [0,0]}],\n" ROOM ", " AP "}",
     TRK_E_FORMAT, ":2: key 'walls[0]': give either 'points' or 'from'/'to'", NULL, 0},
    {"\"walls\": [{\"material\": \"brick\", \"points\": [[0,0]]}],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'walls[0].points': a wall polyline needs at least 2 points", NULL, 0},
    {"\"walls\": [{\"material\": \"brick\", \"points\": [[0,0],[1]]}],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'walls[0].points[1]': expected a point [x, y]", NULL, 0},
    {"\"walls\": [{\"material\": \"brick\", \"points\": [[0,0],[1,1]], \"closed\": 3}],\n" ROOM ", " AP "}",
     TRK_E_FORMAT, ":2: key 'walls[0].closed': expected true or false, got '3'", NULL, 0},
    {"\"walls\": [{\"material\": \"brick\", \"from\": [0,0]}],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'walls[0].to': required key missing", NULL, 0},
    {"\"walls\": [{\"material\": \"brick\", \"from\": [0,\"a\"], \"to\": [1,1]}],\n" ROOM ", " AP "}",
     TRK_E_FORMAT, ":2: key 'walls[0].from[1]': expected a number, got 'a'", NULL, 0},
    {"\"walls\": [5],\n" ROOM ", " AP "}", TRK_E_FORMAT, ":2: key 'walls[0]': expected a map, got a scalar",
     NULL, 0},
    {"\"walls\": [{\"material\": \"brick\", \"from\": [0,0], \"to\": [1,1], \"floor\": 2}],\n" ROOM ", " AP
     "}",
     TRK_E_FORMAT, ":2: key 'walls[0].floor': expected an integer in [0, 0], got '2'", NULL, 0},
    {"\"doors\": [3],\n" ROOM ", " AP "}", TRK_E_FORMAT, ":2: key 'doors[0]': expected a map, got a scalar",
     NULL, 0},
    {"\"doors\": [{\"from\": [0,0], \"to\": [1,1], \"width\": 1}],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'doors[0]': unknown key 'width' (known: from, to, material, floor, name)", NULL, 0},
    {"\"doors\": [{\"from\": [0,0], \"to\": [1,1], \"material\": \"cheese\"}],\n" ROOM ", " AP "}",
     TRK_E_FORMAT, ":2: key 'doors[0].material': unknown material 'cheese'", NULL, 0},
    {"\"doors\": [{\"from\": [0,0], \"to\": 1}],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'doors[0].to': expected a list, got a scalar", NULL, 0},
    {"\"rooms\": [7], " AP "}", TRK_E_FORMAT, ":2: key 'rooms[0]': expected a map, got a scalar", NULL, 0},
    {"\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3]], \"area\": 1}], " AP "}", TRK_E_FORMAT,
     ":2: key 'rooms[0]': unknown key 'area' (known: name, polygon, floor)", NULL, 0},
    {"\"rooms\": [{\"polygon\": [[0,0],[4,0],[4,3]]}], " AP "}", TRK_E_FORMAT,
     ":2: key 'rooms[0].name': required key missing", NULL, 0},
    {"\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3]]},\n"
     "{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3]]}], " AP "}",
     TRK_E_FORMAT, ":3: key 'rooms[1].name': duplicate room name 'a'", NULL, 0},
    {"\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0]]}], " AP "}", TRK_E_FORMAT,
     ":2: key 'rooms[0].polygon': a polygon needs at least 3 points, got 2", NULL, 0},
    {"\"rooms\": [{\"name\": \"a\", \"polygon\": {\"x\": 1}}], " AP "}", TRK_E_FORMAT,
     ":2: key 'rooms[0].polygon': expected a list, got a map", NULL, 0},
    {"\"rooms\": [{\"name\": \"a\"}], " AP "}", TRK_E_FORMAT,
     ":2: key 'rooms[0].polygon': required key missing", NULL, 0},
    {"\"obstacles\": [1],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'obstacles[0]': expected a map, got a scalar", NULL, 0},
    {"\"obstacles\": [{\"polygon\": [[0,0],[1,0],[1,1]], \"h\": 1}],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'obstacles[0]': unknown key 'h' (known: name, polygon, floor)", NULL, 0},
    {"\"obstacles\": [{}],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'obstacles[0].polygon': required key missing", NULL, 0},
    {ROOM ",\n\"aps\": [3]}", TRK_E_FORMAT, ":3: key 'aps[0]': expected a map, got a scalar", NULL, 0},
    {ROOM ",\n\"aps\": [{\"id\": 1, \"x\": 1, \"y\": 1, \"power\": 3}]}", TRK_E_FORMAT,
     ":3: key 'aps[0]': unknown key 'power' (known: id, x, y, z, floor, offset_db, name, ref_dbm)", NULL, 0},
    {ROOM ",\n\"aps\": [{\"id\": -1, \"x\": 1, \"y\": 1}]}", TRK_E_FORMAT,
     ":3: key 'aps[0].id': expected an integer in [0, 4294967295], got '-1'", NULL, 0},
    {ROOM ",\n\"aps\": [{\"id\": 1, \"x\": 1, \"y\": 1}, {\"id\": 1, \"x\": 2, \"y\": 1}]}", TRK_E_FORMAT,
     ":3: key 'aps[1].id': duplicate AP id 1", NULL, 0},
    {ROOM ",\n\"aps\": [{\"id\": 1, \"x\": 1}]}", TRK_E_FORMAT, ":3: key 'aps[0].y': required key missing",
     NULL, 0},
    {ROOM ",\n\"aps\": [{\"id\": 1, \"x\": 1, \"y\": 1, \"z\": \"high\"}]}", TRK_E_FORMAT,
     ":3: key 'aps[0].z': expected a number, got 'high'", NULL, 0},
    {ROOM ",\n\"aps\": [{\"id\": 1, \"x\": 1, \"y\": 1, \"offset_db\": \"x\"}]}", TRK_E_FORMAT,
     ":3: key 'aps[0].offset_db': expected a number, got 'x'", NULL, 0},
    {ROOM ",\n\"aps\": [{\"id\": 1, \"x\": 1, \"y\": 1, \"name\": \"hall way\"}]}", TRK_E_FORMAT,
     ":3: key 'aps[0].name': AP name 'hall way' must not start with a digit or hold ',' or blanks", NULL, 0},
    {ROOM ",\n\"aps\": [{\"id\": 1, \"x\": 1, \"y\": 1, \"name\": \"\"}]}", TRK_E_FORMAT,
     ":3: key 'aps[0].name': name '' must have 1 to 31 bytes", NULL, 0},
    {ROOM ", " AP ",\n\"ap_sets\": {\"s\": 1}}", TRK_E_FORMAT,
     ":3: key 'ap_sets.s': expected a list, got a scalar", NULL, 0},
    {ROOM ", " AP ",\n\"ap_sets\": {\"s\": [\"x\"]}}", TRK_E_FORMAT,
     ":3: key 'ap_sets.s[0]': expected an integer in [0, 4294967295], got 'x'", NULL, 0},
    {ROOM ", " AP ",\n\"ap_sets\": [1]}", TRK_E_FORMAT, ":3: key 'ap_sets': expected a map, got a list", NULL,
     0},
    {ROOM ", " AP ",\n\"grid\": {\"cell_m\": 0}}", TRK_E_FORMAT,
     ":3: key 'grid.cell_m': expected a value in (0, 1000] m, got '0'", NULL, 0},
    {ROOM ", " AP ",\n\"grid\": {\"vmax_mps\": 2000}}", TRK_E_FORMAT,
     ":3: key 'grid.vmax_mps': expected a value in (0, 1000] m/s, got '2000'", NULL, 0},
    {ROOM ", " AP ",\n\"grid\": {\"dt_s\": \"x\"}}", TRK_E_FORMAT,
     ":3: key 'grid.dt_s': expected a value in (0, 1000] s, got 'x'", NULL, 0},
    {ROOM ", " AP ",\n\"grid\": 1}", TRK_E_FORMAT, ":3: key 'grid': expected a map, got a scalar", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"freq_mhz\": 0}}", TRK_E_FORMAT,
     ":3: key 'radio.freq_mhz': expected a value in [1, 100000] MHz, got '0'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"tx_dbm\": 101}}", TRK_E_FORMAT,
     ":3: key 'radio.tx_dbm': expected a value in [-100, 100] dBm, got '101'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"pl0_db\": -101}}", TRK_E_FORMAT,
     ":3: key 'radio.pl0_db': expected a value in [-100, 200] dB, got '-101'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"d0_m\": 0}}", TRK_E_FORMAT,
     ":3: key 'radio.d0_m': expected a value in [0.01, 100] m, got '0'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"gamma\": 11}}", TRK_E_FORMAT,
     ":3: key 'radio.gamma': expected a value in [0.1, 10], got '11'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"n1\": 0}}", TRK_E_FORMAT,
     ":3: key 'radio.n1': expected a value in [0.1, 10], got '0'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"n2\": 0}}", TRK_E_FORMAT,
     ":3: key 'radio.n2': expected a value in [0.1, 10], got '0'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"d_br_m\": 0}}", TRK_E_FORMAT,
     ":3: key 'radio.d_br_m': expected a value in [0.01, 10000] m, got '0'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"tgn_breakpoint_m\": 0}}", TRK_E_FORMAT,
     ":3: key 'radio.tgn_breakpoint_m': expected a value in [0.01, 10000] m, got '0'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"interaction_db_per_90\": -1}}", TRK_E_FORMAT,
     ":3: key 'radio.interaction_db_per_90': expected a value in [0, 100] dB, got '-1'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"floor_loss_db\": 201}}", TRK_E_FORMAT,
     ":3: key 'radio.floor_loss_db': expected a value in [0, 200] dB, got '201'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"rx_height_m\": -11}}", TRK_E_FORMAT,
     ":3: key 'radio.rx_height_m': expected a value in [-10, 100] m, got '-11'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"d_min_m\": 0}}", TRK_E_FORMAT,
     ":3: key 'radio.d_min_m': expected a value in [0.001, 100] m, got '0'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"none_below_dbm\": -301}}", TRK_E_FORMAT,
     ":3: key 'radio.none_below_dbm': expected a value in [-300, 100] dBm, got '-301'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"survey_idw_power\": 11}}", TRK_E_FORMAT,
     ":3: key 'radio.survey_idw_power': expected a value in [0, 10], got '11'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"survey_idw_radius_m\": 0}}", TRK_E_FORMAT,
     ":3: key 'radio.survey_idw_radius_m': expected a value in [0.01, 10000] m, got '0'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"wavelength\": 1}}", TRK_E_FORMAT,
     ":3: key 'radio': unknown key 'wavelength' (known: model, preset, freq_mhz, tx_dbm, pl0_db, d0_m, "
     "gamma, n1, n2, d_br_m, tgn_breakpoint_m, interaction_db_per_90, floor_loss_db, rx_height_m, d_min_m, "
     "none_below_dbm, survey_idw_power, survey_idw_radius_m, ref_dbm)",
     NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"ref_dbm\": 31}}", TRK_E_FORMAT,
     ":3: key 'radio.ref_dbm': expected a value in [-150, 30] dBm, got '31'", NULL, 0},
    {ROOM ",\n\"aps\": [{\"id\": 1, \"x\": 1, \"y\": 1, \"ref_dbm\": -151}]}", TRK_E_FORMAT,
     ":3: key 'aps[0].ref_dbm': expected a value in [-150, 30] dBm, got '-151'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"preset\": [1]}}", TRK_E_FORMAT,
     ":3: key 'radio.preset': expected zigbee, 802.15.4 or ble, got a list", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"model\": 3}}", TRK_E_FORMAT,
     ":3: key 'radio.model': expected free_space, seed_two_slope, tgn, multi_wall, dominant_path or survey, "
     "got '3'",
     NULL, 0},
    {"[1, 2]", TRK_E_FORMAT, ":1: expected a map, got a list", NULL, 1},
    {"{\"format\": \"trk-site\", \"version\": 1, \"colour\": 1}", TRK_E_FORMAT,
     ":1: unknown key 'colour' (known: format, version, name, grid, radio, materials, floors, outline, "
     "walls, doors, rooms, obstacles, aps, ap_sets, occupancy, survey, connectors, notes)",
     NULL, 1},
    {"{\"format\": \"trk-plan\"}", TRK_E_FORMAT, ":1: key 'format': expected \"trk-site\", got 'trk-plan'",
     NULL, 1},
    {"{\"format\": \"trk-site\", \"version\": 2}", TRK_E_FORMAT,
     ":1: key 'version': unsupported version 2 (this build reads 1)", NULL, 1},
    {"{\"format\": \"trk-site\", \"version\": 1, \"name\": [1],\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":1: key 'name': expected a string, got a list", NULL, 1},
    {"\"floors\": [{\"name\": \"g\", \"outline\": [[0,0],[9,0],[9,9]]}],\n"
     "\"outline\": [[0,0],[5,0],[5,5]],\n" ROOM ", " AP "}",
     TRK_E_FORMAT, ":3: key 'outline': floor 0 already has an outline", NULL, 0},
    {"\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],5]}], " AP "}", TRK_E_FORMAT,
     ":2: key 'rooms[0].polygon[2]': expected a point [x, y]", NULL, 0},
    {"\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,\"y\"]]}], " AP "}", TRK_E_FORMAT,
     ":2: key 'rooms[0].polygon[2][1]': expected a number, got 'y'", NULL, 0},
    {"\"occupancy\": {\"floor\": 0},\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'occupancy.yaml': required key missing", NULL, 0},
    {"\"occupancy\": {\"yaml\": \"none.yaml\", \"scale\": 1},\n" ROOM ", " AP "}", TRK_E_FORMAT,
     ":2: key 'occupancy': unknown key 'scale' (known: yaml, floor)", NULL, 0},
    {"\"occupancy\": {\"yaml\": \"no_such_map.yaml\"},\n" ROOM ", " AP "}", TRK_E_IO,
     "@no_such_map.yaml: cannot open: No such file or directory", NULL, 0},
    {SURVEY_AP "\"radio\": {\"model\": \"survey\"},\n\"survey\": {\"points\": ["
               "{\"x\": 1, \"y\": 1, \"rss\": {\"1\": -40, \"2\": -60}},"
               "{\"x\": 3, \"y\": 1, \"rss\": {\"1\": -50, \"2\": -50}},"
               "{\"x\": 3, \"y\": 2.5, \"floor\": 0, \"rss\": {\"1\": -55, \"2\": -45}}]}}",
     TRK_OK, "", NULL, 0},
    {SURVEY_AP "\"radio\": {\"model\": \"survey\"}}", TRK_E_FORMAT,
     ": inconsistent site: survey model without survey points", NULL, 0},
    {SURVEY_AP "\"survey\": {\"points\": []}}", TRK_E_FORMAT, ":4: key 'survey.points': no survey points",
     NULL, 0},
    {SURVEY_AP "\"survey\": {\"points\": [1]}}", TRK_E_FORMAT,
     ":4: key 'survey.points[0]': expected a map, got a scalar", NULL, 0},
    {SURVEY_AP "\"survey\": {\"points\": [{\"x\": 1, \"y\": 1, \"rss\": {}, \"z\": 1}]}}", TRK_E_FORMAT,
     ":4: key 'survey.points[0]': unknown key 'z' (known: x, y, floor, rss)", NULL, 0},
    {SURVEY_AP "\"survey\": {\"points\": [{\"y\": 1, \"rss\": {}}]}}", TRK_E_FORMAT,
     ":4: key 'survey.points[0].x': required key missing", NULL, 0},
    {SURVEY_AP "\"survey\": {\"points\": [{\"x\": 1, \"rss\": {}}]}}", TRK_E_FORMAT,
     ":4: key 'survey.points[0].y': required key missing", NULL, 0},
    {SURVEY_AP "\"survey\": {\"points\": [{\"x\": 1, \"y\": 1, \"floor\": 4, \"rss\": {}}]}}", TRK_E_FORMAT,
     ":4: key 'survey.points[0].floor': expected an integer in [0, 0], got '4'", NULL, 0},
    {SURVEY_AP "\"survey\": {\"points\": [{\"x\": 1, \"y\": 1}]}}", TRK_E_FORMAT,
     ":4: key 'survey.points[0].rss': required key missing", NULL, 0},
    {SURVEY_AP "\"survey\": {\"points\": [{\"x\": 1, \"y\": 1, \"rss\": {\"ap1\": -4}}]}}", TRK_E_FORMAT,
     ":4: key 'survey.points[0].rss.ap1': survey key must be an AP id", NULL, 0},
    {SURVEY_AP "\"survey\": {\"points\": [{\"x\": 1, \"y\": 1, \"rss\": {\"9\": -4}}]}}", TRK_E_FORMAT,
     ":4: key 'survey.points[0].rss.9': unknown AP id 9", NULL, 0},
    {SURVEY_AP "\"survey\": {\"points\": [{\"x\": 1, \"y\": 1, \"rss\": {\"1\": \"x\"}}]}}", TRK_E_FORMAT,
     ":4: key 'survey.points[0].rss.1': expected a number, got 'x'", NULL, 0},
    {SURVEY_AP "\"survey\": {\"points\": [], \"csv\": \"s.csv\"}}", TRK_E_FORMAT,
     ":4: key 'survey': give either 'points' or 'csv'", NULL, 0},
    {SURVEY_AP "\"survey\": {\"grid\": 1}}", TRK_E_FORMAT,
     ":4: key 'survey': unknown key 'grid' (known: points, csv)", NULL, 0},
    {SURVEY_AP "\"survey\": {\"csv\": \"test_load_errors.csv\"}}", TRK_OK, "",
     "x,y,floor,ap,rss_dbm\r\n1,1,0,1,-40\n1,1,0,1,-42\n\n3,2,0,2,-50\n", 0},
    {SURVEY_AP "\"survey\": {\"csv\": \"test_load_errors.csv\"}}", TRK_E_FORMAT,
     "@test_load_errors.csv:1: expected the header 'x,y,floor,ap,rss_dbm'", "x,y,ap,rss\n", 0},
    {SURVEY_AP "\"survey\": {\"csv\": \"test_load_errors.csv\"}}", TRK_E_FORMAT,
     "@test_load_errors.csv:2: column 'ap': expected a number", "x,y,floor,ap,rss_dbm\n1,1,0,1\n", 0},
    {SURVEY_AP "\"survey\": {\"csv\": \"test_load_errors.csv\"}}", TRK_E_FORMAT,
     "@test_load_errors.csv:2: column 'rss_dbm': expected a number", "x,y,floor,ap,rss_dbm\n1,1,0,1,-40x\n",
     0},
    {SURVEY_AP "\"survey\": {\"csv\": \"test_load_errors.csv\"}}", TRK_E_FORMAT,
     "@test_load_errors.csv:2: unknown AP id 7", "x,y,floor,ap,rss_dbm\n1,1,0,7,-40\n", 0},
    {SURVEY_AP "\"survey\": {\"csv\": \"test_load_errors.csv\"}}", TRK_E_FORMAT,
     "@test_load_errors.csv:2: floor out of range 3", "x,y,floor,ap,rss_dbm\n1,1,3,1,-40\n", 0},
    {SURVEY_AP "\"survey\": {\"csv\": \"test_load_errors.csv\"}}", TRK_E_FORMAT,
     "@test_load_errors.csv: no survey rows", "x,y,floor,ap,rss_dbm\n", 0},
    {SURVEY_AP "\"survey\": {\"csv\": \"no_such_survey.csv\"}}", TRK_E_IO,
     "@no_such_survey.csv: cannot open: No such file or directory", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"freq_mhz\": 0}}", TRK_E_FORMAT,
     ":3: key 'radio.freq_mhz': expected a value in [1, 100000] MHz, got '0'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"freq_mhz\": 100001}}", TRK_E_FORMAT,
     ":3: key 'radio.freq_mhz': expected a value in [1, 100000] MHz, got '100001'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"freq_mhz\": \"x\"}}", TRK_E_FORMAT,
     ":3: key 'radio.freq_mhz': expected a value in [1, 100000] MHz, got 'x'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"tx_dbm\": -101}}", TRK_E_FORMAT,
     ":3: key 'radio.tx_dbm': expected a value in [-100, 100] dBm, got '-101'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"tx_dbm\": 101}}", TRK_E_FORMAT,
     ":3: key 'radio.tx_dbm': expected a value in [-100, 100] dBm, got '101'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"tx_dbm\": \"x\"}}", TRK_E_FORMAT,
     ":3: key 'radio.tx_dbm': expected a value in [-100, 100] dBm, got 'x'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"pl0_db\": -101}}", TRK_E_FORMAT,
     ":3: key 'radio.pl0_db': expected a value in [-100, 200] dB, got '-101'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"pl0_db\": 201}}", TRK_E_FORMAT,
     ":3: key 'radio.pl0_db': expected a value in [-100, 200] dB, got '201'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"pl0_db\": \"x\"}}", TRK_E_FORMAT,
     ":3: key 'radio.pl0_db': expected a value in [-100, 200] dB, got 'x'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"d0_m\": -1}}", TRK_E_FORMAT,
     ":3: key 'radio.d0_m': expected a value in [0.01, 100] m, got '-1'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"d0_m\": 101}}", TRK_E_FORMAT,
     ":3: key 'radio.d0_m': expected a value in [0.01, 100] m, got '101'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"d0_m\": \"x\"}}", TRK_E_FORMAT,
     ":3: key 'radio.d0_m': expected a value in [0.01, 100] m, got 'x'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"gamma\": -1}}", TRK_E_FORMAT,
     ":3: key 'radio.gamma': expected a value in [0.1, 10], got '-1'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"gamma\": 11}}", TRK_E_FORMAT,
     ":3: key 'radio.gamma': expected a value in [0.1, 10], got '11'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"gamma\": \"x\"}}", TRK_E_FORMAT,
     ":3: key 'radio.gamma': expected a value in [0.1, 10], got 'x'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"n1\": -1}}", TRK_E_FORMAT,
     ":3: key 'radio.n1': expected a value in [0.1, 10], got '-1'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"n1\": 11}}", TRK_E_FORMAT,
     ":3: key 'radio.n1': expected a value in [0.1, 10], got '11'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"n1\": \"x\"}}", TRK_E_FORMAT,
     ":3: key 'radio.n1': expected a value in [0.1, 10], got 'x'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"n2\": -1}}", TRK_E_FORMAT,
     ":3: key 'radio.n2': expected a value in [0.1, 10], got '-1'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"n2\": 11}}", TRK_E_FORMAT,
     ":3: key 'radio.n2': expected a value in [0.1, 10], got '11'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"n2\": \"x\"}}", TRK_E_FORMAT,
     ":3: key 'radio.n2': expected a value in [0.1, 10], got 'x'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"d_br_m\": -1}}", TRK_E_FORMAT,
     ":3: key 'radio.d_br_m': expected a value in [0.01, 10000] m, got '-1'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"d_br_m\": 10001}}", TRK_E_FORMAT,
     ":3: key 'radio.d_br_m': expected a value in [0.01, 10000] m, got '10001'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"d_br_m\": \"x\"}}", TRK_E_FORMAT,
     ":3: key 'radio.d_br_m': expected a value in [0.01, 10000] m, got 'x'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"tgn_breakpoint_m\": -1}}", TRK_E_FORMAT,
     ":3: key 'radio.tgn_breakpoint_m': expected a value in [0.01, 10000] m, got '-1'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"tgn_breakpoint_m\": 10001}}", TRK_E_FORMAT,
     ":3: key 'radio.tgn_breakpoint_m': expected a value in [0.01, 10000] m, got '10001'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"tgn_breakpoint_m\": \"x\"}}", TRK_E_FORMAT,
     ":3: key 'radio.tgn_breakpoint_m': expected a value in [0.01, 10000] m, got 'x'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"interaction_db_per_90\": -1}}", TRK_E_FORMAT,
     ":3: key 'radio.interaction_db_per_90': expected a value in [0, 100] dB, got '-1'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"interaction_db_per_90\": 101}}", TRK_E_FORMAT,
     ":3: key 'radio.interaction_db_per_90': expected a value in [0, 100] dB, got '101'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"interaction_db_per_90\": \"x\"}}", TRK_E_FORMAT,
     ":3: key 'radio.interaction_db_per_90': expected a value in [0, 100] dB, got 'x'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"floor_loss_db\": -1}}", TRK_E_FORMAT,
     ":3: key 'radio.floor_loss_db': expected a value in [0, 200] dB, got '-1'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"floor_loss_db\": 201}}", TRK_E_FORMAT,
     ":3: key 'radio.floor_loss_db': expected a value in [0, 200] dB, got '201'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"floor_loss_db\": \"x\"}}", TRK_E_FORMAT,
     ":3: key 'radio.floor_loss_db': expected a value in [0, 200] dB, got 'x'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"rx_height_m\": -11}}", TRK_E_FORMAT,
     ":3: key 'radio.rx_height_m': expected a value in [-10, 100] m, got '-11'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"rx_height_m\": 101}}", TRK_E_FORMAT,
     ":3: key 'radio.rx_height_m': expected a value in [-10, 100] m, got '101'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"rx_height_m\": \"x\"}}", TRK_E_FORMAT,
     ":3: key 'radio.rx_height_m': expected a value in [-10, 100] m, got 'x'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"d_min_m\": -1}}", TRK_E_FORMAT,
     ":3: key 'radio.d_min_m': expected a value in [0.001, 100] m, got '-1'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"d_min_m\": 101}}", TRK_E_FORMAT,
     ":3: key 'radio.d_min_m': expected a value in [0.001, 100] m, got '101'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"d_min_m\": \"x\"}}", TRK_E_FORMAT,
     ":3: key 'radio.d_min_m': expected a value in [0.001, 100] m, got 'x'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"none_below_dbm\": -301}}", TRK_E_FORMAT,
     ":3: key 'radio.none_below_dbm': expected a value in [-300, 100] dBm, got '-301'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"none_below_dbm\": 101}}", TRK_E_FORMAT,
     ":3: key 'radio.none_below_dbm': expected a value in [-300, 100] dBm, got '101'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"none_below_dbm\": \"x\"}}", TRK_E_FORMAT,
     ":3: key 'radio.none_below_dbm': expected a value in [-300, 100] dBm, got 'x'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"survey_idw_power\": -1}}", TRK_E_FORMAT,
     ":3: key 'radio.survey_idw_power': expected a value in [0, 10], got '-1'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"survey_idw_power\": 11}}", TRK_E_FORMAT,
     ":3: key 'radio.survey_idw_power': expected a value in [0, 10], got '11'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"survey_idw_power\": \"x\"}}", TRK_E_FORMAT,
     ":3: key 'radio.survey_idw_power': expected a value in [0, 10], got 'x'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"survey_idw_radius_m\": -1}}", TRK_E_FORMAT,
     ":3: key 'radio.survey_idw_radius_m': expected a value in [0.01, 10000] m, got '-1'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"survey_idw_radius_m\": 10001}}", TRK_E_FORMAT,
     ":3: key 'radio.survey_idw_radius_m': expected a value in [0.01, 10000] m, got '10001'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"survey_idw_radius_m\": \"x\"}}", TRK_E_FORMAT,
     ":3: key 'radio.survey_idw_radius_m': expected a value in [0.01, 10000] m, got 'x'", NULL, 0},
    {ROOM ", " AP ",\n\"grid\": {\"cell_m\": -1}}", TRK_E_FORMAT,
     ":3: key 'grid.cell_m': expected a value in (0, 1000] m, got '-1'", NULL, 0},
    {ROOM ", " AP ",\n\"grid\": {\"cell_m\": 1001}}", TRK_E_FORMAT,
     ":3: key 'grid.cell_m': expected a value in (0, 1000] m, got '1001'", NULL, 0},
    {ROOM ", " AP ",\n\"grid\": {\"cell_m\": \"x\"}}", TRK_E_FORMAT,
     ":3: key 'grid.cell_m': expected a value in (0, 1000] m, got 'x'", NULL, 0},
    {ROOM ", " AP ",\n\"grid\": {\"vmax_mps\": -1}}", TRK_E_FORMAT,
     ":3: key 'grid.vmax_mps': expected a value in (0, 1000] m/s, got '-1'", NULL, 0},
    {ROOM ", " AP ",\n\"grid\": {\"vmax_mps\": 1001}}", TRK_E_FORMAT,
     ":3: key 'grid.vmax_mps': expected a value in (0, 1000] m/s, got '1001'", NULL, 0},
    {ROOM ", " AP ",\n\"grid\": {\"vmax_mps\": \"x\"}}", TRK_E_FORMAT,
     ":3: key 'grid.vmax_mps': expected a value in (0, 1000] m/s, got 'x'", NULL, 0},
    {ROOM ", " AP ",\n\"grid\": {\"dt_s\": -1}}", TRK_E_FORMAT,
     ":3: key 'grid.dt_s': expected a value in (0, 1000] s, got '-1'", NULL, 0},
    {ROOM ", " AP ",\n\"grid\": {\"dt_s\": 1001}}", TRK_E_FORMAT,
     ":3: key 'grid.dt_s': expected a value in (0, 1000] s, got '1001'", NULL, 0},
    {ROOM ", " AP ",\n\"grid\": {\"dt_s\": \"x\"}}", TRK_E_FORMAT,
     ":3: key 'grid.dt_s': expected a value in (0, 1000] s, got 'x'", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": 1}", TRK_E_FORMAT, ":3: key 'radio': expected a map, got a scalar", NULL, 0},
    {ROOM ", " AP ",\n\"radio\": {\"model\": [1]}}", TRK_E_FORMAT,
     ":3: key 'radio.model': expected free_space, seed_two_slope, tgn, multi_wall, dominant_path or survey, "
     "got a list",
     NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\", \"slab\": 12.5}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP "}",
     TRK_OK, "", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\", \"slab\": \"concrete\"}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP "}",
     TRK_OK, "", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\", \"slab\": \"cheese\"}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP "}",
     TRK_E_FORMAT, ":2: key 'floors[1].slab': unknown material 'cheese'", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\", \"slab\": 250}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP "}",
     TRK_E_FORMAT, ":2: key 'floors[1].slab': must be in [0, 200] dB, got 250", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\", \"slab\": -1}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP "}",
     TRK_E_FORMAT, ":2: key 'floors[1].slab': must be in [0, 200] dB, got -1", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\", \"slab\": [1]}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP "}",
     TRK_E_FORMAT, ":2: key 'floors[1].slab': expected a material name or a loss in dB", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\", \"slab\": \"\"}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP "}",
     TRK_E_FORMAT, ":2: key 'floors[1].slab': unknown material ''", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\"}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP
     ",\n\"connectors\": [{\"name\": \"st\", \"from\": {\"floor\": 0, \"at\": [1, 1]}, \"to\": {\"floor\": "
     "\"up\", \"at\": [2, 2]}}]}",
     TRK_OK, "", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\"}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP
     ",\n\"connectors\": [{\"name\": \"li\", \"kind\": \"lift\", \"from\": {\"floor\": 0, \"at\": [1, 1]}, "
     "\"to\": {\"floor\": 1, \"at\": [1, 1]}, \"travel_s\": 8.5}]}",
     TRK_OK, "", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\"}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP ",\n\"connectors\": [1]}",
     TRK_E_FORMAT, ":4: key 'connectors[0]': expected a map, got a scalar", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\"}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP
     ",\n\"connectors\": [{\"name\": \"st\", \"colour\": 1}]}",
     TRK_E_FORMAT,
     ":4: key 'connectors[0]': unknown key 'colour' (known: name, kind, from, to, travel_s, speed_mps)", NULL,
     0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\"}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP ",\n\"connectors\": [{\"kind\": \"stairs\"}]}",
     TRK_E_FORMAT, ":4: key 'connectors[0].name': required key missing", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\"}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP
     ",\n\"connectors\": [{\"name\": \"st\", \"from\": {\"floor\": 0, \"at\": [1, 1]}, \"to\": {\"floor\": "
     "\"up\", \"at\": [2, 2]}}, {\"name\": \"st\", \"from\": {\"floor\": 0, \"at\": [1, 1]}, \"to\": "
     "{\"floor\": \"up\", \"at\": [2, 2]}}]}",
     TRK_E_FORMAT, ":4: key 'connectors[1].name': duplicate connector name 'st'", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\"}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP
     ",\n\"connectors\": [{\"name\": \"st\", \"kind\": \"ramp\", \"from\": {\"floor\": 0, \"at\": [1, 1]}, "
     "\"to\": {\"floor\": 1, \"at\": [2, 2]}}]}",
     TRK_E_FORMAT, ":4: key 'connectors[0].kind': expected stairs or lift, got 'ramp'", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\"}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP
     ",\n\"connectors\": [{\"name\": \"st\", \"from\": {\"floor\": 0, \"at\": [1, 1]}, \"to\": {\"floor\": "
     "0, \"at\": [2, 2]}}]}",
     TRK_E_FORMAT, ":4: key 'connectors[0].to': a connector joins two different floors", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\"}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP
     ",\n\"connectors\": [{\"name\": \"st\", \"from\": {\"floor\": 0, \"at\": [1, 1]}}]}",
     TRK_E_FORMAT, ":4: key 'connectors[0].to': required key missing", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\"}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP
     ",\n\"connectors\": [{\"name\": \"st\", \"from\": {\"floor\": 0}, \"to\": {\"floor\": 1, \"at\": [2, "
     "2]}}]}",
     TRK_E_FORMAT, ":4: key 'connectors[0].from.at': required key missing", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\"}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP
     ",\n\"connectors\": [{\"name\": \"st\", \"from\": {\"floor\": 0, \"at\": [1, 1], \"z\": 1}, \"to\": "
     "{\"floor\": 1, \"at\": [2, 2]}}]}",
     TRK_E_FORMAT, ":4: key 'connectors[0].from': unknown key 'z' (known: floor, at)", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\"}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP
     ",\n\"connectors\": [{\"name\": \"st\", \"from\": {\"floor\": 5, \"at\": [1, 1]}, \"to\": {\"floor\": "
     "1, \"at\": [2, 2]}}]}",
     TRK_E_FORMAT, ":4: key 'connectors[0].from.floor': expected an integer in [0, 1], got '5'", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\"}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP
     ",\n\"connectors\": [{\"name\": \"st\", \"from\": {\"floor\": 0, \"at\": [1]}, \"to\": {\"floor\": 1, "
     "\"at\": [2, 2]}}]}",
     TRK_E_FORMAT, ":4: key 'connectors[0].from.at': expected a point [x, y]", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\"}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP
     ",\n\"connectors\": [{\"name\": \"st\", \"speed_mps\": 0, \"from\": {\"floor\": 0, \"at\": [1, 1]}, "
     "\"to\": {\"floor\": 1, \"at\": [2, 2]}}]}",
     TRK_E_FORMAT, ":4: key 'connectors[0].speed_mps': expected a value in (0, 20] m/s, got '0'", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\"}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP
     ",\n\"connectors\": [{\"name\": \"st\", \"speed_mps\": 21, \"from\": {\"floor\": 0, \"at\": [1, 1]}, "
     "\"to\": {\"floor\": 1, \"at\": [2, 2]}}]}",
     TRK_E_FORMAT, ":4: key 'connectors[0].speed_mps': expected a value in (0, 20] m/s, got '21'", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\"}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP
     ",\n\"connectors\": [{\"name\": \"st\", \"speed_mps\": \"x\", \"from\": {\"floor\": 0, \"at\": [1, 1]}, "
     "\"to\": {\"floor\": 1, \"at\": [2, 2]}}]}",
     TRK_E_FORMAT, ":4: key 'connectors[0].speed_mps': expected a value in (0, 20] m/s, got 'x'", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\"}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP
     ",\n\"connectors\": [{\"name\": \"st\", \"travel_s\": 0, \"from\": {\"floor\": 0, \"at\": [1, 1]}, "
     "\"to\": {\"floor\": 1, \"at\": [2, 2]}}]}",
     TRK_E_FORMAT, ":4: key 'connectors[0].travel_s': expected a value in (0, 600] s, got '0'", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\"}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP
     ",\n\"connectors\": [{\"name\": \"st\", \"travel_s\": 601, \"from\": {\"floor\": 0, \"at\": [1, 1]}, "
     "\"to\": {\"floor\": 1, \"at\": [2, 2]}}]}",
     TRK_E_FORMAT, ":4: key 'connectors[0].travel_s': expected a value in (0, 600] s, got '601'", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\"}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP
     ",\n\"connectors\": [{\"name\": \"st\", \"travel_s\": \"x\", \"from\": {\"floor\": 0, \"at\": [1, 1]}, "
     "\"to\": {\"floor\": 1, \"at\": [2, 2]}}]}",
     TRK_E_FORMAT, ":4: key 'connectors[0].travel_s': expected a value in (0, 600] s, got 'x'", NULL, 0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\"}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP
     ",\n\"connectors\": [{\"name\": \"st\", \"travel_s\": 500, \"from\": {\"floor\": 0, \"at\": [1, 1]}, "
     "\"to\": {\"floor\": 1, \"at\": [2, 2]}}]}",
     TRK_E_FORMAT,
     ":4: key 'connectors[0]': travel time 500.0 s is more than 121 updates of 1 s (TRK_MAX_TRANSIT)", NULL,
     0},
    {"\"floors\": [{\"name\": \"g\"}, {\"name\": \"up\"}],\n"
     "\"rooms\": [{\"name\": \"a\", \"polygon\": [[0,0],[4,0],[4,3],[0,3]]}, {\"name\": \"b\", \"floor\": 1, "
     "\"polygon\": [[0,0],[4,0],[4,3],[0,3]]}], " AP
     ",\n\"connectors\": [{\"name\": \"st\", \"kind\": [1], \"from\": {\"floor\": 0, \"at\": [1, 1]}, "
     "\"to\": {\"floor\": 1, \"at\": [2, 2]}}]}",
     TRK_E_FORMAT, ":4: key 'connectors[0].kind': expected a string, got a list", NULL, 0},
};

static void test_each_case(void **state)
{
    char path[512], want[768], err[512], csv[512];
    size_t i;
    int bad = 0;
    (void)state;
    snprintf(path, sizeof path, "%s/test_load_errors.json", TRK_TEST_BUILD_DIR);
    snprintf(csv, sizeof csv, "%s/test_load_errors.csv", TRK_TEST_BUILD_DIR);
    for (i = 0; i < sizeof(k_cases) / sizeof(k_cases[0]); i++) {
        trkd_site_plan_t sp;
        trk_status_t st;
        FILE *f = fopen(path, "w");
        assert_non_null(f);
        fprintf(f, "%s%s\n", k_cases[i].raw ? "" : HEAD, k_cases[i].body);
        fclose(f);
        if (k_cases[i].csv != NULL) {
            f = fopen(csv, "w");
            assert_non_null(f);
            fputs(k_cases[i].csv, f);
            fclose(f);
        }
        err[0] = '\0';
        st = trkd_site_load(path, &sp, err, sizeof err);
        /* '@' stands for the build directory: messages about the files a site names. */
        if (k_cases[i].msg[0] == '@') {
            snprintf(want, sizeof want, "%s/%s", TRK_TEST_BUILD_DIR, k_cases[i].msg + 1);
        } else {
            snprintf(want, sizeof want, "%s%s", st == TRK_OK ? "" : path, k_cases[i].msg);
        }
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
