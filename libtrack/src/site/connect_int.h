/* Connectors between floors (connect.c), used by the compiler and the reach builder. */
#ifndef TRK_CONNECT_INT_H
#define TRK_CONNECT_INT_H

#include "trk/plan.h"

/* Transit cells of connector c: ceil(travel_s / dt_s) - 1, at least 0. */
uint32_t trk__connector_transit(const trk_connector_t *c, float dt_s);
/* Transit cells of every connector of the plan. */
uint32_t trk__connectors_cells(const trk_plan_t *p);
/* Copies the plan's connectors into conn with their compiled fields (end cells from the grid,
 * transit cells numbered from n_grid) and writes the transit cells after the grid cells.
 * TRK_E_FORMAT: an end point is not on a walkable cell of its floor (*bad = 1 + its index). */
trk_status_t trk__connectors_place(const trk_plan_t *p, const trk_floor_t *fl, const uint32_t *map,
                                   trk_cell_t *cells, uint32_t n_grid, trk_connector_t *conn, uint32_t *bad);
/* Cells that `cell` reaches through connectors in one update (besides its floor's reach):
 * an end cell its first step, a transit cell its neighbours and itself. Writes at most cap. */
uint32_t trk__connector_links(const trk_connector_t *conn, uint32_t n_conn, uint32_t cell, uint32_t *out,
                              uint32_t cap);
/* Tag height above `floor` (the cell's floor) for a transit cell: rx height plus the share of
 * the floors' height difference covered at that step; rx_height_m for any other cell. */
float trk__connector_z(const trk_plan_t *p, const trk_connector_t *conn, uint32_t n_conn, uint32_t cell,
                       float rx_height_m, uint32_t floor);

#endif
