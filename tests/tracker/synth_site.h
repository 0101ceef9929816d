/* Synthetic sites for tests and benchmarks: a rectangular grid, axis-aligned walls (doors are
 * the gaps between wall segments), a free-space + wall-loss radio map and a walking-distance
 * reach table, all computed here, independent of the site compiler. Host code (uses malloc). */
#ifndef TRK_TEST_SYNTH_SITE_H
#define TRK_TEST_SYNTH_SITE_H

#include <stdint.h>
#include "trk/site.h"

typedef struct synth_wall {
    float x0, y0, x1, y1; /* axis-aligned solid segment */
} synth_wall_t;

typedef uint16_t (*synth_room_fn)(float x, float y);

typedef struct synth_spec {
    float width, height; /* [m] */
    float pitch;         /* grid size [m] */
    float step_m;        /* vmax * dt [m] */
    float dt_s;          /* nominal update interval [s] */
    const synth_wall_t *walls;
    uint32_t n_walls;
    const float (*ap_xy)[2]; /* AP positions */
    uint32_t n_aps;
    float ap_z;            /* AP height above the tag [m] */
    float wall_loss_db;    /* loss per wall crossed by the straight line */
    synth_room_fn room_of; /* room of a point, or NULL: room 0 */
    uint16_t n_rooms;
} synth_spec_t;

typedef struct synth_site {
    trk_site_t site;
    synth_spec_t spec;
    uint32_t nx, ny;
    trk_cell_t *cells;
    trk_ap_t *aps;
    trk_room_t *rooms;
    int16_t *rss;
    uint32_t *reach_off;
    uint32_t *reach_idx;
} synth_site_t;

/* Builds the site; returns 0 on success, -1 on allocation failure. */
int synth_build(const synth_spec_t *spec, synth_site_t *out);
void synth_free(synth_site_t *s);
/* Model RSS [dBm] of AP a at a continuous point (what the radio map samples at cell centres). */
float synth_rss_dbm(const synth_site_t *s, uint32_t a, float x, float y);
/* Cell containing the point (clamped to the grid). */
uint32_t synth_cell_at(const synth_site_t *s, float x, float y);
/* 1 if cell b is in the reach set of cell a. */
int synth_reachable(const synth_site_t *s, uint32_t a, uint32_t b);
/* 1 if the straight segment crosses a wall. */
int synth_crosses_wall(const synth_spec_t *spec, float ax, float ay, float bx, float by);

/* The test site: 10 m x 6 m, 1 m grid, a wall at x = 5 with a 1 m door at y in [0, 1];
 * room 0 west, room 1 east; 6 APs; step 2 m per 1 s. */
int synth_build_test_site(synth_site_t *out);
/* The office-sized site (90 x 17 m, seed fig. 2.4 dimensions): a corridor y in [6, 8] and
 * 15 rooms of 6 m on each side, 2 m doors, 57 APs at 2.5 m, step 2 m per 1 s. */
int synth_build_office(float pitch, synth_site_t *out);

#endif
