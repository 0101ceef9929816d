/**
 * @file trk/n2n.h
 * @brief Node-to-node calibration (issue 14 item 5): ceiling nodes sit at known positions and
 *        hear each other, so every node-to-node reading is a labelled survey point for free.
 *        Each AP's model parameters are fitted from what it hears from the other nodes.
 *
 * For receiver AP r and transmitting node t (another AP of the site), the residual
 * e_rt = (mean reading of t at r) - model(r at t's position and height) is fitted per r as
 *
 *     e_rt = offset_r - 10 dgamma_r log10(d_rt / d0)          (least squares over t)
 *
 * offset_r is the AP's level correction (receiver gain plus the nodes' transmit level
 * against the model's tx_dbm), dgamma_r its slope correction (the building's walls and
 * furniture the model lacks, on average, along the AP's paths). The slope is fitted only
 * when the AP hears enough nodes over a spread of distances (cfg.min_slope_nodes,
 * cfg.min_log_spread), else dgamma_r = 0 and offset_r is the mean residual.
 * trk_n2n_apply() corrects a radio map with the fits: map[c][r] += offset_r -
 * 10 dgamma_r log10(d(c, r) / d0) (3-D distance from the AP to the cell centre at the tag
 * height). Where nodes sit in rooms, their residuals are also room-level survey points:
 * trk_n2n_room_offsets() gives, per (room, AP), the mean residual of the nodes in that room
 * that the AP hears, and trk_n2n_apply() uses it instead of the AP's fit in that room. When the tags' radio differs from the nodes', the common level difference is the
 * device offset the tag calibration (trk/devcal.h) removes.
 *
 * Memory: one accumulator of 8 bytes per (receiver, transmitter) pair in a caller buffer
 * (trk_n2n_size()); no heap, no I/O.
 */
#ifndef TRK_N2N_H
#define TRK_N2N_H

#include <stddef.h>
#include <stdint.h>
#include "trk/status.h"
#include "trk/site.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Settings; trk_n2n_cfg_default() fills them. */
typedef struct trk_n2n_cfg {
    uint32_t min_reports;     /**< readings a (receiver, node) pair needs to count, >= 1 (default 3) */
    uint32_t min_nodes;       /**< nodes an AP must hear to get a fit, >= 1 (default 2) */
    uint32_t min_slope_nodes; /**< nodes needed for a slope fit, >= 3 (default 5) */
    float min_log_spread;     /**< spread (max - min) of log10 distance needed for a slope fit
                                   (default 0.3: distances a factor 2 apart) */
    float max_dgamma;         /**< |dgamma| is clamped to this (default 1.5) */
    float max_offset_db;      /**< |offset| is clamped to this [dB] (default 30) */
} trk_n2n_cfg_t;

/** Fit of one AP. */
typedef struct trk_n2n_fit {
    float offset_db;  /**< level correction [dB] (0 when not fitted) */
    float dgamma;     /**< slope correction (0 when not fitted or no slope fit) */
    float rmse_db;    /**< RMS residual of the fit over the nodes heard [dB] (NaN: no fit) */
    uint32_t n_nodes; /**< nodes heard with >= min_reports readings */
    uint8_t fitted;   /**< 1 if the AP has a fit (n_nodes >= min_nodes) */
    uint8_t slope;    /**< 1 if dgamma was fitted */
} trk_n2n_fit_t;

/** Opaque accumulator; lives at the start of the caller's buffer. */
typedef struct trk_n2n trk_n2n_t;

/** Fills @p cfg with the defaults listed in trk_n2n_cfg_t. NULL is ignored. */
void trk_n2n_cfg_default(trk_n2n_cfg_t *cfg);

/**
 * @brief Bytes of an accumulator for @p site.
 * @return TRK_OK; TRK_E_ARG for NULL
 */
trk_status_t trk_n2n_size(const trk_site_t *site, size_t *bytes);

/**
 * @brief Creates an empty accumulator in @p buf for @p site (kept by pointer: must outlive it).
 * @param buf caller memory aligned to 8 bytes; @param len >= trk_n2n_size()
 * @return TRK_OK; TRK_E_ARG for NULL, misalignment or a site without APs; TRK_E_NOMEM if short
 */
trk_status_t trk_n2n_init(void *buf, size_t len, const trk_site_t *site, trk_n2n_t **out);

/**
 * @brief Counts one reading: AP @p rx_id heard node @p tx_id at @p rss_dbm.
 * @return TRK_OK; TRK_E_ARG for NULL or a non-finite value beyond TRK_MEAS_MAX_ABS_DBM;
 *         TRK_E_NOTFOUND if an id is not an AP of the site or rx_id == tx_id (not counted)
 */
trk_status_t trk_n2n_add(trk_n2n_t *n, uint32_t rx_id, uint32_t tx_id, float rss_dbm);

/** Readings counted so far (all pairs). */
uint64_t trk_n2n_count(const trk_n2n_t *n);

/**
 * @brief Fits every AP (see the file comment).
 * @param n accumulator; @param cfg settings; @param fits [n_aps] receives the fits
 * @param n_fitted if not NULL, receives the APs with a fit
 * @return TRK_OK; TRK_E_ARG for NULL or bad settings; errors of trk_site_model_rss()
 *         (a site without geometry)
 */
trk_status_t trk_n2n_fit(const trk_n2n_t *n, const trk_n2n_cfg_t *cfg, trk_n2n_fit_t *fits,
                         uint32_t *n_fitted);

/**
 * @brief Room-level residuals: room_off[room * n_aps + r] = mean over the nodes t in that
 *        room (the room of t's cell) that AP r heard with >= cfg->min_reports readings of
 *        their residual e_rt (a room whose deviation the AP sees through the nodes there);
 *        NaN where no such node exists. The AP's own node is not used (it hears nothing
 *        from itself).
 * @param n accumulator; @param cfg settings (min_reports); @param room_off [n_rooms * n_aps]
 * @param n_set if not NULL, receives the (room, AP) pairs set
 * @return TRK_OK; TRK_E_ARG for NULL or bad settings; errors of trk_site_model_rss()
 */
trk_status_t trk_n2n_room_offsets(const trk_n2n_t *n, const trk_n2n_cfg_t *cfg, float *room_off,
                                  uint32_t *n_set);

/**
 * @brief Writes @p site's map corrected by @p fits into @p rss: per cell and AP the room
 *        residual of @p room_off where it is set (not NaN), else the AP's fit (APs without a
 *        fit and TRK_RSS_NONE entries are copied unchanged; values rounded to 0.01 dB and
 *        kept off TRK_RSS_NONE).
 * @param site site; @param fits [n_aps]; @param room_off [n_rooms * n_aps] from
 *        trk_n2n_room_offsets(), or NULL (the fits only)
 * @param rss [n_cells * n_aps], must not alias site->rss
 * @return TRK_OK; TRK_E_ARG for NULL, aliasing or a non-finite fit
 */
trk_status_t trk_n2n_apply(const trk_site_t *site, const trk_n2n_fit_t *fits, const float *room_off,
                           int16_t *rss);

#ifdef __cplusplus
}
#endif
#endif /* TRK_N2N_H */
