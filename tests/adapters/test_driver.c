/* The parser driver around the adapters: channel and options, pull mode (no callback) with
 * its finish, and the adapter table (names, lookup, descriptions). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "common.h"
#include "examples.h"
#include "trka/adapter.h"

static void test_set_channel_and_options(void **state)
{
    trka_parser_t p;
    sink_t s;
    const char *l = "received: 41885d3412ffff010068690000 power: -60\n";
    (void)state;
    memset(&s, 0, sizeof(s));
    assert_int_equal(trka_parser_init(&p, trka_adapter_find("nrf"), sink_fn, &s), TRK_OK);
    assert_int_equal(trka_parser_set_channel(&p, 27), TRK_E_ARG);
    assert_int_equal(trka_parser_set_channel(&p, 20), TRK_OK);
    assert_int_equal(trka_parser_set_options(&p, 0x80), TRK_E_ARG);
    assert_int_equal(trka_parser_feed(&p, (const uint8_t *)l, strlen(l)), TRK_OK);
    assert_int_equal(s.n, 1);
    assert_int_equal(s.f[0].has_channel, 1);
    assert_int_equal(s.f[0].channel, 20);
}

static void test_pull_api(void **state)
{
    trka_parser_t p;
    trka_frame_t out[TRKA_MAX_FRAMES_PER_PACKET];
    uint8_t in[sizeof(nd1) * 20];
    size_t i, off = 0, got = 0, used, n;
    (void)state;
    for (i = 0; i < 20; i++) {
        memcpy(in + i * sizeof(nd1), nd1, sizeof(nd1));
    }
    assert_int_equal(trka_parser_init(&p, trka_adapter_find("node"), NULL, NULL), TRK_OK);
    assert_int_equal(trka_parser_feed(&p, in, 1), TRK_E_STATE);
    assert_int_equal(trka_parser_pull(&p, in, 1, &used, out, 3, &n), TRK_E_ARG);
    while (off < sizeof(in)) {
        assert_int_equal(trka_parser_pull(&p, in + off, sizeof(in) - off, &used, out, N(out), &n), TRK_OK);
        for (i = 0; i < n; i++) {
            assert_frame_eq(&nd_want[(got + i) % 2], &out[i]);
        }
        got += n;
        off += used;
    }
    do {
        assert_int_equal(trka_parser_pull(&p, NULL, 0, &used, out, N(out), &n), TRK_OK);
        got += n;
    } while (n > 0);
    assert_int_equal(got, 40);
    assert_int_equal(p.counters.frames_good, 40);
    assert_true(trka_parser_size() == sizeof(trka_parser_t));
}

static void test_pull_finish(void **state)
{
    trka_parser_t p;
    trka_frame_t out[TRKA_MAX_FRAMES_PER_PACKET];
    const char *csv = "t,ap,tag,rssi\n1,2,0x1,-50\n3,4,0x2,-60"; /* no final newline */
    size_t used, n;
    (void)state;
    assert_int_equal(trka_parser_init(&p, trka_adapter_find("csv"), NULL, NULL), TRK_OK);
    assert_int_equal(trka_parser_pull(&p, (const uint8_t *)csv, strlen(csv), &used, out, N(out), &n), TRK_OK);
    assert_int_equal(used, strlen(csv));
    assert_int_equal(n, 1);
    assert_int_equal(trka_parser_pull_finish(&p, out, N(out), &n), TRK_OK);
    assert_int_equal(n, 1);
    assert_int_equal(out[0].tag, 2);
    assert_int_equal(out[0].ap, 4);
    assert_int_equal(trka_parser_pull_finish(&p, out, N(out), &n), TRK_OK);
    assert_int_equal(n, 0);
    assert_int_equal(trka_parser_pull_finish(&p, out, 2, &n), TRK_E_ARG);
}

static void test_lookup(void **state)
{
    static const char *names[] = {"nrf", "sensniff", "ti", "xbee", "xbee2", "node", "candump", "csv"};
    size_t i;
    (void)state;
    assert_int_equal(trka_adapter_count(), N(names));
    for (i = 0; i < N(names); i++) {
        const trka_adapter_t *a = trka_adapter_find(names[i]);
        assert_non_null(a);
        assert_ptr_equal(a, trka_adapter_at(i));
        assert_string_equal(trka_adapter_name(a), names[i]);
        assert_true(strlen(trka_adapter_description(a)) > 0);
    }
    assert_null(trka_adapter_find("NRF"));
    assert_null(trka_adapter_find(NULL));
    assert_null(trka_adapter_at(N(names)));
    assert_string_equal(trka_adapter_name(NULL), "");
    assert_int_equal(trka_parser_init(NULL, trka_adapter_at(0), NULL, NULL), TRK_E_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_set_channel_and_options),
        cmocka_unit_test(test_pull_api),
        cmocka_unit_test(test_pull_finish),
        cmocka_unit_test(test_lookup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
