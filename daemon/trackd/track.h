/**
 * @file track.h
 * @brief Tracking glue: the loaded site, one libtrack tracker per entity, positions out.
 *
 * A tracker is created when an entity's first measurement arrives and freed when the
 * registry drops the entity after its silence timeout (its pending smoothed positions are
 * flushed first), so memory follows the number of entities actually in the building.
 * Without a site (config `site:` empty) nothing is tracked: measurements only.
 */
#ifndef TRKD_TRACK_H
#define TRKD_TRACK_H

#include <stddef.h>
#include <stdint.h>
#include "emit.h"
#include "registry.h"
#include "trk/body.h"
#include "trk/compile.h"
#include "trk/tracker.h"

#define TRKD_HIST (TRK_TRACKER_MAX_LAG + 2)

struct trkd_site_plan;

typedef struct trkd_track {
    void *site_buf;
    struct trkd_site_plan *plan; /**< site JSON compiled at start: the plan the tables point into */
    trk_site_store_t store;
    const trk_site_t *site;   /**< NULL: no tracking */
    void *scratch_buf;
    trk_scratch_t *scratch;
    trk_tracker_cfg_t cfg;
    size_t tracker_size;
    trk_position_t *sm;       /**< [sm_cap] smoothed output buffer */
    uint32_t sm_cap;
    trkd_emit_t *emit;
    uint32_t body_model;      /**< trk_body_model_t for every entity */
    float body_comp_db;
    trk_body_table_t *tables; /**< [TRK_MOUNT_COUNT] parametric default tables (model table) */
    uint64_t updates, created, dropped, errors;
    unsigned live;            /**< trackers allocated now */
} trkd_track_t;

/**
 * @brief Loads the site (if @p site_path is not "") and sizes the trackers. A path ending in
 *        ".json" or ".yaml" is a site JSON (docs/site-format.md), compiled here at start
 *        (the gateway compiles it itself); anything else is a compiled site file.
 * @return TRK_OK; TRK_E_IO (cannot read the file); errors of trk_sitefile_load(),
 *         trk_tracker_mem_size(); TRK_E_NOMEM. A message is written to err.
 */
trk_status_t trkd_track_init(trkd_track_t *tr, const char *site_path, const trk_tracker_cfg_t *cfg,
                             trkd_emit_t *emit, char *err, size_t errlen);

/**
 * @brief Sets the body-shadow compensation (seed ch. 3) applied to every entity whose tags
 *        name a body position: model none (calibration offsets only), ou (eq. 3.8) or table
 *        (parametric default table of each mount, eq. 3.9). Call after init.
 * @return TRK_OK; TRK_E_ARG for a bad model or range; TRK_E_NOMEM.
 */
trk_status_t trkd_track_set_body(trkd_track_t *tr, uint32_t model, float comp_db);

/** @brief One measurement of entity @p e (registry callback). */
void trkd_track_meas(trkd_track_t *tr, trkd_entity_t *e, int64_t t_us, const trk_meas_t *m);

/** @brief Entity dropped: flush its smoothed positions and free its tracker. */
void trkd_track_drop(trkd_track_t *tr, trkd_entity_t *e);

/** @brief Frees the site and the scratch area (trackers must have been dropped). */
void trkd_track_free(trkd_track_t *tr);

#endif /* TRKD_TRACK_H */
