/* The soft outputs' weights exp(-c) (output.c; not installed). Own code rather than libm's
 * expf: four lanes at a time where there are vectors, with the scalar values bit for bit, and
 * the same values on every platform. */
#ifndef TRK_TRACKER_EXP_NEG_H
#define TRK_TRACKER_EXP_NEG_H

#include <stdint.h>

/* exp(-c) for 0 <= c <= 30 (the soft outputs use up to 12; relative error ~1e-7; tests/tracker/test_exp_neg.c): c = k ln2 - r with the
 * Cody-Waite split of ln2, e^r by the Cephes polynomial, 2^-k into the exponent bits. Every
 * step is one IEEE single operation in a statement of its own (no contraction), so the SSE2
 * lanes below give the scalar values bit for bit. */
#define PRV_LOG2E 1.44269504088896341f
#define PRV_LN2_HI 0.693359375f
#define PRV_LN2_LO -2.12194440e-4f
static const float trk_prv_exp_p[6] = {1.9875691500e-4f, 1.3981999507e-3f, 8.3334519073e-3f,
                                       4.1665795894e-2f, 1.6666665459e-1f, 5.0000001201e-1f};

static inline float trk_prv_exp_neg(float c)
{
    float m = c * PRV_LOG2E, kf, r, r2, p;
    int32_t k;
    uint32_t bits;
    union {
        uint32_t u;
        float f;
    } scale;
    m = m + 0.5f;
    k = (int32_t)m; /* m > 0: truncation is the floor */
    kf = (float)k;
    r = kf * PRV_LN2_HI;
    r = r - c;
    p = kf * PRV_LN2_LO;
    r = r + p; /* c - k ln2, in [-ln2 / 2, ln2 / 2] */
    r2 = r * r;
    p = trk_prv_exp_p[0] * r;
    p = p + trk_prv_exp_p[1];
    p = p * r;
    p = p + trk_prv_exp_p[2];
    p = p * r;
    p = p + trk_prv_exp_p[3];
    p = p * r;
    p = p + trk_prv_exp_p[4];
    p = p * r;
    p = p + trk_prv_exp_p[5];
    p = p * r2;
    p = p + r;
    p = p + 1.0f;
    bits = (uint32_t)(127 - k) << 23; /* 2^-k, k <= 44: a normal float */
    scale.u = bits;
    return p * scale.f;
}

#if !defined(TRK_NO_SIMD) && defined(__SSE2__)
#include <emmintrin.h>
/* trk_prv_exp_neg() of four costs, lane by lane with the same operations. */
static inline __m128 trk_prv_exp_neg4(__m128 c)
{
    __m128 m = _mm_add_ps(_mm_mul_ps(c, _mm_set1_ps(PRV_LOG2E)), _mm_set1_ps(0.5f));
    __m128i k = _mm_cvttps_epi32(m);
    __m128 kf = _mm_cvtepi32_ps(k);
    __m128 r = _mm_add_ps(_mm_sub_ps(_mm_mul_ps(kf, _mm_set1_ps(PRV_LN2_HI)), c),
                          _mm_mul_ps(kf, _mm_set1_ps(PRV_LN2_LO)));
    __m128 r2 = _mm_mul_ps(r, r);
    __m128 p = _mm_mul_ps(_mm_set1_ps(trk_prv_exp_p[0]), r);
    __m128i bits = _mm_slli_epi32(_mm_sub_epi32(_mm_set1_epi32(127), k), 23);
    p = _mm_mul_ps(_mm_add_ps(p, _mm_set1_ps(trk_prv_exp_p[1])), r);
    p = _mm_mul_ps(_mm_add_ps(p, _mm_set1_ps(trk_prv_exp_p[2])), r);
    p = _mm_mul_ps(_mm_add_ps(p, _mm_set1_ps(trk_prv_exp_p[3])), r);
    p = _mm_mul_ps(_mm_add_ps(p, _mm_set1_ps(trk_prv_exp_p[4])), r);
    p = _mm_mul_ps(_mm_add_ps(p, _mm_set1_ps(trk_prv_exp_p[5])), r2);
    p = _mm_add_ps(_mm_add_ps(p, r), _mm_set1_ps(1.0f));
    return _mm_mul_ps(p, _mm_castsi128_ps(bits));
}
#define TRK_PRV_EXP4 1
#else
#define TRK_PRV_EXP4 0
#endif

#endif /* TRK_TRACKER_EXP_NEG_H */
