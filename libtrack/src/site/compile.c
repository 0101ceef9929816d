/* Site compiler: orchestrates grid, reachability and radio map in the caller workspace. */
#include <math.h>
#include <string.h>
#include "site_int.h"
#include "grid_int.h"
#include "reach_int.h"
#include "connect_int.h"

void *trk_arena_take(trk_arena_t *a, size_t bytes)
{
    size_t need = (bytes + 7u) & ~(size_t)7u;
    void *p;
    if (need < bytes || need > a->len - a->used)
        return NULL;
    p = a->base + a->used;
    a->used += need;
    return p;
}

int trk_size_add(size_t *total, size_t count, size_t elem)
{
    size_t b;
    if (elem && count > (SIZE_MAX - 8) / elem)
        return 0;
    b = (count * elem + 7u) & ~(size_t)7u;
    if (b > SIZE_MAX - *total)
        return 0;
    *total += b;
    return 1;
}

typedef struct sizes {
    uint32_t map_len, n_grid, n_cells;
    uint64_t reach_cap;
    size_t result, temp;
} sizes_t;

static trk_status_t prv_compute_sizes(const trk_plan_t *p, trk_floor_t *fl_tmp, sizes_t *z)
{
    trk_status_t st;
    size_t r = 0, t1 = 0, t2 = 0, t3 = 0, np;
    int ok = 1;
    float step = p->grid.vmax_mps * p->grid.dt_s;
    uint32_t nd = p->n_doors;

    st = trk__grid_layout(p, fl_tmp, &z->map_len);
    if (st != TRK_OK)
        return st;
    st = trk__grid_cells(p, fl_tmp, NULL, NULL, &z->n_grid);
    if (st != TRK_OK)
        return st;
    if (z->n_grid == 0)
        return TRK_E_EMPTY;
    {
        /* Transit cells follow the grid cells: a chain of 3 entries each, and one more
         * entry in each end cell's row. */
        uint32_t nt = trk__connectors_cells(p);
        z->n_cells = z->n_grid + nt;
        z->reach_cap = (uint64_t)z->n_grid * trk__reach_bound(step, p->grid.cell_m) + 3u * (uint64_t)nt +
                       2u * (uint64_t)p->n_connectors;
    }
    if (z->reach_cap > 0xFFFFFFFFu || z->reach_cap > SIZE_MAX / 4)
        return TRK_E_RANGE;
    np = p->survey ? p->survey->n_points : 0;
    ok &= trk_size_add(&r, p->n_floors, sizeof(trk_floor_t));
    ok &= trk_size_add(&r, z->map_len, sizeof(uint32_t));
    ok &= trk_size_add(&r, z->n_cells, sizeof(trk_cell_t));
    ok &= trk_size_add(&r, p->n_rooms, sizeof(trk_room_t));
    ok &= trk_size_add(&r, p->n_connectors, sizeof(trk_connector_t));
    ok &= trk_size_add(&r, (size_t)z->n_cells * p->n_aps, sizeof(int16_t));
    ok &= trk_size_add(&r, (size_t)z->n_cells + 1, sizeof(uint32_t));
    ok &= trk_size_add(&r, (size_t)z->reach_cap, sizeof(uint32_t));
    if (p->radio.model == TRK_RADIO_SURVEY) {
        ok &= trk_size_add(&r, p->n_aps, sizeof(trk_ap_fit_t));
        ok &= trk_size_add(&r, np * p->n_aps, sizeof(float));
    }
    if (p->radio.model == TRK_RADIO_DOMINANT_PATH) {
        ok &= trk_size_add(&r, (size_t)p->n_aps * nd * TRK_DP_LAMBDAS, sizeof(trk_dp_label_t));
        t2 = trk__dp_ws_bytes(p);
        ok &= trk_size_add(&t3, nd, sizeof(float));
    }
    t1 = trk__reach_temp_bytes(z->n_cells, step, p->grid.cell_m);
    if (!ok)
        return TRK_E_RANGE;
    z->result = r;
    z->temp = t1 > t2 ? t1 : t2;
    if (t3 > z->temp)
        z->temp = t3;
    if (z->temp > SIZE_MAX - z->result)
        return TRK_E_RANGE;
    return TRK_OK;
}

trk_status_t trk_site_compile_size(const trk_plan_t *plan, size_t *bytes)
{
    trk_floor_t fl[TRK_MAX_FLOORS];
    sizes_t z;
    trk_status_t st;
    if (!plan || !bytes)
        return TRK_E_ARG;
    st = trk_plan_check(plan, NULL);
    if (st != TRK_OK)
        return st;
    st = prv_compute_sizes(plan, fl, &z);
    if (st != TRK_OK)
        return st;
    *bytes = z.result + z.temp;
    return TRK_OK;
}

static void prv_copy_name(char *dst, const char *src)
{
    size_t n = strlen(src);
    if (n >= TRK_NAME_MAX)
        n = TRK_NAME_MAX - 1;
    memcpy(dst, src, n);
    memset(dst + n, 0, TRK_NAME_MAX - n);
}

static int16_t prv_to_centi(float rss, float cutoff)
{
    double v;
    if (!(rss >= cutoff))
        return TRK_RSS_NONE;
    v = floor((double)rss * TRK_RSS_SCALE + 0.5);
    if (v < INT16_MIN + 1)
        v = INT16_MIN + 1;
    if (v > INT16_MAX)
        v = INT16_MAX;
    return (int16_t)v;
}

static void prv_radio_map(const trk_site_t *s, float *leg, int16_t *rss)
{
    const trk_plan_t *p = s->plan;
    const trk_radio_params_t *r = &p->radio;
    uint32_t c, a, n, nd = p->n_doors;
    int dp = r->model == TRK_RADIO_DOMINANT_PATH;

    for (c = 0; c < s->n_cells; c++) {
        trk_pt_t q;
        q.x = s->cells[c].x;
        q.y = s->cells[c].y;
        /* The last leg's wall loss does not depend on the AP: once per cell. */
        for (n = 0; dp && n < nd; n++) {
            trk_pt_t m;
            if (p->doors[n].floor != s->cells[c].floor) {
                leg[n] = 0.0f;
                continue;
            }
            m = trk__door_mid(&p->doors[n]);
            leg[n] = trk__segment_loss(p, s->cells[c].floor, &m, &q, n, TRK_NO_DOOR);
        }
        /* A transit cell is between its floors: the tag is higher or lower than on the
         * cell's floor by the share of the climb done. */
        float z =
            (s->cells[c].flags & TRK_CELL_TRANSIT)
                ? trk__connector_z(p, p->connectors, p->n_connectors, c, r->rx_height_m, s->cells[c].floor)
                : r->rx_height_m;
        for (a = 0; a < s->n_aps; a++) {
            float pl = trk__model_pl(s, a, &q, z, s->cells[c].floor, dp ? leg : NULL);
            rss[(size_t)c * s->n_aps + a] = prv_to_centi(r->tx_dbm - pl, r->none_below_dbm);
        }
    }
}

trk_status_t trk_site_compile(const trk_plan_t *plan, void *ws, size_t ws_len, trk_site_store_t *store,
                              trk_compile_stats_t *stats)
{
    trk_floor_t fl_tmp[TRK_MAX_FLOORS];
    trk_arena_t ar;
    sizes_t z;
    trk_status_t st;
    trk_site_t *s;
    trk_floor_t *floors;
    uint32_t *map, *off, *idx, i, n_reach = 0, n_cells = 0;
    trk_cell_t *cells;
    trk_room_t *rooms;
    trk_connector_t *conn;
    int16_t *rss;
    void *temp;
    size_t mark;
    float step;

    if (!plan || !ws || !store || ((uintptr_t)ws & 7u))
        return TRK_E_ARG;
    st = trk_plan_check(plan, NULL);
    if (st != TRK_OK)
        return st;
    st = prv_compute_sizes(plan, fl_tmp, &z);
    if (st != TRK_OK)
        return st;
    if (ws_len < z.result + z.temp)
        return TRK_E_NOMEM;
    ar.base = (unsigned char *)ws;
    ar.len = ws_len;
    ar.used = 0;
    memset(store, 0, sizeof *store);
    store->plan = *plan;
    s = &store->site;
    step = plan->grid.vmax_mps * plan->grid.dt_s;

    floors = (trk_floor_t *)trk_arena_take(&ar, plan->n_floors * sizeof(trk_floor_t));
    map = (uint32_t *)trk_arena_take(&ar, (size_t)z.map_len * sizeof(uint32_t));
    cells = (trk_cell_t *)trk_arena_take(&ar, (size_t)z.n_cells * sizeof(trk_cell_t));
    rooms = (trk_room_t *)trk_arena_take(&ar, plan->n_rooms * sizeof(trk_room_t));
    conn = (trk_connector_t *)trk_arena_take(&ar, plan->n_connectors * sizeof(trk_connector_t));
    rss = (int16_t *)trk_arena_take(&ar, (size_t)z.n_cells * plan->n_aps * sizeof(int16_t));
    off = (uint32_t *)trk_arena_take(&ar, ((size_t)z.n_cells + 1) * sizeof(uint32_t));
    idx = (uint32_t *)trk_arena_take(&ar, (size_t)z.reach_cap * sizeof(uint32_t));
    if (!floors || !map || !cells || (plan->n_rooms && !rooms) || !off || !idx ||
        (plan->n_connectors && !conn) || (z.n_cells && plan->n_aps && !rss))
        return TRK_E_NOMEM;
    memcpy(floors, fl_tmp, plan->n_floors * sizeof(trk_floor_t));
    store->plan.floors = floors;
    st = trk__grid_cells(plan, floors, map, cells, &n_cells);
    if (st != TRK_OK)
        return st;
    {
        uint32_t bad = 0;
        st = trk__connectors_place(plan, floors, map, cells, n_cells, conn, &bad);
        if (st != TRK_OK) {
            if (stats) {
                memset(stats, 0, sizeof *stats);
                stats->bad_connector = bad;
            }
            return st;
        }
    }
    store->plan.connectors = plan->n_connectors ? conn : NULL;
    for (i = 0; i < plan->n_rooms; i++) {
        memset(&rooms[i], 0, sizeof rooms[i]);
        prv_copy_name(rooms[i].name, plan->rooms[i].name);
        rooms[i].floor = plan->rooms[i].poly.floor;
    }
    s->n_cells = z.n_cells;
    s->n_aps = (uint16_t)plan->n_aps;
    s->n_rooms = (uint16_t)plan->n_rooms;
    s->n_floors = (uint8_t)plan->n_floors;
    s->cell_size_m = plan->grid.cell_m;
    s->step_m = step;
    s->dt_s = plan->grid.dt_s;
    s->cells = cells;
    s->aps = plan->aps;
    s->rooms = rooms;
    s->rss = rss;
    s->reach_off = off;
    s->reach_idx = idx;
    s->floors = floors;
    s->grid_map = map;
    s->grid_map_len = z.map_len;
    s->plan = &store->plan;
    s->aux = &store->aux;

    if (plan->radio.model == TRK_RADIO_SURVEY) {
        size_t np = plan->survey->n_points;
        trk_ap_fit_t *fit = (trk_ap_fit_t *)trk_arena_take(&ar, plan->n_aps * sizeof *fit);
        float *resid = (float *)trk_arena_take(&ar, np * plan->n_aps * sizeof(float));
        if ((plan->n_aps && (!fit || !resid)))
            return TRK_E_NOMEM;
        st = trk__survey_fit(plan, fit, resid);
        if (st != TRK_OK)
            return st;
        store->survey = *plan->survey;
        store->aux.fit = fit;
        store->aux.resid = resid;
        store->aux.survey = &store->survey;
    }
    mark = ar.used;
    if (plan->radio.model == TRK_RADIO_DOMINANT_PATH) {
        trk_dp_label_t *lab = (trk_dp_label_t *)trk_arena_take(&ar, (size_t)plan->n_aps * plan->n_doors *
                                                                        TRK_DP_LAMBDAS * sizeof *lab);
        mark = ar.used;
        temp = trk_arena_take(&ar, z.temp);
        if ((plan->n_aps && plan->n_doors && !lab) || !temp)
            return TRK_E_NOMEM;
        st = trk__dp_build(plan, lab, temp);
        if (st != TRK_OK)
            return st;
        store->aux.n_dp_nodes = plan->n_doors;
        store->aux.dp_labels = lab;
    } else {
        temp = trk_arena_take(&ar, z.temp);
        if (!temp)
            return TRK_E_NOMEM;
    }
    st = trk__reach_build(plan, floors, map, cells, n_cells, conn, plan->n_connectors, z.n_cells, step, temp,
                          off, idx, z.reach_cap, &n_reach);
    if (st != TRK_OK)
        return st;
    s->n_reach = n_reach;
    prv_radio_map(s, (float *)temp, rss);
    n_cells = z.n_cells;
    if (stats) {
        stats->bad_connector = 0;
        stats->n_cells = n_cells;
        stats->n_reach = n_reach;
        stats->ws_used = mark + z.temp;
        stats->table_bytes = (size_t)n_cells * sizeof(trk_cell_t) +
                             (size_t)n_cells * plan->n_aps * sizeof(int16_t) + ((size_t)n_cells + 1) * 4u +
                             (size_t)n_reach * 4u;
    }
    return TRK_OK;
}
