/* Radio models across floors and at zero distance (libtrack/src/site/radio.c): the
 * multi-wall and dominant-path models add exactly floor_loss_db per floor crossed (compared
 * with the same site at another loss), none on the AP's floor; the distance models (free space, two
 * slope, TGn) have no floor term; a wall on another floor does not attenuate a path; the
 * distance is clamped at d_min_m, so the level at the AP itself is finite. */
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
#include "trk/radio.h"

/* The two-room fixture with the east room on floor 1 (3.5 m up) and AP 2 on floor 1. */
static void two_floors(fixture_t *f, uint32_t model, float floor_loss)
{
    fx_two_rooms(f);
    f->plan.n_floors = 2;
    strcpy(f->floors[1].name, "1");
    f->floors[1].z_m = 3.5f;
    f->rooms[1].poly.floor = 1;
    f->aps[1].floor = 1;
    f->plan.radio.model = model;
    f->plan.radio.floor_loss_db = floor_loss;
}

static float rss_at(const trk_site_t *s, uint32_t ap, float x, float y, float z, uint32_t fl)
{
    float v = NAN;
    assert_int_equal(trk_site_model_rss(s, ap, x, y, z, fl, &v), TRK_OK);
    assert_true(isfinite(v));
    return v;
}

static void test_floor_loss_every_model(void **state)
{
    static const uint32_t models[] = {TRK_RADIO_FREE_SPACE, TRK_RADIO_SEED_TWO_SLOPE, TRK_RADIO_TGN,
                                      TRK_RADIO_MULTI_WALL, TRK_RADIO_DOMINANT_PATH};
    size_t i;
    (void)state;
    for (i = 0; i < sizeof(models) / sizeof(models[0]); i++) {
        fixture_t f0, f1;
        trk_site_store_t s0, s1;
        void *w0, *w1;
        float a, b, want;
        /* Two losses above 0 (a zero slab loss makes the path a same-floor one, walls and
         * all): their difference is the test's. */
        two_floors(&f0, models[i], 5.0f);
        two_floors(&f1, models[i], 17.5f);
        w0 = compile_or_die(&f0.plan, &s0);
        w1 = compile_or_die(&f1.plan, &s1);
        assert_non_null(w0);
        assert_non_null(w1);
        /* AP 2 (floor 1) heard on floor 0, one floor down: 12.5 dB more loss with a floor
         * term, the same level without. */
        want = models[i] == TRK_RADIO_MULTI_WALL || models[i] == TRK_RADIO_DOMINANT_PATH ? 12.5f : 0.0f;
        a = rss_at(&s0.site, 1, 2.0f, 3.0f, 1.5f, 0);
        b = rss_at(&s1.site, 1, 2.0f, 3.0f, 1.5f, 0);
        if (fabsf((a - b) - want) > 1e-3f) {
            fail_msg("model %u: floor loss %.4f dB, want %.1f", (unsigned)models[i], (double)(a - b),
                     (double)want);
        }
        /* On the AP's own floor no floor loss. */
        a = rss_at(&s0.site, 1, 7.0f, 3.0f, 1.5f, 1);
        b = rss_at(&s1.site, 1, 7.0f, 3.0f, 1.5f, 1);
        assert_true(fabsf(a - b) < 1e-4f);
        /* AP 1 (floor 0) heard on floor 1. */
        a = rss_at(&s0.site, 0, 7.0f, 3.0f, 1.5f, 1);
        b = rss_at(&s1.site, 0, 7.0f, 3.0f, 1.5f, 1);
        assert_true(fabsf((a - b) - want) < 1e-3f);
        /* The compiled map holds the same model values (centi-dBm, rounded). */
        {
            uint32_t c = trk_site_cell_at(&s1.site, 0, 2.5f, 3.5f);
            assert_int_not_equal(c, TRK_CELL_NONE);
            b = rss_at(&s1.site, 1, s1.site.cells[c].x, s1.site.cells[c].y, f1.plan.radio.rx_height_m, 0);
            assert_true(fabsf(trk_site_rss_raw(&s1.site, c, 1) / 100.0f - b) <= 0.006f);
        }
        free(w0);
        free(w1);
    }
}

/* Walls and doors belong to one floor: the same wall on floor 1 does not attenuate a path
 * on floor 0. */
static void test_walls_per_floor(void **state)
{
    fixture_t f0, f1;
    trk_site_store_t s0, s1;
    void *w0, *w1;
    float a, b;
    (void)state;
    fx_two_rooms(&f0);
    f0.plan.radio.model = TRK_RADIO_MULTI_WALL;
    w0 = compile_or_die(&f0.plan, &s0);
    assert_non_null(w0);
    /* The same plan with the wall and its door moved to a second floor (the store keeps
     * pointers into the fixture: a second fixture, not the first one changed). */
    fx_two_rooms(&f1);
    f1.plan.radio.model = TRK_RADIO_MULTI_WALL;
    f1.plan.n_floors = 2;
    strcpy(f1.floors[1].name, "1");
    f1.floors[1].z_m = 3.5f;
    f1.walls[0].floor = 1;
    f1.doors[0].floor = 1;
    w1 = compile_or_die(&f1.plan, &s1);
    assert_non_null(w1);
    /* AP 1 at (2.5, 1) heard at (7.5, 1): behind the 40 dB wall on floor 0 only. */
    a = rss_at(&s0.site, 0, 7.5f, 1.0f, 1.5f, 0);
    b = rss_at(&s1.site, 0, 7.5f, 1.0f, 1.5f, 0);
    assert_true(fabsf((b - a) - 40.0f) < 1e-3f);
    free(w0);
    free(w1);
}

static void test_zero_distance(void **state)
{
    fixture_t f;
    trk_site_store_t s;
    void *w;
    float at, near;
    (void)state;
    fx_two_rooms(&f);
    f.plan.radio.model = TRK_RADIO_FREE_SPACE;
    w = compile_or_die(&f.plan, &s);
    assert_non_null(w);
    /* AP 1 at (2.5, 1.0, 1.5): at the AP and 5 cm away the distance is d_min_m (0.1 m). */
    assert_true(f.plan.radio.d_min_m == 0.1f);
    at = rss_at(&s.site, 0, 2.5f, 1.0f, 1.5f, 0);
    near = rss_at(&s.site, 0, 2.55f, 1.0f, 1.5f, 0);
    assert_true(at == near);
    assert_true(fabsf(at - rss_at(&s.site, 0, 2.6f, 1.0f, 1.5f, 0)) < 1e-4f);
    assert_true(at > rss_at(&s.site, 0, 2.7f, 1.0f, 1.5f, 0));
    free(w);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_floor_loss_every_model),
        cmocka_unit_test(test_walls_per_floor),
        cmocka_unit_test(test_zero_distance),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
