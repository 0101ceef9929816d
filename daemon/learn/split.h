/* Private to the learning module: cutting collected measurements into training and held-back
 * walks. */
#ifndef TRKD_LEARN_SPLIT_H
#define TRKD_LEARN_SPLIT_H

#include <stdint.h>
#include "trk/learn.h"

typedef struct trkd_split {
    trk_meas_t *train, *valid; /* copies, walk after walk */
    uint32_t n_train, n_valid;
    trk_learn_walk_t *wt, *wv; /* walks into train / valid */
    uint32_t n_wt, n_wv;
} trkd_split_t;

/* Sorts src (arrival order) by entity and time, cuts chunks of chunk_s seconds (and at
 * silences > gap_s), sends every `every`-th chunk to valid. Returns TRK_OK or TRK_E_NOMEM. */
trk_status_t trkd_split_build(const trk_meas_t *const *src, uint32_t n, double chunk_s, double gap_s,
                              uint32_t every, trkd_split_t *out);
void trkd_split_free(trkd_split_t *s);

#endif
