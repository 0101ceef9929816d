/* Internal helpers shared by the site compiler's modules (not installed). */
#ifndef TRK_SITE_INT_H
#define TRK_SITE_INT_H

#include <stddef.h>
#include <stdint.h>
#include "trk/plan.h"
#include "trk/radio.h"
#include "trk/compile.h"

/* Bump allocator over the caller's workspace; every block is 8-byte aligned. */
typedef struct trk_arena {
    unsigned char *base;
    size_t len;
    size_t used;
} trk_arena_t;

void *trk_arena_take(trk_arena_t *a, size_t bytes);
/* Adds bytes (rounded up to 8) to *total; returns 0 on size_t overflow. */
int trk_size_add(size_t *total, size_t count, size_t elem);

/* No walkable cell at that grid square. */
#define TRK_NO_DOOR 0xFFFFFFFFu

/* Loss of the straight segment a->b on floor, ignoring the doors skip_a/skip_b (the
 * dominant path's own door nodes at the leg's ends). */
float trk__segment_loss(const trk_plan_t *p, uint32_t floor, const trk_pt_t *a, const trk_pt_t *b,
                        uint32_t skip_a, uint32_t skip_b);
/* Does a walking move a->b pass a wall outside every door, or an obstacle edge? */
int trk__move_blocked(const trk_plan_t *p, uint32_t floor, const trk_pt_t *a, const trk_pt_t *b);
/* Is point q on floor inside a door opening (within TRK_DOOR_TOL_M)? */
int trk__in_door(const trk_plan_t *p, uint32_t floor, const trk_pt_t *q);

/* Midpoint of door i. */
trk_pt_t trk__door_mid(const trk_door_t *d);
/* Interaction loss for the turn from unit direction (ax, ay) to (bx, by). */
float trk__interaction(const trk_radio_params_t *r, float ax, float ay, float bx, float by);
/* Lambda k of the dominant-path sweep. */
float trk__dp_lambda(const trk_radio_params_t *r, uint32_t k);

/* Loss of the floor slabs between floors fa and fb [dB] (plan.slab_loss_db, or
 * radio.floor_loss_db per slab). */
float trk__slab_loss(const trk_plan_t *p, uint32_t fa, uint32_t fb);

/* Evaluate the model at a point; leg_loss[n] (wall loss of door node n -> q) may be NULL to
 * compute it on the fly. Returns path loss [dB]. */
float trk__model_pl(const trk_site_t *s, uint32_t ap, const trk_pt_t *q, float z, uint32_t floor,
                    const float *leg_loss);

/* Survey fit + residuals (survey.c). resid: [n_points * n_aps]. */
trk_status_t trk__survey_fit(const trk_plan_t *p, trk_ap_fit_t *fit, float *resid);

/* Dominant path labels (dpath.c). ws_* sizes from trk__dp_ws_bytes(). */
size_t trk__dp_ws_bytes(const trk_plan_t *p);
trk_status_t trk__dp_build(const trk_plan_t *p, trk_dp_label_t *labels, void *ws);

#endif
