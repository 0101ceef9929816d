/**
 * @file trk/site.h
 * @brief The loaded site: the read-only tables the online tracker works on.
 *
 * A trk_site_t is a view over caller-owned memory (normally a compiled site file loaded by
 * trk_sitefile_load(), or tables built in memory by the site compiler). The tracker,
 * baselines, body compensation and learning read only this structure, so the online phase
 * never touches geometry. Many trackers share one site; it is never written after load.
 *
 * Units: metres, dBm, seconds. Coordinates are site coordinates (x east, y north), the same
 * as in the site JSON.
 */
#ifndef TRK_SITE_H
#define TRK_SITE_H

#include <stdint.h>
#include <stddef.h>
#include "trk/opt.h"
#include "trk/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Room index of a cell that belongs to no room. */
#define TRK_ROOM_NONE 0xFFFFu
/** Radio map value meaning "this AP is not expected to hear a tag in this cell". */
#define TRK_RSS_NONE INT16_MIN
/** Radio map values are stored in hundredths of a dB (centi-dBm): -65.25 dBm is -6525. */
#define TRK_RSS_SCALE 100

struct trk_floor;
struct trk_plan;
struct trk_radio_aux;

/** One walkable grid cell (a candidate position of the tracker). */
typedef struct trk_cell {
    float x;       /**< centre x [m] */
    float y;       /**< centre y [m] */
    uint16_t room; /**< index into trk_site_t::rooms, or TRK_ROOM_NONE */
    uint8_t floor; /**< index into the site's floors */
    uint8_t flags; /**< TRK_CELL_TRANSIT or 0 */
} trk_cell_t;

/**
 * trk_cell_t::flags: the cell is a step inside a connector (stairs, lift) between two
 * floors, not a square of a floor's grid. Such cells follow the grid cells, are not in
 * grid_map, have no room, and carry the floor of the nearer end; reach links them in a
 * chain from one end cell to the other (trk/plan.h, trk_connector_t).
 */
#define TRK_CELL_TRANSIT 0x01u

/** One access point / ceiling node. */
typedef struct trk_ap {
    uint32_t id;     /**< node id as reported on the wire (adapter frames' `ap`) */
    float x, y, z;   /**< position [m]; z is height above the floor */
    float offset_db; /**< per-AP offset added to measured RSS before matching [dB] */
    uint8_t floor;   /**< floor index */
} trk_ap_t;

/** One named room. */
typedef struct trk_room {
    char name[TRK_NAME_MAX]; /**< NUL-terminated UTF-8 name */
    uint8_t floor;           /**< floor index */
} trk_room_t;

/**
 * The loaded site. All pointers reference caller-owned, read-only memory.
 *
 * Reachability (CSR): the cells reachable from cell c within one update (walking distance
 * <= step_m, never through a wall, doors being the openings) are
 * reach_idx[reach_off[c] .. reach_off[c+1]-1], sorted ascending and always including c.
 * A gap of k updates is defined as k applications of this relation (see docs/site.md).
 */
typedef struct trk_site {
    uint32_t n_cells;          /**< walkable cells */
    uint16_t n_aps;            /**< access points, <= TRK_MAX_APS */
    uint16_t n_rooms;          /**< rooms, <= TRK_MAX_ROOMS */
    uint8_t n_floors;          /**< floors, >= 1 */
    float cell_size_m;         /**< grid pitch [m] */
    float step_m;              /**< walking distance covered by one reach step (vmax * dt) [m] */
    float dt_s;                /**< nominal update interval the reach table was built for [s] */
    const trk_cell_t *cells;   /**< [n_cells] */
    const trk_ap_t *aps;       /**< [n_aps] */
    const trk_room_t *rooms;   /**< [n_rooms] */
    const int16_t *rss;        /**< [n_cells * n_aps], cell-major: rss[c * n_aps + a], centi-dBm */
    const uint32_t *reach_off; /**< [n_cells + 1] */
    const uint32_t *reach_idx; /**< [reach_off[n_cells]] */

    /* ---- Added by the site compiler (fields above are the tracker contract). ---- */
    uint32_t n_reach;                /**< reach_off[n_cells]: entries of reach_idx */
    const struct trk_floor *floors;  /**< [n_floors] floors with their grid layout (trk/plan.h) */
    const uint32_t *grid_map;        /**< [grid_map_len] grid square -> cell index or TRK_CELL_NONE */
    uint32_t grid_map_len;           /**< sum over floors of nx * ny */
    const struct trk_plan *plan;     /**< geometry, AP sets, radio settings (trk/plan.h) */
    const struct trk_radio_aux *aux; /**< model state for point queries (trk/radio.h) */
} trk_site_t;

/** grid_map value of a grid square that holds no walkable cell. */
#define TRK_CELL_NONE 0xFFFFFFFFu

/** Raw radio map value of cell @p c for AP index @p a: centi-dBm, or TRK_RSS_NONE.
 *  No bounds checks: c < n_cells and a < n_aps are the caller's duty. */
static inline int16_t trk_site_rss_raw(const trk_site_t *s, uint32_t c, uint16_t a)
{
    return s->rss[(size_t)c * s->n_aps + a];
}

#ifdef __cplusplus
}
#endif
#endif /* TRK_SITE_H */
