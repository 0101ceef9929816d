/* Node-to-node calibration (trk/n2n.h, issue 14 item 5): planted AP parameters recovered. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "trk/n2n.h"
#include "trk/plan.h"
#include "trk/radio.h"
#include "learn_fixture.h"

static const float k_off[LF_APS] = {3.5f, -2.0f, 0.0f, 6.25f, -4.5f};
static const float k_dg[LF_APS] = {0.4f, -0.3f, 0.0f, 0.25f, 0.5f};

static float dist3(const trk_site_t *s, uint32_t r, float x, float y, float z)
{
    const trk_ap_t *a = &s->aps[r];
    float dx = x - a->x, dy = y - a->y, dz = z - a->z;
    (void)s;
    return sqrtf(dx * dx + dy * dy + dz * dz);
}

static uint16_t node_room(const trk_site_t *s, uint32_t t)
{
    uint32_t c = trk_site_cell_at(s, 0, s->aps[t].x, s->aps[t].y);
    assert_true(c != TRK_CELL_NONE);
    return s->cells[c].room;
}

/* Planted residual of receiver r hearing node t: the AP's level and slope ... */
static float plant_ap(const trk_site_t *s, uint32_t r, uint32_t t)
{
    const trk_ap_t *at = &s->aps[t];
    return k_off[r] - 10.0f * k_dg[r] * log10f(dist3(s, r, at->x, at->y, at->z));
}

/* ... or the deviation of the transmitter's room for this receiver. */
static float plant_room(const trk_site_t *s, uint32_t r, uint32_t t)
{
    return lf_planted(node_room(s, t), r);
}

/* Every AP hears every other `reps` times: model + planted residual + noise. */
static void feed(trk_n2n_t *n, const trk_site_t *s, uint32_t reps, float noise_db,
                 float (*plant)(const trk_site_t *, uint32_t, uint32_t))
{
    uint32_t r, t, k, seed = 99u;
    for (r = 0; r < s->n_aps; r++)
        for (t = 0; t < s->n_aps; t++) {
            float model;
            const trk_ap_t *at = &s->aps[t];
            if (r == t)
                continue;
            assert_int_equal(trk_site_model_rss(s, r, at->x, at->y, at->z, at->floor, &model), TRK_OK);
            model += plant(s, r, t);
            for (k = 0; k < reps; k++) {
                seed = seed * 1664525u + 1013904223u;
                assert_int_equal(trk_n2n_add(n, s->aps[r].id, at->id,
                                             model + noise_db * ((float)(seed >> 8) / 16777216.0f - 0.5f)),
                                 TRK_OK);
            }
        }
}

/* The fixture site and an empty accumulator on it (free *buf, lf_site_free()). */
static trk_n2n_t *open_acc(lf_site_t *s, void **buf, size_t *need)
{
    trk_n2n_t *n = NULL;
    assert_int_equal(lf_site_build(s), 0);
    assert_int_equal(trk_n2n_size(&s->store.site, need), TRK_OK);
    *buf = malloc(*need);
    assert_non_null(*buf);
    assert_int_equal(trk_n2n_init(*buf, *need, &s->store.site, &n), TRK_OK);
    return n;
}

static void test_recovers_planted_parameters(void **state)
{
    lf_site_t s;
    const trk_site_t *site;
    size_t need;
    void *buf;
    trk_n2n_t *n;
    trk_n2n_cfg_t cfg;
    trk_n2n_fit_t fit[LF_APS];
    uint32_t nf = 0, a;
    (void)state;
    n = open_acc(&s, &buf, &need);
    site = &s.store.site;
    /* 20 readings per pair with +-1 dB of noise. */
    feed(n, site, 20, 2.0f, plant_ap);
    assert_int_equal(trk_n2n_count(n), 20u * LF_APS * (LF_APS - 1));
    /* Defaults: a slope needs 5 nodes and each AP hears 4, so every AP gets an offset only. */
    trk_n2n_cfg_default(&cfg);
    assert_int_equal(trk_n2n_fit(n, &cfg, fit, &nf), TRK_OK);
    assert_int_equal(nf, LF_APS);
    for (a = 0; a < LF_APS; a++) {
        assert_int_equal(fit[a].fitted, 1);
        assert_int_equal(fit[a].slope, 0);
        assert_int_equal(fit[a].n_nodes, LF_APS - 1);
        assert_true(fit[a].dgamma == 0.0f);
    }
    /* With slopes: 4 nodes per AP suffice. The corner APs hear the others at 5-12 m (> 0.15
     * decades apart); the centre AP (index 4) hears all four at 5.1-6.5 m: no slope can be
     * seen, and its offset is the mean residual. */
    cfg.min_slope_nodes = 4;
    cfg.min_log_spread = 0.15f;
    assert_int_equal(trk_n2n_fit(n, &cfg, fit, &nf), TRK_OK);
    for (a = 0; a < 4; a++) {
        assert_int_equal(fit[a].slope, 1);
        assert_true(fabsf(fit[a].offset_db - k_off[a]) < 0.6f);
        assert_true(fabsf(fit[a].dgamma - k_dg[a]) < 0.1f);
        assert_true(fit[a].rmse_db < 0.5f);
    }
    {
        float mean = 0.0f;
        uint32_t t;
        for (t = 0; t < 4; t++)
            mean += (k_off[4] - 10.0f * k_dg[4] *
                                    log10f(dist3(site, 4, site->aps[t].x, site->aps[t].y, site->aps[t].z))) /
                    4.0f;
        assert_int_equal(fit[4].slope, 0);
        assert_true(fabsf(fit[4].offset_db - mean) < 0.3f);
    }
    /* The corrected map holds the planted parameters at every cell (APs with a slope fit). */
    {
        int16_t *rss = malloc((size_t)site->n_cells * LF_APS * sizeof *rss);
        uint32_t c;
        float worst = 0.0f;
        assert_non_null(rss);
        assert_int_equal(trk_n2n_apply(site, fit, NULL, rss), TRK_OK);
        for (c = 0; c < site->n_cells; c++)
            for (a = 0; a < 4; a++) {
                float d = dist3(site, a, site->cells[c].x, site->cells[c].y, site->plan->radio.rx_height_m);
                float want = (float)trk_site_rss_raw(site, c, (uint16_t)a) / TRK_RSS_SCALE + k_off[a] -
                             10.0f * k_dg[a] * log10f(d);
                float got = (float)rss[(size_t)c * LF_APS + a] / TRK_RSS_SCALE;
                if (fabsf(got - want) > worst)
                    worst = fabsf(got - want);
            }
        /* Fit errors of ~0.1 in slope over 1..12 m are ~1 dB at most. */
        assert_true(worst < 1.5f);
        assert_int_equal(trk_n2n_apply(site, fit, NULL, (int16_t *)(uintptr_t)site->rss), TRK_E_ARG);
        free(rss);
    }
    /* Too few readings per pair: nothing fitted. */
    cfg.min_reports = 21;
    assert_int_equal(trk_n2n_fit(n, &cfg, fit, &nf), TRK_OK);
    assert_int_equal(nf, 0);
    assert_int_equal(fit[0].fitted, 0);
    assert_true(isnan(fit[0].rmse_db));
    /* Unknown ids and self-reception are not counted. */
    assert_int_equal(trk_n2n_add(n, 101, 9999, -60.0f), TRK_E_NOTFOUND);
    assert_int_equal(trk_n2n_add(n, 101, 101, -60.0f), TRK_E_NOTFOUND);
    assert_int_equal(trk_n2n_add(n, 101, 102, NAN), TRK_E_ARG);
    assert_int_equal(trk_n2n_count(n), 20u * LF_APS * (LF_APS - 1));
    assert_int_equal(trk_n2n_init(buf, need - 1, site, &n), TRK_E_NOMEM);
    cfg.min_slope_nodes = 2;
    assert_int_equal(trk_n2n_fit(n, &cfg, fit, &nf), TRK_E_ARG);
    free(buf);
    lf_site_free(&s);
}

/* Nodes in rooms are room-level survey points: a planted per-(transmitter's room, receiver)
 * deviation is recovered where a node other than the receiver sits in the room; NaN where
 * none does; and the corrected map carries it in those rooms. */
static void test_room_offsets(void **state)
{
    lf_site_t s;
    const trk_site_t *site;
    size_t need;
    void *buf;
    trk_n2n_t *n;
    trk_n2n_cfg_t cfg;
    trk_n2n_fit_t fit[LF_APS];
    float room_off[LF_ROOMS * LF_APS];
    uint32_t r, t, k, set = 0;
    (void)state;
    n = open_acc(&s, &buf, &need);
    site = &s.store.site;
    /* APs 101..104 in rooms a, b, c, d; AP 105 at (6.5, 4.5) in d. */
    assert_int_equal(node_room(site, 0), 0);
    assert_int_equal(node_room(site, 3), 3);
    assert_int_equal(node_room(site, 4), 3);
    feed(n, site, 4, 0.0f, plant_room);
    trk_n2n_cfg_default(&cfg);
    assert_int_equal(trk_n2n_room_offsets(n, &cfg, room_off, &set), TRK_OK);
    for (r = 0; r < LF_APS; r++)
        for (k = 0; k < LF_ROOMS; k++) {
            int others = 0;
            for (t = 0; t < LF_APS; t++)
                others += t != r && node_room(site, t) == k;
            if (others)
                assert_true(fabsf(room_off[k * LF_APS + r] - lf_planted(k, r)) < 1e-3f);
            else
                assert_true(isnan(room_off[k * LF_APS + r]));
        }
    /* 4 rooms x 5 APs, minus each of APs 101..103 alone in its room: 17 pairs. */
    assert_int_equal(set, 17);
    assert_int_equal(trk_n2n_fit(n, &cfg, fit, NULL), TRK_OK);
    {
        int16_t *rss = malloc((size_t)site->n_cells * LF_APS * sizeof *rss);
        uint32_t c;
        assert_non_null(rss);
        assert_int_equal(trk_n2n_apply(site, fit, room_off, rss), TRK_OK);
        for (c = 0; c < site->n_cells; c++) {
            uint16_t rm = site->cells[c].room;
            /* Room b seen by AP 105 (index 4): node 102 sits there. */
            if (rm == 1) {
                float got =
                    (float)(rss[(size_t)c * LF_APS + 4] - trk_site_rss_raw(site, c, 4)) / TRK_RSS_SCALE;
                assert_true(fabsf(got - lf_planted(1, 4)) <= 0.011f);
            }
            /* Room a seen by AP 101 itself: no other node there, the AP's fit applies. */
            if (rm == 0) {
                float got = (float)(rss[(size_t)c * LF_APS] - trk_site_rss_raw(site, c, 0)) / TRK_RSS_SCALE;
                assert_true(fabsf(got - fit[0].offset_db) <= 0.011f);
            }
        }
        free(rss);
    }
    free(buf);
    lf_site_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_recovers_planted_parameters),
        cmocka_unit_test(test_room_offsets),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
