/* The body model in the tracker, on the simulated walk of body_sim.c (a small office and a
 * strong body model): entities without compensation are tracked bit for bit as before; a
 * missing or silent tag does not break the entity; 3 tags beat 1 and compensation beats
 * none (fixed seeds; the ordering of mean errors is asserted, not the values). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>
#include "trk/body.h"
#include "body_sim.h"
#include "../tracker/test_util.h"

#define N_SEEDS 4

static synth_site_t g_site;
static trk_meas_t g_meas[SIM_MAX_STEPS];
static float g_truth[SIM_MAX_STEPS][3];

static int setup(void **state)
{
    (void)state;
    return sim_build_site(&g_site);
}

static int teardown(void **state)
{
    (void)state;
    synth_free(&g_site);
    return 0;
}

typedef struct run_out {
    trk_position_t rt[SIM_MAX_STEPS];
    trk_position_t sm[SIM_MAX_STEPS + TRK_TRACKER_DEFAULT_LAG + 1];
    uint32_t n_rt, n_sm;
} run_out_t;

/* Runs g_meas[0..n) through a tracker with cfg (and body, if not NULL). */
static void run(const trk_tracker_cfg_t *cfg, trk_body_t *body, uint32_t n, run_out_t *o)
{
    size_t tsz, ssz;
    void *tb, *sb;
    trk_tracker_t *t;
    trk_scratch_t *s;
    uint32_t k, extra;
    memset(o, 0, sizeof(*o));
    assert_int_equal(trk_tracker_mem_size(cfg, &tsz), TRK_OK);
    assert_int_equal(trk_scratch_size(&g_site.site, &ssz), TRK_OK);
    tb = malloc(tsz);
    sb = malloc(ssz);
    assert_non_null(tb);
    assert_non_null(sb);
    assert_int_equal(trk_tracker_init(tb, tsz, cfg, &g_site.site, &t), TRK_OK);
    assert_int_equal(trk_scratch_init(sb, ssz, &g_site.site, &s), TRK_OK);
    for (k = 0; k < n; k++) {
        trk_update_out_t out;
        memset(&out, 0, sizeof(out));
        out.smoothed = &o->sm[o->n_sm];
        out.smoothed_cap = cfg->lag + 1u;
        if (body != NULL)
            assert_int_equal(trk_body_prepare(body, &g_meas[k]), TRK_OK);
        assert_int_equal(trk_tracker_update(t, s, &g_meas[k], 1.0, &out), TRK_OK);
        if (body != NULL)
            trk_body_observe(body, &out);
        assert_true(out.has_rt);
        o->rt[o->n_rt++] = out.rt;
        o->n_sm += out.n_smoothed;
    }
    assert_int_equal(trk_tracker_flush(t, &o->sm[o->n_sm], cfg->lag + 1u, &extra), TRK_OK);
    o->n_sm += extra;
    free(tb);
    free(sb);
}

static void body3(trk_body_t *b)
{
    trk_body_init(b);
    assert_int_equal(trk_body_add_tag(b, 101, TRK_MOUNT_CHEST, NULL), TRK_OK);
    assert_int_equal(trk_body_add_tag(b, 102, TRK_MOUNT_BACK, NULL), TRK_OK);
    assert_int_equal(trk_body_add_tag(b, 103, TRK_MOUNT_RIGHT_WRIST, NULL), TRK_OK);
}

static void test_without_compensation_identical(void **state)
{
    static run_out_t ref, a, b;
    trk_tracker_cfg_t cfg0, cfg;
    trk_body_t body;
    sim_cfg_t sc;
    uint32_t n;
    (void)state;
    sim_cfg_default(&sc);
    n = sim_walk_meas(&g_site, &sc, g_meas, g_truth, SIM_MAX_STEPS);
    assert_true(n > 50);
    trk_tracker_cfg_default(&cfg0);
    run(&cfg0, NULL, n, &ref); /* the code path without any compensation */

    /* A body with no model and no offsets installs no hook. */
    body3(&body);
    cfg = cfg0;
    assert_int_equal(trk_body_install(&body, &cfg), TRK_OK);
    assert_null(cfg.comp_fn);
    run(&cfg, &body, n, &a);
    assert_int_equal(a.n_rt, ref.n_rt);
    assert_int_equal(a.n_sm, ref.n_sm);
    assert_memory_equal(a.rt, ref.rt, ref.n_rt * sizeof(trk_position_t));
    assert_memory_equal(a.sm, ref.sm, ref.n_sm * sizeof(trk_position_t));

    /* Through the hook with an all-zero term (o/u with a 0 dB range): still identical. */
    body3(&body);
    body.model = TRK_BODY_MODEL_OU;
    body.comp_db = 0.0f;
    cfg = cfg0;
    assert_int_equal(trk_body_install(&body, &cfg), TRK_OK);
    assert_non_null(cfg.comp_fn);
    run(&cfg, &body, n, &b);
    assert_int_equal(b.n_sm, ref.n_sm);
    assert_memory_equal(b.rt, ref.rt, ref.n_rt * sizeof(trk_position_t));
    assert_memory_equal(b.sm, ref.sm, ref.n_sm * sizeof(trk_position_t));

    /* And a real compensation does change the track (the comparison can fail). */
    body3(&body);
    body.model = TRK_BODY_MODEL_OU;
    body.tags[0].offset_db = -6.0f;
    cfg = cfg0;
    assert_int_equal(trk_body_install(&body, &cfg), TRK_OK);
    run(&cfg, &body, n, &b);
    assert_true(memcmp(b.rt, ref.rt, ref.n_rt * sizeof(trk_position_t)) != 0);
}

static double mean_err(const run_out_t *o, uint32_t n)
{
    double s = 0.0;
    uint32_t i;
    for (i = 0; i < o->n_sm; i++) {
        uint32_t k = (uint32_t)o->sm[i].t;
        assert_true(k < n);
        s += hypot(o->sm[i].x - g_truth[k][0], o->sm[i].y - g_truth[k][1]);
    }
    return s / o->n_sm;
}

static void test_missing_and_silent_tags(void **state)
{
    static run_out_t o;
    trk_tracker_cfg_t cfg;
    trk_body_t body;
    sim_cfg_t sc;
    uint32_t n, k;
    (void)state;
    sim_cfg_default(&sc);
    n = sim_walk_meas(&g_site, &sc, g_meas, g_truth, SIM_MAX_STEPS);
    /* The wrist tag (slot 2) drops out for 20 updates; the back tag (slot 1) misses every
     * third update, its slot taken by the wrist tag so slots do not keep their tags. */
    for (k = 20; k < 40; k++)
        g_meas[k].n_tags = 2;
    for (k = 0; k < n; k += 3) {
        g_meas[k].tags[1] = g_meas[k].tags[2];
        g_meas[k].n_tags = 2;
    }
    body3(&body);
    assert_int_equal(trk_body_add_tag(&body, 104, TRK_MOUNT_HAND, NULL), TRK_OK); /* never reports */
    body.model = TRK_BODY_MODEL_OU;
    trk_tracker_cfg_default(&cfg);
    assert_int_equal(trk_body_install(&body, &cfg), TRK_OK);
    run(&cfg, &body, n, &o); /* asserts an RT position at every update */
    assert_int_equal(o.n_sm, n);
    assert_true(mean_err(&o, n) < 3.0);
    assert_int_equal(trk_body_tag_flags(&body, 0), 0);
    assert_int_equal(trk_body_tag_flags(&body, 3), TRK_BODY_TAG_NEVER | TRK_BODY_TAG_MISSING);
    assert_int_equal(body.reports[0], n);
    assert_int_equal(body.reports[3], 0);
    for (k = 1; k <= 2; k++) {
        uint32_t want = 0, i, sl;
        for (i = 0; i < n; i++) {
            int seen = 0;
            for (sl = 0; sl < g_meas[i].n_tags; sl++) {
                seen |= g_meas[i].tags[sl].tag_id == 101u + k && g_meas[i].tags[sl].n_aps > 0;
            }
            want += (uint32_t)seen;
        }
        assert_true(want < n);
        assert_int_equal(body.reports[k], want);
    }
}

/* Mean over seeds of the smoothed mean error of one scenario. */
static double scenario(uint32_t mask, uint32_t model, int calibrate, double *heading_med)
{
    static sim_result_t r;
    double s = 0.0, h = 0.0;
    uint64_t seed;
    for (seed = 1; seed <= N_SEEDS; seed++) {
        sim_cfg_t c;
        sim_cfg_default(&c);
        c.seed = seed;
        c.tag_mask = mask;
        c.model = model;
        c.calibrate = calibrate;
        assert_int_equal(sim_run(&g_site, &c, &r), 0);
        s += sim_mean(r.err_sm, r.n);
        h += sim_pct(r.err_heading, r.n, 50.0);
    }
    if (heading_med != NULL)
        *heading_med = h / N_SEEDS;
    return s / N_SEEDS;
}

static void test_ordering(void **state)
{
    double one_none, three_none, one_comp, three_comp, one_off, hmed;
    (void)state;
    one_none = scenario(1, TRK_BODY_MODEL_NONE, 0, NULL);
    three_none = scenario(7, TRK_BODY_MODEL_NONE, 0, NULL);
    one_off = scenario(1, TRK_BODY_MODEL_NONE, 1, NULL);
    one_comp = scenario(1, TRK_BODY_MODEL_TABLE, 1, &hmed);
    three_comp = scenario(7, TRK_BODY_MODEL_TABLE, 1, NULL);
    print_message("mean error [m]: 1 tag %.2f, 3 tags %.2f; compensated: 1 tag %.2f (offset only %.2f),"
                  " 3 tags %.2f; median heading error %.0f deg\n",
                  one_none, three_none, one_comp, one_off, three_comp, hmed);
    assert_true(three_none < one_none); /* seed sec. 3.6.1 */
    assert_true(three_comp < one_comp);
    assert_true(one_comp < one_none); /* seed sec. 3.6.2 */
    assert_true(three_comp < three_none);
    assert_true(one_comp < one_off); /* the orientation term itself helps */
    assert_true(hmed < 70.0);        /* eq. 3.5 beats a random heading (median 90 deg) */
}

/* Eq. 3.5/3.6 on the tracker's own positions: walking east gives heading 0 once K positions
 * are known, standing still keeps it, turning north moves it to +90 deg; trk_body_observe()
 * hands the published heading to the compensation. */
static void test_heading_from_positions(void **state)
{
    static run_out_t o;
    trk_tracker_cfg_t cfg;
    trk_body_t body;
    uint32_t k, n = 0, a;
    float path[][2] = {{1.5f, 6.5f}, {2.5f, 6.5f}, {3.5f, 6.5f},  {4.5f, 6.5f}, {5.5f, 6.5f}, {6.5f, 6.5f},
                       {6.5f, 6.5f}, {6.5f, 6.5f}, {6.5f, 6.5f},  {6.5f, 6.5f}, {8.5f, 6.5f}, {8.5f, 7.5f},
                       {8.5f, 8.5f}, {8.5f, 9.5f}, {8.5f, 10.5f}, {8.5f, 11.5f}};
    (void)state;
    for (k = 0; k < sizeof(path) / sizeof(path[0]); k++) {
        uint32_t c = synth_cell_at(&g_site, path[k][0], path[k][1]);
        trk_meas_clear(&g_meas[k], 7, (double)k);
        for (a = 0; a < g_site.site.n_aps; a++) {
            (void)trk_meas_add(&g_meas[k], 0, 101, g_site.aps[a].id,
                               (float)g_site.rss[(size_t)c * g_site.site.n_aps + a] / TRK_RSS_SCALE);
        }
        n++;
    }
    trk_body_init(&body);
    assert_int_equal(trk_body_add_tag(&body, 101, TRK_MOUNT_CHEST, NULL), TRK_OK);
    cfg_classic(&cfg); /* noiseless map values, hard outputs: no compensation, exact cells */
    run(&cfg, &body, n, &o);
    for (k = 0; k < n; k++) {
        assert_true(hypotf(o.rt[k].x - path[k][0], o.rt[k].y - path[k][1]) < 1e-3f);
    }
    assert_true(isnan(o.rt[0].heading));
    for (k = 1; k <= 9; k++) {
        assert_true(fabsf(o.rt[k].heading) < 1e-6f); /* east, kept while standing (k >= 5) */
    }
    assert_true(fabsf(o.rt[n - 1].heading - 1.5707963f) < 1e-5f); /* north once K = 4 steps north */
    assert_true(body.heading == o.rt[n - 1].heading);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_without_compensation_identical),
        cmocka_unit_test(test_missing_and_silent_tags),
        cmocka_unit_test(test_ordering),
        cmocka_unit_test(test_heading_from_positions),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
