/**
 * @file relearn.h
 * @brief trackd's learning module: collect unlabeled measurements, self-calibrate every tag
 *        (seed eq. 4.6), re-learn the radio map periodically (seed sec. 4.4), switch the live
 *        map only when it validates better on held-back data, keep the previous map, and
 *        write the learned site file crash-safely.
 *
 * The module never touches the trackers: it owns the map tables (live, previous, candidate)
 * and tells the caller which table is live (trkd_relearn_live_rss()); trackd points its
 * site's rss at it between two updates (the daemon is single-threaded; trackers read
 * site->rss on every update). Learning may run on a worker thread (trkd_relearn_start /
 * trkd_relearn_poll) so the event loop keeps reading sniffers; the worker reads a snapshot
 * of the collected data and the base site only.
 *
 * Data split: each entity's stream is cut into chunks of chunk_s seconds (and at silences
 * longer than the tracker's restart gap); every holdback_every-th chunk is held back for
 * validation, the others are learned from. A candidate replaces the live map only if its
 * held-back score (trk_learn_score(): mean squared reading-vs-map difference along the
 * smoothed tracks) is lower than the live map's by at least min_gain (relative), and, when
 * the offset guards are set, its learned offsets stay plausible (mean and largest magnitude).
 */
#ifndef TRKD_RELEARN_H
#define TRKD_RELEARN_H

#include <stddef.h>
#include <stdint.h>
#include "trk/calib.h"
#include "trk/learn.h"
#include "loglevel.h"
#include "trk/meas.h"
#include "trk/site.h"
#include "trk/status.h"

/** Tags whose histograms are kept; readings of further tags are not calibrated. */
#define TRKD_RELEARN_MAX_TAGS 256

/** Defaults of trkd_relearn_opts_default(), also trackd's `learning:` defaults (config_tab.c). */
#define TRKD_RELEARN_DEF_MAX_MEAS 36000u
#define TRKD_RELEARN_DEF_CHUNK_S 120.0
#define TRKD_RELEARN_DEF_HOLDBACK 5u
#define TRKD_RELEARN_DEF_MIN_GAIN 0.02
#define TRKD_RELEARN_DEF_MIN_TRAIN 300u

/** Calibration methods. */
typedef enum trkd_calib_method {
    TRKD_CALIB_NONE = 0,  /**< readings used as they come */
    TRKD_CALIB_SHIFT = 1, /**< seed eq. 4.6 (default) */
    TRKD_CALIB_LINEAR = 2 /**< Laoudias et al. slope + offset */
} trkd_calib_method_t;

/** Log sink: level as trkd_log_level_t (0 error .. 3 debug). NULL = silent. */
typedef void (*trkd_relearn_log_fn)(void *user, trkd_log_level_t level, const char *msg);

/** Settings; trkd_relearn_opts_default() fills them. */
typedef struct trkd_relearn_opts {
    trk_learn_cfg_t learn;     /**< learning and tracker settings */
    uint32_t max_meas;         /**< measurements kept (oldest dropped), default 36000 */
    double chunk_s;            /**< chunk length of the split [s], default 120 */
    uint32_t holdback_every;   /**< every n-th chunk is held back, >= 2, default 5 */
    double min_gain;           /**< relative score gain needed to switch, default 0.02 */
    uint32_t min_train_meas;   /**< no learning below this many training measurements, default 300 */
    trkd_calib_method_t calib; /**< default TRKD_CALIB_SHIFT */
    float sensitivity_dbm;     /**< reference histogram cut-off [dBm], default -97 */
    uint32_t calib_min_count;  /**< readings before a tag is calibrated, default 200 */
    const char *out_path;      /**< learned site file (written on a switch), NULL = none */
    const char *base_name;     /**< base site name for the provenance */
    uint32_t base_crc;         /**< CRC field of the base site file (provenance), 0 = unknown */
    const char *tool;          /**< provenance: writing program, NULL = "trackd" */
    const char *source;        /**< provenance: the data, NULL = "trackd: N measurements" */
    float max_mean_offset_db;  /**< offset guard: reject a candidate whose learned (room, AP)
                                      offsets average more than this in magnitude [dB]; 0 = off
                                      (default). The held-back score cannot tell a right fit
                                      from a self-consistent wrong one (docs/learning.md); a
                                      wrong reconstruction shows as implausibly large offsets. */
    float max_abs_offset_db;   /**< offset guard: reject a candidate with any learned (room, AP)
                                      offset larger than this in magnitude [dB]; 0 = off
                                      (default). Wrong reconstructions push offsets toward the
                                      clamp (learn.max_abs_db), see docs/learning.md. */
    float zone_m;              /**< automatic zones for the cells without a room (trk_learn_zones()):
                                      square side [m]; 0 = rooms only, cells outside rooms are
                                      never learned (default TRK_LEARN_DEFAULT_ZONE_M) */
    int force;                 /**< 1: switch even if the candidate does not validate better
                                      (offline use by track-learn --force; never in trackd) */
    trkd_relearn_log_fn log;   /**< log sink */
    void *log_user;
} trkd_relearn_opts_t;

/** Outcome of one re-learning. */
typedef struct trkd_relearn_result {
    int switched;              /**< 1 if the candidate became the live map */
    int written;               /**< 1 if out_path was written */
    trk_status_t status;       /**< TRK_OK, or why nothing was learned/validated */
    uint32_t n_train, n_valid; /**< measurements learned from / held back */
    double score_live;         /**< held-back score of the live map [dB^2] */
    double score_cand;         /**< held-back score of the candidate [dB^2] */
    double mean_abs_off_db;    /**< mean |offset| of the candidate's non-zero (room, AP) pairs [dB] */
    double max_abs_off_db;     /**< largest |offset| of the candidate [dB] */
    int guard_rejected;        /**< 1 if an offset guard (max_mean_offset_db, max_abs_offset_db)
                                    rejected it */
    trk_learn_stats_t learn;   /**< figures of the learning run */
} trkd_relearn_result_t;

typedef struct trkd_relearn trkd_relearn_t;

/** Fills @p o with the defaults documented in trkd_relearn_opts_t. */
void trkd_relearn_opts_default(trkd_relearn_opts_t *o);

/**
 * @brief Creates the module for @p base (its rss is copied: the base map; its other tables
 *        must outlive the module). The live map starts as the base map.
 * @return TRK_OK; TRK_E_ARG for NULL or bad options; TRK_E_NOMEM; errors of the library
 */
trk_status_t trkd_relearn_create(const trkd_relearn_opts_t *o, const trk_site_t *base, trkd_relearn_t **out);

/** Stops a running worker (waits for it) and frees everything. NULL is ignored. */
void trkd_relearn_destroy(trkd_relearn_t *l);

/**
 * @brief Collects one measurement (copied; raw, before calibration) and feeds the tags'
 *        histograms; logs a tag's calibration when it is first known or moves > 0.5 dB.
 * @return TRK_OK; TRK_E_ARG for NULL
 */
trk_status_t trkd_relearn_add(trkd_relearn_t *l, const trk_meas_t *m);

/**
 * @brief Applies the known tag calibrations to @p m in place (for the live trackers).
 * @return number of tag slots calibrated
 */
uint32_t trkd_relearn_calibrate(const trkd_relearn_t *l, trk_meas_t *m);

/**
 * @brief The calibration of tag @p tag_id, if known.
 * @return TRK_OK; TRK_E_NOTFOUND if the tag was never seen; TRK_E_EMPTY if it has too few
 *         readings yet; TRK_E_ARG for NULL
 */
trk_status_t trkd_relearn_tag_calib(const trkd_relearn_t *l, uint64_t tag_id, trk_calib_t *out);

/** Measurements collected now. */
uint32_t trkd_relearn_count(const trkd_relearn_t *l);

/** The live map ([n_cells * n_aps], centi-dBm); valid until the next switch or rollback. */
const int16_t *trkd_relearn_live_rss(const trkd_relearn_t *l);

/** Zone offsets of the live map relative to the base ([n_zones * n_aps], dB): the rooms'
 *  first (zone = room index), then the automatic zones. */
const float *trkd_relearn_live_offsets(const trkd_relearn_t *l);

/** Zones learned over: the rooms plus the automatic zones (trkd_relearn_opts_t::zone_m). */
uint32_t trkd_relearn_n_zones(const trkd_relearn_t *l);

/** Zone of each cell ([n_cells], trk_learn_zones()); NULL when learning uses the rooms only. */
const uint16_t *trkd_relearn_zones(const trkd_relearn_t *l);

/** Generation of the live map: 0 = base, +1 per switch or rollback. */
uint32_t trkd_relearn_generation(const trkd_relearn_t *l);

/**
 * @brief Learns from the collected data now (blocking) and switches if the candidate
 *        validates better. @p res receives the outcome (status TRK_E_EMPTY when there is too
 *        little data; nothing changes then).
 * @return TRK_OK (see res->switched); TRK_E_STATE if a worker is running; TRK_E_ARG for NULL;
 *         TRK_E_NOMEM
 */
trk_status_t trkd_relearn_now(trkd_relearn_t *l, trkd_relearn_result_t *res);

/**
 * @brief Validates @p cand_rss (with room offsets @p cand_off, may be NULL) against the live
 *        map on the held-back data and switches if it is better; writes out_path first (a
 *        failed write keeps the live map). Exposed so the guard can be tested on its own.
 * @return as trkd_relearn_now()
 */
trk_status_t trkd_relearn_consider(trkd_relearn_t *l, const int16_t *cand_rss, const float *cand_off,
                                   trkd_relearn_result_t *res);

/** @brief Makes the previous map live again (one level). @return TRK_OK; TRK_E_STATE if none. */
trk_status_t trkd_relearn_rollback(trkd_relearn_t *l);

/**
 * @brief Replaces the base map and/or the live offsets, and rebuilds the live map as the base
 *        plus the offsets (trk_learn_apply_zones()). Used at start to resume a learned map
 *        (resume.h) and when node-to-node calibration corrects the base under the learner.
 *        The previous map becomes the live map before the call (for trkd_relearn_rollback()).
 * @param base_rss new base map [n_cells * n_aps] (copied), or NULL to keep the base
 * @param off      new live offsets [n_zones * n_aps] in dB (copied), or NULL to keep them
 * @return TRK_OK (generation advanced); TRK_E_STATE while a worker runs (it reads the base);
 *         TRK_E_ARG for NULL @p l, both NULL, or a non-finite offset
 */
trk_status_t trkd_relearn_set_map(trkd_relearn_t *l, const int16_t *base_rss, const float *off);

/**
 * @brief Starts trkd_relearn_now() on a worker thread on a snapshot of the data.
 * @return TRK_OK; TRK_E_STATE if one is running; TRK_E_NOMEM; TRK_E_IO if no thread
 */
trk_status_t trkd_relearn_start(trkd_relearn_t *l);

/**
 * @brief Finishes a worker: if it is done, applies its switch (on the calling thread) and
 *        fills @p res. @return 1 when a result was delivered, 0 if still running or idle.
 */
int trkd_relearn_poll(trkd_relearn_t *l, trkd_relearn_result_t *res);

/**
 * @brief Crash-safe file replace: writes @p path.tmp, fsyncs it, hard-links the old @p path
 *        to @p path.prev (the previous map stays on disk), renames the temp file over @p path
 *        and fsyncs the directory. At every instant @p path is the old or the new complete file.
 * @return TRK_OK; TRK_E_IO (errno kept) — @p path is then untouched
 */
trk_status_t trkd_write_file_atomic(const char *path, const void *data, size_t len);

#endif /* TRKD_RELEARN_H */
