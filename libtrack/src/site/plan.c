/* Site model defaults, names and consistency checks. */
#include <math.h>
#include <string.h>
#include "trk/plan.h"

static const trk_material_t k_materials[] = {
    /* Sources: WHIPP-style public defaults and ITU-R P.2040 slab losses (docs/site.md).
     * EST marks estimates; every value can be overridden in the site JSON. */
    {"air", 0.0f},               /* open doorway */
    {"plasterboard", 1.2f},      /* 1.25 cm, ITU-R P.2040 */
    {"layered_drywall", 2.0f},   /* WHIPP-style default */
    {"wood", 3.0f},              /* wooden door 2-4 cm with frame (EST) */
    {"glass", 1.9f},             /* 6 mm, ITU-R P.2040 */
    {"glass_thick", 3.1f},       /* 10 mm, ITU-R P.2040 */
    {"glass_blinds", 10.0f},     /* glazing with metal blinds (EST) */
    {"metallised_glass", 30.0f}, /* EST 25-40 dB */
    {"brick", 7.3f},             /* 20 cm, ITU-R P.2040 */
    {"concrete", 8.0f},          /* WHIPP-style default */
    {"concrete_thick", 15.0f},   /* thick exterior concrete, WHIPP-style default */
    {"metal", 30.0f},            /* treated as (almost) blocking */
};

const trk_material_t *trk_material_defaults(uint32_t *n)
{
    if (n)
        *n = (uint32_t)(sizeof k_materials / sizeof k_materials[0]);
    return k_materials;
}

trk_radio_params_t trk_radio_defaults(void)
{
    trk_radio_params_t p;
    memset(&p, 0, sizeof p);
    p.model = TRK_RADIO_MULTI_WALL;
    p.freq_mhz = 2400.0f;
    p.tx_dbm = 0.0f;
    p.pl0_db = 40.05f;
    p.d0_m = 1.0f;
    p.gamma = 2.0f;
    p.n1 = 2.0f;
    p.n2 = 5.2f;
    p.d_br_m = 10.0f;
    p.tgn_bp_m = 10.0f;
    p.interaction_db_per_90 = 5.0f;
    p.floor_loss_db = 18.3f;
    p.rx_height_m = 1.5f;
    p.d_min_m = 0.1f;
    p.none_below_dbm = -300.0f;
    p.survey_idw_power = 2.0f;
    p.survey_idw_radius_m = 15.0f;
    return p;
}

trk_grid_params_t trk_grid_defaults(void)
{
    trk_grid_params_t g;
    g.cell_m = 1.0f;
    g.vmax_mps = 2.0f;
    g.dt_s = 1.0f;
    return g;
}

static const char *const k_model_names[] = {
    "free_space", "seed_two_slope", "tgn", "multi_wall", "dominant_path", "survey",
};

const char *trk_radio_model_name(uint32_t model)
{
    if (model < sizeof k_model_names / sizeof k_model_names[0])
        return k_model_names[model];
    return "unknown";
}

trk_status_t trk_radio_model_parse(const char *name, uint32_t *model)
{
    uint32_t i;
    if (!name || !model)
        return TRK_E_ARG;
    for (i = 0; i < sizeof k_model_names / sizeof k_model_names[0]; i++) {
        if (strcmp(name, k_model_names[i]) == 0) {
            *model = i;
            return TRK_OK;
        }
    }
    return TRK_E_NOTFOUND;
}

static int prv_name_ok(const char *s)
{
    return memchr(s, '\0', TRK_NAME_MAX) != NULL;
}

static int prv_poly_ok(const trk_plan_t *p, const trk_poly_t *g, int allow_empty)
{
    if (g->count == 0 && allow_empty)
        return 1;
    return g->count >= 3 && g->first <= p->n_verts && g->count <= p->n_verts - g->first &&
           g->floor < p->n_floors;
}

static int prv_pos(float v)
{
    return v > 0.0f && v < 1e6f;
}

trk_status_t trk_plan_check(const trk_plan_t *p, const char **what)
{
    uint32_t i, j;
    const char *w = NULL;
    trk_status_t st = TRK_E_FORMAT;

    if (!p)
        return TRK_E_ARG;
#define FAIL(msg)                                                                                            \
    do {                                                                                                     \
        w = (msg);                                                                                           \
        goto out;                                                                                            \
    } while (0)
    if (p->n_floors < 1 || !p->floors)
        FAIL("no floor");
    if (p->n_floors > TRK_MAX_FLOORS || p->n_aps > TRK_MAX_APS || p->n_rooms > TRK_MAX_ROOMS) {
        st = TRK_E_RANGE;
        FAIL("more floors, APs or rooms than trk/opt.h allows");
    }
    if (p->n_materials > 0xFFFFu || p->n_apsets > 0xFFFFu) {
        st = TRK_E_RANGE;
        FAIL("too many materials or AP sets");
    }
    if ((p->n_verts && !p->verts) || (p->n_walls && !p->walls) || (p->n_doors && !p->doors) ||
        (p->n_rooms && !p->rooms) || (p->n_obstacles && !p->obstacles) || (p->n_aps && !p->aps) ||
        (p->n_apsets && !p->apsets) || (p->n_apset_members && !p->apset_members) ||
        (p->n_materials && !p->materials)) {
        st = TRK_E_ARG;
        FAIL("NULL array with a non-zero count");
    }
    if (!prv_pos(p->grid.cell_m) || !prv_pos(p->grid.vmax_mps) || !prv_pos(p->grid.dt_s))
        FAIL("grid settings must be positive");
    if (!prv_pos(p->radio.freq_mhz) || !prv_pos(p->radio.d0_m) || !prv_pos(p->radio.d_br_m) ||
        !prv_pos(p->radio.tgn_bp_m) || !prv_pos(p->radio.d_min_m) || p->radio.gamma <= 0.0f ||
        p->radio.survey_idw_power < 0.0f || p->radio.survey_idw_radius_m <= 0.0f)
        FAIL("radio settings out of range");
    if (p->radio.model > TRK_RADIO_SURVEY)
        FAIL("unknown radio model");
    for (i = 0; i < p->n_floors; i++) {
        if (!prv_name_ok(p->floors[i].name) || !prv_poly_ok(p, &p->floors[i].outline, 1))
            FAIL("bad floor outline");
    }
    for (i = 0; i < p->n_materials; i++) {
        if (!prv_name_ok(p->materials[i].name) || !(p->materials[i].loss_db >= 0.0f))
            FAIL("bad material");
    }
    for (i = 0; i < p->n_walls; i++) {
        if (p->walls[i].material >= p->n_materials || p->walls[i].floor >= p->n_floors)
            FAIL("wall material or floor out of range");
    }
    for (i = 0; i < p->n_doors; i++) {
        if (p->doors[i].material >= p->n_materials || p->doors[i].floor >= p->n_floors)
            FAIL("door material or floor out of range");
    }
    for (i = 0; i < p->n_rooms; i++) {
        if (!prv_name_ok(p->rooms[i].name) || !prv_poly_ok(p, &p->rooms[i].poly, 0))
            FAIL("bad room polygon");
    }
    for (i = 0; i < p->n_obstacles; i++) {
        if (!prv_poly_ok(p, &p->obstacles[i], 0))
            FAIL("bad obstacle polygon");
    }
    for (i = 0; i < p->n_aps; i++) {
        if (p->aps[i].floor >= p->n_floors)
            FAIL("AP floor out of range");
        for (j = 0; j < i; j++) {
            if (p->aps[j].id == p->aps[i].id)
                FAIL("duplicate AP id");
        }
    }
    for (i = 0; i < p->n_apsets; i++) {
        if (!prv_name_ok(p->apsets[i].name) || p->apsets[i].first > p->n_apset_members ||
            p->apsets[i].count > p->n_apset_members - p->apsets[i].first)
            FAIL("bad AP set");
    }
    for (i = 0; i < p->n_apset_members; i++) {
        if (p->apset_members[i] >= p->n_aps)
            FAIL("AP set member out of range");
    }
    if (p->occ) {
        const trk_occmap_t *o = p->occ;
        if (!o->walkable || o->width == 0 || o->height == 0 || !prv_pos(o->resolution_m) ||
            o->floor >= p->n_floors)
            FAIL("bad occupancy map");
    }
    if (p->radio.model == TRK_RADIO_SURVEY) {
        if (!p->survey || p->survey->n_points == 0 || !p->survey->pts || !p->survey->rss ||
            !p->survey->floors)
            FAIL("survey model without survey points");
    }
    if (p->survey && p->survey->n_points) {
        for (i = 0; i < p->survey->n_points; i++) {
            if (p->survey->floors[i] >= p->n_floors)
                FAIL("survey point floor out of range");
        }
    }
    if (p->n_connectors > TRK_MAX_CONNECTORS) {
        st = TRK_E_RANGE;
        FAIL("more connectors than trk/opt.h allows");
    }
    if (p->n_connectors && !p->connectors) {
        st = TRK_E_ARG;
        FAIL("NULL array with a non-zero count");
    }
    for (i = 0; i < p->n_connectors; i++) {
        const trk_connector_t *c = &p->connectors[i];
        if (!prv_name_ok(c->name) || c->floor_a >= p->n_floors || c->floor_b >= p->n_floors ||
            c->floor_a == c->floor_b || c->kind > TRK_CONNECTOR_LIFT || !prv_pos(c->travel_s) ||
            !(c->a.x == c->a.x && c->a.y == c->a.y && c->b.x == c->b.x && c->b.y == c->b.y))
            FAIL("bad connector (floors must differ and exist, travel time > 0)");
        if (c->travel_s / p->grid.dt_s > (float)(TRK_MAX_TRANSIT + 1)) {
            st = TRK_E_RANGE;
            FAIL("connector travel time longer than TRK_MAX_TRANSIT + 1 updates");
        }
        for (j = 0; j < i; j++) {
            if (strncmp(p->connectors[j].name, c->name, TRK_NAME_MAX) == 0)
                FAIL("duplicate connector name");
        }
    }
    for (i = 1; p->slab_loss_db && i < p->n_floors; i++) {
        if (!(p->slab_loss_db[i] >= 0.0f && p->slab_loss_db[i] < 1000.0f))
            FAIL("floor slab loss out of range");
    }
    if (p->n_rooms == 0 && !p->occ && p->floors[0].outline.count == 0)
        FAIL("no walkable area: no rooms, no outline, no occupancy map");
#undef FAIL
    st = TRK_OK;
out:
    if (what)
        *what = w ? w : "ok";
    return st;
}
