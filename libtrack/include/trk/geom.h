/**
 * @file trk/geom.h
 * @brief 2-D geometry primitives used by the site compiler (segments, polygons).
 *
 * Plain value types so the same structs travel through the compiled site file and cffi.
 * All functions are pure; tolerances are explicit so tests can reason about edge cases.
 */
#ifndef TRK_GEOM_H
#define TRK_GEOM_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** A point in site coordinates [m]. */
typedef struct trk_pt {
    float x; /**< east [m] */
    float y; /**< north [m] */
} trk_pt_t;

/**
 * @brief Do the closed segments ab and cd intersect?
 *
 * Touching at an end point counts as an intersection (a move that grazes a wall's end is
 * treated as crossing it, which keeps reachability conservative). Collinear overlapping
 * segments do NOT count: a move that runs along a wall does not pass through it.
 * @param a,b first segment (must not be NULL)
 * @param c,d second segment (must not be NULL)
 * @param t   if not NULL, receives the parameter of the intersection along ab (0 at a, 1 at b)
 * @param u   if not NULL, receives the parameter along cd
 * @return 1 if they intersect, 0 otherwise
 */
int trk_seg_intersect(const trk_pt_t *a, const trk_pt_t *b, const trk_pt_t *c, const trk_pt_t *d, float *t,
                      float *u);

/**
 * @brief Point in polygon (even-odd rule, crossing number).
 *
 * A point exactly on an edge may be classified either way; callers place grid centres so
 * that this does not matter (see docs/site.md).
 * @param p point; @param v vertices (n >= 3; the closing edge v[n-1]->v[0] is implied)
 * @param n number of vertices
 * @return 1 inside, 0 outside (also 0 for n < 3)
 */
int trk_point_in_poly(const trk_pt_t *p, const trk_pt_t *v, uint32_t n);

/**
 * @brief Euclidean distance from point p to the closed segment ab [m].
 */
float trk_point_seg_dist(const trk_pt_t *p, const trk_pt_t *a, const trk_pt_t *b);

/** @brief Euclidean distance between two points [m]. */
float trk_pt_dist(const trk_pt_t *a, const trk_pt_t *b);

#ifdef __cplusplus
}
#endif
#endif /* TRK_GEOM_H */
