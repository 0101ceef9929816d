/* A learned map across a restart (daemon/learn/resume.h, trkd_relearn_set_map()): the map a
 * learner wrote is read back against its base, its automatic-zone offsets recovered, and a
 * new learner resumes exactly the same live map; files learned from another base, damaged or
 * missing files are told apart. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>
#include "relearn.h"
#include "resume.h"
#include "learn_fixture.h"

#define WALK_CAP 2000
#define ZONE_M 4.0f
#define BASE_CRC 0x12345678u

typedef struct ctx {
    lf_site_t s;       /* the open site: no rooms, every cell in an automatic zone */
    trkd_relearn_t *l; /* learned and switched once */
    char dir[64], path[128], err[1400];
} ctx_t;

static void opts(trkd_relearn_opts_t *o, const char *out)
{
    trkd_relearn_opts_default(o);
    o->chunk_s = 30.0;
    o->holdback_every = 4;
    o->min_train_meas = 100;
    o->calib = TRKD_CALIB_NONE;
    o->zone_m = ZONE_M;
    o->out_path = out;
    o->base_name = "open fixture";
    o->base_crc = BASE_CRC;
}

static int setup(void **state)
{
    ctx_t *c = calloc(1, sizeof *c);
    trk_meas_t *m = calloc(WALK_CAP, sizeof *m);
    uint32_t *cells = calloc(WALK_CAP, sizeof *cells);
    trkd_relearn_opts_t o;
    trkd_relearn_result_t r;
    const uint16_t *z;
    uint32_t n, i, k;
    if (!c || !m || !cells || lf_site_build_open(&c->s) != 0)
        return -1;
    strcpy(c->dir, "resume-XXXXXX");
    if (!mkdtemp(c->dir))
        return -1;
    snprintf(c->path, sizeof c->path, "%s/learned.site", c->dir);
    opts(&o, c->path);
    if (trkd_relearn_create(&o, &c->s.store.site, &c->l) != TRK_OK)
        return -1;
    /* Readings: the map plus a planted offset per (zone, AP) of the true cell. */
    z = trkd_relearn_zones(c->l);
    n = lf_walk(&c->s.store.site, 8, 0.0f, m, cells, WALK_CAP);
    for (i = 0; i < n; i++) {
        for (k = 0; k < m[i].tags[0].n_aps; k++) {
            uint32_t ai;
            if (trk_site_ap_index(&c->s.store.site, m[i].tags[0].ap[k].ap_id, &ai) != TRK_OK)
                return -1;
            m[i].tags[0].ap[k].rss_dbm += lf_planted(z[cells[i]], ai);
        }
        if (trkd_relearn_add(c->l, &m[i]) != TRK_OK)
            return -1;
    }
    free(m);
    free(cells);
    if (trkd_relearn_now(c->l, &r) != TRK_OK || !r.switched || !r.written)
        return -1;
    *state = c;
    return 0;
}

static int teardown(void **state)
{
    ctx_t *c = *state;
    char p[160];
    trkd_relearn_destroy(c->l);
    unlink(c->path);
    snprintf(p, sizeof p, "%s.prev", c->path);
    unlink(p);
    rmdir(c->dir);
    lf_site_free(&c->s);
    free(c);
    return 0;
}

static size_t n_pairs(const ctx_t *c)
{
    return (size_t)trkd_relearn_n_zones(c->l) * c->s.store.site.n_aps;
}

static size_t map_bytes(const ctx_t *c)
{
    return (size_t)c->s.store.site.n_cells * c->s.store.site.n_aps * sizeof(int16_t);
}

/* The offsets read back are the learner's (to the map's 0.01 dB), zones included, and a new
 * learner given them has the same live map, bit for bit. */
static void test_roundtrip(void **state)
{
    ctx_t *c = *state;
    size_t np = n_pairs(c), i, nonzero = 0;
    float *off = calloc(np, sizeof *off);
    const float *live = trkd_relearn_live_offsets(c->l);
    trkd_relearn_opts_t o;
    trkd_relearn_t *l2 = NULL;
    trk_learn_prov_t p;
    assert_non_null(off);
    assert_int_equal(c->s.store.site.n_rooms, 0);
    assert_true(trkd_relearn_n_zones(c->l) > 1);
    assert_int_equal(trkd_learned_read(&c->s.store.site, BASE_CRC, trkd_relearn_zones(c->l),
                                       trkd_relearn_n_zones(c->l), c->path, off, &p, c->err, sizeof c->err),
                     TRK_OK);
    assert_int_equal(p.base_crc, BASE_CRC);
    assert_string_equal(p.base, "open fixture");
    for (i = 0; i < np; i++) {
        assert_true(fabsf(off[i] - live[i]) <= 0.0051f);
        nonzero += off[i] != 0.0f;
    }
    /* The file's own offset section holds rooms only (none here): these came from the map. */
    assert_true(nonzero > np / 2);
    opts(&o, NULL);
    assert_int_equal(trkd_relearn_create(&o, &c->s.store.site, &l2), TRK_OK);
    assert_memory_equal(trkd_relearn_live_rss(l2), c->s.store.site.rss, map_bytes(c));
    assert_int_equal(trkd_relearn_set_map(l2, NULL, off), TRK_OK);
    assert_int_equal(trkd_relearn_generation(l2), 1);
    assert_memory_equal(trkd_relearn_live_rss(l2), trkd_relearn_live_rss(c->l), map_bytes(c));
    /* The previous map (the base) stays one rollback away. */
    assert_int_equal(trkd_relearn_rollback(l2), TRK_OK);
    assert_memory_equal(trkd_relearn_live_rss(l2), c->s.store.site.rss, map_bytes(c));
    trkd_relearn_destroy(l2);
    free(off);
}

/* A file learned from another base is TRK_E_STATE with a message that says so. */
static void test_other_base(void **state)
{
    ctx_t *c = *state;
    trk_site_t edited = c->s.store.site;
    int16_t *rss = malloc(map_bytes(c));
    size_t k;
    assert_non_null(rss);
    assert_int_equal(trkd_learned_read(&c->s.store.site, BASE_CRC + 1, trkd_relearn_zones(c->l),
                                       trkd_relearn_n_zones(c->l), c->path, NULL, NULL, c->err,
                                       sizeof c->err),
                     TRK_E_STATE);
    assert_non_null(
        strstr(c->err, "learned from another site file (base CRC 0x12345678, this site 0x12345679)"));
    /* The same CRC unknown (a site compiled from JSON): the map itself tells. One cell's
     * value changed by 2 dB breaks the one-difference-per-(zone, AP) pattern. */
    memcpy(rss, c->s.store.site.rss, map_bytes(c));
    for (k = 0; rss[k] == TRK_RSS_NONE; k++)
        ;
    rss[k] = (int16_t)(rss[k] + 200);
    edited.rss = rss;
    assert_int_equal(trkd_learned_read(&edited, 0, trkd_relearn_zones(c->l), trkd_relearn_n_zones(c->l),
                                       c->path, NULL, NULL, c->err, sizeof c->err),
                     TRK_E_STATE);
    assert_non_null(strstr(c->err, "learned from another map than this site's (cell "));
    assert_non_null(strstr(c->err, c->path));
    /* Other zones (a 100 m square: one zone) do not fit either. */
    {
        uint16_t *one = calloc(c->s.store.site.n_cells, sizeof *one);
        assert_non_null(one);
        assert_int_equal(
            trkd_learned_read(&c->s.store.site, BASE_CRC, one, 1, c->path, NULL, NULL, c->err, sizeof c->err),
            TRK_E_STATE);
        free(one);
    }
    free(rss);
}

/* Missing, damaged and plain (compiled, not learned) files. */
static void test_bad_files(void **state)
{
    ctx_t *c = *state;
    char p[160];
    unsigned char *buf;
    long n;
    FILE *f;
    snprintf(p, sizeof p, "%s/none.site", c->dir);
    assert_int_equal(
        trkd_learned_read(&c->s.store.site, BASE_CRC, NULL, 0, p, NULL, NULL, c->err, sizeof c->err),
        TRK_E_NOTFOUND);
    assert_non_null(strstr(c->err, "no learned map yet"));
    /* A copy with one byte changed: the CRC no longer matches. */
    f = fopen(c->path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    buf = malloc((size_t)n);
    assert_non_null(buf);
    assert_int_equal(fread(buf, 1, (size_t)n, f), (size_t)n);
    fclose(f);
    buf[n / 2] ^= 0x40;
    snprintf(p, sizeof p, "%s/damaged.site", c->dir);
    f = fopen(p, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(buf, 1, (size_t)n, f), (size_t)n);
    fclose(f);
    assert_int_equal(trkd_learned_read(&c->s.store.site, BASE_CRC, trkd_relearn_zones(c->l),
                                       trkd_relearn_n_zones(c->l), p, NULL, NULL, c->err, sizeof c->err),
                     TRK_E_CHECKSUM);
    assert_non_null(strstr(c->err, "damaged learned site file (checksum mismatch)"));
    /* Cut short. */
    f = fopen(p, "wb");
    assert_non_null(f);
    buf[n / 2] ^= 0x40;
    assert_int_equal(fwrite(buf, 1, 100, f), 100);
    fclose(f);
    assert_int_not_equal(
        trkd_learned_read(&c->s.store.site, BASE_CRC, NULL, 0, p, NULL, NULL, c->err, sizeof c->err), TRK_OK);
    assert_non_null(strstr(c->err, "damaged learned site file"));
    unlink(p);
    free(buf);
    assert_int_equal(trkd_learned_read(NULL, 0, NULL, 0, c->path, NULL, NULL, c->err, sizeof c->err),
                     TRK_E_ARG);
}

/* A new base (a node-to-node correction) under the learned offsets: live = new base +
 * offsets; argument errors. */
static void test_rebase(void **state)
{
    ctx_t *c = *state;
    size_t np = n_pairs(c), len = map_bytes(c) / sizeof(int16_t), k;
    int16_t *base = malloc(map_bytes(c));
    const int16_t *before = c->s.store.site.rss;
    float *off = calloc(np, sizeof *off);
    trkd_relearn_opts_t o;
    trkd_relearn_t *l2 = NULL;
    assert_non_null(base);
    assert_non_null(off);
    memcpy(off, trkd_relearn_live_offsets(c->l), np * sizeof *off);
    for (k = 0; k < len; k++)
        base[k] = before[k] == TRK_RSS_NONE ? TRK_RSS_NONE : (int16_t)(before[k] + 100);
    opts(&o, NULL);
    assert_int_equal(trkd_relearn_create(&o, &c->s.store.site, &l2), TRK_OK);
    assert_int_equal(trkd_relearn_set_map(l2, NULL, off), TRK_OK);
    assert_int_equal(trkd_relearn_set_map(l2, base, NULL), TRK_OK);
    assert_int_equal(trkd_relearn_generation(l2), 2);
    for (k = 0; k < len; k++) {
        int16_t learned = trkd_relearn_live_rss(c->l)[k];
        if (before[k] == TRK_RSS_NONE)
            assert_int_equal(trkd_relearn_live_rss(l2)[k], TRK_RSS_NONE);
        else
            assert_int_equal(trkd_relearn_live_rss(l2)[k], learned + 100);
    }
    assert_memory_equal(trkd_relearn_live_offsets(l2), off, np * sizeof *off);
    assert_int_equal(trkd_relearn_set_map(l2, NULL, NULL), TRK_E_ARG);
    off[0] = NAN;
    assert_int_equal(trkd_relearn_set_map(l2, NULL, off), TRK_E_ARG);
    assert_int_equal(trkd_relearn_set_map(NULL, base, NULL), TRK_E_ARG);
    trkd_relearn_destroy(l2);
    free(base);
    free(off);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_roundtrip),
        cmocka_unit_test(test_other_base),
        cmocka_unit_test(test_bad_files),
        cmocka_unit_test(test_rebase),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
