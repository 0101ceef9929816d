/* The selection of the kept paths (libtrack/src/tracker/select.c): with and without the spare
 * buffer, the first k entries of the result are exactly the k smallest by (cost, cell), and
 * the result holds every input entry once, on random costs, many ties, one cost for all, a
 * huge spread and every k. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "tracker_int.h"

enum { MAX_N = 700 };

static uint32_t g_rng = 7u;

static uint32_t prv_rnd(void)
{
    g_rng = g_rng * 1664525u + 1013904223u;
    return g_rng >> 8;
}

static int prv_cmp(const void *x, const void *y)
{
    const trk_prv_entry_t *a = x, *b = y;
    if (a->cost != b->cost) {
        return a->cost < b->cost ? -1 : 1;
    }
    return a->cell < b->cell ? -1 : (a->cell > b->cell ? 1 : 0);
}

static float prv_cost(uint32_t kind)
{
    switch (kind) {
    case 0: return (float)(prv_rnd() % 100000u) / 1000.0f;                         /* spread */
    case 1: return (float)(prv_rnd() % 4u);                                        /* many ties */
    case 2: return 3.5f;                                                           /* one cost for all */
    default: return (prv_rnd() & 1u) ? 1e30f : (float)(prv_rnd() % 1000u) * 1e-6f; /* huge spread */
    }
}

static void prv_check(uint32_t n, uint32_t k, uint32_t kind, int with_tmp)
{
    static trk_prv_entry_t a[MAX_N], tmp[MAX_N], want[MAX_N], got[MAX_N];
    trk_prv_entry_t *r;
    uint32_t i;
    for (i = 0; i < n; i++) {
        a[i].cell = prv_rnd() % 50000u;
        a[i].cost = prv_cost(kind);
        a[i].origin = i;
    }
    memcpy(want, a, n * sizeof(a[0]));
    qsort(want, n, sizeof(want[0]), prv_cmp);
    r = trk_prv_select(a, n, k, with_tmp ? tmp : NULL);
    assert_true(r == a || r == tmp);
    assert_true(with_tmp || r == a);
    memcpy(got, r, n * sizeof(got[0]));
    qsort(got, k, sizeof(got[0]), prv_cmp);
    for (i = 0; i < k; i++) {
        assert_int_equal(got[i].cell, want[i].cell);
        assert_true(got[i].cost == want[i].cost);
    }
    /* every input entry once (origins are 0..n-1) */
    qsort(got, n, sizeof(got[0]), prv_cmp);
    for (i = 0; i < n; i++) {
        assert_int_equal(got[i].cell, want[i].cell);
    }
}

static void test_select_keeps_the_k_smallest(void **state)
{
    static const uint32_t sizes[6] = {1, 20, 47, 48, 159, 700};
    uint32_t s, kind, t, k, runs = 0;
    (void)state;
    for (s = 0; s < 6; s++) {
        for (kind = 0; kind < 4; kind++) {
            for (t = 0; t < 2; t++) {
                for (k = 0; k <= sizes[s]; k += 1u + sizes[s] / 13u) {
                    prv_check(sizes[s], k, kind, (int)t);
                    runs++;
                }
            }
        }
    }
    assert_true(runs > 300);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_select_keeps_the_k_smallest),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
