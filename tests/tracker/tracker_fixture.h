/* The fixture of the tracker tests test_tracker*.c: the synthetic two-room test site, its
 * scratch, one tracker made from a configuration, and the walk through the door. */
#ifndef TRK_TEST_TRACKER_FIXTURE_H
#define TRK_TEST_TRACKER_FIXTURE_H

#include <stddef.h>
#include <stdint.h>

#include "test_util.h"
#include "trk/tracker.h"

typedef struct ctx {
    synth_site_t site;
    trk_scratch_t *scratch;
    void *scratch_buf;
    void *buf;
    trk_tracker_t *t;
    trk_tracker_cfg_t cfg;
    trk_position_t sm[TRK_TRACKER_MAX_LAG + 1];
} ctx_t;

/* The fixture of the running group (set by setup). */
extern ctx_t *g;

/* cmocka group setup and teardown: the test site and its scratch; the tracker is made by make(). */
int setup(void **state);
int teardown(void **state);

/* (Re)creates the tracker of the fixture with cfg. */
void make(const trk_tracker_cfg_t *cfg);

/* One update of the fixture's tracker (asserts TRK_OK); o->smoothed is the fixture's g->sm. */
void upd(const trk_meas_t *m, double dt, trk_update_out_t *o);

/* The test site's cell at (x, y). */
uint32_t cell(float x, float y);

/* A walk through the door: west room top, down to the door (y 0.5), into the east room. */
extern const float k_walk[12][2];
#define WALK_N (sizeof(k_walk) / sizeof(k_walk[0]))

#endif
