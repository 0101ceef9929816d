/* Geometry primitives: segment intersection, point in polygon, door openings. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include "trk/geom.h"
#include "trk/radio.h"
#include "fixture.h"

static trk_pt_t P(float x, float y)
{
    trk_pt_t p;
    p.x = x;
    p.y = y;
    return p;
}

static void test_segments_cross(void **state)
{
    trk_pt_t a = P(0, 0), b = P(2, 2), c = P(0, 2), d = P(2, 0);
    float t = -1, u = -1;
    (void)state;
    assert_int_equal(trk_seg_intersect(&a, &b, &c, &d, &t, &u), 1);
    assert_float_equal(t, 0.5f, 1e-6f);
    assert_float_equal(u, 0.5f, 1e-6f);
}

static void test_segments_miss_and_parallel(void **state)
{
    trk_pt_t a = P(0, 0), b = P(1, 0), c = P(2, -1), d = P(2, 1);
    trk_pt_t e = P(0, 1), f = P(1, 1), g = P(0.5f, 0), h = P(3, 0);
    (void)state;
    assert_int_equal(trk_seg_intersect(&a, &b, &c, &d, NULL, NULL), 0); /* beyond b */
    assert_int_equal(trk_seg_intersect(&a, &b, &e, &f, NULL, NULL), 0); /* parallel */
    assert_int_equal(trk_seg_intersect(&a, &b, &g, &h, NULL, NULL), 0); /* collinear */
}

static void test_touching_end_counts(void **state)
{
    trk_pt_t a = P(0, 0), b = P(1, 0), c = P(1, -1), d = P(1, 1);
    (void)state;
    /* A move ending exactly on a wall is treated as crossing it (conservative). */
    assert_int_equal(trk_seg_intersect(&a, &b, &c, &d, NULL, NULL), 1);
}

static void test_point_in_polygon(void **state)
{
    trk_pt_t L[6] = {P(0, 0), P(4, 0), P(4, 1), P(1, 1), P(1, 4), P(0, 4)}; /* an L shape */
    trk_pt_t in1 = P(0.5f, 3), in2 = P(3, 0.5f), out = P(2, 2), far = P(-1, 0.5f);
    (void)state;
    assert_int_equal(trk_point_in_poly(&in1, L, 6), 1);
    assert_int_equal(trk_point_in_poly(&in2, L, 6), 1);
    assert_int_equal(trk_point_in_poly(&out, L, 6), 0);
    assert_int_equal(trk_point_in_poly(&far, L, 6), 0);
    assert_int_equal(trk_point_in_poly(&in1, L, 2), 0);
}

static void test_point_segment_distance(void **state)
{
    trk_pt_t a = P(0, 0), b = P(4, 0), p = P(2, 3), q = P(7, 4);
    (void)state;
    assert_float_equal(trk_point_seg_dist(&p, &a, &b), 3.0f, 1e-6f);
    assert_float_equal(trk_point_seg_dist(&q, &a, &b), 5.0f, 1e-6f);
}

static void test_door_replaces_wall_loss(void **state)
{
    fixture_t f;
    trk_pt_t w = P(2, 5), e = P(8, 5), w2 = P(2, 1), e2 = P(8, 1);
    (void)state;
    fx_two_rooms(&f);
    /* Through the door opening: the door's 3 dB, not the wall's 40 dB. */
    assert_float_equal(trk_plan_segment_loss(&f.plan, 0, &w, &e), 3.0f, 1e-6f);
    /* Through the wall below it. */
    assert_float_equal(trk_plan_segment_loss(&f.plan, 0, &w2, &e2), 40.0f, 1e-6f);
    /* Inside one room: nothing. */
    assert_float_equal(trk_plan_segment_loss(&f.plan, 0, &w, &w2), 0.0f, 1e-6f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_segments_cross),         cmocka_unit_test(test_segments_miss_and_parallel),
        cmocka_unit_test(test_touching_end_counts),    cmocka_unit_test(test_point_in_polygon),
        cmocka_unit_test(test_point_segment_distance), cmocka_unit_test(test_door_replaces_wall_loss),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
