/* Unit tests of an MQTT source's per-gateway state (daemon/trackd/gwtab.h): the clock mapping
 * of each gateway, silence and return, the table's bound, and the cross-gateway duplicate
 * filter. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "gwtab.h"

#define S 1000000 /* one second in us */
#define T0 (INT64_C(1700000000) * S)

static trkd_gwtab_t *prv_tab(int synced)
{
    trkd_gwtab_t *t = malloc(sizeof *t);
    assert_non_null(t);
    trkd_gwtab_init(t, synced, 2 * S);
    return t;
}

static void test_clock_map_per_gateway(void **st)
{
    trkd_gwtab_t *t = prv_tab(0);
    trkd_gw_t *a, *b;
    (void)st;

    a = trkd_gwtab_heard(t, "a", T0, NULL);
    b = trkd_gwtab_heard(t, "b", T0, NULL);
    assert_non_null(a);
    assert_non_null(b);
    /* before any message was sent: placed at arrival */
    assert_true(trkd_gwtab_map(t, a, T0 - 5 * S, T0) == T0);
    /* gateway a's clock is 3 s behind ours, b's 1 s ahead; the broker takes 2 ms at best */
    trkd_gwtab_sent(t, a, T0 - 3 * S, T0 + 2000);
    trkd_gwtab_sent(t, b, T0 + S, T0 + 2000);
    /* reports of the same instant land on the same tracker time, however long each of them
     * waited in its batch (here 60 and 10 ms before the message was sent) */
    assert_true(trkd_gwtab_map(t, a, T0 - 3 * S - 60000, T0 + 2000) == T0 - 58000);
    assert_true(trkd_gwtab_map(t, b, T0 + S - 60000, T0 + 2000) == T0 - 58000);
    assert_true(trkd_gwtab_map(t, a, T0 - 3 * S - 10000, T0 + 2000) == T0 - 8000);
    /* a slower delivery (40 ms) does not move the offset but by the creep (280 us over 140 ms) */
    trkd_gwtab_sent(t, a, T0 - 3 * S + 100000, T0 + 142000);
    assert_in_range(trkd_gwtab_map(t, a, T0 - 3 * S + 100000, T0 + 142000), T0 + 102000, T0 + 102300);
    /* a faster one (1 ms) lowers that gateway's offset only */
    trkd_gwtab_sent(t, a, T0 - 3 * S + 200000, T0 + 201000);
    assert_true(trkd_gwtab_map(t, a, T0 - 3 * S + 200000, T0 + 201000) == T0 + 201000);
    assert_true(trkd_gwtab_map(t, b, T0 + S + 200000, T0 + 210000) == T0 + 202000);
    /* never later than the tracker's clock */
    assert_true(trkd_gwtab_map(t, a, T0, T0 + 400000) <= T0 + 400000);
    /* a gateway rebooted with a clock 1 h off: re-seeded at once */
    trkd_gwtab_sent(t, b, T0 + INT64_C(3600) * S, T0 + 500000);
    assert_true(trkd_gwtab_map(t, b, T0 + INT64_C(3600) * S - 20000, T0 + 500000) == T0 + 480000);
    free(t);
}

static void test_clock_synced(void **st)
{
    trkd_gwtab_t *t = prv_tab(1);
    trkd_gw_t *a = trkd_gwtab_heard(t, "a", T0, NULL);
    (void)st;

    /* the gateway's time as it is: relative timing of gateways stays exact; the send
     * times do not matter */
    trkd_gwtab_sent(t, a, T0 - 3 * S, T0);
    assert_true(trkd_gwtab_map(t, a, T0 - 40000, T0) == T0 - 40000);
    assert_true(trkd_gwtab_map(t, a, T0 - 900000, T0) == T0 - 900000);
    /* a gateway clock ahead of ours is clamped */
    assert_true(trkd_gwtab_map(t, a, T0 + 5000, T0) == T0);
    free(t);
}

static void test_silence_and_return(void **st)
{
    trkd_gwtab_t *t = prv_tab(0);
    trkd_gw_t *a, *b, *g;
    int how = -1;
    (void)st;

    a = trkd_gwtab_heard(t, "a", T0, &how);
    assert_int_equal(how, 2); /* new */
    b = trkd_gwtab_heard(t, "b", T0, &how);
    assert_null(trkd_gwtab_silence(t, T0 + S));
    (void)trkd_gwtab_heard(t, "b", T0 + 1500000, &how);
    assert_int_equal(how, 0);
    /* a is silent after 2 s, reported once; b is not */
    g = trkd_gwtab_silence(t, T0 + 2 * S);
    assert_ptr_equal(g, a);
    assert_null(trkd_gwtab_silence(t, T0 + 2 * S + 1));
    assert_int_equal(a->silent, 1);
    assert_int_equal(a->silences, 1);
    /* b after its own 2 s */
    assert_ptr_equal(trkd_gwtab_silence(t, T0 + 3500000), b);
    /* a is heard again */
    assert_ptr_equal(trkd_gwtab_heard(t, "a", T0 + 4 * S, &how), a);
    assert_int_equal(how, 1);
    assert_int_equal(a->silent, 0);
    assert_int_equal(a->messages, 2);
    assert_null(trkd_gwtab_silence(t, T0 + 5 * S));
    assert_ptr_equal(trkd_gwtab_silence(t, T0 + 6 * S), a);
    assert_int_equal(a->silences, 2);
    free(t);
}

static void test_table_full(void **st)
{
    trkd_gwtab_t *t = prv_tab(0);
    char id[16];
    (void)st;

    for (unsigned i = 0; i < TRKD_GW_MAX; i++) {
        snprintf(id, sizeof id, "gw%u", i);
        assert_non_null(trkd_gwtab_heard(t, id, T0, NULL));
    }
    assert_null(trkd_gwtab_heard(t, "one-more", T0, NULL));
    assert_int_equal(t->refused, 1);
    /* known ones are still found */
    assert_non_null(trkd_gwtab_heard(t, "gw7", T0, NULL));
    assert_int_equal(t->n, TRKD_GW_MAX);
    free(t);
}

static trkd_rawrep_t prv_rep(uint32_t ap, uint64_t tag, int seq, int64_t t_dev)
{
    trkd_rawrep_t r = {.ap = ap,
                       .tag = tag,
                       .tag_mode = 16,
                       .rss_dbm = -60.0f,
                       .has_seq = seq >= 0,
                       .seq = (uint8_t)(seq >= 0 ? seq : 0),
                       .t_kind = t_dev >= 0 ? TRKD_RAWREP_T_DEVICE : TRKD_RAWREP_T_NONE,
                       .t_sniffer = t_dev >= 0 ? t_dev : 0};
    return r;
}

static void test_dedup(void **st)
{
    trkd_xdedup_t *d = malloc(sizeof *d);
    trkd_rawrep_t r;
    (void)st;

    assert_non_null(d);
    trkd_xdedup_init(d, 2 * S);
    /* the same AP's report of one packet via two gateways: sniffer time and all */
    r = prv_rep(14, 0x11f4, 7, 4938268);
    assert_int_equal(trkd_xdedup_check(d, &r, T0), 0);
    assert_int_equal(trkd_xdedup_check(d, &r, T0 + 30000), 1);
    /* another receiver's copy of the packet (same seq, 3 ms later on the sniffer): kept --
     * aggregator.combine decides about those */
    r = prv_rep(14, 0x11f4, 7, 4941268);
    assert_int_equal(trkd_xdedup_check(d, &r, T0 + 30000), 0);
    /* another AP, another tag: kept */
    r = prv_rep(13, 0x11f4, 7, 4938268);
    assert_int_equal(trkd_xdedup_check(d, &r, T0 + 30000), 0);
    r = prv_rep(14, 0x2201, 7, 4938268);
    assert_int_equal(trkd_xdedup_check(d, &r, T0 + 30000), 0);
    /* no sniffer time: (AP, tag, seq); consecutive sequence numbers are different packets */
    for (int s = 0; s < 256; s++) {
        r = prv_rep(11, 0x11f4, s, -1);
        assert_int_equal(trkd_xdedup_check(d, &r, T0 + s * 100000 / 256), 0);
    }
    r = prv_rep(11, 0x11f4, 200, -1);
    assert_int_equal(trkd_xdedup_check(d, &r, T0 + 200000), 1);
    /* beyond the horizon the sequence number has wrapped: a new packet */
    assert_int_equal(trkd_xdedup_check(d, &r, T0 + 200000 + 3 * S), 0);
    /* neither seq nor sniffer time: never called a copy */
    r = prv_rep(11, 0x11f4, -1, -1);
    assert_int_equal(trkd_xdedup_check(d, &r, T0), 0);
    assert_int_equal(trkd_xdedup_check(d, &r, T0), 0);
    free(d);
}

/* Many distinct reports at once: a false "copy" would drop a real reading. */
static void test_dedup_no_false_copies(void **st)
{
    trkd_xdedup_t *d = malloc(sizeof *d);
    unsigned copies = 0;
    (void)st;

    assert_non_null(d);
    trkd_xdedup_init(d, 2 * S);
    for (uint32_t ap = 1; ap <= 20; ap++)
        for (uint64_t tag = 1; tag <= 100; tag++)
            for (int s = 0; s < 20; s++) {
                trkd_rawrep_t r = prv_rep(ap, tag, s, -1);
                copies += (unsigned)trkd_xdedup_check(d, &r, T0 + s * 100000);
            }
    assert_int_equal(copies, 0);
    free(d);
}

/* A copy is found behind keys that expired in front of it in its neighbourhood. */
static void test_dedup_behind_expired(void **st)
{
    trkd_xdedup_t *d = malloc(sizeof *d);
    unsigned found = 0;
    (void)st;

    assert_non_null(d);
    trkd_xdedup_init(d, 2 * S);
    for (uint64_t tag = 0; tag < 6000; tag++) { /* most neighbourhoods get crowded */
        trkd_rawrep_t r = prv_rep(1, 0x1000 + tag, 1, -1);
        assert_int_equal(trkd_xdedup_check(d, &r, T0), 0);
    }
    for (uint64_t tag = 0; tag < 1500; tag++) { /* taken behind them, or over the oldest */
        trkd_rawrep_t r = prv_rep(2, 0x1000 + tag, 1, -1);
        assert_int_equal(trkd_xdedup_check(d, &r, T0 + 1500000), 0);
    }
    for (uint64_t tag = 0; tag < 1500; tag++) { /* the first 6000 expired; copies of the rest */
        trkd_rawrep_t r = prv_rep(2, 0x1000 + tag, 1, -1);
        found += (unsigned)trkd_xdedup_check(d, &r, T0 + 2500000);
    }
    assert_int_equal(found, 1500);
    free(d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_clock_map_per_gateway),
        cmocka_unit_test(test_clock_synced),
        cmocka_unit_test(test_silence_and_return),
        cmocka_unit_test(test_table_full),
        cmocka_unit_test(test_dedup),
        cmocka_unit_test(test_dedup_no_false_copies),
        cmocka_unit_test(test_dedup_behind_expired),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
