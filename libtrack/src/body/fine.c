/* Fine grids for the direction-table model, and the batch hook: the table term of a (cell,
 * tag, AP) becomes a 16-bit subtraction, a shift and one load, where trk_body_table_eval()
 * needs an angle wrap, two divisions, a row search and a bilinear interpolation. The tracker
 * evaluates it for every reading of every candidate cell (about 5 000 times an update with
 * three tags), so this is what decides the cost of the compensation (docs/body.md). */
#include <math.h>
#include <string.h>
#include "body_int.h"

static size_t prv_round(size_t v)
{
    return (v + (TRK_ALIGN - 1u)) & ~(size_t)(TRK_ALIGN - 1u);
}

/* Bytes of the per-(cell, AP) part: azimuth (2), "undefined" flag (1), a row per height (1 each). */
static size_t prv_site_bytes(const trk_body_geom_t *g)
{
    size_t n = (size_t)g->n_cells * g->n_aps;
    return prv_round(n * sizeof(uint16_t)) + prv_round(n) + prv_round(n * g->n_heights);
}

trk_status_t trk_body_fine_size(const trk_body_geom_t *geom, uint32_t n_tables, size_t *bytes)
{
    size_t n, grid = prv_round((size_t)TRK_PRV_FINE_AZ * TRK_PRV_FINE_EL * sizeof(float));
    if (geom == NULL || bytes == NULL || n_tables == 0 || n_tables > TRK_BODY_FINE_MAX_TABLES) {
        return TRK_E_ARG;
    }
    n = (size_t)geom->n_cells * geom->n_aps;
    if (geom->n_aps != 0 && n / geom->n_aps != geom->n_cells) {
        return TRK_E_RANGE;
    }
    if (n > ((size_t)-1 - 64u - grid * n_tables) / (3u + geom->n_heights)) {
        return TRK_E_RANGE;
    }
    *bytes = prv_round(sizeof(trk_body_fine_t)) + grid * n_tables + prv_site_bytes(geom);
    return TRK_OK;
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

trk_status_t trk_body_fine_init(void *buf, size_t len, const trk_body_geom_t *geom,
                                const trk_body_table_t *const *tables, uint32_t n_tables,
                                const trk_body_fine_t **out)
{
    trk_body_fine_t *f;
    unsigned char *p;
    size_t need, n, i;
    uint32_t k, e, a, h;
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
    p = (unsigned char *)buf + prv_round(sizeof(trk_body_fine_t));
    for (k = 0; k < n_tables; k++) {
        float *grid = (float *)(void *)p;
        for (e = 0; e < TRK_PRV_FINE_EL; e++) {
            float el = ((float)e - 90.0f) * TRK_PRV_DEG;
            for (a = 0; a < TRK_PRV_FINE_AZ; a++) {
                float az = (float)a * (float)(2.0 * TRK_PRV_PI / (double)TRK_PRV_FINE_AZ);
                grid[(size_t)e * TRK_PRV_FINE_AZ + a] = trk_body_table_eval(tables[k], az, el);
            }
        }
        f->table[k] = tables[k];
        f->grid[k] = grid;
        p += prv_round((size_t)TRK_PRV_FINE_AZ * TRK_PRV_FINE_EL * sizeof(float));
    }
    n = (size_t)geom->n_cells * geom->n_aps;
    {
        uint16_t *az_q = (uint16_t *)(void *)p;
        uint8_t *undef = p + prv_round(n * sizeof(uint16_t));
        uint8_t *el_q = undef + prv_round(n);
        for (i = 0; i < n; i++) {
            float a0 = geom->az[i];
            undef[i] = (uint8_t)isnan(a0);
            f->n_undef += undef[i];
            az_q[i] = undef[i] ? 0u : trk_prv_bang(a0);
        }
        for (h = 0; h < geom->n_heights; h++) {
            for (i = 0; i < n; i++) {
                el_q[(size_t)h * n + i] = prv_el_row(geom->el[(size_t)h * n + i]);
            }
        }
        f->az_q = az_q;
        f->undef = undef;
        f->el_q = el_q;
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

/* How trk_body_comp_cell() treats one measurement slot: the term is c + the grid value (the
 * fine path; az and el are the grid's rows for the cell), c + the o/u term, c + the table
 * term computed per pair, c alone, or nothing (an unknown slot): the cases of trk_body_comp()
 * with the same arithmetic. */
enum { PRV_FINE, PRV_OU, PRV_TABLE, PRV_OFFSET, PRV_ZERO };

typedef struct prv_slot {
    const float *grid;
    const uint16_t *az;
    const uint8_t *el;
    const trk_body_tag_t *tag;
    float c, n_cos, n_sin;
    uint16_t normal;
    uint8_t kind;
} prv_slot_t;

/* The case of trk_body_comp() for slot tg at cell (fine: the grids apply on this site). */
static void prv_slot(const trk_body_t *b, const trk_site_t *site, uint32_t cell, uint32_t tg, int fine,
                     prv_slot_t *q)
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
    } else if (fine && (q->grid = trk_prv_fine_grid(b, (uint32_t)k)) != NULL) {
        size_t base = (size_t)cell * site->n_aps;
        q->kind = PRV_FINE;
        q->az = b->fine->az_q + base;
        q->el = b->fine->el_q + (size_t)b->fine_h[k] * site->n_cells * site->n_aps + base;
        q->normal = b->fine_normal[k];
    } else {
        /* tags the grids do not cover, sites with an AP straight above a cell centre: the
         * table term per pair, with the geometry where it applies */
        q->kind = PRV_TABLE;
    }
}

void trk_body_comp_cell(void *user, const trk_site_t *site, uint32_t cell, uint32_t prev_cell,
                        trk_comp_pair_t *pairs, uint32_t n)
{
    const trk_body_t *b = (const trk_body_t *)user;
    uint32_t i, n_aps;
    int fine;
    (void)prev_cell; /* as in trk_body_comp(): the models do not use it */
    if (b == NULL) {
        return; /* trk_body_comp() is 0 everywhere: nothing moves */
    }
    fine = site != NULL && cell < site->n_cells && trk_prv_fine_on(b, site) && b->fine->n_undef == 0;
    n_aps = site != NULL ? site->n_aps : 0u;
    /* The tracker lists a tag's readings together: the slot's case is decided once per run
     * of equal slots, and the fine path's loop is then a handful of integer operations. */
    for (i = 0; i < n;) {
        uint32_t tg = pairs[i].tag;
        prv_slot_t q;
        prv_slot(b, site, cell, tg, fine, &q);
        if (q.kind == PRV_FINE) {
            for (; i < n && pairs[i].tag == tg; i++) {
                uint32_t ap = pairs[i].ap;
                float c = q.c;
                if (ap < n_aps) {
                    uint32_t az = (uint16_t)(q.az[ap] - q.normal);
                    uint32_t iz = ((az + (1u << (TRK_PRV_FINE_AZ_SHIFT - 1u))) >> TRK_PRV_FINE_AZ_SHIFT) &
                                  (TRK_PRV_FINE_AZ - 1u);
                    c = q.c + q.grid[(size_t)q.el[ap] * TRK_PRV_FINE_AZ + iz];
                }
                pairs[i].m_c -= c * (float)TRK_RSS_SCALE;
            }
            continue;
        }
        for (; i < n && pairs[i].tag == tg; i++) {
            uint32_t ap = pairs[i].ap;
            float c = q.c;
            if (q.kind == PRV_ZERO) {
                continue;
            }
            if (q.kind == PRV_OU && ap < n_aps) {
                c = q.c + trk_prv_ou_term(site, cell, ap, q.n_cos, q.n_sin, b->comp_db);
            } else if (q.kind == PRV_TABLE && ap < n_aps) {
                c = trk_prv_body_table(b, q.tag, site, cell, ap, q.c);
            }
            pairs[i].m_c -= c * (float)TRK_RSS_SCALE;
        }
    }
}
