/**
 * @file trk/tracker_opt.h
 * @brief Compile-time maxima and defaults of the tracker, the measurement type and the baselines.
 *
 * Same convention as trk/opt.h: define a value before including this header (or in the
 * "trk_opts.h" picked up with -DTRK_HAVE_OPTS_H) to override it. The maxima bound the runtime
 * settings of trk_tracker_cfg_t; the sizes of trk_meas_t follow from TRK_MAX_TAGS and
 * TRK_MAX_MEAS_APS, so a measurement has a fixed size known at build time.
 */
#ifndef TRK_TRACKER_OPT_H
#define TRK_TRACKER_OPT_H

#include "trk/opt.h"

/** Maximum tags (radio transmitters) worn by one entity in one measurement (seed ch. 3: 3). */
#ifndef TRK_MAX_TAGS
#define TRK_MAX_TAGS 4
#endif
/** Upper bound of trk_tracker_cfg_t::max_paths (MP). Backpointers are 16 bit, so <= 65535. */
#ifndef TRK_TRACKER_MAX_PATHS
#define TRK_TRACKER_MAX_PATHS 16384
#endif
/** Upper bound of trk_tracker_cfg_t::lag (L, updates of smoothing delay). */
#ifndef TRK_TRACKER_MAX_LAG
#define TRK_TRACKER_MAX_LAG 64
#endif
/** Upper bound of trk_tracker_cfg_t::start_levels (robust start circles). */
#ifndef TRK_TRACKER_MAX_START_LEVELS
#define TRK_TRACKER_MAX_START_LEVELS 16
#endif
/** Positions averaged by the heading estimator (seed eq. 3.5, K). */
#ifndef TRK_TRACKER_HEADING_K
#define TRK_TRACKER_HEADING_K 4
#endif

/** Default MP: paths kept per update (seed sec. 2.8.3: 100 at 1 m is the real-time choice). */
#ifndef TRK_TRACKER_DEFAULT_PATHS
#define TRK_TRACKER_DEFAULT_PATHS 100
#endif
/** Default L: smoothing delay in updates (seed sec. 2.8.6: 9 s suffices at 1 Hz). */
#ifndef TRK_TRACKER_DEFAULT_LAG
#define TRK_TRACKER_DEFAULT_LAG 9
#endif
/** Default number of strongest readings (by the measured value) used per tag and update by the
 *  tracker (seed sec. 2.5.1), together with the n_nearest APs of the map (docs/tracker.md,
 *  "Which readings": every heard AP loses badly once tags are body-worn or the map is off). */
#ifndef TRK_TRACKER_DEFAULT_STRONGEST
#define TRK_TRACKER_DEFAULT_STRONGEST 10
#endif
/** Default n_nearest: per tag, also the readings of the 5 APs the radio map puts strongest at
 *  the track's current position (docs/tracker.md, "Which readings"). */
#ifndef TRK_TRACKER_DEFAULT_NEAREST
#define TRK_TRACKER_DEFAULT_NEAREST 5
#endif
/** Default number of strongest APs of the baselines (seed sec. 2.5.1). */
#ifndef TRK_BASELINE_DEFAULT_STRONGEST
#define TRK_BASELINE_DEFAULT_STRONGEST 10
#endif
/** Default RSS noise of one reading [dB] (trk_tracker_cfg_t::rss_sigma_db). */
#ifndef TRK_TRACKER_DEFAULT_RSS_SIGMA_DB
#define TRK_TRACKER_DEFAULT_RSS_SIGMA_DB 14.0f
#endif
/** rss_sigma_auto: gain on the RMS difference at the best path's end (on the office harness
 *  at 10 dB per-reading noise the RMS is ~9.5 dB and sigma 14-16 dB measures best). */
#ifndef TRK_TRACKER_SIGMA_AUTO_GAIN
#define TRK_TRACKER_SIGMA_AUTO_GAIN 1.5f
#endif
/** rss_sigma_auto: the smallest sigma used [dB] (quantisation and map resolution). */
#ifndef TRK_TRACKER_SIGMA_AUTO_MIN_DB
#define TRK_TRACKER_SIGMA_AUTO_MIN_DB 2.0f
#endif
/** Default truncation of one reading's difference, in sigmas (rss_clip_sigma). */
#ifndef TRK_TRACKER_DEFAULT_RSS_CLIP_SIGMA
#define TRK_TRACKER_DEFAULT_RSS_CLIP_SIGMA 3.0f
#endif
/** Default deviation from constant velocity per reach step [m] (motion_sigma_m). */
#ifndef TRK_TRACKER_DEFAULT_MOTION_SIGMA_M
#define TRK_TRACKER_DEFAULT_MOTION_SIGMA_M 1.0f
#endif
/** Default motion_persistence (1 = constant velocity). */
#ifndef TRK_TRACKER_DEFAULT_MOTION_PERSISTENCE
#define TRK_TRACKER_DEFAULT_MOTION_PERSISTENCE 1.0f
#endif
/** Default plausible range of one reading [dBm] (rss_min_dbm, rss_max_dbm). */
#ifndef TRK_TRACKER_DEFAULT_RSS_MIN_DBM
#define TRK_TRACKER_DEFAULT_RSS_MIN_DBM (-120.0f)
#endif
#ifndef TRK_TRACKER_DEFAULT_RSS_MAX_DBM
#define TRK_TRACKER_DEFAULT_RSS_MAX_DBM 10.0f
#endif
/** Default of rss_floor_dbm: off (-1000). -95 dBm (a common 802.15.4 / BLE sensitivity)
 *  changed nothing measurable on the demo capture (docs/tracker.md). */
#ifndef TRK_TRACKER_DEFAULT_RSS_FLOOR_DBM
#define TRK_TRACKER_DEFAULT_RSS_FLOOR_DBM (-1000.0f)
#endif
/** Default of rss_sigma_auto: on. Measured: on the office harness (independent 10 dB noise)
 *  it equals the fixed sigma; at 3 dB noise a fixed 14 dB loses a person who stops and walks
 *  back (tests/tracker/test_tracker_v2.c); on the demo capture (low noise, errors shared by
 *  the APs: device offset, body shadow) it trusts the readings more than is best (docs/tracker.md). */
#ifndef TRK_TRACKER_DEFAULT_RSS_SIGMA_AUTO
#define TRK_TRACKER_DEFAULT_RSS_SIGMA_AUTO 1u
#endif
/** Default of rss_span_db (0 = every reading). */
#ifndef TRK_TRACKER_DEFAULT_RSS_SPAN_DB
#define TRK_TRACKER_DEFAULT_RSS_SPAN_DB 0.0f
#endif
/** Default of rss_norm (TRK_RSS_NORM_*). */
#ifndef TRK_TRACKER_DEFAULT_RSS_NORM
#define TRK_TRACKER_DEFAULT_RSS_NORM 2u
#endif
/** Default of soft_smoothed (soft_rt defaults to 1 as well). */
#ifndef TRK_TRACKER_DEFAULT_SOFT_SMOOTHED
#define TRK_TRACKER_DEFAULT_SOFT_SMOOTHED 1
#endif
/** Default robust start levels (circles) and their spacing [m] (seed sec. 2.4.3). */
#ifndef TRK_TRACKER_DEFAULT_START_LEVELS
#define TRK_TRACKER_DEFAULT_START_LEVELS 5
#endif
#ifndef TRK_TRACKER_DEFAULT_START_SPACING_M
#define TRK_TRACKER_DEFAULT_START_SPACING_M 1.0f
#endif
/** Default silence [s] after which a tracker restarts with the robust start. */
#ifndef TRK_TRACKER_DEFAULT_RESTART_GAP_S
#define TRK_TRACKER_DEFAULT_RESTART_GAP_S 10.0f
#endif
/** Default reference RSS [dBm] used where the radio map says TRK_RSS_NONE (not expected). */
#ifndef TRK_TRACKER_DEFAULT_MISSING_RSS_DBM
#define TRK_TRACKER_DEFAULT_MISSING_RSS_DBM (-100.0f)
#endif

#if TRK_MAX_TAGS < 1 || TRK_MAX_TAGS > 255
#error "TRK_MAX_TAGS must be in 1..255"
#endif
#if TRK_TRACKER_MAX_PATHS < 1 || TRK_TRACKER_MAX_PATHS > 65535
#error "TRK_TRACKER_MAX_PATHS must be in 1..65535 (16-bit backpointers)"
#endif
#if TRK_TRACKER_MAX_LAG < 0 || TRK_TRACKER_MAX_LAG > 4096
#error "TRK_TRACKER_MAX_LAG must be in 0..4096"
#endif
#if TRK_TRACKER_DEFAULT_PATHS > TRK_TRACKER_MAX_PATHS || TRK_TRACKER_DEFAULT_LAG > TRK_TRACKER_MAX_LAG
#error "tracker defaults exceed the tracker maxima"
#endif
#if TRK_TRACKER_HEADING_K < 1 || TRK_TRACKER_HEADING_K > 16
#error "TRK_TRACKER_HEADING_K must be in 1..16"
#endif

#endif /* TRK_TRACKER_OPT_H */
