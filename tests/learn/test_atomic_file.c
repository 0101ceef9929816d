/* trkd_write_file_atomic() (daemon/learn/atomic_file.c): a new file, a replacement that keeps
 * the old content as .prev (replacing an older .prev), a file name without a directory, and
 * the errors: NULL arguments, a name too long for its .tmp / .prev siblings, a directory
 * that does not exist (TRK_E_IO, errno ENOENT). */
#include <errno.h>
#include <limits.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "relearn.h"

static void expect_content(const char *path, const char *want)
{
    char buf[64];
    size_t n;
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    assert_string_equal(buf, want);
}

static void test_atomic(void **state)
{
    char path[PATH_MAX], prev[PATH_MAX + 8], tmp[PATH_MAX + 8];
    char *longp;
    (void)state;
    snprintf(path, sizeof path, "%s/atomic-%ld.bin", TRK_TEST_BUILD_DIR, (long)getpid());
    snprintf(prev, sizeof prev, "%s.prev", path);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    unlink(path);
    unlink(prev);
    assert_int_equal(trkd_write_file_atomic(path, "one", 3), TRK_OK);
    expect_content(path, "one");
    assert_int_equal(access(prev, F_OK), -1); /* nothing to keep the first time */
    assert_int_equal(trkd_write_file_atomic(path, "two", 3), TRK_OK);
    expect_content(path, "two");
    expect_content(prev, "one");
    assert_int_equal(trkd_write_file_atomic(path, "three", 5), TRK_OK);
    expect_content(path, "three");
    expect_content(prev, "two");
    assert_int_equal(access(tmp, F_OK), -1);
    /* An empty file is a file too. */
    assert_int_equal(trkd_write_file_atomic(path, NULL, 0), TRK_OK);
    expect_content(path, "");
    unlink(path);
    unlink(prev);
    assert_int_equal(trkd_write_file_atomic(NULL, "x", 1), TRK_E_ARG);
    assert_int_equal(trkd_write_file_atomic(path, NULL, 1), TRK_E_ARG);
    longp = malloc(PATH_MAX);
    assert_non_null(longp);
    memset(longp, 'a', PATH_MAX - 3);
    longp[PATH_MAX - 3] = '\0';
    assert_int_equal(trkd_write_file_atomic(longp, "x", 1), TRK_E_ARG);
    free(longp);
    snprintf(path, sizeof path, "%s/no-such-dir/atomic.bin", TRK_TEST_BUILD_DIR);
    errno = 0;
    assert_int_equal(trkd_write_file_atomic(path, "x", 1), TRK_E_IO);
    assert_int_equal(errno, ENOENT);
    /* A name without a directory is written in the working directory. */
    assert_int_equal(chdir(TRK_TEST_BUILD_DIR), 0);
    snprintf(path, sizeof path, "atomic-rel-%ld.bin", (long)getpid());
    assert_int_equal(trkd_write_file_atomic(path, "rel", 3), TRK_OK);
    expect_content(path, "rel");
    unlink(path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_atomic),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
