/* The csv adapter's ids (docs/adapters.md, "csv"): tags as BLE device addresses (six octets or
 * 12 hex digits, Bluetooth Core Spec. Vol 6 Part B 1.3) next to 802.15.4 short and extended
 * addresses, APs by name through trka_parser_set_ap_names() (site JSON aps[].name), and bad
 * rows that name the column and the value. Every case is fed whole and split at every byte. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "trka/adapter.h"

#define MAXF 4

typedef struct ccase {
    const char *in;
    uint64_t good, bad;
    struct {
        uint64_t tag;
        uint8_t mode;
        uint32_t ap;
    } w[MAXF];
    const char *detail; /* trka_parser_error_detail() after the input, "" when none */
} ccase_t;

static const trka_ap_name_t k_names[] = {{"hall-north", 12}, {"kitchen", 14}};

static const ccase_t k_cases[] = {
    {"t,ap,tag,rssi\n1,kitchen,aa:bb:cc:dd:ee:ff,-50\n2,hall-north,AABBCCDDEE01,-51\n"
     "3,13,0x11f4,-52\n",
     3,
     0,
     {{0xAABBCCDDEEFFu, 48, 14}, {0xAABBCCDDEE01u, 48, 12}, {0x11F4, 16, 13}},
     ""},
    {"t,ap,tag,rssi\n1,attic,0x1,-50\n2,12,0x2,-50\n", 1, 1, {{0x2, 16, 12}}, "column 2 (ap): 'attic'"},
    {"t,ap,tag,rssi\n1,Kitchen,0x1,-50\n", 0, 1, {{0}}, "column 2 (ap): 'Kitchen'"},
    {"tag,rssi,t,ap\naa:bb:cc:dd:ee,-50,1,12\n", 0, 1, {{0}}, "column 1 (tag): 'aa:bb:cc:dd:ee'"},
    {"t,ap,tag,rssi\n1,12,0x1,loud\n", 0, 1, {{0}}, "column 4 (rssi): 'loud'"},
    {"t,ap,tag,rssi\n1,12,,-50\n", 0, 1, {{0}}, "no value in column tag"},
    {"t,ap,tag,rssi\n1,12,0x123456789abcdef0123456789,-50\n",
     0,
     1,
     {{0}},
     "column 3 (tag): '0x123456789abcdef012...'"},
};

typedef struct got {
    size_t n;
    trka_frame_t f[MAXF];
} got_t;

static void on_frame(void *user, const trka_frame_t *f)
{
    got_t *g = user;
    if (g->n < MAXF) {
        g->f[g->n] = *f;
    }
    g->n++;
}

static void test_csv_ids(void **state)
{
    size_t i, cut, j;
    (void)state;
    for (i = 0; i < sizeof k_cases / sizeof k_cases[0]; i++) {
        const ccase_t *c = &k_cases[i];
        size_t n = strlen(c->in);
        for (cut = 0; cut <= n; cut++) {
            trka_parser_t p;
            got_t g;
            trka_counters_t k;
            memset(&g, 0, sizeof g);
            assert_int_equal(trka_parser_init(&p, trka_adapter_find("csv"), on_frame, &g), TRK_OK);
            assert_int_equal(trka_parser_set_ap_names(&p, k_names, 2), TRK_OK);
            assert_int_equal(trka_parser_feed(&p, (const uint8_t *)c->in, cut), TRK_OK);
            assert_int_equal(trka_parser_feed(&p, (const uint8_t *)c->in + cut, n - cut), TRK_OK);
            assert_int_equal(trka_parser_finish(&p), TRK_OK);
            assert_int_equal(trka_parser_counters(&p, &k), TRK_OK);
            if (k.frames_good != c->good || k.frames_bad != c->bad) {
                print_error("case %zu split %zu: good %llu bad %llu\n", i, cut,
                            (unsigned long long)k.frames_good, (unsigned long long)k.frames_bad);
                fail();
            }
            for (j = 0; j < g.n && j < MAXF; j++) {
                assert_int_equal(g.f[j].tag, c->w[j].tag);
                assert_int_equal(g.f[j].tag_mode, c->w[j].mode);
                assert_int_equal(g.f[j].ap, c->w[j].ap);
                assert_int_equal(g.f[j].has_ap, 1);
            }
            assert_string_equal(trka_parser_error_detail(&p), c->detail);
        }
    }
}

/* Without a table a name is no AP; NULL with entries is refused. */
static void test_csv_no_names(void **state)
{
    static const char in[] = "t,ap,tag,rssi\n1,kitchen,0x1,-50\n";
    trka_parser_t p;
    got_t g;
    trka_counters_t k;
    (void)state;
    memset(&g, 0, sizeof g);
    assert_int_equal(trka_parser_init(&p, trka_adapter_find("csv"), on_frame, &g), TRK_OK);
    assert_int_equal(trka_parser_set_ap_names(&p, NULL, 1), TRK_E_ARG);
    assert_int_equal(trka_parser_set_ap_names(&p, NULL, 0), TRK_OK);
    assert_int_equal(trka_parser_feed(&p, (const uint8_t *)in, sizeof in - 1), TRK_OK);
    assert_int_equal(trka_parser_counters(&p, &k), TRK_OK);
    assert_int_equal(k.frames_bad, 1);
    assert_string_equal(trka_parser_error_detail(&p), "column 2 (ap): 'kitchen'");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_csv_ids),
        cmocka_unit_test(test_csv_no_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
