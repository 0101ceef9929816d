/* Walkable grid: floor layout, cell classification (rooms, obstacles, occupancy map). */
#include <math.h>
#include <string.h>
#include "site_int.h"
#include "grid_int.h"

static void prv_bbox_add(float *bb, const trk_pt_t *v)
{
    if (v->x < bb[0])
        bb[0] = v->x;
    if (v->y < bb[1])
        bb[1] = v->y;
    if (v->x > bb[2])
        bb[2] = v->x;
    if (v->y > bb[3])
        bb[3] = v->y;
}

static void prv_bbox_poly(float *bb, const trk_plan_t *p, const trk_poly_t *g)
{
    uint32_t k;
    for (k = 0; k < g->count; k++)
        prv_bbox_add(bb, &p->verts[g->first + k]);
}

trk_status_t trk__grid_layout(const trk_plan_t *p, trk_floor_t *out, uint32_t *map_len)
{
    uint32_t f, i;
    uint64_t total = 0;
    const float cs = p->grid.cell_m;

    for (f = 0; f < p->n_floors; f++) {
        float bb[4] = {INFINITY, INFINITY, -INFINITY, -INFINITY};
        double nx, ny;
        out[f] = p->floors[f];
        if (p->floors[f].outline.count)
            prv_bbox_poly(bb, p, &p->floors[f].outline);
        for (i = 0; i < p->n_rooms; i++)
            if (p->rooms[i].poly.floor == f)
                prv_bbox_poly(bb, p, &p->rooms[i].poly);
        if (p->occ && p->occ->floor == f) {
            trk_pt_t c0, c1;
            c0.x = p->occ->x0;
            c0.y = p->occ->y0;
            c1.x = p->occ->x0 + (float)p->occ->width * p->occ->resolution_m;
            c1.y = p->occ->y0 + (float)p->occ->height * p->occ->resolution_m;
            prv_bbox_add(bb, &c0);
            prv_bbox_add(bb, &c1);
        }
        if (!(bb[2] > bb[0]) || !(bb[3] > bb[1])) {
            out[f].x0 = out[f].y0 = 0.0f;
            out[f].nx = out[f].ny = 0;
            out[f].map_first = (uint32_t)total;
            continue;
        }
        nx = ceil((double)(bb[2] - bb[0]) / cs - 1e-6);
        ny = ceil((double)(bb[3] - bb[1]) / cs - 1e-6);
        if (nx * ny > 4.0e9)
            return TRK_E_RANGE;
        out[f].x0 = bb[0];
        out[f].y0 = bb[1];
        out[f].nx = (uint32_t)nx;
        out[f].ny = (uint32_t)ny;
        out[f].map_first = (uint32_t)total;
        total += (uint64_t)out[f].nx * out[f].ny;
        if (total >= 0xFFFFFFFFu)
            return TRK_E_RANGE;
    }
    *map_len = (uint32_t)total;
    return TRK_OK;
}

static int prv_occ_free(const trk_occmap_t *o, float x, float y)
{
    double cx = floor(((double)x - o->x0) / o->resolution_m);
    double cy = floor(((double)y - o->y0) / o->resolution_m);
    if (cx < 0 || cy < 0 || cx >= o->width || cy >= o->height)
        return 0;
    return o->walkable[(size_t)cy * o->width + (size_t)cx] != 0;
}

/* Room of a point, TRK_ROOM_NONE if none; walkable flag through *ok. */
static uint16_t prv_classify(const trk_plan_t *p, uint32_t f, const trk_pt_t *c, int *ok)
{
    uint32_t i;
    uint16_t room = TRK_ROOM_NONE;
    int have_rooms = 0, walk;

    for (i = 0; i < p->n_rooms; i++) {
        const trk_poly_t *g = &p->rooms[i].poly;
        if (g->floor != f)
            continue;
        have_rooms = 1;
        if (room == TRK_ROOM_NONE && trk_point_in_poly(c, &p->verts[g->first], g->count))
            room = (uint16_t)i;
    }
    if (p->occ && p->occ->floor == f)
        walk = prv_occ_free(p->occ, c->x, c->y);
    else if (have_rooms)
        walk = room != TRK_ROOM_NONE;
    else if (p->floors[f].outline.count)
        walk = trk_point_in_poly(c, &p->verts[p->floors[f].outline.first], p->floors[f].outline.count);
    else
        walk = 0;
    for (i = 0; walk && i < p->n_obstacles; i++) {
        const trk_poly_t *g = &p->obstacles[i];
        if (g->floor == f && trk_point_in_poly(c, &p->verts[g->first], g->count))
            walk = 0;
    }
    *ok = walk;
    return room;
}

trk_status_t trk__grid_cells(const trk_plan_t *p, const trk_floor_t *fl, uint32_t *grid_map,
                             trk_cell_t *cells, uint32_t *n_cells)
{
    uint32_t f, ix, iy, n = 0;
    const float cs = p->grid.cell_m;

    for (f = 0; f < p->n_floors; f++) {
        for (iy = 0; iy < fl[f].ny; iy++) {
            for (ix = 0; ix < fl[f].nx; ix++) {
                trk_pt_t c;
                int ok;
                uint16_t room;
                c.x = (float)((double)fl[f].x0 + (ix + 0.5) * cs);
                c.y = (float)((double)fl[f].y0 + (iy + 0.5) * cs);
                room = prv_classify(p, f, &c, &ok);
                if (grid_map)
                    grid_map[fl[f].map_first + iy * fl[f].nx + ix] = ok ? n : TRK_CELL_NONE;
                if (!ok)
                    continue;
                if (n == 0xFFFFFFFEu)
                    return TRK_E_RANGE;
                if (cells) {
                    cells[n].x = c.x;
                    cells[n].y = c.y;
                    cells[n].room = room;
                    cells[n].floor = (uint8_t)f;
                    cells[n].flags = 0;
                }
                n++;
            }
        }
    }
    *n_cells = n;
    return TRK_OK;
}

uint32_t trk_site_cell_at(const trk_site_t *site, uint32_t floor, float x, float y)
{
    const trk_floor_t *f;
    double ix, iy;
    if (!site || !site->floors || !site->grid_map || floor >= site->n_floors)
        return TRK_CELL_NONE;
    f = &site->floors[floor];
    ix = floor_div(x, f->x0, site->cell_size_m);
    iy = floor_div(y, f->y0, site->cell_size_m);
    if (ix < 0 || iy < 0 || ix >= f->nx || iy >= f->ny)
        return TRK_CELL_NONE;
    return site->grid_map[f->map_first + (uint32_t)iy * f->nx + (uint32_t)ix];
}
