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
typedef trk_comp_pair_t trk_prv_pair_t;

#define TRK_PRV_MAX_PAIRS (TRK_MAX_TAGS * TRK_MAX_MEAS_APS)

#include "rss_term.h"

/* A (cell, cost, origin) triple: a path end during expansion and selection. cell comes first
 * and cost right after it, so on a little-endian machine the first 8 bytes read as one 64-bit
 * word are the selection key (cost bits, cell) (select.c). Costs are never negative (sums of
 * squares and motion terms, relative to the cheapest path) nor NaN, and for such floats the
 * order of the bit patterns is the order of the values. */
typedef struct trk_prv_entry {
    uint32_t cell;
    float cost;
    uint32_t origin; /* index of the path at the previous update it descends from */
} trk_prv_entry_t;

/* Per-cell state of one expansion step: the cheapest cost reaching the cell and its origin.
 * Outside a step every cell has best +inf and from TRK_PRV_FROM_NONE; a step resets only the
 * cells it touched, so nothing proportional to the site is cleared per update. Cost and
 * origin share a cache line. */
typedef struct trk_prv_cell {
    float best;
    uint32_t from;
} trk_prv_cell_t;

#define TRK_PRV_FROM_NONE 0xFFFFFFFFu

/* Constant-velocity prediction of one kept path for the motion term: where it is expected
 * after this update's k steps and the weight 1 / (2 (k sigma)^2) of the squared miss
 * (w = 0: no velocity known yet, no term). */
typedef struct trk_prv_pred {
    float x, y, w;
} trk_prv_pred_t;

struct trk_scratch {
    uint32_t cap_cells;
    uint32_t reserved;
    trk_prv_cell_t *cell; /* [cap] */
    uint32_t *touched;    /* [cap + 1] cells reached in this step, in first-touch order */
    trk_prv_entry_t *fa;  /* [cap] frontier / candidate buffers */
    trk_prv_entry_t *fb;
    trk_prv_pred_t *pred; /* [cap] per kept path (a slot never holds more paths than cells) */
    uint32_t *prev;       /* [cap] per newly kept path: the cell of its parent */
};

/* Heading from the last estimates (seed eq. 3.5): current position minus the mean of the
 * previous K. Standing still keeps the last heading. */
typedef struct trk_prv_heading {
    float x[TRK_TRACKER_HEADING_K];
    float y[TRK_TRACKER_HEADING_K];
    uint32_t n;
    uint32_t pos;
    float h;
} trk_prv_heading_t;

struct trk_tracker {
    trk_tracker_cfg_t cfg;
    const trk_site_t *site;
    double cost_offset; /* the stored costs are relative to this, so float keeps precision */
    double banked_s;    /* silence banked by empty updates, applied at the next real one */
    double *slot_t;     /* [n_slots] time of the update held by each ring slot */
    float *cost;        /* [MP] costs of the newest slot's paths (relative) */
    float *wa;          /* [MP] soft-output weights of the paths in widx (n_w of them) */
    uint16_t *widx;     /* [MP] index in its slot of each weighted path or of its ancestor */
    uint32_t n_w;       /* weighted paths: the newest slot's within PRV_SOFT_MAX_NATS of the best */
    /* Cells are kept in 16 bits on sites of at most TRK_PRV_CELL16_MAX cells (cell16 = 1, the
     * *16 arrays are used), else in 32 (the *32 arrays): trk_prv_ring_cell() and friends. */
    uint32_t *prev32; /* [MP] cell of each newest path's parent (its end one update back) */
    uint16_t *prev16;
    uint32_t *slot_n;  /* [n_slots] paths in each slot */
    uint32_t *cells32; /* [n_slots * MP] end cell of every kept path */
    uint16_t *cells16;
    uint32_t cell16;
    uint16_t *parent16; /* [n_slots * MP] index of its path in the previous slot; in 8 bits */
    uint8_t *parent8;   /* (parent8, parent16 NULL) when MP <= TRK_PRV_PARENT8_MAX_PATHS */
    uint32_t n_slots;   /* lag + 1 */
    uint32_t head;      /* newest slot */
    uint32_t best;      /* cheapest path of the newest slot */
    uint32_t n_pending; /* updates whose smoothed position has not been emitted */
    uint32_t started;
    uint32_t last_k;  /* reach steps of the newest update; 0 right after a start */
    float sigma_db;   /* the RSS sigma in use (rss_sigma_auto: follows the readings) */
    double resid_db2; /* running mean of the per-reading squared difference at the best end */
    uint32_t n_resid; /* updates in resid_db2, at most 10 */
    trk_prv_heading_t h_rt;
    trk_prv_heading_t h_sm;
};

/* Largest cell count whose cells the ring stores in 16 bits. */
#define TRK_PRV_CELL16_MAX 65535u

/* Largest max_paths whose parent indices the ring stores in 8 bits. */
#define TRK_PRV_PARENT8_MAX_PATHS 255u

/* Index in the previous slot of ring entry i's parent path. */
static inline uint32_t trk_prv_parent(const trk_tracker_t *t, size_t i)
{
    return t->parent8 != NULL ? (uint32_t)t->parent8[i] : (uint32_t)t->parent16[i];
}

/* End cell of ring entry i (slot * MP + path). */
static inline uint32_t trk_prv_ring_cell(const trk_tracker_t *t, size_t i)
{
    return t->cell16 ? (uint32_t)t->cells16[i] : t->cells32[i];
}

/* Cell of newest path i's parent. */
static inline uint32_t trk_prv_prev_cell(const trk_tracker_t *t, size_t i)
{
    return t->cell16 ? (uint32_t)t->prev16[i] : t->prev32[i];
}

/* Validates counts and RSS values of a measurement. TRK_E_ARG on error. */
trk_status_t trk_prv_meas_check(const trk_meas_t *m);

/* Maps AP ids, adds offsets, drops readings outside [rss_min, rss_max] dBm (counted in
 * *n_implausible) and keeps the n_strongest (0 = all) readings of every tag that lie within
 * span_db of its strongest (+inf: all).
 * Returns the number of pairs written to pairs[TRK_PRV_MAX_PAIRS]. */
uint32_t trk_prv_pairs_build(const trk_site_t *site, const trk_meas_t *m, uint32_t n_strongest, float rss_min,
                             float rss_max, float span_db, trk_prv_pair_t *pairs, uint32_t *n_unknown,
                             uint32_t *n_implausible);

/* The pairs an update matches: trk_prv_pairs_build() with the tracker's settings, then the
 * n_nearest choice at best_cell (TRK_CELL_NONE: no track yet, a start's choice). */
uint32_t trk_prv_readings(const trk_tracker_cfg_t *cfg, const trk_site_t *site, const trk_meas_t *m,
                          uint32_t best_cell, trk_prv_pair_t *pairs, uint32_t *n_unknown,
                          uint32_t *n_implausible);

/* Basic fingerprinting over all cells; returns the best cell, its MSE [dB^2] in *mse. */
uint32_t trk_prv_basic_cell(const trk_site_t *site, const trk_prv_pair_t *pairs, uint32_t n, float missing_c,
                            double *mse);

/* Robust start cells around the cell fix (deduplicated, fix first); returns the count.
 * cells must hold 1 + 8 * levels entries. */
uint32_t trk_prv_start_around(const trk_site_t *site, uint32_t fix, uint32_t levels, float spacing_m,
                              uint32_t *cells);

/* Nearest cell of the floor to (x, y) (ties to the lowest index). *inside is 1 if the point
 * lies in that cell's grid square (sites without a grid map: within half a cell of its
 * centre in x and y). */
uint32_t trk_prv_locate(const trk_site_t *site, float x, float y, uint8_t floor, int *inside);

/* Prepares the readings of one update for the kernels (rss_term.h): the term's constants from
 * cfg at the RSS sigma in use, the rounded values, the groups of the packed kernel. */
void trk_prv_query_build(const trk_tracker_cfg_t *cfg, float sigma_db, const trk_prv_pair_t *pairs,
                         uint32_t np, trk_prv_query_t *q);

/* The RSS term [centi-dB^2] at cell: the query's sum, or with a compensation hook in cfg the
 * sum over pairs (q->np of them) shifted by the hook at (cell, prev_cell). */
float trk_prv_cost_sse(const trk_tracker_cfg_t *cfg, const trk_site_t *site, uint32_t cell,
                       uint32_t prev_cell, const trk_prv_pair_t *pairs, const trk_prv_query_t *q);

/* Readings whose difference at cell is beyond the clip (compensated like the cost), and in
 * *sse (when not NULL) the trk_prv_cost_sse() of the same cell: one compensation pass for
 * both statistics of the best end. */
uint32_t trk_prv_cost_clipped(const trk_tracker_cfg_t *cfg, const trk_site_t *site, uint32_t cell,
                              uint32_t prev_cell, const trk_prv_pair_t *pairs, const trk_prv_query_t *q,
                              float *sse);

/* The cell minimising trk_prv_cost_sse over the whole site, the compensation hook evaluated
 * with prev_cell == cell (ties to the lowest index): the basic fix every correction reaches. */
uint32_t trk_prv_cost_fix(const trk_tracker_cfg_t *cfg, const trk_site_t *site, const trk_prv_pair_t *pairs,
                          const trk_prv_query_t *q);

/* Output side (output.c): heading estimator, RT / best / smoothed positions, flush. */
void trk_prv_heading_reset(trk_prv_heading_t *h);
void trk_prv_publish(trk_tracker_t *t, trk_update_out_t *out);
uint32_t trk_prv_flush_into(trk_tracker_t *t, trk_position_t *pos);

/* Expansion (expand.c). The constant-velocity predictions of the kept paths for an update of
 * k steps into s->pred: the velocity per step is the path's last move over the last update's
 * steps; the allowed miss grows with k (sigma k), so a gap weakens the term instead of forcing
 * a long straight extrapolation. */
void trk_prv_predict(const trk_tracker_t *t, trk_scratch_t *s, uint32_t k);

/* Applies the reach relation once to in[0..nin): per reached cell the cheapest incoming cost
 * and its origin (s->cell). With motion set, each edge also pays the origin path's miss of
 * its constant-velocity prediction (the last step of an update). Returns the reached count
 * (cells in s->touched); the caller releases them with trk_prv_scratch_release(). */
uint32_t trk_prv_expand(const trk_site_t *site, trk_scratch_t *s, const trk_prv_entry_t *in, uint32_t nin,
                        int motion);

/* The k smallest of a[0..n) by (cost, cell) as the first k entries of the returned buffer: a
 * rearranged in place, or tmp (n spare entries; NULL: always in place) filled from a. */
trk_prv_entry_t *trk_prv_select(trk_prv_entry_t *a, uint32_t n, uint32_t k, trk_prv_entry_t *tmp);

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
static inline float trk_prv_sse_c(const trk_site_t *site, uint32_t c, const trk_prv_pair_t *p, uint32_t n,
                                  float missing_c)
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
