/* Two floors joined by a connector (trk_connector_t): transit cells, the reach chain (a path
 * changes floor only through it, in ceil(travel_s / dt_s) updates), slab losses, the site
 * file's minor-2 sections, plan and compile errors, and a tracker that follows a person
 * upstairs only through the stairs. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "trk/compile.h"
#include "trk/radio.h"
#include "trk/sitefile.h"
#include "trk/tracker.h"
#include "fixture.h"
#include "compile_util.h"

typedef struct two {
    fixture_t f;
    trk_ap_t aps[8];
    trk_connector_t conn[2];
    float slabs[2];
} two_t;

/* Floor 0 room "down" and floor 1 room "up", both [0,10]x[0,4], 3.5 m apart; APs 1-4 on
 * floor 0 (placed without mirror symmetry) and 5-8 above them on floor 1; stairs from (1.5, 1.5) down to (8.5, 2.5) up in
 * travel_s. */
static void build(two_t *t, float travel_s)
{
    fixture_t *f = &t->f;
    trk_connector_t *c = &t->conn[0];
    memset(t, 0, sizeof *t);
    fx_init(f);
    f->plan.n_floors = 2;
    strcpy(f->floors[1].name, "up");
    f->floors[1].z_m = 3.5f;
    fx_room(f, "down", 0, 0, 10, 4);
    fx_room(f, "up", 0, 0, 10, 4);
    f->rooms[1].poly.floor = 1;
    {
        static const float xy[4][2] = {{2.0f, 1.0f}, {8.0f, 3.0f}, {5.0f, 0.5f}, {9.0f, 1.0f}};
        uint32_t k;
        for (k = 0; k < 8; k++) {
            t->aps[k].id = k + 1u;
            t->aps[k].x = xy[k % 4][0];
            t->aps[k].y = xy[k % 4][1];
            t->aps[k].z = 2.5f;
            t->aps[k].floor = (uint8_t)(k / 4);
        }
        f->plan.aps = t->aps;
        f->plan.n_aps = 8;
    }
    strcpy(c->name, "stairs");
    c->a.x = 1.5f;
    c->a.y = 1.5f;
    c->b.x = 8.5f;
    c->b.y = 2.5f;
    c->floor_a = 0;
    c->floor_b = 1;
    c->kind = TRK_CONNECTOR_STAIRS;
    c->travel_s = travel_s;
    f->plan.connectors = t->conn;
    f->plan.n_connectors = 1;
}

/* Fewest reach steps from cell a to any cell satisfying want (BFS over the CSR table). */
static uint32_t steps_to(const trk_site_t *s, uint32_t a, int (*want)(const trk_site_t *, uint32_t))
{
    uint32_t *dist = malloc(s->n_cells * sizeof *dist), *q = malloc(s->n_cells * sizeof *q);
    uint32_t head = 0, tail = 0, c, k, out = UINT32_MAX;
    assert_non_null(dist);
    assert_non_null(q);
    for (c = 0; c < s->n_cells; c++)
        dist[c] = UINT32_MAX;
    dist[a] = 0;
    q[tail++] = a;
    while (head < tail) {
        c = q[head++];
        if (want(s, c)) {
            out = dist[c];
            break;
        }
        for (k = s->reach_off[c]; k < s->reach_off[c + 1]; k++) {
            uint32_t n = s->reach_idx[k];
            if (dist[n] == UINT32_MAX) {
                dist[n] = dist[c] + 1;
                q[tail++] = n;
            }
        }
    }
    free(dist);
    free(q);
    return out;
}

static int on_floor1(const trk_site_t *s, uint32_t c)
{
    return s->cells[c].floor == 1;
}

static int up_grid(const trk_site_t *s, uint32_t c)
{
    return s->cells[c].floor == 1 && !(s->cells[c].flags & TRK_CELL_TRANSIT);
}

static void test_transit_cells(void **state)
{
    two_t t;
    trk_site_store_t st;
    const trk_connector_t *c;
    void *ws;
    uint32_t k;
    (void)state;
    build(&t, 4.0f); /* 4 updates of 1 s: 3 transit cells */
    ws = compile_or_die(&t.f.plan, &st);
    assert_non_null(ws);
    assert_int_equal(st.site.n_cells, 40 + 40 + 3);
    assert_int_equal(st.plan.n_connectors, 1);
    c = &st.plan.connectors[0];
    assert_string_equal(c->name, "stairs");
    assert_int_equal(c->first_cell, 80);
    assert_int_equal(c->n_cells, 3);
    assert_int_equal(c->cell_a, trk_site_cell_at(&st.site, 0, 1.5f, 1.5f));
    assert_int_equal(c->cell_b, trk_site_cell_at(&st.site, 1, 8.5f, 2.5f));
    for (k = 0; k < 3; k++) {
        const trk_cell_t *e = &st.site.cells[80 + k];
        float u = (float)(k + 1) / 4.0f;
        assert_int_equal(e->flags, TRK_CELL_TRANSIT);
        assert_int_equal(e->room, TRK_ROOM_NONE);
        assert_int_equal(e->floor, u < 0.5f ? 0 : 1);
        assert_float_equal(e->x, 1.5f + u * 7.0f, 1e-5);
        assert_float_equal(e->y, 1.5f + u * 1.0f, 1e-5);
    }
    /* The grid lookup never answers a transit cell. */
    assert_true(trk_site_cell_at(&st.site, 0, 3.25f, 1.75f) < 80);
    free(ws);
}

static void test_reach_chain(void **state)
{
    two_t t;
    trk_site_store_t st;
    const trk_site_t *s;
    const trk_connector_t *c;
    void *ws;
    uint32_t i, k;
    (void)state;
    build(&t, 4.0f);
    ws = compile_or_die(&t.f.plan, &st);
    assert_non_null(ws);
    s = &st.site;
    c = &st.plan.connectors[0];
    /* The CSR contract: rows sorted ascending, without duplicates, including the cell. */
    for (i = 0; i < s->n_cells; i++) {
        assert_true(reaches(s, i, i));
        for (k = s->reach_off[i] + 1; k < s->reach_off[i + 1]; k++)
            assert_true(s->reach_idx[k - 1] < s->reach_idx[k]);
    }
    assert_true(reaches(s, c->cell_a, 80));
    assert_true(reaches(s, 80, c->cell_a) && reaches(s, 80, 81));
    assert_true(reaches(s, 81, 80) && reaches(s, 81, 82));
    assert_true(reaches(s, 82, 81) && reaches(s, 82, c->cell_b));
    assert_true(reaches(s, c->cell_b, 82));
    assert_int_equal(s->reach_off[81] - s->reach_off[80], 3);
    /* No floor-0 grid cell steps onto floor 1 except through the chain. */
    for (i = 0; i < 80; i++)
        for (k = s->reach_off[i]; k < s->reach_off[i + 1]; k++)
            if (s->cells[i].floor != s->cells[s->reach_idx[k]].floor)
                assert_true(i == c->cell_b || s->reach_idx[k] >= 80);
    /* The climb takes ceil(4 / 1) = 4 updates from end to end: 2 to the first transit cell
     * with the upper floor (u = 0.5), 4 to the upper grid. */
    assert_int_equal(steps_to(s, c->cell_a, on_floor1), 2);
    assert_int_equal(steps_to(s, c->cell_a, up_grid), 4);
    /* From the far corner of the lower floor: 5 walking steps to the stairs (8 m east-west
     * and 2 m north-south at 2 m per update), then 4 up. */
    assert_int_equal(steps_to(s, trk_site_cell_at(s, 0, 9.5f, 3.5f), up_grid), 5 + 4);
    free(ws);
}

/* A traversal of one update: no transit cell, the ends reach each other directly. */
static void test_direct_link(void **state)
{
    two_t t;
    trk_site_store_t st;
    const trk_connector_t *c;
    void *ws;
    (void)state;
    build(&t, 0.8f);
    t.conn[0].kind = TRK_CONNECTOR_LIFT;
    ws = compile_or_die(&t.f.plan, &st);
    assert_non_null(ws);
    c = &st.plan.connectors[0];
    assert_int_equal(st.site.n_cells, 80);
    assert_int_equal(c->n_cells, 0);
    assert_true(reaches(&st.site, c->cell_a, c->cell_b));
    assert_true(reaches(&st.site, c->cell_b, c->cell_a));
    assert_int_equal(steps_to(&st.site, c->cell_a, up_grid), 1);
    free(ws);
}

/* Slabs: an AP heard through the floor loses the slab's loss (radio.floor_loss_db without
 * slab_loss_db); a transit cell's tag is between the floors. */
static void test_slab_loss(void **state)
{
    two_t t;
    trk_site_store_t st;
    void *ws;
    float def, slab, up_same;
    uint32_t up;
    (void)state;
    build(&t, 4.0f);
    t.f.plan.radio.model = TRK_RADIO_MULTI_WALL;
    ws = compile_or_die(&t.f.plan, &st);
    assert_non_null(ws);
    assert_int_equal(trk_site_model_rss(&st.site, 0, 2.0f, 1.0f, 1.5f, 1, &def), TRK_OK);
    assert_int_equal(trk_site_model_rss(&st.site, 4, 2.0f, 1.0f, 1.5f, 1, &up_same), TRK_OK);
    /* Same place, the AP a floor down: 3.5 m further vertically and one slab. */
    assert_true(up_same - def > 18.3f);
    free(ws);
    t.slabs[1] = 30.0f;
    t.f.plan.slab_loss_db = t.slabs;
    ws = compile_or_die(&t.f.plan, &st);
    assert_non_null(ws);
    assert_int_equal(trk_site_model_rss(&st.site, 0, 2.0f, 1.0f, 1.5f, 1, &slab), TRK_OK);
    assert_float_equal(def - slab, 30.0f - 18.3f, 1e-3);
    /* The middle transit cell (u = 0.5: floor 1, 1.75 m below it, at (5, 2)): AP 5 on
     * floor 1 hears it better than the cell of floor 0 below it, and not much better than
     * the cell above it. */
    up = trk_site_cell_at(&st.site, 1, 5.0f, 2.0f);
    assert_true(trk_site_rss_raw(&st.site, 81, 4) >
                trk_site_rss_raw(&st.site, trk_site_cell_at(&st.site, 0, 5.0f, 2.0f), 4));
    assert_true(trk_site_rss_raw(&st.site, 81, 4) < trk_site_rss_raw(&st.site, up, 4) + 100);
    t.slabs[1] = -1.0f;
    assert_int_equal(trk_plan_check(&t.f.plan, NULL), TRK_E_FORMAT);
    free(ws);
}

static void *roundtrip(const trk_site_t *s, size_t *len)
{
    void *buf;
    assert_int_equal(trk_sitefile_size(s, len), TRK_OK);
    buf = malloc(*len); /* malloc memory is 8-byte aligned, as the loader wants */
    assert_non_null(buf);
    assert_int_equal(trk_sitefile_write(s, buf, *len, NULL), TRK_OK);
    return buf;
}

static void test_sitefile(void **state)
{
    two_t t;
    trk_site_store_t st, ld;
    void *ws, *buf;
    size_t len;
    (void)state;
    build(&t, 4.0f);
    t.slabs[1] = 25.0f;
    t.f.plan.slab_loss_db = t.slabs;
    ws = compile_or_die(&t.f.plan, &st);
    assert_non_null(ws);
    buf = roundtrip(&st.site, &len);
    assert_int_equal(((unsigned char *)buf)[10], 2); /* minor version 2 */
    assert_int_equal(trk_sitefile_load(buf, len, &ld), TRK_OK);
    assert_int_equal(ld.site.n_cells, st.site.n_cells);
    assert_int_equal(ld.plan.n_connectors, 1);
    assert_memory_equal(ld.plan.connectors, st.plan.connectors, sizeof(trk_connector_t));
    assert_non_null(ld.plan.slab_loss_db);
    assert_float_equal(ld.plan.slab_loss_db[1], 25.0f, 0);
    assert_memory_equal(ld.site.reach_idx, st.site.reach_idx, st.site.n_reach * 4u);
    assert_memory_equal(ld.site.cells, st.site.cells, st.site.n_cells * sizeof(trk_cell_t));
    /* A damaged connector (its transit cells past the cells) is refused (the CRC resealed
     * as a crafted file would). */
    {
        unsigned char *b = buf;
        /* n_cells of the file's connector record (its only copy: the store points into buf) */
        size_t at = (size_t)((const unsigned char *)(const void *)ld.plan.connectors - b) +
                    offsetof(trk_connector_t, n_cells);
        b[at] = 0xE8;
        b[at + 1] = 0x03; /* 1000 */
        b[12] = b[13] = b[14] = b[15] = 0;
        {
            uint32_t crc = trk_crc32(0, b + 16, len - 16);
            b[12] = (unsigned char)crc;
            b[13] = (unsigned char)(crc >> 8);
            b[14] = (unsigned char)(crc >> 16);
            b[15] = (unsigned char)(crc >> 24);
        }
        assert_int_equal(trk_sitefile_load(buf, len, &ld), TRK_E_FORMAT);
    }
    free(buf);
    free(ws);
    /* One floor, no connector: minor version 0, as before connectors existed. */
    build(&t, 4.0f);
    t.f.plan.n_connectors = 0;
    ws = compile_or_die(&t.f.plan, &st);
    assert_non_null(ws);
    buf = roundtrip(&st.site, &len);
    assert_int_equal(((unsigned char *)buf)[10], 0);
    assert_int_equal(trk_sitefile_load(buf, len, &ld), TRK_OK);
    assert_int_equal(ld.plan.n_connectors, 0);
    assert_null(ld.plan.slab_loss_db);
    free(buf);
    free(ws);
}

static void test_errors(void **state)
{
    two_t t;
    trk_site_store_t st;
    trk_compile_stats_t stats;
    const char *what = NULL;
    size_t need = 0;
    void *ws;
    (void)state;
    build(&t, 4.0f);
    t.conn[0].floor_b = 0;
    assert_int_equal(trk_plan_check(&t.f.plan, &what), TRK_E_FORMAT);
    assert_non_null(strstr(what, "connector"));
    build(&t, 0.0f);
    assert_int_equal(trk_plan_check(&t.f.plan, NULL), TRK_E_FORMAT);
    build(&t, 4.0f);
    t.conn[0].floor_b = 2;
    assert_int_equal(trk_plan_check(&t.f.plan, NULL), TRK_E_FORMAT);
    build(&t, (float)(TRK_MAX_TRANSIT + 5));
    assert_int_equal(trk_plan_check(&t.f.plan, NULL), TRK_E_RANGE);
    build(&t, 4.0f);
    t.conn[1] = t.conn[0];
    t.f.plan.n_connectors = 2;
    assert_int_equal(trk_plan_check(&t.f.plan, &what), TRK_E_FORMAT);
    assert_string_equal(what, "duplicate connector name");
    /* An end off the walkable grid: named by stats.bad_connector. */
    build(&t, 4.0f);
    t.conn[0].b.x = 30.0f;
    assert_int_equal(trk_site_compile_size(&t.f.plan, &need), TRK_OK);
    ws = malloc(need);
    assert_non_null(ws);
    stats.bad_connector = 99;
    assert_int_equal(trk_site_compile(&t.f.plan, ws, need, &st, &stats), TRK_E_FORMAT);
    assert_int_equal(stats.bad_connector, 1);
    free(ws);
}

/* A person stands downstairs, then is heard upstairs at once (measurements from the map of
 * the upper cell): the tracker may reach the upper floor only through the stairs. With hard
 * smoothed outputs (the best path's cells), the smoothed path goes from the stairs' lower end
 * through its three transit cells, one per update, to its upper end, and changes floor
 * nowhere else; the tracker ends upstairs near the person. Without the connector it never
 * leaves floor 0. */
#define N_UPD 30
typedef struct climb {
    uint32_t first_up; /* first update whose best (RT) position is upstairs */
    int chain_at;      /* smoothed index of the stairs' lower end before the climb, or -1 */
    int other_jumps;   /* floor changes of the smoothed path outside the chain */
    float final_err_m; /* distance of the last best position to the person */
} climb_t;

static void climb(const trk_plan_t *plan, climb_t *r)
{
    trk_site_store_t st;
    trk_tracker_cfg_t cfg;
    trk_tracker_t *tr;
    trk_scratch_t *sc;
    trk_update_out_t out;
    trk_position_t sm[N_UPD + 16];
    trk_meas_t m;
    size_t tsz = 0, ssz = 0;
    void *ws, *tb, *sb;
    uint32_t down, up, u, a, k, n_sm = 0, n_fl = 0;
    ws = compile_or_die(plan, &st);
    assert_non_null(ws);
    trk_tracker_cfg_default(&cfg);
    cfg.soft_smoothed = 0;
    assert_int_equal(trk_tracker_mem_size(&cfg, &tsz), TRK_OK);
    assert_int_equal(trk_scratch_size(&st.site, &ssz), TRK_OK);
    tb = malloc(tsz);
    sb = malloc(ssz);
    assert_non_null(tb);
    assert_non_null(sb);
    assert_int_equal(trk_tracker_init(tb, tsz, &cfg, &st.site, &tr), TRK_OK);
    assert_int_equal(trk_scratch_init(sb, ssz, &st.site, &sc), TRK_OK);
    down = trk_site_cell_at(&st.site, 0, 9.5f, 3.5f);
    up = trk_site_cell_at(&st.site, 1, 9.5f, 3.5f);
    r->first_up = UINT32_MAX;
    for (u = 0; u < N_UPD; u++) {
        uint32_t c = u < 5 ? down : up;
        memset(&out, 0, sizeof out);
        out.smoothed = sm + n_sm;
        out.smoothed_cap = N_UPD + 16 - n_sm;
        trk_meas_clear(&m, 1, (double)u);
        for (a = 0; a < st.site.n_aps; a++)
            assert_int_equal(trk_meas_add(&m, 0, 1, st.site.aps[a].id,
                                          (float)trk_site_rss_raw(&st.site, c, (uint16_t)a) / TRK_RSS_SCALE),
                             TRK_OK);
        assert_int_equal(trk_tracker_update(tr, sc, &m, 1.0, &out), TRK_OK);
        n_sm += out.n_smoothed;
        if (out.best.floor == 1 && r->first_up == UINT32_MAX)
            r->first_up = u;
        r->final_err_m = hypotf(out.best.x - st.site.cells[up].x, out.best.y - st.site.cells[up].y) +
                         (out.best.floor == 1 ? 0.0f : 100.0f);
    }
    assert_int_equal(trk_tracker_flush(tr, sm + n_sm, N_UPD + 16 - n_sm, &n_fl), TRK_OK);
    n_sm += n_fl;
    assert_int_equal(n_sm, N_UPD);
    r->chain_at = -1;
    r->other_jumps = 0;
    for (k = 0; k + 4 < n_sm; k++) {
        const trk_connector_t *c = st.plan.n_connectors ? &st.plan.connectors[0] : NULL;
        if (c && sm[k].cell == c->cell_a && sm[k + 1].cell == c->first_cell &&
            sm[k + 2].cell == c->first_cell + 1 && sm[k + 3].cell == c->first_cell + 2 &&
            sm[k + 4].cell == c->cell_b)
            r->chain_at = (int)k;
    }
    for (k = 1; k < n_sm; k++)
        if (sm[k].floor != sm[k - 1].floor &&
            !(r->chain_at >= 0 && k > (uint32_t)r->chain_at && k <= (uint32_t)r->chain_at + 4))
            r->other_jumps++;
    free(tb);
    free(sb);
    free(ws);
}

static void test_tracker_takes_the_stairs(void **state)
{
    two_t t;
    climb_t r;
    (void)state;
    build(&t, 4.0f);
    climb(&t.f.plan, &r);
    assert_true(r.chain_at >= 0);
    assert_int_equal(r.other_jumps, 0);
    /* The real-time position can be upstairs only once the path is: two updates past the
     * lower end (the first transit cell of the upper floor). */
    assert_true(r.first_up != UINT32_MAX && r.first_up >= (uint32_t)r.chain_at + 2);
    assert_true(r.final_err_m <= 1.5f);
    t.f.plan.n_connectors = 0;
    climb(&t.f.plan, &r);
    assert_int_equal(r.first_up, UINT32_MAX);
    assert_int_equal(r.chain_at, -1);
    assert_int_equal(r.other_jumps, 0);
    assert_true(r.final_err_m >= 100.0f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_transit_cells),
        cmocka_unit_test(test_reach_chain),
        cmocka_unit_test(test_direct_link),
        cmocka_unit_test(test_slab_loss),
        cmocka_unit_test(test_sitefile),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_tracker_takes_the_stairs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
