/* Argument contracts of map learning (trk/learn.h): its settings, run, score, apply and zones
 * return their documented status on every NULL, invalid setting and boundary value; a site
 * lacking a part each learning call reads is refused; learning with every reading, unknown APs
 * and clamped offsets. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "args_fixture.h"
#include "trk/calib.h"
#include "trk/devcal.h"
#include "trk/learn.h"

/* A site lacking a part each learning call reads: refused, not read. */
static void test_site_parts(void **state)
{
    const trk_site_t *s = &g_site.store.site;
    trk_site_t part;
    trk_hist_t h;
    trk_devcal_cfg_t dc;
    trk_devcal_t d;
    trk_meas_t m;
    trk_learn_cfg_t cfg;
    size_t bytes;
    uint64_t *ws;
    uint16_t *zones = malloc(s->n_cells * sizeof(uint16_t));
    float off[LF_ROOMS * LF_APS];
    int16_t *rss = malloc((size_t)s->n_cells * s->n_aps * sizeof(int16_t));
    uint32_t nz;
    uint8_t used;
    (void)state;
    assert_non_null(zones);
    assert_non_null(rss);
    memset(off, 0, sizeof(off));
    part = *s;
    part.rss = NULL;
    assert_int_equal(trk_hist_from_map(&part, 0, -100.0f, &h), TRK_E_ARG);
    assert_int_equal(trk_learn_apply(&part, off, rss), TRK_E_ARG);
    assert_int_equal(trk_learn_apply_zones(&part, NULL, 0, off, rss), TRK_E_ARG);
    trk_devcal_cfg_default(&dc);
    assert_int_equal(trk_devcal_init(&d, &dc), TRK_OK);
    trk_meas_clear(&m, 1, 0.0);
    m.n_tags = 1;
    assert_int_equal(trk_devcal_add(&d, &part, &m, 0, &used), TRK_E_ARG);
    trk_learn_cfg_default(&cfg);
    assert_int_equal(trk_learn_ws_size(s, &cfg, &bytes), TRK_OK);
    ws = malloc(bytes);
    assert_non_null(ws);
    assert_int_equal(trk_learn_run(&part, &cfg, NULL, 0, ws, bytes, off, rss, NULL), TRK_E_ARG);
    part = *s;
    part.n_cells = 0;
    assert_int_equal(trk_devcal_add(&d, &part, &m, 0, &used), TRK_E_ARG);
    part = *s;
    part.cells = NULL;
    assert_int_equal(trk_learn_zones(&part, 3.0f, zones, &nz), TRK_E_ARG);
    part = *s;
    part.floors = NULL;
    assert_int_equal(trk_learn_zones(&part, 3.0f, zones, &nz), TRK_E_ARG);
    part = *s;
    part.n_floors = 0;
    assert_int_equal(trk_learn_zones(&part, 3.0f, zones, &nz), TRK_E_ARG);
    assert_int_equal(trk_learn_apply_zones(s, NULL, 0, off, map_alias(s)), TRK_E_ARG);
    /* Histograms of a tag slot beyond the measurement, and beyond TRK_MAX_TAGS. */
    trk_hist_clear(&h);
    assert_int_equal(trk_hist_add_meas(&h, s, &m, 1, 0, NULL), TRK_E_ARG);
    assert_int_equal(trk_hist_add_meas(&h, s, &m, TRK_MAX_TAGS, 0, NULL), TRK_E_ARG);
    free(ws);
    free(rss);
    free(zones);
}

/* Learning on the fixture's walk with every reading used (n_strongest 0), a reading from an
 * AP the site does not know in each measurement (ignored), and offsets clamped to
 * max_abs_db 0.5 dB; then a walk with an invalid measurement fails with the tracker's
 * status. */
static void test_learn_run_variants(void **state)
{
    const trk_site_t *s = &g_site.store.site;
    trk_learn_cfg_t cfg;
    trk_learn_walk_t walk;
    trk_learn_stats_t st;
    trk_meas_t *m = calloc(400, sizeof(trk_meas_t));
    float off[LF_ROOMS * LF_APS];
    int16_t *rss = malloc((size_t)s->n_cells * s->n_aps * sizeof(int16_t));
    uint64_t *ws;
    size_t bytes;
    uint32_t n, i, k, at_limit = 0;
    (void)state;
    assert_non_null(m);
    assert_non_null(rss);
    n = lf_walk(s, 2, 0.0f, m, NULL, 400);
    assert_true(n > 50);
    for (i = 0; i < n; i++) {
        assert_int_equal(trk_meas_add(&m[i], 0, m[i].tags[0].tag_id, 999999u, -50.0f), TRK_OK);
    }
    trk_learn_cfg_default(&cfg);
    cfg.tracker.n_strongest = 0;
    cfg.max_abs_db = 0.5f;
    cfg.min_samples = 1;
    assert_int_equal(trk_learn_ws_size(s, &cfg, &bytes), TRK_OK);
    ws = malloc(bytes);
    assert_non_null(ws);
    memset(off, 0, sizeof(off));
    walk.meas = m;
    walk.n = n;
    assert_int_equal(trk_learn_run(s, &cfg, &walk, 1, ws, bytes, off, rss, &st), TRK_OK);
    assert_true(st.n_learned > 0);
    for (k = 0; k < LF_ROOMS * LF_APS; k++) {
        assert_true(fabsf(off[k]) <= 0.5f + 1e-6f);
        at_limit += fabsf(off[k]) > 0.5f - 1e-6f;
    }
    assert_true(at_limit > 0); /* planted offsets reach 3 dB: some hit the clamp */
    /* An invalid measurement (more tags than the maximum) stops the pass with its status. */
    m[3].n_tags = TRK_MAX_TAGS + 1;
    memset(off, 0, sizeof(off));
    assert_int_not_equal(trk_learn_run(s, &cfg, &walk, 1, ws, bytes, off, rss, &st), TRK_OK);
    assert_int_not_equal(trk_learn_score(s, &cfg, &walk, 1, ws, bytes, &st), TRK_OK);
    free(ws);
    free(rss);
    free(m);
}

static void test_learn_cfg(void **state)
{
    trk_learn_cfg_t cfg, bad;
    size_t bytes;
    uint16_t zones[1] = {0};
    (void)state;
    trk_learn_cfg_default(NULL);
    trk_learn_cfg_default(&cfg);
    assert_int_equal(trk_learn_cfg_check(&cfg), TRK_OK);
    assert_int_equal(trk_learn_cfg_check(NULL), TRK_E_ARG);
#define BAD(field, value)                                                                                    \
    bad = cfg;                                                                                               \
    bad.field = value;                                                                                       \
    assert_int_equal(trk_learn_cfg_check(&bad), TRK_E_ARG);                                                  \
    assert_int_equal(trk_learn_ws_size(&g_site.store.site, &bad, &bytes), TRK_E_ARG)
    BAD(max_iter, 0);
    BAD(max_iter, TRK_LEARN_MAX_ITER + 1);
    BAD(tol_db, -0.1f);
    BAD(tol_db, INFINITY);
    BAD(min_samples, 0);
    BAD(max_abs_db, 0.0f);
    BAD(max_abs_db, INFINITY);
#undef BAD
    bad = cfg;
    bad.zones = zones;
    bad.n_zones = TRK_MAX_ROOMS + 1;
    assert_int_equal(trk_learn_cfg_check(&bad), TRK_E_ARG);
    assert_int_equal(trk_learn_ws_size(NULL, &cfg, &bytes), TRK_E_ARG);
    assert_int_equal(trk_learn_ws_size(&g_site.store.site, NULL, &bytes), TRK_E_ARG);
    assert_int_equal(trk_learn_ws_size(&g_site.store.site, &cfg, NULL), TRK_E_ARG);
    assert_int_equal(trk_learn_ws_size(&g_site.store.site, &cfg, &bytes), TRK_OK);
    assert_true(bytes > 0);
}

static void test_learn_run_args(void **state)
{
    const trk_site_t *s = &g_site.store.site;
    trk_learn_cfg_t cfg;
    trk_learn_walk_t walk = {NULL, 1};
    trk_learn_stats_t st;
    size_t bytes;
    uint64_t *ws;
    float off[LF_ROOMS * LF_APS];
    int16_t *rss;
    trk_site_t empty;
    (void)state;
    trk_learn_cfg_default(&cfg);
    assert_int_equal(trk_learn_ws_size(s, &cfg, &bytes), TRK_OK);
    ws = malloc(bytes + 16);
    rss = malloc((size_t)s->n_cells * s->n_aps * sizeof(int16_t));
    assert_non_null(ws);
    assert_non_null(rss);
    memset(off, 0, sizeof(off));
    assert_int_equal(trk_learn_run(NULL, &cfg, NULL, 0, ws, bytes, off, rss, &st), TRK_E_ARG);
    assert_int_equal(trk_learn_run(s, NULL, NULL, 0, ws, bytes, off, rss, &st), TRK_E_ARG);
    assert_int_equal(trk_learn_run(s, &cfg, NULL, 1, ws, bytes, off, rss, &st), TRK_E_ARG);
    assert_int_equal(trk_learn_run(s, &cfg, &walk, 1, ws, bytes, off, rss, &st), TRK_E_ARG);
    assert_int_equal(trk_learn_run(s, &cfg, NULL, 0, NULL, bytes, off, rss, &st), TRK_E_ARG);
    assert_int_equal(trk_learn_run(s, &cfg, NULL, 0, (char *)ws + 4, bytes, off, rss, &st), TRK_E_ARG);
    assert_int_equal(trk_learn_run(s, &cfg, NULL, 0, ws, bytes - 1, off, rss, &st), TRK_E_NOMEM);
    assert_int_equal(trk_learn_run(s, &cfg, NULL, 0, ws, bytes, NULL, rss, &st), TRK_E_ARG);
    assert_int_equal(trk_learn_run(s, &cfg, NULL, 0, ws, bytes, off, NULL, &st), TRK_E_ARG);
    memset(&empty, 0, sizeof(empty));
    assert_int_equal(trk_learn_run(&empty, &cfg, NULL, 0, ws, bytes, off, rss, &st), TRK_E_ARG);
    off[3] = NAN;
    assert_int_equal(trk_learn_run(s, &cfg, NULL, 0, ws, bytes, off, rss, &st), TRK_E_ARG);
    off[3] = 0.0f;
    /* No walks: nothing learned, the map is the base map plus the starting offsets. */
    assert_int_equal(trk_learn_run(s, &cfg, NULL, 0, ws, bytes, off, rss, NULL), TRK_OK);
    assert_memory_equal(rss, s->rss, (size_t)s->n_cells * s->n_aps * sizeof(int16_t));
    assert_int_equal(trk_learn_run(s, &cfg, NULL, 0, ws, bytes, off, rss, &st), TRK_OK);
    assert_int_equal(st.n_learned, 0);
    assert_int_equal(trk_learn_score(s, &cfg, NULL, 0, ws, bytes, &st), TRK_E_EMPTY);
    assert_int_equal(trk_learn_score(s, &cfg, NULL, 0, ws, bytes, NULL), TRK_E_ARG);
    assert_int_equal(trk_learn_apply(NULL, off, rss), TRK_E_ARG);
    assert_int_equal(trk_learn_apply(s, NULL, rss), TRK_E_ARG);
    assert_int_equal(trk_learn_apply(s, off, NULL), TRK_E_ARG);
    assert_int_equal(trk_learn_apply(s, off, map_alias(s)), TRK_E_ARG);
    /* Offsets beyond the int16 centi-dBm range saturate instead of wrapping. */
    off[0] = 1000.0f;
    off[1] = -1000.0f;
    assert_int_equal(trk_learn_apply(s, off, rss), TRK_OK);
    free(rss);
    free(ws);
}

static void test_zones_args(void **state)
{
    const trk_site_t *s = &g_site.store.site;
    uint16_t *zones = malloc(s->n_cells * sizeof(uint16_t));
    uint32_t nz = 0;
    (void)state;
    assert_non_null(zones);
    assert_int_equal(trk_learn_zones(NULL, 3.0f, zones, &nz), TRK_E_ARG);
    assert_int_equal(trk_learn_zones(s, 3.0f, NULL, &nz), TRK_E_ARG);
    assert_int_equal(trk_learn_zones(s, 3.0f, zones, NULL), TRK_E_ARG);
    assert_int_equal(trk_learn_zones(s, 0.0f, zones, &nz), TRK_E_ARG);
    assert_int_equal(trk_learn_zones(s, INFINITY, zones, &nz), TRK_E_ARG);
    assert_int_equal(trk_learn_zones(s, 3.0f, zones, &nz), TRK_OK);
    assert_true(nz >= LF_ROOMS);
    free(zones);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_site_parts),         cmocka_unit_test(test_learn_cfg),
        cmocka_unit_test(test_learn_run_variants), cmocka_unit_test(test_learn_run_args),
        cmocka_unit_test(test_zones_args),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
