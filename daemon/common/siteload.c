/* Site JSON loader and ROS occupancy map loader (host side). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "preset.h"
#include "cfgtab.h"
#include "siteload_int.h"

int trkd_sl_grow(void **arr, size_t *cap, size_t elem)
{
    size_t nc = *cap ? *cap * 2 : 16;
    void *p = realloc(*arr, nc * elem);
    if (!p)
        return 0;
    *arr = p;
    *cap = nc;
    return 1;
}

trk_status_t trkd_sl_oom(trkd_ctx_t *cx)
{
    snprintf(cx->err, cx->errlen, "%s: out of memory", cx->doc->name);
    return TRK_E_NOMEM;
}

trk_status_t trkd_sl_copy_name(trkd_ctx_t *cx, const trkd_node_t *n, char *dst, const char *s)
{
    size_t len = strlen(s);
    if (len == 0 || len >= TRK_NAME_MAX)
        return trkd_fail(cx, n, "name '%s' must have 1 to %d bytes", s, TRK_NAME_MAX - 1);
    memset(dst, 0, TRK_NAME_MAX);
    memcpy(dst, s, len);
    return TRK_OK;
}

trk_status_t trkd_sl_get_pt(ld_t *L, const trkd_node_t *n, trk_pt_t *p)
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

trk_status_t trkd_sl_get_floor(ld_t *L, const trkd_node_t *map, uint8_t *floor)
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

trk_status_t trkd_sl_get_poly(ld_t *L, const trkd_node_t *n, uint8_t floor, trk_poly_t *g)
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
        TRY(trkd_sl_get_pt(L, n->items[i], &L->sp->verts[L->n_verts]));
        L->n_verts++;
    }
    return TRK_OK;
}

trk_status_t trkd_sl_find_material(ld_t *L, const trkd_node_t *n, const char *name, uint16_t *m)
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

trk_status_t trkd_sl_get_material(ld_t *L, const trkd_node_t *map, const char *def, uint16_t *m)
{
    const char *name;
    const trkd_node_t *n = trkd_map_get(map, "material");
    TRY(trkd_get_string(&L->cx, map, "material", def == NULL, def, &name));
    return trkd_sl_find_material(L, n ? n : map, name, m);
}

/* A material's penetration loss, the row of both of its forms. */
static const trkd_cfg_row_t k_loss_row = {.key = "loss_db",
                                          .type = TRKD_CFG_DOUBLE,
                                          .size = sizeof(double),
                                          .min = 0,
                                          .max = 200,
                                          .flags = TRKD_CFG_REQUIRED,
                                          .unit = "dB"};

static trk_status_t prv_load_materials(ld_t *L, const trkd_node_t *root)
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
        /* "name": loss, or "name": {"loss_db": loss} */
        if (v->kind == TRKD_MAP) {
            static const char *const keys[] = {"loss_db", NULL};
            TRY(trkd_check_keys(&L->cx, v, keys));
            TRY(trkd_cfg_apply_row(&L->cx, &k_loss_row, v, &loss));
        } else {
            TRY(trkd_cfg_apply_value(&L->cx, &k_loss_row, v, &loss));
        }
        for (k = 0; k < L->n_mat; k++)
            if (strcmp(L->sp->materials[k].name, mm->keys[i]) == 0)
                break;
        if (k == L->n_mat) {
            if (!GROW(L->sp->materials, L->n_mat, L->c_mat))
                return OOM(&L->cx);
            TRY(trkd_sl_copy_name(&L->cx, v, L->sp->materials[k].name, mm->keys[i]));
            L->n_mat++;
        }
        L->sp->materials[k].loss_db = (float)loss;
    }
    return TRK_OK;
}

static trk_status_t prv_add_wall(ld_t *L, const trk_pt_t *a, const trk_pt_t *b, uint16_t m, uint8_t floor)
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

static trk_status_t prv_load_walls(ld_t *L, const trkd_node_t *root)
{
    const trkd_node_t *ws;
    size_t i, k;
    TRY(trkd_get_node(&L->cx, root, "walls", TRKD_SEQ, 0, &ws));
    for (i = 0; ws && i < ws->n; i++) {
        static const char *const keys[] = {"from",     "to",    "points", "closed",
                                           "material", "floor", "name",   NULL};
        const trkd_node_t *w = ws->items[i], *pts;
        uint16_t m;
        uint8_t floor;
        TRY(trkd_expect(&L->cx, w, TRKD_MAP));
        TRY(trkd_check_keys(&L->cx, w, keys));
        TRY(trkd_sl_get_material(L, w, NULL, &m));
        TRY(trkd_sl_get_floor(L, w, &floor));
        TRY(trkd_get_node(&L->cx, w, "points", TRKD_SEQ, 0, &pts));
        if (pts) {
            int closed;
            trk_pt_t a, b, first;
            if (trkd_map_get(w, "from") || trkd_map_get(w, "to"))
                return trkd_fail(&L->cx, w, "give either 'points' or 'from'/'to'");
            if (pts->n < 2)
                return trkd_fail(&L->cx, pts, "a wall polyline needs at least 2 points");
            TRY(trkd_get_bool(&L->cx, w, "closed", 0, 0, &closed));
            TRY(trkd_sl_get_pt(L, pts->items[0], &first));
            a = first;
            for (k = 1; k < pts->n; k++) {
                TRY(trkd_sl_get_pt(L, pts->items[k], &b));
                TRY(prv_add_wall(L, &a, &b, m, floor));
                a = b;
            }
            if (closed)
                TRY(prv_add_wall(L, &a, &first, m, floor));
        } else {
            const trkd_node_t *fn, *tn;
            trk_pt_t a, b;
            TRY(trkd_get_node(&L->cx, w, "from", TRKD_SEQ, 1, &fn));
            TRY(trkd_get_node(&L->cx, w, "to", TRKD_SEQ, 1, &tn));
            TRY(trkd_sl_get_pt(L, fn, &a));
            TRY(trkd_sl_get_pt(L, tn, &b));
            TRY(prv_add_wall(L, &a, &b, m, floor));
        }
    }
    return TRK_OK;
}

/* Both jambs on one wall of the door's floor: a door is an opening IN a wall. */
static int prv_door_on_wall(const ld_t *L, const trk_door_t *d)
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

static trk_status_t prv_load_doors(ld_t *L, const trkd_node_t *root)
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
        TRY(trkd_sl_get_material(L, d, "wood", &D->material));
        TRY(trkd_sl_get_floor(L, d, &D->floor));
        TRY(trkd_get_node(&L->cx, d, "from", TRKD_SEQ, 1, &fn));
        TRY(trkd_get_node(&L->cx, d, "to", TRKD_SEQ, 1, &tn));
        TRY(trkd_sl_get_pt(L, fn, &D->a));
        TRY(trkd_sl_get_pt(L, tn, &D->b));
        if (!prv_door_on_wall(L, D))
            return trkd_fail(&L->cx, d, "door does not lie on a wall (within %.2f m)",
                             (double)TRK_DOOR_TOL_M);
        L->n_doors++;
    }
    return TRK_OK;
}

static trk_status_t prv_load_rooms(ld_t *L, const trkd_node_t *root)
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
        TRY(trkd_sl_copy_name(&L->cx, trkd_map_get(r, "name"), R->name, name));
        for (k = 0; k < L->n_rooms; k++)
            if (strcmp(L->sp->rooms[k].name, R->name) == 0)
                return trkd_fail(&L->cx, trkd_map_get(r, "name"), "duplicate room name '%s'", name);
        TRY(trkd_sl_get_floor(L, r, &floor));
        TRY(trkd_get_node(&L->cx, r, "polygon", TRKD_SEQ, 1, &pg));
        TRY(trkd_sl_get_poly(L, pg, floor, &L->sp->rooms[L->n_rooms].poly));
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
        TRY(trkd_sl_get_floor(L, o, &floor));
        TRY(trkd_get_node(&L->cx, o, "polygon", TRKD_SEQ, 1, &pg));
        TRY(trkd_sl_get_poly(L, pg, floor, &L->sp->obstacles[L->n_obst]));
        L->n_obst++;
    }
    return TRK_OK;
}

/* aps[].name: 1..31 bytes, unique, not starting with a digit (a CSV reader takes a field
 * that starts like a number for an id). */
static trk_status_t prv_get_ap_name(ld_t *L, const trkd_node_t *a)
{
    const char *name = NULL;
    char *dst = L->sp->ap_name_text[L->n_aps];
    size_t k;
    memset(dst, 0, TRK_NAME_MAX);
    TRY(trkd_get_string(&L->cx, a, "name", 0, NULL, &name));
    if (name == NULL)
        return TRK_OK;
    TRY(trkd_sl_copy_name(&L->cx, trkd_map_get(a, "name"), dst, name));
    if ((name[0] >= '0' && name[0] <= '9') || strpbrk(name, ", \t") != NULL)
        return trkd_fail(&L->cx, trkd_map_get(a, "name"),
                         "AP name '%s' must not start with a digit or hold ',' or blanks", name);
    for (k = 0; k < L->n_aps; k++)
        if (strcmp(L->sp->ap_name_text[k], name) == 0)
            return trkd_fail(&L->cx, trkd_map_get(a, "name"), "duplicate AP name '%s'", name);
    return TRK_OK;
}

/* The name -> id table of the named APs (after all APs are read: the texts stay put). */
static trk_status_t prv_index_ap_names(ld_t *L)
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

static trk_status_t prv_load_aps(ld_t *L, const trkd_node_t *root)
{
    const trkd_node_t *as;
    size_t i, k;
    TRY(trkd_get_node(&L->cx, root, "aps", TRKD_SEQ, 0, &as));
    for (i = 0; as && i < as->n; i++) {
        static const char *const keys[] = {"id",        "x",    "y",       "z", "floor",
                                           "offset_db", "name", "ref_dbm", NULL};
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
        TRY(prv_get_ap_name(L, a));
        TRY(trkd_get_int(&L->cx, a, "id", 1, 0, 0xFFFFFFFFll, 0, &id));
        for (k = 0; k < L->n_aps; k++)
            if (L->sp->aps[k].id == (uint32_t)id)
                return trkd_fail(&L->cx, trkd_map_get(a, "id"), "duplicate AP id %lld", (long long)id);
        TRY(trkd_get_double(&L->cx, a, "x", 1, 0, &x));
        TRY(trkd_get_double(&L->cx, a, "y", 1, 0, &y));
        TRY(trkd_get_double(&L->cx, a, "z", 0, 2.5, &z));
        TRY(trkd_get_double(&L->cx, a, "offset_db", 0, 0, &off));
        TRY(trkd_ap_ref_load(&L->cx, a, &L->sp->plan.radio, &off));
        TRY(trkd_sl_get_floor(L, a, &A->floor));
        A->id = (uint32_t)id;
        A->x = (float)x;
        A->y = (float)y;
        A->z = (float)z;
        A->offset_db = (float)off;
        L->n_aps++;
    }
    return prv_index_ap_names(L);
}

static trk_status_t prv_ap_by_id(ld_t *L, const trkd_node_t *n, uint16_t *index)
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

static trk_status_t prv_load_apsets(ld_t *L, const trkd_node_t *root)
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
        TRY(trkd_sl_copy_name(&L->cx, s, S->name, ss->keys[i]));
        S->first = (uint32_t)L->n_mem;
        S->count = (uint32_t)s->n;
        for (k = 0; k < s->n; k++) {
            if (!GROW(L->sp->members, L->n_mem, L->c_mem))
                return OOM(&L->cx);
            TRY(prv_ap_by_id(L, s->items[k], &L->sp->members[L->n_mem]));
            L->n_mem++;
        }
        L->n_sets++;
    }
    return TRK_OK;
}

char *trkd_sl_resolve(const char *dir, const char *rel)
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

static trk_status_t prv_load_occ(ld_t *L, const trkd_node_t *root)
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
    TRY(trkd_sl_get_floor(L, o, &floor));
    path = trkd_sl_resolve(L->dir, rel);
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

static trk_status_t prv_load_root(ld_t *L, const trkd_node_t *root)
{
    static const char *const keys[] = {"format",    "version",    "name",    "grid",    "radio",
                                       "materials", "floors",     "outline", "walls",   "doors",
                                       "rooms",     "obstacles",  "aps",     "ap_sets", "occupancy",
                                       "survey",    "connectors", "notes",   NULL};
    const char *fmt, *name;
    int64_t ver;
    TRY(trkd_expect(&L->cx, root, TRKD_MAP));
    TRY(trkd_check_keys(&L->cx, root, keys));
    TRY(trkd_get_string(&L->cx, root, "format", 0, "trk-site", &fmt));
    if (strcmp(fmt, "trk-site") != 0)
        return trkd_fail(&L->cx, trkd_map_get(root, "format"), "expected \"trk-site\", got '%s'", fmt);
    TRY(trkd_get_int(&L->cx, root, "version", 0, 0, 1000, 1, &ver));
    if (ver != 1)
        return trkd_fail(&L->cx, trkd_map_get(root, "version"),
                         "unsupported version %lld (this build reads 1)", (long long)ver);
    TRY(trkd_get_string(&L->cx, root, "name", 0, "", &name));
    snprintf(L->sp->name, sizeof L->sp->name, "%s", name);
    TRY(trkd_sl_load_grid_radio(L, root));
    TRY(prv_load_materials(L, root));
    TRY(trkd_sl_load_floors(L, root));
    TRY(prv_load_walls(L, root));
    TRY(prv_load_doors(L, root));
    TRY(prv_load_rooms(L, root));
    TRY(prv_load_aps(L, root));
    TRY(trkd_sl_load_connectors(L, root));
    TRY(prv_load_apsets(L, root));
    TRY(trkd_sl_load_survey(L, root));
    TRY(prv_load_occ(L, root));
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
    st = prv_load_root(&L, doc->root);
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
        snprintf(err, errlen, "%s: key 'radio.model': model 'survey' needs a 'survey' section", path);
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
    free(sp->connectors);
    free(sp->slabs);
    memset(sp, 0, sizeof *sp);
}
