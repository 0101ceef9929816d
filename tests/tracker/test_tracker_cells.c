/* The tracker's cell width: on a site of at most 65 535 cells the ring keeps cells in 16 bits
 * (trk_tracker_mem_size_site() is smaller than trk_tracker_mem_size()), on a larger site in 32.
 * Both layouts must track alike: the test site is run as it is (16 bits) and padded with
 * unreachable cells on another floor to 65 536 cells (32 bits), and every output of a noisy
 * walk must be bit for bit the same. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>

#include "trk/tracker.h"
#include "test_util.h"

#define PAD_CELLS 65536u

typedef struct run {
    void *buf, *sbuf;
    trk_tracker_t *t;
    trk_scratch_t *s;
    size_t size;
} run_t;

static void run_init(run_t *r, const trk_tracker_cfg_t *cfg, const trk_site_t *site)
{
    size_t ss;
    assert_int_equal(trk_tracker_mem_size_site(cfg, site, &r->size), TRK_OK);
    r->buf = malloc(r->size);
    assert_non_null(r->buf);
    assert_int_equal(trk_tracker_init(r->buf, r->size - 1, cfg, site, &r->t), TRK_E_NOMEM);
    assert_int_equal(trk_tracker_init(r->buf, r->size, cfg, site, &r->t), TRK_OK);
    assert_int_equal(trk_scratch_size(site, &ss), TRK_OK);
    r->sbuf = malloc(ss);
    assert_non_null(r->sbuf);
    assert_int_equal(trk_scratch_init(r->sbuf, ss, site, &r->s), TRK_OK);
}

static void run_free(run_t *r)
{
    free(r->buf);
    free(r->sbuf);
}

static void same_pos(const trk_position_t *a, const trk_position_t *b)
{
    assert_int_equal(a->cell, b->cell);
    assert_true(a->x == b->x && a->y == b->y);
    assert_true(a->cost == b->cost);
    assert_true(a->t == b->t);
    assert_true((isnan(a->heading) && isnan(b->heading)) || a->heading == b->heading);
}

static void test_sizes(void **state)
{
    synth_site_t s;
    trk_tracker_cfg_t cfg;
    size_t wide, narrow;
    (void)state;
    assert_int_equal(synth_build_test_site(&s), 0);
    trk_tracker_cfg_default(&cfg);
    assert_int_equal(trk_tracker_mem_size(&cfg, &wide), TRK_OK);
    assert_int_equal(trk_tracker_mem_size_site(&cfg, &s.site, &narrow), TRK_OK);
    /* 2 bytes less per ring entry ((L + 1) x MP) and per parent cell (MP), up to alignment */
    assert_true(wide - narrow >= 2u * ((size_t)cfg.lag + 2u) * cfg.max_paths - 16u);
    assert_int_equal(trk_tracker_mem_size_site(&cfg, NULL, &narrow), TRK_E_ARG);
    assert_int_equal(trk_tracker_mem_size_site(&cfg, &s.site, NULL), TRK_E_ARG);
    synth_free(&s);
}

static void test_wide_cells_track_alike(void **state)
{
    synth_site_t s;
    trk_site_t big;
    trk_cell_t *cells;
    int16_t *rss;
    uint32_t *off, c, k;
    trk_tracker_cfg_t cfg;
    run_t a, b;
    rng_t rng = {11};
    trk_position_t sa[TRK_TRACKER_MAX_LAG + 1], sb[TRK_TRACKER_MAX_LAG + 1];
    size_t wide;
    (void)state;
    assert_int_equal(synth_build_test_site(&s), 0);
    big = s.site;
    cells = malloc(PAD_CELLS * sizeof *cells);
    rss = malloc((size_t)PAD_CELLS * s.site.n_aps * sizeof *rss);
    off = malloc((PAD_CELLS + 1u) * sizeof *off);
    assert_true(cells && rss && off);
    memcpy(cells, s.site.cells, s.site.n_cells * sizeof *cells);
    memcpy(rss, s.site.rss, (size_t)s.site.n_cells * s.site.n_aps * sizeof *rss);
    memcpy(off, s.site.reach_off, (s.site.n_cells + 1u) * sizeof *off);
    for (c = s.site.n_cells; c < PAD_CELLS; c++) {
        /* far away on floor 1, unreachable, and a map no reading fits: never a candidate */
        cells[c].x = 1000.0f + (float)(c % 256u);
        cells[c].y = 1000.0f + (float)(c / 256u);
        cells[c].room = 0;
        cells[c].floor = 1;
        cells[c].flags = 0;
        for (k = 0; k < s.site.n_aps; k++)
            rss[(size_t)c * s.site.n_aps + k] = 1000; /* +10 dBm */
        off[c + 1u] = off[s.site.n_cells];
    }
    big.n_cells = PAD_CELLS;
    big.n_floors = 2;
    big.cells = cells;
    big.rss = rss;
    big.reach_off = off;
    trk_tracker_cfg_default(&cfg);
    assert_int_equal(trk_tracker_mem_size(&cfg, &wide), TRK_OK);
    run_init(&a, &cfg, &s.site);
    run_init(&b, &cfg, &big);
    assert_int_equal(b.size, wide);
    assert_true(a.size < b.size);
    for (k = 0; k < 80; k++) {
        trk_meas_t m;
        trk_update_out_t oa, ob;
        uint32_t i;
        float x = 0.5f + (float)(k % 20u) * 0.45f, y = (k / 20u) % 2u ? 5.5f : 0.5f;
        meas_at(&s, x, y, 4.0, &rng, (double)k, &m);
        memset(&oa, 0, sizeof oa);
        memset(&ob, 0, sizeof ob);
        oa.smoothed = sa;
        ob.smoothed = sb;
        oa.smoothed_cap = ob.smoothed_cap = TRK_TRACKER_MAX_LAG + 1;
        assert_int_equal(trk_tracker_update(a.t, a.s, &m, 1.0, &oa), TRK_OK);
        assert_int_equal(trk_tracker_update(b.t, b.s, &m, 1.0, &ob), TRK_OK);
        assert_int_equal(oa.has_rt, ob.has_rt);
        same_pos(&oa.rt, &ob.rt);
        same_pos(&oa.best, &ob.best);
        assert_int_equal(oa.n_smoothed, ob.n_smoothed);
        for (i = 0; i < oa.n_smoothed; i++)
            same_pos(&sa[i], &sb[i]);
        assert_int_equal(oa.n_paths, ob.n_paths);
        assert_int_equal(oa.n_clipped, ob.n_clipped);
    }
    {
        uint32_t na, nb, i;
        assert_int_equal(trk_tracker_flush(a.t, sa, TRK_TRACKER_MAX_LAG + 1, &na), TRK_OK);
        assert_int_equal(trk_tracker_flush(b.t, sb, TRK_TRACKER_MAX_LAG + 1, &nb), TRK_OK);
        assert_int_equal(na, nb);
        assert_true(na > 0);
        for (i = 0; i < na; i++)
            same_pos(&sa[i], &sb[i]);
    }
    run_free(&a);
    run_free(&b);
    free(cells);
    free(rss);
    free(off);
    synth_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sizes),
        cmocka_unit_test(test_wide_cells_track_alike),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
