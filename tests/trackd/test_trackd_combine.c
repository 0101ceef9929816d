/* Unit tests of aggregator.combine (agg.h, trkd_combine_t): several receivers of one AP
 * reporting the same packet, in the window sums and through the registry. */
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
#define MS 1000
#define T0 (INT64_C(1700000000) * S)
#define GAP (5 * MS)

static float prv_rss(const trk_meas_t *m, uint32_t ap)
{
    for (unsigned i = 0; i < m->tags[0].n_aps; i++)
        if (m->tags[0].ap[i].ap_id == ap)
            return m->tags[0].ap[i].rss_dbm;
    fail_msg("AP %u not in the measurement", (unsigned)ap);
    return 0;
}

/* Without sequence numbers: copies within the gap of the packet's first reading are one
 * packet, whose strongest copy is averaged with the other packets. */
static void test_max_by_gap(void **st)
{
    static trkd_aggwin_t w;
    trkd_aggpool_t p;
    static trk_meas_t m;
    uint64_t ids[1] = {1};
    int merged = -1;
    (void)st;
    assert_int_equal(trkd_aggpool_init(&p, 2, 1), TRK_OK);
    trkd_aggwin_init(&w);
    trkd_aggwin_reset(&w, &p, 0);
    assert_int_equal(trkd_aggwin_add_packet(&w, &p, 0, 3, -60.0f, 10 * MS, 0, 0, GAP, 0, &merged), TRK_OK);
    assert_int_equal(merged, 0);
    assert_int_equal(trkd_aggwin_add_packet(&w, &p, 0, 3, -52.0f, 12 * MS, 0, 0, GAP, 0, &merged), TRK_OK);
    assert_int_equal(merged, 1); /* module 2, 2 ms later: the same packet, stronger */
    assert_int_equal(trkd_aggwin_add_packet(&w, &p, 0, 3, -70.0f, 14 * MS, 0, 0, GAP, 0, &merged), TRK_OK);
    assert_int_equal(merged, 1); /* a weaker third copy changes nothing */
    assert_int_equal(trkd_aggwin_add_packet(&w, &p, 0, 3, -58.0f, 310 * MS, 0, 0, GAP, 0, &merged), TRK_OK);
    assert_int_equal(merged, 0); /* the next advertising event */
    /* 6 ms after that packet's first reading: beyond the gap, a packet of its own */
    assert_int_equal(trkd_aggwin_add_packet(&w, &p, 0, 3, -64.0f, 316 * MS, 0, 0, GAP, 0, &merged), TRK_OK);
    assert_int_equal(merged, 0);
    /* another AP's copy at the same time is never merged */
    assert_int_equal(trkd_aggwin_add_packet(&w, &p, 0, 4, -80.0f, 12 * MS, 0, 0, GAP, 0, &merged), TRK_OK);
    assert_int_equal(merged, 0);
    assert_int_equal(trkd_aggwin_find(&w, &p, 0, 3)->n, 3);
    assert_int_equal(w.n_frames, 6);
    trkd_aggwin_meas(&w, &p, 1, ids, 0, 0.5, &m);
    assert_int_equal(m.tags[0].n_aps, 2);
    assert_float_equal(prv_rss(&m, 3), (-52.0f - 58.0f - 64.0f) / 3.0f, 1e-4);
    assert_float_equal(prv_rss(&m, 4), -80.0f, 1e-6);
    trkd_aggpool_free(&p);
}

/* With sequence numbers on both readings the number decides, whatever the times. */
static void test_max_by_seq(void **st)
{
    static trkd_aggwin_t w;
    trkd_aggpool_t p;
    static trk_meas_t m;
    uint64_t ids[1] = {1};
    int merged = -1;
    (void)st;
    assert_int_equal(trkd_aggpool_init(&p, 2, 1), TRK_OK);
    trkd_aggwin_init(&w);
    trkd_aggwin_reset(&w, &p, 0);
    assert_int_equal(trkd_aggwin_add_packet(&w, &p, 0, 3, -60.0f, 10 * MS, 1, 7, GAP, 0, &merged), TRK_OK);
    assert_int_equal(trkd_aggwin_add_packet(&w, &p, 0, 3, -50.0f, 40 * MS, 1, 7, GAP, 0, &merged), TRK_OK);
    assert_int_equal(merged, 1); /* 30 ms later but the same seq: a slower receiver */
    assert_int_equal(trkd_aggwin_add_packet(&w, &p, 0, 3, -66.0f, 41 * MS, 1, 8, GAP, 0, &merged), TRK_OK);
    assert_int_equal(merged, 0); /* 1 ms later but another seq: batched reads of two packets */
    /* a reading without a seq falls back to the gap from the last packet's first reading */
    assert_int_equal(trkd_aggwin_add_packet(&w, &p, 0, 3, -62.0f, 44 * MS, 0, 0, GAP, 0, &merged), TRK_OK);
    assert_int_equal(merged, 1);
    trkd_aggwin_meas(&w, &p, 1, ids, 0, 0.5, &m);
    assert_float_equal(prv_rss(&m, 3), (-50.0f - 62.0f) / 2.0f, 1e-4);
    trkd_aggpool_free(&p);
}

static void test_merge_only(void **st)
{
    static trkd_aggwin_t w;
    trkd_aggpool_t p;
    int merged = -1;
    (void)st;
    assert_int_equal(trkd_aggpool_init(&p, 2, 1), TRK_OK);
    trkd_aggwin_init(&w);
    trkd_aggwin_reset(&w, &p, 0);
    assert_int_equal(trkd_aggwin_add_packet(&w, &p, 0, 3, -60.0f, 0, 0, 0, GAP, 1, &merged), TRK_E_NOTFOUND);
    assert_int_equal(w.tag[0].n_aps, 0);
    assert_int_equal(trkd_aggwin_add_packet(&w, &p, 0, 3, -60.0f, 0, 0, 0, GAP, 0, NULL), TRK_OK);
    assert_int_equal(trkd_aggwin_add_packet(&w, &p, 0, 3, -61.0f, 100 * MS, 0, 0, GAP, 1, &merged),
                     TRK_E_NOTFOUND);
    assert_int_equal(merged, 0);
    assert_int_equal(trkd_aggwin_find(&w, &p, 0, 3)->n, 1);
    assert_int_equal(trkd_aggwin_add_packet(&w, &p, TRK_MAX_TAGS, 3, -60.0f, 0, 0, 0, GAP, 0, NULL),
                     TRK_E_ARG);
    trkd_aggpool_free(&p);
}

typedef struct {
    int n_meas;
    trk_meas_t meas[4];
} seen_t;

static void on_meas(void *u, trkd_entity_t *e, int64_t t, const trk_meas_t *m)
{
    seen_t *s = u;
    (void)e;
    (void)t;
    if (s->n_meas < 4)
        s->meas[s->n_meas] = *m;
    s->n_meas++;
}

static void prv_init(trkd_registry_t *r, seen_t *s, int combine)
{
    trkd_registry_cfg_t c;
    trkd_entity_cfg_t e;
    memset(&c, 0, sizeof c);
    memset(&e, 0, sizeof e);
    memset(s, 0, sizeof *s);
    snprintf(e.name, sizeof e.name, "tag");
    e.n_tags = 1;
    e.tags[0].key.tag = 1;
    e.tags[0].key.mode = 16;
    c.window_us = S;
    c.grace_us = 300000;
    c.timeout_us = 30 * S;
    c.dedup_us = 2 * S;
    c.combine = combine;
    c.packet_gap_us = GAP;
    c.n_entities = 1;
    c.entities = &e;
    assert_int_equal(trkd_registry_init(r, &c, on_meas, NULL, s), TRK_OK);
}

static trkd_frame_result_t prv_frame(trkd_registry_t *r, int has_seq, uint8_t seq, float rss, int64_t t)
{
    trkd_tagkey_t k = {1, 16};
    trkd_registry_advance(r, t);
    return trkd_registry_frame(r, k, 3, has_seq, seq, rss, t, t);
}

/* The same readings (two modules, no seq; one packet straddling a window boundary) under
 * both settings. */
static void test_registry_combine(void **st)
{
    static trkd_registry_t r;
    static seen_t s;
    (void)st;
    for (int mode = TRKD_COMBINE_MEAN; mode <= TRKD_COMBINE_MAX_PER_PACKET; mode++) {
        int max = mode == TRKD_COMBINE_MAX_PER_PACKET;
        prv_init(&r, &s, mode);
        assert_int_equal(prv_frame(&r, 0, 0, -70, T0 + 100 * MS), TRKD_FRAME_USED);
        assert_int_equal(prv_frame(&r, 0, 0, -60, T0 + 101 * MS), max ? TRKD_FRAME_MERGED : TRKD_FRAME_USED);
        assert_int_equal(prv_frame(&r, 0, 0, -66, T0 + 999 * MS), TRKD_FRAME_USED);
        /* module 2's copy of that packet lands 2 ms later, in the next window */
        assert_int_equal(prv_frame(&r, 0, 0, -64, T0 + 1001 * MS), max ? TRKD_FRAME_MERGED : TRKD_FRAME_USED);
        assert_int_equal(prv_frame(&r, 0, 0, -50, T0 + 1500 * MS), TRKD_FRAME_USED);
        trkd_registry_finish(&r);
        assert_int_equal(s.n_meas, 2);
        assert_float_equal(prv_rss(&s.meas[0], 3), max ? (-60.0f - 64.0f) / 2 : (-70.0f - 60.0f - 66.0f) / 3,
                           1e-4);
        assert_float_equal(prv_rss(&s.meas[1], 3), max ? -50.0f : (-64.0f - 50.0f) / 2, 1e-4);
        assert_int_equal(r.stats.merged, max ? 2 : 0);
        assert_int_equal(r.stats.used, max ? 3 : 5);
        trkd_registry_free(&r);
    }
}

/* With sequence numbers the duplicate filter would drop the second receiver's copy (same AP,
 * same seq): under max_per_packet it is merged instead, and a stronger copy wins. */
static void test_registry_seq_copies(void **st)
{
    static trkd_registry_t r;
    static seen_t s;
    (void)st;
    prv_init(&r, &s, TRKD_COMBINE_MEAN);
    assert_int_equal(prv_frame(&r, 1, 9, -70, T0 + 100 * MS), TRKD_FRAME_USED);
    assert_int_equal(prv_frame(&r, 1, 9, -60, T0 + 120 * MS), TRKD_FRAME_DUPLICATE);
    trkd_registry_finish(&r);
    assert_float_equal(prv_rss(&s.meas[0], 3), -70.0f, 1e-6); /* mean: the first copy only */
    trkd_registry_free(&r);

    prv_init(&r, &s, TRKD_COMBINE_MAX_PER_PACKET);
    assert_int_equal(prv_frame(&r, 1, 9, -70, T0 + 100 * MS), TRKD_FRAME_USED);
    assert_int_equal(prv_frame(&r, 1, 9, -60, T0 + 120 * MS), TRKD_FRAME_MERGED);
    assert_int_equal(prv_frame(&r, 1, 10, -80, T0 + 400 * MS), TRKD_FRAME_USED);
    /* an old seq that is not the last packet is still a duplicate */
    assert_int_equal(prv_frame(&r, 1, 9, -40, T0 + 500 * MS), TRKD_FRAME_DUPLICATE);
    trkd_registry_finish(&r);
    assert_float_equal(prv_rss(&s.meas[0], 3), (-60.0f - 80.0f) / 2, 1e-4);
    assert_int_equal(r.stats.duplicate, 1);
    assert_int_equal(r.stats.merged, 1);
    trkd_registry_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_max_by_gap),          cmocka_unit_test(test_max_by_seq),
        cmocka_unit_test(test_merge_only),          cmocka_unit_test(test_registry_combine),
        cmocka_unit_test(test_registry_seq_copies),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
