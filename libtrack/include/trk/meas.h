/**
 * @file trk/meas.h
 * @brief One measurement of one entity: what the aggregator hands to a tracker update.
 *
 * An entity (a person or an asset) wears one or more tags; in one update window every tag
 * was heard by some APs with a mean RSS each. The tracker and the baselines match all
 * (tag, AP) pairs against the radio map (seed eq. 2.2 for one tag, eq. 3.4 for several).
 * The type has a fixed size (trk/tracker_opt.h), so it can live on the stack of a small board.
 *
 * "seed": the thesis this library implements; full citation and equation table in
 * docs/references.md.
 */
#ifndef TRK_MEAS_H
#define TRK_MEAS_H

#include <stdint.h>
#include "trk/tracker_opt.h"
#include "trk/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Largest accepted |RSS| [dBm]; beyond it a value is a caller error (keeps every squared
 *  difference finite in float). */
#define TRK_MEAS_MAX_ABS_DBM 1000.0f

/** The mean RSS of one tag at one AP during the update window. */
typedef struct trk_meas_ap {
    uint32_t
        ap_id; /**< AP id as on the wire (trk_ap_t::id); ids unknown to the site are ignored and counted */
    float rss_dbm; /**< mean RSS [dBm]; finite with |rss_dbm| <= TRK_MEAS_MAX_ABS_DBM */
} trk_meas_ap_t;

/** What the APs heard from one tag. */
typedef struct trk_meas_tag {
    uint64_t tag_id; /**< tag address as on the wire, all 64 bits (an EUI-64,
                                               a BLE MAC or a short address): keys the per-tag
                                               calibration and the body binding */
    uint32_t n_aps;  /**< valid entries of ap[], <= TRK_MAX_MEAS_APS */
    trk_meas_ap_t
        ap[TRK_MAX_MEAS_APS]; /**< any order; the strongest are selected by the user of the measurement */
} trk_meas_tag_t;

/** One measurement of one entity. n_tags == 0 (or no known AP at all) is an empty measurement. */
typedef struct trk_meas {
    uint32_t entity; /**< entity id (informative; positions carry the tracker's entity) */
    uint32_t n_tags; /**< valid entries of tags[], <= TRK_MAX_TAGS */
    double t;        /**< time of the window [s], copied to the positions */
    trk_meas_tag_t tags[TRK_MAX_TAGS];
} trk_meas_t;

/** Sets @p m to an empty measurement of @p entity at time @p t. @p m must not be NULL. */
void trk_meas_clear(trk_meas_t *m, uint32_t entity, double t);

/**
 * @brief Appends one (AP, RSS) reading to tag slot @p tag of @p m, opening the slot if needed.
 * @param m        measurement; not NULL
 * @param tag      tag slot index (< TRK_MAX_TAGS); slots up to @p tag are opened (n_tags grows)
 * @param tag_id   wire id stored in the slot (all 64 bits)
 * @param ap_id    AP wire id
 * @param rss_dbm  RSS [dBm]
 * @return TRK_OK; TRK_E_ARG if @p m is NULL or |@p rss_dbm| > TRK_MEAS_MAX_ABS_DBM (or NaN);
 *         TRK_E_RANGE if @p tag >= TRK_MAX_TAGS or the slot already holds TRK_MAX_MEAS_APS readings.
 */
trk_status_t trk_meas_add(trk_meas_t *m, uint32_t tag, uint64_t tag_id, uint32_t ap_id, float rss_dbm);

#ifdef __cplusplus
}
#endif
#endif /* TRK_MEAS_H */
