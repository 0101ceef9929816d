/* Reachability: for each cell, the cells within walking distance step_m, where a walk is a
 * chain of 8-connected grid moves (lengths cs and cs*sqrt(2)) between walkable cells, and
 * a move is allowed only if the straight segment between the two centres crosses no wall
 * outside a door opening and no obstacle edge (and, on occupancy-map floors, a diagonal
 * needs both orthogonal squares walkable). Dijkstra in a (2R+1)^2 window per source cell. */
#include <math.h>
#include <string.h>
#include "site_int.h"
#include "grid_int.h"
#include "reach_int.h"
#include "connect_int.h"

static const int k_dx[8] = {1, 1, 0, -1, -1, -1, 0, 1};
static const int k_dy[8] = {0, 1, 1, 1, 0, -1, -1, -1};

#define DIST_EPS 1e-4f

uint32_t trk__reach_radius(float step_m, float cs)
{
    return (uint32_t)floor((double)step_m / cs + 1e-6);
}

uint32_t trk__reach_bound(float step_m, float cs)
{
    int r = (int)trk__reach_radius(step_m, cs), dx, dy;
    uint32_t n = 0;
    for (dy = -r; dy <= r; dy++) {
        for (dx = -r; dx <= r; dx++) {
            int ax = dx < 0 ? -dx : dx, ay = dy < 0 ? -dy : dy;
            int mx = ax > ay ? ax : ay, mn = ax > ay ? ay : ax;
            double oct = ((double)(mx - mn) + mn * sqrt(2.0)) * cs;
            if (oct <= step_m + DIST_EPS * cs)
                n++;
        }
    }
    return n;
}

typedef struct hent {
    float key;
    uint32_t local;
} hent_t;

size_t trk__reach_temp_bytes(uint32_t n_cells, float step_m, float cs)
{
    size_t w = 2 * (size_t)trk__reach_radius(step_m, cs) + 1, t = 0;
    trk_size_add(&t, n_cells, 1);
    trk_size_add(&t, w * w, sizeof(float));
    trk_size_add(&t, 8 * w * w + 8, sizeof(hent_t));
    return t;
}

static void prv_hpush(hent_t *h, uint32_t *n, float key, uint32_t local)
{
    uint32_t i = (*n)++;
    while (i > 0) {
        uint32_t par = (i - 1) / 2;
        if (h[par].key <= key)
            break;
        h[i] = h[par];
        i = par;
    }
    h[i].key = key;
    h[i].local = local;
}

static hent_t prv_hpop(hent_t *h, uint32_t *n)
{
    hent_t top = h[0], last = h[--(*n)];
    uint32_t i = 0;
    for (;;) {
        uint32_t l = 2 * i + 1, m;
        if (l >= *n)
            break;
        m = (l + 1 < *n && h[l + 1].key < h[l].key) ? l + 1 : l;
        if (h[m].key >= last.key)
            break;
        h[i] = h[m];
        i = m;
    }
    if (*n > 0)
        h[i] = last;
    return top;
}

static uint32_t prv_cell_of(const trk_floor_t *f, const uint32_t *map, long gx, long gy)
{
    if (gx < 0 || gy < 0 || gx >= (long)f->nx || gy >= (long)f->ny)
        return TRK_CELL_NONE;
    return map[f->map_first + (uint32_t)gy * f->nx + (uint32_t)gx];
}

static void prv_move_masks(const trk_plan_t *p, const trk_floor_t *fl, const uint32_t *map,
                           const trk_cell_t *cells, uint32_t n_cells, uint8_t *mask)
{
    uint32_t c;
    const float cs = p->grid.cell_m;
    for (c = 0; c < n_cells; c++) {
        const trk_floor_t *f = &fl[cells[c].floor];
        long gx = (long)floor_div(cells[c].x, f->x0, cs);
        long gy = (long)floor_div(cells[c].y, f->y0, cs);
        int occ_floor = p->occ && p->occ->floor == cells[c].floor;
        int d;
        uint8_t m = 0;
        for (d = 0; d < 8; d++) {
            uint32_t n = prv_cell_of(f, map, gx + k_dx[d], gy + k_dy[d]);
            trk_pt_t a, b;
            if (n == TRK_CELL_NONE)
                continue;
            if (occ_floor && k_dx[d] && k_dy[d] &&
                (prv_cell_of(f, map, gx + k_dx[d], gy) == TRK_CELL_NONE ||
                 prv_cell_of(f, map, gx, gy + k_dy[d]) == TRK_CELL_NONE))
                continue;
            a.x = cells[c].x;
            a.y = cells[c].y;
            b.x = cells[n].x;
            b.y = cells[n].y;
            if (!trk__move_blocked(p, cells[c].floor, &a, &b))
                m |= (uint8_t)(1u << d);
        }
        mask[c] = m;
    }
}

/* Appends cell c's connector links to its row idx[from .. *total) and keeps the row sorted
 * ascending without duplicates (the documented CSR contract). */
static trk_status_t prv_add_links(const trk_connector_t *conn, uint32_t n_conn, uint32_t c, uint32_t *idx,
                                  uint64_t from, uint64_t *total, uint64_t cap)
{
    uint32_t links[3u * TRK_MAX_CONNECTORS + 2u], n, i;
    n = trk__connector_links(conn, n_conn, c, links, (uint32_t)(sizeof links / sizeof links[0]));
    for (i = 0; i < n; i++) {
        uint64_t k = *total, j;
        int dup = 0;
        for (j = from; j < *total; j++)
            dup |= idx[j] == links[i];
        if (dup)
            continue;
        if (*total >= cap || *total >= 0xFFFFFFFFu)
            return TRK_E_NOMEM;
        while (k > from && idx[k - 1] > links[i]) {
            idx[k] = idx[k - 1];
            k--;
        }
        idx[k] = links[i];
        (*total)++;
    }
    return TRK_OK;
}

trk_status_t trk__reach_build(const trk_plan_t *p, const trk_floor_t *fl, const uint32_t *grid_map,
                              const trk_cell_t *cells, uint32_t n_grid, const trk_connector_t *conn,
                              uint32_t n_conn, uint32_t n_cells, float step_m, void *temp, uint32_t *off,
                              uint32_t *idx, uint64_t cap, uint32_t *n_reach)
{
    const float cs = p->grid.cell_m;
    const long R = (long)trk__reach_radius(step_m, cs), W = 2 * R + 1;
    unsigned char *t = (unsigned char *)temp;
    uint8_t *mask = t;
    float *dist = (float *)(void *)(t + ((n_cells + 7u) & ~7u));
    hent_t *heap =
        (hent_t *)(void *)((unsigned char *)dist + (((size_t)W * W * sizeof(float) + 7u) & ~(size_t)7u));
    const float diag = (float)(cs * sqrt(2.0)), lim = step_m + DIST_EPS * cs;
    uint64_t total = 0;
    uint32_t c;

    prv_move_masks(p, fl, grid_map, cells, n_grid, mask);
    for (c = 0; c < n_grid; c++) {
        const trk_floor_t *f = &fl[cells[c].floor];
        long sx = (long)floor_div(cells[c].x, f->x0, cs);
        long sy = (long)floor_div(cells[c].y, f->y0, cs);
        uint32_t hn = 0, l;
        long lx, ly;

        for (l = 0; l < (uint32_t)(W * W); l++)
            dist[l] = INFINITY;
        dist[R * W + R] = 0.0f;
        prv_hpush(heap, &hn, 0.0f, (uint32_t)(R * W + R));
        while (hn > 0) {
            hent_t e = prv_hpop(heap, &hn);
            long ex = (long)(e.local % (uint32_t)W), ey = (long)(e.local / (uint32_t)W);
            uint32_t cc = prv_cell_of(f, grid_map, sx - R + ex, sy - R + ey);
            int d;
            if (e.key > dist[e.local])
                continue;
            for (d = 0; d < 8; d++) {
                long nx = ex + k_dx[d], ny = ey + k_dy[d];
                float nd;
                uint32_t nl;
                if (!(mask[cc] & (1u << d)) || nx < 0 || ny < 0 || nx >= W || ny >= W)
                    continue;
                nd = e.key + ((k_dx[d] && k_dy[d]) ? diag : cs);
                nl = (uint32_t)(ny * W + nx);
                if (nd <= lim && nd < dist[nl]) {
                    dist[nl] = nd;
                    prv_hpush(heap, &hn, nd, nl);
                }
            }
        }
        off[c] = (uint32_t)total;
        /* Row-major window order = ascending cell index (cells are numbered row-major). */
        for (ly = 0; ly < W; ly++) {
            for (lx = 0; lx < W; lx++) {
                if (dist[ly * W + lx] <= lim) {
                    if (total >= cap || total >= 0xFFFFFFFFu)
                        return TRK_E_NOMEM;
                    idx[total++] = prv_cell_of(f, grid_map, sx - R + lx, sy - R + ly);
                }
            }
        }
        if (n_conn && prv_add_links(conn, n_conn, c, idx, off[c], &total, cap) != TRK_OK)
            return TRK_E_NOMEM;
    }
    /* Transit cells: their chain only. */
    for (; c < n_cells; c++) {
        off[c] = (uint32_t)total;
        if (prv_add_links(conn, n_conn, c, idx, off[c], &total, cap) != TRK_OK)
            return TRK_E_NOMEM;
    }
    off[n_cells] = (uint32_t)total;
    *n_reach = (uint32_t)total;
    return TRK_OK;
}
