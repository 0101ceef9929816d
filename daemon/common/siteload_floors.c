/* Site JSON loader: floors (outline, height, slab loss) and the connectors between them. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cfgtab.h"
#include "siteload_int.h"

/* floors[i].slab: the slab under floor i, a material name or a loss in dB (ITU-R P.1238's
 * floor penetration, one material per slab); absent: radio.floor_loss_db. */
static trk_status_t prv_slab(ld_t *L, const trkd_node_t *f, size_t i)
{
    const trkd_node_t *n = trkd_map_get(f, "slab");
    trkd_site_plan_t *sp = L->sp;
    double v;
    if (!n)
        return TRK_OK;
    if (i == 0)
        return trkd_fail(&L->cx, n,
                         "the lowest floor has no slab under it (give 'slab' on the floors above)");
    if (!sp->slabs) {
        size_t k;
        sp->slabs = malloc(TRK_MAX_FLOORS * sizeof *sp->slabs);
        if (!sp->slabs)
            return OOM(&L->cx);
        for (k = 0; k < TRK_MAX_FLOORS; k++)
            sp->slabs[k] = NAN; /* filled with radio.floor_loss_db once the floors are known */
    }
    if (n->kind != TRKD_SCALAR)
        return trkd_fail(&L->cx, n, "expected a material name or a loss in dB");
    {
        char *end;
        uint16_t m;
        v = strtod(n->text, &end);
        if (end != n->text && *end == '\0') {
            if (!(v >= 0.0 && v <= 200.0))
                return trkd_fail(&L->cx, n, "must be in [0, 200] dB, got %g", v);
            sp->slabs[i] = (float)v;
            return TRK_OK;
        }
        TRY(trkd_sl_find_material(L, n, n->text, &m));
        sp->slabs[i] = sp->materials[m].loss_db;
    }
    return TRK_OK;
}

trk_status_t trkd_sl_load_floors(ld_t *L, const trkd_node_t *root)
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
            static const char *const keys[] = {"name", "z_m", "outline", "slab", NULL};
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
            TRY(trkd_sl_copy_name(&L->cx, trkd_map_get(f, "name"), F->name, name));
            TRY(trkd_get_double(&L->cx, f, "z_m", 0, 3.5 * (double)i, &z));
            F->z_m = (float)z;
            L->n_floors++;
            TRY(prv_slab(L, f, i));
            TRY(trkd_get_node(&L->cx, f, "outline", TRKD_SEQ, 0, &ol));
            if (ol)
                TRY(trkd_sl_get_poly(L, ol, (uint8_t)(L->n_floors - 1),
                                     &L->sp->floors[L->n_floors - 1].outline));
        }
    }
    if (L->sp->slabs) {
        for (i = 0; i < L->n_floors; i++)
            if (L->sp->slabs[i] != L->sp->slabs[i])
                L->sp->slabs[i] = L->sp->plan.radio.floor_loss_db;
        L->sp->plan.slab_loss_db = L->sp->slabs;
    }
    TRY(trkd_get_node(&L->cx, root, "outline", TRKD_SEQ, 0, &ol));
    if (ol) {
        if (L->sp->floors[0].outline.count)
            return trkd_fail(&L->cx, ol, "floor 0 already has an outline");
        TRY(trkd_sl_get_poly(L, ol, 0, &L->sp->floors[0].outline));
    }
    return TRK_OK;
}

/* One end of a connector: {"floor": f, "at": [x, y]}. */
static trk_status_t prv_end(ld_t *L, const trkd_node_t *c, const char *key, uint8_t *floor, trk_pt_t *at)
{
    static const char *const keys[] = {"floor", "at", NULL};
    const trkd_node_t *e, *pt;
    TRY(trkd_get_node(&L->cx, c, key, TRKD_MAP, 1, &e));
    TRY(trkd_check_keys(&L->cx, e, keys));
    TRY(trkd_sl_get_floor(L, e, floor));
    TRY(trkd_get_node(&L->cx, e, "at", TRKD_SEQ, 1, &pt));
    return trkd_sl_get_pt(L, pt, at);
}

/* A connector's speed and travel time: their defaults depend on its kind and length. */
static const trkd_cfg_row_t k_speed_row = {.key = "speed_mps",
                                           .type = TRKD_CFG_DOUBLE,
                                           .size = sizeof(double),
                                           .min = 0,
                                           .max = 20,
                                           .flags = TRKD_CFG_MIN_OPEN,
                                           .unit = "m/s"};
static const trkd_cfg_row_t k_travel_row = {.key = "travel_s",
                                            .type = TRKD_CFG_DOUBLE,
                                            .size = sizeof(double),
                                            .min = 0,
                                            .max = 600,
                                            .flags = TRKD_CFG_MIN_OPEN,
                                            .unit = "s"};

trk_status_t trkd_sl_load_connectors(ld_t *L, const trkd_node_t *root)
{
    static const char *const keys[] = {"name", "kind", "from", "to", "travel_s", "speed_mps", NULL};
    static const char *const kinds[] = {"stairs", "lift", NULL};
    trkd_site_plan_t *sp = L->sp;
    const trkd_node_t *cl;
    size_t i, k;
    TRY(trkd_get_node(&L->cx, root, "connectors", TRKD_SEQ, 0, &cl));
    if (!cl)
        return TRK_OK;
    if (cl->n > TRK_MAX_CONNECTORS)
        return trkd_fail(&L->cx, cl, "at most %d connectors", TRK_MAX_CONNECTORS);
    for (i = 0; i < cl->n; i++) {
        const trkd_node_t *c = cl->items[i];
        trk_connector_t *C;
        const char *name, *kind;
        double speed, travel, dz, len;
        TRY(trkd_expect(&L->cx, c, TRKD_MAP));
        TRY(trkd_check_keys(&L->cx, c, keys));
        if (!GROW(sp->connectors, L->n_conn, L->c_conn))
            return OOM(&L->cx);
        C = &sp->connectors[L->n_conn];
        memset(C, 0, sizeof *C);
        TRY(trkd_get_string(&L->cx, c, "name", 1, NULL, &name));
        TRY(trkd_sl_copy_name(&L->cx, trkd_map_get(c, "name"), C->name, name));
        for (k = 0; k < L->n_conn; k++)
            if (strcmp(sp->connectors[k].name, C->name) == 0)
                return trkd_fail(&L->cx, trkd_map_get(c, "name"), "duplicate connector name '%s'", name);
        TRY(trkd_get_string(&L->cx, c, "kind", 0, "stairs", &kind));
        for (k = 0; kinds[k] && strcmp(kinds[k], kind) != 0; k++)
            ;
        if (!kinds[k])
            return trkd_fail(&L->cx, trkd_map_get(c, "kind"), "expected stairs or lift, got '%s'", kind);
        C->kind = (uint8_t)k;
        TRY(prv_end(L, c, "from", &C->floor_a, &C->a));
        TRY(prv_end(L, c, "to", &C->floor_b, &C->b));
        if (C->floor_a == C->floor_b)
            return trkd_fail(&L->cx, trkd_map_get(c, "to"), "a connector joins two different floors");
        /* Default travel time: stairs are walked along the flight (its run plus its rise) at
         * speed_mps; a lift takes 5 s for the doors plus the height at speed_mps. */
        speed = C->kind == TRK_CONNECTOR_LIFT ? 1.0 : 0.6;
        TRY(trkd_cfg_apply_row(&L->cx, &k_speed_row, c, &speed));
        dz = fabs((double)sp->floors[C->floor_b].z_m - sp->floors[C->floor_a].z_m);
        len = hypot((double)C->b.x - C->a.x, (double)C->b.y - C->a.y);
        travel = C->kind == TRK_CONNECTOR_LIFT ? 5.0 + dz / speed : (len + dz) / speed;
        TRY(trkd_cfg_apply_row(&L->cx, &k_travel_row, c, &travel));
        if (travel / sp->plan.grid.dt_s > TRK_MAX_TRANSIT + 1)
            return trkd_fail(&L->cx, c,
                             "travel time %.1f s is more than %d updates of %g s (TRK_MAX_TRANSIT)", travel,
                             TRK_MAX_TRANSIT + 1, (double)sp->plan.grid.dt_s);
        C->travel_s = (float)travel;
        L->n_conn++;
    }
    sp->plan.connectors = sp->connectors;
    sp->plan.n_connectors = (uint32_t)L->n_conn;
    return TRK_OK;
}
