/**
 * @file trk/plan.h
 * @brief The site model (floor plan): floors, walls, doors, rooms, obstacles, APs, AP sets,
 *        materials, radio and grid settings, optional occupancy map and survey.
 *
 * A trk_plan_t is the input of the site compiler (trk/compile.h) and, after loading a
 * compiled site file, a view of the geometry stored in it (trk_site_t::plan). All arrays
 * are caller-owned. Polygons (outlines, rooms, obstacles) are runs of the shared vertex
 * array `verts` (first, count). Units: metres, dB, dBm.
 *
 * "seed": the thesis this library implements; full citation and equation table in
 * docs/references.md.
 */
#ifndef TRK_PLAN_H
#define TRK_PLAN_H

#include <stdint.h>
#include <stddef.h>
#include "trk/opt.h"
#include "trk/status.h"
#include "trk/geom.h"
#include "trk/site.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Radio map models (site setting `radio.model`). Values are stored in the site file. */
typedef enum trk_radio_model {
    TRK_RADIO_FREE_SPACE = 0,     /**< seed eq. 2.5: 20log10(d) + 20log10(f_MHz) - 27.55 */
    TRK_RADIO_SEED_TWO_SLOPE = 1, /**< seed eq. 4.3 ("TGn" in the seed): n1 to d_br, then n2 */
    TRK_RADIO_TGN = 2,            /**< IEEE 802.11 TGn (Erceg): FS to d_bp, then 35log10(d/d_bp) */
    TRK_RADIO_MULTI_WALL = 3,     /**< log-distance on the straight line + loss of each wall crossed */
    TRK_RADIO_DOMINANT_PATH = 4,  /**< WHIPP-like lowest-loss path through doors or walls */
    TRK_RADIO_SURVEY = 5          /**< measured survey: per-AP log-distance fit + IDW residuals */
} trk_radio_model_t;

/** A wall material and its penetration loss at 2.4 GHz. */
typedef struct trk_material {
    char name[TRK_NAME_MAX]; /**< NUL-terminated name, e.g. "concrete" */
    float loss_db;           /**< loss of one crossing [dB] */
} trk_material_t;

/** A wall segment. */
typedef struct trk_wall {
    trk_pt_t a, b;     /**< end points [m] */
    uint16_t material; /**< index into trk_plan_t::materials */
    uint8_t floor;     /**< floor index */
    uint8_t flags;     /**< reserved, 0 */
} trk_wall_t;

/**
 * A door: an opening in a wall that people walk through. The segment lies on the wall it
 * opens (within TRK_DOOR_TOL_M); a walking move or a radio ray that crosses a wall inside a
 * door segment passes through the door instead (door material loss, walking allowed).
 */
typedef struct trk_door {
    trk_pt_t a, b;     /**< jambs [m] */
    uint16_t material; /**< door leaf material (its loss replaces the wall's) */
    uint8_t floor;     /**< floor index */
    uint8_t flags;     /**< reserved, 0 */
} trk_door_t;

/** Distance within which a wall crossing counts as passing through a door [m]. */
#define TRK_DOOR_TOL_M 0.05f

/** A polygon: a run of trk_plan_t::verts. */
typedef struct trk_poly {
    uint32_t first; /**< index of the first vertex */
    uint32_t count; /**< number of vertices (>= 3) */
    uint8_t floor;  /**< floor index */
    uint8_t pad[3]; /**< 0 */
} trk_poly_t;

/** A named room (walkable area). */
typedef struct trk_plan_room {
    char name[TRK_NAME_MAX]; /**< NUL-terminated UTF-8 name */
    trk_poly_t poly;         /**< outline of the room */
} trk_plan_room_t;

/**
 * A floor. Input fields: name, z_m, outline. The grid fields are filled by the compiler
 * (a floor's grid is nx * ny cells of trk_site_t::cell_size_m, lower-left corner (x0, y0);
 * grid index (ix, iy) maps to trk_site_t::grid_map[map_first + iy * nx + ix]).
 */
typedef struct trk_floor {
    char name[TRK_NAME_MAX]; /**< NUL-terminated name */
    float z_m;               /**< elevation of the floor [m] */
    trk_poly_t outline;      /**< building outline (count 0: bounding box of the rooms) */
    float x0, y0;            /**< [compiled] lower-left corner of the grid [m] */
    uint32_t nx, ny;         /**< [compiled] grid size in cells */
    uint32_t map_first;      /**< [compiled] offset of this floor in grid_map */
} trk_floor_t;

/** Kinds of connector between floors (trk_connector_t::kind). */
typedef enum trk_connector_kind {
    TRK_CONNECTOR_STAIRS = 0, /**< walked: default travel time from its length and speed */
    TRK_CONNECTOR_LIFT = 1    /**< ridden: default travel time from the height and the lift's speed */
} trk_connector_kind_t;

/**
 * A connector between two floors: stairs or a lift, entered at point a on floor_a and left at
 * point b on floor_b (both on walkable cells). Input fields: name, a, b, floor_a, floor_b,
 * kind, travel_s. The compiler turns a traversal of travel_s into ceil(travel_s / dt_s) reach
 * steps: ceil(travel_s / dt_s) - 1 transit cells (TRK_CELL_TRANSIT) on the line from a to b,
 * chained from the end cell at a to the end cell at b, so a path changes floor only through
 * a connector and takes at least that many updates (docs/site.md "Floors and connectors").
 */
typedef struct trk_connector {
    char name[TRK_NAME_MAX];  /**< NUL-terminated name, unique in the site */
    trk_pt_t a, b;            /**< end points on floor_a and floor_b [m] */
    float travel_s;           /**< time from a to b [s], > 0 */
    uint32_t cell_a, cell_b;  /**< [compiled] end cells (grid cells containing a and b) */
    uint32_t first_cell;      /**< [compiled] first transit cell */
    uint32_t n_cells;         /**< [compiled] transit cells, first_cell .. first_cell + n_cells - 1 */
    uint8_t floor_a, floor_b; /**< floors of the ends (different) */
    uint8_t kind;             /**< trk_connector_kind_t */
    uint8_t pad;              /**< 0 */
} trk_connector_t;

/** A named AP set: indices (not ids) of APs, trk_plan_t::apset_members[first .. first+count-1]. */
typedef struct trk_apset {
    char name[TRK_NAME_MAX]; /**< NUL-terminated name, e.g. "ap10" */
    uint32_t first;          /**< first member */
    uint32_t count;          /**< number of members */
} trk_apset_t;

/** Radio model settings (site JSON `radio`); defaults from trk_radio_defaults(). */
typedef struct trk_radio_params {
    uint32_t model;              /**< trk_radio_model_t */
    float freq_mhz;              /**< carrier [MHz]; default 2400 */
    float tx_dbm;                /**< RSS = tx_dbm - path loss; default 0 dBm */
    float pl0_db;                /**< path loss at d0 (log-distance models); default 40.05 */
    float d0_m;                  /**< reference distance; default 1 m */
    float gamma;                 /**< path loss exponent (multi-wall, dominant path); default 2.0 */
    float n1, n2;                /**< seed two-slope exponents; default 2.0, 5.2 */
    float d_br_m;                /**< seed two-slope breakpoint; default 10 m */
    float tgn_bp_m;              /**< TGn breakpoint (5 m A-C, 10 D, 20 E, 30 F); default 10 m */
    float interaction_db_per_90; /**< dominant path: loss per 90 deg of direction change; default 5 */
    float floor_loss_db;         /**< loss per floor between AP and tag; default 18.3 (COST 231) */
    float rx_height_m;           /**< tag height above its floor; default 1.5 m (seed sec. 2.5) */
    float d_min_m;               /**< distances are clamped to at least this; default 0.1 m */
    float none_below_dbm;        /**< map values below this become TRK_RSS_NONE; default -300 (off) */
    float survey_idw_power;      /**< survey: inverse distance weighting exponent; default 2 */
    float survey_idw_radius_m;   /**< survey: residuals farther than this are ignored; default 15 m */
} trk_radio_params_t;

/** Grid and motion settings (site JSON `grid`). */
typedef struct trk_grid_params {
    float cell_m;   /**< grid pitch; default 1 m */
    float vmax_mps; /**< maximum walking speed; default 2 m/s */
    float dt_s;     /**< update interval; default 1 s. step_m = vmax_mps * dt_s */
} trk_grid_params_t;

/**
 * Walkable area as a ROS map_server occupancy map, already thresholded by the host loader:
 * walkable[row * width + col] is 1 for free, 0 for occupied/unknown. Row 0 is the BOTTOM
 * row (the PGM's last line), so pixel (col, row) covers
 * [x0 + col*res, x0 + (col+1)*res) x [y0 + row*res, y0 + (row+1)*res).
 */
typedef struct trk_occmap {
    uint32_t width, height;  /**< pixels */
    float resolution_m;      /**< pixel size [m] */
    float x0, y0;            /**< lower-left corner of pixel (0, 0) [m] (ROS `origin`) */
    uint8_t floor;           /**< floor the map belongs to */
    uint8_t pad[3];          /**< 0 */
    const uint8_t *walkable; /**< [width * height] */
} trk_occmap_t;

/** A survey point: mean measured RSS per AP, rss[p * n_aps + a]; NaN = AP not heard. */
typedef struct trk_survey {
    uint32_t n_points;     /**< number of points */
    const trk_pt_t *pts;   /**< [n_points] positions */
    const uint8_t *floors; /**< [n_points] floor of each point */
    const float *rss;      /**< [n_points * n_aps] dBm, NaN for missing */
} trk_survey_t;

/** The site model. Every array is caller-owned; counts may be 0 where an array is optional. */
typedef struct trk_plan {
    const trk_floor_t *floors;
    uint32_t n_floors; /**< >= 1 */
    const trk_pt_t *verts;
    uint32_t n_verts; /**< polygon vertices */
    const trk_material_t *materials;
    uint32_t n_materials;
    const trk_wall_t *walls;
    uint32_t n_walls;
    const trk_door_t *doors;
    uint32_t n_doors;
    const trk_plan_room_t *rooms;
    uint32_t n_rooms; /**< walkable areas */
    const trk_poly_t *obstacles;
    uint32_t n_obstacles; /**< non-walkable areas */
    const trk_ap_t *aps;
    uint32_t n_aps;
    const trk_apset_t *apsets;
    uint32_t n_apsets;
    const uint16_t *apset_members;
    uint32_t n_apset_members;
    const trk_occmap_t *occ;    /**< optional walkable bitmap (NULL: rooms define it) */
    const trk_survey_t *survey; /**< optional survey (required for TRK_RADIO_SURVEY) */
    trk_grid_params_t grid;     /**< grid and motion settings */
    trk_radio_params_t radio;   /**< radio model settings */
    const trk_connector_t *connectors;
    uint32_t n_connectors; /**< stairs and lifts between floors */
    /** [n_floors] loss of the slab under each floor [dB] (entry 0 unused): a path between
     *  floors fa < fb loses slab_loss_db[fa+1] + ... + slab_loss_db[fb] (ITU-R P.1238's floor
     *  penetration per floor crossed, one material per slab); NULL: radio.floor_loss_db each */
    const float *slab_loss_db;
} trk_plan_t;

/** @brief Documented defaults for the radio settings (see trk_radio_params_t). */
trk_radio_params_t trk_radio_defaults(void);

/** @brief Documented defaults for the grid settings: 1 m, 2 m/s, 1 s. */
trk_grid_params_t trk_grid_defaults(void);

/**
 * @brief The built-in material table (names and losses documented in docs/site-format.md).
 * @param n receives the number of entries (must not be NULL)
 * @return pointer to a static const table
 */
const trk_material_t *trk_material_defaults(uint32_t *n);

/**
 * @brief Model name for a trk_radio_model_t ("free_space", "seed_two_slope", "tgn",
 *        "multi_wall", "dominant_path", "survey"); "unknown" otherwise.
 */
const char *trk_radio_model_name(uint32_t model);

/**
 * @brief Parse a model name (exact, as produced by trk_radio_model_name()).
 * @param name NUL-terminated name; @param model receives the value
 * @return TRK_OK; TRK_E_ARG for NULL; TRK_E_NOTFOUND for an unknown name
 */
trk_status_t trk_radio_model_parse(const char *name, uint32_t *model);

/**
 * @brief Check a plan for consistency before compiling.
 *
 * Checks index ranges (materials, floors, vertices), polygon sizes, counts against
 * trk/opt.h maxima, positive settings, unique AP ids, a survey being present for the
 * survey model.
 * @param plan the plan (must not be NULL)
 * @param what if not NULL, receives a short static description of the first problem
 * @return TRK_OK; TRK_E_ARG for NULL; TRK_E_RANGE when a count exceeds a maximum;
 *         TRK_E_FORMAT for an inconsistent plan
 */
trk_status_t trk_plan_check(const trk_plan_t *plan, const char **what);

#ifdef __cplusplus
}
#endif
#endif /* TRK_PLAN_H */
