/* Reachability builder (reach.c). */
#ifndef TRK_REACH_INT_H
#define TRK_REACH_INT_H

#include <stddef.h>
#include "trk/plan.h"

/* Grid radius (in squares) a walk of step_m can reach. */
uint32_t trk__reach_radius(float step_m, float cs);
/* Upper bound of the cells reachable from one cell (cells within octile distance step). */
uint32_t trk__reach_bound(float step_m, float cs);
/* Temporary bytes needed by trk__reach_build. */
size_t trk__reach_temp_bytes(uint32_t n_cells, float step_m, float cs);
/* Build the CSR table; cap = entries available in idx. Cells [0, n_grid) are the floors'
 * grid cells, [n_grid, n_cells) the connectors' transit cells (conn: compiled connectors). */
trk_status_t trk__reach_build(const trk_plan_t *p, const trk_floor_t *fl, const uint32_t *grid_map,
                              const trk_cell_t *cells, uint32_t n_grid, const trk_connector_t *conn,
                              uint32_t n_conn, uint32_t n_cells, float step_m, void *temp, uint32_t *off,
                              uint32_t *idx, uint64_t cap, uint32_t *n_reach);

#endif
