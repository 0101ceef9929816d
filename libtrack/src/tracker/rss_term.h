/* The RSS term's kernel (included by tracker_int.h only): the sum over the readings of the
 * truncated squared difference between the measured value and the radio map at one cell.
 *
 * Everything is in the map's own unit, integer centi-dB: the measured values are rounded to
 * 0.01 dB once per update (far below any radio's resolution), the reference is the map value
 * (missing_rss where the map has none) raised to the floor, the difference is truncated at
 * rss_clip sigmas and squared, and the squares are summed exactly. Exact integer sums do not
 * depend on the order of the additions, so both kernels below (one reading at a time, and on
 * SSE2 eight readings at a time in the int16 lanes of a vector) return the same value on every
 * platform, and tests/tracker/test_rss_term.c compares them for equality (docs/tracker.md,
 * "Fourth round"). */
#ifndef TRK_TRACKER_RSS_TERM_H
#define TRK_TRACKER_RSS_TERM_H

#if !defined(TRK_NO_SIMD) && defined(__SSE2__)
#define TRK_PRV_PACKED 1
#include <emmintrin.h>
#else
#define TRK_PRV_PACKED 0
#endif

/* The constants of the term, in centi-dB. */
typedef struct trk_prv_rssk {
    int32_t miss;  /* missing_rss_dbm, the reference where the map has no value */
    int32_t floor; /* rss_floor_dbm; INT16_MIN: no floor */
    int32_t clip;  /* |difference| truncation, <= INT16_MAX (INT16_MAX: no truncation) */
} trk_prv_rssk_t;

/* The readings of one update as the kernels take them (trk_prv_query_build(), cost.c). */
typedef struct trk_prv_query {
    trk_prv_rssk_t k;
    uint32_t np;
    uint16_t ap[TRK_PRV_MAX_PAIRS];
    int16_t m[TRK_PRV_MAX_PAIRS]; /* measured values, rounded */
#if TRK_PRV_PACKED
    uint32_t n_groups;                  /* groups of eight readings, the last padded */
    uint32_t wide;                      /* 1: the sum could exceed 32 bits per lane, widened every group */
    __m128i vmiss, vfloor, vclip;       /* the constants in every lane */
    __m128i gm[TRK_PRV_MAX_PAIRS / 8u]; /* measured values, eight per group */
    __m128i gk[TRK_PRV_MAX_PAIRS / 8u]; /* all ones in the lanes that hold a reading */
    uint16_t gap[TRK_PRV_MAX_PAIRS];    /* AP of each lane (0 in the padding) */
#endif
} trk_prv_query_t;

/* A measured value [centi-dBm] in the kernels' int16 range, rounded half away from zero. */
static inline int32_t trk_prv_round_c(float v)
{
    if (v > 32767.0f) {
        return 32767;
    }
    if (v < -32767.0f) {
        return -32767;
    }
    return (int32_t)(v + (v >= 0.0f ? 0.5f : -0.5f));
}

/* |difference| of one reading m at map value r, truncated at the clip. */
static inline int32_t trk_prv_term_abs(int32_t r, int32_t m, const trk_prv_rssk_t *k)
{
    int32_t ref = r == TRK_RSS_NONE ? k->miss : r, d;
    ref = ref > k->floor ? ref : k->floor;
    d = m - ref;
    d = d < 0 ? -d : d;
    return d < k->clip ? d : k->clip;
}

/* Sum of the terms at map row row, one reading at a time: the kernel without SSE2, for
 * readings shifted per cell by a compensation hook, and the reference of the packed one. */
static inline int64_t trk_prv_term_pairs(const int16_t *row, const uint16_t *ap, const int16_t *m, uint32_t n,
                                         const trk_prv_rssk_t *k)
{
    int64_t s = 0;
    uint32_t i;
    for (i = 0; i < n; i++) {
        int32_t a = trk_prv_term_abs(row[ap[i]], m[i], k);
        s += (int64_t)(a * a); /* a <= INT16_MAX: a * a fits an int32 */
    }
    return s;
}

#if TRK_PRV_PACKED
/* Eight readings at a time at row: the map values gathered into the int16 lanes of one vector
 * (pinsrw), then per lane the SSE2 form of trk_prv_term_abs (saturating int16 arithmetic: a
 * difference beyond the int16 range saturates and is then truncated at the clip, which is
 * <= INT16_MAX, so the value is the scalar one), the padding lanes zeroed, and pmaddwd squaring
 * and adding lane pairs (each <= 2 * 32767^2 < 2^31). */
static inline __m128i trk_prv_term_group(const int16_t *row, const trk_prv_query_t *q, const __m128i *gm,
                                         uint32_t g)
{
    const uint16_t *ap = &q->gap[8u * g];
    /* two chains of four inserts, joined: one chain of eight waits on every insert */
    __m128i lo = _mm_cvtsi32_si128((uint16_t)row[ap[0]]), hi = _mm_cvtsi32_si128((uint16_t)row[ap[4]]);
    __m128i r, none, ref, d, a;
    lo = _mm_insert_epi16(lo, row[ap[1]], 1);
    hi = _mm_insert_epi16(hi, row[ap[5]], 1);
    lo = _mm_insert_epi16(lo, row[ap[2]], 2);
    hi = _mm_insert_epi16(hi, row[ap[6]], 2);
    lo = _mm_insert_epi16(lo, row[ap[3]], 3);
    hi = _mm_insert_epi16(hi, row[ap[7]], 3);
    r = _mm_unpacklo_epi64(lo, hi);
    none = _mm_cmpeq_epi16(r, _mm_set1_epi16(INT16_MIN));
    ref = _mm_or_si128(_mm_and_si128(none, q->vmiss), _mm_andnot_si128(none, r));
    d = _mm_subs_epi16(gm[g], _mm_max_epi16(ref, q->vfloor));
    a = _mm_min_epi16(_mm_max_epi16(d, _mm_subs_epi16(_mm_setzero_si128(), d)), q->vclip);
    return _mm_madd_epi16(_mm_and_si128(a, q->gk[g]), a);
}

/* The sum at row with the measured values of the lanes in gm (q->gm, or the same readings
 * shifted by a compensation hook, trk_prv_pack_values()). */
static inline int64_t trk_prv_term_packed_m(const int16_t *row, const trk_prv_query_t *q, const __m128i *gm)
{
    const __m128i zero = _mm_setzero_si128();
    __m128i acc = zero;
    uint32_t g;
    if (!q->wide) {
        /* four unsigned 32-bit lanes whose total the query checked fits 32 bits */
        for (g = 0; g < q->n_groups; g++) {
            acc = _mm_add_epi32(acc, trk_prv_term_group(row, q, gm, g));
        }
        acc = _mm_add_epi32(acc, _mm_shuffle_epi32(acc, _MM_SHUFFLE(1, 0, 3, 2)));
        acc = _mm_add_epi32(acc, _mm_shuffle_epi32(acc, _MM_SHUFFLE(2, 3, 0, 1)));
        return (int64_t)(uint32_t)_mm_cvtsi128_si32(acc);
    } else {
        uint64_t lane[2];
        for (g = 0; g < q->n_groups; g++) {
            __m128i sq = trk_prv_term_group(row, q, gm, g);
            acc =
                _mm_add_epi64(acc, _mm_add_epi64(_mm_unpacklo_epi32(sq, zero), _mm_unpackhi_epi32(sq, zero)));
        }
        _mm_storeu_si128((__m128i *)(void *)lane, acc);
        return (int64_t)(lane[0] + lane[1]);
    }
}

static inline int64_t trk_prv_term_packed(const int16_t *row, const trk_prv_query_t *q)
{
    return trk_prv_term_packed_m(row, q, q->gm);
}

/* trk_prv_round_c() of four measured values, lane by lane with the same single operations:
 * clamp, add +-0.5, truncate. */
static inline __m128i trk_prv_round4(__m128 v)
{
    const __m128 lim = _mm_set1_ps(32767.0f), half = _mm_set1_ps(0.5f);
    __m128 neg = _mm_cmplt_ps(v, _mm_setzero_ps());
    v = _mm_max_ps(_mm_min_ps(v, lim), _mm_sub_ps(_mm_setzero_ps(), lim));
    /* v >= 0 ? v + 0.5 : v - 0.5, both as single additions */
    v = _mm_or_ps(_mm_and_ps(neg, _mm_sub_ps(v, half)), _mm_andnot_ps(neg, _mm_add_ps(v, half)));
    return _mm_cvttps_epi32(v);
}

/* The measured values of pairs p[0..n) (padded with zero pairs to a multiple of eight) into the
 * lanes of gm, as trk_prv_query_build() puts them. */
static inline void trk_prv_pack_values(const trk_prv_pair_t *p, uint32_t n, __m128i *gm)
{
    uint32_t i;
    for (i = 0; i < n; i += 8u, p += 8) {
        /* two pairs per 16 bytes: the measured values are the even words */
        __m128 a = _mm_loadu_ps(&p[0].m_c), b = _mm_loadu_ps(&p[2].m_c);
        __m128 c = _mm_loadu_ps(&p[4].m_c), d = _mm_loadu_ps(&p[6].m_c);
        __m128i lo = trk_prv_round4(_mm_shuffle_ps(a, b, _MM_SHUFFLE(2, 0, 2, 0)));
        __m128i hi = trk_prv_round4(_mm_shuffle_ps(c, d, _MM_SHUFFLE(2, 0, 2, 0)));
        gm[i / 8u] = _mm_packs_epi32(lo, hi);
    }
}
#endif

/* The sum of the terms [centi-dB^2] of the query's readings at cell c. */
static inline float trk_prv_term_cell(const trk_site_t *site, uint32_t c, const trk_prv_query_t *q)
{
    const int16_t *row = site->rss + (size_t)c * site->n_aps;
#if TRK_PRV_PACKED
    return (float)trk_prv_term_packed(row, q);
#else
    return (float)trk_prv_term_pairs(row, q->ap, q->m, q->np, &q->k);
#endif
}

#endif /* TRK_TRACKER_RSS_TERM_H */
