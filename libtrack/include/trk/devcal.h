/**
 * @file trk/devcal.h
 * @brief Fast device-offset calibration: the tag's RSS offset estimated jointly with its
 *        position from the first window on (issue 14 item 1).
 *
 * The histogram calibration of trk/calib.h needs a few hundred readings spread over the
 * building before its quantiles mean anything. This estimator needs none: for every window
 * and every candidate offset b on a fixed grid it finds the cell that explains the window
 * best after adding b to the readings, and accumulates that best cost. The offset that
 * minimises the accumulated profile is the estimate:
 *
 *     P(b) = sum over windows w of  min over cells c of  sum over pairs i of
 *            min((rss_wi + b - ref_ci)^2, clip^2) / (2 sigma^2)        [nats]
 *
 * (a profile likelihood: the position is a nuisance parameter re-optimised per window).
 * One window of k APs already pins b to a few dB when k >= 4, because a common offset and
 * a displacement change the k readings in different ways (the RSS differences between APs
 * do not depend on b). The estimate refines with every window; with `forget` < 1 old
 * windows fade, so a tag whose battery or mounting changes is followed.
 *
 * Readings: the AP's offset_db is added (as in the tracker), unknown AP ids are skipped,
 * a map entry TRK_RSS_NONE is compared as missing_rss_dbm (as in the tracker).
 * Cost per window and tag: O(n_cells * (pairs + candidates)) with the clip at 0, and
 * O(n_cells * pairs * candidates) with a clip (default).
 *
 * The state has a fixed size (no heap, no I/O): one per tag in static memory.
 */
#ifndef TRK_DEVCAL_H
#define TRK_DEVCAL_H

#include <stdint.h>
#include "trk/status.h"
#include "trk/site.h"
#include "trk/meas.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Candidate offsets at most (compile-time size of the profile). */
#define TRK_DEVCAL_MAX_CAND 121u

/** Settings; trk_devcal_cfg_default() fills them. */
typedef struct trk_devcal_cfg {
    float min_db;          /**< smallest candidate offset [dB] (default -40) */
    float max_db;          /**< largest candidate offset [dB] (default +40) */
    float step_db;         /**< candidate spacing [dB], > 0 (default 1); at most
                                TRK_DEVCAL_MAX_CAND candidates: (max - min) / step + 1 */
    float sigma_db;        /**< RSS noise of one window reading [dB], > 0 (default 4): scales the
                                profile to nats, so spread_db is meaningful */
    float clip_db;         /**< per-reading difference beyond which the penalty stops growing
                                [dB]; 0 = plain quadratic (default 12: one reflected or shadowed
                                reading must not move the offset) */
    float missing_rss_dbm; /**< reference where the map holds TRK_RSS_NONE (default -100) */
    uint32_t min_pairs;    /**< windows with fewer known APs are not used, >= 2 (default 3: with
                                two APs offset and position are confounded) */
    uint32_t n_strongest;  /**< readings used per window, strongest first; 0 = all (default 0) */
    float floor_dbm;       /**< the receivers' sensitivity in raw readings [dBm]: a packet below
                                it is not heard, so a reading near it is biased high; the
                                reference of a candidate b is then max(ref, floor_dbm + b)
                                (what a raw reading can show). <= -1000 = no floor (default) */
    float forget;          /**< the profile is multiplied by this before each window, in (0, 1]
                                (default 1: all windows weigh alike) */
} trk_devcal_cfg_t;

/** Estimator state of one device (tag). Treat as opaque except through the calls below. */
typedef struct trk_devcal {
    trk_devcal_cfg_t cfg;
    uint32_t n_cand;                 /**< candidates on the grid */
    uint32_t n_windows;              /**< windows used */
    uint32_t n_skipped;              /**< windows skipped (fewer than min_pairs known APs) */
    uint8_t has_prior;               /**< 1 after trk_devcal_prior() */
    float prof[TRK_DEVCAL_MAX_CAND]; /**< accumulated profile [nats] per candidate */
} trk_devcal_t;

/** Result of trk_devcal_get(). calibrated RSS = RSS + offset_db. */
typedef struct trk_devcal_est {
    float offset_db;    /**< the estimate (parabolic refinement between grid points) [dB] */
    float spread_db;    /**< its standard deviation from the profile's curvature [dB]
                             (likelihood-based: small once the profile is sharply peaked) */
    uint32_t n_windows; /**< windows behind it */
    uint8_t at_edge;    /**< 1 if the minimum lies on the grid's edge: the true offset may be
                             outside [min_db, max_db] (widen it) */
} trk_devcal_est_t;

/** Fills @p cfg with the defaults listed in trk_devcal_cfg_t. NULL is ignored. */
void trk_devcal_cfg_default(trk_devcal_cfg_t *cfg);

/**
 * @brief Initialises @p d with the settings @p cfg (copied) and an empty profile.
 * @return TRK_OK; TRK_E_ARG for NULL or a value outside its documented range;
 *         TRK_E_RANGE if the grid has more than TRK_DEVCAL_MAX_CAND candidates
 */
trk_status_t trk_devcal_init(trk_devcal_t *d, const trk_devcal_cfg_t *cfg);

/** Forgets every window (keeps the settings). NULL is ignored. */
void trk_devcal_reset(trk_devcal_t *d);

/**
 * @brief Replaces the profile with a quadratic prior centred at @p offset_db: what a
 *        restart restores from a saved calibration, so the first windows are corrected
 *        with it and later windows refine it. The prior weighs as much as windows whose
 *        profile would have the standard deviation @p spread_db; n_windows becomes 0.
 * @param d estimator; @param offset_db centre [dB], finite
 * @param spread_db its standard deviation [dB], > 0 (a larger value lets new windows move
 *        the estimate sooner)
 * @return TRK_OK; TRK_E_ARG for NULL or non-finite / non-positive values
 */
trk_status_t trk_devcal_prior(trk_devcal_t *d, float offset_db, float spread_db);

/**
 * @brief Adds the readings of tag slot @p tag of @p m (one window) to the profile.
 * @param d     estimator
 * @param site  site with its radio map
 * @param m     measurement (values as for trk_tracker_update())
 * @param tag   tag slot (< m->n_tags)
 * @param used  if not NULL, receives 1 if the window was used, 0 if it had fewer than
 *              cfg.min_pairs known APs (counted in n_skipped)
 * @return TRK_OK; TRK_E_ARG for NULL, tag >= m->n_tags, n_aps > TRK_MAX_MEAS_APS, a
 *         non-finite reading or a site without cells or map
 */
trk_status_t trk_devcal_add(trk_devcal_t *d, const trk_site_t *site, const trk_meas_t *m, uint32_t tag,
                            uint8_t *used);

/**
 * @brief The current estimate.
 * @return TRK_OK; TRK_E_ARG for NULL; TRK_E_EMPTY before the first used window and without a
 *         prior (out unchanged)
 */
trk_status_t trk_devcal_get(const trk_devcal_t *d, trk_devcal_est_t *out);

#ifdef __cplusplus
}
#endif
#endif /* TRK_DEVCAL_H */
