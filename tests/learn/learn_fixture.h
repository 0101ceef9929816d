/* Four-room test site built in code, and noiseless walks over a map with planted offsets. */
#ifndef TRK_TEST_LEARN_FIXTURE_H
#define TRK_TEST_LEARN_FIXTURE_H

#include <stdint.h>
#include "trk/compile.h"
#include "trk/meas.h"

/* Rooms: 0 "a" [0,6]x[0,4], 1 "b" [6,12]x[0,4], 2 "c" [0,6]x[4,8], 3 "d" [6,12]x[4,8];
 * drywall between them with a door in each inner wall; 5 APs. */
#define LF_ROOMS 4
#define LF_APS 5

typedef struct lf_site {
    trk_site_store_t store;
    void *ws; /* compile workspace (malloc) */
} lf_site_t;

/* Compiles the site; returns 0 on success. */
int lf_site_build(lf_site_t *s);
/* The same walls, doors and APs without rooms (walkable: the outline [0,12]x[0,8]). */
int lf_site_build_open(lf_site_t *s);
void lf_site_free(lf_site_t *s);

/* Planted offset of (room, AP) [dB], within +-3 dB, 0.01 dB steps. */
float lf_planted(uint32_t room, uint32_t ap);

/* A walk through rooms a, b, d (never c), `loops` times, 1 m/s, one measurement per second.
 * Each reading is the base map plus the planted offset of the TRUE cell's room, plus
 * `bias_db`. Writes at most cap measurements and their true cells; returns the count. */
uint32_t lf_walk(const trk_site_t *site, uint32_t loops, float bias_db, trk_meas_t *m, uint32_t *cells,
                 uint32_t cap);

#endif
