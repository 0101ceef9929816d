/* Learned site files: a compiled site file plus provenance and room-offset sections.
 *
 * trk_sitefile_write() lays out the site; this file then opens room in the section table
 * for its own entries (24 bytes each, a multiple of 8, so every section keeps its
 * alignment), appends the sections, and reseals the header (minor version, size, CRC).
 * The site loader skips section ids it does not know, so learned files load everywhere. */
#include <math.h>
#include <string.h>
#include "trk/learn.h"
#include "trk/sitefile.h"
#include "../le.h"

#define ENTRY 24u
#define PROV_VERSION 1u
#define PROV_BYTES (64u + 3u * TRK_PROV_TEXT_MAX)
/* Header fields (docs/site-format.md). */
#define H_MINOR 10u
#define H_CRC 12u
#define H_TOTAL 16u
#define H_NSEC 28u
#define H_TABLE 32u

static size_t prv_up8(size_t n)
{
    return (n + 7u) & ~(size_t)7u;
}

static size_t prv_offsets_bytes(const trk_site_t *s)
{
    return (size_t)s->n_rooms * s->n_aps * 4u;
}

trk_status_t trk_learn_sitefile_size(const trk_site_t *site, int with_offsets, size_t *bytes)
{
    size_t base = 0, extra;
    trk_status_t st;
    if (!site || !bytes)
        return TRK_E_ARG;
    st = trk_sitefile_size(site, &base);
    if (st != TRK_OK)
        return st;
    extra = (with_offsets ? 2u : 1u) * ENTRY + prv_up8(PROV_BYTES) +
            (with_offsets ? prv_up8(prv_offsets_bytes(site)) : 0u);
    if (base > SIZE_MAX - extra || (uint64_t)base + extra > 0xFFFFFFFFu)
        return TRK_E_RANGE;
    *bytes = base + extra;
    return TRK_OK;
}

static void prv_put_text(unsigned char *d, const char *s)
{
    size_t n = strlen(s);
    if (n > TRK_PROV_TEXT_MAX - 1u)
        n = TRK_PROV_TEXT_MAX - 1u;
    memset(d, 0, TRK_PROV_TEXT_MAX);
    memcpy(d, s, n);
}

static void prv_encode_prov(const trk_learn_prov_t *p, unsigned char *d)
{
    char tmp[TRK_PROV_TEXT_MAX];
    memset(d, 0, PROV_BYTES);
    trk_le_put32(d + 0, PROV_VERSION);
    trk_le_put32(d + 4, p->base_crc);
    trk_le_put32(d + 8, p->iterations);
    trk_le_put32(d + 12, p->converged);
    trk_le_put32(d + 16, p->n_walks);
    trk_le_put32(d + 20, p->n_positions);
    trk_le_put32(d + 24, p->n_learned);
    trk_le_put64(d + 32, p->n_readings);
    trk_le_put64(d + 40, (uint64_t)p->created_unix_s);
    trk_le_put32(d + 48, trk_le_f2u(p->calib_a));
    trk_le_put32(d + 52, trk_le_f2u(p->calib_b));
    trk_le_put32(d + 56, trk_le_f2u(p->mse_before_db2));
    trk_le_put32(d + 60, trk_le_f2u(p->mse_after_db2));
    /* The caller's strings may lack their NUL; never read past the field. */
    memcpy(tmp, p->tool, sizeof tmp);
    tmp[sizeof tmp - 1] = 0;
    prv_put_text(d + 64, tmp);
    memcpy(tmp, p->base, sizeof tmp);
    tmp[sizeof tmp - 1] = 0;
    prv_put_text(d + 64 + TRK_PROV_TEXT_MAX, tmp);
    memcpy(tmp, p->source, sizeof tmp);
    tmp[sizeof tmp - 1] = 0;
    prv_put_text(d + 64 + 2 * TRK_PROV_TEXT_MAX, tmp);
}

static void prv_put_entry(unsigned char *e, uint32_t id, uint32_t elem, uint64_t off, uint64_t count)
{
    trk_le_put32(e, id);
    trk_le_put32(e + 4, elem);
    trk_le_put64(e + 8, off);
    trk_le_put64(e + 16, count);
}

trk_status_t trk_learn_sitefile_write(const trk_site_t *site, const trk_learn_prov_t *prov,
                                      const float *offsets, void *buf, size_t len, size_t *written)
{
    unsigned char *b = (unsigned char *)buf;
    size_t need = 0, w = 0, table_end, shift, at;
    uint32_t n, i, n_new = offsets ? 2u : 1u;
    trk_status_t st;

    if (!site || !prov || !buf)
        return TRK_E_ARG;
    st = trk_learn_sitefile_size(site, offsets != NULL, &need);
    if (st != TRK_OK)
        return st;
    if (len < need)
        return TRK_E_NOMEM;
    st = trk_sitefile_write(site, buf, len, &w);
    if (st != TRK_OK)
        return st;
    n = trk_le_get32(b + H_NSEC);
    table_end = (size_t)trk_le_get32(b + H_TABLE) + (size_t)n * ENTRY;
    shift = (size_t)n_new * ENTRY;
    memmove(b + table_end + shift, b + table_end, w - table_end);
    for (i = 0; i < n; i++) {
        unsigned char *e = b + trk_le_get32(b + H_TABLE) + (size_t)i * ENTRY;
        trk_le_put64(e + 8, trk_le_get64(e + 8) + shift);
    }
    at = w + shift; /* w is a multiple of 8 */
    prv_put_entry(b + table_end, TRK_SITEFILE_SEC_LEARN_PROV, 1u, at, PROV_BYTES);
    prv_encode_prov(prov, b + at);
    memset(b + at + PROV_BYTES, 0, prv_up8(PROV_BYTES) - PROV_BYTES);
    at += prv_up8(PROV_BYTES);
    if (offsets) {
        size_t k, np = (size_t)site->n_rooms * site->n_aps;
        prv_put_entry(b + table_end + ENTRY, TRK_SITEFILE_SEC_LEARN_OFFSETS, 4u, at, np);
        for (k = 0; k < np; k++)
            trk_le_put32(b + at + 4 * k, trk_le_f2u(offsets[k]));
        memset(b + at + 4 * np, 0, prv_up8(4 * np) - 4 * np);
        at += prv_up8(4 * np);
    }
    if (b[H_MINOR] < 1u) /* 1: learned sections; a higher minor of the base stays */
        b[H_MINOR] = 1u;
    b[H_MINOR + 1] = 0u;
    trk_le_put64(b + H_TOTAL, at);
    trk_le_put32(b + H_NSEC, n + n_new);
    trk_le_put32(b + H_CRC, trk_crc32(0, b + 16, at - 16));
    if (written)
        *written = at;
    return TRK_OK;
}

static void prv_get_text(char *dst, const unsigned char *src)
{
    memcpy(dst, src, TRK_PROV_TEXT_MAX);
    dst[TRK_PROV_TEXT_MAX - 1] = 0;
}

trk_status_t trk_learn_prov_read(const void *buf, size_t len, trk_learn_prov_t *prov, float *offsets,
                                 uint32_t cap, uint32_t *n_offsets)
{
    const unsigned char *b = (const unsigned char *)buf;
    const unsigned char *pv = NULL, *of = NULL;
    uint64_t total, n_of = 0;
    uint32_t n, i;

    if (!buf || !prov)
        return TRK_E_ARG;
    if (n_offsets)
        *n_offsets = 0;
    if (len < TRK_SITEFILE_HEADER_SIZE)
        return TRK_E_FORMAT;
    total = trk_le_get64(b + H_TOTAL);
    n = trk_le_get32(b + H_NSEC);
    if (total > len || trk_le_get32(b + H_TABLE) != TRK_SITEFILE_HEADER_SIZE ||
        (uint64_t)n * ENTRY > total - TRK_SITEFILE_HEADER_SIZE)
        return TRK_E_FORMAT;
    for (i = 0; i < n; i++) {
        const unsigned char *e = b + TRK_SITEFILE_HEADER_SIZE + (size_t)i * ENTRY;
        uint32_t id = trk_le_get32(e), elem = trk_le_get32(e + 4);
        uint64_t off = trk_le_get64(e + 8), count = trk_le_get64(e + 16);
        if (id != TRK_SITEFILE_SEC_LEARN_PROV && id != TRK_SITEFILE_SEC_LEARN_OFFSETS)
            continue;
        if (off > total || (elem && count > (total - off) / elem))
            return TRK_E_FORMAT;
        if (id == TRK_SITEFILE_SEC_LEARN_PROV) {
            if (elem != 1u || count < PROV_BYTES)
                return TRK_E_FORMAT;
            pv = b + off;
        } else {
            if (elem != 4u)
                return TRK_E_FORMAT;
            of = b + off;
            n_of = count;
        }
    }
    if (!pv)
        return TRK_E_NOTFOUND;
    if (trk_le_get32(pv) != PROV_VERSION)
        return TRK_E_FORMAT;
    memset(prov, 0, sizeof *prov);
    prov->base_crc = trk_le_get32(pv + 4);
    prov->iterations = trk_le_get32(pv + 8);
    prov->converged = trk_le_get32(pv + 12);
    prov->n_walks = trk_le_get32(pv + 16);
    prov->n_positions = trk_le_get32(pv + 20);
    prov->n_learned = trk_le_get32(pv + 24);
    prov->n_readings = trk_le_get64(pv + 32);
    prov->created_unix_s = (int64_t)trk_le_get64(pv + 40);
    prov->calib_a = trk_le_u2f(trk_le_get32(pv + 48));
    prov->calib_b = trk_le_u2f(trk_le_get32(pv + 52));
    prov->mse_before_db2 = trk_le_u2f(trk_le_get32(pv + 56));
    prov->mse_after_db2 = trk_le_u2f(trk_le_get32(pv + 60));
    prv_get_text(prov->tool, pv + 64);
    prv_get_text(prov->base, pv + 64 + TRK_PROV_TEXT_MAX);
    prv_get_text(prov->source, pv + 64 + 2 * TRK_PROV_TEXT_MAX);
    if (n_of > UINT32_MAX)
        return TRK_E_FORMAT;
    if (n_offsets)
        *n_offsets = (uint32_t)n_of;
    if (offsets && n_of) {
        uint64_t k;
        if (cap < n_of)
            return TRK_E_NOMEM;
        for (k = 0; k < n_of; k++)
            offsets[k] = trk_le_u2f(trk_le_get32(of + 4 * k));
    }
    return TRK_OK;
}
