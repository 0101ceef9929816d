/* Argument contracts of node-to-node calibration (trk/n2n.h): every NULL, invalid setting and
 * boundary value returns its documented status; sites lacking a part are refused; offsets are
 * clamped, room residuals applied where set only, and saturating fits clip the map. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "args_fixture.h"
#include "trk/n2n.h"

static void test_n2n_args(void **state)
{
    const trk_site_t *s = &g_site.store.site;
    trk_site_t empty;
    trk_n2n_cfg_t cfg, bad;
    trk_n2n_fit_t fits[LF_APS];
    float room_off[LF_ROOMS * LF_APS];
    int16_t *rss;
    uint64_t *buf;
    trk_n2n_t *n;
    size_t bytes;
    uint32_t k, nf;
    (void)state;
    trk_n2n_cfg_default(NULL);
    trk_n2n_cfg_default(&cfg);
    assert_int_equal(trk_n2n_size(NULL, &bytes), TRK_E_ARG);
    assert_int_equal(trk_n2n_size(s, NULL), TRK_E_ARG);
    assert_int_equal(trk_n2n_size(s, &bytes), TRK_OK);
    buf = malloc(bytes + 8);
    assert_non_null(buf);
    assert_int_equal(trk_n2n_init(NULL, bytes, s, &n), TRK_E_ARG);
    assert_int_equal(trk_n2n_init(buf, bytes, NULL, &n), TRK_E_ARG);
    assert_int_equal(trk_n2n_init(buf, bytes, s, NULL), TRK_E_ARG);
    assert_int_equal(trk_n2n_init((char *)buf + 1, bytes, s, &n), TRK_E_ARG);
    memset(&empty, 0, sizeof(empty));
    assert_int_equal(trk_n2n_init(buf, bytes, &empty, &n), TRK_E_ARG);
    assert_int_equal(trk_n2n_init(buf, bytes - 1, s, &n), TRK_E_NOMEM);
    assert_int_equal(trk_n2n_init(buf, bytes, s, &n), TRK_OK);
    assert_int_equal(trk_n2n_count(NULL), 0);
    assert_int_equal(trk_n2n_add(NULL, 1, 2, -50.0f), TRK_E_ARG);
    assert_int_equal(trk_n2n_add(n, s->aps[0].id, s->aps[1].id, NAN), TRK_E_ARG);
    assert_int_equal(trk_n2n_add(n, s->aps[0].id, s->aps[0].id, -50.0f), TRK_E_NOTFOUND);
    assert_int_equal(trk_n2n_add(n, 999999, s->aps[0].id, -50.0f), TRK_E_NOTFOUND);
    assert_int_equal(trk_n2n_add(n, s->aps[0].id, 999999, -50.0f), TRK_E_NOTFOUND);
    assert_int_equal(trk_n2n_count(n), 0);
    bad = cfg;
    bad.min_slope_nodes = 2;
    assert_int_equal(trk_n2n_fit(n, &bad, fits, &nf), TRK_E_ARG);
    bad = cfg;
    bad.max_offset_db = 0.0f;
    assert_int_equal(trk_n2n_fit(n, &bad, fits, &nf), TRK_E_ARG);
    bad = cfg;
    bad.min_log_spread = -1.0f;
    assert_int_equal(trk_n2n_room_offsets(n, &bad, room_off, &nf), TRK_E_ARG);
    bad = cfg;
    bad.max_dgamma = NAN;
    assert_int_equal(trk_n2n_room_offsets(n, &bad, room_off, &nf), TRK_E_ARG);
    assert_int_equal(trk_n2n_fit(NULL, &cfg, fits, &nf), TRK_E_ARG);
    assert_int_equal(trk_n2n_fit(n, NULL, fits, &nf), TRK_E_ARG);
    assert_int_equal(trk_n2n_fit(n, &cfg, NULL, &nf), TRK_E_ARG);
    assert_int_equal(trk_n2n_room_offsets(NULL, &cfg, room_off, &nf), TRK_E_ARG);
    assert_int_equal(trk_n2n_room_offsets(n, &cfg, NULL, &nf), TRK_E_ARG);
    /* Every AP heard by every other 10 dB louder than the map says: clamped to 4 dB. */
    for (k = 0; k < s->n_aps * s->n_aps; k++) {
        uint32_t r = k / s->n_aps, t = k % s->n_aps, c;
        int i;
        if (r == t) {
            continue;
        }
        c = trk_site_cell_at(s, s->aps[t].floor, s->aps[t].x, s->aps[t].y);
        for (i = 0; i < 3; i++) {
            float v = c == TRK_CELL_NONE ? -60.0f : trk_site_rss_raw(s, c, (uint16_t)r) / 100.0f;
            assert_int_equal(trk_n2n_add(n, s->aps[r].id, s->aps[t].id, v + 10.0f), TRK_OK);
        }
    }
    cfg.max_offset_db = 4.0f;
    assert_int_equal(trk_n2n_fit(n, &cfg, fits, &nf), TRK_OK);
    assert_int_equal(nf, s->n_aps);
    for (k = 0; k < s->n_aps; k++) {
        assert_int_equal(fits[k].fitted, 1);
        assert_true(fabsf(fits[k].offset_db) <= 4.0f + 1e-4f);
    }
    rss = malloc((size_t)s->n_cells * s->n_aps * sizeof(int16_t));
    assert_non_null(rss);
    assert_int_equal(trk_n2n_apply(NULL, fits, NULL, rss), TRK_E_ARG);
    assert_int_equal(trk_n2n_apply(s, NULL, NULL, rss), TRK_E_ARG);
    assert_int_equal(trk_n2n_apply(s, fits, NULL, NULL), TRK_E_ARG);
    assert_int_equal(trk_n2n_apply(s, fits, NULL, map_alias(s)), TRK_E_ARG);
    fits[0].offset_db = NAN;
    assert_int_equal(trk_n2n_apply(s, fits, NULL, rss), TRK_E_ARG);
    fits[0].offset_db = 0.0f;
    assert_int_equal(trk_n2n_apply(s, fits, NULL, rss), TRK_OK);
    free(rss);
    free(buf);
}

/* Room residuals from node-to-node readings 3 dB above the model (50 dB above: clamped to
 * max_offset_db), applied to the map where set and nowhere else. */
static void test_n2n_room_offsets(void **state)
{
    const trk_site_t *s = &g_site.store.site;
    trk_n2n_cfg_t cfg;
    trk_n2n_fit_t fits[LF_APS];
    float room_off[LF_ROOMS * LF_APS];
    int16_t *rss;
    uint64_t *buf;
    trk_n2n_t *n;
    size_t bytes;
    uint32_t r, t, k, c, n_set = 0, changed = 0;
    int pass;
    (void)state;
    trk_n2n_cfg_default(&cfg);
    assert_int_equal(trk_n2n_size(s, &bytes), TRK_OK);
    buf = malloc(bytes);
    rss = malloc((size_t)s->n_cells * s->n_aps * sizeof(int16_t));
    assert_non_null(buf);
    assert_non_null(rss);
    for (pass = 0; pass < 2; pass++) {
        float extra = pass == 0 ? 3.0f : 50.0f;
        assert_int_equal(trk_n2n_init(buf, bytes, s, &n), TRK_OK);
        for (r = 0; r < s->n_aps; r++) {
            for (t = 0; t < s->n_aps; t++) {
                float model;
                if (r == t) {
                    continue;
                }
                assert_int_equal(
                    trk_site_model_rss(s, r, s->aps[t].x, s->aps[t].y, s->aps[t].z, s->aps[t].floor, &model),
                    TRK_OK);
                for (k = 0; k < cfg.min_reports; k++) {
                    assert_int_equal(trk_n2n_add(n, s->aps[r].id, s->aps[t].id, model + extra), TRK_OK);
                }
            }
        }
        cfg.max_offset_db = 30.0f;
        assert_int_equal(trk_n2n_room_offsets(n, &cfg, room_off, &n_set), TRK_OK);
        assert_true(n_set > 0);
        for (k = 0; k < LF_ROOMS * LF_APS; k++) {
            float want = extra > cfg.max_offset_db ? cfg.max_offset_db : extra;
            assert_true(isnan(room_off[k]) || fabsf(room_off[k] - want) < 1e-3f);
        }
        assert_int_equal(trk_n2n_room_offsets(n, &cfg, room_off, NULL), TRK_OK);
    }
    /* No AP fitted: only the (room, AP) pairs with a residual move, by 30 dB (clamped). */
    memset(fits, 0, sizeof(fits));
    assert_int_equal(trk_n2n_apply(s, fits, room_off, rss), TRK_OK);
    for (c = 0; c < s->n_cells; c++) {
        for (k = 0; k < s->n_aps; k++) {
            int16_t v = s->rss[(size_t)c * s->n_aps + k], w = rss[(size_t)c * s->n_aps + k];
            uint16_t room = s->cells[c].room;
            float ro = room < s->n_rooms ? room_off[(size_t)room * s->n_aps + k] : NAN;
            if (v == TRK_RSS_NONE || isnan(ro)) {
                assert_int_equal(w, v);
            } else {
                assert_int_equal(w, v + 3000);
                changed++;
            }
        }
    }
    assert_true(changed > 0);
    free(rss);
    free(buf);
}

/* A site without its plan, floors, map or APs is refused by every n2n call that needs
 * them; fits beyond the int16 centi-dBm range saturate the corrected map. */
static void test_n2n_site_parts(void **state)
{
    const trk_site_t *s = &g_site.store.site;
    trk_site_t part;
    trk_n2n_cfg_t cfg;
    trk_n2n_fit_t fits[LF_APS];
    float room_off[LF_ROOMS * LF_APS];
    uint64_t *buf;
    int16_t *rss;
    trk_n2n_t *n;
    size_t bytes;
    uint32_t k, nf;
    (void)state;
    trk_n2n_cfg_default(&cfg);
    assert_int_equal(trk_n2n_size(s, &bytes), TRK_OK);
    buf = malloc(bytes);
    rss = malloc((size_t)s->n_cells * s->n_aps * sizeof(int16_t));
    assert_non_null(buf);
    assert_non_null(rss);
    part = *s;
    part.aps = NULL;
    assert_int_equal(trk_n2n_init(buf, bytes, &part, &n), TRK_E_ARG);
    part = *s;
    part.plan = NULL;
    assert_int_equal(trk_n2n_init(buf, bytes, &part, &n), TRK_OK);
    assert_int_equal(trk_n2n_fit(n, &cfg, fits, &nf), TRK_E_ARG);
    assert_int_equal(trk_n2n_room_offsets(n, &cfg, room_off, &nf), TRK_E_ARG);
    cfg.max_dgamma = -1.0f;
    assert_int_equal(trk_n2n_fit(n, &cfg, fits, &nf), TRK_E_ARG);
    trk_n2n_cfg_default(&cfg);
    memset(fits, 0, sizeof(fits));
    assert_int_equal(trk_n2n_apply(&part, fits, NULL, rss), TRK_E_ARG);
    part = *s;
    part.floors = NULL;
    assert_int_equal(trk_n2n_apply(&part, fits, NULL, rss), TRK_E_ARG);
    part = *s;
    part.rss = NULL;
    assert_int_equal(trk_n2n_apply(&part, fits, NULL, rss), TRK_E_ARG);
    fits[1].dgamma = INFINITY;
    assert_int_equal(trk_n2n_apply(s, fits, NULL, rss), TRK_E_ARG);
    /* +-1000 dB fits (no slope): every known value saturates. */
    memset(fits, 0, sizeof(fits));
    for (k = 0; k < s->n_aps; k++) {
        fits[k].fitted = 1;
        fits[k].offset_db = k % 2 ? 1000.0f : -1000.0f;
    }
    assert_int_equal(trk_n2n_apply(s, fits, NULL, rss), TRK_OK);
    for (k = 0; k < s->n_cells * s->n_aps; k++) {
        if (s->rss[k] != TRK_RSS_NONE) {
            assert_int_equal(rss[k], (k % s->n_aps) % 2 ? INT16_MAX : INT16_MIN + 1);
        }
    }
    free(rss);
    free(buf);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_n2n_args),
        cmocka_unit_test(test_n2n_room_offsets),
        cmocka_unit_test(test_n2n_site_parts),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
