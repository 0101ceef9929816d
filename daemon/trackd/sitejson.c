/* /site.json of the live map: see sitejson.h. */
#include "sitejson.h"

#include <cjson/cJSON.h>
#include <stdlib.h>

#include "json.h"
#include "trk/plan.h"

static cJSON *prv_num(double v)
{
    char t[TRKD_JSON_NUM_MAX];

    trkd_json_fixed_text(v, 2, t, sizeof t);
    return cJSON_CreateRaw(t);
}

static int prv_add(cJSON *arr, cJSON *item)
{
    if (item == NULL || !cJSON_AddItemToArray(arr, item)) {
        cJSON_Delete(item);
        return 0;
    }
    return 1;
}

static cJSON *prv_pt(trk_pt_t p)
{
    cJSON *a = cJSON_CreateArray();

    if (a != NULL && (!prv_add(a, prv_num(p.x)) || !prv_add(a, prv_num(p.y)))) {
        cJSON_Delete(a);
        return NULL;
    }
    return a;
}

static cJSON *prv_poly(const trk_plan_t *pl, const trk_poly_t *py)
{
    cJSON *a = cJSON_CreateArray();

    for (uint32_t i = 0; a != NULL && i < py->count && py->first + i < pl->n_verts; i++)
        if (!prv_add(a, prv_pt(pl->verts[py->first + i]))) {
            cJSON_Delete(a);
            return NULL;
        }
    return a;
}

/* {"floor":f,"a":[x,y],"b":[x,y]} for walls and doors. */
static int prv_segment(cJSON *arr, unsigned floor, trk_pt_t a, trk_pt_t b, const char *material)
{
    cJSON *o = cJSON_CreateObject();

    if (!prv_add(arr, o))
        return 0;
    cJSON_AddNumberToObject(o, "floor", floor);
    if (material != NULL)
        cJSON_AddStringToObject(o, "material", material);
    return cJSON_AddItemToObject(o, "a", prv_pt(a)) && cJSON_AddItemToObject(o, "b", prv_pt(b));
}

/* Stairs and lifts: {"name", "kind", "a": [x, y], "floor_a", "b": [x, y], "floor_b", "travel_s"}. */
static int prv_connectors(cJSON *root, const trk_plan_t *pl)
{
    cJSON *arr = cJSON_AddArrayToObject(root, "connectors"), *o;
    int ok = arr != NULL;
    for (uint32_t i = 0; ok && i < pl->n_connectors; i++) {
        const trk_connector_t *c = &pl->connectors[i];
        ok = prv_add(arr, o = cJSON_CreateObject()) && cJSON_AddStringToObject(o, "name", c->name) &&
             cJSON_AddStringToObject(o, "kind", c->kind == TRK_CONNECTOR_LIFT ? "lift" : "stairs") &&
             cJSON_AddItemToObject(o, "a", prv_pt(c->a)) &&
             cJSON_AddNumberToObject(o, "floor_a", c->floor_a) &&
             cJSON_AddItemToObject(o, "b", prv_pt(c->b)) &&
             cJSON_AddNumberToObject(o, "floor_b", c->floor_b) &&
             cJSON_AddItemToObject(o, "travel_s", prv_num(c->travel_s));
    }
    return ok;
}

static int prv_plan(cJSON *root, const trk_site_t *s, const trk_plan_t *pl)
{
    cJSON *floors = cJSON_AddArrayToObject(root, "floors"), *walls = cJSON_AddArrayToObject(root, "walls");
    cJSON *doors = cJSON_AddArrayToObject(root, "doors"), *rooms = cJSON_AddArrayToObject(root, "rooms");
    cJSON *obst = cJSON_AddArrayToObject(root, "obstacles"), *o;
    int ok = floors && walls && doors && rooms && obst;

    for (uint32_t i = 0; ok && i < pl->n_floors; i++) {
        const trk_floor_t *f = &pl->floors[i];
        const trk_floor_t *g = s->floors != NULL && i < s->n_floors ? &s->floors[i] : f;
        ok = prv_add(floors, o = cJSON_CreateObject()) && cJSON_AddStringToObject(o, "name", f->name) &&
             cJSON_AddItemToObject(o, "outline", prv_poly(pl, &f->outline)) &&
             cJSON_AddItemToObject(o, "grid_origin", prv_pt((trk_pt_t){g->x0, g->y0})) &&
             cJSON_AddNumberToObject(o, "nx", g->nx) && cJSON_AddNumberToObject(o, "ny", g->ny);
    }
    for (uint32_t i = 0; ok && i < pl->n_walls; i++) {
        const trk_wall_t *w = &pl->walls[i];
        ok = prv_segment(walls, w->floor, w->a, w->b,
                         w->material < pl->n_materials ? pl->materials[w->material].name : NULL);
    }
    for (uint32_t i = 0; ok && i < pl->n_doors; i++)
        ok = prv_segment(doors, pl->doors[i].floor, pl->doors[i].a, pl->doors[i].b, NULL);
    for (uint32_t i = 0; ok && i < pl->n_rooms; i++)
        ok = prv_add(rooms, o = cJSON_CreateObject()) &&
             cJSON_AddStringToObject(o, "name", pl->rooms[i].name) &&
             cJSON_AddNumberToObject(o, "floor", pl->rooms[i].poly.floor) &&
             cJSON_AddItemToObject(o, "poly", prv_poly(pl, &pl->rooms[i].poly));
    for (uint32_t i = 0; ok && i < pl->n_obstacles; i++)
        ok = prv_add(obst, o = cJSON_CreateObject()) &&
             cJSON_AddNumberToObject(o, "floor", pl->obstacles[i].floor) &&
             cJSON_AddItemToObject(o, "poly", prv_poly(pl, &pl->obstacles[i]));
    return ok && prv_connectors(root, pl);
}

char *trkd_site_json(const trk_site_t *s, const char *name)
{
    cJSON *root = cJSON_CreateObject(), *aps, *o;
    char *txt = NULL;
    int ok;

    ok = root != NULL && s != NULL && cJSON_AddStringToObject(root, "name", name ? name : "") &&
         cJSON_AddItemToObject(root, "cell", prv_num(s->cell_size_m)) &&
         (aps = cJSON_AddArrayToObject(root, "aps")) != NULL;
    for (uint16_t i = 0; ok && i < s->n_aps; i++) {
        const trk_ap_t *a = &s->aps[i];
        ok = prv_add(aps, o = cJSON_CreateObject()) && cJSON_AddNumberToObject(o, "id", a->id) &&
             cJSON_AddItemToObject(o, "x", prv_num(a->x)) && cJSON_AddItemToObject(o, "y", prv_num(a->y)) &&
             cJSON_AddNumberToObject(o, "floor", a->floor);
    }
    if (ok && s->plan != NULL)
        ok = prv_plan(root, s, s->plan);
    if (ok)
        txt = cJSON_PrintUnformatted(root);
    cJSON_Delete(root);
    return txt;
}

uint32_t *trkd_site_ap_ids(const trk_site_t *s, size_t *n)
{
    uint32_t *ids;

    *n = 0;
    if (s == NULL || s->n_aps == 0 || (ids = malloc(s->n_aps * sizeof *ids)) == NULL)
        return NULL;
    for (uint16_t i = 0; i < s->n_aps; i++)
        ids[i] = s->aps[i].id;
    *n = s->n_aps;
    return ids;
}
