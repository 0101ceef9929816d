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

/* Sum of squared differences [centi-dB^2] between the pairs and the radio map at cell c. */
static inline float trk_prv_sse_c(const trk_site_t *site, uint32_t c, const trk_prv_pair_t *p,
                                  uint32_t n, float missing_c)
{
    const int16_t *row = site->rss + (size_t)c * site->n_aps;
    float sum = 0.0f;
    uint32_t i;
    for (i = 0; i < n; i++) {
        int16_t r = row[p[i].ap];
        float ref = (r == TRK_RSS_NONE) ? missing_c : (float)r;
        float d = p[i].m_c - ref;
        sum += d * d;
    }
    return sum;
}

#endif /* TRK_TRACKER_INT_H */
