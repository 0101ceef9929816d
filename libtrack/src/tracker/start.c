/* Robust start position (seed sec. 2.4.3): candidate starts on circles around the basic fix,
 * so a wrong first room can be left again without crossing walls. */
#include <math.h>
#include "trk/plan.h"
#include "tracker_int.h"

/* Nearest cell of the given floor by a linear scan: for sites without a grid map (built in
 * memory by hand or by tests). Ties go to the lowest index. */
static uint32_t prv_snap_scan(const trk_site_t *site, float x, float y, uint8_t floor)
{
    uint32_t c, best = 0;
    float best_d = INFINITY;
    for (c = 0; c < site->n_cells; c++) {
        const trk_cell_t *cl = &site->cells[c];
        float dx, dy, d;
        if (cl->floor != floor) {
            continue;
        }
        dx = cl->x - x;
        dy = cl->y - y;
        d = dx * dx + dy * dy;
        if (d < best_d) {
            best_d = d;
            best = c;
        }
    }
    return best;
}

/* Distance^2 from (x, y) to the cell in grid square (ix, iy), or -1 if none is there. */
static float prv_square_d2(const trk_site_t *site, const trk_floor_t *f, long ix, long iy, float x, float y,
                           uint32_t *cell)
{
    uint32_t c;
    float dx, dy;
    if (ix < 0 || iy < 0 || ix >= (long)f->nx || iy >= (long)f->ny) {
        return -1.0f;
    }
    c = site->grid_map[f->map_first + (uint32_t)iy * f->nx + (uint32_t)ix];
    if (c == TRK_CELL_NONE) {
        return -1.0f;
    }
    dx = site->cells[c].x - x;
    dy = site->cells[c].y - y;
    *cell = c;
    return dx * dx + dy * dy;
}

/* Nearest cell through the compiled grid map: squares in growing rings around the point,
 * stopping once a ring cannot hold anything nearer. Same answer as the scan (ties to the
 * lowest index), without touching every cell: a start at 0.2 m stays cheap. A square of ring d
 * is at least (d - 1) cell sizes plus the point's distance to the edge of its own square
 * away, so a point well inside a square with a cell is done after ring 0 (the soft outputs
 * place their means this way twice per update). */
static uint32_t prv_snap(const trk_site_t *site, float x, float y, uint8_t floor)
{
    const trk_floor_t *f;
    float p = site->cell_size_m, best_d = INFINITY;
    float gx, gy, edge;
    long ix, iy, d, dmax;
    uint32_t best = TRK_CELL_NONE;
    if (site->floors == NULL || site->grid_map == NULL || floor >= site->n_floors || !(p > 0.0f)) {
        return prv_snap_scan(site, x, y, floor);
    }
    f = &site->floors[floor];
    gx = floorf((x - f->x0) / p);
    gy = floorf((y - f->y0) / p);
    if (!(fabsf(gx) < 1e6f && fabsf(gy) < 1e6f)) {
        /* far off the grid (huge start spacing): not worth a ring search */
        return prv_snap_scan(site, x, y, floor);
    }
    ix = (long)gx;
    iy = (long)gy;
    {
        float fx = x - (f->x0 + gx * p), fy = y - (f->y0 + gy * p);
        float ex = fx < p - fx ? fx : p - fx, ey = fy < p - fy ? fy : p - fy;
        /* less a margin for the rounding of the above: the bound must never exclude a tie */
        edge = (ex < ey ? ex : ey) - 1e-3f * p;
        edge = edge > 0.0f ? edge : 0.0f;
    }
    dmax = (long)(f->nx > f->ny ? f->nx : f->ny) + (ix < 0 ? -ix : ix) + (iy < 0 ? -iy : iy);
    for (d = 0; d <= dmax; d++) {
        long k;
        if (best != TRK_CELL_NONE && d > 0 && ((float)d - 1.0f) * p + edge > sqrtf(best_d)) {
            break;
        }
        for (k = -d; k <= d; k++) {
            /* the ring's four sides; corners are visited twice, which is harmless */
            long sx[4], sy[4];
            int e;
            sx[0] = ix + k;
            sy[0] = iy - d;
            sx[1] = ix + k;
            sy[1] = iy + d;
            sx[2] = ix - d;
            sy[2] = iy + k;
            sx[3] = ix + d;
            sy[3] = iy + k;
            for (e = 0; e < 4; e++) {
                uint32_t c = 0;
                float d2 = prv_square_d2(site, f, sx[e], sy[e], x, y, &c);
                if (d2 >= 0.0f && (d2 < best_d || (d2 == best_d && c < best))) {
                    best_d = d2;
                    best = c;
                }
            }
        }
    }
    return best != TRK_CELL_NONE ? best : prv_snap_scan(site, x, y, floor);
}

uint32_t trk_prv_locate(const trk_site_t *site, float x, float y, uint8_t floor, int *inside)
{
    uint32_t c = prv_snap(site, x, y, floor);
    const trk_cell_t *cl = &site->cells[c];
    float half = 0.5f * site->cell_size_m;
    if (site->floors != NULL && site->grid_map != NULL && floor < site->n_floors && half > 0.0f) {
        const trk_floor_t *f = &site->floors[floor];
        float gx = floorf((x - f->x0) / site->cell_size_m), gy = floorf((y - f->y0) / site->cell_size_m);
        *inside = gx >= 0.0f && gy >= 0.0f && gx < (float)f->nx && gy < (float)f->ny &&
                  site->grid_map[f->map_first + (uint32_t)gy * f->nx + (uint32_t)gx] == c;
    } else {
        *inside = half > 0.0f && fabsf(cl->x - x) <= half && fabsf(cl->y - y) <= half;
    }
    return c;
}

uint32_t trk_prv_start_around(const trk_site_t *site, uint32_t fix, uint32_t levels, float spacing_m,
                              uint32_t *cells)
{
    /* cos/sin of k * 45 degrees, exact to float precision. */
    static const float dir[8][2] = {
        {1.0f, 0.0f},  {0.70710678f, 0.70710678f},   {0.0f, 1.0f},  {-0.70710678f, 0.70710678f},
        {-1.0f, 0.0f}, {-0.70710678f, -0.70710678f}, {0.0f, -1.0f}, {0.70710678f, -0.70710678f}};
    const trk_cell_t *fc = &site->cells[fix];
    uint32_t count = 0, lv, k, j;
    cells[count++] = fix;
    for (lv = 1; lv <= levels; lv++) {
        float r = spacing_m * (float)lv;
        for (k = 0; k < 8; k++) {
            uint32_t c = prv_snap(site, fc->x + r * dir[k][0], fc->y + r * dir[k][1], fc->floor);
            /* Starts that snap to the same cell coincide. */
            for (j = 0; j < count && cells[j] != c; j++) {
            }
            if (j == count) {
                cells[count++] = c;
            }
        }
    }
    return count;
}
