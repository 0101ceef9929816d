/* trackd's learning module: switches only to a map that validates better, keeps the previous
 * map, writes crash-safely, calibrates tags, runs on a worker thread. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include <cmocka.h>
#include "relearn.h"
#include "trk/sitefile.h"
#include "learn_fixture.h"

#define WALK_CAP 2000

typedef struct ctx {
    lf_site_t s;
    trk_meas_t *meas;
    uint32_t n;
    char dir[64];
    char path[128];
    char log[4096];
} ctx_t;

static void capture_log(void *user, trkd_log_level_t level, const char *msg)
{
    ctx_t *c = user;
    size_t n = strlen(c->log);
    (void)level;
    snprintf(c->log + n, sizeof c->log - n, "%s\n", msg);
}

static int setup(void **state)
{
    ctx_t *c = calloc(1, sizeof *c);
    if (!c || lf_site_build(&c->s) != 0)
        return -1;
    c->meas = calloc(WALK_CAP, sizeof *c->meas);
    if (!c->meas)
        return -1;
    c->n = lf_walk(&c->s.store.site, 8, 0.0f, c->meas, NULL, WALK_CAP);
    strcpy(c->dir, "relearn-XXXXXX");
    if (!mkdtemp(c->dir))
        return -1;
    snprintf(c->path, sizeof c->path, "%s/learned.trksite", c->dir);
    *state = c;
    return 0;
}

static int teardown(void **state)
{
    ctx_t *c = *state;
    char p[160];
    unlink(c->path);
    snprintf(p, sizeof p, "%s.prev", c->path);
    unlink(p);
    snprintf(p, sizeof p, "%s.tmp", c->path);
    unlink(p);
    rmdir(c->dir);
    lf_site_free(&c->s);
    free(c->meas);
    free(c);
    return 0;
}

static void test_opts(ctx_t *c, trkd_relearn_opts_t *o, const char *out, trkd_calib_method_t calib)
{
    trkd_relearn_opts_default(o);
    o->chunk_s = 30.0;
    o->holdback_every = 4;
    o->min_train_meas = 100;
    o->calib = calib;
    o->out_path = out;
    o->base_name = "fixture";
    o->log = capture_log;
    o->log_user = c;
    c->log[0] = 0;
}

static trkd_relearn_t *make_with(ctx_t *c, const trkd_relearn_opts_t *o)
{
    trkd_relearn_t *l = NULL;
    uint32_t i;
    assert_int_equal(trkd_relearn_create(o, &c->s.store.site, &l), TRK_OK);
    for (i = 0; i < c->n; i++)
        assert_int_equal(trkd_relearn_add(l, &c->meas[i]), TRK_OK);
    assert_int_equal(trkd_relearn_count(l), c->n);
    return l;
}

static trkd_relearn_t *make(ctx_t *c, const char *out, trkd_calib_method_t calib)
{
    trkd_relearn_opts_t o;
    test_opts(c, &o, out, calib);
    return make_with(c, &o);
}

static size_t map_bytes(const ctx_t *c)
{
    return (size_t)c->s.store.site.n_cells * c->s.store.site.n_aps * sizeof(int16_t);
}

static void *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    void *buf;
    long n;
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    buf = malloc((size_t)n + 8);
    if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) {
        free(buf);
        buf = NULL;
    }
    fclose(f);
    *len = (size_t)n;
    return buf;
}

static void test_switches_and_writes(void **state)
{
    ctx_t *c = *state;
    trkd_relearn_t *l = make(c, c->path, TRKD_CALIB_NONE);
    trkd_relearn_result_t r;
    trk_site_store_t st;
    trk_learn_prov_t p;
    size_t len = 0;
    void *buf;
    assert_int_equal(trkd_relearn_now(l, &r), TRK_OK);
    assert_int_equal(r.status, TRK_OK);
    assert_int_equal(r.switched, 1);
    assert_int_equal(r.written, 1);
    assert_true(r.n_valid > 0 && r.n_train > r.n_valid);
    assert_true(r.score_cand < r.score_live);
    assert_int_equal(trkd_relearn_generation(l), 1);
    assert_memory_not_equal(trkd_relearn_live_rss(l), c->s.store.site.rss, map_bytes(c));
    assert_non_null(strstr(c->log, "learning: map 1 live"));
    buf = slurp(c->path, &len);
    assert_non_null(buf);
    assert_int_equal(trk_sitefile_load(buf, len, &st), TRK_OK);
    assert_memory_equal(st.site.rss, trkd_relearn_live_rss(l), map_bytes(c));
    assert_int_equal(trk_learn_prov_read(buf, len, &p, NULL, 0, NULL), TRK_OK);
    assert_string_equal(p.base, "fixture");
    assert_non_null(strstr(p.source, "trackd"));
    assert_true(p.mse_after_db2 < p.mse_before_db2);
    free(buf);
    /* Rollback: the previous (base) map is live again, one level only. */
    assert_int_equal(trkd_relearn_rollback(l), TRK_OK);
    assert_memory_equal(trkd_relearn_live_rss(l), c->s.store.site.rss, map_bytes(c));
    assert_int_equal(trkd_relearn_generation(l), 2);
    assert_int_equal(trkd_relearn_rollback(l), TRK_E_STATE);
    trkd_relearn_destroy(l);
}

/* A candidate that fits the held-back data worse is never switched in, and the file on disk
 * stays what it was. */
static void test_worse_map_not_switched(void **state)
{
    ctx_t *c = *state;
    trkd_relearn_t *l = make(c, c->path, TRKD_CALIB_NONE);
    trkd_relearn_result_t r;
    const trk_site_t *s = &c->s.store.site;
    int16_t *bad = malloc(map_bytes(c)), *live = malloc(map_bytes(c));
    float off[LF_ROOMS * LF_APS];
    size_t len0 = 0, len1 = 0, i;
    void *f0, *f1;
    uint32_t k;
    assert_non_null(bad);
    assert_non_null(live);
    assert_int_equal(trkd_relearn_now(l, &r), TRK_OK);
    assert_int_equal(r.switched, 1);
    memcpy(live, trkd_relearn_live_rss(l), map_bytes(c));
    f0 = slurp(c->path, &len0);
    assert_non_null(f0);
    /* The candidate: base map with the planted offsets' opposite plus 4 dB. */
    for (k = 0; k < LF_ROOMS * LF_APS; k++)
        off[k] = -lf_planted(k / LF_APS, k % LF_APS) + 4.0f;
    assert_int_equal(trk_learn_apply(s, off, bad), TRK_OK);
    assert_int_equal(trkd_relearn_consider(l, bad, off, &r), TRK_OK);
    assert_int_equal(r.status, TRK_OK);
    assert_int_equal(r.switched, 0);
    assert_int_equal(r.written, 0);
    assert_true(r.score_cand > r.score_live);
    assert_int_equal(trkd_relearn_generation(l), 1);
    assert_memory_equal(trkd_relearn_live_rss(l), live, map_bytes(c));
    assert_non_null(strstr(c->log, "candidate rejected"));
    f1 = slurp(c->path, &len1);
    assert_non_null(f1);
    assert_int_equal(len0, len1);
    assert_memory_equal(f0, f1, len0);
    /* An equally good map is not worth a switch either (min_gain). */
    assert_int_equal(trkd_relearn_consider(l, live, NULL, &r), TRK_OK);
    assert_int_equal(r.switched, 0);
    for (i = 0; i < map_bytes(c) / sizeof(int16_t); i++)
        assert_int_equal(trkd_relearn_live_rss(l)[i], live[i]);
    free(f0);
    free(f1);
    free(bad);
    free(live);
    trkd_relearn_destroy(l);
}

/* The offset guards: a candidate that validates better but whose learned offsets average more
 * than max_mean_offset_db, or has one larger than max_abs_offset_db, is not switched in; with
 * looser limits the same data switches. */
static void test_offset_guard(void **state)
{
    ctx_t *c = *state;
    trkd_relearn_opts_t o;
    trkd_relearn_t *l;
    trkd_relearn_result_t r;
    /* mean limit, largest limit: rejected by each, then both loose enough (the clamp is 30). */
    const float lim[3][2] = {{0.2f, 0.0f}, {0.0f, 0.2f}, {30.0f, 30.0f}};
    for (int k = 0; k < 3; k++) {
        test_opts(c, &o, NULL, TRKD_CALIB_NONE);
        o.max_mean_offset_db = lim[k][0];
        o.max_abs_offset_db = lim[k][1];
        l = make_with(c, &o);
        assert_int_equal(trkd_relearn_now(l, &r), TRK_OK);
        assert_int_equal(r.status, TRK_OK);
        assert_true(r.score_cand < r.score_live * (1.0 - o.min_gain));
        assert_true(r.mean_abs_off_db > 0.2 && r.mean_abs_off_db <= r.max_abs_off_db);
        assert_true(r.max_abs_off_db < 30.0);
        assert_int_equal(r.guard_rejected, k < 2);
        assert_int_equal(r.switched, k == 2);
        assert_int_equal(trkd_relearn_generation(l), k == 2 ? 1u : 0u);
        if (k < 2) {
            assert_memory_equal(trkd_relearn_live_rss(l), c->s.store.site.rss, map_bytes(c));
            assert_non_null(strstr(c->log, "rejected by the offset guard"));
        }
        trkd_relearn_destroy(l);
    }
}

static void test_failed_write_keeps_live_map(void **state)
{
    ctx_t *c = *state;
    char nowhere[160];
    trkd_relearn_t *l;
    trkd_relearn_result_t r;
    snprintf(nowhere, sizeof nowhere, "%s/missing-dir/learned.trksite", c->dir);
    l = make(c, nowhere, TRKD_CALIB_NONE);
    assert_int_equal(trkd_relearn_now(l, &r), TRK_OK);
    assert_int_equal(r.status, TRK_E_IO);
    assert_int_equal(r.switched, 0);
    assert_int_equal(trkd_relearn_generation(l), 0);
    assert_memory_equal(trkd_relearn_live_rss(l), c->s.store.site.rss, map_bytes(c));
    trkd_relearn_destroy(l);
}

static void test_atomic_write_keeps_previous(void **state)
{
    ctx_t *c = *state;
    char tmp[160], prev[160];
    FILE *f;
    size_t len = 0;
    char *b;
    snprintf(tmp, sizeof tmp, "%s.tmp", c->path);
    snprintf(prev, sizeof prev, "%s.prev", c->path);
    unlink(c->path);
    unlink(prev);
    assert_int_equal(trkd_write_file_atomic(c->path, "first", 5), TRK_OK);
    /* A crash mid-write leaves a partial temp file behind: it must not matter. */
    f = fopen(tmp, "wb");
    assert_non_null(f);
    fputs("half-writ", f);
    fclose(f);
    assert_int_equal(trkd_write_file_atomic(c->path, "second", 6), TRK_OK);
    b = slurp(c->path, &len);
    assert_int_equal(len, 6);
    assert_memory_equal(b, "second", 6);
    free(b);
    b = slurp(prev, &len);
    assert_non_null(b);
    assert_int_equal(len, 5);
    assert_memory_equal(b, "first", 5);
    free(b);
    assert_int_equal(access(tmp, F_OK), -1);
}

/* A learner with the default (shift) calibration, logging into c->log. */
static trkd_relearn_t *make_calibrating(ctx_t *c)
{
    trkd_relearn_opts_t o;
    trkd_relearn_t *l = NULL;
    trkd_relearn_opts_default(&o);
    o.log = capture_log;
    o.log_user = c;
    o.sensitivity_dbm = -300.0f;
    o.learn.tracker.n_strongest = LF_APS;
    c->log[0] = 0;
    assert_int_equal(trkd_relearn_create(&o, &c->s.store.site, &l), TRK_OK);
    return l;
}

static void test_calibration_logged(void **state)
{
    ctx_t *c = *state;
    trk_meas_t *biased = calloc(WALK_CAP, sizeof *biased);
    trkd_relearn_t *l;
    trk_calib_t cal;
    trk_meas_t m;
    uint32_t n, i;
    assert_non_null(biased);
    n = lf_walk(&c->s.store.site, 8, 6.0f, biased, NULL, WALK_CAP);
    l = make_calibrating(c);
    assert_int_equal(trkd_relearn_tag_calib(l, 7, &cal), TRK_E_NOTFOUND);
    assert_int_equal(trkd_relearn_add(l, &biased[0]), TRK_OK);
    assert_int_equal(trkd_relearn_tag_calib(l, 7, &cal), TRK_E_EMPTY);
    for (i = 1; i < n; i++)
        assert_int_equal(trkd_relearn_add(l, &biased[i]), TRK_OK);
    assert_int_equal(trkd_relearn_tag_calib(l, 7, &cal), TRK_OK);
    assert_true(fabsf(cal.b - 6.0f) < 2.5f);
    assert_non_null(strstr(c->log, "calibration tag 0x0007"));
    m = biased[0];
    assert_int_equal(trkd_relearn_calibrate(l, &m), 1);
    assert_true(fabsf(m.tags[0].ap[0].rss_dbm - (biased[0].tags[0].ap[0].rss_dbm + cal.b)) < 1e-4f);
    trkd_relearn_destroy(l);
    free(biased);
}

/* Two EUI-64 tags that share their low 32 bits (same device serial, different OUI) are two
 * tags: each keeps its own calibration (the measurement carries all 64 bits of the id). */
static void test_calibration_64bit_ids(void **state)
{
    static const uint64_t ids[2] = {UINT64_C(0x00124b0000000007), UINT64_C(0x00158d0000000007)};
    static const float bias[2] = {6.0f, -4.0f};
    ctx_t *c = *state;
    trk_meas_t *walk = calloc(WALK_CAP, sizeof *walk);
    trkd_relearn_t *l;
    trk_calib_t cal[2];
    uint32_t n[2], i, k;
    assert_non_null(walk);
    l = make_calibrating(c);
    for (k = 0; k < 2; k++) {
        n[k] = lf_walk(&c->s.store.site, 8, bias[k], walk, NULL, WALK_CAP);
        assert_true(n[k] > 0);
        for (i = 0; i < n[k]; i++) {
            walk[i].tags[0].tag_id = ids[k];
            assert_int_equal(trkd_relearn_add(l, &walk[i]), TRK_OK);
        }
    }
    for (k = 0; k < 2; k++) {
        assert_int_equal(trkd_relearn_tag_calib(l, ids[k], &cal[k]), TRK_OK);
        assert_true(fabsf(cal[k].b - bias[k]) < 2.5f);
    }
    assert_true(fabsf(cal[0].b - cal[1].b) > 5.0f);
    /* the low half alone names neither tag */
    assert_int_equal(trkd_relearn_tag_calib(l, 7, &cal[0]), TRK_E_NOTFOUND);
    assert_non_null(strstr(c->log, "calibration tag 0x00124b0000000007"));
    assert_non_null(strstr(c->log, "calibration tag 0x00158d0000000007"));
    trkd_relearn_destroy(l);
    free(walk);
}

static void test_worker_thread(void **state)
{
    ctx_t *c = *state;
    trkd_relearn_t *l = make(c, NULL, TRKD_CALIB_NONE);
    trkd_relearn_result_t r;
    struct timespec ms = {0, 1000000};
#ifdef TRK_TEST_NO_THREADS
    trkd_relearn_destroy(l);
    (void)r;
    (void)ms;
    skip();
#endif
    memset(&r, 0, sizeof r);
    assert_int_equal(trkd_relearn_start(l), TRK_OK);
    assert_int_equal(trkd_relearn_start(l), TRK_E_STATE);
    assert_int_equal(trkd_relearn_now(l, &r), TRK_E_STATE);
    /* Data keeps coming while the worker runs. */
    assert_int_equal(trkd_relearn_add(l, &c->meas[0]), TRK_OK);
    while (!trkd_relearn_poll(l, &r))
        nanosleep(&ms, NULL);
    assert_int_equal(r.status, TRK_OK);
    assert_int_equal(r.switched, 1);
    assert_int_equal(r.written, 0);
    assert_int_equal(trkd_relearn_generation(l), 1);
    assert_int_equal(trkd_relearn_poll(l, &r), 0);
    trkd_relearn_destroy(l);
}

static void test_too_little_data(void **state)
{
    ctx_t *c = *state;
    trkd_relearn_opts_t o;
    trkd_relearn_t *l = NULL;
    trkd_relearn_result_t r;
    uint32_t i;
    trkd_relearn_opts_default(&o);
    assert_int_equal(trkd_relearn_create(&o, &c->s.store.site, &l), TRK_OK);
    for (i = 0; i < 50; i++)
        assert_int_equal(trkd_relearn_add(l, &c->meas[i]), TRK_OK);
    assert_int_equal(trkd_relearn_now(l, &r), TRK_OK);
    assert_int_equal(r.status, TRK_E_EMPTY);
    assert_int_equal(r.switched, 0);
    assert_int_equal(trkd_relearn_generation(l), 0);
    trkd_relearn_destroy(l);
    o.holdback_every = 1;
    assert_int_equal(trkd_relearn_create(&o, &c->s.store.site, &l), TRK_E_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_switches_and_writes),
        cmocka_unit_test(test_worse_map_not_switched),
        cmocka_unit_test(test_offset_guard),
        cmocka_unit_test(test_failed_write_keeps_live_map),
        cmocka_unit_test(test_atomic_write_keeps_previous),
        cmocka_unit_test(test_calibration_logged),
        cmocka_unit_test(test_calibration_64bit_ids),
        cmocka_unit_test(test_worker_thread),
        cmocka_unit_test(test_too_little_data),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
