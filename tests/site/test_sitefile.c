/* Compiled site file: round trip, zero-copy load, corruption detection. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "trk/sitefile.h"
#include "fixture.h"
#include "compile_util.h"

typedef struct ctx {
    fixture_t f;
    trk_site_store_t st;
    void *ws;
    unsigned char *file;
    size_t len;
} ctx_t;

static int setup(void **state)
{
    ctx_t *c = calloc(1, sizeof *c);
    if (!c)
        return -1;
    fx_two_rooms(&c->f);
    c->f.plan.radio.model = TRK_RADIO_DOMINANT_PATH;
    c->f.sets[0].count = 2;
    strcpy(c->f.sets[0].name, "both");
    c->f.members[0] = 0;
    c->f.members[1] = 1;
    c->f.plan.n_apsets = 1;
    c->f.plan.n_apset_members = 2;
    c->ws = compile_or_die(&c->f.plan, &c->st);
    if (!c->ws || trk_sitefile_size(&c->st.site, &c->len) != TRK_OK)
        return -1;
    c->file = malloc(c->len);
    if (!c->file || trk_sitefile_write(&c->st.site, c->file, c->len, NULL) != TRK_OK)
        return -1;
    *state = c;
    return 0;
}

static int teardown(void **state)
{
    ctx_t *c = *state;
    free(c->file);
    free(c->ws);
    free(c);
    return 0;
}

static void test_round_trip(void **state)
{
    ctx_t *c = *state;
    trk_site_store_t ld;
    const trk_site_t *a = &c->st.site, *b;
    unsigned char *again;
    size_t len2 = 0;
    uint32_t mask[1];
    float va, vb;

    assert_int_equal(trk_sitefile_load(c->file, c->len, &ld), TRK_OK);
    b = &ld.site;
    assert_int_equal(b->n_cells, a->n_cells);
    assert_int_equal(b->n_aps, a->n_aps);
    assert_int_equal(b->n_rooms, a->n_rooms);
    assert_int_equal(b->n_floors, 1);
    assert_float_equal(b->cell_size_m, a->cell_size_m, 0.0f);
    assert_float_equal(b->step_m, 2.0f, 0.0f);
    assert_memory_equal(b->cells, a->cells, a->n_cells * sizeof(trk_cell_t));
    assert_memory_equal(b->rss, a->rss, (size_t)a->n_cells * a->n_aps * 2);
    assert_memory_equal(b->reach_off, a->reach_off, ((size_t)a->n_cells + 1) * 4);
    assert_memory_equal(b->reach_idx, a->reach_idx, (size_t)a->n_reach * 4);
    assert_string_equal(b->rooms[1].name, "east");
    /* Zero-copy: the tables point into the file buffer. */
    assert_true((const unsigned char *)b->cells > c->file &&
                (const unsigned char *)b->cells < c->file + c->len);
    assert_int_equal(((uintptr_t)b->reach_idx) & 7u, 0);
    /* Geometry and model state survive: the point model gives the same answer. */
    assert_int_equal(ld.plan.n_walls, 1);
    assert_int_equal(ld.plan.n_doors, 1);
    assert_int_equal(trk_site_model_rss(a, 0, 7.5f, 1.0f, 1.5f, 0, &va), TRK_OK);
    assert_int_equal(trk_site_model_rss(b, 0, 7.5f, 1.0f, 1.5f, 0, &vb), TRK_OK);
    assert_float_equal(va, vb, 0.0f);
    assert_int_equal(trk_site_apset_mask(b, "both", mask, 1, NULL), TRK_OK);
    assert_int_equal(mask[0], 3u);
    /* Writing the loaded site gives the same bytes. */
    assert_int_equal(trk_sitefile_size(b, &len2), TRK_OK);
    assert_int_equal(len2, c->len);
    again = malloc(len2);
    assert_non_null(again);
    assert_int_equal(trk_sitefile_write(b, again, len2, NULL), TRK_OK);
    assert_memory_equal(again, c->file, len2);
    free(again);
}

static void test_corruption_is_detected(void **state)
{
    ctx_t *c = *state;
    trk_site_store_t ld;
    unsigned char *bad = malloc(c->len + 8);
    assert_non_null(bad);

    memcpy(bad, c->file, c->len);
    bad[0] = 'X';
    assert_int_equal(trk_sitefile_load(bad, c->len, &ld), TRK_E_FORMAT);

    memcpy(bad, c->file, c->len);
    bad[8] = 2; /* major version 2 */
    assert_int_equal(trk_sitefile_load(bad, c->len, &ld), TRK_E_VERSION);

    memcpy(bad, c->file, c->len);
    bad[c->len / 2] ^= 0x40; /* one flipped bit in the payload */
    assert_int_equal(trk_sitefile_load(bad, c->len, &ld), TRK_E_CHECKSUM);

    memcpy(bad, c->file, c->len);
    assert_int_equal(trk_sitefile_load(bad, c->len - 1, &ld), TRK_E_NOMEM);
    assert_int_equal(trk_sitefile_load(bad, 40, &ld), TRK_E_NOMEM);
    assert_int_equal(trk_sitefile_load(bad, 4, &ld), TRK_E_NOMEM);

    /* Misaligned buffer: the caller's duty, reported as an argument error. */
    memmove(bad + 4, bad, c->len);
    assert_int_equal(trk_sitefile_load(bad + 4, c->len, &ld), TRK_E_ARG);
    free(bad);
}

/* Re-seal a modified file so only the structural checks can catch the change. */
static void reseal(unsigned char *f, size_t len)
{
    uint32_t crc = trk_crc32(0, f + 16, len - 16);
    f[12] = (unsigned char)crc;
    f[13] = (unsigned char)(crc >> 8);
    f[14] = (unsigned char)(crc >> 16);
    f[15] = (unsigned char)(crc >> 24);
}

static void test_crafted_indices_are_rejected(void **state)
{
    ctx_t *c = *state;
    trk_site_store_t ld;
    unsigned char *bad = malloc(c->len);
    size_t at;
    assert_non_null(bad);
    memcpy(bad, c->file, c->len);
    assert_int_equal(trk_sitefile_load(bad, c->len, &ld), TRK_OK);
    /* Point the first reach entry past the last cell. */
    at = (size_t)((const unsigned char *)ld.site.reach_idx - bad);
    bad[at] = 0xFF;
    bad[at + 1] = 0xFF;
    reseal(bad, c->len);
    assert_int_equal(trk_sitefile_load(bad, c->len, &ld), TRK_E_FORMAT);
    free(bad);
}

/* Readers print names as C strings (track-site info, trackd's room field): a name that fills
 * its array without a terminator would run into the next record, so the loader refuses it. */
static void unterminate(ctx_t *c, size_t at)
{
    trk_site_store_t ld;
    unsigned char *bad = malloc(c->len);
    assert_non_null(bad);
    memcpy(bad, c->file, c->len);
    memset(bad + at, 'A', TRK_NAME_MAX);
    reseal(bad, c->len);
    assert_int_equal(trk_sitefile_load(bad, c->len, &ld), TRK_E_FORMAT);
    free(bad);
}

static void test_unterminated_names_are_rejected(void **state)
{
    ctx_t *c = *state;
    trk_site_store_t ld;
    const unsigned char *f = c->file;
    assert_int_equal(trk_sitefile_load(c->file, c->len, &ld), TRK_OK);
    assert_true(ld.site.n_rooms > 0 && ld.plan.n_materials > 0 && ld.plan.n_apsets > 0);
    unterminate(c, (size_t)((const unsigned char *)ld.site.rooms[0].name - f));
    unterminate(c, (size_t)((const unsigned char *)ld.plan.rooms[0].name - f));
    unterminate(c, (size_t)((const unsigned char *)ld.site.floors[0].name - f));
    unterminate(c, (size_t)((const unsigned char *)ld.plan.materials[0].name - f));
    unterminate(c, (size_t)((const unsigned char *)ld.plan.apsets[0].name - f));
}

static void test_random_damage_never_crashes(void **state)
{
    ctx_t *c = *state;
    trk_site_store_t ld;
    unsigned char *bad = malloc(c->len);
    uint32_t rng = 12345u;
    int i, k, ok = 0;
    assert_non_null(bad);
    for (i = 0; i < 3000; i++) {
        memcpy(bad, c->file, c->len);
        for (k = 0; k < 1 + i % 4; k++) {
            rng = rng * 1103515245u + 12345u;
            bad[16 + (rng >> 8) % (c->len - 16)] ^= (unsigned char)(1u << (rng & 7u));
        }
        reseal(bad, c->len);
        if (trk_sitefile_load(bad, c->len, &ld) == TRK_OK) {
            /* Accepted files are safe to use: walk every table the tracker reads. */
            uint32_t n, sum = 0;
            float v;
            ok++;
            for (n = 0; n < ld.site.n_reach; n++)
                sum += ld.site.cells[ld.site.reach_idx[n]].room;
            (void)sum;
            if (ld.site.n_aps)
                (void)trk_site_model_rss(&ld.site, 0, 1.0f, 1.0f, 1.5f, 0, &v);
        }
    }
    /* Most flips land in float payload (coordinates, RSS) and are accepted. */
    assert_true(ok > 0);
    free(bad);
}

static void test_write_needs_room(void **state)
{
    ctx_t *c = *state;
    unsigned char *buf = malloc(c->len);
    assert_non_null(buf);
    assert_int_equal(trk_sitefile_write(&c->st.site, buf, c->len - 1, NULL), TRK_E_NOMEM);
    free(buf);
}

static void test_crc32_check_value(void **state)
{
    (void)state;
    /* The standard CRC-32 check value of "123456789". */
    assert_int_equal(trk_crc32(0, "123456789", 9), 0xCBF43926u);
    assert_int_equal(trk_crc32(trk_crc32(0, "1234", 4), "56789", 5), 0xCBF43926u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_round_trip, setup, teardown),
        cmocka_unit_test_setup_teardown(test_corruption_is_detected, setup, teardown),
        cmocka_unit_test_setup_teardown(test_crafted_indices_are_rejected, setup, teardown),
        cmocka_unit_test_setup_teardown(test_unterminated_names_are_rejected, setup, teardown),
        cmocka_unit_test_setup_teardown(test_random_damage_never_crashes, setup, teardown),
        cmocka_unit_test_setup_teardown(test_write_needs_room, setup, teardown),
        cmocka_unit_test(test_crc32_check_value),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
