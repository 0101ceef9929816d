/**
 * @file trk/tracker.h
 * @brief The fixed-memory Viterbi tracker (seed ch. 2, Algorithm 1) with fixed-lag smoothing.
 *
 * One tracker follows one entity. It lives entirely in a caller buffer whose size is given
 * by trk_tracker_mem_size() (any site) or trk_tracker_mem_size_site() (exact for one site);
 * it never allocates and holds no global state. Many trackers
 * share one read-only trk_site_t. Every update also needs a scratch area (trk_scratch_t),
 * sized by the site, that trackers running on the same thread share.
 *
 * Per update: every kept path is extended over the cells reachable from its end (site
 * reach table, applied k = round(dt / site->dt_s) times); paths meeting on a cell coincide
 * (the cheapest survives); the cost of a path grows by a robust log-likelihood of the
 * measurement at its new end (seed eq. 2.2 / 3.4 made a mean of truncated squared
 * differences over all (tag, AP) pairs heard) and by a constant-velocity motion term; the
 * max_paths cheapest are kept. Outputs: the real-time position (the cost-weighted mean of
 * the kept paths' ends, or the end of the cheapest) and, L updates later, the smoothed
 * position read back through a ring of backpointers.
 * See docs/tracker.md for the exact semantics of gaps, restarts and flushing.
 *
 * Thread safety: a tracker and a scratch area are used by one thread at a time; the site
 * is only read.
 *
 * Memory alignment: every buffer passed to an init function must be aligned to TRK_ALIGN.
 *
 * "seed": the thesis this library implements; full citation and equation table in
 * docs/references.md.
 */
#ifndef TRK_TRACKER_H
#define TRK_TRACKER_H

#include <stddef.h>
#include <stdint.h>
#include "trk/tracker_opt.h"
#include "trk/status.h"
#include "trk/site.h"
#include "trk/meas.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Alignment [bytes] required of tracker and scratch buffers (malloc'd memory satisfies it). */
#define TRK_ALIGN 8u

/** Kinds of published positions (the `kind` field). */
#define TRK_KIND_RT 0u       /**< real time: end of the best path at this update */
#define TRK_KIND_SMOOTHED 1u /**< smoothed: the best path L updates later (or at flush) */

/** A published position: {entity, t, x, y, room, heading, kind} (docs/output-format.md), plus details. */
typedef struct trk_position {
    double t; /**< time of the measurement this position belongs to [s] */
    double
        cost; /**< accumulated cost [nats] (RSS and motion terms) of the best path at the time it was emitted */
    uint32_t entity; /**< trk_tracker_cfg_t::entity */
    uint32_t cell;   /**< site cell index (the cell holding x, y) */
    float x;         /**< [m], site coordinates: the cell centre, or the soft (cost-weighted) mean */
    float y;         /**< [m] */
    float heading;   /**< [rad] counter-clockwise from +x, in (-pi, pi]; NaN while unknown (seed eq. 3.5) */
    uint16_t room;   /**< site room index or TRK_ROOM_NONE */
    uint8_t kind;    /**< TRK_KIND_RT or TRK_KIND_SMOOTHED */
    uint8_t floor;   /**< site floor index */
} trk_position_t;

/**
 * Optional per-(tag, AP) compensation term (seed eq. 3.9), subtracted from the measured RSS
 * before it is compared with the radio map. The tracker only calls it; the body-shadow
 * models of trk/body.h provide it (trk_body_install()). Must be pure (same arguments, same
 * result).
 * @param user       trk_tracker_cfg_t::comp_user
 * @param site       the tracker's site
 * @param cell       candidate cell the pair is matched at
 * @param prev_cell  cell of the candidate's path at the previous update (== cell at a start)
 * @param tag        tag slot index in the measurement
 * @param ap         site AP index
 * @return the compensation [dB]
 */
typedef float (*trk_comp_fn)(void *user, const trk_site_t *site, uint32_t cell, uint32_t prev_cell,
                             uint32_t tag, uint32_t ap);

/** One reading as the cost sees it (what trk_comp_cell_fn shifts). */
typedef struct trk_comp_pair {
    float m_c;    /**< measured RSS + the AP's offset_db [centi-dBm] (TRK_RSS_SCALE per dB) */
    uint16_t ap;  /**< site AP index */
    uint16_t tag; /**< tag slot index in the measurement */
} trk_comp_pair_t;

/**
 * Optional batch form of the compensation hook: every reading of one candidate cell in one
 * call, so a hook with per-call set-up (the body models) pays it once per cell instead of
 * once per reading. Used instead of comp_fn wherever the cost is evaluated, and only with
 * comp_fn set; it must give what comp_fn gives: pairs[i].m_c -= comp_fn(user, site, cell,
 * prev_cell, pairs[i].tag, pairs[i].ap) * (float)TRK_RSS_SCALE for i < n, nothing else.
 * @param user, site, cell, prev_cell as trk_comp_fn
 * @param pairs the readings (a copy the tracker owns), shifted in place
 * @param n     number of pairs
 */
typedef void (*trk_comp_cell_fn)(void *user, const trk_site_t *site, uint32_t cell, uint32_t prev_cell,
                                 trk_comp_pair_t *pairs, uint32_t n);

/** Values of trk_tracker_cfg_t::rss_norm. */
#define TRK_RSS_NORM_MEAN 0u
#define TRK_RSS_NORM_SQRT 1u
#define TRK_RSS_NORM_SUM 2u

/** Runtime settings of a tracker. Fill with trk_tracker_cfg_default(), then change fields.
 *
 * The cost of a path is a negative log-likelihood [nats]: per update, the RSS term (the sum,
 * by default, over the (tag, AP) pairs of min(d^2, (rss_clip_sigma sigma)^2) / (2 sigma^2), d
 * the measured minus the reference RSS [dB]; rss_norm) plus the motion term |x - x_pred|^2 / (2 (k motion_sigma_m)^2),
 * x_pred the constant-velocity prediction of the path over its k reach steps. See
 * docs/tracker.md ("The cost"). */
typedef struct trk_tracker_cfg {
    uint32_t entity;       /**< copied into every position */
    uint32_t max_paths;    /**< MP, 1..TRK_TRACKER_MAX_PATHS (default 100) */
    uint32_t lag;          /**< L, smoothing delay in updates, 0..TRK_TRACKER_MAX_LAG (default 9) */
    uint32_t n_strongest;  /**< per tag and update, the N strongest readings by their measured value;
                                   0 = no such selection (default 10) */
    uint32_t n_nearest;    /**< per tag, the readings of the N APs the radio map puts strongest at
                                   the track's best cell (the previous update's); with n_strongest
                                   as well, the union of both sets; 0 with n_strongest 0 = every
                                   heard AP up to TRK_MAX_MEAS_APS. A start (no track yet) takes the
                                   max(N, n_strongest) strongest readings (default 5) */
    uint32_t start_levels; /**< robust start circles, 0..TRK_TRACKER_MAX_START_LEVELS (default 5) */
    float start_spacing_m; /**< distance between robust start circles [m], > 0 (default 1) */
    float restart_gap_s;   /**< a silence >= this restarts with the robust start; 0 = never (default 10) */
    float gate_mse_db2;    /**< candidates whose mean (clipped) squared RSS difference [dB^2] exceeds
                                   this are dropped; 0 = off (default) */
    float missing_rss_dbm; /**< reference used where the radio map holds TRK_RSS_NONE (default -100) */
    float rss_sigma_db;    /**< RSS noise of one reading [dB], > 0 (default TRK_TRACKER_DEFAULT_RSS_SIGMA_DB);
                                   with rss_sigma_auto the starting value and the upper bound */
    uint32_t rss_sigma_auto;  /**< 1: the sigma used follows the readings: TRK_TRACKER_SIGMA_AUTO_GAIN
                                   times the RMS difference at the best path's end (a running
                                   mean over about 10 updates), within [TRK_TRACKER_SIGMA_AUTO_MIN_DB,
                                   rss_sigma_db]; 0: rss_sigma_db always (default 0) */
    float rss_clip_sigma;     /**< per-reading difference beyond which the penalty stops growing, in
                                   sigmas (truncated quadratic; sigma as used, see rss_sigma_auto);
                                   0 = no clipping (default TRK_TRACKER_DEFAULT_RSS_CLIP_SIGMA) */
    float motion_sigma_m;     /**< deviation from constant velocity per reach step [m]; 0 = no motion
                                   term (default TRK_TRACKER_DEFAULT_MOTION_SIGMA_M) */
    float motion_persistence; /**< share of the last move the prediction carries on, 0..1: 1 = constant
                                   velocity, 0 = no velocity (the prediction is where the path is,
                                   the term then only penalises speed) (default
                                   TRK_TRACKER_DEFAULT_MOTION_PERSISTENCE) */
    float rss_min_dbm;        /**< readings below this are implausible: dropped and counted (default -120) */
    float rss_max_dbm;        /**< readings above this are implausible: dropped and counted (default 10) */
    float rss_span_db;        /**< readings more than this below the tag's strongest reading of the
                                   update are not used [dB]; 0 = all (default
                                   TRK_TRACKER_DEFAULT_RSS_SPAN_DB) */
    float rss_floor_dbm;      /**< the radios' sensitivity [dBm]: a reference below it is compared as this
                                   value (a reading near the floor is biased high: packets below it
                                   are not heard); <= -1000 = no floor (default -1000) */
    uint32_t rss_norm;        /**< how the RSS term scales with the number n of pairs heard:
                                   TRK_RSS_NORM_SUM (the sum: a log-likelihood of independent
                                   readings; default), TRK_RSS_NORM_SQRT (mean * sqrt(n)),
                                   TRK_RSS_NORM_MEAN (the mean: no dependence on n) */
    uint32_t soft_rt;         /**< 1: the RT position is the cost-weighted mean of the kept paths'
                                   ends (on the walkable grid); 0: the end of the best path (default 1) */
    uint32_t soft_smoothed;   /**< 1: the smoothed position is the cost-weighted mean of the kept
                                   paths' positions L updates back; 0: the best path's (default
                                   TRK_TRACKER_DEFAULT_SOFT_SMOOTHED) */
    trk_comp_fn comp_fn;      /**< compensation hook (eq. 3.9) or NULL (default) */
    void *comp_user;          /**< passed to comp_fn and comp_cell_fn */
    trk_comp_cell_fn comp_cell_fn; /**< its batch form, or NULL (default: comp_fn per reading) */
} trk_tracker_cfg_t;

/** Results of one update. Set smoothed/smoothed_cap before the call; the rest is written. */
typedef struct trk_update_out {
    trk_position_t rt; /**< real-time position; valid only if has_rt */
    trk_position_t
        best; /**< the end of the single cheapest path (== rt when soft_rt is 0); valid only if has_rt */
    trk_position_t *smoothed; /**< caller array receiving the smoothed positions emitted now */
    uint32_t smoothed_cap;    /**< its capacity; lag + 1 is always enough */
    uint32_t n_smoothed;      /**< entries written, in time order */
    uint32_t n_pairs;         /**< (tag, AP) pairs matched in this update */
    uint32_t n_unknown_aps;   /**< readings ignored because their AP id is not in the site */
    uint32_t n_implausible;   /**< readings dropped: outside [rss_min_dbm, rss_max_dbm] */
    uint32_t
        n_clipped;    /**< pairs whose difference at the best path's end exceeded the clip (rss_clip_sigma) */
    uint32_t steps;   /**< reach steps k of this update; 0 at the first update and after a silence restart */
    uint32_t n_paths; /**< paths kept after this update */
    uint8_t has_rt;   /**< 1 if rt is valid; 0 for an empty measurement (time is only banked) */
    uint8_t restarted; /**< 1 if this update (re)started the track with the robust start */
} trk_update_out_t;

/** Opaque tracker; lives at the start of the caller's buffer. */
typedef struct trk_tracker trk_tracker_t;
/** Opaque scratch area; lives at the start of the caller's buffer. */
typedef struct trk_scratch trk_scratch_t;

/** Fills @p cfg with the defaults listed in trk_tracker_cfg_t. @p cfg must not be NULL. */
void trk_tracker_cfg_default(trk_tracker_cfg_t *cfg);

/**
 * @brief Checks @p cfg against the limits documented in trk_tracker_cfg_t.
 * @return TRK_OK; TRK_E_ARG if @p cfg is NULL or a value is out of its documented range
 *         (e.g. max_paths 0, n_strongest 0, spacing <= 0, negative gap/gate, non-finite floats);
 *         TRK_E_RANGE if max_paths, lag or start_levels exceed the compile-time maxima.
 */
trk_status_t trk_tracker_cfg_check(const trk_tracker_cfg_t *cfg);

/**
 * @brief Bytes a tracker with settings @p cfg needs (independent of the site).
 * @param cfg   settings (checked with trk_tracker_cfg_check())
 * @param size  receives the size
 * @return TRK_OK; TRK_E_ARG if @p size is NULL or @p cfg is invalid; TRK_E_RANGE (see cfg_check).
 */
trk_status_t trk_tracker_mem_size(const trk_tracker_cfg_t *cfg, size_t *size);

/**
 * @brief Bytes a tracker with settings @p cfg needs on @p site: on a site of at most 65 535
 *        cells the tracker keeps its cells in 16 bits (2 bytes less per path and ring slot,
 *        4888 instead of 7088 bytes at MP 100, L 9 on x86-64), else the same as
 *        trk_tracker_mem_size().
 * @param cfg   settings (checked with trk_tracker_cfg_check())
 * @param site  the site the tracker will run on
 * @param size  receives the size
 * @return TRK_OK; TRK_E_ARG if @p site or @p size is NULL or @p cfg is invalid; TRK_E_RANGE.
 */
trk_status_t trk_tracker_mem_size_site(const trk_tracker_cfg_t *cfg, const trk_site_t *site, size_t *size);

/**
 * @brief Creates a tracker in @p buf. The tracker uses exactly trk_tracker_mem_size_site()
 *        bytes (<= trk_tracker_mem_size(), which is enough on any site).
 * @param buf   caller memory, aligned to TRK_ALIGN, kept alive and untouched while in use
 * @param len   bytes at @p buf
 * @param cfg   settings (copied)
 * @param site  loaded site (kept by pointer; must outlive the tracker), with n_cells >= 1
 * @param out   receives the tracker handle (== buf)
 * @return TRK_OK; TRK_E_ARG for NULL pointers, a misaligned @p buf, an invalid @p cfg or an
 *         empty site; TRK_E_RANGE (see cfg_check); TRK_E_NOMEM if @p len is too small.
 */
trk_status_t trk_tracker_init(void *buf, size_t len, const trk_tracker_cfg_t *cfg, const trk_site_t *site,
                              trk_tracker_t **out);

/** Forgets the track: the next update starts again with the robust start. NULL is ignored. */
void trk_tracker_reset(trk_tracker_t *t);

/**
 * @brief Bytes of a scratch area serving trackers on sites of up to site->n_cells cells.
 * @return TRK_OK; TRK_E_ARG if an argument is NULL.
 */
trk_status_t trk_scratch_size(const trk_site_t *site, size_t *size);

/**
 * @brief Creates a scratch area in @p buf for sites with at most site->n_cells cells.
 * @param buf  caller memory aligned to TRK_ALIGN; one scratch per thread
 * @param len  bytes at @p buf (>= trk_scratch_size())
 * @param site the (largest) site it will serve; only n_cells is read
 * @param out  receives the handle (== buf)
 * @return TRK_OK; TRK_E_ARG for NULL pointers or a misaligned @p buf; TRK_E_NOMEM if @p len is too small.
 */
trk_status_t trk_scratch_init(void *buf, size_t len, const trk_site_t *site, trk_scratch_t **out);

/**
 * @brief One update with the measurement @p m taken @p dt_s after the previous one.
 *
 * The first update (and every restart) places the robust start cells around the basic
 * fingerprinting fix of @p m. A measurement with no usable pair (no tags, or only unknown
 * APs) is empty: no position is produced (has_rt = 0) and dt_s is banked, so the next
 * non-empty update applies the reach relation for the whole elapsed time. A restart happens
 * when the banked silence reaches cfg.restart_gap_s or when no candidate survives the gate;
 * the old track's pending smoothed positions are then emitted first (restarted = 1).
 *
 * @param t     tracker
 * @param s     scratch area sized for the tracker's site
 * @param m     measurement (see trk/meas.h)
 * @param dt_s  time since the previous update [s], >= 0 and finite (ignored at the first update)
 * @param out   results; out->smoothed may be NULL only if out->smoothed_cap is 0
 * @return TRK_OK; TRK_E_ARG for NULL pointers, a negative or non-finite dt_s, an RSS that is
 *         NaN or beyond TRK_MEAS_MAX_ABS_DBM,
 *         n_tags > TRK_MAX_TAGS or n_aps > TRK_MAX_MEAS_APS; TRK_E_NOMEM if the scratch area is
 *         smaller than the site or out->smoothed_cap < lag + 1. On error the tracker is unchanged.
 */
trk_status_t trk_tracker_update(trk_tracker_t *t, trk_scratch_t *s, const trk_meas_t *m, double dt_s,
                                trk_update_out_t *out);

/**
 * @brief End of stream: emits the best path for the updates not yet emitted, then resets.
 * @param t    tracker
 * @param pos  receives up to @p cap positions (kind TRK_KIND_SMOOTHED), in time order
 * @param cap  capacity of @p pos; lag + 1 is always enough
 * @param n    receives the count written (0 if nothing was pending)
 * @return TRK_OK; TRK_E_ARG for NULL pointers (pos may be NULL if cap is 0);
 *         TRK_E_NOMEM if @p cap is smaller than the pending count (nothing is written then).
 */
trk_status_t trk_tracker_flush(trk_tracker_t *t, trk_position_t *pos, uint32_t cap, uint32_t *n);

/**
 * @brief The robust start cells for measurement @p m (seed sec. 2.4.3): the basic fix and
 * 8 points on each of cfg->start_levels circles of radius i * start_spacing_m around it,
 * each snapped to the nearest cell of the same floor; duplicates are removed.
 * @param site  site
 * @param cfg   settings (n_strongest, start_levels, start_spacing_m, missing_rss_dbm are read)
 * @param m     measurement with at least one known AP
 * @param cells receives the cell indices (the basic fix first)
 * @param cap   capacity of @p cells; 1 + 8 * start_levels is always enough
 * @param n     receives the count
 * @return TRK_OK; TRK_E_ARG for NULL pointers, invalid cfg or measurement; TRK_E_EMPTY if @p m
 *         has no usable pair; TRK_E_NOMEM if @p cap is too small.
 */
trk_status_t trk_tracker_start_cells(const trk_site_t *site, const trk_tracker_cfg_t *cfg,
                                     const trk_meas_t *m, uint32_t *cells, uint32_t cap, uint32_t *n);

/** Sizes of the public structs, so bindings (cffi ABI mode) can check their declarations. */
size_t trk_abi_sizeof(const char *type_name);

#ifdef __cplusplus
}
#endif
#endif /* TRK_TRACKER_H */
