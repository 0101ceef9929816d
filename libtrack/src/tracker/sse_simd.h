/* The vector half of the tracker's hottest loop (included by tracker_int.h only): the
 * truncated squared differences of groups of four pairs at one radio-map row, each group's
 * four terms in the four lanes of one vector. Lane j therefore holds exactly the scalar
 * partial sum s_j of trk_prv_sse_clip_c (pairs j, j + 4, ... added in order), computed with
 * the same IEEE single operations, so the sum is bit-identical with or without vectors.
 *
 * SSE2 is part of every x86-64 (AVX2 gathers with -DTRK_AVX2 when the CPU has them); NEON is
 * used on aarch64 only (32-bit ARMv7 NEON flushes denormals, which would break bit-identity
 * in principle, so armhf keeps the scalar loop). TRK_NO_SIMD forces the scalar loop
 * everywhere; tests/tracker/test_sse_simd.c compares the vector sum with the scalar loop. */
#ifndef TRK_TRACKER_SSE_SIMD_H
#define TRK_TRACKER_SSE_SIMD_H

#if !defined(TRK_NO_SIMD) && (defined(__SSE2__) || defined(__aarch64__))
#define TRK_PRV_SIMD 1
#else
#define TRK_PRV_SIMD 0
#endif
/* AVX2 gathers, chosen at run time, only with -DTRK_AVX2 (GCC / clang on x86-64): 9 % fewer
 * instructions per update but 6 % slower in wall time on the build machine (a virtualised
 * Xeon; docs/tracker.md), so they are not the default. */
#if TRK_PRV_SIMD && defined(__x86_64__) && defined(__GNUC__) && defined(TRK_AVX2)
#define TRK_PRV_AVX2 1
#include <immintrin.h>
#else
#define TRK_PRV_AVX2 0
#endif

/* The packed kernel trk_prv_sse_pack() for the candidates of an update: SSE2 builds without
 * the AVX2 option (which has its own gathers). */
#if TRK_PRV_SIMD && defined(__SSE2__) && !TRK_PRV_AVX2
#define TRK_PRV_PACK 1
#else
#define TRK_PRV_PACK 0
#endif

#if TRK_PRV_SIMD && defined(__SSE2__)
#include <emmintrin.h>

/* The four terms of a group of four pairs (measured values m, row values r already loaded):
 * trk_prv_sq_clip() lane by lane. */
static inline __m128 trk_prv_sse_terms(__m128 m, __m128i r, __m128 vmiss, __m128 vfloor, __m128 vclip)
{
    const __m128i vnone = _mm_set1_epi32(TRK_RSS_NONE);
    __m128 none = _mm_castsi128_ps(_mm_cmpeq_epi32(r, vnone));
    __m128 ref = _mm_or_ps(_mm_and_ps(none, vmiss), _mm_andnot_ps(none, _mm_cvtepi32_ps(r)));
    __m128 d;
    ref = _mm_max_ps(ref, vfloor); /* ref > floor ? ref : floor */
    d = _mm_sub_ps(m, ref);
    return _mm_min_ps(_mm_mul_ps(d, d), vclip); /* d2 < clip2 ? d2 : clip2 */
}

/* One group of four pairs added to the lanes of acc. */
static inline __m128 trk_prv_sse_group(__m128 acc, __m128 m, __m128i r, __m128 vmiss, __m128 vfloor,
                                       __m128 vclip)
{
    return _mm_add_ps(acc, trk_prv_sse_terms(m, r, vmiss, vfloor, vclip));
}

/* The pairs of one update laid out for trk_prv_sse_pack(): the measured values in a row and
 * the AP indices padded with AP 0 to a multiple of four, so the map values of a group are
 * gathered with pinsrw and the last partial group needs no scalar loop. Built once per update
 * (trk_prv_pack()), used for every candidate cell. */
typedef struct trk_prv_pack {
    uint32_t n;
    float m_c[TRK_PRV_MAX_PAIRS + 4u];
    uint16_t ap[TRK_PRV_MAX_PAIRS + 4u];
} trk_prv_pack_t;

static inline void trk_prv_pack(const trk_prv_pair_t *p, uint32_t n, trk_prv_pack_t *k)
{
    uint32_t i;
    k->n = n;
    for (i = 0; i < n; i++) {
        k->m_c[i] = p[i].m_c;
        k->ap[i] = p[i].ap;
    }
    for (; i < ((n + 3u) & ~3u); i++) {
        k->m_c[i] = 0.0f;
        k->ap[i] = 0;
    }
}

/* Row values of the group of four pairs at ap, sign-extended into 32-bit lanes. */
static inline __m128i trk_prv_gather4(const int16_t *row, const uint16_t *ap)
{
    __m128i g = _mm_cvtsi32_si128((uint16_t)row[ap[0]]);
    g = _mm_insert_epi16(g, row[ap[1]], 1);
    g = _mm_insert_epi16(g, row[ap[2]], 2);
    g = _mm_insert_epi16(g, row[ap[3]], 3);
    return _mm_srai_epi32(_mm_unpacklo_epi16(g, g), 16);
}

/* trk_prv_sse_clip_c() on a packed pair list, bit for bit: the full groups of four go into
 * the four lanes in order, the last partial group's terms are computed four-wide too but
 * added one by one to lane 0 after them, as the scalar tail is, then (s0 + s1) + (s2 + s3),
 * all in registers. */
static inline float trk_prv_sse_pack(const int16_t *row, const trk_prv_pack_t *k, float missing_c,
                                     float floor_c, float clip2)
{
    const __m128 vmiss = _mm_set1_ps(missing_c), vfloor = _mm_set1_ps(floor_c);
    const __m128 vclip = _mm_set1_ps(clip2);
    uint32_t n = k->n, i;
    __m128 acc = _mm_setzero_ps(), hi;
    float s0;
    for (i = 0; i + 4u <= n; i += 4u) {
        acc = trk_prv_sse_group(acc, _mm_loadu_ps(&k->m_c[i]), trk_prv_gather4(row, &k->ap[i]), vmiss, vfloor,
                                vclip);
    }
    s0 = _mm_cvtss_f32(acc);
    if (i < n) {
        __m128 t = trk_prv_sse_terms(_mm_loadu_ps(&k->m_c[i]), trk_prv_gather4(row, &k->ap[i]), vmiss, vfloor,
                                     vclip);
        s0 += _mm_cvtss_f32(t);
        if (i + 1u < n) {
            s0 += _mm_cvtss_f32(_mm_shuffle_ps(t, t, _MM_SHUFFLE(1, 1, 1, 1)));
            if (i + 2u < n) {
                s0 += _mm_cvtss_f32(_mm_movehl_ps(t, t));
            }
        }
    }
    /* lanes 1..3: s1 + (s2 + s3) is not the order; (s0 + s1) + (s2 + s3) is */
    hi = _mm_movehl_ps(acc, acc); /* s2, s3 */
    return (s0 + _mm_cvtss_f32(_mm_shuffle_ps(acc, acc, _MM_SHUFFLE(1, 1, 1, 1)))) +
           (_mm_cvtss_f32(hi) + _mm_cvtss_f32(_mm_shuffle_ps(hi, hi, _MM_SHUFFLE(1, 1, 1, 1))));
}

#if TRK_PRV_AVX2
/* Lanes of four terms from four gathered 32-bit words (the int16 map value is the low half). */
__attribute__((target("avx2"))) static inline __m128i trk_prv_lo16(__m128i g)
{
    return _mm_srai_epi32(_mm_slli_epi32(g, 16), 16);
}

/* The whole sum of trk_prv_sse_clip_c on CPUs with AVX2 (checked by the caller at run time;
 * the build stays plain x86-64): gathers load the map values, eight pairs a step; the eight terms go into the
 * four lanes in two steps, pairs i..i+3 first and i+4..i+7 second, then a last group of four,
 * then the scalar tail into lane 0 and (s0 + s1) + (s2 + s3): the scalar order throughout.
 * A gather reads 4 bytes at each value, so the caller uses this only where another map value
 * follows (not on the site's last cell). */
__attribute__((target("avx2"))) static float trk_prv_sse_avx2(const int16_t *row, const trk_prv_pair_t *p,
                                                              uint32_t n, float missing_c, float floor_c,
                                                              float clip2)
{
    const __m128 vmiss = _mm_set1_ps(missing_c), vfloor = _mm_set1_ps(floor_c);
    const __m128 vclip = _mm_set1_ps(clip2);
    const __m256i vmask = _mm256_set1_epi32(0xFFFF), perm = _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7);
    const int *base = (const int *)(const void *)row;
    __m128 acc = _mm_setzero_ps();
    float lane[4], s0;
    uint32_t i;
    for (i = 0; i + 8u <= n; i += 8u) {
        /* eight (m_c, ap|tag) words: even dwords to the low half, odd to the high half */
        __m256 w0 = _mm256_permutevar8x32_ps(_mm256_loadu_ps(&p[i].m_c), perm);
        __m256 w1 = _mm256_permutevar8x32_ps(_mm256_loadu_ps(&p[i + 4u].m_c), perm);
        __m256 m = _mm256_permute2f128_ps(w0, w1, 0x20);
        __m256i idx = _mm256_and_si256(_mm256_castps_si256(_mm256_permute2f128_ps(w0, w1, 0x31)), vmask);
        __m256i g = _mm256_i32gather_epi32(base, idx, 2);
        __m256i r = _mm256_srai_epi32(_mm256_slli_epi32(g, 16), 16);
        acc = trk_prv_sse_group(acc, _mm256_castps256_ps128(m), _mm256_castsi256_si128(r), vmiss, vfloor,
                                vclip);
        acc = trk_prv_sse_group(acc, _mm256_extractf128_ps(m, 1), _mm256_extracti128_si256(r, 1), vmiss,
                                vfloor, vclip);
    }
    if (i + 4u <= n) {
        __m128 lo = _mm_loadu_ps(&p[i].m_c), hi = _mm_loadu_ps(&p[i + 2u].m_c);
        __m128 m = _mm_shuffle_ps(lo, hi, _MM_SHUFFLE(2, 0, 2, 0));
        __m128i idx = _mm_and_si128(_mm_castps_si128(_mm_shuffle_ps(lo, hi, _MM_SHUFFLE(3, 1, 3, 1))),
                                    _mm_set1_epi32(0xFFFF));
        acc =
            trk_prv_sse_group(acc, m, trk_prv_lo16(_mm_i32gather_epi32(base, idx, 2)), vmiss, vfloor, vclip);
        i += 4u;
    }
    _mm_storeu_ps(lane, acc);
    s0 = lane[0];
    for (; i < n; i++) {
        s0 += trk_prv_sq_clip(row, &p[i], missing_c, floor_c, clip2);
    }
    return (s0 + lane[1]) + (lane[2] + lane[3]);
}
#endif

/* lane[j] = sum over groups g of min((m - max(ref, floor))^2, clip2) for pair 4g + j, n4 a
 * multiple of 4; ref is the map value, missing_c where it is TRK_RSS_NONE. */
static inline void trk_prv_sse4(const int16_t *row, const trk_prv_pair_t *p, uint32_t n4, float missing_c,
                                float floor_c, float clip2, float *lane)
{
    const __m128 vmiss = _mm_set1_ps(missing_c), vfloor = _mm_set1_ps(floor_c);
    const __m128 vclip = _mm_set1_ps(clip2);
    __m128 acc = _mm_setzero_ps();
    uint32_t i;
    for (i = 0; i < n4; i += 4u, p += 4) {
        /* two pairs per 16 bytes: the measured values are the even words */
        __m128 lo = _mm_loadu_ps(&p[0].m_c), hi = _mm_loadu_ps(&p[2].m_c);
        __m128 m = _mm_shuffle_ps(lo, hi, _MM_SHUFFLE(2, 0, 2, 0));
        __m128i r = _mm_setr_epi32(row[p[0].ap], row[p[1].ap], row[p[2].ap], row[p[3].ap]);
        acc = trk_prv_sse_group(acc, m, r, vmiss, vfloor, vclip);
    }
    _mm_storeu_ps(lane, acc);
}
#elif TRK_PRV_SIMD
#include <arm_neon.h>

static inline void trk_prv_sse4(const int16_t *row, const trk_prv_pair_t *p, uint32_t n4, float missing_c,
                                float floor_c, float clip2, float *lane)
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
