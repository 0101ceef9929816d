/* The fixture of the tracker tests (tracker_fixture.h). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "tracker_fixture.h"

ctx_t *g;

const float k_walk[12][2] = {{1.5f, 4.5f}, {2.5f, 3.5f}, {3.5f, 2.5f}, {3.5f, 1.5f},
                             {4.5f, 0.5f}, {5.5f, 0.5f}, {6.5f, 1.5f}, {7.5f, 2.5f},
                             {8.5f, 3.5f}, {8.5f, 4.5f}, {7.5f, 5.5f}, {6.5f, 5.5f}};

int setup(void **state)
{
    size_t sz;
    g = calloc(1, sizeof(*g));
    if (g == NULL || synth_build_test_site(&g->site) != 0)
        return -1;
    if (trk_scratch_size(&g->site.site, &sz) != TRK_OK)
        return -1;
    g->scratch_buf = malloc(sz);
    if (trk_scratch_init(g->scratch_buf, sz, &g->site.site, &g->scratch) != TRK_OK)
        return -1;
    *state = g;
    return 0;
}

int teardown(void **state)
{
    (void)state;
    free(g->buf);
    free(g->scratch_buf);
    synth_free(&g->site);
    free(g);
    return 0;
}

void make(const trk_tracker_cfg_t *cfg)
{
    size_t sz;
    free(g->buf);
    g->cfg = *cfg;
    assert_int_equal(trk_tracker_mem_size(cfg, &sz), TRK_OK);
    g->buf = malloc(sz);
    assert_int_equal(trk_tracker_init(g->buf, sz, cfg, &g->site.site, &g->t), TRK_OK);
}

void upd(const trk_meas_t *m, double dt, trk_update_out_t *o)
{
    memset(o, 0, sizeof(*o));
    o->smoothed = g->sm;
    o->smoothed_cap = TRK_TRACKER_MAX_LAG + 1;
    assert_int_equal(trk_tracker_update(g->t, g->scratch, m, dt, o), TRK_OK);
}

uint32_t cell(float x, float y)
{
    return synth_cell_at(&g->site, x, y);
}
