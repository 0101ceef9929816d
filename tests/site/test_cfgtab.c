/* daemon/common/cfgtab.c on its own: one table with a row of every type, applied to small
 * documents; the stored values (sizes 4 and 8, float and double, seconds to ms, paths made
 * relative to the document), the defaults (also those that apply only when the section is
 * given), and the one message per refused value. trackd's config and the site loader use
 * the same function (test_trackd_config, test_site_load_errors). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "cfgtab.h"

typedef struct sub {
    int on;
    unsigned n;
    unsigned long line;
} sub_t;

typedef struct all {
    int b;
    int32_t i;
    uint32_t u;
    int64_t i64;
    uint64_t u64;
    double d;
    float f;
    double open;
    double unset;
    unsigned ms;
    char s[8];
    char p[64];
    int e;
    int seen;
    sub_t sub;
} all_t;

static const char *const k_words[] = {"low", "mid", "high", NULL};

static trk_status_t custom(trkd_ctx_t *cx, const trkd_node_t *n, void *base, const trkd_cfg_row_t *row)
{
    all_t *a = base;
    if (n->kind != TRKD_SEQ)
        return trkd_cfg_fail(cx, row, n);
    a->seen = (int)n->n;
    return TRK_OK;
}

/* clang-format off */
static const trkd_cfg_row_t k_sub_rows[] = {
    {.key = "on", .type = TRKD_CFG_BOOL, TRKD_CFG_AT(sub_t, on), .def = 1},
    {.key = "n", .type = TRKD_CFG_UINT, TRKD_CFG_AT(sub_t, n), .min = 1, .max = 9, .def = 4,
     .flags = TRKD_CFG_DEF_GIVEN},
};
/* clang-format on */
static const trkd_cfg_table_t k_sub = TRKD_CFG_TABLE("sub", k_sub_rows, (long)offsetof(sub_t, line), NULL);

/* clang-format off */
static const trkd_cfg_row_t k_rows[] = {
    {.key = "b", .type = TRKD_CFG_BOOL, TRKD_CFG_AT(all_t, b)},
    {.key = "i", .type = TRKD_CFG_INT, TRKD_CFG_AT(all_t, i), .min = -5, .max = 5, .def = -2},
    {.key = "u", .type = TRKD_CFG_UINT, TRKD_CFG_AT(all_t, u), .min = 0, .max = 4294967295.0},
    {.key = "i64", .type = TRKD_CFG_INT, TRKD_CFG_AT(all_t, i64), .min = -1e12, .max = 1e12},
    {.key = "u64", .type = TRKD_CFG_UINT, TRKD_CFG_AT(all_t, u64), .min = 0, .max = 1e15},
    {.key = "d", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(all_t, d), .min = 0, .max = 60, .def = 1.5, .unit = "dB"},
    {.key = "f", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(all_t, f), .min = -1, .max = 1},
    {.key = "open", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(all_t, open), .min = 0, .max = 10,
     .flags = TRKD_CFG_MIN_OPEN},
    {.key = "unset", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(all_t, unset), .min = -150, .max = 0, .def = -1000,
     .flags = TRKD_CFG_DEF_OK},
    {.key = "ms", .type = TRKD_CFG_MS, TRKD_CFG_AT(all_t, ms), .min = 0, .max = 30, .def = 1, .unit = "s"},
    {.key = "s", .type = TRKD_CFG_STRING, TRKD_CFG_AT(all_t, s), .def_str = "abc"},
    {.key = "p", .type = TRKD_CFG_PATH, TRKD_CFG_AT(all_t, p), .flags = TRKD_CFG_REQUIRED},
    {.key = "e", .type = TRKD_CFG_ENUM, TRKD_CFG_AT(all_t, e), .words = k_words, .def = 1},
    {.key = "c", .type = TRKD_CFG_CUSTOM, .fn = custom, .words = k_words},
    {.key = "sub", .type = TRKD_CFG_SECTION, TRKD_CFG_AT(all_t, sub), .sub = &k_sub},
};
/* clang-format on */
static const trkd_cfg_table_t k_table = TRKD_CFG_TABLE("all", k_rows, -1, NULL);

/* Applies @p text (named "dir/t.yaml") over the defaults; the message after "dir/t.yaml". */
static trk_status_t apply(const char *text, all_t *a, char *msg, size_t cap)
{
    char err[512] = "";
    trkd_doc_t *doc = NULL;
    trkd_ctx_t cx;
    trk_status_t st;

    memset(a, 0, sizeof *a);
    trkd_cfg_defaults(&k_table, a);
    assert_int_equal(trkd_doc_parse("dir/t.yaml", text, strlen(text), &doc, err, sizeof err), TRK_OK);
    cx.doc = doc;
    cx.err = err;
    cx.errlen = sizeof err;
    st = trkd_cfg_apply(&cx, &k_table, doc->root, a);
    snprintf(msg, cap, "%s", strncmp(err, "dir/t.yaml", 10) == 0 ? err + 10 : err);
    trkd_doc_free(doc);
    return st;
}

static void test_values(void **state)
{
    all_t a;
    char msg[512];
    (void)state;
    assert_int_equal(apply("b: true\ni: -5\nu: 4294967295\ni64: -1000000000000\nu64: 1000000000000000\n"
                           "d: 60\nf: -0.25\nopen: 10\nunset: -150\nms: 2.5\ns: abcdefg\np: x/y\ne: high\n"
                           "c: [1, 2, 3]\nsub: {on: false, n: 9}\n",
                           &a, msg, sizeof msg),
                     TRK_OK);
    assert_int_equal(a.b, 1);
    assert_int_equal(a.i, -5);
    assert_true(a.u == 4294967295u);
    assert_true(a.i64 == -1000000000000LL);
    assert_true(a.u64 == 1000000000000000ULL);
    assert_true(a.d == 60.0);
    assert_true(a.f == -0.25f);
    assert_true(a.open == 10.0);
    assert_true(a.unset == -150.0);
    assert_int_equal(a.ms, 2500);
    assert_string_equal(a.s, "abcdefg");
    assert_string_equal(a.p, "dir/x/y");
    assert_int_equal(a.e, 2);
    assert_int_equal(a.seen, 3);
    assert_int_equal(a.sub.on, 0);
    assert_int_equal(a.sub.n, 9);
    assert_int_equal(a.sub.line, 15);
}

static void test_defaults(void **state)
{
    all_t a;
    char msg[512];
    (void)state;
    /* Without the section its DEF_GIVEN row stays 0, its plain row has its default. */
    assert_int_equal(apply("p: /abs\nunset: -1000\n", &a, msg, sizeof msg), TRK_OK);
    assert_int_equal(a.i, -2);
    assert_true(a.d == 1.5);
    assert_true(a.unset == -1000.0);
    assert_int_equal(a.ms, 1000);
    assert_string_equal(a.s, "abc");
    assert_string_equal(a.p, "/abs");
    assert_int_equal(a.e, 1);
    assert_int_equal(a.sub.on, 1);
    assert_int_equal(a.sub.n, 0);
    /* Given (even empty), the section's DEF_GIVEN default applies; null keys keep defaults. */
    assert_int_equal(apply("p: q\nsub: {}\nd: ~\n", &a, msg, sizeof msg), TRK_OK);
    assert_int_equal(a.sub.n, 4);
    assert_true(a.d == 1.5);
    assert_int_equal(a.sub.line, 2);
}

static void test_messages(void **state)
{
    static const struct {
        const char *doc, *msg;
    } cases[] = {
        {"p: q\nb: 1\n", ":2: key 'b': expected true or false, got '1'"},
        {"p: q\nb: [1]\n", ":2: key 'b': expected true or false, got a list"},
        {"p: q\ni: 6\n", ":2: key 'i': expected an integer in [-5, 5], got '6'"},
        {"p: q\ni: 1.5\n", ":2: key 'i': expected an integer in [-5, 5], got '1.5'"},
        {"p: q\nu: -1\n", ":2: key 'u': expected an integer in [0, 4294967295], got '-1'"},
        {"p: q\nd: 61\n", ":2: key 'd': expected a value in [0, 60] dB, got '61'"},
        {"p: q\nd: '5'\n", ":2: key 'd': expected a value in [0, 60] dB, got the string '5'"},
        {"p: q\nd: 'x'\n", ":2: key 'd': expected a value in [0, 60] dB, got 'x'"},
        {"p: q\nb: 'true'\n", ":2: key 'b': expected true or false, got the string 'true'"},
        {"p: q\nd: nan\n", ":2: key 'd': expected a value in [0, 60] dB, got 'nan'"},
        {"p: q\nopen: 0\n", ":2: key 'open': expected a value in (0, 10], got '0'"},
        {"p: q\nunset: -999\n", ":2: key 'unset': expected a value in [-150, 0], got '-999'"},
        {"p: q\nms: 31\n", ":2: key 'ms': expected a value in [0, 30] s, got '31'"},
        {"p: q\ns: abcdefgh\n", ":2: key 's': expected a string of at most 7 characters, got 8 characters"},
        {"p: q\ns: {a: 1}\n", ":2: key 's': expected a string, got a map"},
        {"p: q\ne: top\n", ":2: key 'e': expected low, mid or high, got 'top'"},
        {"p: q\nc: 3\n", ":2: key 'c': expected low, mid or high, got '3'"},
        {"p: q\nsub: 3\n", ":2: key 'sub': expected a map, got a scalar"},
        {"p: q\nsub: {n: 0}\n", ":2: key 'sub.n': expected an integer in [1, 9], got '0'"},
        {"p: q\nsub: {m: 0}\n", ":2: key 'sub': unknown key 'm' (known: on, n)"},
        {"p: q\nzz: 1\n",
         ":2: unknown key 'zz' (known: b, i, u, i64, u64, d, f, open, unset, ms, s, p, e, c, sub)"},
        {"i: 1\n", ":1: key 'p': required key missing"},
        {"- 1\n", ":1: expected a map, got a list"},
    };
    all_t a;
    char msg[512];
    int bad = 0;
    (void)state;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        if (apply(cases[i].doc, &a, msg, sizeof msg) != TRK_E_FORMAT || strcmp(msg, cases[i].msg) != 0) {
            print_message("case %zu: '%s'\n", i, msg);
            bad++;
        }
    }
    assert_int_equal(bad, 0);
}

/* One row on its own, as the structural loaders use it. */
static void test_single_row(void **state)
{
    static const trkd_cfg_row_t row = {.key = "loss",
                                       .type = TRKD_CFG_DOUBLE,
                                       .size = sizeof(double),
                                       .min = 0,
                                       .max = 200,
                                       .flags = TRKD_CFG_REQUIRED,
                                       .unit = "dB"};
    char err[512] = "";
    const char *text = "m: {loss: 12.5}\nn: {}\nk: 300\n";
    trkd_doc_t *doc = NULL;
    trkd_ctx_t cx;
    double v = -1;
    (void)state;
    assert_int_equal(trkd_doc_parse("s.json", text, strlen(text), &doc, err, sizeof err), TRK_OK);
    cx.doc = doc;
    cx.err = err;
    cx.errlen = sizeof err;
    assert_int_equal(trkd_cfg_apply_row(&cx, &row, trkd_map_get(doc->root, "m"), &v), TRK_OK);
    assert_true(v == 12.5);
    assert_int_equal(trkd_cfg_apply_row(&cx, &row, trkd_map_get(doc->root, "n"), &v), TRK_E_FORMAT);
    assert_string_equal(err, "s.json:2: key 'n.loss': required key missing");
    assert_int_equal(trkd_cfg_apply_value(&cx, &row, trkd_map_get(doc->root, "k"), &v), TRK_E_FORMAT);
    assert_string_equal(err, "s.json:3: key 'k': expected a value in [0, 200] dB, got '300'");
    trkd_doc_free(doc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_values),
        cmocka_unit_test(test_defaults),
        cmocka_unit_test(test_messages),
        cmocka_unit_test(test_single_row),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
