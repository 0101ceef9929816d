/* trkd_track_init() and trkd_track_set_body() (daemon/trackd/track.c): a site given as JSON
 * is compiled at start, a compiled site file is loaded; unreadable, damaged and invalid
 * sites fail with their status and a message naming the file; body models and their
 * parametric tables and geometry. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "track.h"

#define SITE_JSON TRK_TEST_DATA_DIR "/trackd/site.json"

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void test_site_forms(void **state)
{
    trkd_track_t tr;
    trk_tracker_cfg_t cfg;
    char err[512] = "", path[512], want[600];
    (void)state;
    trk_tracker_cfg_default(&cfg);
    /* No site: nothing is tracked, and that is not an error. */
    assert_int_equal(trkd_track_init(&tr, "", &cfg, NULL, err, sizeof err), TRK_OK);
    assert_null(tr.site);
    trkd_track_free(&tr);
    /* A site JSON is compiled at start: the same 72 cells as the compiled test site. */
    assert_int_equal(trkd_track_init(&tr, SITE_JSON, &cfg, NULL, err, sizeof err), TRK_OK);
    assert_non_null(tr.site);
    assert_int_equal(tr.site->n_cells, 72);
    assert_int_equal(tr.site->n_aps, 4);
    assert_int_equal(tr.site_len, 0);
    assert_true(tr.tracker_size > 0);
    trkd_track_free(&tr);
    /* A JSON site with an error: the loader's message. */
    snprintf(path, sizeof path, "%s/bad_site.json", TRK_TEST_BUILD_DIR);
    write_file(path, "{\"format\": \"trk-site\", \"version\": 3}\n");
    assert_int_equal(trkd_track_init(&tr, path, &cfg, NULL, err, sizeof err), TRK_E_FORMAT);
    snprintf(want, sizeof want, "%s:1: key 'version': unsupported version 3 (this build reads 1)", path);
    assert_string_equal(err, want);
    /* A JSON site that loads but does not compile (no walkable cell). */
    snprintf(path, sizeof path, "%s/empty_site.yaml", TRK_TEST_BUILD_DIR);
    write_file(path, "{\"rooms\": [{\"name\": \"s\", \"polygon\": [[0.1,0.1],[0.2,0.1],[0.2,0.2]]}],"
                     " \"aps\": [{\"id\": 1, \"x\": 0, \"y\": 0}]}\n");
    assert_int_equal(trkd_track_init(&tr, path, &cfg, NULL, err, sizeof err), TRK_E_EMPTY);
    snprintf(want, sizeof want, "%s: cannot compile the site: ", path);
    assert_memory_equal(err, want, strlen(want));
    /* Not a site file at all, and a missing one. */
    snprintf(path, sizeof path, "%s/garbage.site", TRK_TEST_BUILD_DIR);
    write_file(path, "this is not a compiled site\n");
    assert_int_equal(trkd_track_init(&tr, path, &cfg, NULL, err, sizeof err), TRK_E_FORMAT);
    snprintf(want, sizeof want, "%s: not a loadable site file: ", path);
    assert_memory_equal(err, want, strlen(want));
    snprintf(path, sizeof path, "%s/no_such.site", TRK_TEST_BUILD_DIR);
    assert_int_equal(trkd_track_init(&tr, path, &cfg, NULL, err, sizeof err), TRK_E_IO);
    assert_non_null(strstr(err, "no_such.site"));
    /* Tracker settings the library refuses. */
    cfg.max_paths = 0;
    assert_int_equal(trkd_track_init(&tr, SITE_JSON, &cfg, NULL, err, sizeof err), TRK_E_ARG);
    assert_memory_equal(err, "tracker settings: ", 18);
}

static void test_body_models(void **state)
{
    trkd_track_t tr;
    trk_tracker_cfg_t cfg;
    char err[256];
    (void)state;
    trk_tracker_cfg_default(&cfg);
    assert_int_equal(trkd_track_init(&tr, SITE_JSON, &cfg, NULL, err, sizeof err), TRK_OK);
    assert_int_equal(trkd_track_set_body(&tr, TRK_BODY_MODEL_TABLE + 1, 6.0f), TRK_E_ARG);
    assert_int_equal(trkd_track_set_body(&tr, TRK_BODY_MODEL_OU, -1.0f), TRK_E_ARG);
    assert_int_equal(trkd_track_set_body(&tr, TRK_BODY_MODEL_OU, 6.0f), TRK_OK);
    assert_null(tr.tables);
    /* The table model builds one zero-mean parametric table per mount and the geometry. */
    assert_int_equal(trkd_track_set_body(&tr, TRK_BODY_MODEL_TABLE, 6.0f), TRK_OK);
    assert_non_null(tr.tables);
    assert_non_null(tr.geom);
    assert_int_equal(trk_body_table_check(&tr.tables[TRK_MOUNT_CHEST]), TRK_OK);
    assert_int_equal(tr.tables[TRK_MOUNT_BACK].n_az, 36);
    assert_int_equal(tr.tables[TRK_MOUNT_BACK].n_el, 7);
    {
        double sum = 0.0;
        int i;
        for (i = 0; i < 36; i++) {
            sum += tr.tables[TRK_MOUNT_BACK].gain_db[3 * 36 + i];
        }
        assert_true(sum < 1e-3 && sum > -1e-3);
    }
    /* Setting it again keeps the tables and geometry already built. */
    {
        const trk_body_table_t *t0 = tr.tables;
        assert_int_equal(trkd_track_set_body(&tr, TRK_BODY_MODEL_TABLE, 3.0f), TRK_OK);
        assert_ptr_equal(tr.tables, t0);
    }
    trkd_track_free(&tr);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_site_forms),
        cmocka_unit_test(test_body_models),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
