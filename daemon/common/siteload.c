/* Site JSON loader and ROS occupancy map loader (host side). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "doc.h"
#include "siteload.h"
#include "preset.h"

#define GROW(arr, n, cap)                                                              \
    (((n) < (cap)) ? 1 : grow((void **)&(arr), &(cap), sizeof(*(arr))))

static int grow(void **arr, size_t *cap, size_t elem)
{
    size_t nc = *cap ? *cap * 2 : 16;
    void *p = realloc(*arr, nc * elem);
    if (!p)
        return 0;
    *arr = p;
    *cap = nc;
    return 1;
}

typedef struct ld {
    trkd_ctx_t cx;
    trkd_site_plan_t *sp;
    const char *dir;          /* directory of the JSON, for relative paths */
    size_t n_floors, c_floors, n_verts, c_verts, n_mat, c_mat, n_walls, c_walls;
    size_t n_doors, c_doors, n_rooms, c_rooms, n_obst, c_obst, n_aps, c_aps, c_apn;
    size_t n_sets, c_sets, n_mem, c_mem;
} ld_t;

#define TRY(x) do { trk_status_t st_ = (x); if (st_ != TRK_OK) return st_; } while (0)
#define OOM(cx) oom(cx)

static trk_status_t oom(trkd_ctx_t *cx)
{
    snprintf(cx->err, cx->errlen, "%s: out of memory", cx->doc->name);
    return TRK_E_NOMEM;
}

static trk_status_t copy_name(trkd_ctx_t *cx, const trkd_node_t *n, char *dst, const char *s)
{
    size_t len = strlen(s);
    if (len == 0 || len >= TRK_NAME_MAX)
        return trkd_fail(cx, n, "name '%s' must have 1 to %d bytes", s, TRK_NAME_MAX - 1);
    memset(dst, 0, TRK_NAME_MAX);
    memcpy(dst, s, len);
    return TRK_OK;
}

static trk_status_t get_pt(ld_t *L, const trkd_node_t *n, trk_pt_t *p)
{
    double x, y;
    if (n->kind != TRKD_SEQ || n->n != 2)
        return trkd_fail(&L->cx, n, "expected a point [x, y]");
    TRY(trkd_node_double(&L->cx, n->items[0], &x));
    TRY(trkd_node_double(&L->cx, n->items[1], &y));
    p->x = (float)x;
    p->y = (float)y;
    return TRK_OK;
}

static trk_status_t get_floor(ld_t *L, const trkd_node_t *map, uint8_t *floor)
{
    const trkd_node_t *n = trkd_map_get(map, "floor");
    size_t i;
    if (trkd_is_null(n)) {
        *floor = 0;
        return TRK_OK;
    }
    if (n->kind == TRKD_SCALAR && n->quoted) {
        for (i = 0; i < L->n_floors; i++) {
            if (strcmp(L->sp->floors[i].name, n->text) == 0) {
                *floor = (uint8_t)i;
                return TRK_OK;
            }
        }
        return trkd_fail(&L->cx, n, "unknown floor '%s'", n->text);
    }
    {
        int64_t v;
        TRY(trkd_node_int(&L->cx, n, 0, (int64_t)L->n_floors - 1, &v));
        *floor = (uint8_t)v;
    }
    return TRK_OK;
}

static trk_status_t get_poly(ld_t *L, const trkd_node_t *n, uint8_t floor, trk_poly_t *g)
{
    size_t i;
    TRY(trkd_expect(&L->cx, n, TRKD_SEQ));
    if (n->n < 3)
        return trkd_fail(&L->cx, n, "a polygon needs at least 3 points, got %zu", n->n);
    memset(g, 0, sizeof *g);
    g->first = (uint32_t)L->n_verts;
    g->count = (uint32_t)n->n;
    g->floor = floor;
    for (i = 0; i < n->n; i++) {
        if (!GROW(L->sp->verts, L->n_verts, L->c_verts))
            return OOM(&L->cx);
        TRY(get_pt(L, n->items[i], &L->sp->verts[L->n_verts]));
        L->n_verts++;
    }
    return TRK_OK;
}

static trk_status_t find_material(ld_t *L, const trkd_node_t *n, const char *name, uint16_t *m)
{
    size_t i;
    for (i = 0; i < L->n_mat; i++) {
        if (strcmp(L->sp->materials[i].name, name) == 0) {
            *m = (uint16_t)i;
            return TRK_OK;
        }
    }
    return trkd_fail(&L->cx, n, "unknown material '%s'", name);
}

static trk_status_t get_material(ld_t *L, const trkd_node_t *map, const char *def, uint16_t *m)
{
    const char *name;
    const trkd_node_t *n = trkd_map_get(map, "material");
    TRY(trkd_get_string(&L->cx, map, "material", def == NULL, def, &name));
    return find_material(L, n ? n : map, name, m);
}

static trk_status_t load_materials(ld_t *L, const trkd_node_t *root)
{
    const trkd_node_t *mm;
    uint32_t nd, i;
    const trk_material_t *d = trk_material_defaults(&nd);
    for (i = 0; i < nd; i++) {
        if (!GROW(L->sp->materials, L->n_mat, L->c_mat))
            return OOM(&L->cx);
        L->sp->materials[L->n_mat++] = d[i];
    }
    TRY(trkd_get_node(&L->cx, root, "materials", TRKD_MAP, 0, &mm));
    if (!mm)
        return TRK_OK;
    for (i = 0; i < mm->n; i++) {
        const trkd_node_t *v = mm->items[i];
        double loss;
        size_t k;
        if (v->kind == TRKD_MAP) {
            static const char *const keys[] = {"loss_db", NULL};
            TRY(trkd_check_keys(&L->cx, v, keys));
            TRY(trkd_get_double(&L->cx, v, "loss_db", 1, 0, &loss));
        } else {
            TRY(trkd_node_double(&L->cx, v, &loss));
        }
        if (loss < 0 || loss > 200)
            return trkd_fail(&L->cx, v, "loss must be in [0, 200] dB, got %g", loss);
        for (k = 0; k < L->n_mat; k++)
            if (strcmp(L->sp->materials[k].name, mm->keys[i]) == 0)
                break;
        if (k == L->n_mat) {
            if (!GROW(L->sp->materials, L->n_mat, L->c_mat))
                return OOM(&L->cx);
            TRY(copy_name(&L->cx, v, L->sp->materials[k].name, mm->keys[i]));
            L->n_mat++;
        }
        L->sp->materials[k].loss_db = (float)loss;
    }
    return TRK_OK;
}

static trk_status_t load_floors(ld_t *L, const trkd_node_t *root)
{
    const trkd_node_t *fl, *ol;
    size_t i;
    TRY(trkd_get_node(&L->cx, root, "floors", TRKD_SEQ, 0, &fl));
    if (!fl || fl->n == 0) {
        if (!GROW(L->sp->floors, L->n_floors, L->c_floors))
            return OOM(&L->cx);
        memset(&L->sp->floors[0], 0, sizeof L->sp->floors[0]);
        strcpy(L->sp->floors[0].name, "0");
        L->n_floors = 1;
    } else {
        if (fl->n > TRK_MAX_FLOORS)
            return trkd_fail(&L->cx, fl, "at most %d floors", TRK_MAX_FLOORS);
        for (i = 0; i < fl->n; i++) {
            static const char *const keys[] = {"name", "z_m", "outline", NULL};
            const trkd_node_t *f = fl->items[i];
            const char *name;
            double z;
            trk_floor_t *F;
            TRY(trkd_expect(&L->cx, f, TRKD_MAP));
            TRY(trkd_check_keys(&L->cx, f, keys));
            if (!GROW(L->sp->floors, L->n_floors, L->c_floors))
                return OOM(&L->cx);
            F = &L->sp->floors[L->n_floors];
            memset(F, 0, sizeof *F);
            TRY(trkd_get_string(&L->cx, f, "name", 1, NULL, &name));
            TRY(copy_name(&L->cx, trkd_map_get(f, "name"), F->name, name));
            TRY(trkd_get_double(&L->cx, f, "z_m", 0, 3.5 * (double)i, &z));
            F->z_m = (float)z;
            L->n_floors++;
            TRY(trkd_get_node(&L->cx, f, "outline", TRKD_SEQ, 0, &ol));
            if (ol)
                TRY(get_poly(L, ol, (uint8_t)(L->n_floors - 1), &L->sp->floors[L->n_floors - 1].outline));
        }
    }
    TRY(trkd_get_node(&L->cx, root, "outline", TRKD_SEQ, 0, &ol));
    if (ol) {
        if (L->sp->floors[0].outline.count)
            return trkd_fail(&L->cx, ol, "floor 0 already has an outline");
        TRY(get_poly(L, ol, 0, &L->sp->floors[0].outline));
    }
    return TRK_OK;
}

static trk_status_t add_wall(ld_t *L, const trk_pt_t *a, const trk_pt_t *b, uint16_t m,
                             uint8_t floor)
{
    trk_wall_t *w;
    if (!GROW(L->sp->walls, L->n_walls, L->c_walls))
        return OOM(&L->cx);
    w = &L->sp->walls[L->n_walls++];
    memset(w, 0, sizeof *w);
    w->a = *a;
    w->b = *b;
    w->material = m;
    w->floor = floor;
    return TRK_OK;
}

static trk_status_t load_walls(ld_t *L, const trkd_node_t *root)
{
    const trkd_node_t *ws;
    size_t i, k;
    TRY(trkd_get_node(&L->cx, root, "walls", TRKD_SEQ, 0, &ws));
    for (i = 0; ws && i < ws->n; i++) {
        static const char *const keys[] = {"from", "to", "points", "closed", "material", "floor",
                                           "name", NULL};
        const trkd_node_t *w = ws->items[i], *pts;
        uint16_t m;
        uint8_t floor;
        TRY(trkd_expect(&L->cx, w, TRKD_MAP));
        TRY(trkd_check_keys(&L->cx, w, keys));
        TRY(get_material(L, w, NULL, &m));
        TRY(get_floor(L, w, &floor));
        TRY(trkd_get_node(&L->cx, w, "points", TRKD_SEQ, 0, &pts));
        if (pts) {
            int closed;
            trk_pt_t a, b, first;
            if (trkd_map_get(w, "from") || trkd_map_get(w, "to"))
                return trkd_fail(&L->cx, w, "give either 'points' or 'from'/'to'");
            if (pts->n < 2)
                return trkd_fail(&L->cx, pts, "a wall polyline needs at least 2 points");
            TRY(trkd_get_bool(&L->cx, w, "closed", 0, 0, &closed));
            TRY(get_pt(L, pts->items[0], &first));
            a = first;
            for (k = 1; k < pts->n; k++) {
                TRY(get_pt(L, pts->items[k], &b));
                TRY(add_wall(L, &a, &b, m, floor));
                a = b;
            }
            if (closed)
                TRY(add_wall(L, &a, &first, m, floor));
        } else {
            const trkd_node_t *fn, *tn;
            trk_pt_t a, b;
            TRY(trkd_get_node(&L->cx, w, "from", TRKD_SEQ, 1, &fn));
            TRY(trkd_get_node(&L->cx, w, "to", TRKD_SEQ, 1, &tn));
            TRY(get_pt(L, fn, &a));
            TRY(get_pt(L, tn, &b));
            TRY(add_wall(L, &a, &b, m, floor));
        }
    }
    return TRK_OK;
}

/* Both jambs on one wall of the door's floor: a door is an opening IN a wall. */
static int door_on_wall(const ld_t *L, const trk_door_t *d)
{
    size_t i;
    for (i = 0; i < L->n_walls; i++) {
        const trk_wall_t *w = &L->sp->walls[i];
        if (w->floor == d->floor && trk_point_seg_dist(&d->a, &w->a, &w->b) <= TRK_DOOR_TOL_M &&
            trk_point_seg_dist(&d->b, &w->a, &w->b) <= TRK_DOOR_TOL_M)
            return 1;
    }
    return 0;
}

static trk_status_t load_doors(ld_t *L, const trkd_node_t *root)
{
    const trkd_node_t *ds;
    size_t i;
    TRY(trkd_get_node(&L->cx, root, "doors", TRKD_SEQ, 0, &ds));
    for (i = 0; ds && i < ds->n; i++) {
        static const char *const keys[] = {"from", "to", "material", "floor", "name", NULL};
        const trkd_node_t *d = ds->items[i], *fn, *tn;
        trk_door_t *D;
        TRY(trkd_expect(&L->cx, d, TRKD_MAP));
        TRY(trkd_check_keys(&L->cx, d, keys));
        if (!GROW(L->sp->doors, L->n_doors, L->c_doors))
            return OOM(&L->cx);
        D = &L->sp->doors[L->n_doors];
        memset(D, 0, sizeof *D);
        TRY(get_material(L, d, "wood", &D->material));
        TRY(get_floor(L, d, &D->floor));
        TRY(trkd_get_node(&L->cx, d, "from", TRKD_SEQ, 1, &fn));
        TRY(trkd_get_node(&L->cx, d, "to", TRKD_SEQ, 1, &tn));
        TRY(get_pt(L, fn, &D->a));
        TRY(get_pt(L, tn, &D->b));
        if (!door_on_wall(L, D))
            return trkd_fail(&L->cx, d, "door does not lie on a wall (within %.2f m)",
                             (double)TRK_DOOR_TOL_M);
        L->n_doors++;
    }
    return TRK_OK;
}

static trk_status_t load_rooms(ld_t *L, const trkd_node_t *root)
{
    const trkd_node_t *rs, *os;
    size_t i, k;
    TRY(trkd_get_node(&L->cx, root, "rooms", TRKD_SEQ, 0, &rs));
    for (i = 0; rs && i < rs->n; i++) {
        static const char *const keys[] = {"name", "polygon", "floor", NULL};
        const trkd_node_t *r = rs->items[i], *pg;
        const char *name;
        uint8_t floor;
        trk_plan_room_t *R;
        TRY(trkd_expect(&L->cx, r, TRKD_MAP));
        TRY(trkd_check_keys(&L->cx, r, keys));
        if (L->n_rooms >= TRK_MAX_ROOMS)
            return trkd_fail(&L->cx, r, "more than %d rooms", TRK_MAX_ROOMS);
        if (!GROW(L->sp->rooms, L->n_rooms, L->c_rooms))
            return OOM(&L->cx);
        R = &L->sp->rooms[L->n_rooms];
        memset(R, 0, sizeof *R);
        TRY(trkd_get_string(&L->cx, r, "name", 1, NULL, &name));
        TRY(copy_name(&L->cx, trkd_map_get(r, "name"), R->name, name));
        for (k = 0; k < L->n_rooms; k++)
            if (strcmp(L->sp->rooms[k].name, R->name) == 0)
                return trkd_fail(&L->cx, trkd_map_get(r, "name"), "duplicate room name '%s'",
                                 name);
        TRY(get_floor(L, r, &floor));
        TRY(trkd_get_node(&L->cx, r, "polygon", TRKD_SEQ, 1, &pg));
        TRY(get_poly(L, pg, floor, &L->sp->rooms[L->n_rooms].poly));
        L->n_rooms++;
    }
    TRY(trkd_get_node(&L->cx, root, "obstacles", TRKD_SEQ, 0, &os));
    for (i = 0; os && i < os->n; i++) {
        static const char *const keys[] = {"name", "polygon", "floor", NULL};
        const trkd_node_t *o = os->items[i], *pg;
        uint8_t floor;
        TRY(trkd_expect(&L->cx, o, TRKD_MAP));
        TRY(trkd_check_keys(&L->cx, o, keys));
        if (!GROW(L->sp->obstacles, L->n_obst, L->c_obst))
            return OOM(&L->cx);
        TRY(get_floor(L, o, &floor));
        TRY(trkd_get_node(&L->cx, o, "polygon", TRKD_SEQ, 1, &pg));
        TRY(get_poly(L, pg, floor, &L->sp->obstacles[L->n_obst]));
        L->n_obst++;
    }
    return TRK_OK;
}

/* aps[].name: 1..31 bytes, unique, not starting with a digit (a CSV reader takes a field
 * that starts like a number for an id). */
static trk_status_t get_ap_name(ld_t *L, const trkd_node_t *a)
{
    const char *name = NULL;
    char *dst = L->sp->ap_name_text[L->n_aps];
    size_t k;
    memset(dst, 0, TRK_NAME_MAX);
    TRY(trkd_get_string(&L->cx, a, "name", 0, NULL, &name));
    if (name == NULL)
        return TRK_OK;
    TRY(copy_name(&L->cx, trkd_map_get(a, "name"), dst, name));
    if ((name[0] >= '0' && name[0] <= '9') || strpbrk(name, ", \t") != NULL)
        return trkd_fail(&L->cx, trkd_map_get(a, "name"),
                         "AP name '%s' must not start with a digit or hold ',' or blanks", name);
    for (k = 0; k < L->n_aps; k++)
        if (strcmp(L->sp->ap_name_text[k], name) == 0)
            return trkd_fail(&L->cx, trkd_map_get(a, "name"), "duplicate AP name '%s'", name);
    return TRK_OK;
}

/* The name -> id table of the named APs (after all APs are read: the texts stay put). */
static trk_status_t index_ap_names(ld_t *L)
{
    size_t i;
    L->sp->ap_names = calloc(L->n_aps ? L->n_aps : 1, sizeof *L->sp->ap_names);
    if (!L->sp->ap_names)
        return OOM(&L->cx);
    for (i = 0; i < L->n_aps; i++) {
        if (L->sp->ap_name_text[i][0] == '\0')
            continue;
        L->sp->ap_names[L->sp->n_ap_names].name = L->sp->ap_name_text[i];
        L->sp->ap_names[L->sp->n_ap_names].id = L->sp->aps[i].id;
        L->sp->n_ap_names++;
    }
    return TRK_OK;
}

static trk_status_t load_aps(ld_t *L, const trkd_node_t *root)
{
    const trkd_node_t *as;
    size_t i, k;
    TRY(trkd_get_node(&L->cx, root, "aps", TRKD_SEQ, 0, &as));
    for (i = 0; as && i < as->n; i++) {
        static const char *const keys[] = {"id", "x", "y", "z", "floor", "offset_db", "name",
                                           "ref_dbm", NULL};
        const trkd_node_t *a = as->items[i];
        trk_ap_t *A;
        int64_t id;
        double x, y, z, off;
        TRY(trkd_expect(&L->cx, a, TRKD_MAP));
        TRY(trkd_check_keys(&L->cx, a, keys));
        if (L->n_aps >= TRK_MAX_APS)
            return trkd_fail(&L->cx, a, "more than %d APs", TRK_MAX_APS);
        if (!GROW(L->sp->aps, L->n_aps, L->c_aps))
            return OOM(&L->cx);
        if (!GROW(L->sp->ap_name_text, L->n_aps, L->c_apn))
            return OOM(&L->cx);
        A = &L->sp->aps[L->n_aps];
        memset(A, 0, sizeof *A);
        TRY(get_ap_name(L, a));
        TRY(trkd_get_int(&L->cx, a, "id", 1, 0, 0xFFFFFFFFll, 0, &id));
        for (k = 0; k < L->n_aps; k++)
            if (L->sp->aps[k].id == (uint32_t)id)
                return trkd_fail(&L->cx, trkd_map_get(a, "id"), "duplicate AP id %lld",
                                 (long long)id);
        TRY(trkd_get_double(&L->cx, a, "x", 1, 0, &x));
        TRY(trkd_get_double(&L->cx, a, "y", 1, 0, &y));
        TRY(trkd_get_double(&L->cx, a, "z", 0, 2.5, &z));
        TRY(trkd_get_double(&L->cx, a, "offset_db", 0, 0, &off));
        TRY(trkd_ap_ref_load(&L->cx, a, &L->sp->plan.radio, &off));
        TRY(get_floor(L, a, &A->floor));
        A->id = (uint32_t)id;
        A->x = (float)x;
        A->y = (float)y;
        A->z = (float)z;
        A->offset_db = (float)off;
        L->n_aps++;
    }
    return index_ap_names(L);
}

static trk_status_t ap_by_id(ld_t *L, const trkd_node_t *n, uint16_t *index)
{
    int64_t id;
    size_t k;
    TRY(trkd_node_int(&L->cx, n, 0, 0xFFFFFFFFll, &id));
    for (k = 0; k < L->n_aps; k++) {
        if (L->sp->aps[k].id == (uint32_t)id) {
            *index = (uint16_t)k;
            return TRK_OK;
        }
    }
    return trkd_fail(&L->cx, n, "unknown AP id %lld", (long long)id);
}

static trk_status_t load_apsets(ld_t *L, const trkd_node_t *root)
{
    const trkd_node_t *ss;
    size_t i, k;
    TRY(trkd_get_node(&L->cx, root, "ap_sets", TRKD_MAP, 0, &ss));
    for (i = 0; ss && i < ss->n; i++) {
        const trkd_node_t *s = ss->items[i];
        trk_apset_t *S;
        TRY(trkd_expect(&L->cx, s, TRKD_SEQ));
        if (!GROW(L->sp->apsets, L->n_sets, L->c_sets))
            return OOM(&L->cx);
        S = &L->sp->apsets[L->n_sets];
        memset(S, 0, sizeof *S);
        TRY(copy_name(&L->cx, s, S->name, ss->keys[i]));
        S->first = (uint32_t)L->n_mem;
        S->count = (uint32_t)s->n;
        for (k = 0; k < s->n; k++) {
            if (!GROW(L->sp->members, L->n_mem, L->c_mem))
                return OOM(&L->cx);
            TRY(ap_by_id(L, s->items[k], &L->sp->members[L->n_mem]));
            L->n_mem++;
        }
        L->n_sets++;
    }
    return TRK_OK;
}

static trk_status_t load_grid_radio(ld_t *L, const trkd_node_t *root)
{
    static const char *const gkeys[] = {"cell_m", "vmax_mps", "dt_s", NULL};
    static const char *const rkeys[] = {
        "model", "freq_mhz", "tx_dbm", "pl0_db", "d0_m", "gamma", "n1", "n2", "d_br_m",
        "tgn_breakpoint_m", "interaction_db_per_90", "floor_loss_db", "rx_height_m", "d_min_m",
        "none_below_dbm", "survey_idw_power", "survey_idw_radius_m", "preset", "ref_dbm", NULL};
    trk_plan_t *p = &L->sp->plan;
    const trkd_node_t *g, *r;
    double v;
    p->grid = trk_grid_defaults();
    p->radio = trk_radio_defaults();
    TRY(trkd_get_node(&L->cx, root, "grid", TRKD_MAP, 0, &g));
    if (g) {
        TRY(trkd_check_keys(&L->cx, g, gkeys));
#define GPOS(key, field) do { TRY(trkd_get_double(&L->cx, g, key, 0, p->grid.field, &v)); \
        if (!(v > 0) || v > 1000) return trkd_fail(&L->cx, trkd_map_get(g, key), \
        "must be in (0, 1000], got %g", v); p->grid.field = (float)v; } while (0)
        GPOS("cell_m", cell_m);
        GPOS("vmax_mps", vmax_mps);
        GPOS("dt_s", dt_s);
#undef GPOS
    }
    TRY(trkd_get_node(&L->cx, root, "radio", TRKD_MAP, 0, &r));
    if (r) {
        const char *model;
        TRY(trkd_check_keys(&L->cx, r, rkeys));
        TRY(trkd_get_string(&L->cx, r, "model", 0, trk_radio_model_name(p->radio.model), &model));
        if (trk_radio_model_parse(model, &p->radio.model) != TRK_OK)
            return trkd_fail(&L->cx, trkd_map_get(r, "model"),
                             "unknown model '%s' (free_space, seed_two_slope, tgn, multi_wall, "
                             "dominant_path, survey)", model);
        TRY(trkd_radio_preset_load(&L->cx, r, &p->radio));
#define RNUM(key, field, lo, hi) do { TRY(trkd_get_double(&L->cx, r, key, 0, p->radio.field, &v)); \
        if (!(v >= (lo) && v <= (hi))) return trkd_fail(&L->cx, trkd_map_get(r, key), \
        "must be in [%g, %g], got %g", (double)(lo), (double)(hi), v); \
        p->radio.field = (float)v; } while (0)
        RNUM("freq_mhz", freq_mhz, 1, 100000);
        RNUM("tx_dbm", tx_dbm, -100, 100);
        RNUM("pl0_db", pl0_db, -100, 200);
        RNUM("d0_m", d0_m, 0.01, 100);
        RNUM("gamma", gamma, 0.1, 10);
        RNUM("n1", n1, 0.1, 10);
        RNUM("n2", n2, 0.1, 10);
        RNUM("d_br_m", d_br_m, 0.01, 10000);
        RNUM("tgn_breakpoint_m", tgn_bp_m, 0.01, 10000);
        RNUM("interaction_db_per_90", interaction_db_per_90, 0, 100);
        RNUM("floor_loss_db", floor_loss_db, 0, 200);
        RNUM("rx_height_m", rx_height_m, -10, 100);
        RNUM("d_min_m", d_min_m, 0.001, 100);
        RNUM("none_below_dbm", none_below_dbm, -300, 100);
        RNUM("survey_idw_power", survey_idw_power, 0, 10);
        RNUM("survey_idw_radius_m", survey_idw_radius_m, 0.01, 10000);
#undef RNUM
        TRY(trkd_radio_ref_load(&L->cx, r, &p->radio));
    }
    return TRK_OK;
}

static char *resolve(const char *dir, const char *rel);

/* Survey CSV: header x,y,floor,ap,rss_dbm; rows of one (x, y, floor) form one point, several
 * rows for the same point and AP are averaged. */
static trk_status_t load_survey_csv(ld_t *L, const char *rel)
{
    trkd_site_plan_t *sp = L->sp;
    size_t len = 0, na = L->n_aps, np = 0, cap = 0, i, a;
    char *path = resolve(L->dir, rel), *buf, *line, *save = NULL;
    unsigned lineno = 0;
    float *sum = NULL;
    uint32_t *cnt = NULL;
    trk_status_t st = TRK_OK;

    if (!path)
        return OOM(&L->cx);
    buf = trkd_read_file(path, &len, L->cx.err, L->cx.errlen);
    if (!buf) {
        free(path);
        return TRK_E_IO;
    }
    {
        char *nb = realloc(buf, len + 1);
        if (!nb) {
            free(buf);
            free(path);
            return OOM(&L->cx);
        }
        buf = nb;
        buf[len] = 0;
    }
    for (line = strtok_r(buf, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        double v[5];
        char *p = line, *end;
        int k;
        lineno++;
        if (line[strlen(line) - 1] == '\r')
            line[strlen(line) - 1] = 0;
        if (lineno == 1) {
            if (strcmp(line, "x,y,floor,ap,rss_dbm") != 0) {
                snprintf(L->cx.err, L->cx.errlen,
                         "%s:1: expected the header 'x,y,floor,ap,rss_dbm'", path);
                st = TRK_E_FORMAT;
                break;
            }
            continue;
        }
        if (!line[0])
            continue;
        for (k = 0; k < 5; k++) {
            v[k] = strtod(p, &end);
            if (end == p || (k < 4 ? *end != ',' : *end != 0)) {
                static const char *const cols[] = {"x", "y", "floor", "ap", "rss_dbm"};
                snprintf(L->cx.err, L->cx.errlen, "%s:%u: column '%s': expected a number",
                         path, lineno, cols[k]);
                st = TRK_E_FORMAT;
                goto done;
            }
            p = end + 1;
        }
        for (a = 0; a < na; a++)
            if (sp->aps[a].id == (uint32_t)v[3] && v[3] >= 0)
                break;
        if (a == na || v[2] < 0 || v[2] >= (double)L->n_floors) {
            snprintf(L->cx.err, L->cx.errlen, "%s:%u: %s %g", path, lineno,
                     a == na ? "unknown AP id" : "floor out of range", a == na ? v[3] : v[2]);
            st = TRK_E_FORMAT;
            goto done;
        }
        for (i = 0; i < np; i++)
            if (sp->survey_pts[i].x == (float)v[0] && sp->survey_pts[i].y == (float)v[1] &&
                sp->survey_floors[i] == (uint8_t)v[2])
                break;
        if (i == np) {
            if (np == cap) {
                size_t nc = cap ? cap * 2 : 64;
                trk_pt_t *np_pts = realloc(sp->survey_pts, nc * sizeof *np_pts);
                uint8_t *np_fl;
                float *ns;
                uint32_t *nn;
                if (np_pts)
                    sp->survey_pts = np_pts;
                np_fl = realloc(sp->survey_floors, nc);
                if (np_fl)
                    sp->survey_floors = np_fl;
                ns = realloc(sum, nc * (na ? na : 1) * sizeof *ns);
                if (ns)
                    sum = ns;
                nn = realloc(cnt, nc * (na ? na : 1) * sizeof *nn);
                if (nn)
                    cnt = nn;
                if (!np_pts || !np_fl || !ns || !nn) {
                    st = OOM(&L->cx);
                    goto done;
                }
                memset(sum + cap * na, 0, (nc - cap) * na * sizeof *sum);
                memset(cnt + cap * na, 0, (nc - cap) * na * sizeof *cnt);
                cap = nc;
            }
            sp->survey_pts[np].x = (float)v[0];
            sp->survey_pts[np].y = (float)v[1];
            sp->survey_floors[np] = (uint8_t)v[2];
            np++;
        }
        sum[i * na + a] += (float)v[4];
        cnt[i * na + a]++;
    }
    if (st == TRK_OK && np == 0) {
        snprintf(L->cx.err, L->cx.errlen, "%s: no survey rows", path);
        st = TRK_E_FORMAT;
    }
    if (st == TRK_OK) {
        sp->survey_rss = malloc(np * (na ? na : 1) * sizeof(float));
        if (!sp->survey_rss) {
            st = OOM(&L->cx);
            goto done;
        }
        for (i = 0; i < np * na; i++)
            sp->survey_rss[i] = cnt[i] ? sum[i] / (float)cnt[i] : NAN;
        sp->survey.n_points = (uint32_t)np;
        sp->survey.pts = sp->survey_pts;
        sp->survey.floors = sp->survey_floors;
        sp->survey.rss = sp->survey_rss;
        sp->plan.survey = &sp->survey;
    }
done:
    free(sum);
    free(cnt);
    free(buf);
    free(path);
    return st;
}

static trk_status_t load_survey(ld_t *L, const trkd_node_t *root)
{
    static const char *const skeys[] = {"points", "csv", NULL};
    static const char *const pkeys[] = {"x", "y", "floor", "rss", NULL};
    const trkd_node_t *s, *pts;
    trkd_site_plan_t *sp = L->sp;
    size_t i, k, na = L->n_aps;
    TRY(trkd_get_node(&L->cx, root, "survey", TRKD_MAP, 0, &s));
    if (!s)
        return TRK_OK;
    TRY(trkd_check_keys(&L->cx, s, skeys));
    if (trkd_map_get(s, "csv")) {
        const char *rel;
        if (trkd_map_get(s, "points"))
            return trkd_fail(&L->cx, s, "give either 'points' or 'csv'");
        TRY(trkd_get_string(&L->cx, s, "csv", 1, NULL, &rel));
        return load_survey_csv(L, rel);
    }
    TRY(trkd_get_node(&L->cx, s, "points", TRKD_SEQ, 1, &pts));
    if (pts->n == 0)
        return trkd_fail(&L->cx, pts, "no survey points");
    sp->survey_pts = calloc(pts->n, sizeof *sp->survey_pts);
    sp->survey_floors = calloc(pts->n, 1);
    sp->survey_rss = malloc(pts->n * (na ? na : 1) * sizeof(float));
    if (!sp->survey_pts || !sp->survey_floors || !sp->survey_rss)
        return OOM(&L->cx);
    for (i = 0; i < pts->n * na; i++)
        sp->survey_rss[i] = NAN;
    for (i = 0; i < pts->n; i++) {
        const trkd_node_t *p = pts->items[i], *rs;
        double x, y;
        TRY(trkd_expect(&L->cx, p, TRKD_MAP));
        TRY(trkd_check_keys(&L->cx, p, pkeys));
        TRY(trkd_get_double(&L->cx, p, "x", 1, 0, &x));
        TRY(trkd_get_double(&L->cx, p, "y", 1, 0, &y));
        TRY(get_floor(L, p, &sp->survey_floors[i]));
        TRY(trkd_get_node(&L->cx, p, "rss", TRKD_MAP, 1, &rs));
        sp->survey_pts[i].x = (float)x;
        sp->survey_pts[i].y = (float)y;
        for (k = 0; k < rs->n; k++) {
            char *end;
            unsigned long id = strtoul(rs->keys[k], &end, 10);
            size_t a;
            double v;
            if (end == rs->keys[k] || *end)
                return trkd_fail(&L->cx, rs->items[k], "survey key must be an AP id");
            for (a = 0; a < na; a++)
                if (sp->aps[a].id == id)
                    break;
            if (a == na)
                return trkd_fail(&L->cx, rs->items[k], "unknown AP id %lu", id);
            TRY(trkd_node_double(&L->cx, rs->items[k], &v));
            sp->survey_rss[i * na + a] = (float)v;
        }
    }
    sp->survey.n_points = (uint32_t)pts->n;
    sp->survey.pts = sp->survey_pts;
    sp->survey.floors = sp->survey_floors;
    sp->survey.rss = sp->survey_rss;
    sp->plan.survey = &sp->survey;
    return TRK_OK;
}

static char *resolve(const char *dir, const char *rel)
{
    size_t n;
    char *p;
    if (rel[0] == '/' || !dir[0])
        return strdup(rel);
    n = strlen(dir) + strlen(rel) + 2;
    p = malloc(n);
    if (p)
        snprintf(p, n, "%s/%s", dir, rel);
    return p;
}

static trk_status_t load_occ(ld_t *L, const trkd_node_t *root)
{
    static const char *const keys[] = {"yaml", "floor", NULL};
    const trkd_node_t *o;
    const char *rel;
    char *path;
    trk_status_t st;
    uint8_t floor;
    TRY(trkd_get_node(&L->cx, root, "occupancy", TRKD_MAP, 0, &o));
    if (!o)
        return TRK_OK;
    TRY(trkd_check_keys(&L->cx, o, keys));
    TRY(trkd_get_string(&L->cx, o, "yaml", 1, NULL, &rel));
    TRY(get_floor(L, o, &floor));
    path = resolve(L->dir, rel);
    if (!path)
        return OOM(&L->cx);
    st = trkd_occ_load(path, &L->sp->occ, &L->sp->occ_pixels, L->cx.err, L->cx.errlen);
    free(path);
    if (st != TRK_OK)
        return st;
    L->sp->occ.floor = floor;
    L->sp->plan.occ = &L->sp->occ;
    return TRK_OK;
}

static trk_status_t load_root(ld_t *L, const trkd_node_t *root)
{
    static const char *const keys[] = {
        "format", "version", "name", "grid", "radio", "materials", "floors", "outline", "walls",
        "doors", "rooms", "obstacles", "aps", "ap_sets", "occupancy", "survey", "notes", NULL};
    const char *fmt, *name;
    int64_t ver;
    TRY(trkd_expect(&L->cx, root, TRKD_MAP));
    TRY(trkd_check_keys(&L->cx, root, keys));
    TRY(trkd_get_string(&L->cx, root, "format", 0, "trk-site", &fmt));
    if (strcmp(fmt, "trk-site") != 0)
        return trkd_fail(&L->cx, trkd_map_get(root, "format"), "expected \"trk-site\", got '%s'",
                         fmt);
    TRY(trkd_get_int(&L->cx, root, "version", 0, 0, 1000, 1, &ver));
    if (ver != 1)
        return trkd_fail(&L->cx, trkd_map_get(root, "version"),
                         "unsupported version %lld (this build reads 1)", (long long)ver);
    TRY(trkd_get_string(&L->cx, root, "name", 0, "", &name));
    snprintf(L->sp->name, sizeof L->sp->name, "%s", name);
    TRY(load_grid_radio(L, root));
    TRY(load_materials(L, root));
    TRY(load_floors(L, root));
    TRY(load_walls(L, root));
    TRY(load_doors(L, root));
    TRY(load_rooms(L, root));
    TRY(load_aps(L, root));
    TRY(load_apsets(L, root));
    TRY(load_survey(L, root));
    TRY(load_occ(L, root));
    return TRK_OK;
}

trk_status_t trkd_site_load(const char *path, trkd_site_plan_t *out, char *err, size_t errlen)
{
    trkd_doc_t *doc = NULL;
    ld_t L;
    trk_status_t st;
    char *dir, *slash;
    trk_plan_t *p;
    const char *what;

    if (!path || !out)
        return TRK_E_ARG;
    memset(out, 0, sizeof *out);
    st = trkd_doc_load(path, &doc, err, errlen);
    if (st != TRK_OK)
        return st;
    dir = strdup(path);
    if (!dir) {
        trkd_doc_free(doc);
        return TRK_E_NOMEM;
    }
    slash = strrchr(dir, '/');
    if (slash)
        *slash = 0;
    else
        dir[0] = 0;
    memset(&L, 0, sizeof L);
    L.cx.doc = doc;
    L.cx.err = err;
    L.cx.errlen = errlen;
    L.sp = out;
    L.dir = dir;
    st = load_root(&L, doc->root);
    p = &out->plan;
    p->floors = out->floors;
    p->n_floors = (uint32_t)L.n_floors;
    p->verts = out->verts;
    p->n_verts = (uint32_t)L.n_verts;
    p->materials = out->materials;
    p->n_materials = (uint32_t)L.n_mat;
    p->walls = out->walls;
    p->n_walls = (uint32_t)L.n_walls;
    p->doors = out->doors;
    p->n_doors = (uint32_t)L.n_doors;
    p->rooms = out->rooms;
    p->n_rooms = (uint32_t)L.n_rooms;
    p->obstacles = out->obstacles;
    p->n_obstacles = (uint32_t)L.n_obst;
    p->aps = out->aps;
    p->n_aps = (uint32_t)L.n_aps;
    p->apsets = out->apsets;
    p->n_apsets = (uint32_t)L.n_sets;
    p->apset_members = out->members;
    p->n_apset_members = (uint32_t)L.n_mem;
    if (st == TRK_OK) {
        st = trk_plan_check(p, &what);
        if (st != TRK_OK)
            snprintf(err, errlen, "%s: inconsistent site: %s", path, what);
    }
    if (st == TRK_OK && p->radio.model == TRK_RADIO_SURVEY && !p->survey) {
        snprintf(err, errlen, "%s: key 'radio.model': model 'survey' needs a 'survey' section",
                 path);
        st = TRK_E_FORMAT;
    }
    free(dir);
    trkd_doc_free(doc);
    return st;
}

void trkd_site_plan_free(trkd_site_plan_t *sp)
{
    if (!sp)
        return;
    free(sp->floors);
    free(sp->verts);
    free(sp->materials);
    free(sp->walls);
    free(sp->doors);
    free(sp->rooms);
    free(sp->obstacles);
    free(sp->aps);
    free(sp->ap_name_text);
    free(sp->ap_names);
    free(sp->apsets);
    free(sp->members);
    free(sp->occ_pixels);
    free(sp->survey_pts);
    free(sp->survey_floors);
    free(sp->survey_rss);
    memset(sp, 0, sizeof *sp);
}
