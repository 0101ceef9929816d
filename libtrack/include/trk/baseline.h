/**
 * @file trk/baseline.h
 * @brief Stateless baselines the tracker is compared with: basic fingerprinting (seed eq.
 * 3.1/3.2, the "Basic" of ch. 2) and weighted least squares (seed eq. 4.17).
 *
 * Both scan every cell of the site (O(n_cells * pairs)), use the n_strongest APs of every
 * tag, add the site's per-AP offset to measured RSS and use missing_rss_dbm where the radio
 * map holds TRK_RSS_NONE, exactly like the tracker's cost.
 *
 * "seed": the thesis this library implements; full citation and equation table in
 * docs/references.md.
 */
#ifndef TRK_BASELINE_H
#define TRK_BASELINE_H

#include <stdint.h>
#include "trk/status.h"
#include "trk/site.h"
#include "trk/meas.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Settings of the baselines. */
typedef struct trk_baseline_cfg {
    uint32_t n_strongest;  /**< APs used per tag (strongest first); 0 = all heard (default 10, the seed's) */
    float missing_rss_dbm; /**< reference where the radio map has TRK_RSS_NONE (default -100) */
} trk_baseline_cfg_t;

/** The result of a baseline: the best cell and its cost. */
typedef struct trk_fix {
    double cost;            /**< basic: MSE [dB^2] (eq. 3.1); WLS: the eq. 4.17 value [dB] */
    uint32_t cell;          /**< best cell (lowest index among equal costs) */
    float x;                /**< cell centre [m] */
    float y;                /**< [m] */
    uint16_t room;          /**< room index or TRK_ROOM_NONE */
    uint8_t floor;          /**< floor index */
    uint8_t reserved;       /**< 0 */
    uint32_t n_pairs;       /**< (tag, AP) pairs used */
    uint32_t n_unknown_aps; /**< readings ignored (AP id not in the site) */
} trk_fix_t;

/** Fills @p cfg with the defaults. @p cfg must not be NULL. */
void trk_baseline_cfg_default(trk_baseline_cfg_t *cfg);

/**
 * @brief Basic fingerprinting: the cell minimising the MSE over all pairs (eq. 3.1, 3.2).
 * @param site  site with n_cells >= 1
 * @param cfg   settings, or NULL for the defaults
 * @param m     measurement
 * @param out   result
 * @return TRK_OK; TRK_E_ARG for NULL pointers, an empty site, invalid cfg or measurement
 *         (RSS NaN or beyond TRK_MEAS_MAX_ABS_DBM, counts above the maxima); TRK_E_EMPTY if no pair is usable.
 */
trk_status_t trk_baseline_basic(const trk_site_t *site, const trk_baseline_cfg_t *cfg, const trk_meas_t *m,
                                trk_fix_t *out);

/**
 * @brief Weighted least squares (eq. 4.17): argmin over cells of
 * sqrt(sum_i w_i (RSS_meas_i - RSS_ref_i)^2) with w_i = 1 / max(|RSS_meas_i|, 1 dB), the
 * seed's rule for negative dBm values (stronger signals weigh more).
 * @return as trk_baseline_basic().
 */
trk_status_t trk_baseline_wls(const trk_site_t *site, const trk_baseline_cfg_t *cfg, const trk_meas_t *m,
                              trk_fix_t *out);

#ifdef __cplusplus
}
#endif
#endif /* TRK_BASELINE_H */
