/**
 * @file trk/radio.h
 * @brief Path loss models and model RSS at arbitrary points of a loaded site.
 *
 * The formulas are public so tests and tools can check them against hand-computed
 * numbers; trk_site_model_rss() is what the simulator calls (through cffi) to generate
 * RSS along continuous trajectories. Distances are 3-D (AP height, tag height, floor
 * elevations); walls and doors are crossed in the 2-D plan.
 *
 * "seed": the thesis this library implements; full citation and equation table in
 * docs/references.md.
 */
#ifndef TRK_RADIO_H
#define TRK_RADIO_H

#include <stdint.h>
#include "trk/status.h"
#include "trk/site.h"
#include "trk/plan.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Number of lambda values swept by the dominant-path search (see docs/site.md). */
#define TRK_DP_LAMBDAS 10

/** Survey fit of one AP: RSS(d) = tx - (pl0_db + 10 gamma log10(d / d0)). */
typedef struct trk_ap_fit {
    float pl0_db;    /**< fitted path loss at d0 [dB] */
    float gamma;     /**< fitted exponent */
    float rmse_db;   /**< RMS residual of the fit [dB] */
    uint32_t n_used; /**< survey points that heard the AP */
} trk_ap_fit_t;

/**
 * Dominant-path label of one (AP, door node, lambda): the best path from the AP to the
 * node found when minimising additive loss + lambda * length.
 */
typedef struct trk_dp_label {
    float len_m;  /**< path length [m] (2-D), or < 0 if unreachable */
    float add_db; /**< wall + interaction losses along the path [dB] */
    float dir_x;  /**< unit direction of the last leg (for the next interaction) */
    float dir_y;
} trk_dp_label_t;

/** Model state needed by trk_site_model_rss() besides the geometry. */
typedef struct trk_radio_aux {
    const trk_ap_fit_t *fit;         /**< [n_aps] survey fits (survey model), else NULL */
    const trk_survey_t *survey;      /**< survey points (survey model), else NULL */
    const float *resid;              /**< [n_points * n_aps] fit residual [dB], NaN = none */
    uint32_t n_dp_nodes;             /**< dominant path: door nodes (= plan doors) */
    const trk_dp_label_t *dp_labels; /**< [n_aps * n_dp_nodes * TRK_DP_LAMBDAS] or NULL */
} trk_radio_aux_t;

/** @brief Free-space path loss (seed eq. 2.5) [dB]; d clamped to >= 1e-3 m. */
float trk_pl_free_space(float d_m, float freq_mhz);

/**
 * @brief Seed two-slope model (eq. 4.3): PL0 + 10 n1 log10 d up to d_br, beyond it
 *        PL0 + 10 n2 log10 d + 10 (n1 - n2) log10 d_br (= -32 dB for the seed's 2/5.2/10 m),
 *        so the curve is continuous at d_br.
 */
float trk_pl_seed_two_slope(float d_m, const trk_radio_params_t *p);

/** @brief IEEE 802.11 TGn: FSPL(d) up to d_bp, then FSPL(d_bp) + 35 log10(d / d_bp). */
float trk_pl_tgn(float d_m, const trk_radio_params_t *p);

/** @brief Log-distance: PL0 + 10 gamma log10(d / d0). */
float trk_pl_log_distance(float d_m, const trk_radio_params_t *p);

/**
 * @brief Sum of wall and door losses crossed by the straight segment a -> b on a floor.
 *
 * A crossing of a wall inside a door opening costs the door's material instead of the
 * wall's; a door segment is counted once even where two collinear walls meet under it.
 * @param plan the geometry; @param floor floor index; @param a,b end points
 * @return loss [dB] (0 if nothing is crossed)
 */
float trk_plan_segment_loss(const trk_plan_t *plan, uint32_t floor, const trk_pt_t *a, const trk_pt_t *b);

/**
 * @brief Model RSS of AP @p ap at an arbitrary point, from a loaded or compiled site.
 *
 * Uses the site's model (plan->radio.model) exactly as the radio map was built, so at a
 * cell centre and the tag height it reproduces the map value (before centi-dBm rounding).
 * @param site loaded site (must have plan and aux, as produced by the compiler or loader)
 * @param ap   AP index (0 .. n_aps-1), not the id
 * @param x,y  position [m]; @param z height above the floor [m]; @param floor floor index
 * @param rss_dbm receives the RSS [dBm] (may be below none_below_dbm; no cut-off applied)
 * @return TRK_OK; TRK_E_ARG for NULL, ap or floor out of range, or a site without geometry
 */
trk_status_t trk_site_model_rss(const trk_site_t *site, uint32_t ap, float x, float y, float z,
                                uint32_t floor, float *rss_dbm);

#ifdef __cplusplus
}
#endif
#endif /* TRK_RADIO_H */
