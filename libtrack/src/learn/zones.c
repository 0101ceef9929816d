/* The zones learning works on: rooms, and automatic squares for the cells without a room
 * (trk_learn_zones(), docs/learning.md "Automatic zones"). */
#include <math.h>
#include <string.h>
#include "trk/learn.h"
#include "trk/plan.h"

trk_status_t trk_learn_zones(const trk_site_t *site, float zone_m, uint16_t *zone_of_cell, uint32_t *n_zones)
{
    /* The square of each automatic zone so far (zones >= n_rooms): at most TRK_MAX_ROOMS
     * zones in all, so a fixed table (2 KiB of stack, once per site) finds a square's zone
     * by a scan instead of a map sized by the floor. */
    uint32_t sq_of[TRK_MAX_ROOMS];
    uint32_t c, n;
    if (!site || !zone_of_cell || !n_zones || !(zone_m > 0.0f) || !isfinite(zone_m) ||
        (site->n_cells && (!site->cells || !site->floors)) || site->n_floors == 0)
        return TRK_E_ARG;
    n = site->n_rooms;
    for (c = 0; c < site->n_cells; c++) {
        const trk_cell_t *cl = &site->cells[c];
        const trk_floor_t *fl;
        uint32_t cols, sq, k;
        if (cl->room != TRK_ROOM_NONE && cl->room < site->n_rooms) {
            zone_of_cell[c] = cl->room;
            continue;
        }
        if (cl->floor >= site->n_floors)
            return TRK_E_ARG;
        fl = &site->floors[cl->floor];
        cols = (uint32_t)ceilf((float)fl->nx * site->cell_size_m / zone_m) + 1u;
        sq = (uint32_t)floorf((cl->y - fl->y0) / zone_m) * cols + (uint32_t)floorf((cl->x - fl->x0) / zone_m);
        /* The floor goes into the key: squares of two floors are two zones. */
        sq = sq * TRK_MAX_FLOORS + cl->floor;
        for (k = site->n_rooms; k < n && sq_of[k] != sq; k++)
            ;
        if (k == n) {
            if (n >= TRK_MAX_ROOMS)
                return TRK_E_RANGE;
            sq_of[n++] = sq;
        }
        zone_of_cell[c] = (uint16_t)k;
    }
    *n_zones = n;
    return TRK_OK;
}

trk_status_t trk_learn_apply_zones(const trk_site_t *base, const uint16_t *zones, uint32_t n_zones,
                                   const float *offsets, int16_t *rss)
{
    uint32_t c, a;
    size_t i, n_pairs;
    if (!base || !offsets || !rss || (base->n_cells && !base->rss) || rss == base->rss)
        return TRK_E_ARG;
    if (!zones)
        n_zones = base->n_rooms;
    n_pairs = (size_t)n_zones * base->n_aps;
    for (i = 0; i < n_pairs; i++)
        if (!isfinite(offsets[i]))
            return TRK_E_ARG;
    if (zones)
        for (c = 0; c < base->n_cells; c++)
            if (zones[c] >= n_zones)
                return TRK_E_ARG;
    for (c = 0; c < base->n_cells; c++) {
        uint16_t z = zones ? zones[c] : base->cells[c].room;
        for (a = 0; a < base->n_aps; a++) {
            size_t k = (size_t)c * base->n_aps + a;
            int16_t v = base->rss[k];
            if (v != TRK_RSS_NONE && z != TRK_ROOM_NONE && z < n_zones) {
                float w = (float)v + offsets[(size_t)z * base->n_aps + a] * TRK_RSS_SCALE;
                w = floorf(w + 0.5f);
                if (w > (float)INT16_MAX)
                    w = (float)INT16_MAX;
                if (w < (float)(INT16_MIN + 1))
                    w = (float)(INT16_MIN + 1);
                v = (int16_t)w;
            }
            rss[k] = v;
        }
    }
    return TRK_OK;
}
