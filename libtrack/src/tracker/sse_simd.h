/* The vector half of the tracker's hottest loop (included by tracker_int.h only): the
 * truncated squared differences of groups of four pairs at one radio-map row, each group's
 * four terms in the four lanes of one vector. Lane j therefore holds exactly the scalar
 * partial sum s_j of trk_prv_sse_clip_c (pairs j, j + 4, ... added in order), computed with
 * the same IEEE single operations, so the sum is bit-identical with or without vectors.
 *
 * SSE2 is part of every x86-64; NEON is used on aarch64 only (32-bit ARMv7 NEON flushes
 * denormals, which would break bit-identity in principle, so armhf keeps the scalar loop).
 * TRK_NO_SIMD forces the scalar loop everywhere (the tests build both and compare). */
#ifndef TRK_TRACKER_SSE_SIMD_H
#define TRK_TRACKER_SSE_SIMD_H

#if !defined(TRK_NO_SIMD) && (defined(__SSE2__) || defined(__aarch64__))
#define TRK_PRV_SIMD 1
#else
#define TRK_PRV_SIMD 0
#endif

#if TRK_PRV_SIMD && defined(__SSE2__)
#include <emmintrin.h>

/* lane[j] = sum over groups g of min((m - max(ref, floor))^2, clip2) for pair 4g + j, n4 a
 * multiple of 4; ref is the map value, missing_c where it is TRK_RSS_NONE. */
static inline void trk_prv_sse4(const int16_t *row, const trk_prv_pair_t *p, uint32_t n4,
                                float missing_c, float floor_c, float clip2, float *lane)
{
    const __m128 vmiss = _mm_set1_ps(missing_c), vfloor = _mm_set1_ps(floor_c);
    const __m128 vclip = _mm_set1_ps(clip2);
    const __m128i vnone = _mm_set1_epi32(TRK_RSS_NONE);
    __m128 acc = _mm_setzero_ps();
    uint32_t i;
    for (i = 0; i < n4; i += 4u, p += 4) {
        /* two pairs per 16 bytes: the measured values are the even words */
        __m128 lo = _mm_loadu_ps(&p[0].m_c), hi = _mm_loadu_ps(&p[2].m_c);
        __m128 m = _mm_shuffle_ps(lo, hi, _MM_SHUFFLE(2, 0, 2, 0));
        __m128i r = _mm_setr_epi32(row[p[0].ap], row[p[1].ap], row[p[2].ap], row[p[3].ap]);
        __m128 none = _mm_castsi128_ps(_mm_cmpeq_epi32(r, vnone));
        __m128 ref = _mm_or_ps(_mm_and_ps(none, vmiss), _mm_andnot_ps(none, _mm_cvtepi32_ps(r)));
        __m128 d;
        ref = _mm_max_ps(ref, vfloor);  /* ref > floor ? ref : floor */
        d = _mm_sub_ps(m, ref);
        acc = _mm_add_ps(acc, _mm_min_ps(_mm_mul_ps(d, d), vclip));  /* d2 < clip2 ? d2 : clip2 */
    }
    _mm_storeu_ps(lane, acc);
}
#elif TRK_PRV_SIMD
#include <arm_neon.h>

static inline void trk_prv_sse4(const int16_t *row, const trk_prv_pair_t *p, uint32_t n4,
                                float missing_c, float floor_c, float clip2, float *lane)
{
    const float32x4_t vmiss = vdupq_n_f32(missing_c), vfloor = vdupq_n_f32(floor_c);
    const float32x4_t vclip = vdupq_n_f32(clip2);
    const int32x4_t vnone = vdupq_n_s32(TRK_RSS_NONE);
    float32x4_t acc = vdupq_n_f32(0.0f);
    uint32_t i;
    for (i = 0; i < n4; i += 4u, p += 4) {
        /* de-interleaves (m_c, ap|tag) words: val[0] holds the four measured values */
        float32x4x2_t pr = vld2q_f32(&p[0].m_c);
        int32_t rv[4];
        int32x4_t r;
        uint32x4_t none;
        float32x4_t ref, d, d2;
        rv[0] = row[p[0].ap];
        rv[1] = row[p[1].ap];
        rv[2] = row[p[2].ap];
        rv[3] = row[p[3].ap];
        r = vld1q_s32(rv);
        none = vceqq_s32(r, vnone);
        ref = vbslq_f32(none, vmiss, vcvtq_f32_s32(r));
        /* explicit selects, not vmaxq/vminq: identical to the scalar ternaries for every input */
        ref = vbslq_f32(vcgtq_f32(ref, vfloor), ref, vfloor);
        d = vsubq_f32(pr.val[0], ref);
        d2 = vmulq_f32(d, d);
        acc = vaddq_f32(acc, vbslq_f32(vcltq_f32(d2, vclip), d2, vclip));
    }
    vst1q_f32(lane, acc);
}
#endif

#endif /* TRK_TRACKER_SSE_SIMD_H */
