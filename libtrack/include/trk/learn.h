/**
 * @file trk/learn.h
 * @brief Unsupervised radio map learning (seed sec. 4.4, eq. 4.16) and the learned site file.
 *
 * Input: unlabeled walks (time-ordered measurements of one entity, already self-calibrated,
 * trk/calib.h) and a base site. One iteration reconstructs every walk with the tracker's
 * SMOOTHED output on the current map, assigns each reading to the room of its estimated
 * cell, and sets the offset of every (room, AP) pair with at least min_samples readings to
 * the mean of (measured RSS - base map value at the estimated cell). The current map is the
 * base map plus the offset of the cell's room. Iterations stop when no offset moved more
 * than tol_db, or after max_iter.
 *
 * Offsets are kept relative to the BASE map: since (meas - base) = (meas - current) +
 * offset, this is exactly eq. 4.16 (current += mean difference) for every pair that has data,
 * and it makes "rooms without data stay untouched" hold by construction: such pairs keep
 * the offset passed in (0 for a first learning). Cells outside any room and map entries
 * holding TRK_RSS_NONE are never changed; readings matched to them are not used.
 *
 * Memory: everything lives in one caller workspace sized by trk_learn_ws_size(); nothing is
 * allocated, no I/O.
 *
 * "seed": the thesis this library implements; full citation and equation table in
 * docs/references.md.
 */
#ifndef TRK_LEARN_H
#define TRK_LEARN_H

#include <stddef.h>
#include <stdint.h>
#include "trk/status.h"
#include "trk/site.h"
#include "trk/meas.h"
#include "trk/tracker.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Iterations allowed at most (cfg.max_iter); the seed uses 10. */
#define TRK_LEARN_MAX_ITER 100u
#define TRK_LEARN_DEFAULT_MAX_ITER 10u
/** Default convergence threshold [dB]: changes below the map's 0.01 dB steps are noise. */
#define TRK_LEARN_DEFAULT_TOL_DB 0.05f
/** Default readings a (room, AP) pair needs before its offset is learned. */
#define TRK_LEARN_DEFAULT_MIN_SAMPLES 5u
/** Default bound on a learned offset [dB]. */
#define TRK_LEARN_DEFAULT_MAX_ABS_DB 30.0f
/** Default side of an automatic zone [m] (trk_learn_zones()): a few cells of a 1 m grid,
 *  about the size of a small office, so a zone collects readings within minutes. */
#define TRK_LEARN_DEFAULT_ZONE_M 4.0f

/** Settings. Fill with trk_learn_cfg_default(), then change fields. */
typedef struct trk_learn_cfg {
    trk_tracker_cfg_t tracker; /**< tracker used to reconstruct the walks (its defaults) */
    uint32_t max_iter;         /**< 1..TRK_LEARN_MAX_ITER (default 10) */
    float tol_db;              /**< stop when max |offset change| <= this; >= 0 (default 0.05) */
    uint32_t min_samples;      /**< readings a (room, AP) pair needs, >= 1 (default 5) */
    float max_abs_db;          /**< learned offsets are clamped to +-this, > 0 (default 30) */
    const uint16_t *zones;     /**< [n_cells] zone of each cell (trk_learn_zones()), or NULL
                                    (default): the zones are the rooms, and cells without a
                                    room are never learned */
    uint32_t n_zones;          /**< zones when zones is set (<= TRK_MAX_ROOMS); offsets are
                                    then [n_zones * n_aps]; ignored when zones is NULL */
} trk_learn_cfg_t;

/** One unlabeled walk: measurements of one entity in time order (dt = t[i] - t[i-1]). */
typedef struct trk_learn_walk {
    const trk_meas_t *meas; /**< [n] */
    uint32_t n;             /**< count */
} trk_learn_walk_t;

/** Figures of a learning run or a scoring pass. */
typedef struct trk_learn_stats {
    uint32_t iterations;  /**< iterations run (0 for a scoring pass) */
    uint8_t converged;    /**< 1 if the last iteration moved no offset more than tol_db */
    float last_change_db; /**< max |offset change| of the last iteration [dB] */
    uint32_t n_positions; /**< smoothed positions of the last pass */
    uint64_t n_readings;  /**< readings matched in the last pass (room and map value known) */
    uint32_t n_learned;   /**< (room, AP) pairs whose offset was set by the last iteration */
    uint32_t n_rooms;     /**< rooms (zones, with cfg.zones) with at least one learned pair */
    double mse_db2;       /**< mean (meas - map)^2 over the readings of the last pass, on the
                                map the pass ran with [dB^2]; NaN without readings */
} trk_learn_stats_t;

/**
 * @brief The documented partition of the walkable grid that learning uses (docs/learning.md
 *        "Automatic zones"): a cell in a room is in the zone of that room (zone = room
 *        index); a cell without a room is in the automatic zone of the zone_m x zone_m
 *        square of its floor's grid (squares aligned at the grid's lower-left corner
 *        x0, y0) it lies in. Automatic zones are numbered after the rooms, in the order of
 *        their first cell, so a site whose cells all have rooms gets exactly its rooms.
 * @param site site; @param zone_m square side [m], > 0 and finite
 * @param zone_of_cell [n_cells] receives the zones; @param n_zones receives their count
 * @return TRK_OK; TRK_E_ARG for NULL, a bad zone_m or a site without floors; TRK_E_RANGE if
 *         more than TRK_MAX_ROOMS zones would result (choose a larger zone_m)
 */
trk_status_t trk_learn_zones(const trk_site_t *site, float zone_m, uint16_t *zone_of_cell, uint32_t *n_zones);

/**
 * @brief trk_learn_apply() over zones: rss[c][a] = base[c][a] + offsets[zones[c]][a].
 * @param base site; @param zones [n_cells] (trk_learn_zones()) or NULL (rooms: exactly
 *        trk_learn_apply()); @param n_zones their count; @param offsets [n_zones * n_aps]
 * @param rss [n_cells * n_aps] output (may not alias base->rss)
 * @return TRK_OK; TRK_E_ARG for NULL, aliasing, a zone >= n_zones or a non-finite offset
 */
trk_status_t trk_learn_apply_zones(const trk_site_t *base, const uint16_t *zones, uint32_t n_zones,
                                   const float *offsets, int16_t *rss);

/** Fills @p cfg with the defaults listed in trk_learn_cfg_t. NULL is ignored. */
void trk_learn_cfg_default(trk_learn_cfg_t *cfg);

/**
 * @brief Checks @p cfg (including the tracker settings).
 * @return TRK_OK; TRK_E_ARG for NULL or a value outside its documented range; errors of
 *         trk_tracker_cfg_check()
 */
trk_status_t trk_learn_cfg_check(const trk_learn_cfg_t *cfg);

/**
 * @brief Workspace bytes trk_learn_run() and trk_learn_score() need for @p site and @p cfg.
 * @return TRK_OK; TRK_E_ARG for NULL or an invalid cfg; errors of trk_tracker_mem_size()
 */
trk_status_t trk_learn_ws_size(const trk_site_t *site, const trk_learn_cfg_t *cfg, size_t *bytes);

/**
 * @brief Writes base map + offsets into @p rss: rss[c][a] = base[c][a] + offsets[room(c)][a]
 *        (rounded to 0.01 dB, clamped to the int16 range, never to TRK_RSS_NONE); cells
 *        without a room and TRK_RSS_NONE entries are copied unchanged.
 * @param base site whose rss is the base map; @param offsets [n_rooms * n_aps] room-major
 *        (offsets[room * n_aps + a]) [dB], finite; @param rss [n_cells * n_aps] output
 *        (may not alias base->rss)
 * @return TRK_OK; TRK_E_ARG for NULL, aliasing or a non-finite offset
 */
trk_status_t trk_learn_apply(const trk_site_t *base, const float *offsets, int16_t *rss);

/**
 * @brief Learns per-room, per-AP offsets from unlabeled walks (see the file comment).
 * @param base     site with the base map (read only; must outlive the call)
 * @param cfg      settings
 * @param walks    [n_walks] walks; measurements must be valid for trk_tracker_update()
 *                 and time-ordered within a walk
 * @param n_walks  count (0 is allowed: nothing is learned)
 * @param ws       workspace aligned to TRK_ALIGN; @param ws_len >= trk_learn_ws_size()
 * @param offsets  [n_rooms * n_aps], or [n_zones * n_aps] with cfg->zones, in: starting offsets (0 for a first learning); out: the
 *                 learned offsets; pairs without min_samples readings keep their input
 * @param rss      [n_cells * n_aps] out: the learned map (trk_learn_apply() of the offsets)
 * @param stats    if not NULL, receives the figures
 * @return TRK_OK; TRK_E_ARG for NULL pointers, a misaligned ws, an invalid cfg, a non-finite
 *         offset, an empty site or a walk with meas NULL and n > 0; TRK_E_NOMEM if ws_len is
 *         short; errors of trk_tracker_update() for an invalid measurement (offsets and rss
 *         are then unspecified)
 */
trk_status_t trk_learn_run(const trk_site_t *base, const trk_learn_cfg_t *cfg, const trk_learn_walk_t *walks,
                           uint32_t n_walks, void *ws, size_t ws_len, float *offsets, int16_t *rss,
                           trk_learn_stats_t *stats);

/**
 * @brief Validation score of a map: reconstructs the walks with @p site's map and returns
 *        the mean squared difference between the readings and the map at the smoothed
 *        cells (TRK_RSS_NONE counts as cfg->tracker.missing_rss_dbm, as in the tracker).
 *        Lower is better; used on held-back walks to decide whether a learned map may
 *        replace the live one. Fills stats->mse_db2, n_positions, n_readings.
 * @param site site whose rss is the map to score; @param cfg settings (tracker part used)
 * @param walks, n_walks, ws, ws_len as trk_learn_run(); @param stats receives the score
 * @return TRK_OK; TRK_E_ARG, TRK_E_NOMEM as trk_learn_run(); TRK_E_EMPTY if no reading was
 *         matched (no score)
 */
trk_status_t trk_learn_score(const trk_site_t *site, const trk_learn_cfg_t *cfg,
                             const trk_learn_walk_t *walks, uint32_t n_walks, void *ws, size_t ws_len,
                             trk_learn_stats_t *stats);

/* ---------------------------------------------------------------------------------------- */
/* Learned site file: a compiled site file (trk/sitefile.h) with two extra sections that    */
/* older readers skip: provenance and the room offsets (docs/site-format.md).               */

/** Bytes of the text fields of trk_learn_prov_t. */
#define TRK_PROV_TEXT_MAX 128
/** Section ids of the learned-site sections (far from the site compiler's 1..N). */
#define TRK_SITEFILE_SEC_LEARN_PROV 0x4C01u
#define TRK_SITEFILE_SEC_LEARN_OFFSETS 0x4C02u

/** Where a learned map came from. Text fields are NUL-terminated UTF-8 (truncated). */
typedef struct trk_learn_prov {
    uint32_t base_crc;              /**< CRC field of the base site file (0 = unknown) */
    uint32_t iterations;            /**< learning iterations run */
    uint32_t converged;             /**< 1 if learning stopped on convergence */
    uint32_t n_walks;               /**< walks learned from */
    uint32_t n_positions;           /**< smoothed positions of the last pass */
    uint32_t n_learned;             /**< (room, AP) pairs learned */
    uint64_t n_readings;            /**< readings of the last pass */
    int64_t created_unix_s;         /**< creation time (UTC seconds; 0 = unknown) */
    float calib_a, calib_b;         /**< self-calibration applied to the data (1, 0 = none) */
    float mse_before_db2;           /**< validation score of the base map (NaN = not validated) */
    float mse_after_db2;            /**< validation score of the learned map (NaN = not validated) */
    char tool[TRK_PROV_TEXT_MAX];   /**< program and version that wrote the file */
    char base[TRK_PROV_TEXT_MAX];   /**< the base site (file name) */
    char source[TRK_PROV_TEXT_MAX]; /**< the data learned from (file names, "trackd") */
} trk_learn_prov_t;

/**
 * @brief Bytes trk_learn_sitefile_write() needs.
 * @param site the learned site (rss = learned map); @param with_offsets 1 to store offsets
 * @param bytes receives the size
 * @return TRK_OK; errors of trk_sitefile_size()
 */
trk_status_t trk_learn_sitefile_size(const trk_site_t *site, int with_offsets, size_t *bytes);

/**
 * @brief Writes @p site as a compiled site file (minor version 1) carrying @p prov and,
 *        if @p offsets is not NULL, the room offsets relative to the base map (f32
 *        [n_rooms * n_aps]). The file loads with trk_sitefile_load() like any site file.
 * @param site learned site; @param prov provenance; @param offsets or NULL
 * @param buf destination (no alignment needed); @param len its size
 * @param written if not NULL, receives the bytes written
 * @return TRK_OK; TRK_E_ARG for NULL; TRK_E_NOMEM if len is short; errors of
 *         trk_sitefile_write()
 */
trk_status_t trk_learn_sitefile_write(const trk_site_t *site, const trk_learn_prov_t *prov,
                                      const float *offsets, void *buf, size_t len, size_t *written);

/**
 * @brief Reads the provenance (and offsets) of a site file that trk_sitefile_load() accepted.
 * @param buf, len the file; @param prov receives the provenance
 * @param offsets if not NULL, receives up to @p cap offsets; @param n_offsets if not NULL,
 *        receives the count stored in the file (0 if none)
 * @return TRK_OK; TRK_E_ARG for NULL; TRK_E_FORMAT for a damaged header or section;
 *         TRK_E_NOTFOUND if the file carries no provenance (a compiled, not learned, site);
 *         TRK_E_NOMEM if cap is smaller than the stored offsets (prov is still filled)
 */
trk_status_t trk_learn_prov_read(const void *buf, size_t len, trk_learn_prov_t *prov, float *offsets,
                                 uint32_t cap, uint32_t *n_offsets);

#ifdef __cplusplus
}
#endif
#endif /* TRK_LEARN_H */
