/* Fine grids for the direction-table model, and the batch hook: the table term of a (cell,
 * tag, AP) becomes a load, a subtraction, a shift and a load, where trk_body_table_eval()
 * needs an angle wrap, two divisions, a row search and a bilinear interpolation. The tracker
 * evaluates it for every reading of every candidate cell (about 5 300 times an update with
 * three tags), so this is what decides the cost of the compensation (docs/body.md). */
#include <math.h>
#include <string.h>
#include "body_int.h"

/* SSE2 (every x86-64) shifts four pairs of a run at once; TRK_NO_SIMD forces the scalar loop.
 * The vector operations are the scalar ones lane by lane (IEEE single add, multiply and
 * subtract), so the result is bit-identical either way (tests/body/test_body_fine.c). */
#if !defined(TRK_NO_SIMD) && defined(__SSE2__)
#define PRV_SIMD 1
#include <emmintrin.h>
#else
#define PRV_SIMD 0
#endif

static size_t prv_round(size_t v)
{
    return (v + (TRK_ALIGN - 1u)) & ~(size_t)(TRK_ALIGN - 1u);
}

/* Grid row of an elevation [rad] in [-pi/2, pi/2]: the nearest whole degree. */
static uint8_t prv_el_row(float el_rad)
{
    float r = (el_rad / TRK_PRV_DEG) + 90.0f + 0.5f;
    if (!(r > 0.0f)) {
        return 0;
    }
    return r >= (float)(TRK_PRV_FINE_EL - 1u) ? (uint8_t)(TRK_PRV_FINE_EL - 1u) : (uint8_t)(uint32_t)r;
}

/* Marks the elevation rows some (height, cell, AP) of geom falls on; returns their number. */
static uint32_t prv_rows(const trk_body_geom_t *g, uint8_t used[TRK_PRV_FINE_EL])
{
    size_t i, n = (size_t)g->n_cells * g->n_aps * g->n_heights;
    uint32_t e, k = 0;
    memset(used, 0, TRK_PRV_FINE_EL);
    for (i = 0; i < n; i++) {
        used[prv_el_row(g->el[i])] = 1;
    }
    for (e = 0; e < TRK_PRV_FINE_EL; e++) {
        k += used[e];
    }
    return k;
}

/* Bytes of one table's grid with n_rows stored rows. */
static size_t prv_grid_bytes(uint32_t n_rows)
{
    return prv_round((size_t)n_rows * TRK_PRV_FINE_ROW * sizeof(float));
}

/* Bytes of the per-(cell, AP) part: a word per height (4 each) and the "undefined" flag (1). */
static size_t prv_site_bytes(const trk_body_geom_t *g)
{
    size_t n = (size_t)g->n_cells * g->n_aps;
    return prv_round(n * g->n_heights * sizeof(uint32_t)) + prv_round(n);
}

trk_status_t trk_body_fine_size(const trk_body_geom_t *geom, uint32_t n_tables, size_t *bytes)
{
    uint8_t used[TRK_PRV_FINE_EL];
    size_t n, grid;
    if (geom == NULL || bytes == NULL || n_tables == 0 || n_tables > TRK_BODY_FINE_MAX_TABLES) {
        return TRK_E_ARG;
    }
    n = (size_t)geom->n_cells * geom->n_aps;
    if (geom->n_aps != 0 && n / geom->n_aps != geom->n_cells) {
        return TRK_E_RANGE;
    }
    grid = prv_grid_bytes(TRK_PRV_FINE_EL);
    if (n > ((size_t)-1 - 64u - grid * n_tables) / (1u + sizeof(uint32_t) * geom->n_heights)) {
        return TRK_E_RANGE;
    }
    /* the geometry exists, so its arrays fit: scanning them is safe */
    grid = prv_grid_bytes(prv_rows(geom, used));
    *bytes = prv_round(sizeof(trk_body_fine_t)) + grid * n_tables + prv_site_bytes(geom);
    return TRK_OK;
}

trk_status_t trk_body_fine_init(void *buf, size_t len, const trk_body_geom_t *geom,
                                const trk_body_table_t *const *tables, uint32_t n_tables,
                                const trk_body_fine_t **out)
{
    trk_body_fine_t *f;
    unsigned char *p;
    uint8_t used[TRK_PRV_FINE_EL], row[TRK_PRV_FINE_EL];
    size_t need, n, i;
    uint32_t k, e, a, h, r;
    trk_status_t st;
    if (buf == NULL || tables == NULL || out == NULL || ((uintptr_t)buf % TRK_ALIGN) != 0) {
        return TRK_E_ARG;
    }
    st = trk_body_fine_size(geom, n_tables, &need);
    if (st != TRK_OK) {
        return st;
    }
    for (k = 0; k < n_tables; k++) {
        if (tables[k] == NULL) {
            return TRK_E_ARG;
        }
        if (trk_body_table_check(tables[k]) != TRK_OK) {
            return TRK_E_FORMAT;
        }
    }
    if (len < need) {
        return TRK_E_NOMEM;
    }
    f = (trk_body_fine_t *)buf;
    memset(f, 0, sizeof(*f));
    f->geom = geom;
    f->n_tables = n_tables;
    f->n_rows = prv_rows(geom, used);
    for (e = 0, r = 0; e < TRK_PRV_FINE_EL; e++) {
        row[e] = (uint8_t)r;
        r += used[e];
    }
    p = (unsigned char *)buf + prv_round(sizeof(trk_body_fine_t));
    for (k = 0; k < n_tables; k++) {
        float *grid = (float *)(void *)p;
        for (e = 0; e < TRK_PRV_FINE_EL; e++) {
            float el = ((float)e - 90.0f) * TRK_PRV_DEG, *g = grid + (size_t)row[e] * TRK_PRV_FINE_ROW;
            if (!used[e]) {
                continue;
            }
            for (a = 0; a < TRK_PRV_FINE_AZ; a++) {
                float az = (float)a * (float)(2.0 * TRK_PRV_PI / (double)TRK_PRV_FINE_AZ);
                g[a] = g[a + TRK_PRV_FINE_AZ] = trk_body_table_eval(tables[k], az, el);
            }
        }
        f->table[k] = tables[k];
        f->grid[k] = grid;
        p += prv_grid_bytes(f->n_rows);
    }
    n = (size_t)geom->n_cells * geom->n_aps;
    {
        uint32_t *w = (uint32_t *)(void *)p;
        uint8_t *undef = p + prv_round(n * geom->n_heights * sizeof(uint32_t));
        for (h = 0; h < geom->n_heights; h++) {
            f->w[h] = w + (size_t)h * n;
        }
        for (i = 0; i < n; i++) {
            float a0 = geom->az[i];
            uint32_t az = isnan(a0) ? 0u : trk_prv_bang(a0);
            undef[i] = (uint8_t)isnan(a0);
            f->n_undef += undef[i];
            for (h = 0; h < geom->n_heights; h++) {
                w[(size_t)h * n + i] =
                    ((uint32_t)row[prv_el_row(geom->el[(size_t)h * n + i])] << TRK_PRV_FINE_W_ROW_SHIFT) +
                    65536u + az;
            }
        }
        f->undef = undef;
    }
    *out = f;
    return TRK_OK;
}

void trk_prv_fine_refresh(trk_body_t *b)
{
    const trk_body_fine_t *f = b->fine;
    const trk_body_geom_t *g = b->geom;
    uint32_t i, h, k;
    for (i = 0; i < TRK_MAX_TAGS; i++) {
        const trk_body_tag_t *t = &b->tags[i];
        float normal_rad = b->heading + t->normal_deg * TRK_PRV_DEG;
        b->fine_table[i] = -1;
        b->fine_h[i] = 0;
        b->fine_normal[i] = 0;
        if (f == NULL || g == NULL || f->geom != g || i >= b->n_tags || t->table == NULL ||
            !isfinite(normal_rad)) {
            continue;
        }
        for (h = 0; h < g->n_heights && g->height_m[h] != t->height_m; h++) {
        }
        for (k = 0; k < f->n_tables && f->table[k] != t->table; k++) {
        }
        if (h < g->n_heights && k < f->n_tables) {
            b->fine_table[i] = (int16_t)k;
            b->fine_h[i] = (uint8_t)h;
            b->fine_normal[i] = trk_prv_bang(normal_rad);
        }
    }
}

/* How trk_body_comp_cell() treats a slot the fine grids do not cover: c + the o/u term, c +
 * the table term computed per pair, c alone, or nothing (an unknown slot): the cases of
 * trk_body_comp() with the same arithmetic. */
enum { PRV_OU, PRV_TABLE, PRV_OFFSET, PRV_ZERO };

typedef struct prv_slot {
    const trk_body_tag_t *tag;
    float c, n_cos, n_sin;
    uint8_t kind;
} prv_slot_t;

/* The case of trk_body_comp() for slot tg at cell. */
static void prv_slot(const trk_body_t *b, const trk_site_t *site, uint32_t cell, uint32_t tg, prv_slot_t *q)
{
    int k = tg < TRK_MAX_TAGS ? b->slot_tag[tg] : -1;
    memset(q, 0, sizeof(*q));
    if (k < 0 || (uint32_t)k >= b->n_tags) {
        q->kind = PRV_ZERO;
        return;
    }
    q->c = b->tags[k].offset_db;
    q->tag = &b->tags[k];
    if (b->model == TRK_BODY_MODEL_NONE || !isfinite(b->heading) || site == NULL || cell >= site->n_cells) {
        q->kind = PRV_OFFSET;
    } else if (b->model == TRK_BODY_MODEL_OU) {
        q->kind = PRV_OU;
        q->n_cos = b->n_cos[k];
        q->n_sin = b->n_sin[k];
    } else {
        /* tags the grids do not cover, sites with an AP straight above a cell centre: the
         * table term per pair (with the grids, the geometry or neither, as trk_body_comp()) */
        q->kind = PRV_TABLE;
    }
}

/* The run of equal slots from pairs[i] by the general case: returns the index after it. */
static uint32_t prv_run(const trk_body_t *b, const trk_site_t *site, uint32_t cell, trk_comp_pair_t *pairs,
                        uint32_t i, uint32_t n)
{
    uint32_t tg = pairs[i].tag, n_aps = site != NULL ? site->n_aps : 0u;
    prv_slot_t q;
    prv_slot(b, site, cell, tg, &q);
    if (q.kind == PRV_ZERO) {
        for (; i < n && pairs[i].tag == tg; i++) {
        }
        return i;
    }
    if (q.kind == PRV_OFFSET) {
        /* the offset alone: the start's scan of every cell before a heading is known */
        float s = q.c * (float)TRK_RSS_SCALE;
        for (; i < n && pairs[i].tag == tg; i++) {
            pairs[i].m_c -= s;
        }
        return i;
    }
    for (; i < n && pairs[i].tag == tg; i++) {
        uint32_t ap = pairs[i].ap;
        float c = q.c;
        if (q.kind == PRV_OU && ap < n_aps) {
            c = q.c + trk_prv_ou_term(site, cell, ap, q.n_cos, q.n_sin, b->comp_db);
        } else if (q.kind == PRV_TABLE && ap < n_aps) {
            c = trk_prv_body_table(b, q.tag, site, cell, ap, q.c);
        }
        pairs[i].m_c -= c * (float)TRK_RSS_SCALE;
    }
    return i;
}

#if PRV_SIMD
/* The pair layout the vector loop reads: m_c, then ap | tag << 16 as one little-endian word. */
typedef char prv_pair_is_8_bytes[sizeof(trk_comp_pair_t) == 8u && offsetof(trk_comp_pair_t, ap) == 4u &&
                                         offsetof(trk_comp_pair_t, tag) == 6u
                                     ? 1
                                     : -1];

/* Lane i's grid value: its AP is the low 16 bits of lane i of kf. */
#define PRV_G(i) grid[(w[_mm_extract_epi16(_mm_castps_si128(kf), 2 * (i))] - nq) >> TRK_PRV_FINE_AZ_SHIFT]

/* Pairs p[0..3] as prv_fine_cell() shifts them when all four are of the run's slot with an
 * AP on the site: then 1, else 0 with nothing written. keyx: the run's tg << 16 with the sign
 * bit flipped, lastx: n_aps - 1 with the sign bit flipped (so that the signed comparison of
 * the difference is the unsigned d >= n_aps of the scalar loop). */
static int prv_fine4(trk_comp_pair_t *p, __m128i keyx, __m128i lastx, const uint32_t *w, uint32_t nq,
                     const float *grid, __m128 c4, __m128 s4)
{
    __m128 v0 = _mm_loadu_ps(&p[0].m_c), v1 = _mm_loadu_ps(&p[2].m_c);
    __m128 m = _mm_shuffle_ps(v0, v1, _MM_SHUFFLE(2, 0, 2, 0)),
           kf = _mm_shuffle_ps(v0, v1, _MM_SHUFFLE(3, 1, 3, 1));
    __m128i d = _mm_sub_epi32(_mm_castps_si128(kf), keyx);
    __m128 r;
    if (_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpgt_epi32(d, lastx))) != 0) {
        return 0;
    }
    r = _mm_sub_ps(m, _mm_mul_ps(_mm_add_ps(c4, _mm_setr_ps(PRV_G(0), PRV_G(1), PRV_G(2), PRV_G(3))), s4));
    _mm_storeu_ps(&p[0].m_c, _mm_unpacklo_ps(r, kf));
    _mm_storeu_ps(&p[2].m_c, _mm_unpackhi_ps(r, kf));
    return 1;
}
#undef PRV_G
#endif

/* Every pair of a cell on the fine grids (they apply on site, cell is on it), a run of equal
 * slots at a time; a slot they do not cover goes to prv_run(). Per pair the slot and the AP
 * are checked in one comparison: (tag << 16 | ap) - (tg << 16) is the AP index for the
 * run's slot and >= 65536 > n_aps (a uint16_t) for any other. */
static void prv_fine_cell(const trk_body_t *b, const trk_site_t *site, uint32_t cell, trk_comp_pair_t *pairs,
                          uint32_t n)
{
    const trk_body_fine_t *f = b->fine;
    uint32_t n_aps = site->n_aps;
    size_t off = (size_t)cell * n_aps;
    trk_comp_pair_t *p = pairs, *end = pairs + n;
#if PRV_SIMD
    __m128i lastx = _mm_set1_epi32((int32_t)((n_aps - 1u) ^ 0x80000000u)); /* n_aps >= 1 here */
    __m128 s4 = _mm_set1_ps((float)TRK_RSS_SCALE);
#endif
    while (p < end) {
        uint32_t tg = p->tag, key = tg << 16, nq;
        int k = tg < TRK_MAX_TAGS ? b->slot_tag[tg] : -1;
        const float *grid;
        const uint32_t *w;
        float c;
        if (k < 0 || (uint32_t)k >= b->n_tags || (grid = trk_prv_fine_grid(b, (uint32_t)k)) == NULL) {
            p = pairs + prv_run(b, site, cell, pairs, (uint32_t)(p - pairs), n);
            continue;
        }
        w = f->w[b->fine_h[k]] + off;
        nq = trk_prv_fine_nq(b->fine_normal[k]);
        c = b->tags[k].offset_db;
#if PRV_SIMD
        if (end - p >= 4) {
            __m128i keyx = _mm_set1_epi32((int32_t)(key ^ 0x80000000u));
            __m128 c4 = _mm_set1_ps(c);
            while (end - p >= 4 && prv_fine4(p, keyx, lastx, w, nq, grid, c4, s4)) {
                p += 4;
            }
        }
#endif
        for (;;) {
            for (; p < end; p++) {
                uint32_t d = ((uint32_t)p->tag << 16 | p->ap) - key;
                if (d >= n_aps) {
                    break;
                }
                p->m_c -= (c + grid[(w[d] - nq) >> TRK_PRV_FINE_AZ_SHIFT]) * (float)TRK_RSS_SCALE;
            }
            if (p == end || p->tag != tg) {
                break;
            }
            p->m_c -= c * (float)TRK_RSS_SCALE; /* an AP outside the site: the offset alone */
            p++;
        }
    }
}

void trk_body_comp_cell(void *user, const trk_site_t *site, uint32_t cell, uint32_t prev_cell,
                        trk_comp_pair_t *pairs, uint32_t n)
{
    const trk_body_t *b = (const trk_body_t *)user;
    uint32_t i;
    (void)prev_cell; /* as in trk_body_comp(): the models do not use it */
    if (b == NULL) {
        return; /* trk_body_comp() is 0 everywhere: nothing moves */
    }
    /* The tracker lists a tag's readings together: the slot's case is decided once per run
     * of equal slots, and the fine path's loop is then a handful of integer operations. */
    if (site != NULL && cell < site->n_cells && site->n_aps != 0 && trk_prv_fine_on(b, site) &&
        b->fine->n_undef == 0) {
        prv_fine_cell(b, site, cell, pairs, n);
        return;
    }
    for (i = 0; i < n;) {
        i = prv_run(b, site, cell, pairs, i, n);
    }
}
