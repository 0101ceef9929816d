/* The vector cost kernels (libtrack/src/tracker/sse_simd.h: the plain one and, on SSE2, the
 * packed one of the update's candidates) equal the scalar four-partial-sum loop bit for bit:
 * random rows with TRK_RSS_NONE entries, every pair count 0..64, floors and clips on and off,
 * non-integer measured values. Built against the tracker's internal header. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "tracker_int.h"

/* The scalar reference: the loop trk_prv_sse_clip_c runs without vectors. */
static float ref_sse(const trk_site_t *site, uint32_t c, const trk_prv_pair_t *p, uint32_t n, float missing_c,
                     float floor_c, float clip2)
{
    const int16_t *row = site->rss + (size_t)c * site->n_aps;
    float s0 = 0.0f, s1 = 0.0f, s2 = 0.0f, s3 = 0.0f;
    uint32_t i = 0;
    for (; i + 4u <= n; i += 4u) {
        s0 += trk_prv_sq_clip(row, &p[i], missing_c, floor_c, clip2);
        s1 += trk_prv_sq_clip(row, &p[i + 1u], missing_c, floor_c, clip2);
        s2 += trk_prv_sq_clip(row, &p[i + 2u], missing_c, floor_c, clip2);
        s3 += trk_prv_sq_clip(row, &p[i + 3u], missing_c, floor_c, clip2);
    }
    for (; i < n; i++) {
        s0 += trk_prv_sq_clip(row, &p[i], missing_c, floor_c, clip2);
    }
    return (s0 + s1) + (s2 + s3);
}

static uint32_t g_rng = 1u;

static uint32_t rnd(void)
{
    g_rng = g_rng * 1664525u + 1013904223u;
    return g_rng >> 8;
}

static void test_simd_equals_scalar(void **state)
{
    enum { N_CELLS = 16, N_APS = 70 };
    static int16_t rss[N_CELLS * N_APS];
    static const float floors[3] = {-INFINITY, -9000.0f, -6500.0f};
    static const float clips[3] = {INFINITY, 1.0e6f, 17640.0f};
    trk_site_t site;
    trk_prv_pair_t p[64];
    uint32_t c, n, i, f, k, checked = 0;
    (void)state;
    memset(&site, 0, sizeof(site));
    for (i = 0; i < N_CELLS * N_APS; i++) {
        rss[i] = (rnd() % 7u == 0u) ? (int16_t)TRK_RSS_NONE : (int16_t)(-3000 - (int)(rnd() % 7000u));
    }
    site.rss = rss;
    site.n_aps = N_APS;
    site.n_cells = N_CELLS;
    for (c = 0; c < N_CELLS; c++) {
        for (n = 0; n <= 64; n++) {
            for (i = 0; i < n; i++) {
                p[i].ap = (uint16_t)(rnd() % N_APS);
                p[i].tag = (uint16_t)(i % 3u);
                p[i].m_c = -3000.0f - (float)(rnd() % 700000u) / 100.0f;
            }
            for (f = 0; f < 3; f++) {
                for (k = 0; k < 3; k++) {
                    float a = trk_prv_sse_clip_c(&site, c, p, n, -10000.0f, floors[f], clips[k]);
                    float b = ref_sse(&site, c, p, n, -10000.0f, floors[f], clips[k]);
                    assert_memory_equal(&a, &b, sizeof(float));
#if TRK_PRV_PACK
                    {
                        /* the packed kernel of the update's candidate loop */
                        trk_prv_pack_t pk;
                        float d;
                        trk_prv_pack(p, n, &pk);
                        d = trk_prv_sse_pack(site.rss + (size_t)c * N_APS, &pk, -10000.0f, floors[f],
                                             clips[k]);
                        assert_memory_equal(&d, &b, sizeof(float));
                    }
#endif
                    checked++;
                }
            }
        }
    }
    assert_true(checked == N_CELLS * 65u * 9u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_simd_equals_scalar),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
