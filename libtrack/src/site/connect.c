/* Connectors between floors (stairs, lifts): their transit cells and reach links. A
 * traversal of travel_s takes ceil(travel_s / dt_s) updates; the cells in between are a chain
 * on the straight line from a to b, so the tracker's k-step reach (k applications of the
 * table) needs no geometry for it, and a path changes floor nowhere else. */
#include <math.h>
#include "connect_int.h"
#include "grid_int.h"

uint32_t trk__connector_transit(const trk_connector_t *c, float dt_s)
{
    double steps = ceil((double)c->travel_s / dt_s - 1e-6);
    return steps > 1.0 ? (uint32_t)steps - 1u : 0u;
}

uint32_t trk__connectors_cells(const trk_plan_t *p)
{
    uint32_t i, n = 0;
    for (i = 0; i < p->n_connectors; i++)
        n += trk__connector_transit(&p->connectors[i], p->grid.dt_s);
    return n;
}

static uint32_t prv_cell_at(const trk_floor_t *f, const uint32_t *map, float cs, trk_pt_t q)
{
    double gx = floor_div(q.x, f->x0, cs), gy = floor_div(q.y, f->y0, cs);
    if (gx < 0.0 || gy < 0.0 || gx >= (double)f->nx || gy >= (double)f->ny)
        return TRK_CELL_NONE;
    return map[f->map_first + (uint32_t)gy * f->nx + (uint32_t)gx];
}

trk_status_t trk__connectors_place(const trk_plan_t *p, const trk_floor_t *fl, const uint32_t *map,
                                   trk_cell_t *cells, uint32_t n_grid, trk_connector_t *conn, uint32_t *bad)
{
    const float cs = p->grid.cell_m;
    uint32_t i, k, next = n_grid;
    for (i = 0; i < p->n_connectors; i++) {
        trk_connector_t *c = &conn[i];
        uint32_t n;
        *c = p->connectors[i];
        c->pad = 0;
        c->cell_a = prv_cell_at(&fl[c->floor_a], map, cs, c->a);
        c->cell_b = prv_cell_at(&fl[c->floor_b], map, cs, c->b);
        if (c->cell_a == TRK_CELL_NONE || c->cell_b == TRK_CELL_NONE) {
            *bad = i + 1u;
            return TRK_E_FORMAT;
        }
        n = trk__connector_transit(c, p->grid.dt_s);
        c->first_cell = next;
        c->n_cells = n;
        for (k = 0; k < n; k++) {
            trk_cell_t *t = &cells[next + k];
            float u = (float)(k + 1u) / (float)(n + 1u);
            t->x = c->a.x + u * (c->b.x - c->a.x);
            t->y = c->a.y + u * (c->b.y - c->a.y);
            t->room = TRK_ROOM_NONE;
            t->floor = u < 0.5f ? c->floor_a : c->floor_b;
            t->flags = TRK_CELL_TRANSIT;
        }
        next += n;
    }
    return TRK_OK;
}

/* The cell one step from end cell `from` along c (toward the other end). */
static uint32_t prv_first_step(const trk_connector_t *c, int from_a)
{
    if (c->n_cells == 0)
        return from_a ? c->cell_b : c->cell_a;
    return from_a ? c->first_cell : c->first_cell + c->n_cells - 1u;
}

uint32_t trk__connector_links(const trk_connector_t *conn, uint32_t n_conn, uint32_t cell, uint32_t *out,
                              uint32_t cap)
{
    uint32_t i, n = 0;
    for (i = 0; i < n_conn; i++) {
        const trk_connector_t *c = &conn[i];
        if (cell == c->cell_a && n < cap)
            out[n++] = prv_first_step(c, 1);
        if (cell == c->cell_b && n < cap)
            out[n++] = prv_first_step(c, 0);
        if (c->n_cells && cell >= c->first_cell && cell < c->first_cell + c->n_cells) {
            uint32_t k = cell - c->first_cell;
            if (n + 3u > cap)
                return n;
            out[n++] = k == 0 ? c->cell_a : cell - 1u;
            out[n++] = cell; /* a person may stop on the stairs or wait in the lift */
            out[n++] = k + 1u == c->n_cells ? c->cell_b : cell + 1u;
        }
    }
    return n;
}

float trk__connector_z(const trk_plan_t *p, const trk_connector_t *conn, uint32_t n_conn, uint32_t cell,
                       float rx_height_m, uint32_t floor)
{
    uint32_t i;
    for (i = 0; i < n_conn; i++) {
        const trk_connector_t *c = &conn[i];
        if (c->n_cells && cell >= c->first_cell && cell < c->first_cell + c->n_cells) {
            float u = (float)(cell - c->first_cell + 1u) / (float)(c->n_cells + 1u);
            float za = p->floors[c->floor_a].z_m, zb = p->floors[c->floor_b].z_m;
            return rx_height_m + za + u * (zb - za) - p->floors[floor].z_m;
        }
    }
    return rx_height_m;
}
