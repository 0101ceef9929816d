/* Robust start position (seed sec. 2.4.3): candidate starts on circles around the basic fix,
 * so a wrong first room can be left again without crossing walls. */
#include <math.h>
#include "tracker_int.h"

/* Nearest cell of the given floor. A linear scan: it runs only at (re)starts, and the site
 * view has no spatial index. */
static uint32_t prv_snap(const trk_site_t *site, float x, float y, uint8_t floor)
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

uint32_t trk_prv_start_cells(const trk_site_t *site, const trk_prv_pair_t *pairs, uint32_t n,
                             float missing_c, uint32_t levels, float spacing_m, uint32_t *cells)
{
    /* cos/sin of k * 45 degrees, exact to float precision. */
    static const float dir[8][2] = {
        {1.0f, 0.0f}, {0.70710678f, 0.70710678f}, {0.0f, 1.0f}, {-0.70710678f, 0.70710678f},
        {-1.0f, 0.0f}, {-0.70710678f, -0.70710678f}, {0.0f, -1.0f}, {0.70710678f, -0.70710678f}
    };
    double mse;
    uint32_t fix = trk_prv_basic_cell(site, pairs, n, missing_c, &mse);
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
