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
#include "config.h"
#include "emit.h"
#include "nodecal.h"
#include "registry.h"
#include "trk/body.h"
#include "trk/compile.h"
#include "trk/tracker.h"

struct trkd_site_plan;
struct trkd_relearn;
struct trkd_tagcal;

typedef struct trkd_track {
    void *site_buf;
    struct trkd_site_plan *plan; /**< site JSON compiled at start: the plan the tables point into */
    trk_site_store_t store;
    const trk_site_t *site; /**< NULL: no tracking */
    void *scratch_buf;
    trk_scratch_t *scratch;
    trk_tracker_cfg_t cfg;
    size_t tracker_size; /**< trk_tracker_mem_size_site() */
    size_t entity_size;  /**< an entity's tracking state: tracker and history */
    size_t body_size;    /**< and this more for an entity with body compensation state */
    trk_position_t *sm;  /**< [sm_cap] smoothed output buffer */
    uint32_t sm_cap;
    trkd_emit_t *emit;
    uint32_t body_model; /**< trk_body_model_t for every entity */
    float body_comp_db;
    trk_body_table_t *tables; /**< [TRK_MOUNT_COUNT] parametric default tables (model table) */
    void *geom_buf;           /**< memory of geom */
    const trk_body_geom_t
        *geom;      /**< angles of every (cell, AP) for the mounts' heights (model table), or NULL */
    void *fine_buf; /**< memory of fine */
    const trk_body_fine_t *fine; /**< the mounts' tables on fine grids over geom (model table), or NULL */
    uint64_t updates, created, dropped, errors;
    uint64_t implausible;          /**< readings the trackers dropped as implausible (rss_min/rss_max) */
    uint64_t clipped;              /**< pairs whose difference at the best cell exceeded rss_clip */
    trk_meas_t adj;                /**< a measurement with the fixed offsets of tags without a body applied */
    unsigned live;                 /**< trackers allocated now */
    size_t site_len;               /**< bytes of a loaded site file (0: compiled from JSON) */
    char site_name[TRKD_PATH_MAX]; /**< the site path, for the learned file's provenance */
    /* learning (trkd_track_learn_init); NULL learn = off */
    struct trkd_relearn *learn;
    trk_meas_t *cal; /**< the calibrated copy handed to the trackers */
    int64_t learn_every_us, learn_next_us;
    int learn_blocking;
    int learn_running; /**< a worker is learning */
    int learn_rebase;  /**< a node-to-node correction waits for the worker to finish */
    uint64_t relearns, switches;
    /* per-tag calibration (trkd_track_calib_init); NULL = no site */
    struct trkd_tagcal *tagcal;
    trk_meas_t *tcm;      /**< the tag-calibrated copy */
    int calib_joint;      /**< readings are corrected by tagcal (learning calibrates none) */
    trkd_nodecal_t nodes; /**< node-to-node calibration (nodes.acc NULL = off) */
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

/** @brief 1 if entity @p e needs body state: a tag with a body position, or a body model
 *         (which applies to every entity, trk_body_active()). Without it no hook is installed. */
int trkd_track_body_needed(const trkd_track_t *tr, const trkd_entity_t *e);

/** @brief Fills @p body for entity @p e (its tags' mounts and offsets, the shared tables,
 *         geometry and grids) and installs its hook into @p cfg (none if nothing is active;
 *         settings it rejects are logged and tracked without). */
void trkd_track_body_setup(const trkd_track_t *tr, const trkd_entity_t *e, trk_body_t *body,
                           trk_tracker_cfg_t *cfg);

/** @brief Frees the tables, geometry and grids (trkd_track_free() calls it). */
void trkd_track_body_free(trkd_track_t *tr);

/**
 * @brief Starts collecting for re-learning (docs/learning.md) after trkd_track_init(); the
 *        trackers read the learner's live map from now on (the base map until a switch).
 *        Does nothing when learning is off or no site is loaded.
 * @param lc     the `learning:` settings
 * @param create 0: only check that learning can run on this site (--check-config)
 * @return TRK_OK; TRK_E_ARG (settings the module rejects); TRK_E_NOMEM. A message is in err.
 */
trk_status_t trkd_track_learn_init(trkd_track_t *tr, const trkd_learn_cfg_t *lc, int create, char *err,
                                   size_t errlen);

/**
 * @brief Sets up the per-tag calibration (config `calibration:`, tagcal.h) after
 *        trkd_track_init() and before trkd_track_learn_init(). Does nothing without a site.
 * @param cc     the `calibration:` settings
 * @param create 0: only check the state directory and its file (--check-config): a corrupt
 *               state file is an error there; at a real start it is logged and ignored
 * @return TRK_OK; TRK_E_IO, TRK_E_FORMAT, TRK_E_VERSION, TRK_E_STATE (check only, see
 *         trkd_tagcal_check_state()); TRK_E_NOMEM. A message is in err.
 */
trk_status_t trkd_track_calib_init(trkd_track_t *tr, const trkd_calib_cfg_t *cc, int create, char *err,
                                   size_t errlen);

/**
 * @brief A decoded frame: 1 if it is a node-to-node reading (calibration.node_reports: its
 *        transmitter is an AP of the site) and was taken, 0 if it is for the registry.
 */
int trkd_track_node_frame(trkd_track_t *tr, uint32_t ap, uint64_t tag, float rss_dbm);

/**
 * @brief Runs the re-learning timer at gateway time @p now_us (and saves the tag calibration
 *        state when due): starts a re-learn when due
 *        (on the worker thread, or blocking), and applies a finished worker's result. Call
 *        between measurements only (never from inside trkd_track_meas()): a switch must not
 *        happen while a tracker is mid-update.
 */
void trkd_track_learn_tick(trkd_track_t *tr, int64_t now_us);

/**
 * @brief End of run (SIGTERM, end of input, before a SIGHUP reload): waits for a running
 *        worker and applies its result, so a finished re-learn is not lost.
 */
void trkd_track_learn_finish(trkd_track_t *tr);

/** @brief 1 while a worker is learning (the loop then polls it at least once a second). */
int trkd_track_learn_busy(const trkd_track_t *tr);

/** @brief One measurement of entity @p e (registry callback). */
void trkd_track_meas(trkd_track_t *tr, trkd_entity_t *e, int64_t t_us, const trk_meas_t *m);

/** @brief Entity dropped: flush its smoothed positions and free its tracker. */
void trkd_track_drop(trkd_track_t *tr, trkd_entity_t *e);

/** @brief Frees the site and the scratch area (trackers must have been dropped). */
void trkd_track_free(trkd_track_t *tr);

#endif /* TRKD_TRACK_H */
