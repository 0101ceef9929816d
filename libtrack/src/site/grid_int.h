/* Grid helpers shared by grid.c, reach.c and compile.c. */
#ifndef TRK_GRID_INT_H
#define TRK_GRID_INT_H

#include <math.h>
#include "trk/plan.h"

/* Floors with their grid layout; *map_len = total grid squares. */
trk_status_t trk__grid_layout(const trk_plan_t *p, trk_floor_t *out, uint32_t *map_len);
/* Classify every square; grid_map / cells may be NULL (counting pass). */
trk_status_t trk__grid_cells(const trk_plan_t *p, const trk_floor_t *fl, uint32_t *grid_map,
                             trk_cell_t *cells, uint32_t *n_cells);

static inline double floor_div(float v, float origin, float cs)
{
    return floor(((double)v - origin) / cs);
}

#endif
