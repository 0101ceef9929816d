/* Internal interfaces shared by the tracker component's files (not installed). */
#ifndef TRK_TRACKER_INT_H
#define TRK_TRACKER_INT_H

#include <stdint.h>
#include <stddef.h>
#include "trk/site.h"
#include "trk/meas.h"
#include "trk/tracker.h"

/* Every (tag, AP) reading the cost is computed over. The measured value is kept in the radio
 * map's centi-dBm unit, with the site's AP offset already added, so the inner loop compares
 * it with the int16 map value directly and scales once per cell. */
typedef struct trk_prv_pair {
    float m_c;     /* measured RSS + AP offset [centi-dBm] */
    uint16_t ap;   /* site AP index */
    uint16_t tag;  /* tag slot index */
} trk_prv_pair_t;

#define TRK_PRV_MAX_PAIRS (TRK_MAX_TAGS * TRK_MAX_MEAS_APS)

/* A (cell, cost, origin) triple: a path end during expansion and selection. */
typedef struct trk_prv_entry {
    float cost;
    uint32_t cell;
    uint32_t origin;  /* index of the path at the previous update it descends from */
} trk_prv_entry_t;

/* Per-cell state of one expansion step: the cheapest cost reaching the cell and its origin.
 * best is +inf for every cell outside a step; a step resets only the cells it touched, so
 * nothing proportional to the site is cleared per update. Cost and origin share a cache line. */
typedef struct trk_prv_cell {
    float best;
    uint32_t from;
} trk_prv_cell_t;

struct trk_scratch {
    uint32_t cap_cells;
    uint32_t reserved;
    trk_prv_cell_t *cell;  /* [cap] */
    uint32_t *touched;     /* [cap] cells reached in this step, in first-touch order */
    trk_prv_entry_t *fa;   /* [cap] frontier / candidate buffers */
    trk_prv_entry_t *fb;
};

/* Validates counts and RSS values of a measurement. TRK_E_ARG on error. */
trk_status_t trk_prv_meas_check(const trk_meas_t *m);

/* Maps AP ids, adds offsets and keeps the n_strongest readings of every tag.
 * Returns the number of pairs written to pairs[TRK_PRV_MAX_PAIRS]. */
uint32_t trk_prv_pairs_build(const trk_site_t *site, const trk_meas_t *m, uint32_t n_strongest,
                             trk_prv_pair_t *pairs, uint32_t *n_unknown);

/* Basic fingerprinting over all cells; returns the best cell, its MSE [dB^2] in *mse. */
uint32_t trk_prv_basic_cell(const trk_site_t *site, const trk_prv_pair_t *pairs, uint32_t n,
                            float missing_c, double *mse);

/* Robust start cells around the basic fix (deduplicated, fix first); returns the count.
 * cells must hold 1 + 8 * levels entries. */
uint32_t trk_prv_start_cells(const trk_site_t *site, const trk_prv_pair_t *pairs, uint32_t n,
                             float missing_c, uint32_t levels, float spacing_m, uint32_t *cells);

/* Rearranges a[0..n) so that a[0..k) are the k smallest by (cost, cell). */
void trk_prv_select(trk_prv_entry_t *a, uint32_t n, uint32_t k);

/* Puts the touched cells of a step back to +inf. */
void trk_prv_scratch_release(trk_scratch_t *s, uint32_t n_touched);

/* Squared difference of one pair at a radio map row. */
static inline float trk_prv_sq(const int16_t *row, const trk_prv_pair_t *p, float missing_c)
{
    int16_t r = row[p->ap];
    float d = p->m_c - ((r == TRK_RSS_NONE) ? missing_c : (float)r);
    return d * d;
}

/* Sum of squared differences [centi-dB^2] between the pairs and the radio map at cell c.
 * Four partial sums: one running sum would make every pair wait for the previous addition
 * (latency-bound); this is the hottest loop of the tracker. */
static inline float trk_prv_sse_c(const trk_site_t *site, uint32_t c, const trk_prv_pair_t *p,
                                  uint32_t n, float missing_c)
{
    const int16_t *row = site->rss + (size_t)c * site->n_aps;
    float s0 = 0.0f, s1 = 0.0f, s2 = 0.0f, s3 = 0.0f;
    uint32_t i = 0;
    for (; i + 4u <= n; i += 4u) {
        s0 += trk_prv_sq(row, &p[i], missing_c);
        s1 += trk_prv_sq(row, &p[i + 1u], missing_c);
        s2 += trk_prv_sq(row, &p[i + 2u], missing_c);
        s3 += trk_prv_sq(row, &p[i + 3u], missing_c);
    }
    for (; i < n; i++) {
        s0 += trk_prv_sq(row, &p[i], missing_c);
    }
    return (s0 + s1) + (s2 + s3);
}

#endif /* TRK_TRACKER_INT_H */
