/* Test fixture: a small plan built in code (two rooms, a wall with one door, an AP each). */
#ifndef TRK_TEST_SITE_FIXTURE_H
#define TRK_TEST_SITE_FIXTURE_H

#include <string.h>
#include "trk/plan.h"

#define FX_MAX 32

typedef struct fixture {
    trk_plan_t plan;
    trk_floor_t floors[2];
    trk_pt_t verts[FX_MAX];
    trk_material_t mats[4];
    trk_wall_t walls[FX_MAX];
    trk_door_t doors[4];
    trk_plan_room_t rooms[4];
    trk_poly_t obst[2];
    trk_ap_t aps[4];
    trk_apset_t sets[2];
    uint16_t members[4];
} fixture_t;

static inline uint32_t fx_rect(fixture_t *f, float x0, float y0, float x1, float y1)
{
    uint32_t first = f->plan.n_verts;
    f->verts[first + 0].x = x0;
    f->verts[first + 0].y = y0;
    f->verts[first + 1].x = x1;
    f->verts[first + 1].y = y0;
    f->verts[first + 2].x = x1;
    f->verts[first + 2].y = y1;
    f->verts[first + 3].x = x0;
    f->verts[first + 3].y = y1;
    f->plan.n_verts += 4;
    return first;
}

static inline void fx_wall(fixture_t *f, float ax, float ay, float bx, float by, uint16_t m)
{
    trk_wall_t *w = &f->walls[f->plan.n_walls++];
    memset(w, 0, sizeof *w);
    w->a.x = ax;
    w->a.y = ay;
    w->b.x = bx;
    w->b.y = by;
    w->material = m;
}

static inline void fx_door(fixture_t *f, float ax, float ay, float bx, float by, uint16_t m)
{
    trk_door_t *d = &f->doors[f->plan.n_doors++];
    memset(d, 0, sizeof *d);
    d->a.x = ax;
    d->a.y = ay;
    d->b.x = bx;
    d->b.y = by;
    d->material = m;
}

static inline void fx_room(fixture_t *f, const char *name, float x0, float y0, float x1, float y1)
{
    trk_plan_room_t *r = &f->rooms[f->plan.n_rooms++];
    memset(r, 0, sizeof *r);
    strcpy(r->name, name);
    r->poly.first = fx_rect(f, x0, y0, x1, y1);
    r->poly.count = 4;
}

static inline void fx_ap(fixture_t *f, uint32_t id, float x, float y, float z)
{
    trk_ap_t *a = &f->aps[f->plan.n_aps++];
    memset(a, 0, sizeof *a);
    a->id = id;
    a->x = x;
    a->y = y;
    a->z = z;
}

/* Materials: 0 air, 1 thick (40 dB), 2 wood (3 dB), 3 drywall (7.3 dB). */
static inline void fx_init(fixture_t *f)
{
    memset(f, 0, sizeof *f);
    f->plan.floors = f->floors;
    f->plan.n_floors = 1;
    strcpy(f->floors[0].name, "0");
    f->plan.verts = f->verts;
    f->plan.materials = f->mats;
    f->plan.n_materials = 4;
    strcpy(f->mats[0].name, "air");
    strcpy(f->mats[1].name, "thick");
    f->mats[1].loss_db = 40.0f;
    strcpy(f->mats[2].name, "wood");
    f->mats[2].loss_db = 3.0f;
    strcpy(f->mats[3].name, "drywall");
    f->mats[3].loss_db = 7.3f;
    f->plan.walls = f->walls;
    f->plan.doors = f->doors;
    f->plan.rooms = f->rooms;
    f->plan.obstacles = f->obst;
    f->plan.aps = f->aps;
    f->plan.apsets = f->sets;
    f->plan.apset_members = f->members;
    f->plan.grid = trk_grid_defaults();
    f->plan.radio = trk_radio_defaults();
    /* AP and tag at the same height: 2-D distances are the 3-D ones (hand numbers). */
    f->plan.radio.rx_height_m = 1.5f;
}

/* West room [0,5]x[0,6], east room [5,10]x[0,6], a 40 dB wall at x = 5 with a wooden door
 * at y 4.5..5.5; AP 1 at (2.5, 1) and AP 2 at (7.5, 1), both at the tag height. */
static inline void fx_two_rooms(fixture_t *f)
{
    fx_init(f);
    fx_room(f, "west", 0, 0, 5, 6);
    fx_room(f, "east", 5, 0, 10, 6);
    fx_wall(f, 5, 0, 5, 6, 1);
    fx_door(f, 5, 4.5f, 5, 5.5f, 2);
    fx_ap(f, 1, 2.5f, 1.0f, 1.5f);
    fx_ap(f, 2, 7.5f, 1.0f, 1.5f);
}

#endif
