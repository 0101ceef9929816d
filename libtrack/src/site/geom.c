/* Segment / polygon primitives. Computed in double: site coordinates up to a few hundred
 * metres with centimetre features make float cross products lose the sign near 0. */
#include <math.h>
#include "trk/geom.h"

int trk_seg_intersect(const trk_pt_t *a, const trk_pt_t *b, const trk_pt_t *c, const trk_pt_t *d, float *t,
                      float *u)
{
    double rx = (double)b->x - a->x, ry = (double)b->y - a->y;
    double sx = (double)d->x - c->x, sy = (double)d->y - c->y;
    double den = rx * sy - ry * sx;
    double qx = (double)c->x - a->x, qy = (double)c->y - a->y;
    double tt, uu;
    const double eps = 1e-12;

    /* Parallel (incl. collinear): never a crossing, see the header. */
    if (fabs(den) <= eps * (fabs(rx) + fabs(ry) + 1.0) * (fabs(sx) + fabs(sy) + 1.0))
        return 0;
    tt = (qx * sy - qy * sx) / den;
    uu = (qx * ry - qy * rx) / den;
    if (tt < -1e-9 || tt > 1.0 + 1e-9 || uu < -1e-9 || uu > 1.0 + 1e-9)
        return 0;
    if (t)
        *t = (float)tt;
    if (u)
        *u = (float)uu;
    return 1;
}

int trk_point_in_poly(const trk_pt_t *p, const trk_pt_t *v, uint32_t n)
{
    uint32_t i, j;
    int inside = 0;

    if (n < 3)
        return 0;
    for (i = 0, j = n - 1; i < n; j = i++) {
        const trk_pt_t *a = &v[i], *b = &v[j];
        if ((a->y > p->y) != (b->y > p->y)) {
            double xc = (double)a->x + ((double)p->y - a->y) * ((double)b->x - a->x) / ((double)b->y - a->y);
            if ((double)p->x < xc)
                inside = !inside;
        }
    }
    return inside;
}

float trk_point_seg_dist(const trk_pt_t *p, const trk_pt_t *a, const trk_pt_t *b)
{
    double dx = (double)b->x - a->x, dy = (double)b->y - a->y;
    double l2 = dx * dx + dy * dy;
    double t = 0.0, ex, ey;

    if (l2 > 0.0) {
        t = (((double)p->x - a->x) * dx + ((double)p->y - a->y) * dy) / l2;
        if (t < 0.0)
            t = 0.0;
        else if (t > 1.0)
            t = 1.0;
    }
    ex = (double)a->x + t * dx - p->x;
    ey = (double)a->y + t * dy - p->y;
    return (float)sqrt(ex * ex + ey * ey);
}

float trk_pt_dist(const trk_pt_t *a, const trk_pt_t *b)
{
    double dx = (double)b->x - a->x, dy = (double)b->y - a->y;
    return (float)sqrt(dx * dx + dy * dy);
}
