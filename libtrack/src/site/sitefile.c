/* Compiled site file: serialisation and zero-copy loading (format: docs/site-format.md). */
#include <stddef.h>
#include <string.h>
#include "trk/sitefile.h"
#include "../le.h"

/* The zero-copy contract: these records have one layout on every supported ABI. */
#define TRK_STATIC_ASSERT(name, cond) typedef char trk_sa_##name[(cond) ? 1 : -1]
TRK_STATIC_ASSERT(pt, sizeof(trk_pt_t) == 8);
TRK_STATIC_ASSERT(cell, sizeof(trk_cell_t) == 12);
TRK_STATIC_ASSERT(ap, sizeof(trk_ap_t) == 24 && offsetof(trk_ap_t, floor) == 20);
TRK_STATIC_ASSERT(room, sizeof(trk_room_t) == TRK_NAME_MAX + 1);
TRK_STATIC_ASSERT(poly, sizeof(trk_poly_t) == 12);
TRK_STATIC_ASSERT(floor, sizeof(trk_floor_t) == TRK_NAME_MAX + 36);
TRK_STATIC_ASSERT(wall, sizeof(trk_wall_t) == 20);
TRK_STATIC_ASSERT(door, sizeof(trk_door_t) == 20);
TRK_STATIC_ASSERT(proom, sizeof(trk_plan_room_t) == TRK_NAME_MAX + 12);
TRK_STATIC_ASSERT(mat, sizeof(trk_material_t) == TRK_NAME_MAX + 4);
TRK_STATIC_ASSERT(apset, sizeof(trk_apset_t) == TRK_NAME_MAX + 8);
TRK_STATIC_ASSERT(fit, sizeof(trk_ap_fit_t) == 16);
TRK_STATIC_ASSERT(dpl, sizeof(trk_dp_label_t) == 16);
TRK_STATIC_ASSERT(flt, sizeof(float) == 4);
TRK_STATIC_ASSERT(conn, sizeof(trk_connector_t) == TRK_NAME_MAX + 40 &&
                            offsetof(trk_connector_t, floor_a) == TRK_NAME_MAX + 36);

enum {
    SEC_META = 1,
    SEC_FLOORS,
    SEC_GRID_MAP,
    SEC_CELLS,
    SEC_ROOMS,
    SEC_APS,
    SEC_RSS,
    SEC_REACH_OFF,
    SEC_REACH_IDX,
    SEC_VERTS,
    SEC_MATERIALS,
    SEC_WALLS,
    SEC_DOORS,
    SEC_ROOM_POLYS,
    SEC_OBSTACLES,
    SEC_APSETS,
    SEC_APSET_MEMBERS,
    SEC_AP_FIT,
    SEC_SURVEY_PTS,
    SEC_SURVEY_FLOORS,
    SEC_SURVEY_RESID,
    SEC_DP_LABELS,
    /* minor version 2: floors joined by connectors, per-floor slab losses */
    SEC_SLABS,
    SEC_CONNECTORS,
    SEC_COUNT = SEC_CONNECTORS
};

/* The minor version a site needs: 2 with connectors or slab losses (sections older readers
 * skip: they would load the floors unconnected), 0 otherwise, so single-floor files stay
 * byte for byte what they were. */
static unsigned char prv_minor(const trk_site_t *s)
{
    return (s->plan->n_connectors || s->plan->slab_loss_db) ? 2u : 0u;
}

#define META_WORDS 32u /* 128-byte META record of u32/f32 words */
#define ENTRY_SIZE 24u

static const unsigned char k_magic[8] = {'T', 'R', 'K', 'S', 'I', 'T', 'E', 0};

static const uint32_t k_crc_nibble[16] = {
    0x00000000u, 0x1DB71064u, 0x3B6E20C8u, 0x26D930ACu, 0x76DC4190u, 0x6B6B51F4u, 0x4DB26158u, 0x5005713Cu,
    0xEDB88320u, 0xF00F9344u, 0xD6D6A3E8u, 0xCB61B38Cu, 0x9B64C2B0u, 0x86D3D2D4u, 0xA00AE278u, 0xBDBDF21Cu,
};

uint32_t trk_crc32(uint32_t crc, const void *data, size_t n)
{
    const unsigned char *p = (const unsigned char *)data;
    crc = ~crc;
    while (n--) {
        crc ^= *p++;
        crc = (crc >> 4) ^ k_crc_nibble[crc & 15u];
        crc = (crc >> 4) ^ k_crc_nibble[crc & 15u];
    }
    return ~crc;
}

static int prv_host_is_le(void)
{
    const uint32_t one = 1;
    return *(const unsigned char *)&one == 1;
}

typedef struct sec {
    uint32_t id, elem;
    const void *data;
    uint64_t count;
} sec_t;

static uint32_t prv_collect(const trk_site_t *s, sec_t *v)
{
    const trk_plan_t *p = s->plan;
    const trk_radio_aux_t *ax = s->aux;
    uint32_t n = 0, np = (ax && ax->survey) ? ax->survey->n_points : 0;
#define ADD(i, e, d, c)                                                                                      \
    do {                                                                                                     \
        v[n].id = (i);                                                                                       \
        v[n].elem = (e);                                                                                     \
        v[n].data = (d);                                                                                     \
        v[n].count = (c);                                                                                    \
        n++;                                                                                                 \
    } while (0)
    ADD(SEC_META, META_WORDS * 4u, NULL, 1);
    ADD(SEC_FLOORS, sizeof(trk_floor_t), s->floors, s->n_floors);
    ADD(SEC_GRID_MAP, 4, s->grid_map, s->grid_map_len);
    ADD(SEC_CELLS, sizeof(trk_cell_t), s->cells, s->n_cells);
    ADD(SEC_ROOMS, sizeof(trk_room_t), s->rooms, s->n_rooms);
    ADD(SEC_APS, sizeof(trk_ap_t), s->aps, s->n_aps);
    ADD(SEC_RSS, 2, s->rss, (uint64_t)s->n_cells * s->n_aps);
    ADD(SEC_REACH_OFF, 4, s->reach_off, (uint64_t)s->n_cells + 1);
    ADD(SEC_REACH_IDX, 4, s->reach_idx, s->n_reach);
    ADD(SEC_VERTS, sizeof(trk_pt_t), p->verts, p->n_verts);
    ADD(SEC_MATERIALS, sizeof(trk_material_t), p->materials, p->n_materials);
    ADD(SEC_WALLS, sizeof(trk_wall_t), p->walls, p->n_walls);
    ADD(SEC_DOORS, sizeof(trk_door_t), p->doors, p->n_doors);
    ADD(SEC_ROOM_POLYS, sizeof(trk_plan_room_t), p->rooms, p->n_rooms);
    ADD(SEC_OBSTACLES, sizeof(trk_poly_t), p->obstacles, p->n_obstacles);
    ADD(SEC_APSETS, sizeof(trk_apset_t), p->apsets, p->n_apsets);
    ADD(SEC_APSET_MEMBERS, 2, p->apset_members, p->n_apset_members);
    ADD(SEC_AP_FIT, sizeof(trk_ap_fit_t), ax ? ax->fit : NULL, (ax && ax->fit) ? s->n_aps : 0);
    ADD(SEC_SURVEY_PTS, sizeof(trk_pt_t), np ? ax->survey->pts : NULL, np);
    ADD(SEC_SURVEY_FLOORS, 1, np ? ax->survey->floors : NULL, np);
    ADD(SEC_SURVEY_RESID, 4, np ? ax->resid : NULL, (uint64_t)np * s->n_aps);
    ADD(SEC_DP_LABELS, sizeof(trk_dp_label_t), ax ? ax->dp_labels : NULL,
        (ax && ax->dp_labels) ? (uint64_t)s->n_aps * ax->n_dp_nodes * TRK_DP_LAMBDAS : 0);
    if (p->slab_loss_db)
        ADD(SEC_SLABS, 4, p->slab_loss_db, s->n_floors);
    if (p->n_connectors)
        ADD(SEC_CONNECTORS, sizeof(trk_connector_t), p->connectors, p->n_connectors);
#undef ADD
    return n;
}

static uint64_t prv_layout(const sec_t *v, uint32_t n, uint64_t *offs)
{
    uint64_t at = TRK_SITEFILE_HEADER_SIZE + (uint64_t)n * ENTRY_SIZE;
    uint32_t i;
    for (i = 0; i < n; i++) {
        at = (at + 7u) & ~(uint64_t)7u;
        offs[i] = at;
        at += (uint64_t)v[i].elem * v[i].count;
    }
    return (at + 7u) & ~(uint64_t)7u;
}

trk_status_t trk_sitefile_size(const trk_site_t *site, size_t *bytes)
{
    sec_t v[SEC_COUNT];
    uint64_t offs[SEC_COUNT], total;
    if (!site || !bytes || !site->plan)
        return TRK_E_ARG;
    total = prv_layout(v, prv_collect(site, v), offs);
    if (total > 0xFFFFFFFFu || total > SIZE_MAX)
        return TRK_E_RANGE;
    *bytes = (size_t)total;
    return TRK_OK;
}

static void prv_encode_meta(const trk_site_t *s, unsigned char *m)
{
    const trk_plan_t *p = s->plan;
    const trk_radio_params_t *r = &p->radio;
    const trk_radio_aux_t *ax = s->aux;
    uint32_t w[META_WORDS];
    memset(w, 0, sizeof w);
    w[0] = s->n_cells;
    w[1] = s->n_aps;
    w[2] = s->n_rooms;
    w[3] = s->n_floors;
    w[4] = trk_le_f2u(s->cell_size_m);
    w[5] = trk_le_f2u(s->step_m);
    w[6] = trk_le_f2u(s->dt_s);
    w[7] = s->n_reach;
    w[8] = s->grid_map_len;
    w[9] = ax ? ax->n_dp_nodes : 0;
    w[10] = TRK_DP_LAMBDAS;
    w[11] = (ax && ax->survey) ? ax->survey->n_points : 0;
    w[12] = trk_le_f2u(p->grid.cell_m);
    w[13] = trk_le_f2u(p->grid.vmax_mps);
    w[14] = trk_le_f2u(p->grid.dt_s);
    w[15] = r->model;
    w[16] = trk_le_f2u(r->freq_mhz);
    w[17] = trk_le_f2u(r->tx_dbm);
    w[18] = trk_le_f2u(r->pl0_db);
    w[19] = trk_le_f2u(r->d0_m);
    w[20] = trk_le_f2u(r->gamma);
    w[21] = trk_le_f2u(r->n1);
    w[22] = trk_le_f2u(r->n2);
    w[23] = trk_le_f2u(r->d_br_m);
    w[24] = trk_le_f2u(r->tgn_bp_m);
    w[25] = trk_le_f2u(r->interaction_db_per_90);
    w[26] = trk_le_f2u(r->floor_loss_db);
    w[27] = trk_le_f2u(r->rx_height_m);
    w[28] = trk_le_f2u(r->d_min_m);
    w[29] = trk_le_f2u(r->none_below_dbm);
    w[30] = trk_le_f2u(r->survey_idw_power);
    w[31] = trk_le_f2u(r->survey_idw_radius_m);
    {
        uint32_t i;
        for (i = 0; i < META_WORDS; i++)
            trk_le_put32(m + 4 * i, w[i]);
    }
}

/* Zero bytes that the C structs leave undefined, so equal sites give equal files. */
static void prv_scrub_name(unsigned char *name)
{
    unsigned char *z = (unsigned char *)memchr(name, 0, TRK_NAME_MAX);
    if (z)
        memset(z, 0, (size_t)(name + TRK_NAME_MAX - z));
    else
        name[TRK_NAME_MAX - 1] = 0;
}

static void prv_scrub_poly(unsigned char *g)
{
    memset(g + 9, 0, 3);
}

static void prv_scrub(uint32_t id, unsigned char *d, uint64_t count)
{
    uint64_t i;
    for (i = 0; i < count; i++) {
        switch (id) {
        case SEC_FLOORS:
            prv_scrub_name(d + i * sizeof(trk_floor_t));
            prv_scrub_poly(d + i * sizeof(trk_floor_t) + offsetof(trk_floor_t, outline));
            break;
        case SEC_ROOMS: prv_scrub_name(d + i * sizeof(trk_room_t)); break;
        case SEC_APS: memset(d + i * sizeof(trk_ap_t) + 21, 0, 3); break;
        case SEC_MATERIALS: prv_scrub_name(d + i * sizeof(trk_material_t)); break;
        case SEC_ROOM_POLYS:
            prv_scrub_name(d + i * sizeof(trk_plan_room_t));
            prv_scrub_poly(d + i * sizeof(trk_plan_room_t) + offsetof(trk_plan_room_t, poly));
            break;
        case SEC_OBSTACLES: prv_scrub_poly(d + i * sizeof(trk_poly_t)); break;
        case SEC_APSETS: prv_scrub_name(d + i * sizeof(trk_apset_t)); break;
        case SEC_CONNECTORS:
            prv_scrub_name(d + i * sizeof(trk_connector_t));
            d[i * sizeof(trk_connector_t) + offsetof(trk_connector_t, pad)] = 0;
            break;
        default: return;
        }
    }
}

trk_status_t trk_sitefile_write(const trk_site_t *site, void *buf, size_t len, size_t *written)
{
    sec_t v[SEC_COUNT];
    uint64_t offs[SEC_COUNT], total;
    unsigned char *b = (unsigned char *)buf;
    uint32_t n, i;

    if (!site || !buf || !site->plan)
        return TRK_E_ARG;
    if (!prv_host_is_le())
        return TRK_E_UNSUPPORTED;
    n = prv_collect(site, v);
    total = prv_layout(v, n, offs);
    if (total > len)
        return TRK_E_NOMEM;
    memset(b, 0, (size_t)total);
    memcpy(b, k_magic, 8);
    b[8] = (unsigned char)TRK_SITEFILE_VERSION_MAJOR;
    b[10] = prv_minor(site);
    trk_le_put64(b + 16, total);
    trk_le_put32(b + 24, TRK_SITEFILE_HEADER_SIZE);
    trk_le_put32(b + 28, n);
    trk_le_put32(b + 32, TRK_SITEFILE_HEADER_SIZE);
    for (i = 0; i < n; i++) {
        unsigned char *e = b + TRK_SITEFILE_HEADER_SIZE + i * ENTRY_SIZE;
        size_t bytes = (size_t)(v[i].elem * v[i].count);
        trk_le_put32(e, v[i].id);
        trk_le_put32(e + 4, v[i].elem);
        trk_le_put64(e + 8, offs[i]);
        trk_le_put64(e + 16, v[i].count);
        if (v[i].id == SEC_META) {
            prv_encode_meta(site, b + offs[i]);
        } else if (bytes) {
            memcpy(b + offs[i], v[i].data, bytes);
            prv_scrub(v[i].id, b + offs[i], v[i].count);
        }
    }
    trk_le_put32(b + 12, trk_crc32(0, b + 16, (size_t)total - 16));
    if (written)
        *written = (size_t)total;
    return TRK_OK;
}

static const size_t k_elem[SEC_COUNT + 1] = {
    0,
    META_WORDS * 4u,
    sizeof(trk_floor_t),
    4,
    sizeof(trk_cell_t),
    sizeof(trk_room_t),
    sizeof(trk_ap_t),
    2,
    4,
    4,
    sizeof(trk_pt_t),
    sizeof(trk_material_t),
    sizeof(trk_wall_t),
    sizeof(trk_door_t),
    sizeof(trk_plan_room_t),
    sizeof(trk_poly_t),
    sizeof(trk_apset_t),
    2,
    sizeof(trk_ap_fit_t),
    sizeof(trk_pt_t),
    1,
    4,
    sizeof(trk_dp_label_t),
    4,
    sizeof(trk_connector_t),
};

static int prv_poly_in(const trk_plan_t *p, const trk_poly_t *g, int allow_empty)
{
    if (g->count == 0)
        return allow_empty;
    return g->count >= 3 && g->first <= p->n_verts && g->count <= p->n_verts - g->first &&
           g->floor < p->n_floors;
}

/* Names are read as C strings (printed, compared): one without a terminator inside its
 * array would run into the next record or past the buffer. */
static int prv_named(const char *name)
{
    return memchr(name, 0, TRK_NAME_MAX) != NULL;
}

/* The CRC only catches accidents: check every index so a crafted file cannot make the
 * tracker or the point model read out of bounds. */
static int prv_validate(const trk_site_store_t *st)
{
    const trk_site_t *s = &st->site;
    const trk_plan_t *p = &st->plan;
    uint64_t map_total = 0;
    uint32_t i;

    for (i = 0; i < s->n_floors; i++) {
        const trk_floor_t *f = &s->floors[i];
        if (f->map_first != map_total || !prv_poly_in(p, &f->outline, 1) || !prv_named(f->name))
            return 0;
        map_total += (uint64_t)f->nx * f->ny;
    }
    if (map_total != s->grid_map_len)
        return 0;
    for (i = 0; i < s->grid_map_len; i++)
        if (s->grid_map[i] != TRK_CELL_NONE && s->grid_map[i] >= s->n_cells)
            return 0;
    for (i = 0; i < s->n_cells; i++) {
        const trk_cell_t *c = &s->cells[i];
        if (c->floor >= s->n_floors || (c->room != TRK_ROOM_NONE && c->room >= s->n_rooms) ||
            s->reach_off[i + 1] < s->reach_off[i])
            return 0;
    }
    for (i = 0; i < s->n_reach; i++)
        if (s->reach_idx[i] >= s->n_cells)
            return 0;
    for (i = 0; i < s->n_aps; i++)
        if (s->aps[i].floor >= s->n_floors)
            return 0;
    for (i = 0; i < s->n_rooms; i++)
        if (s->rooms[i].floor >= s->n_floors || !prv_poly_in(p, &p->rooms[i].poly, 0) ||
            !prv_named(s->rooms[i].name) || !prv_named(p->rooms[i].name))
            return 0;
    for (i = 0; i < p->n_walls; i++)
        if (p->walls[i].material >= p->n_materials || p->walls[i].floor >= p->n_floors)
            return 0;
    for (i = 0; i < p->n_doors; i++)
        if (p->doors[i].material >= p->n_materials || p->doors[i].floor >= p->n_floors)
            return 0;
    for (i = 0; i < p->n_obstacles; i++)
        if (!prv_poly_in(p, &p->obstacles[i], 0))
            return 0;
    for (i = 0; i < p->n_materials; i++)
        if (!prv_named(p->materials[i].name))
            return 0;
    for (i = 0; i < p->n_apsets; i++)
        if (!prv_named(p->apsets[i].name) || p->apsets[i].first > p->n_apset_members ||
            p->apsets[i].count > p->n_apset_members - p->apsets[i].first)
            return 0;
    for (i = 0; i < p->n_apset_members; i++)
        if (p->apset_members[i] >= s->n_aps)
            return 0;
    if (st->aux.survey)
        for (i = 0; i < st->survey.n_points; i++)
            if (st->survey.floors[i] >= s->n_floors)
                return 0;
    if (p->radio.model > TRK_RADIO_SURVEY || !(s->cell_size_m > 0.0f))
        return 0;
    for (i = 0; i < p->n_connectors; i++) {
        const trk_connector_t *c = &p->connectors[i];
        if (!prv_named(c->name) || c->floor_a >= s->n_floors || c->floor_b >= s->n_floors ||
            c->cell_a >= s->n_cells || c->cell_b >= s->n_cells || c->first_cell > s->n_cells ||
            c->n_cells > s->n_cells - c->first_cell)
            return 0;
    }
    return 1;
}

trk_status_t trk_sitefile_load(const void *buf, size_t len, trk_site_store_t *store)
{
    const unsigned char *b = (const unsigned char *)buf;
    const void *ptr[SEC_COUNT + 1];
    uint64_t cnt[SEC_COUNT + 1], total;
    uint32_t n, i, w[META_WORDS];
    trk_site_t *s;
    trk_plan_t *p;
    trk_radio_params_t *r;

    if (!buf || !store || ((uintptr_t)buf & 7u))
        return TRK_E_ARG;
    if (!prv_host_is_le())
        return TRK_E_UNSUPPORTED;
    if (len < 8 || memcmp(b, k_magic, 8) != 0)
        return len < 8 ? TRK_E_NOMEM : TRK_E_FORMAT;
    if (len < TRK_SITEFILE_HEADER_SIZE)
        return TRK_E_NOMEM;
    if (b[8] != TRK_SITEFILE_VERSION_MAJOR || b[9] != 0)
        return TRK_E_VERSION;
    total = trk_le_get64(b + 16);
    if (total > len)
        return TRK_E_NOMEM;
    if (total < TRK_SITEFILE_HEADER_SIZE)
        return TRK_E_FORMAT;
    if (trk_le_get32(b + 12) != trk_crc32(0, b + 16, (size_t)total - 16))
        return TRK_E_CHECKSUM;
    n = trk_le_get32(b + 28);
    if (trk_le_get32(b + 24) != TRK_SITEFILE_HEADER_SIZE ||
        trk_le_get32(b + 32) != TRK_SITEFILE_HEADER_SIZE ||
        (uint64_t)n * ENTRY_SIZE > total - TRK_SITEFILE_HEADER_SIZE)
        return TRK_E_FORMAT;
    memset(ptr, 0, sizeof ptr);
    memset(cnt, 0, sizeof cnt);
    for (i = 0; i < n; i++) {
        const unsigned char *e = b + TRK_SITEFILE_HEADER_SIZE + (size_t)i * ENTRY_SIZE;
        uint32_t id = trk_le_get32(e), elem = trk_le_get32(e + 4);
        uint64_t off = trk_le_get64(e + 8), count = trk_le_get64(e + 16);
        /* Unknown sections of a newer minor version are skipped. */
        if (id == 0 || id > SEC_COUNT)
            continue;
        if (elem != k_elem[id] || (off & 7u) || off > total || (elem && count > (total - off) / elem))
            return TRK_E_FORMAT;
        ptr[id] = b + off;
        cnt[id] = count;
    }
    if (!ptr[SEC_META] || cnt[SEC_META] != 1)
        return TRK_E_FORMAT;
    for (i = 0; i < META_WORDS; i++)
        w[i] = trk_le_get32((const unsigned char *)ptr[SEC_META] + 4 * i);
    if (cnt[SEC_FLOORS] != w[3] || w[3] < 1 || cnt[SEC_CELLS] != w[0] || cnt[SEC_APS] != w[1] ||
        cnt[SEC_ROOMS] != w[2] || cnt[SEC_RSS] != (uint64_t)w[0] * w[1] ||
        cnt[SEC_REACH_OFF] != (uint64_t)w[0] + 1 || cnt[SEC_REACH_IDX] != w[7] || cnt[SEC_GRID_MAP] != w[8] ||
        w[10] != TRK_DP_LAMBDAS || cnt[SEC_ROOM_POLYS] != w[2] || w[1] > TRK_MAX_APS ||
        w[2] > TRK_MAX_ROOMS || w[3] > TRK_MAX_FLOORS || cnt[SEC_SURVEY_PTS] != w[11] ||
        cnt[SEC_SURVEY_FLOORS] != w[11] || cnt[SEC_SURVEY_RESID] != (uint64_t)w[11] * w[1] ||
        (cnt[SEC_DP_LABELS] && cnt[SEC_DP_LABELS] != (uint64_t)w[1] * w[9] * TRK_DP_LAMBDAS) ||
        (cnt[SEC_AP_FIT] && cnt[SEC_AP_FIT] != w[1]) || w[9] > cnt[SEC_DOORS])
        return TRK_E_FORMAT;
    {
        const uint32_t *off = (const uint32_t *)ptr[SEC_REACH_OFF];
        if (off[0] != 0 || off[w[0]] != w[7])
            return TRK_E_FORMAT;
    }
    memset(store, 0, sizeof *store);
    s = &store->site;
    p = &store->plan;
    r = &p->radio;
    s->n_cells = w[0];
    s->n_aps = (uint16_t)w[1];
    s->n_rooms = (uint16_t)w[2];
    s->n_floors = (uint8_t)w[3];
    s->cell_size_m = trk_le_u2f(w[4]);
    s->step_m = trk_le_u2f(w[5]);
    s->dt_s = trk_le_u2f(w[6]);
    s->n_reach = w[7];
    s->grid_map_len = w[8];
    s->cells = (const trk_cell_t *)ptr[SEC_CELLS];
    s->aps = (const trk_ap_t *)ptr[SEC_APS];
    s->rooms = (const trk_room_t *)ptr[SEC_ROOMS];
    s->rss = (const int16_t *)ptr[SEC_RSS];
    s->reach_off = (const uint32_t *)ptr[SEC_REACH_OFF];
    s->reach_idx = (const uint32_t *)ptr[SEC_REACH_IDX];
    s->floors = (const trk_floor_t *)ptr[SEC_FLOORS];
    s->grid_map = (const uint32_t *)ptr[SEC_GRID_MAP];
    s->plan = p;
    s->aux = &store->aux;
    p->floors = s->floors;
    p->n_floors = w[3];
#define GEOM(field, nfield, sec, type)                                                                       \
    do {                                                                                                     \
        p->field = (const type *)ptr[sec];                                                                   \
        p->nfield = (uint32_t)cnt[sec];                                                                      \
    } while (0)
    GEOM(verts, n_verts, SEC_VERTS, trk_pt_t);
    GEOM(materials, n_materials, SEC_MATERIALS, trk_material_t);
    GEOM(walls, n_walls, SEC_WALLS, trk_wall_t);
    GEOM(doors, n_doors, SEC_DOORS, trk_door_t);
    GEOM(rooms, n_rooms, SEC_ROOM_POLYS, trk_plan_room_t);
    GEOM(obstacles, n_obstacles, SEC_OBSTACLES, trk_poly_t);
    GEOM(apsets, n_apsets, SEC_APSETS, trk_apset_t);
    GEOM(apset_members, n_apset_members, SEC_APSET_MEMBERS, uint16_t);
#undef GEOM
    p->aps = s->aps;
    p->n_aps = w[1];
    p->grid.cell_m = trk_le_u2f(w[12]);
    p->grid.vmax_mps = trk_le_u2f(w[13]);
    p->grid.dt_s = trk_le_u2f(w[14]);
    r->model = w[15];
    r->freq_mhz = trk_le_u2f(w[16]);
    r->tx_dbm = trk_le_u2f(w[17]);
    r->pl0_db = trk_le_u2f(w[18]);
    r->d0_m = trk_le_u2f(w[19]);
    r->gamma = trk_le_u2f(w[20]);
    r->n1 = trk_le_u2f(w[21]);
    r->n2 = trk_le_u2f(w[22]);
    r->d_br_m = trk_le_u2f(w[23]);
    r->tgn_bp_m = trk_le_u2f(w[24]);
    r->interaction_db_per_90 = trk_le_u2f(w[25]);
    r->floor_loss_db = trk_le_u2f(w[26]);
    r->rx_height_m = trk_le_u2f(w[27]);
    r->d_min_m = trk_le_u2f(w[28]);
    r->none_below_dbm = trk_le_u2f(w[29]);
    r->survey_idw_power = trk_le_u2f(w[30]);
    r->survey_idw_radius_m = trk_le_u2f(w[31]);
    if (r->model == TRK_RADIO_SURVEY && !cnt[SEC_AP_FIT])
        return TRK_E_FORMAT;
    if (cnt[SEC_AP_FIT])
        store->aux.fit = (const trk_ap_fit_t *)ptr[SEC_AP_FIT];
    if (w[11]) {
        store->survey.n_points = w[11];
        store->survey.pts = (const trk_pt_t *)ptr[SEC_SURVEY_PTS];
        store->survey.floors = (const uint8_t *)ptr[SEC_SURVEY_FLOORS];
        store->aux.survey = &store->survey;
        store->aux.resid = (const float *)ptr[SEC_SURVEY_RESID];
    }
    if (cnt[SEC_DP_LABELS]) {
        store->aux.n_dp_nodes = w[9];
        store->aux.dp_labels = (const trk_dp_label_t *)ptr[SEC_DP_LABELS];
    }
    if (cnt[SEC_SLABS] && cnt[SEC_SLABS] != w[3])
        return TRK_E_FORMAT;
    p->slab_loss_db = cnt[SEC_SLABS] ? (const float *)ptr[SEC_SLABS] : NULL;
    if (cnt[SEC_CONNECTORS] > TRK_MAX_CONNECTORS)
        return TRK_E_FORMAT;
    p->connectors = cnt[SEC_CONNECTORS] ? (const trk_connector_t *)ptr[SEC_CONNECTORS] : NULL;
    p->n_connectors = (uint32_t)cnt[SEC_CONNECTORS];
    if (!prv_validate(store)) {
        memset(store, 0, sizeof *store);
        return TRK_E_FORMAT;
    }
    return TRK_OK;
}
