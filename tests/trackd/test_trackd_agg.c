/* Unit tests of the aggregator pieces and the entity registry (daemon/trackd). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "agg.h"
#include "registry.h"

#define S 1000000 /* one second in us */
#define T0 (INT64_C(1700000000) * S)

static void test_clock_min_latency(void **st)
{
    trkd_clocksync_t cs;
    (void)st;
    memset(&cs, 0, sizeof cs);
    /* device clock starts at 0 when the gateway says T0; first read has 40 ms latency */
    assert_int_equal(trkd_clocksync_map(&cs, 0, T0 + 40000), T0 + 40000);
    /* a read with 5 ms latency lowers the estimate */
    assert_int_equal(trkd_clocksync_map(&cs, 100000, T0 + 105000), T0 + 105000);
    /* a batch read late (50 ms) is placed at its device time + the best latency */
    assert_int_equal(trkd_clocksync_map(&cs, 200000, T0 + 250000), T0 + 205000 + 290);
    /* mapped times never pass the read time */
    assert_true(trkd_clocksync_map(&cs, 300000, T0 + 301000) <= T0 + 301000);
}

static void test_clock_reseed(void **st)
{
    trkd_clocksync_t cs;
    (void)st;
    memset(&cs, 0, sizeof cs);
    trkd_clocksync_map(&cs, 5000000, T0);
    /* the sniffer rebooted: its clock restarts near 0; the mapping follows at once */
    assert_int_equal(trkd_clocksync_map(&cs, 1000, T0 + S), T0 + S);
    assert_int_equal(trkd_clocksync_map(&cs, 101000, T0 + S + 100000), T0 + S + 100000);
}

static void test_dedup(void **st)
{
    trkd_dedup_t d;
    (void)st;
    memset(&d, 0, sizeof d);
    assert_int_equal(trkd_dedup_check(&d, 11, 7, T0, 2 * S), 0);
    assert_int_equal(trkd_dedup_check(&d, 11, 7, T0 + 3000, 2 * S), 1); /* same packet again */
    assert_int_equal(trkd_dedup_check(&d, 12, 7, T0 + 3000, 2 * S), 0); /* another AP heard it */
    assert_int_equal(trkd_dedup_check(&d, 11, 8, T0 + 100000, 2 * S), 0);
    assert_int_equal(trkd_dedup_check(&d, 11, 7, T0 + 26 * S, 2 * S), 0); /* seq wrapped: new packet */
}

/* Every ring position is checked, also after the ring wrapped, and the zeroed slots of a
 * fresh filter are no packets (AP id 0 among them). */
static void test_dedup_whole_ring(void **st)
{
    trkd_dedup_t d;
    (void)st;
    memset(&d, 0, sizeof d);
    assert_int_equal(trkd_dedup_check(&d, 0, 0, T0, 2 * S), 0);
    assert_int_equal(trkd_dedup_check(&d, 0, 0, T0 + 1000, 2 * S), 1);
    for (uint32_t a = 1; a < 2 * TRKD_DEDUP_RING + 5; a++)
        assert_int_equal(trkd_dedup_check(&d, a, (uint8_t)a, T0 + a * 1000, 2 * S), 0);
    for (uint32_t a = TRKD_DEDUP_RING + 5; a < 2 * TRKD_DEDUP_RING + 5; a++)
        assert_int_equal(trkd_dedup_check(&d, a, (uint8_t)a, T0 + 100000, 2 * S), 1);
    assert_int_equal(trkd_dedup_check(&d, TRKD_DEDUP_RING + 4, TRKD_DEDUP_RING + 4, T0 + 100000, 2 * S),
                     0); /* pushed out of the ring */
    assert_int_equal(trkd_dedup_check(&d, 2 * TRKD_DEDUP_RING + 4, 1, T0 + 100000, 2 * S), 0); /* other seq */
}

/* The sums do not depend on the order the APs come in: the same order packet after packet
 * (the guess of the next entry hits), another order (it misses), two tags interleaved, and a
 * window reused, whose recycled blocks still hold the old AP ids. */
static void test_window_any_order(void **st)
{
    static trkd_aggwin_t w;
    trkd_aggpool_t p;
    enum { N_AP = 3 * TRKD_AGG_BLOCK - 3 };
    uint32_t n[2][N_AP];
    double sum[2][N_AP];
    (void)st;
    memset(n, 0, sizeof n);
    memset(sum, 0, sizeof sum);
    assert_int_equal(trkd_aggpool_init(&p, 8, 0), TRK_OK);
    trkd_aggwin_init(&w);
    trkd_aggwin_reset(&w, &p, 0);
    for (uint32_t r = 0; r < 6; r++) {
        for (uint32_t i = 0; i < N_AP; i++) {
            /* in order twice, reversed, a stride of 7, then every other AP */
            uint32_t a = r < 2 ? i : r == 2 ? N_AP - 1 - i : r == 3 ? (i * 7) % N_AP : (2 * i + r) % N_AP;
            unsigned slot = (i + r) % 3 == 0;
            float v = -40.0f - (float)((a * 13 + r * 5) % 50);
            assert_int_equal(trkd_aggwin_add(&w, &p, slot, 100 + a, v), TRK_OK);
            n[slot][a]++;
            sum[slot][a] += v;
        }
    }
    for (unsigned slot = 0; slot < 2; slot++)
        for (uint32_t a = 0; a < N_AP; a++) {
            const trkd_aggap_t *e = trkd_aggwin_find(&w, &p, slot, 100 + a);
            if (n[slot][a] == 0) {
                assert_null(e);
                continue;
            }
            assert_non_null(e);
            assert_int_equal(e->n, n[slot][a]);
            assert_true(e->sum == sum[slot][a]);
        }
    trkd_aggwin_reset(&w, &p, 1);
    for (uint32_t r = 0; r < 2; r++)
        for (uint32_t a = 5; a < N_AP; a += 2)
            assert_int_equal(trkd_aggwin_add(&w, &p, 0, 100 + a, -50.0f), TRK_OK);
    for (uint32_t a = 0; a < N_AP; a++) {
        const trkd_aggap_t *e = trkd_aggwin_find(&w, &p, 0, 100 + a);
        if (a >= 5 && a % 2 == 1)
            assert_true(e != NULL && e->n == 2 && e->sum == -100.0);
        else
            assert_null(e);
    }
    assert_int_equal(w.tag[0].n_aps, (N_AP - 5 + 1) / 2);
    trkd_aggpool_free(&p);
}

static void test_window_mean_sorted(void **st)
{
    static trkd_aggwin_t w;
    static trk_meas_t m;
    trkd_aggpool_t p;
    uint64_t ids[1] = {0x11f4};
    (void)st;
    assert_int_equal(trkd_aggpool_init(&p, 4, 0), TRK_OK);
    trkd_aggwin_init(&w);
    trkd_aggwin_reset(&w, &p, 5);
    assert_int_equal(trkd_aggwin_add(&w, &p, 0, 12, -60.0f), TRK_OK);
    assert_int_equal(trkd_aggwin_add(&w, &p, 0, 12, -62.0f), TRK_OK);
    assert_int_equal(trkd_aggwin_add(&w, &p, 0, 11, -50.0f), TRK_OK);
    assert_int_equal(trkd_aggwin_add(&w, &p, 0, 13, -70.0f), TRK_OK);
    assert_int_equal(trkd_aggwin_add(&w, &p, TRK_MAX_TAGS, 13, -70.0f), TRK_E_ARG);
    assert_int_equal(p.n_free, 3); /* three sums of one tag: one block */
    trkd_aggwin_meas(&w, &p, 1, ids, 3, 12.5, &m);
    assert_int_equal(m.entity, 3);
    assert_int_equal(m.n_tags, 1);
    assert_int_equal(m.tags[0].n_aps, 3);
    assert_int_equal(m.tags[0].ap[0].ap_id, 11);
    assert_true(m.tags[0].ap[1].ap_id == 12 && m.tags[0].ap[1].rss_dbm == -61.0f);
    assert_int_equal(m.tags[0].ap[2].ap_id, 13);
    trkd_aggwin_reset(&w, &p, TRKD_WIN_NONE);
    assert_int_equal(p.n_free, 4);
    trkd_aggpool_free(&p);
}

static void test_window_keeps_strongest(void **st)
{
    static trkd_aggwin_t w;
    static trk_meas_t m;
    trkd_aggpool_t p;
    uint64_t ids[1] = {1};
    (void)st;
    assert_int_equal(trkd_aggpool_init(&p, trkd_aggpool_blocks(TRKD_AGG_MAX_APS), 0), TRK_OK);
    trkd_aggwin_init(&w);
    trkd_aggwin_reset(&w, &p, 0);
    for (uint32_t a = 0; a < TRK_MAX_MEAS_APS + 10; a++)
        assert_int_equal(trkd_aggwin_add(&w, &p, 0, 100 + a, -90.0f + (float)a), TRK_OK);
    trkd_aggwin_meas(&w, &p, 1, ids, 0, 0, &m);
    assert_int_equal(m.tags[0].n_aps, TRK_MAX_MEAS_APS);
    assert_int_equal(m.tags[0].ap[0].ap_id, 100 + TRK_MAX_MEAS_APS + 9);
    assert_int_equal(m.tags[0].ap[TRK_MAX_MEAS_APS - 1].ap_id, 110);
    trkd_aggpool_free(&p);
}

/* The shared pool: a sum needing a block when none is free is refused and counted, the
 * window keeps what it had, and blocks given back by a closed window are used again. */
static void test_window_pool_full(void **st)
{
    static trkd_aggwin_t w1, w2;
    static trk_meas_t m;
    trkd_aggpool_t p;
    uint64_t ids[2] = {1, 2};
    (void)st;
    assert_int_equal(trkd_aggpool_init(&p, 2, 0), TRK_OK);
    trkd_aggwin_init(&w1);
    trkd_aggwin_init(&w2);
    trkd_aggwin_reset(&w1, &p, 0);
    trkd_aggwin_reset(&w2, &p, 1);
    for (uint32_t a = 0; a < TRKD_AGG_BLOCK; a++)
        assert_int_equal(trkd_aggwin_add(&w1, &p, 0, a, -60.0f), TRK_OK);
    assert_int_equal(trkd_aggwin_add(&w1, &p, 1, 7, -61.0f), TRK_OK); /* tag 2: the last block */
    assert_int_equal(p.n_free, 0);
    assert_int_equal(trkd_aggwin_add(&w1, &p, 0, 99, -50.0f), TRK_E_NOMEM); /* a ninth AP of tag 1 */
    assert_int_equal(trkd_aggwin_add(&w2, &p, 0, 1, -50.0f), TRK_E_NOMEM);
    assert_int_equal(p.n_full, 2);
    assert_int_equal(trkd_aggwin_add(&w1, &p, 0, 3, -62.0f), TRK_OK); /* an AP it has: no block needed */
    assert_int_equal(w1.n_frames, 10);
    trkd_aggwin_meas(&w1, &p, 2, ids, 0, 0.5, &m);
    assert_int_equal(m.tags[0].n_aps, TRKD_AGG_BLOCK);
    assert_int_equal(m.tags[1].n_aps, 1);
    assert_null(trkd_aggwin_find(&w1, &p, 0, 99));
    assert_true(trkd_aggwin_find(&w1, &p, 0, 3)->n == 2);
    trkd_aggwin_reset(&w1, &p, TRKD_WIN_NONE);
    assert_int_equal(p.n_free, 2);
    assert_int_equal(p.min_free, 0);
    assert_int_equal(trkd_aggwin_add(&w2, &p, 0, 1, -50.0f), TRK_OK);
    assert_int_equal(trkd_aggwin_add_packet(&w2, &p, 0, 1, -50.0f, 0, 0, 0, 0, 0, NULL),
                     TRK_E_ARG); /* no packet records */
    trkd_aggpool_free(&p);
}

static void test_tagkey(void **st)
{
    trkd_tagkey_t k;
    char buf[32];
    (void)st;
    assert_int_equal(trkd_tagkey_parse("0x11f4", &k), TRK_OK);
    assert_true(k.mode == 16 && k.tag == 0x11f4);
    assert_int_equal(trkd_tagkey_parse("00:12:4b:00:01:02:03:04", &k), TRK_OK);
    assert_true(k.mode == 64 && k.tag == UINT64_C(0x00124b0001020304));
    trkd_tagkey_format(k, buf, sizeof buf);
    assert_string_equal(buf, "0x00124b0001020304");                       /* the one text form (trka/tag.h) */
    assert_int_equal(trkd_tagkey_parse("AA:bb:cc:dd:ee:0f", &k), TRK_OK); /* BLE */
    assert_true(k.mode == 48 && k.tag == UINT64_C(0xaabbccddee0f));
    trkd_tagkey_format(k, buf, sizeof buf);
    assert_string_equal(buf, "aa:bb:cc:dd:ee:0f");
    assert_int_equal(trkd_tagkey_parse("aabbccddee0f", &k), TRK_OK);
    assert_true(k.mode == 48 && k.tag == UINT64_C(0xaabbccddee0f));
    assert_int_equal(trkd_tagkey_parse("00124B0001020304", &k), TRK_OK);
    assert_int_equal(k.mode, 64);
    assert_int_equal(trkd_tagkey_parse("1234", &k), TRK_E_FORMAT); /* ambiguous without 0x */
    assert_int_equal(trkd_tagkey_parse("0x12345", &k), TRK_E_FORMAT);
    assert_int_equal(trkd_tagkey_parse("0:12:4b:00:01:02:03:04", &k), TRK_E_FORMAT);
    assert_int_equal(trkd_tagkey_parse("0xzz", &k), TRK_E_FORMAT);
}

/* Registry fixture: collects what the callbacks saw. */
typedef struct {
    int n_meas, n_drop;
    char last_entity[64];
    int64_t last_t;
    trk_meas_t last;
} seen_t;

static void on_meas(void *u, trkd_entity_t *e, int64_t t, const trk_meas_t *m)
{
    seen_t *s = u;
    s->n_meas++;
    snprintf(s->last_entity, sizeof s->last_entity, "%s", e->name);
    s->last_t = t;
    s->last = *m;
}

static void on_drop(void *u, trkd_entity_t *e)
{
    seen_t *s = u;
    (void)e;
    s->n_drop++;
}

static void prv_cfg(trkd_registry_cfg_t *c, trkd_entity_cfg_t *e, int unknown, unsigned max_unknown)
{
    memset(c, 0, sizeof *c);
    memset(e, 0, sizeof *e);
    snprintf(e->name, sizeof e->name, "bob");
    e->n_tags = 2;
    e->tags[0].key.tag = 0x2201;
    e->tags[0].key.mode = 16;
    e->tags[1].key.tag = 0x2202;
    e->tags[1].key.mode = 16;
    c->window_us = S;
    c->grace_us = 300000;
    c->timeout_us = 5 * S;
    c->dedup_us = 2 * S;
    c->track_unknown = unknown;
    c->max_unknown = max_unknown;
    c->n_entities = 1;
    c->entities = e;
}

static trkd_tagkey_t K(uint64_t t)
{
    trkd_tagkey_t k = {t, 16};
    return k;
}

static void test_registry_window_grace_late(void **st)
{
    static trkd_registry_t r;
    static seen_t s;
    trkd_registry_cfg_t c;
    trkd_entity_cfg_t e;
    (void)st;
    memset(&s, 0, sizeof s);
    prv_cfg(&c, &e, 0, 0);
    assert_int_equal(trkd_registry_init(&r, &c, on_meas, on_drop, &s), TRK_OK);
    assert_int_equal(trkd_registry_frame(&r, K(0x2201), 11, 1, 1, -50, T0 + 100000, T0 + 100000),
                     TRKD_FRAME_USED);
    assert_int_equal(trkd_registry_frame(&r, K(0x2202), 11, 1, 1, -70, T0 + 200000, T0 + 200000),
                     TRKD_FRAME_USED);
    assert_int_equal(trkd_registry_frame(&r, K(0x2201), 11, 1, 1, -50, T0 + 200000, T0 + 200000),
                     TRKD_FRAME_DUPLICATE);
    assert_int_equal(trkd_registry_frame(&r, K(0x9999), 11, 1, 1, -50, T0 + 200000, T0 + 200000),
                     TRKD_FRAME_UNKNOWN);
    /* window [T0, T0+1s) is still open during the grace: a late frame of it still counts */
    trkd_registry_advance(&r, T0 + S + 200000);
    assert_int_equal(s.n_meas, 0);
    assert_int_equal(trkd_registry_frame(&r, K(0x2201), 12, 1, 2, -60, T0 + 900000, T0 + S + 200000),
                     TRKD_FRAME_USED);
    trkd_registry_advance(&r, T0 + S + 300000);
    assert_int_equal(s.n_meas, 1);
    assert_string_equal(s.last_entity, "bob");
    assert_int_equal(s.last_t, T0 + S / 2);
    assert_int_equal(s.last.n_tags, 2);
    assert_int_equal(s.last.tags[0].n_aps, 2);
    assert_int_equal(s.last.tags[1].n_aps, 1);
    /* after the grace the same window is closed: late */
    assert_int_equal(trkd_registry_frame(&r, K(0x2201), 13, 1, 3, -60, T0 + 950000, T0 + S + 400000),
                     TRKD_FRAME_LATE);
    assert_int_equal(r.stats.late, 1);
    /* silence: dropped after the timeout */
    trkd_registry_advance(&r, T0 + 10 * S);
    assert_int_equal(s.n_drop, 1);
    trkd_registry_free(&r);
}

static void test_registry_unknown_bounded(void **st)
{
    static trkd_registry_t r;
    static seen_t s;
    trkd_registry_cfg_t c;
    trkd_entity_cfg_t e;
    (void)st;
    memset(&s, 0, sizeof s);
    prv_cfg(&c, &e, 1, 3);
    assert_int_equal(trkd_registry_init(&r, &c, on_meas, on_drop, &s), TRK_OK);
    for (uint64_t t = 0; t < 100; t++) {
        trkd_frame_result_t res = trkd_registry_frame(&r, K(0x5000 + t), 11, 1, 1, -50, T0, T0);
        assert_int_equal(res, t < 3 ? TRKD_FRAME_USED : TRKD_FRAME_UNKNOWN_FULL);
    }
    assert_int_equal(r.n_unknown, 3);
    trkd_registry_advance(&r, T0 + 2 * S);
    assert_int_equal(s.n_meas, 3);
    assert_string_equal(s.last_entity, "tag-0x5002");
    /* after their silence timeout the slots are free for new tags */
    trkd_registry_advance(&r, T0 + 10 * S);
    assert_int_equal(s.n_drop, 3);
    assert_int_equal(r.n_unknown, 0);
    assert_null(trkd_registry_lookup(&r, K(0x5000), NULL));
    assert_int_equal(trkd_registry_frame(&r, K(0x6000), 11, 1, 1, -50, T0 + 10 * S, T0 + 10 * S),
                     TRKD_FRAME_USED);
    assert_non_null(trkd_registry_lookup(&r, K(0x6000), NULL));
    /* the configured tags are still found after the deletions (hash backward shift) */
    assert_non_null(trkd_registry_lookup(&r, K(0x2201), NULL));
    assert_non_null(trkd_registry_lookup(&r, K(0x2202), NULL));
    trkd_registry_free(&r);
}

static void test_registry_duplicate_tag_rejected(void **st)
{
    static trkd_registry_t r;
    trkd_registry_cfg_t c;
    trkd_entity_cfg_t e[2];
    (void)st;
    prv_cfg(&c, &e[0], 0, 0);
    e[1] = e[0];
    snprintf(e[1].name, sizeof e[1].name, "eve");
    c.n_entities = 2;
    c.entities = e;
    assert_int_equal(trkd_registry_init(&r, &c, on_meas, on_drop, NULL), TRK_E_CONFIG);
    c.n_entities = 1;
    c.grace_us = 3 * S; /* grace must be shorter than NWIN-1 windows */
    assert_int_equal(trkd_registry_init(&r, &c, on_meas, on_drop, NULL), TRK_E_ARG);
}

static void test_registry_finish_order(void **st)
{
    static trkd_registry_t r;
    static seen_t s;
    trkd_registry_cfg_t c;
    trkd_entity_cfg_t e;
    (void)st;
    memset(&s, 0, sizeof s);
    prv_cfg(&c, &e, 0, 0);
    assert_int_equal(trkd_registry_init(&r, &c, on_meas, on_drop, &s), TRK_OK);
    trkd_registry_frame(&r, K(0x2201), 11, 0, 0, -50, T0 + 900000, T0 + 900000);
    trkd_registry_frame(&r, K(0x2201), 11, 0, 0, -52, T0 + S + 100000, T0 + S + 100000);
    assert_int_equal(trkd_registry_next_deadline(&r), T0 + S + 300000);
    trkd_registry_finish(&r);
    assert_int_equal(s.n_meas, 2);
    assert_int_equal(s.last_t, T0 + S + S / 2);
    assert_int_equal(s.n_drop, 1);
    trkd_registry_free(&r);
}

static int g_tag_events[3];
static void on_tag(void *u, const trkd_entity_t *e, unsigned slot, int state, int64_t now)
{
    (void)u;
    (void)e;
    (void)slot;
    (void)now;
    g_tag_events[state]++;
}

static void test_registry_tag_states(void **st)
{
    static trkd_registry_t r;
    trkd_registry_cfg_t c;
    trkd_entity_cfg_t e;
    (void)st;
    memset(g_tag_events, 0, sizeof g_tag_events);
    prv_cfg(&c, &e, 0, 0);
    assert_int_equal(trkd_registry_init(&r, &c, NULL, NULL, NULL), TRK_OK);
    trkd_registry_set_tag_fn(&r, on_tag);
    trkd_registry_advance(&r, T0);
    trkd_registry_frame(&r, K(0x2201), 11, 1, 1, -50, T0, T0);
    trkd_registry_frame(&r, K(0x2201), 11, 1, 2, -50, T0 + 100000, T0 + 100000);
    assert_int_equal(g_tag_events[0], 1);  /* reporting, once */
    trkd_registry_advance(&r, T0 + 6 * S); /* timeout 5 s: 0x2201 silent, 0x2202 never seen */
    assert_int_equal(g_tag_events[1], 1);
    assert_int_equal(g_tag_events[2], 1);
    trkd_registry_advance(&r, T0 + 8 * S); /* no repeats */
    assert_int_equal(g_tag_events[1] + g_tag_events[2], 2);
    trkd_registry_frame(&r, K(0x2201), 11, 1, 3, -50, T0 + 9 * S, T0 + 9 * S);
    assert_int_equal(g_tag_events[0], 2); /* reporting again */
    trkd_registry_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_clock_min_latency),
        cmocka_unit_test(test_clock_reseed),
        cmocka_unit_test(test_dedup),
        cmocka_unit_test(test_dedup_whole_ring),
        cmocka_unit_test(test_window_any_order),
        cmocka_unit_test(test_window_mean_sorted),
        cmocka_unit_test(test_window_keeps_strongest),
        cmocka_unit_test(test_window_pool_full),
        cmocka_unit_test(test_tagkey),
        cmocka_unit_test(test_registry_window_grace_late),
        cmocka_unit_test(test_registry_unknown_bounded),
        cmocka_unit_test(test_registry_duplicate_tag_rejected),
        cmocka_unit_test(test_registry_finish_order),
        cmocka_unit_test(test_registry_tag_states),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
