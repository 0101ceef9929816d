/* Occupancy maps (daemon/common/occ.c): trkd_pgm_decode() on malformed images in memory and
 * trkd_occ_load() on malformed map YAML (written to the build tree by the test), each with
 * its status and exact message; the walkable bitmap of a small map with negate and a
 * custom free threshold. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "siteload.h"

typedef struct pgm_case {
    const char *data;
    size_t len; /* 0: strlen(data) */
    trk_status_t st;
    const char *msg;
} pgm_case_t;

static const pgm_case_t k_pgm[] = {
    {"P", 0, TRK_E_FORMAT, ": not a PGM file (magic 'P?', expected 'P5' or 'P2')"},
    {"\x01\x7f", 0, TRK_E_FORMAT,
     ": not a PGM file (magic '?"
     "?', expected 'P5' or 'P2')"},
    {"P5", 0, TRK_E_FORMAT, ": bad PGM header (expected width, height and maxval)"},
    {"P5\n# a comment\n2 1\n# another\n255\n\x01\x02", 0, TRK_OK, ""},
    {"P2 0 1 255 0", 0, TRK_E_FORMAT, ": bad image size 0x1"},
    {"P2 70000 1 255 0", 0, TRK_E_FORMAT, ": bad image size 70000x1"},
    {"P2 1 70000 255 0", 0, TRK_E_FORMAT, ": bad image size 1x70000"},
    {"P2 1 1 0 0", 0, TRK_E_FORMAT, ": maxval 0 not supported (8-bit PGM only)"},
    {"P2 1 1 999999999 0", 0, TRK_E_FORMAT, ": bad PGM header (expected width, height and maxval)"},
    {"P2 2 1 15 3 16", 0, TRK_E_FORMAT, ": bad or missing pixel 1 of 2"},
    {"P2 2 1 15 3 x", 0, TRK_E_FORMAT, ": bad or missing pixel 1 of 2"},
    {"P2 2 1 15 3", 0, TRK_E_FORMAT, ": bad or missing pixel 1 of 2"},
    {"P5 1 1 255", 0, TRK_E_FORMAT, ": bad PGM header (no whitespace after maxval)"},
    {"P5 1 1 255x\x01", 0, TRK_E_FORMAT, ": bad PGM header (no whitespace after maxval)"},
    {"P5 1 1 255\t\x80", 0, TRK_OK, ""},
    {"P5 2 2 255\r\x01\x02\x03", 0, TRK_E_FORMAT, ": truncated pixel data: 3 of 4 bytes"},
};

static void test_pgm(void **state)
{
    char err[256];
    uint32_t w, h;
    uint8_t *pix;
    size_t i;
    int bad = 0;
    (void)state;
    for (i = 0; i < sizeof(k_pgm) / sizeof(k_pgm[0]); i++) {
        const char *d = k_pgm[i].data;
        size_t n = k_pgm[i].len ? k_pgm[i].len : strlen(d);
        char want[300];
        trk_status_t st;
        err[0] = '\0';
        pix = NULL;
        st = trkd_pgm_decode("m.pgm", (const unsigned char *)d, n, &w, &h, &pix, err, sizeof err);
        snprintf(want, sizeof want, "%s%s", st == TRK_OK ? "" : "m.pgm", k_pgm[i].msg);
        if (st != k_pgm[i].st || strcmp(err, want) != 0) {
            print_message("pgm %zu: status %d, message '%s'\n", i, (int)st,
                          strncmp(err, "m.pgm", 5) == 0 ? err + 5 : err);
            bad++;
        }
        free(pix);
    }
    assert_int_equal(bad, 0);
}

typedef struct yaml_case {
    const char *yaml;
    trk_status_t st;
    const char *msg; /* after the YAML path; '@' starts one relative to the build dir */
} yaml_case_t;

static const yaml_case_t k_yaml[] = {
    {"image: t.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n", TRK_OK, ""},
    {"[1]\n", TRK_E_FORMAT, ":1: expected a map, got a list"},
    {"image: t.pgm\nresolution: 0.5\norigin: [0, 0, 0]\ncolor: 1\n", TRK_E_FORMAT,
     ":4: unknown key 'color' (known: image, resolution, origin, negate, occupied_thresh, free_thresh, "
     "mode)"},
    {"resolution: 0.5\norigin: [0, 0, 0]\n", TRK_E_FORMAT, ":1: key 'image': required key missing"},
    {"image: t.pgm\norigin: [0, 0, 0]\n", TRK_E_FORMAT, ":1: key 'resolution': required key missing"},
    {"image: t.pgm\nresolution: 0\norigin: [0, 0, 0]\n", TRK_E_FORMAT,
     ":2: key 'resolution': expected a value in (0, 100] m, got '0'"},
    {"image: t.pgm\nresolution: 101\norigin: [0, 0, 0]\n", TRK_E_FORMAT,
     ":2: key 'resolution': expected a value in (0, 100] m, got '101'"},
    {"image: t.pgm\nresolution: 0.5\n", TRK_E_FORMAT, ":1: key 'origin': required key missing"},
    {"image: t.pgm\nresolution: 0.5\norigin: [0, 0]\n", TRK_E_FORMAT,
     ":3: key 'origin': expected [x, y, yaw]"},
    {"image: t.pgm\nresolution: 0.5\norigin: [x, 0, 0]\n", TRK_E_FORMAT,
     ":3: key 'origin[0]': expected a number, got 'x'"},
    {"image: t.pgm\nresolution: 0.5\norigin: [0, x, 0]\n", TRK_E_FORMAT,
     ":3: key 'origin[1]': expected a number, got 'x'"},
    {"image: t.pgm\nresolution: 0.5\norigin: [0, 0, x]\n", TRK_E_FORMAT,
     ":3: key 'origin[2]': expected a number, got 'x'"},
    {"image: t.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 2\n", TRK_E_FORMAT,
     ":4: key 'negate': expected an integer in [0, 1], got '2'"},
    {"image: t.pgm\nresolution: 0.5\norigin: [0, 0, 0]\noccupied_thresh: x\n", TRK_E_FORMAT,
     ":4: key 'occupied_thresh': expected a number, got 'x'"},
    {"image: t.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nfree_thresh: x\n", TRK_E_FORMAT,
     ":4: key 'free_thresh': expected a number, got 'x'"},
    {"image: t.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nfree_thresh: 0.7\n", TRK_E_FORMAT,
     ":1: need 0 <= free_thresh <= occupied_thresh <= 1"},
    {"image: t.pgm\nresolution: 0.5\norigin: [0, 0, 0]\noccupied_thresh: 1.5\n", TRK_E_FORMAT,
     ":1: need 0 <= free_thresh <= occupied_thresh <= 1"},
    {"image: t.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nmode: raw\n", TRK_E_UNSUPPORTED,
     ":4: key 'mode': mode 'raw' not supported (trinary, scale)"},
    {"image: t.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nmode: [1]\n", TRK_E_FORMAT,
     ":4: key 'mode': expected a string, got a list"},
    {"image: t.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nmode: scale\n", TRK_OK, ""},
    {"image: missing.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n", TRK_E_IO,
     "@missing.pgm: cannot open: No such file or directory"},
    {"image: bad.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n", TRK_E_FORMAT,
     "@bad.pgm: not a PGM file (magic 'P7', expected 'P5' or 'P2')"},
    {"image: [t.pgm]\nresolution: 0.5\norigin: [0, 0, 0]\n", TRK_E_FORMAT,
     ":1: key 'image': expected a string, got a list"},
};

static void write_file(const char *path, const void *data, size_t n)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(data, 1, n, f), n);
    fclose(f);
}

static void test_yaml(void **state)
{
    /* 2 x 2: top row free (255) and occupied (0), bottom row mid grey (128) and free. */
    static const unsigned char pgm[] = "P5 2 2 255\n\xff\x00\x80\xff";
    char yaml[512], path[512], want[800], err[512];
    trk_occmap_t occ;
    uint8_t *pix;
    size_t i;
    int bad = 0;
    (void)state;
    snprintf(path, sizeof path, "%s/t.pgm", TRK_TEST_BUILD_DIR);
    write_file(path, pgm, sizeof pgm - 1);
    snprintf(path, sizeof path, "%s/bad.pgm", TRK_TEST_BUILD_DIR);
    write_file(path, "P7", 2);
    snprintf(yaml, sizeof yaml, "%s/test_occ.yaml", TRK_TEST_BUILD_DIR);
    for (i = 0; i < sizeof(k_yaml) / sizeof(k_yaml[0]); i++) {
        trk_status_t st;
        write_file(yaml, k_yaml[i].yaml, strlen(k_yaml[i].yaml));
        err[0] = '\0';
        st = trkd_occ_load(yaml, &occ, &pix, err, sizeof err);
        if (k_yaml[i].msg[0] == '@') {
            snprintf(want, sizeof want, "%s/%s", TRK_TEST_BUILD_DIR, k_yaml[i].msg + 1);
        } else {
            snprintf(want, sizeof want, "%s%s", st == TRK_OK ? "" : yaml, k_yaml[i].msg);
        }
        if (st != k_yaml[i].st || strcmp(err, want) != 0) {
            print_message("yaml %zu: status %d, message '%s'\n", i, (int)st,
                          strncmp(err, yaml, strlen(yaml)) == 0 ? err + strlen(yaml) : err);
            bad++;
        }
        if (st == TRK_OK) {
            assert_ptr_equal(occ.walkable, pix);
            free(pix);
        } else {
            assert_null(pix);
        }
    }
    assert_int_equal(bad, 0);
    /* Row 0 of the map is the image's bottom line; p = 1 - v / 255 < 0.196 is free. */
    write_file(yaml, k_yaml[0].yaml, strlen(k_yaml[0].yaml));
    assert_int_equal(trkd_occ_load(yaml, &occ, &pix, err, sizeof err), TRK_OK);
    assert_int_equal(occ.width, 2);
    assert_int_equal(occ.height, 2);
    assert_true(occ.resolution_m == 0.5f);
    assert_memory_equal(pix, "\x00\x01\x01\x00", 4);
    free(pix);
    /* negate: p = v / 255; with free_thresh 0.6 the mid grey (0.502) is free too. */
    snprintf(want, sizeof want, "%snegate: 1\nfree_thresh: 0.6\n", k_yaml[0].yaml);
    write_file(yaml, want, strlen(want));
    assert_int_equal(trkd_occ_load(yaml, &occ, &pix, err, sizeof err), TRK_OK);
    assert_memory_equal(pix, "\x01\x00\x00\x01", 4);
    free(pix);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pgm),
        cmocka_unit_test(test_yaml),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
