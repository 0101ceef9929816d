/**
 * @file nodecal.h
 * @brief trackd's node-to-node calibration (config `calibration.node_reports`, docs/learning.md
 *        "Node-to-node calibration"): frames whose transmitter is a ceiling node of the site
 *        (tag address == an AP id) are node-to-node readings, not tags. They are collected,
 *        each AP's level and slope, and the rooms that hold nodes, are fitted from them
 *        (trk/n2n.h) every `node_fit_every` seconds, and the trackers switch to the
 *        corrected map between two updates.
 */
#ifndef TRKD_NODECAL_H
#define TRKD_NODECAL_H

#include <stdint.h>
#include "trk/n2n.h"
#include "trk/site.h"
#include "trk/status.h"

typedef struct trkd_nodecal {
    const trk_site_t *site;  /**< the trackers' site (its rss is switched to `rss`) */
    const int16_t *base_rss; /**< the map before any correction */
    void *buf;
    trk_n2n_t *acc;
    int16_t *rss;        /**< [n_cells * n_aps] the corrected map, once fitted */
    trk_n2n_fit_t *fits; /**< [n_aps] the live fits */
    float *room_off;     /**< [n_rooms * n_aps] room residuals (trk_n2n_room_offsets()) */
    int slope;           /**< 1: fit the slope too (trk_n2n_cfg_t defaults), 0: levels only */
    int64_t every_us, next_us;
    uint64_t fitted_count; /**< readings behind the live fits */
    uint64_t readings;     /**< node-to-node readings taken */
} trkd_nodecal_t;

/**
 * @brief Sets up the collection for @p site (its rss is read now as the base map; later the
 *        module points site->rss at its corrected copy: the caller's site must be writable,
 *        which trackd's own store is).
 * @return TRK_OK; TRK_E_NOMEM; TRK_E_ARG
 */
trk_status_t trkd_nodecal_init(trkd_nodecal_t *n, trk_site_t *site, double every_s, int slope);

/** @brief 1 if (ap, tag) is a node-to-node reading (taken); 0 if the tag is not a node. */
int trkd_nodecal_frame(trkd_nodecal_t *n, uint32_t ap, uint64_t tag, float rss_dbm);

/**
 * @brief Fits the map when due (between two tracker updates only) and, with @p apply, switches
 *        site->rss to the corrected map; without it (a learner owns the trackers' map) the
 *        caller takes the corrected map from n->rss.
 * @return 1 when a new corrected map is in n->rss, 0 otherwise
 */
int trkd_nodecal_tick(trkd_nodecal_t *n, trk_site_t *site, int64_t now_us, int apply);

/** @brief Frees the buffers (the caller points its site back at its own map first). */
void trkd_nodecal_free(trkd_nodecal_t *n);

#endif /* TRKD_NODECAL_H */
