/* Internal helpers of the body component (not installed). */
#ifndef TRK_BODY_INT_H
#define TRK_BODY_INT_H

#include <math.h>

#define TRK_PRV_PI 3.14159265358979323846
#define TRK_PRV_DEG ((float)(TRK_PRV_PI / 180.0))

/* fmodf(x, y) for y > 0 without the library call when |x| < y: the remainder is then x itself
 * (fmod is exact, sign of x kept, -0 stays -0), so the result is bit-identical; NaN and
 * larger values take fmodf. The compensation calls this twice per (cell, tag, AP). */
static inline float trk_prv_fmodf_pos(float x, float y)
{
    return fabsf(x) < y ? x : fmodf(x, y);
}

/* Wraps an angle [rad] into (-pi, pi]. */
static inline float trk_prv_wrap_pi(float a)
{
    const float two_pi = (float)(2.0 * TRK_PRV_PI);
    a = trk_prv_fmodf_pos(a, two_pi);
    if (a <= -(float)TRK_PRV_PI) {
        a += two_pi;
    } else if (a > (float)TRK_PRV_PI) {
        a -= two_pi;
    }
    return a;
}

#endif /* TRK_BODY_INT_H */
