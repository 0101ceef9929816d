/* Internal helpers of the body component (not installed). */
#ifndef TRK_BODY_INT_H
#define TRK_BODY_INT_H

#include <math.h>

#define TRK_PRV_PI 3.14159265358979323846
#define TRK_PRV_DEG ((float)(TRK_PRV_PI / 180.0))

/* Wraps an angle [rad] into (-pi, pi]. */
static inline float trk_prv_wrap_pi(float a)
{
    const float two_pi = (float)(2.0 * TRK_PRV_PI);
    a = fmodf(a, two_pi);
    if (a <= -(float)TRK_PRV_PI) {
        a += two_pi;
    } else if (a > (float)TRK_PRV_PI) {
        a -= two_pi;
    }
    return a;
}

#endif /* TRK_BODY_INT_H */
