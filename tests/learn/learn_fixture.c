#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "learn_fixture.h"

static trk_floor_t g_floors[1];
static trk_pt_t g_verts[32];
static trk_material_t g_mats[2];
static trk_wall_t g_walls[8];
static trk_door_t g_doors[4];
static trk_plan_room_t g_rooms[LF_ROOMS];
static trk_ap_t g_aps[LF_APS];
static trk_plan_t g_plan;

static void wall(float ax, float ay, float bx, float by)
{
    trk_wall_t *w = &g_walls[g_plan.n_walls++];
    memset(w, 0, sizeof *w);
    w->a.x = ax;
    w->a.y = ay;
    w->b.x = bx;
    w->b.y = by;
    w->material = 1;
}

static void door(float ax, float ay, float bx, float by)
{
    trk_door_t *d = &g_doors[g_plan.n_doors++];
    memset(d, 0, sizeof *d);
    d->a.x = ax;
    d->a.y = ay;
    d->b.x = bx;
    d->b.y = by;
    d->material = 0;
}

static void room(const char *name, float x0, float y0, float x1, float y1)
{
    trk_plan_room_t *r = &g_rooms[g_plan.n_rooms++];
    uint32_t f = g_plan.n_verts;
    memset(r, 0, sizeof *r);
    strcpy(r->name, name);
    g_verts[f].x = x0;
    g_verts[f].y = y0;
    g_verts[f + 1].x = x1;
    g_verts[f + 1].y = y0;
    g_verts[f + 2].x = x1;
    g_verts[f + 2].y = y1;
    g_verts[f + 3].x = x0;
    g_verts[f + 3].y = y1;
    g_plan.n_verts += 4;
    r->poly.first = f;
    r->poly.count = 4;
}

static void ap(uint32_t id, float x, float y)
{
    trk_ap_t *a = &g_aps[g_plan.n_aps++];
    memset(a, 0, sizeof *a);
    a->id = id;
    a->x = x;
    a->y = y;
    a->z = 2.5f;
}

static int build(lf_site_t *s, int open);

int lf_site_build(lf_site_t *s)
{
    return build(s, 0);
}

int lf_site_build_open(lf_site_t *s)
{
    return build(s, 1);
}

static int build(lf_site_t *s, int open)
{
    size_t need = 0;
    memset(&g_plan, 0, sizeof g_plan);
    memset(g_floors, 0, sizeof g_floors);
    strcpy(g_floors[0].name, "0");
    memset(g_mats, 0, sizeof g_mats);
    strcpy(g_mats[0].name, "wood");
    g_mats[0].loss_db = 3.0f;
    strcpy(g_mats[1].name, "drywall");
    g_mats[1].loss_db = 7.3f;
    g_plan.floors = g_floors;
    g_plan.n_floors = 1;
    g_plan.verts = g_verts;
    g_plan.materials = g_mats;
    g_plan.n_materials = 2;
    g_plan.walls = g_walls;
    g_plan.doors = g_doors;
    g_plan.rooms = g_rooms;
    g_plan.aps = g_aps;
    g_plan.grid = trk_grid_defaults();
    g_plan.radio = trk_radio_defaults();
    if (open) {
        /* The same walls, no rooms: the floor outline is the walkable area. */
        uint32_t f = g_plan.n_verts;
        g_verts[f].x = 0;
        g_verts[f].y = 0;
        g_verts[f + 1].x = 12;
        g_verts[f + 1].y = 0;
        g_verts[f + 2].x = 12;
        g_verts[f + 2].y = 8;
        g_verts[f + 3].x = 0;
        g_verts[f + 3].y = 8;
        g_plan.n_verts += 4;
        g_floors[0].outline.first = f;
        g_floors[0].outline.count = 4;
    } else {
        room("a", 0, 0, 6, 4);
        room("b", 6, 0, 12, 4);
        room("c", 0, 4, 6, 8);
        room("d", 6, 4, 12, 8);
    }
    wall(6, 0, 6, 8);
    wall(0, 4, 12, 4);
    door(6, 1.5f, 6, 2.5f);
    door(6, 5.5f, 6, 6.5f);
    door(2.5f, 4, 3.5f, 4);
    door(8.5f, 4, 9.5f, 4);
    ap(101, 1, 1);
    ap(102, 11, 1);
    ap(103, 1, 7);
    ap(104, 11, 7);
    ap(105, 6.5f, 4.5f);
    memset(s, 0, sizeof *s);
    if (trk_site_compile_size(&g_plan, &need) != TRK_OK)
        return -1;
    s->ws = malloc(need);
    if (!s->ws || trk_site_compile(&g_plan, s->ws, need, &s->store, NULL) != TRK_OK)
        return -1;
    return 0;
}

void lf_site_free(lf_site_t *s)
{
    free(s->ws);
    s->ws = NULL;
}

float lf_planted(uint32_t r, uint32_t a)
{
    return roundf(300.0f * sinf(1.7f * (float)r + 2.3f * (float)a + 0.4f)) / 100.0f;
}

/* Room centres and door centres, visited in order (a -> b -> d -> b -> a). */
static const float k_route[][2] = {
    {1.5f, 1.5f}, {4.5f, 2.5f}, {6.0f, 2.0f},  {9.0f, 1.5f}, {11.0f, 3.0f},
    {9.0f, 4.0f}, {9.5f, 6.0f}, {11.0f, 7.0f}, {7.5f, 7.5f}, {7.0f, 5.0f},
    {9.0f, 4.0f}, {8.0f, 2.5f}, {6.0f, 2.0f},  {3.0f, 3.0f}, {1.0f, 0.5f},
};

uint32_t lf_walk(const trk_site_t *site, uint32_t loops, float bias_db, trk_meas_t *m, uint32_t *cells,
                 uint32_t cap)
{
    const uint32_t nr = sizeof k_route / sizeof k_route[0];
    uint32_t n = 0, l, k;
    for (l = 0; l < loops; l++) {
        for (k = 0; k + 1 < nr; k++) {
            float dx = k_route[k + 1][0] - k_route[k][0], dy = k_route[k + 1][1] - k_route[k][1];
            float len = sqrtf(dx * dx + dy * dy);
            uint32_t steps = (uint32_t)ceilf(len), s;
            for (s = 0; s < steps && n < cap; s++) {
                float f = (float)s / (float)steps;
                uint32_t c = trk_site_cell_at(site, 0, k_route[k][0] + f * dx, k_route[k][1] + f * dy);
                uint16_t a;
                if (c == TRK_CELL_NONE)
                    continue;
                trk_meas_clear(&m[n], 1, (double)n);
                for (a = 0; a < site->n_aps; a++) {
                    int16_t v = trk_site_rss_raw(site, c, a);
                    uint16_t rm = site->cells[c].room;
                    if (v == TRK_RSS_NONE)
                        continue;
                    trk_meas_add(&m[n], 0, 7, site->aps[a].id,
                                 (float)v / TRK_RSS_SCALE + (rm == TRK_ROOM_NONE ? 0.0f : lf_planted(rm, a)) -
                                     bias_db);
                }
                if (cells)
                    cells[n] = c;
                n++;
            }
        }
    }
    return n;
}
