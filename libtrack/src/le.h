/* Little-endian field access for the compiled site file (docs/site-format.md), shared by the
 * site file reader/writer and the learned-site writer so the byte order is defined once.
 * Internal to libtrack: not installed. */
#ifndef TRK_PRV_LE_H
#define TRK_PRV_LE_H

#include <stdint.h>
#include <string.h>

static inline void trk_le_put32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)v;
    p[1] = (unsigned char)(v >> 8);
    p[2] = (unsigned char)(v >> 16);
    p[3] = (unsigned char)(v >> 24);
}

static inline void trk_le_put64(unsigned char *p, uint64_t v)
{
    trk_le_put32(p, (uint32_t)v);
    trk_le_put32(p + 4, (uint32_t)(v >> 32));
}

static inline uint32_t trk_le_get32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static inline uint64_t trk_le_get64(const unsigned char *p)
{
    return (uint64_t)trk_le_get32(p) | (uint64_t)trk_le_get32(p + 4) << 32;
}

/* IEEE-754 float <-> its bit pattern (memcpy: no aliasing or alignment assumptions). */
static inline uint32_t trk_le_f2u(float f)
{
    uint32_t u;
    memcpy(&u, &f, 4);
    return u;
}

static inline float trk_le_u2f(uint32_t u)
{
    float f;
    memcpy(&f, &u, 4);
    return f;
}

#endif /* TRK_PRV_LE_H */
