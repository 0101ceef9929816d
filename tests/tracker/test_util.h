/* Shared helpers of the tracker tests: deterministic noise and measurements from cells. */
#ifndef TRK_TEST_TRACKER_UTIL_H
#define TRK_TEST_TRACKER_UTIL_H

#include <math.h>
#include <stdint.h>
#include "trk/meas.h"
#include "trk/tracker.h"
#include "synth_site.h"

typedef struct {
    uint64_t s;
} rng_t;

static inline double rng_u01(rng_t *r)
{
    r->s = r->s * 6364136223846793005ull + 1442695040888963407ull;
    return ((double)(r->s >> 11) + 0.5) / 9007199254740992.0;
}

static inline double rng_gauss(rng_t *r)
{
    double u = rng_u01(r), v = rng_u01(r);
    return sqrt(-2.0 * log(u)) * cos(6.283185307179586 * v);
}

/* A measurement of one tag at point (x, y): the model RSS of every AP plus noise. */
static inline void meas_at(const synth_site_t *s, float x, float y, double sigma, rng_t *r, double t,
                           trk_meas_t *m)
{
    uint32_t a;
    trk_meas_clear(m, 7, t);
    for (a = 0; a < s->site.n_aps && a < TRK_MAX_MEAS_APS; a++) {
        double v = synth_rss_dbm(s, a, x, y) + (sigma > 0.0 ? sigma * rng_gauss(r) : 0.0);
        (void)trk_meas_add(m, 0, 1, s->aps[a].id, (float)v);
    }
}

/* A noiseless measurement equal to the radio map at cell c (all APs). */
static inline void meas_cell(const synth_site_t *s, uint32_t c, double t, trk_meas_t *m)
{
    uint32_t a;
    trk_meas_clear(m, 7, t);
    for (a = 0; a < s->site.n_aps && a < TRK_MAX_MEAS_APS; a++) {
        (void)trk_meas_add(m, 0, 1, s->aps[a].id,
                           (float)s->rss[(size_t)c * s->site.n_aps + a] / (float)TRK_RSS_SCALE);
    }
}

/* The tracker as the seed defines it (ch. 2): path cost = sum of the updates' MSE [dB^2],
 * output = the best path's cells, no motion term, no clipping, every reading plausible, the
 * 10 strongest APs. The tests of the Viterbi machinery (gaps, restarts, offline equivalence,
 * pruning) check it exactly; the v2 defaults are tested in test_tracker_v2.c. sigma = 1/sqrt(2)
 * makes the RSS term in nats equal the MSE. */
static inline void cfg_classic(trk_tracker_cfg_t *cfg)
{
    trk_tracker_cfg_default(cfg);
    cfg->n_strongest = 10;
    cfg->n_nearest = 0;
    cfg->rss_norm = TRK_RSS_NORM_MEAN;
    cfg->rss_sigma_db = 0.70710678f;
    cfg->rss_sigma_auto = 0;
    cfg->rss_clip_sigma = 0.0f;
    cfg->motion_sigma_m = 0.0f;
    cfg->rss_min_dbm = -1000.0f;
    cfg->rss_max_dbm = 1000.0f;
    cfg->rss_floor_dbm = -1000.0f;
    cfg->soft_rt = 0;
    cfg->soft_smoothed = 0;
}

#endif
