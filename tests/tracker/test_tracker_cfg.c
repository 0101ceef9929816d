/* trk_tracker_cfg_check() field by field (each out-of-range setting is TRK_E_ARG, each
 * compile-time maximum exceeded TRK_E_RANGE), and the argument checks of the tracker entry
 * points that take a configuration or a buffer. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "synth_site.h"
#include "trk/tracker.h"

#define BAD(field, value, want)                                                                              \
    do {                                                                                                     \
        trk_tracker_cfg_t c = def;                                                                           \
        c.field = value;                                                                                     \
        if (trk_tracker_cfg_check(&c) != (want)) {                                                           \
            fail_msg("%s = %s: %d", #field, #value, (int)trk_tracker_cfg_check(&c));                         \
        }                                                                                                    \
        assert_int_equal(trk_tracker_mem_size(&c, &sz), want);                                               \
    } while (0)

static void test_cfg_fields(void **state)
{
    trk_tracker_cfg_t def;
    size_t sz;
    (void)state;
    trk_tracker_cfg_default(&def);
    assert_int_equal(trk_tracker_cfg_check(&def), TRK_OK);
    assert_int_equal(trk_tracker_cfg_check(NULL), TRK_E_ARG);
    assert_int_equal(trk_tracker_mem_size(NULL, &sz), TRK_E_ARG);
    assert_int_equal(trk_tracker_mem_size(&def, NULL), TRK_E_ARG);
    BAD(max_paths, 0, TRK_E_ARG);
    BAD(soft_rt, 2, TRK_E_ARG);
    BAD(soft_smoothed, 2, TRK_E_ARG);
    BAD(rss_sigma_auto, 2, TRK_E_ARG);
    BAD(rss_norm, TRK_RSS_NORM_SUM + 1, TRK_E_ARG);
    BAD(start_spacing_m, 0.0f, TRK_E_ARG);
    BAD(start_spacing_m, INFINITY, TRK_E_ARG);
    BAD(restart_gap_s, -1.0f, TRK_E_ARG);
    BAD(restart_gap_s, NAN, TRK_E_ARG);
    BAD(gate_mse_db2, -1.0f, TRK_E_ARG);
    BAD(gate_mse_db2, INFINITY, TRK_E_ARG);
    BAD(missing_rss_dbm, NAN, TRK_E_ARG);
    BAD(rss_sigma_db, 0.0f, TRK_E_ARG);
    BAD(rss_sigma_db, INFINITY, TRK_E_ARG);
    BAD(rss_clip_sigma, -0.5f, TRK_E_ARG);
    BAD(rss_clip_sigma, NAN, TRK_E_ARG);
    BAD(motion_sigma_m, -0.1f, TRK_E_ARG);
    BAD(motion_sigma_m, INFINITY, TRK_E_ARG);
    BAD(motion_persistence, -0.1f, TRK_E_ARG);
    BAD(motion_persistence, 1.1f, TRK_E_ARG);
    BAD(motion_persistence, NAN, TRK_E_ARG);
    BAD(rss_min_dbm, NAN, TRK_E_ARG);
    BAD(rss_max_dbm, INFINITY, TRK_E_ARG);
    BAD(rss_min_dbm, def.rss_max_dbm, TRK_E_ARG);
    BAD(rss_floor_dbm, NAN, TRK_E_ARG);
    BAD(rss_span_db, -1.0f, TRK_E_ARG);
    BAD(rss_span_db, INFINITY, TRK_E_ARG);
    BAD(max_paths, TRK_TRACKER_MAX_PATHS + 1, TRK_E_RANGE);
    BAD(lag, TRK_TRACKER_MAX_LAG + 1, TRK_E_RANGE);
    BAD(start_levels, TRK_TRACKER_MAX_START_LEVELS + 1, TRK_E_RANGE);
    /* The boundaries themselves are valid. */
    BAD(motion_persistence, 1.0f, TRK_OK);
    BAD(rss_span_db, 0.0f, TRK_OK);
    BAD(max_paths, TRK_TRACKER_MAX_PATHS, TRK_OK);
    BAD(lag, TRK_TRACKER_MAX_LAG, TRK_OK);
}

static void test_entry_points(void **state)
{
    synth_site_t s;
    trk_tracker_cfg_t cfg;
    trk_tracker_t *t;
    trk_meas_t m;
    trk_position_t pos[4];
    uint32_t cells[8], n;
    size_t sz;
    char *raw, *buf;
    trk_site_t empty;
    (void)state;
    assert_int_equal(synth_build_test_site(&s), 0);
    trk_tracker_cfg_default(&cfg);
    assert_int_equal(trk_tracker_mem_size(&cfg, &sz), TRK_OK);
    raw = malloc(sz + 2 * TRK_ALIGN);
    assert_non_null(raw);
    buf = raw + (TRK_ALIGN - (uintptr_t)raw % TRK_ALIGN) % TRK_ALIGN;
    memset(&empty, 0, sizeof(empty));
    assert_int_equal(trk_tracker_init(NULL, sz, &cfg, &s.site, &t), TRK_E_ARG);
    assert_int_equal(trk_tracker_init(buf, sz, &cfg, NULL, &t), TRK_E_ARG);
    assert_int_equal(trk_tracker_init(buf, sz, &cfg, &s.site, NULL), TRK_E_ARG);
    assert_int_equal(trk_tracker_init(buf + 1, sz, &cfg, &s.site, &t), TRK_E_ARG);
    assert_int_equal(trk_tracker_init(buf, sz, &cfg, &empty, &t), TRK_E_ARG);
    /* The exact size for this site: at most the any-site size, and one byte less is short. */
    {
        size_t exact = 0;
        assert_int_equal(trk_tracker_mem_size_site(NULL, &s.site, &exact), TRK_E_ARG);
        assert_int_equal(trk_tracker_mem_size_site(&cfg, NULL, &exact), TRK_E_ARG);
        assert_int_equal(trk_tracker_mem_size_site(&cfg, &s.site, NULL), TRK_E_ARG);
        assert_int_equal(trk_tracker_mem_size_site(&cfg, &s.site, &exact), TRK_OK);
        assert_true(exact > 0 && exact <= sz);
        assert_int_equal(trk_tracker_init(buf, exact - 1, &cfg, &s.site, &t), TRK_E_NOMEM);
        assert_int_equal(trk_tracker_init(buf, exact, &cfg, &s.site, &t), TRK_OK);
        cfg.max_paths = 0;
        assert_int_equal(trk_tracker_mem_size_site(&cfg, &s.site, &exact), TRK_E_ARG);
        trk_tracker_cfg_default(&cfg);
        cfg.lag = TRK_TRACKER_MAX_LAG + 1;
        assert_int_equal(trk_tracker_mem_size_site(&cfg, &s.site, &exact), TRK_E_RANGE);
    }
    assert_int_equal(trk_tracker_init(buf, sz, &cfg, &s.site, &t), TRK_E_RANGE);
    trk_tracker_cfg_default(&cfg);
    assert_int_equal(trk_tracker_init(buf, sz, &cfg, &s.site, &t), TRK_OK);
    /* A tracker that never started flushes nothing, into any array. */
    assert_int_equal(trk_tracker_flush(NULL, pos, 4, &n), TRK_E_ARG);
    assert_int_equal(trk_tracker_flush(t, pos, 4, NULL), TRK_E_ARG);
    assert_int_equal(trk_tracker_flush(t, NULL, 4, &n), TRK_E_ARG);
    assert_int_equal(trk_tracker_flush(t, NULL, 0, &n), TRK_OK);
    assert_int_equal(n, 0);
    trk_tracker_reset(NULL); /* no-op */
    trk_meas_clear(&m, 1, 0.0);
    assert_int_equal(trk_tracker_start_cells(NULL, &cfg, &m, cells, 8, &n), TRK_E_ARG);
    assert_int_equal(trk_tracker_start_cells(&s.site, &cfg, NULL, cells, 8, &n), TRK_E_ARG);
    assert_int_equal(trk_tracker_start_cells(&s.site, &cfg, &m, NULL, 8, &n), TRK_E_ARG);
    assert_int_equal(trk_tracker_start_cells(&s.site, &cfg, &m, cells, 8, NULL), TRK_E_ARG);
    assert_int_equal(trk_tracker_start_cells(&empty, &cfg, &m, cells, 8, &n), TRK_E_ARG);
    cfg.max_paths = 0;
    assert_int_equal(trk_tracker_start_cells(&s.site, &cfg, &m, cells, 8, &n), TRK_E_ARG);
    /* A measurement with more tags than the maximum is refused before any reading. */
    trk_tracker_cfg_default(&cfg);
    m.n_tags = TRK_MAX_TAGS + 1;
    assert_int_not_equal(trk_tracker_start_cells(&s.site, &cfg, &m, cells, 8, &n), TRK_OK);
    m.n_tags = 0;
    /* A configuration over a maximum is an argument error here (documented). */
    cfg.max_paths = TRK_TRACKER_MAX_PATHS + 1;
    assert_int_equal(trk_tracker_start_cells(&s.site, &cfg, &m, cells, 8, &n), TRK_E_ARG);
    trk_tracker_cfg_default(&cfg);
    /* No reading at all: no start. */
    assert_int_equal(trk_tracker_start_cells(&s.site, &cfg, &m, cells, 8, &n), TRK_E_EMPTY);
    free(raw);
    synth_free(&s);
}

/* A walk through the synthetic site's cells with the non-default settings (sqrt
 * normalisation, a receiver floor, the adaptive sigma without clipping, soft outputs): every
 * update has an RT position on a site cell, nothing is clipped, and the smoothed positions
 * come out lag updates later; a site without a step time takes one step per update. */
static void test_run_variants(void **state)
{
    synth_site_t s;
    trk_tracker_cfg_t cfg;
    trk_tracker_t *t;
    trk_scratch_t *sc;
    trk_update_out_t out;
    trk_position_t sm[16];
    char *raw, *buf, *sraw, *sbuf;
    size_t sz, ssz;
    uint32_t c, a, got = 0, n;
    int variant;
    (void)state;
    assert_int_equal(synth_build_test_site(&s), 0);
    for (variant = 0; variant < 2; variant++) {
        trk_tracker_cfg_default(&cfg);
        cfg.rss_norm = TRK_RSS_NORM_SQRT;
        cfg.rss_floor_dbm = -95.0f;
        cfg.rss_sigma_auto = 1;
        cfg.rss_clip_sigma = 0.0f;
        cfg.soft_rt = 1;
        cfg.soft_smoothed = 1;
        cfg.lag = 3;
        if (variant == 1) {
            s.site.dt_s = 0.0f; /* no step time: one reach step per update */
        }
        assert_int_equal(trk_tracker_mem_size(&cfg, &sz), TRK_OK);
        assert_int_equal(trk_scratch_size(&s.site, &ssz), TRK_OK);
        raw = malloc(sz + 2 * TRK_ALIGN);
        sraw = malloc(ssz + 2 * TRK_ALIGN);
        assert_non_null(raw);
        assert_non_null(sraw);
        buf = raw + (TRK_ALIGN - (uintptr_t)raw % TRK_ALIGN) % TRK_ALIGN;
        sbuf = sraw + (TRK_ALIGN - (uintptr_t)sraw % TRK_ALIGN) % TRK_ALIGN;
        assert_int_equal(trk_tracker_init(buf, sz, &cfg, &s.site, &t), TRK_OK);
        assert_int_equal(trk_scratch_init(sbuf, ssz, &s.site, &sc), TRK_OK);
        memset(&out, 0, sizeof(out));
        out.smoothed = NULL;
        out.smoothed_cap = 4;
        {
            trk_meas_t m;
            trk_meas_clear(&m, 1, 0.0);
            assert_int_equal(trk_tracker_update(t, sc, &m, 1.0, &out), TRK_E_ARG);
        }
        out.smoothed = sm;
        out.smoothed_cap = 16;
        for (c = 0; c < s.site.n_cells && c < 20; c++) {
            trk_meas_t m;
            trk_meas_clear(&m, 1, (double)c);
            for (a = 0; a < s.site.n_aps; a++) {
                int16_t v = s.site.rss[(size_t)c * s.site.n_aps + a];
                if (v != TRK_RSS_NONE) {
                    assert_int_equal(trk_meas_add(&m, 0, 1, s.site.aps[a].id, (float)v / 100.0f), TRK_OK);
                }
            }
            assert_int_equal(trk_tracker_update(t, sc, &m, c ? 1.0 : 0.0, &out), TRK_OK);
            assert_int_equal(out.has_rt, 1);
            assert_true(out.rt.cell < s.site.n_cells);
            assert_int_equal(out.n_clipped, 0);
            got += out.n_smoothed;
        }
        assert_int_equal(got, c - cfg.lag);
        assert_int_equal(trk_tracker_flush(t, sm, 16, &n), TRK_OK);
        assert_int_equal(n, cfg.lag);
        got = 0;
        free(sraw);
        free(raw);
    }
    synth_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cfg_fields),
        cmocka_unit_test(test_entry_points),
        cmocka_unit_test(test_run_variants),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
