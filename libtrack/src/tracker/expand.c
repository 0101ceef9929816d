/* The expansion of the kept paths over the reach relation (docs/tracker.md, "One update",
 * step 2): the constant-velocity predictions of the motion term and one application of the
 * relation per call. The hottest loop of an update with the kernel of the RSS term. */
#include <math.h>
#include "tracker_int.h"

#if !defined(TRK_NO_SIMD) && defined(__SSE2__)
#include <emmintrin.h>
#define PRV_EDGE_SSE2 1
#else
#define PRV_EDGE_SSE2 0
#endif

void trk_prv_predict(const trk_tracker_t *t, trk_scratch_t *s, uint32_t k)
{
    const trk_cell_t *cells = t->site->cells;
    size_t base = (size_t)t->head * t->cfg.max_paths;
    uint32_t i, n = t->slot_n[t->head];
    float sk = t->cfg.motion_sigma_m * (float)k;
    float w = (t->last_k > 0 && sk > 0.0f) ? 1.0f / (2.0f * sk * sk) : 0.0f;
    float f = t->last_k > 0 ? t->cfg.motion_persistence * (float)k / (float)t->last_k : 0.0f;
    for (i = 0; i < n; i++) {
        const trk_cell_t *c1 = &cells[trk_prv_ring_cell(t, base + i)], *c0 = &cells[trk_prv_prev_cell(t, i)];
        s->pred[i].x = c1->x + f * (c1->x - c0->x);
        s->pred[i].y = c1->y + f * (c1->y - c0->y);
        s->pred[i].w = w;
    }
}

/* One edge into cell r with cost v from path o: the cheapest incoming cost wins, the first
 * of equal ones (edges are offered in the order of the paths, then of the reach lists).
 * Without branches: about 3 edges in 10 win, in no order a predictor can learn, and the
 * mispredicted branch cost more than the stores that are now always made (the same values
 * when the edge loses): 9.6 -> 7.2 us per update at 1 m, MP 100. A cell not yet reached in
 * this step has from == TRK_PRV_FROM_NONE (and best +inf, so any finite v wins). */
static inline uint32_t prv_relax(trk_prv_cell_t *cell, uint32_t *touched, uint32_t nt, uint32_t r, float v,
                                 uint32_t o)
{
    trk_prv_cell_t *p = &cell[r];
    float b = p->best;
    uint32_t f = p->from, lose = (uint32_t)(v < b) - 1u; /* all ones when the edge loses */
    touched[nt] = r;
    nt += (uint32_t)(f == TRK_PRV_FROM_NONE);
    p->best = v < b ? v : b; /* minss */
    p->from = o ^ ((o ^ f) & lose);
    return nt;
}

/* The motion edges idx[j..end) of one path, one at a time. */
static uint32_t prv_edges_scalar(const trk_cell_t *cells, trk_prv_cell_t *cell, uint32_t *touched,
                                 uint32_t nt, const uint32_t *idx, uint32_t j, uint32_t end, float cc,
                                 float px, float py, float w, uint32_t o)
{
    for (; j < end; j++) {
        uint32_t r = idx[j];
        float dx = cells[r].x - px, dy = cells[r].y - py;
        nt = prv_relax(cell, touched, nt, r, cc + (dx * dx + dy * dy) * w, o);
    }
    return nt;
}

#if PRV_EDGE_SSE2
/* The same, four edges at a time: prv_relax() lane by lane. The costs are the scalar
 * expression (same IEEE single operations, no contraction), minps is v < b ? v : b, the
 * origins are selected by the same comparison, and the newly reached cells are appended in
 * edge order, so the result is the scalar loop's bit for bit. The four cells of a group are
 * distinct (a reach list is ascending without duplicates, trk/site.h); were they not, nt is
 * still kept within touched[] (cap + 1 entries). cap: the scratch's cells. */
static uint32_t prv_edges_motion(const trk_cell_t *cells, trk_prv_cell_t *cell, uint32_t *touched,
                                 uint32_t nt, const uint32_t *idx, uint32_t j, uint32_t end, float cc,
                                 float px, float py, float w, uint32_t o, uint32_t cap)
{
    const __m128 vpx = _mm_set1_ps(px), vpy = _mm_set1_ps(py), vw = _mm_set1_ps(w);
    const __m128 vcc = _mm_set1_ps(cc);
    const __m128 vo = _mm_castsi128_ps(_mm_set1_epi32((int)o));
    const __m128i vnone = _mm_set1_epi32((int)TRK_PRV_FROM_NONE);
    for (; j + 4u <= end; j += 4u) {
        uint32_t r0 = idx[j], r1 = idx[j + 1u], r2 = idx[j + 2u], r3 = idx[j + 3u];
        /* (x, y) of two cells per half: trk_cell_t starts with x then y; likewise
         * (best, from) of trk_prv_cell_t */
        __m128 a = _mm_loadh_pi(_mm_loadl_pi(_mm_setzero_ps(), (const __m64 *)(const void *)&cells[r0].x),
                                (const __m64 *)(const void *)&cells[r1].x);
        __m128 b = _mm_loadh_pi(_mm_loadl_pi(_mm_setzero_ps(), (const __m64 *)(const void *)&cells[r2].x),
                                (const __m64 *)(const void *)&cells[r3].x);
        __m128 s01 = _mm_loadh_pi(_mm_loadl_pi(_mm_setzero_ps(), (const __m64 *)(void *)&cell[r0]),
                                  (const __m64 *)(void *)&cell[r1]);
        __m128 s23 = _mm_loadh_pi(_mm_loadl_pi(_mm_setzero_ps(), (const __m64 *)(void *)&cell[r2]),
                                  (const __m64 *)(void *)&cell[r3]);
        __m128 dx = _mm_sub_ps(_mm_shuffle_ps(a, b, _MM_SHUFFLE(2, 0, 2, 0)), vpx);
        __m128 dy = _mm_sub_ps(_mm_shuffle_ps(a, b, _MM_SHUFFLE(3, 1, 3, 1)), vpy);
        __m128 v = _mm_add_ps(vcc, _mm_mul_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), vw));
        __m128 best = _mm_shuffle_ps(s01, s23, _MM_SHUFFLE(2, 0, 2, 0));
        __m128 from = _mm_shuffle_ps(s01, s23, _MM_SHUFFLE(3, 1, 3, 1));
        __m128 win = _mm_cmplt_ps(v, best);
        __m128 nb = _mm_min_ps(v, best);
        __m128 nf = _mm_or_ps(_mm_and_ps(win, vo), _mm_andnot_ps(win, from));
        int fresh = _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(_mm_castps_si128(from), vnone)));
        __m128 lo = _mm_unpacklo_ps(nb, nf), hi = _mm_unpackhi_ps(nb, nf);
        _mm_storel_pi((__m64 *)(void *)&cell[r0], lo);
        _mm_storeh_pi((__m64 *)(void *)&cell[r1], lo);
        _mm_storel_pi((__m64 *)(void *)&cell[r2], hi);
        _mm_storeh_pi((__m64 *)(void *)&cell[r3], hi);
        touched[nt] = r0;
        nt += (uint32_t)fresh & 1u;
        touched[nt] = r1;
        nt += ((uint32_t)fresh >> 1) & 1u;
        touched[nt] = r2;
        nt += ((uint32_t)fresh >> 2) & 1u;
        touched[nt] = r3;
        nt += ((uint32_t)fresh >> 3) & 1u;
        nt = nt < cap ? nt : cap;
    }
    return prv_edges_scalar(cells, cell, touched, nt, idx, j, end, cc, px, py, w, o);
}
#else
static uint32_t prv_edges_motion(const trk_cell_t *cells, trk_prv_cell_t *cell, uint32_t *touched,
                                 uint32_t nt, const uint32_t *idx, uint32_t j, uint32_t end, float cc,
                                 float px, float py, float w, uint32_t o, uint32_t cap)
{
    (void)cap;
    return prv_edges_scalar(cells, cell, touched, nt, idx, j, end, cc, px, py, w, o);
}
#endif

uint32_t trk_prv_expand(const trk_site_t *site, trk_scratch_t *s, const trk_prv_entry_t *in, uint32_t nin,
                        int motion)
{
    uint32_t nt = 0, i;
    uint32_t *touched = s->touched;
    trk_prv_cell_t *cell = s->cell;
    const uint32_t *off = site->reach_off, *idx = site->reach_idx;
    const trk_cell_t *cells = site->cells;
    for (i = 0; i < nin; i++) {
        uint32_t c = in[i].cell, o = in[i].origin, j, end = off[c + 1u];
        const float cc = in[i].cost;
        const trk_prv_pred_t *pr = &s->pred[o];
        if (motion && pr->w > 0.0f) {
            /* The prediction in locals: the stores into cell[] could alias it otherwise, and
             * every edge would reload it. */
            nt = prv_edges_motion(cells, cell, touched, nt, idx, off[c], end, cc, pr->x, pr->y, pr->w, o,
                                  s->cap_cells);
            continue;
        }
        for (j = off[c]; j < end; j++) {
            nt = prv_relax(cell, touched, nt, idx[j], cc, o);
        }
    }
    return nt;
}
