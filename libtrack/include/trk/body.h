/**
 * @file trk/body.h
 * @brief Several tags per person and human-body-shadowing compensation (seed ch. 3).
 *
 * A person's own body shadows the tags they wear by up to ~25 dB depending on which way they
 * face. Two remedies, usable together (seed sec. 3.6):
 *  - several tags on different body positions, matched in one cost (eq. 3.4) -- the tracker
 *    does this already for every tag slot of a trk_meas_t;
 *  - explicit compensation: from the person's heading (the tracker's own eq. 3.5/3.6
 *    estimate, published in trk_position_t::heading), the tag's mount on the body and the
 *    AP's position, the expected body effect C_b(azimuth, elevation) is subtracted from the
 *    measured RSS before it meets the radio map (eq. 3.9), together with the tag's
 *    calibration offset (sec. 3.6.2.2). Models: none, over/under (eq. 3.8) and a direction
 *    table per tag (measured, simulated, or the parametric default).
 *
 * A trk_body_t is plain caller memory (no heap, no global state). It plugs into the tracker's
 * compensation hook (trk_tracker_cfg_t::comp_fn) with trk_body_install(). Per update:
 *
 *     trk_body_prepare(&body, &meas);           // which slot is which tag; who reported
 *     trk_tracker_update(trk, scratch, &meas, dt, &out);
 *     trk_body_observe(&body, &out);            // heading for the next update, tag flags
 *
 * An entity whose body has no model and no calibration offset installs no hook at all, so it
 * is tracked exactly (bit for bit) as without this module. See docs/body.md.
 *
 * Angles: azimuth counter-clockwise seen from above, elevation positive upwards; headings
 * in radians counter-clockwise from +x, like trk_position_t::heading.
 *
 * Thread safety: a trk_body_t belongs to one entity; its hook only reads it during an update.
 *
 * "seed": the thesis this library implements; full citation and equation table in
 * docs/references.md.
 */
#ifndef TRK_BODY_H
#define TRK_BODY_H

#include <stddef.h>
#include <stdint.h>
#include "trk/body_opt.h"
#include "trk/status.h"
#include "trk/site.h"
#include "trk/meas.h"
#include "trk/tracker.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Where a tag is worn. The numeric values are stable (they may appear in configs and logs). */
typedef enum trk_body_mount {
    TRK_MOUNT_CHEST = 0,       /**< centre of the chest, facing forward (normal 0 deg) */
    TRK_MOUNT_BACK = 1,        /**< centre of the back (normal 180 deg) */
    TRK_MOUNT_RIGHT_WRIST = 2, /**< right wrist, like a watch (normal -90 deg: the right side) */
    TRK_MOUNT_LEFT_WRIST = 3,  /**< left wrist (normal +90 deg) */
    TRK_MOUNT_HAND = 4,        /**< held in front of the body (normal 0 deg) */
    TRK_MOUNT_CUSTOM = 5       /**< any normal angle: set trk_body_tag_t::normal_deg */
} trk_body_mount_t;

/** Number of trk_body_mount_t values. */
#define TRK_MOUNT_COUNT 6u

/** Compensation models (trk_body_t::model). */
typedef enum trk_body_model {
    TRK_BODY_MODEL_NONE = 0, /**< no orientation term (the calibration offset still applies) */
    TRK_BODY_MODEL_OU = 1,   /**< over/under estimation, eq. 3.8: +comp/2 in front, -comp/2 behind */
    TRK_BODY_MODEL_TABLE = 2 /**< direction table C_b(azimuth, elevation) of each tag, eq. 3.9 */
} trk_body_model_t;

/** Where the heading used by the compensation comes from (trk_body_t::heading_src). */
typedef enum trk_body_heading_src {
    TRK_BODY_HEADING_TRACKER =
        0, /**< the tracker's published RT heading (eq. 3.5/3.6), via trk_body_observe() */
    TRK_BODY_HEADING_EXTERNAL =
        1 /**< set by the caller (compass, gyroscope, ground truth) with trk_body_set_heading() */
} trk_body_heading_src_t;

/** Flags of a configured tag (trk_body_tag_flags()). */
#define TRK_BODY_TAG_NEVER 0x1u   /**< has not reported once in trk_body_t::never_after updates or more */
#define TRK_BODY_TAG_MISSING 0x2u /**< absent from (or empty in) the latest prepared measurement */

/**
 * A direction table: the body's effect on one tag as a function of the direction from the
 * tag to the AP, as a gain [dB] (positive: the AP hears the tag louder than its calibrated
 * level). Azimuth is relative to the tag's outward normal, sampled uniformly:
 * azimuth i is i * 360 / n_az degrees. Elevation rows are at el_deg[], strictly ascending
 * in [-90, 90]. Values between samples are interpolated bilinearly (azimuth wraps,
 * elevation is clamped to the first/last row).
 */
typedef struct trk_body_table {
    uint16_t n_az;                       /**< azimuth samples, 4..TRK_BODY_TABLE_MAX_AZ */
    uint16_t n_el;                       /**< elevation rows, 1..TRK_BODY_TABLE_MAX_EL */
    float el_deg[TRK_BODY_TABLE_MAX_EL]; /**< row elevations [deg] */
    float gain_db[TRK_BODY_TABLE_MAX_EL * TRK_BODY_TABLE_MAX_AZ]; /**< [row * n_az + i] */
} trk_body_table_t;

/** Where a CSV parse failed: the 1-based line (0: the file as a whole) and why. */
typedef struct trk_body_csv_err {
    uint32_t line; /**< line of the error, 0 when it concerns the whole table (e.g. a missing value) */
    char msg[96];  /**< NUL-terminated message, without the file name (callers prefix "file:line: ") */
} trk_body_csv_err_t;

/** Precomputed geometry of one site for the direction-table model (trk_body_geom_init()):
 *  read-only after init, shared by every entity on the site. Opaque. */
typedef struct trk_body_geom trk_body_geom_t;

/** Direction tables resampled on a fine grid with the site's angles quantised to it
 *  (trk_body_fine_init()): read-only after init, shared by every entity on the site. Opaque. */
typedef struct trk_body_fine trk_body_fine_t;

/** One tag worn by the entity. Filled by trk_body_add_tag(); fields may be changed after. */
typedef struct trk_body_tag {
    uint64_t tag_id;               /**< wire id, all 64 bits (trk_meas_tag_t::tag_id) */
    uint8_t mount;                 /**< trk_body_mount_t */
    float normal_deg;              /**< outward normal relative to the walking direction [deg], CCW */
    float height_m;                /**< height of the tag above the floor [m] (elevation angle) */
    float offset_db;               /**< calibration offset (sec. 3.6.2.2), subtracted from its RSS [dB] */
    const trk_body_table_t *table; /**< table for TRK_BODY_MODEL_TABLE; NULL: no orientation term */
} trk_body_tag_t;

/**
 * The body model of one entity: settings (set after trk_body_init()) and per-update state
 * (written only by the trk_body_* calls).
 */
typedef struct trk_body {
    /* ---- settings ---- */
    uint32_t model;       /**< trk_body_model_t (default NONE) */
    float comp_db;        /**< eq. 3.8 "compensation" [dB], >= 0 (default TRK_BODY_DEFAULT_COMP_DB) */
    uint32_t heading_src; /**< trk_body_heading_src_t (default TRACKER) */
    uint32_t never_after; /**< updates after which a silent tag is flagged NEVER, >= 1 (default 10) */
    uint32_t n_tags;      /**< configured tags */
    trk_body_tag_t tags[TRK_MAX_TAGS];
    /* ---- state ---- */
    float heading;                    /**< heading used at the next update [rad], NaN while unknown */
    uint32_t n_updates;               /**< measurements prepared */
    uint32_t n_unknown_tags;          /**< tag ids seen in the latest measurement that are not configured */
    uint32_t reports[TRK_MAX_TAGS];   /**< per configured tag: measurements it appeared in */
    uint32_t last_seen[TRK_MAX_TAGS]; /**< per configured tag: n_updates when it last appeared (0: never) */
    int16_t slot_tag[TRK_MAX_TAGS];   /**< measurement slot -> configured tag index, or -1 */
    float n_cos[TRK_MAX_TAGS]; /**< per configured tag: cos of its normal's direction (heading + normal) */
    float n_sin[TRK_MAX_TAGS]; /**< ... and its sin; refreshed by prepare, observe and set_heading */
    /* ---- setting (last, so the fields above keep their offsets) ---- */
    const trk_body_geom_t *
        geom; /**< optional geometry of the site (trk_body_geom_init()); NULL (default): angles computed per call */
    const trk_body_fine_t
        *fine; /**< optional fine grids of the tags' tables on that geometry (trk_body_fine_init());
                                           NULL (default): the tables are interpolated per call. A
                                           tag's table and height are matched to the grids when
                                           prepare, observe or set_heading refresh the state:
                                           change them (or this) before one of those */
    /* ---- state for fine: per configured tag, refreshed by prepare, observe and set_heading ---- */
    int16_t fine_table[TRK_MAX_TAGS];   /**< index of its table among fine's, -1: not covered */
    uint8_t fine_h[TRK_MAX_TAGS];       /**< index of its height in geom */
    uint16_t fine_normal[TRK_MAX_TAGS]; /**< its normal (heading + normal_deg) as a binary angle */
} trk_body_t;

/** Sets @p b to an entity with no tags, model NONE and the defaults above. @p b must not be NULL. */
void trk_body_init(trk_body_t *b);

/**
 * @brief Defaults of a mount: normal angle, height and the parametric amplitude A_max.
 * Chest 0 deg/1.3 m/12 dB, back 180/1.3/12, right wrist -90/1.0/6, left wrist 90/1.0/6,
 * hand 0/1.1/8, custom 0/1.2/8 (docs/body.md; heights and custom are estimates).
 * @param mount      a trk_body_mount_t
 * @param normal_deg receives the normal angle (may be NULL)
 * @param height_m   receives the height (may be NULL)
 * @param a_max_db   receives the parametric amplitude (may be NULL)
 * @return TRK_OK; TRK_E_ARG if @p mount is not a trk_body_mount_t.
 */
trk_status_t trk_body_mount_defaults(uint32_t mount, float *normal_deg, float *height_m, float *a_max_db);

/**
 * @brief Mount from its name: "chest", "back", "right_wrist", "left_wrist", "hand"
 * (also "handheld"), "custom" -- the names trk-sim and the configs use.
 * @param name  NUL-terminated name; not NULL
 * @param mount receives the mount; not NULL
 * @return TRK_OK; TRK_E_ARG for NULL pointers; TRK_E_NOTFOUND for an unknown name.
 */
trk_status_t trk_body_mount_parse(const char *name, trk_body_mount_t *mount);

/** Canonical name of @p mount ("chest", ...), or "?" for an invalid value. Never NULL. */
const char *trk_body_mount_name(uint32_t mount);

/**
 * @brief Adds a tag with the defaults of its mount (offset 0, no table).
 * @param b      body
 * @param tag_id wire id; unique within the entity
 * @param mount  a trk_body_mount_t
 * @param index  receives the tag's index in b->tags (may be NULL)
 * @return TRK_OK; TRK_E_ARG for a NULL @p b, an invalid mount or a duplicate id;
 *         TRK_E_RANGE if TRK_MAX_TAGS tags are configured already.
 */
trk_status_t trk_body_add_tag(trk_body_t *b, uint64_t tag_id, uint32_t mount, uint32_t *index);

/**
 * @brief Checks the settings of @p b.
 * @return TRK_OK; TRK_E_ARG if @p b is NULL, the model, heading source or a mount is
 *         invalid, comp_db is negative or not finite, never_after is 0, a tag's angle, height
 *         or offset is not finite, or two tags share an id; TRK_E_RANGE if n_tags > TRK_MAX_TAGS;
 *         TRK_E_STATE if the model is TABLE and a table has an invalid shape.
 */
trk_status_t trk_body_check(const trk_body_t *b);

/** 1 if @p b changes any RSS (a model other than NONE, or a non-zero offset), else 0. */
int trk_body_active(const trk_body_t *b);

/**
 * @brief Plugs @p b into a tracker configuration (before trk_tracker_init()).
 * If @p b is not active, comp_fn and comp_user are set to NULL: the entity is tracked
 * exactly as without compensation. @p b must then stay at the same address while the
 * tracker is used.
 * @return TRK_OK; TRK_E_ARG if @p cfg is NULL; otherwise as trk_body_check().
 */
trk_status_t trk_body_install(trk_body_t *b, trk_tracker_cfg_t *cfg);

/**
 * @brief Binds the slots of @p m to the configured tags (by tag_id) and counts reports.
 * Call it with every measurement, just before trk_tracker_update() with the same @p m.
 * A configured tag absent from @p m (or with no AP in its slot) is simply not matched: the
 * entity goes on with the other tags. Slots of unknown tag ids get no compensation and are
 * counted in n_unknown_tags.
 * @return TRK_OK; TRK_E_ARG for NULL pointers or m->n_tags > TRK_MAX_TAGS.
 */
trk_status_t trk_body_prepare(trk_body_t *b, const trk_meas_t *m);

/**
 * @brief Takes the heading for the next update from a tracker result (source TRACKER):
 * the published RT heading is the eq. 3.5 estimate O(t+1). An update without an RT
 * position leaves the heading unchanged; a restart makes it unknown again (as the tracker's).
 * @param b   body; NULL is ignored
 * @param out result of the trk_tracker_update() just made; NULL is ignored
 */
void trk_body_observe(trk_body_t *b, const trk_update_out_t *out);

/**
 * @brief Sets the heading used from the next update on (source EXTERNAL).
 * @param b           body
 * @param heading_rad [rad] CCW from +x; NaN = unknown (no orientation term)
 * @return TRK_OK; TRK_E_ARG if @p b is NULL or the value is infinite;
 *         TRK_E_STATE if heading_src is not TRK_BODY_HEADING_EXTERNAL.
 */
trk_status_t trk_body_set_heading(trk_body_t *b, float heading_rad);

/**
 * @brief Flags of configured tag @p index (TRK_BODY_TAG_NEVER, TRK_BODY_TAG_MISSING).
 * @return the flags; 0 for a tag that reports, and for an invalid @p b or @p index.
 */
uint32_t trk_body_tag_flags(const trk_body_t *b, uint32_t index);

/**
 * @brief The compensation hook (a trk_comp_fn; user is the trk_body_t): the calibration
 * offset of the slot's tag plus, when the heading is known, the model's C_b(azimuth,
 * elevation) from the tag at @p cell towards AP @p ap. Installed by trk_body_install().
 * @return the term [dB] subtracted from the measured RSS; 0 for unknown slots.
 */
float trk_body_comp(void *user, const trk_site_t *site, uint32_t cell, uint32_t prev_cell, uint32_t tag,
                    uint32_t ap);

/**
 * @brief The batch form of trk_body_comp() (a trk_comp_cell_fn, installed with it): shifts
 * every pair of one cell by exactly what trk_body_comp() returns for it, with the per-tag
 * set-up (slot, heading, geometry, grid) done once per call instead of once per pair.
 */
void trk_body_comp_cell(void *user, const trk_site_t *site, uint32_t cell, uint32_t prev_cell,
                        trk_comp_pair_t *pairs, uint32_t n);

/**
 * @brief Bytes trk_body_geom_init() needs: 4 x n_cells x n_aps x (1 + @p n_heights) plus a
 * header (the example office at 1 m with the two default mount heights: 0.98 MB).
 * @param site the site
 * @param n_heights distinct tag heights, 1..TRK_BODY_GEOM_MAX_HEIGHTS
 * @param bytes receives the size
 * @return TRK_OK; TRK_E_ARG for NULL or a bad @p n_heights; TRK_E_RANGE if the size does not
 *         fit a size_t.
 */
trk_status_t trk_body_geom_size(const trk_site_t *site, uint32_t n_heights, size_t *bytes);

/**
 * @brief Precomputes, for the direction-table model, the azimuth of every AP seen from every
 * cell and the elevation for each tag height: exactly the values trk_body_comp() computes per
 * call otherwise (same expressions, so the compensation is bit-identical), leaving it the
 * table lookup. Set trk_body_t::geom to the result; tags whose height_m is none of
 * @p heights_m (compared exactly), and sites other than @p site, fall back to the per-call
 * computation. The site's cells and APs must not change while the geometry is in use.
 * @param buf caller memory, TRK_ALIGN-aligned, at least trk_body_geom_size() bytes
 * @param len bytes at @p buf
 * @param site the site the trackers run on
 * @param heights_m tag heights above the floor [m], finite, @p n_heights of them
 * @param n_heights 1..TRK_BODY_GEOM_MAX_HEIGHTS
 * @param out receives the geometry (inside @p buf)
 * @return TRK_OK; TRK_E_ARG for NULL, misaligned @p buf, a bad count or height;
 *         TRK_E_NOMEM if @p len is too small; TRK_E_RANGE as trk_body_geom_size().
 */
trk_status_t trk_body_geom_init(void *buf, size_t len, const trk_site_t *site, const float *heights_m,
                                uint32_t n_heights, const trk_body_geom_t **out);

/**
 * @brief Bytes trk_body_fine_init() needs: per table 8 KiB (2 x 1024 azimuths x 4 bytes) per
 * elevation row (whole degree) that some (cell, AP, height) of the geometry falls on, at most
 * 181 rows (1.48 MB), plus (1 + 4 x n_heights) bytes per (cell, AP) of the geometry's site
 * (the example office at 1 m: 1.00 MB with one table and 2 heights, 2.96 MB with six tables
 * and 4 heights). The geometry's angles are scanned for the rows.
 * @param geom the geometry the grids are for
 * @param n_tables 1..TRK_BODY_FINE_MAX_TABLES
 * @param bytes receives the size
 * @return TRK_OK; TRK_E_ARG for NULL or a bad count; TRK_E_RANGE if it does not fit a size_t.
 */
trk_status_t trk_body_fine_size(const trk_body_geom_t *geom, uint32_t n_tables, size_t *bytes);

/**
 * @brief Resamples direction tables for the table model: each table at 1024 azimuths x 181
 * elevations (every 0.35 and 1 degree, trk_body_table_eval() at each grid point; only the
 * rows the site uses are stored) and the azimuth and elevation of every (cell, AP) of @p geom
 * quantised to that grid, one 32-bit word per (height, cell, AP), so the term costs two
 * integer operations and two loads per (cell, tag, AP). The value is the table's
 * at the nearest grid point: it differs from the bilinear trk_body_table_eval() at the exact
 * angles by at most half a grid step times the table's slope (docs/body.md: <= 0.1 dB for
 * the parametric tables). Set trk_body_t::fine (with trk_body_t::geom = @p geom) to use it;
 * a tag whose table is not among @p tables, or whose height is not in @p geom, keeps the
 * exact per-call value. The tables and the geometry must outlive the grids, unchanged.
 * @param buf caller memory, TRK_ALIGN-aligned, at least trk_body_fine_size() bytes
 * @param len bytes at @p buf
 * @param geom the site geometry (trk_body_geom_init())
 * @param tables the direction tables (checked with trk_body_table_check())
 * @param n_tables 1..TRK_BODY_FINE_MAX_TABLES
 * @param out receives the grids (inside @p buf)
 * @return TRK_OK; TRK_E_ARG for NULL, misaligned @p buf or a bad count; TRK_E_FORMAT for a
 *         bad table; TRK_E_NOMEM if @p len is too small; TRK_E_RANGE as trk_body_fine_size().
 */
trk_status_t trk_body_fine_init(void *buf, size_t len, const trk_body_geom_t *geom,
                                const trk_body_table_t *const *tables, uint32_t n_tables,
                                const trk_body_fine_t **out);

/**
 * @brief Eq. 3.8: +comp_db/2 when the AP is in front of the tag (-90 < az <= 90 deg),
 * -comp_db/2 behind.
 * @param az_rad azimuth of the AP from the tag's normal [rad], any value (wrapped)
 * @param comp_db the compensation range [dB]
 * @return the term [dB]; 0 for a non-finite @p az_rad.
 */
float trk_body_ou(float az_rad, float comp_db);

/**
 * @brief Direction from a tag at the centre of @p cell, at @p height_m, whose normal points
 * to @p normal_rad, to AP @p ap of @p site.
 * @param az_rad receives the azimuth relative to the normal, in (-pi, pi]; 0 for an AP
 *               straight above or below the cell centre (counted as in front)
 * @param el_rad receives the elevation, in [-pi/2, pi/2]
 * @return TRK_OK; TRK_E_ARG for NULL pointers, out-of-range indices or a non-finite angle.
 */
trk_status_t trk_body_angles(const trk_site_t *site, uint32_t cell, uint32_t ap, float normal_rad,
                             float height_m, float *az_rad, float *el_rad);

/**
 * @brief Orientation error of eq. 3.7: |est - exact| wrapped to [0, 180] degrees.
 * @return the error [deg]; NaN if an input is not finite.
 */
float trk_body_orientation_error_deg(float est_deg, float exact_deg);

/* ---- direction tables ------------------------------------------------------------------ */

/**
 * @brief Checks the shape of a table (counts within the maxima, elevations strictly
 * ascending in [-90, 90], finite values).
 * @return TRK_OK; TRK_E_ARG if @p t is NULL; TRK_E_FORMAT for a bad shape or value.
 */
trk_status_t trk_body_table_check(const trk_body_table_t *t);

/**
 * @brief Value of the table at (@p az_rad, @p el_rad) [dB], bilinear (see trk_body_table_t).
 * @param t      a table that passes trk_body_table_check() (the elevation row is found by a
 *               binary search over the strictly ascending el_deg; for rows out of order the
 *               value is one of the table's, but unspecified)
 * @param az_rad azimuth [rad], any finite value (wrapped)
 * @param el_rad elevation [rad]
 * @return the gain; 0 for a NULL table or non-finite angles.
 */
float trk_body_table_eval(const trk_body_table_t *t, float az_rad, float el_rad);

/**
 * @brief The parametric default (docs/body.md, an estimate, not a measurement):
 * gain = -a_max_db * ((1 - cos az) / 2)^k * cos(el)^m, i.e. no loss towards the tag's
 * normal, a_max_db straight behind, less shadowing towards steep elevations. Not normalised
 * (call trk_body_table_normalize()).
 * @param t        receives the table
 * @param a_max_db loss straight behind [dB], >= 0
 * @param k        shape exponent (> 0; default 1.5)
 * @param m        elevation exponent (>= 0; 1..2)
 * @param n_az     azimuth samples, 4..TRK_BODY_TABLE_MAX_AZ
 * @param n_el     elevation rows from -90 to 90 deg, 2..TRK_BODY_TABLE_MAX_EL
 * @return TRK_OK; TRK_E_ARG for a NULL @p t or a parameter out of range.
 */
trk_status_t trk_body_table_parametric(trk_body_table_t *t, float a_max_db, float k, float m, uint32_t n_az,
                                       uint32_t n_el);

/**
 * @brief The parametric default at one direction, the formula trk_body_table_parametric()
 * samples: -a_max_db * ((1 - cos az) / 2)^k * max(cos el, 0)^m, in double precision. A
 * simulator that shadows with "the product's body model" calls this rather than restating
 * it (tools/trktools/sim.py does, through trk_body_param_gains()).
 * @param a_max_db loss straight behind [dB]
 * @param k        shape exponent
 * @param m        elevation exponent
 * @param az_rad   azimuth of the AP from the tag's normal [rad]
 * @param el_rad   elevation of the AP seen from the tag [rad]
 * @return the gain [dB] (<= 0 for a_max_db >= 0); the parameters are not checked (NaN in,
 *         NaN out): trk_body_table_parametric() checks its own.
 */
double trk_body_param_gain(double a_max_db, double k, double m, double az_rad, double el_rad);

/**
 * @brief trk_body_param_gain() over arrays: out_db[i] = gain at (az_rad[i], el_rad[i]).
 * @param a_max_db loss straight behind [dB], finite, >= 0
 * @param k        shape exponent, finite, > 0
 * @param m        elevation exponent, finite, >= 0
 * @param az_rad   @p n azimuths [rad]
 * @param el_rad   @p n elevations [rad]
 * @param n        number of directions (0 allowed: nothing written)
 * @param out_db   receives @p n gains [dB]
 * @return TRK_OK; TRK_E_ARG for a NULL array with n > 0 or a parameter out of range.
 */
trk_status_t trk_body_param_gains(double a_max_db, double k, double m, const double *az_rad,
                                  const double *el_rad, size_t n, double *out_db);

/**
 * @brief Normalises a table as the seed does for its S4L patterns: every elevation row is
 * shifted to zero mean over the full rotation (so the calibration offset, itself a mean
 * over a full rotation, stays unbiased), then, if @p range_db > 0, the whole table is
 * scaled so that max - min == @p range_db. A flat table stays all zeros.
 * @return TRK_OK; TRK_E_ARG for a NULL @p t or a negative / non-finite @p range_db;
 *         TRK_E_FORMAT as trk_body_table_check().
 */
trk_status_t trk_body_table_normalize(trk_body_table_t *t, float range_db);

/**
 * @brief Parses a direction table from CSV text in a caller buffer (format in docs/body.md):
 * '#' comment lines and blank lines anywhere, then the header
 * `azimuth_deg,elevation_deg,gain_db`, then one row per sample. Azimuths (taken modulo
 * 360) must be uniformly spaced from 0, every (azimuth, elevation) pair must be present
 * once; a repeated pair with the same value (e.g. 0 and 360) is accepted. The table is
 * not normalised.
 * @param text text; need not be NUL-terminated
 * @param len  bytes of @p text
 * @param t    receives the table (undefined on error)
 * @param err  receives the line and message on error (may be NULL)
 * @return TRK_OK; TRK_E_ARG for NULL @p text or @p t; TRK_E_FORMAT for malformed text,
 *         a missing or duplicated sample or non-uniform azimuths; TRK_E_RANGE for more
 *         azimuths or elevations than the maxima.
 */
trk_status_t trk_body_table_parse_csv(const char *text, size_t len, trk_body_table_t *t,
                                      trk_body_csv_err_t *err);

#ifdef __cplusplus
}
#endif
#endif /* TRK_BODY_H */
