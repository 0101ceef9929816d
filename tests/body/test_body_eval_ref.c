/* trk_body_table_eval (binary row search, one floor per lookup, no modulo, fmodf only when
 * needed) against the scan implementation it replaced, bit for bit, on a dense grid of angles
 * including the wrap points, the row elevations themselves and the table's edges; and the
 * compensation hook with a precomputed trk_body_geom_t against the hook without one, bit for
 * bit, over every cell, AP and tag of the synthetic office and a sweep of headings. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "trk/body.h"
#include "../tracker/synth_site.h"

#define REF_PI 3.14159265358979323846
#define REF_DEG ((float)(REF_PI / 180.0))

static float ref_row(const trk_body_table_t *t, uint32_t j, float u)
{
    const float *row = &t->gain_db[(size_t)j * t->n_az];
    float fl = floorf(u), f = u - fl;
    uint32_t i0 = (uint32_t)fl % t->n_az, i1 = (i0 + 1u) % t->n_az;
    return row[i0] + f * (row[i1] - row[i0]);
}

/* The implementation before issue 15, verbatim. */
static float ref_eval(const trk_body_table_t *t, float az_rad, float el_rad)
{
    float az, el, u, f;
    uint32_t j;
    if (t == NULL || t->n_az == 0 || t->n_el == 0 || !isfinite(az_rad) || !isfinite(el_rad)) {
        return 0.0f;
    }
    az = fmodf(az_rad / REF_DEG, 360.0f);
    if (az < 0.0f) {
        az += 360.0f;
    }
    u = az * (float)t->n_az / 360.0f;
    if (u >= (float)t->n_az) {
        u = 0.0f;
    }
    el = el_rad / REF_DEG;
    if (t->n_el == 1 || el <= t->el_deg[0]) {
        return ref_row(t, 0, u);
    }
    if (el >= t->el_deg[t->n_el - 1u]) {
        return ref_row(t, t->n_el - 1u, u);
    }
    for (j = 0; j + 2u < t->n_el && el > t->el_deg[j + 1u]; j++) {
    }
    f = (el - t->el_deg[j]) / (t->el_deg[j + 1u] - t->el_deg[j]);
    return ref_row(t, j, u) + f * (ref_row(t, j + 1u, u) - ref_row(t, j, u));
}

static void check_table(const trk_body_table_t *t)
{
    int i, e;
    for (i = -1500; i <= 1500; i++) {
        float az = (float)i * 0.0071f; /* about +-10.6 rad: several turns, both signs */
        for (e = -95; e <= 95; e++) {
            float el = (float)e * REF_DEG, a = trk_body_table_eval(t, az, el), b = ref_eval(t, az, el);
            assert_memory_equal(&a, &b, sizeof a);
        }
    }
    for (e = 0; e < (int)t->n_el; e++) {
        float el = t->el_deg[e] * REF_DEG, a = trk_body_table_eval(t, 1.0f, el), b = ref_eval(t, 1.0f, el);
        assert_memory_equal(&a, &b, sizeof a);
    }
}

static void test_eval_equals_scan(void **state)
{
    static trk_body_table_t t;
    (void)state;
    assert_int_equal(trk_body_table_parametric(&t, 12.0f, 1.5f, 1.0f, 72, 19), TRK_OK);
    assert_int_equal(trk_body_table_normalize(&t, 6.0f), TRK_OK);
    check_table(&t);
    assert_int_equal(trk_body_table_parametric(&t, 6.0f, 2.0f, 0.5f, 7, 2), TRK_OK);
    check_table(&t);
    /* uneven rows */
    t.n_el = 4;
    t.el_deg[0] = -30.0f;
    t.el_deg[1] = 5.5f;
    t.el_deg[2] = 6.0f;
    t.el_deg[3] = 70.0f;
    check_table(&t);
}

static void test_geom_equals_per_call(void **state)
{
    static trk_body_table_t tab;
    static const uint32_t mounts[3] = {TRK_MOUNT_CHEST, TRK_MOUNT_BACK, TRK_MOUNT_RIGHT_WRIST};
    synth_site_t office;
    trk_body_t plain, fast;
    const trk_body_geom_t *g;
    float heights[2] = {0.0f, 0.0f};
    size_t sz;
    void *buf;
    uint32_t b, c, a, k, idx, checked = 0;
    (void)state;
    assert_int_equal(synth_build_office(1.0f, &office), 0);
    assert_int_equal(trk_body_table_parametric(&tab, 12.0f, 1.5f, 1.0f, 72, 19), TRK_OK);
    trk_body_init(&plain);
    plain.model = TRK_BODY_MODEL_TABLE;
    for (b = 0; b < 3; b++) {
        assert_int_equal(trk_body_add_tag(&plain, 101 + b, mounts[b], &idx), TRK_OK);
        plain.tags[idx].table = &tab;
        plain.slot_tag[b] = (int16_t)idx;
    }
    plain.n_tags = 3;
    heights[0] = plain.tags[0].height_m;
    heights[1] = plain.tags[2].height_m;
    assert_int_equal(trk_body_geom_size(&office.site, 2, &sz), TRK_OK);
    buf = test_malloc(sz);
    assert_int_equal(trk_body_geom_init(buf, sz - 1, &office.site, heights, 2, &g), TRK_E_NOMEM);
    assert_int_equal(trk_body_geom_init(buf, sz, &office.site, heights, 2, &g), TRK_OK);
    fast = plain;
    fast.geom = g;
    for (k = 0; k < 40; k++) {
        plain.heading = fast.heading = -7.0f + 0.37f * (float)k; /* several turns, both signs */
        for (c = 0; c < office.site.n_cells; c++) {
            for (a = 0; a < office.site.n_aps; a++) {
                for (b = 0; b < 3; b++) {
                    float x = trk_body_comp(&plain, &office.site, c, c, b, a);
                    float y = trk_body_comp(&fast, &office.site, c, c, b, a);
                    assert_memory_equal(&x, &y, sizeof x);
                    checked++;
                }
            }
        }
    }
    assert_true(checked > 0);
    test_free(buf);
    synth_free(&office);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_eval_equals_scan),
        cmocka_unit_test(test_geom_equals_per_call),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
