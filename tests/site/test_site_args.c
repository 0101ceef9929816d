/* Argument contracts of the site queries (trk/compile.h, trk/radio.h), of the site file
 * writer/loader (trk/sitefile.h: each damaged header field has its own status) and of the
 * learned-site provenance reader (trk/learn.h). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "compile_util.h"
#include "fixture.h"
#include "trk/learn.h"
#include "trk/radio.h"
#include "trk/sitefile.h"

static void test_queries(void **state)
{
    fixture_t f;
    trk_site_store_t st;
    const trk_site_t *s;
    uint32_t idx, mask[2], n;
    float rss;
    void *ws;
    (void)state;
    fx_two_rooms(&f);
    f.plan.n_apsets = 1;
    f.plan.n_apset_members = 1;
    strcpy(f.sets[0].name, "east");
    f.sets[0].first = 0;
    f.sets[0].count = 1;
    f.members[0] = 1;
    ws = compile_or_die(&f.plan, &st);
    assert_non_null(ws);
    s = &st.site;
    assert_int_equal(trk_site_ap_index(NULL, 1, &idx), TRK_E_ARG);
    assert_int_equal(trk_site_ap_index(s, 1, NULL), TRK_E_ARG);
    assert_int_equal(trk_site_ap_index(s, 3, &idx), TRK_E_NOTFOUND);
    assert_int_equal(trk_site_ap_index(s, 2, &idx), TRK_OK);
    assert_int_equal(idx, 1);
    assert_int_equal(trk_site_apset_mask(NULL, "east", mask, 2, &n), TRK_E_ARG);
    assert_int_equal(trk_site_apset_mask(s, NULL, mask, 2, &n), TRK_E_ARG);
    assert_int_equal(trk_site_apset_mask(s, "east", NULL, 2, &n), TRK_E_ARG);
    assert_int_equal(trk_site_apset_mask(s, "east", mask, 0, &n), TRK_E_NOMEM);
    assert_int_equal(trk_site_apset_mask(s, "east", mask, 2, &n), TRK_OK);
    assert_int_equal(mask[0], 2u);
    assert_int_equal(mask[1], 0u);
    assert_int_equal(n, 1);
    assert_int_equal(trk_site_apset_mask(s, "east", mask, 1, NULL), TRK_OK);
    assert_int_equal(trk_site_apset_mask(s, "all", mask, 1, &n), TRK_OK);
    assert_int_equal(mask[0], 3u);
    assert_int_equal(trk_site_apset_mask(s, "west", mask, 1, &n), TRK_E_NOTFOUND);
    /* Cells: outside the grid, on another floor, and for a site without a grid map. */
    assert_int_equal(trk_site_cell_at(s, 0, -0.5f, 1.0f), TRK_CELL_NONE);
    assert_int_equal(trk_site_cell_at(s, 0, 1.0f, 60.0f), TRK_CELL_NONE);
    assert_int_equal(trk_site_cell_at(s, 1, 1.0f, 1.0f), TRK_CELL_NONE);
    assert_int_equal(trk_site_cell_at(NULL, 0, 1.0f, 1.0f), TRK_CELL_NONE);
    assert_int_not_equal(trk_site_cell_at(s, 0, 1.0f, 1.0f), TRK_CELL_NONE);
    assert_int_equal(trk_site_model_rss(NULL, 0, 1, 1, 1.5f, 0, &rss), TRK_E_ARG);
    assert_int_equal(trk_site_model_rss(s, 0, 1, 1, 1.5f, 0, NULL), TRK_E_ARG);
    assert_int_equal(trk_site_model_rss(s, 2, 1, 1, 1.5f, 0, &rss), TRK_E_ARG);
    assert_int_equal(trk_site_model_rss(s, 0, 1, 1, 1.5f, 1, &rss), TRK_E_ARG);
    /* At the AP itself the distance is clamped, not zero: a finite level. */
    assert_int_equal(trk_site_model_rss(s, 0, 2.5f, 1.0f, 1.5f, 0, &rss), TRK_OK);
    assert_true(rss == rss && rss < 100.0f);
    free(ws);
}

/* Write the fixture site, then damage one header field at a time. */
static void test_sitefile_damage(void **state)
{
    fixture_t f;
    trk_site_store_t st, back;
    trk_learn_prov_t prov;
    size_t need = 0, wrote = 0;
    uint64_t *buf, *copy;
    unsigned char *b;
    void *ws;
    uint32_t crc;
    (void)state;
    fx_two_rooms(&f);
    ws = compile_or_die(&f.plan, &st);
    assert_non_null(ws);
    assert_int_equal(trk_sitefile_size(NULL, &need), TRK_E_ARG);
    assert_int_equal(trk_sitefile_size(&st.site, NULL), TRK_E_ARG);
    assert_int_equal(trk_sitefile_size(&st.site, &need), TRK_OK);
    buf = calloc(need / 8 + 2, 8);
    copy = calloc(need / 8 + 2, 8);
    assert_non_null(buf);
    assert_non_null(copy);
    assert_int_equal(trk_sitefile_write(NULL, buf, need, &wrote), TRK_E_ARG);
    assert_int_equal(trk_sitefile_write(&st.site, NULL, need, &wrote), TRK_E_ARG);
    assert_int_equal(trk_sitefile_write(&st.site, buf, need - 1, &wrote), TRK_E_NOMEM);
    assert_int_equal(trk_sitefile_write(&st.site, buf, need, NULL), TRK_OK);
    assert_int_equal(trk_sitefile_write(&st.site, buf, need, &wrote), TRK_OK);
    assert_int_equal(wrote, need);
    assert_int_equal(trk_sitefile_load(buf, need, &back), TRK_OK);
    assert_int_equal(trk_sitefile_load(NULL, need, &back), TRK_E_ARG);
    assert_int_equal(trk_sitefile_load(buf, need, NULL), TRK_E_ARG);
    assert_int_equal(trk_sitefile_load((char *)buf + 4, need - 4, &back), TRK_E_ARG);
    assert_int_equal(trk_sitefile_load(buf, 7, &back), TRK_E_NOMEM);
    assert_int_equal(trk_sitefile_load(buf, 12, &back), TRK_E_NOMEM);
    assert_int_equal(trk_sitefile_load(buf, need - 1, &back), TRK_E_NOMEM);
    b = (unsigned char *)copy;
#define DAMAGE(off, val, want)                                                                               \
    do {                                                                                                     \
        memcpy(copy, buf, need);                                                                             \
        b[off] = (unsigned char)(val);                                                                       \
        assert_int_equal(trk_sitefile_load(copy, need, &back), want);                                        \
    } while (0)
    DAMAGE(0, 'X', TRK_E_FORMAT);                         /* magic */
    DAMAGE(8, b[8] + 1, TRK_E_VERSION);                   /* major version */
    DAMAGE(9, 1, TRK_E_VERSION);                          /* reserved byte */
    DAMAGE(12, b[12] ^ 1, TRK_E_CHECKSUM);                /* CRC */
    DAMAGE(need - 1, b[need - 1] ^ 0x80, TRK_E_CHECKSUM); /* the last byte */
#undef DAMAGE
    /* A total size below the header, with a matching CRC, is a format error. */
    memcpy(copy, buf, need);
    memset(b + 16, 0, 8);
    b[16] = 20;
    crc = trk_crc32(0, b + 16, 4);
    memcpy(b + 12, &crc, 4); /* little-endian hosts only load site files */
    assert_int_equal(trk_sitefile_load(copy, need, &back), TRK_E_FORMAT);
    /* A compiled (not learned) site has no provenance. */
    assert_int_equal(trk_learn_prov_read(buf, need, &prov, NULL, 0, NULL), TRK_E_NOTFOUND);
    assert_int_equal(trk_learn_prov_read(NULL, need, &prov, NULL, 0, NULL), TRK_E_ARG);
    assert_int_equal(trk_learn_prov_read(buf, need, NULL, NULL, 0, NULL), TRK_E_ARG);
    assert_int_equal(trk_learn_prov_read(buf, 16, &prov, NULL, 0, NULL), TRK_E_FORMAT);
    assert_int_equal(trk_learn_sitefile_size(NULL, 0, &need), TRK_E_ARG);
    assert_int_equal(trk_learn_sitefile_size(&st.site, 0, NULL), TRK_E_ARG);
    free(copy);
    free(buf);
    free(ws);
}

/* A learned site file with long provenance texts: cut to TRK_PROV_TEXT_MAX - 1 bytes, read
 * back with its offsets; too small an offsets array is TRK_E_NOMEM with prov filled. */
static void test_prov_roundtrip(void **state)
{
    fixture_t f;
    trk_site_store_t st;
    trk_learn_prov_t prov, back;
    float off[4] = {1.0f, -2.0f, 0.5f, 0.0f}, got[4];
    size_t need = 0, wrote = 0;
    uint32_t n = 0;
    uint64_t *buf;
    void *ws;
    (void)state;
    fx_two_rooms(&f);
    ws = compile_or_die(&f.plan, &st);
    assert_non_null(ws);
    memset(&prov, 0, sizeof(prov));
    memset(prov.tool, 't', sizeof(prov.tool) - 1);
    strcpy(prov.base, "base.site");
    strcpy(prov.source, "trackd");
    prov.iterations = 3;
    assert_int_equal(trk_learn_sitefile_size(&st.site, 1, &need), TRK_OK);
    buf = calloc(need / 8 + 1, 8);
    assert_non_null(buf);
    assert_int_equal(trk_learn_sitefile_write(NULL, &prov, off, buf, need, &wrote), TRK_E_ARG);
    assert_int_equal(trk_learn_sitefile_write(&st.site, NULL, off, buf, need, &wrote), TRK_E_ARG);
    assert_int_equal(trk_learn_sitefile_write(&st.site, &prov, off, NULL, need, &wrote), TRK_E_ARG);
    assert_int_equal(trk_learn_sitefile_write(&st.site, &prov, off, buf, need - 1, &wrote), TRK_E_NOMEM);
    assert_int_equal(trk_learn_sitefile_write(&st.site, &prov, off, buf, need, NULL), TRK_OK);
    assert_int_equal(trk_learn_prov_read(buf, need, &back, got, 4, &n), TRK_OK);
    assert_int_equal(n, 4);
    assert_memory_equal(got, off, sizeof(off));
    assert_int_equal(strlen(back.tool), TRK_PROV_TEXT_MAX - 1);
    assert_string_equal(back.source, "trackd");
    memset(&back, 0, sizeof(back));
    assert_int_equal(trk_learn_prov_read(buf, need, &back, got, 3, &n), TRK_E_NOMEM);
    assert_int_equal(back.iterations, 3);
    assert_int_equal(trk_learn_prov_read(buf, need, &back, NULL, 0, NULL), TRK_OK);
    free(buf);
    free(ws);
}

/* Section ids of the site file format (docs/site-format.md), as the loader numbers them. */
enum {
    S_META = 1,
    S_FLOORS,
    S_GRID_MAP,
    S_CELLS,
    S_ROOMS,
    S_APS,
    S_RSS,
    S_REACH_OFF,
    S_REACH_IDX,
    S_VERTS,
    S_MATERIALS,
    S_WALLS,
    S_DOORS
};

static uint32_t get32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static void put32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)v;
    p[1] = (unsigned char)(v >> 8);
    p[2] = (unsigned char)(v >> 16);
    p[3] = (unsigned char)(v >> 24);
}

/* The table entry (24 bytes: id, elem, off u64, count u64) of section id. */
static unsigned char *entry_of(unsigned char *b, uint32_t id)
{
    uint32_t n = get32(b + 28), i;
    for (i = 0; i < n; i++) {
        unsigned char *e = b + TRK_SITEFILE_HEADER_SIZE + (size_t)i * 24u;
        if (get32(e) == id) {
            return e;
        }
    }
    fail_msg("no section %u", (unsigned)id);
    return NULL;
}

static unsigned char *section(unsigned char *b, uint32_t id)
{
    return b + get32(entry_of(b, id) + 8);
}

/* A new CRC over the damaged bytes: the loader's structure checks must catch them. */
static void reseal(unsigned char *b, size_t total)
{
    put32(b + 12, trk_crc32(0, b + 16, total - 16));
}

typedef void (*damage_fn)(unsigned char *b);
#define DMG(id, body)                                                                                        \
    static void dmg_##id(unsigned char *b)                                                                   \
    {                                                                                                        \
        body;                                                                                                \
    }
DMG(table_off, put32(b + 24, 0))
DMG(table_end, put32(b + 32, 7))
DMG(n_entries, put32(b + 28, 0x7FFFFFFFu))
DMG(elem, put32(entry_of(b, S_CELLS) + 4, 3))
DMG(misaligned, put32(entry_of(b, S_CELLS) + 8, get32(entry_of(b, S_CELLS) + 8) + 4))
DMG(off_past, put32(entry_of(b, S_CELLS) + 12, 1))
DMG(count_past, put32(entry_of(b, S_RSS) + 20, 1))
DMG(no_meta, put32(entry_of(b, S_META), 99))
DMG(meta_twice, put32(entry_of(b, S_META) + 16, 2))
DMG(w_cells, put32(section(b, S_META) + 0, get32(section(b, S_META) + 0) + 1))
DMG(w_aps, put32(section(b, S_META) + 4, get32(section(b, S_META) + 4) + 1))
DMG(w_rooms, put32(section(b, S_META) + 8, get32(section(b, S_META) + 8) + 1))
DMG(w_floors0, put32(section(b, S_META) + 12, 0))
DMG(w_reach, put32(section(b, S_META) + 28, get32(section(b, S_META) + 28) + 1))
DMG(w_map, put32(section(b, S_META) + 32, get32(section(b, S_META) + 32) + 1))
DMG(w_dp_nodes, put32(section(b, S_META) + 36, 99))
DMG(w_lambdas, put32(section(b, S_META) + 40, 0))
DMG(w_survey, put32(section(b, S_META) + 44, 1))
DMG(w_model, put32(section(b, S_META) + 60, 9))
DMG(w_survey_model, put32(section(b, S_META) + 60, TRK_RADIO_SURVEY))
DMG(w_cell_size, put32(section(b, S_META) + 16, 0))
DMG(reach_off0, put32(section(b, S_REACH_OFF), 1))
DMG(reach_idx, put32(section(b, S_REACH_IDX), 0xFFFFFFu))
DMG(map_cell, put32(section(b, S_GRID_MAP), 0xFFFFFFu))
DMG(ap_floor, section(b, S_APS)[offsetof(trk_ap_t, floor)] = 5)
DMG(cell_floor, section(b, S_CELLS)[offsetof(trk_cell_t, floor)] = 5)
DMG(room_floor, section(b, S_ROOMS)[offsetof(trk_room_t, floor)] = 5)
DMG(room_name, memset(section(b, S_ROOMS), 'x', TRK_NAME_MAX))
DMG(wall_mat, section(b, S_WALLS)[offsetof(trk_wall_t, material)] = 77)
DMG(door_floor, section(b, S_DOORS)[offsetof(trk_door_t, floor)] = 5)
DMG(mat_name, memset(section(b, S_MATERIALS), 'm', TRK_NAME_MAX))
DMG(floor_name, memset(section(b, S_FLOORS), 'f', TRK_NAME_MAX))

static void test_sitefile_resealed(void **state)
{
    static const damage_fn dmg[] = {
        dmg_table_off,  dmg_table_end,      dmg_n_entries,   dmg_elem,       dmg_misaligned, dmg_off_past,
        dmg_count_past, dmg_no_meta,        dmg_meta_twice,  dmg_w_cells,    dmg_w_aps,      dmg_w_rooms,
        dmg_w_floors0,  dmg_w_reach,        dmg_w_map,       dmg_w_dp_nodes, dmg_w_lambdas,  dmg_w_survey,
        dmg_w_model,    dmg_w_survey_model, dmg_w_cell_size, dmg_reach_off0, dmg_reach_idx,  dmg_map_cell,
        dmg_ap_floor,   dmg_cell_floor,     dmg_room_floor,  dmg_room_name,  dmg_wall_mat,   dmg_door_floor,
        dmg_mat_name,   dmg_floor_name};
    fixture_t f;
    trk_site_store_t st, back;
    size_t need = 0, i;
    uint64_t *buf, *copy;
    void *ws;
    (void)state;
    fx_two_rooms(&f);
    ws = compile_or_die(&f.plan, &st);
    assert_non_null(ws);
    assert_int_equal(trk_sitefile_size(&st.site, &need), TRK_OK);
    buf = calloc(need / 8 + 1, 8);
    copy = calloc(need / 8 + 1, 8);
    assert_non_null(buf);
    assert_non_null(copy);
    assert_int_equal(trk_sitefile_write(&st.site, buf, need, NULL), TRK_OK);
    /* Resealing an undamaged file changes nothing: the helper itself is right. */
    memcpy(copy, buf, need);
    reseal((unsigned char *)copy, need);
    assert_memory_equal(copy, buf, need);
    assert_int_equal(trk_sitefile_load(copy, need, &back), TRK_OK);
    for (i = 0; i < sizeof(dmg) / sizeof(dmg[0]); i++) {
        memcpy(copy, buf, need);
        dmg[i]((unsigned char *)copy);
        reseal((unsigned char *)copy, need);
        if (trk_sitefile_load(copy, need, &back) != TRK_E_FORMAT) {
            fail_msg("damage %zu: status %d", i, (int)trk_sitefile_load(copy, need, &back));
        }
    }
    /* A section of a newer minor version (unknown id) is skipped. */
    memcpy(copy, buf, need);
    put32(entry_of((unsigned char *)copy, 17u), 200u);
    reseal((unsigned char *)copy, need);
    assert_int_equal(trk_sitefile_load(copy, need, &back), TRK_OK);
    free(copy);
    free(buf);
    free(ws);
}

/* The path-loss formulas clamp the distance at 1 mm (0 and 0.1 mm give the same loss); the two-slope model is continuous at
 * its breakpoint and TGn is free space up to its breakpoint, 35 dB/decade after. */
static void test_pl_formulas(void **state)
{
    trk_radio_params_t r = trk_radio_defaults();
    float bp;
    (void)state;
    assert_true(trk_pl_free_space(0.0f, 2400.0f) == trk_pl_free_space(1e-4f, 2400.0f));
    assert_true(trk_pl_seed_two_slope(0.0f, &r) == trk_pl_seed_two_slope(1e-4f, &r));
    assert_true(trk_pl_log_distance(0.0f, &r) == trk_pl_log_distance(1e-4f, &r));
    assert_true(fabsf(trk_pl_seed_two_slope(r.d_br_m, &r) - trk_pl_seed_two_slope(r.d_br_m * 1.0001f, &r)) <
                0.01f);
    assert_true(fabsf((trk_pl_seed_two_slope(10.0f * r.d_br_m, &r) - trk_pl_seed_two_slope(r.d_br_m, &r)) -
                      10.0f * r.n2) < 1e-3f);
    bp = r.tgn_bp_m;
    assert_true(trk_pl_tgn(bp, &r) == trk_pl_free_space(bp, r.freq_mhz));
    assert_true(fabsf((trk_pl_tgn(10.0f * bp, &r) - trk_pl_tgn(bp, &r)) - 35.0f) < 1e-3f);
}

static void test_query_edges(void **state)
{
    fixture_t f;
    trk_site_store_t st;
    trk_site_t s;
    float v;
    void *ws;
    (void)state;
    fx_two_rooms(&f);
    ws = compile_or_die(&f.plan, &st);
    assert_non_null(ws);
    s = st.site;
    /* The grid's far edges and a site without its grid map. */
    assert_int_equal(trk_site_cell_at(&s, 0, 10.5f, 1.0f), TRK_CELL_NONE);
    assert_int_equal(trk_site_cell_at(&s, 0, 1.0f, -0.5f), TRK_CELL_NONE);
    s.grid_map = NULL;
    assert_int_equal(trk_site_cell_at(&s, 0, 1.0f, 1.0f), TRK_CELL_NONE);
    s = st.site;
    s.floors = NULL;
    assert_int_equal(trk_site_cell_at(&s, 0, 1.0f, 1.0f), TRK_CELL_NONE);
    /* The model needs the plan and the APs; the survey model its fit. */
    s = st.site;
    s.plan = NULL;
    assert_int_equal(trk_site_model_rss(&s, 0, 1, 1, 1.5f, 0, &v), TRK_E_ARG);
    s = st.site;
    s.aps = NULL;
    assert_int_equal(trk_site_model_rss(&s, 0, 1, 1, 1.5f, 0, &v), TRK_E_ARG);
    s = st.site;
    st.plan.radio.model = TRK_RADIO_SURVEY;
    assert_int_equal(trk_site_model_rss(&s, 0, 1, 1, 1.5f, 0, &v), TRK_E_ARG);
    s.aux = NULL;
    assert_int_equal(trk_site_model_rss(&s, 0, 1, 1, 1.5f, 0, &v), TRK_E_ARG);
    st.plan.radio.model = TRK_RADIO_MULTI_WALL;
    free(ws);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_queries),        cmocka_unit_test(test_sitefile_damage),
        cmocka_unit_test(test_prov_roundtrip), cmocka_unit_test(test_sitefile_resealed),
        cmocka_unit_test(test_pl_formulas),    cmocka_unit_test(test_query_edges),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
