/* The soft outputs' exp(-c) (libtrack/src/tracker/exp_neg.h): within 2e-7 of exp() over the
 * range the tracker uses (0..30 nats), and on SSE2 the four-lane form equal to the scalar one
 * bit for bit. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "exp_neg.h"

static void test_exp_neg_accuracy(void **state)
{
    double worst = 0.0;
    uint32_t i, n = 300001;
    (void)state;
    for (i = 0; i < n; i++) {
        float c = 30.0f * (float)i / (float)(n - 1u);
        double want = exp(-(double)c), got = (double)trk_prv_exp_neg(c);
        double rel = fabs(got - want) / want;
        worst = rel > worst ? rel : worst;
    }
    assert_true(worst < 2e-7);
    assert_true(trk_prv_exp_neg(0.0f) == 1.0f);
}

#if TRK_PRV_EXP4
static void test_exp_neg4_equals_scalar(void **state)
{
    uint32_t i, n = 100000, checked = 0;
    (void)state;
    for (i = 0; i + 4u <= n; i += 4u) {
        float c[4], v[4];
        uint32_t j;
        for (j = 0; j < 4; j++) {
            c[j] = 30.0f * (float)(i + j) / (float)n;
        }
        _mm_storeu_ps(v, trk_prv_exp_neg4(_mm_loadu_ps(c)));
        for (j = 0; j < 4; j++) {
            float s = trk_prv_exp_neg(c[j]);
            assert_memory_equal(&v[j], &s, sizeof(float));
            checked++;
        }
    }
    assert_int_equal(checked, n);
}
#endif

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_exp_neg_accuracy),
#if TRK_PRV_EXP4
        cmocka_unit_test(test_exp_neg4_equals_scalar),
#endif
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
