/* The status enum is part of the ABI (values appear in logs and Python): pin them. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <string.h>
#include <cmocka.h>

#include "trk/status.h"

static void test_values_are_stable(void **state)
{
    (void)state;
    assert_int_equal(TRK_OK, 0);
    assert_int_equal(TRK_E_ARG, -1);
    assert_int_equal(TRK_E_NOMEM, -2);
    assert_int_equal(TRK_E_CHECKSUM, -6);
    assert_int_equal(TRK_E_UNSUPPORTED, -12);
}

static void test_every_code_has_a_distinct_name(void **state)
{
    int a, b;
    (void)state;
    for (a = TRK_E_UNSUPPORTED; a <= TRK_OK; a++) {
        const char *sa = trk_status_str((trk_status_t)a);
        assert_non_null(sa);
        assert_string_not_equal(sa, "unknown status");
        for (b = a + 1; b <= TRK_OK; b++)
            assert_string_not_equal(sa, trk_status_str((trk_status_t)b));
    }
    assert_string_equal(trk_status_str((trk_status_t)-999), "unknown status");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_values_are_stable),
        cmocka_unit_test(test_every_code_has_a_distinct_name),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
