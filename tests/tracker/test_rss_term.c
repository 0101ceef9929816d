/* The RSS term's kernels (libtrack/src/tracker/rss_term.h): the per-reading kernel gives the
 * term's definition (min(|m - max(ref, floor)|, clip)^2 summed, ref the map value or
 * missing_rss), and on SSE2 the packed eight-reading kernel gives exactly the per-reading sum,
 * over random rows with TRK_RSS_NONE entries, 1..4 tags, every group fill, floors and clips on
 * and off, values at the ends of the int16 range, and sums past 32 bits. Built against the tracker's internal header. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "tracker_int.h"

enum { N_CELLS = 24, MAX_APS = 64 };

static uint32_t g_rng = 1u;

static uint32_t prv_rnd(void)
{
    g_rng = g_rng * 1664525u + 1013904223u;
    return g_rng >> 8;
}

/* The definition, in doubles from the unrounded inputs (the values are whole centi-dB here). */
static double prv_definition(const int16_t *row, const trk_prv_pair_t *p, uint32_t n, double miss,
                             double floor, double clip)
{
    double s = 0.0;
    uint32_t i;
    for (i = 0; i < n; i++) {
        double ref = row[p[i].ap] == TRK_RSS_NONE ? miss : (double)row[p[i].ap];
        double d = fabs(p[i].m_c - (ref > floor ? ref : floor));
        d = d < clip ? d : clip;
        s += d * d;
    }
    return s;
}

/* n readings over n_tags tags on distinct APs of a row of n_aps (unique (tag, AP) pairs). */
static uint32_t prv_readings(trk_prv_pair_t *p, uint32_t n_tags, uint32_t n_aps, uint32_t per_tag,
                             int extreme)
{
    uint32_t t, i, n = 0;
    for (t = 0; t < n_tags; t++) {
        uint32_t first = prv_rnd() % n_aps;
        for (i = 0; i < per_tag && i < n_aps; i++) {
            p[n].ap = (uint16_t)((first + i * 7u) % n_aps);
            p[n].tag = (uint16_t)t;
            p[n].m_c = extreme && (prv_rnd() & 1u) ? 32767.0f : -3000.0f - (float)(prv_rnd() % 7000u);
            n++;
        }
    }
    return n;
}

static void prv_site(trk_site_t *site, int16_t *rss, uint32_t n_aps, int extreme)
{
    uint32_t i;
    memset(site, 0, sizeof(*site));
    for (i = 0; i < N_CELLS * n_aps; i++) {
        uint32_t u = prv_rnd();
        rss[i] = (u % 7u == 0u)              ? (int16_t)TRK_RSS_NONE
                 : extreme && (u % 5u == 0u) ? (int16_t)-32767
                                             : (int16_t)(-3000 - (int)(prv_rnd() % 7000u));
    }
    site->rss = rss;
    site->n_aps = n_aps;
    site->n_cells = N_CELLS;
}

static void test_pairs_kernel_is_the_definition(void **state)
{
    static int16_t rss[N_CELLS * MAX_APS];
    static const float floors[3] = {-10000.0f, -90.0f, -65.0f}; /* dBm; -10000: no floor */
    static const float clips[3] = {0.0f, 1.0f, 3.0f};           /* sigmas of 14 dB; 0: none */
    trk_tracker_cfg_t cfg;
    trk_site_t site;
    trk_prv_pair_t p[TRK_PRV_MAX_PAIRS];
    trk_prv_query_t q;
    uint32_t f, k, c, checked = 0;
    (void)state;
    trk_tracker_cfg_default(&cfg);
    prv_site(&site, rss, 40, 0);
    for (f = 0; f < 3; f++) {
        for (k = 0; k < 3; k++) {
            uint32_t n = prv_readings(p, 1u + (f + k) % 4u, 40, 3u + 4u * k, 0);
            cfg.rss_floor_dbm = floors[f];
            cfg.rss_clip_sigma = clips[k];
            trk_prv_query_build(&cfg, 14.0f, p, n, &q);
            for (c = 0; c < N_CELLS; c++) {
                double want = prv_definition(site.rss + (size_t)c * site.n_aps, p, n, -10000.0,
                                             floors[f] > -1000.0f ? floors[f] * 100.0 : -1e9,
                                             clips[k] > 0.0f ? clips[k] * 1400.0 : 1e9);
                assert_true(trk_prv_term_pairs(site.rss + (size_t)c * site.n_aps, q.ap, q.m, q.np, &q.k) ==
                            (int64_t)want);
                assert_true(trk_prv_term_cell(&site, c, &q) == (float)want);
                checked++;
            }
        }
    }
    assert_int_equal(checked, 9 * N_CELLS);
}

static void test_rounding_and_limits(void **state)
{
    (void)state;
    assert_int_equal(trk_prv_round_c(-6543.49f), -6543);
    assert_int_equal(trk_prv_round_c(-6543.5f), -6544);
    assert_int_equal(trk_prv_round_c(12.5f), 13);
    assert_int_equal(trk_prv_round_c(1e9f), 32767);
    assert_int_equal(trk_prv_round_c(-1e9f), -32767);
}

#if TRK_PRV_PACKED
static void test_packed_equals_pairs(void **state)
{
    static int16_t rss[N_CELLS * MAX_APS];
    static const uint32_t n_aps[5] = {3, 8, 20, 57, 64};
    static const float floors[2] = {-10000.0f, -70.0f};
    static const float clips[3] = {0.0f, 3.0f, 1000.0f}; /* 1000 sigmas: clip at the int16 end */
    trk_tracker_cfg_t cfg;
    trk_site_t site;
    trk_prv_pair_t p[TRK_PRV_MAX_PAIRS];
    trk_prv_query_t q;
    uint32_t a, f, k, x, c, per, runs = 0, wide = 0, checked = 0;
    (void)state;
    trk_tracker_cfg_default(&cfg);
    for (a = 0; a < 5; a++) {
        for (x = 0; x < 2; x++) {
            prv_site(&site, rss, n_aps[a], (int)x);
            for (f = 0; f < 2; f++) {
                for (k = 0; k < 3; k++) {
                    for (per = 1; per <= n_aps[a]; per += 1u + per / 3u) {
                        uint32_t n = prv_readings(p, 1u + (a + k + per) % 4u, n_aps[a], per, (int)x);
                        cfg.rss_floor_dbm = floors[f];
                        cfg.rss_clip_sigma = clips[k];
                        trk_prv_query_build(&cfg, 14.0f, p, n, &q);
                        assert_int_equal(q.n_groups, (n + 7u) / 8u);
                        runs++;
                        wide += q.wide;
                        for (c = 0; c < N_CELLS; c++) {
                            const int16_t *row = site.rss + (size_t)c * site.n_aps;
                            int64_t want = trk_prv_term_pairs(row, q.ap, q.m, q.np, &q.k);
                            assert_true(trk_prv_term_packed(row, &q) == want);
                            assert_true(trk_prv_term_cell(&site, c, &q) == (float)want);
                            checked++;
                        }
                    }
                }
            }
        }
    }
    assert_true(wide > 0 && wide < runs);
    assert_int_equal(checked, runs * N_CELLS);
}

/* The hook's shifted values go into the lanes by trk_prv_pack_values(): the same integers as
 * trk_prv_round_c() one by one, halves, large values and the padding included. */
static void test_pack_values_rounds_as_scalar(void **state)
{
    static const float edge[8] = {-6543.5f, -6543.49f, 0.5f, -0.5f, 1e9f, -1e9f, 32767.4f, -32766.6f};
    trk_prv_pair_t p[TRK_PRV_MAX_PAIRS + 8];
    __m128i gm[TRK_PRV_MAX_PAIRS / 8u + 1u];
    int16_t lanes[TRK_PRV_MAX_PAIRS + 8];
    uint32_t i, n = 40, checked = 0;
    (void)state;
    memset(p, 0, sizeof(p));
    for (i = 0; i < n; i++) {
        p[i].m_c = i < 8 ? edge[i] : -3000.0f - (float)(prv_rnd() % 700000u) / 100.0f;
    }
    trk_prv_pack_values(p, n, gm);
    memcpy(lanes, gm, n * sizeof(lanes[0]));
    for (i = 0; i < n; i++) {
        assert_int_equal(lanes[i], trk_prv_round_c(p[i].m_c));
        checked++;
    }
    assert_int_equal(checked, n);
}
#endif

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pairs_kernel_is_the_definition),
        cmocka_unit_test(test_rounding_and_limits),
#if TRK_PRV_PACKED
        cmocka_unit_test(test_packed_equals_pairs),
        cmocka_unit_test(test_pack_values_rounds_as_scalar),
#endif
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
