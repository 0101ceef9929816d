/* The per-thread scratch area: O(n_cells) tables indexed by cell. A stamp per cell marks
 * which entries belong to the current expansion step, so nothing is cleared per update. */
#include <stdint.h>
#include <string.h>
#include "tracker_int.h"

static size_t prv_round(size_t v)
{
    return (v + (TRK_ALIGN - 1u)) & ~(size_t)(TRK_ALIGN - 1u);
}

/* Layout shared by the size query and init, so both always agree. */
static size_t prv_layout(uint32_t cap, trk_scratch_t *s, unsigned char *base)
{
    size_t off = prv_round(sizeof(trk_scratch_t));
    size_t n = cap;
    if (s != NULL) s->stamp = (uint32_t *)(void *)(base + off);
    off = prv_round(off + n * sizeof(uint32_t));
    if (s != NULL) s->best = (float *)(void *)(base + off);
    off = prv_round(off + n * sizeof(float));
    if (s != NULL) s->from = (uint32_t *)(void *)(base + off);
    off = prv_round(off + n * sizeof(uint32_t));
    if (s != NULL) s->touched = (uint32_t *)(void *)(base + off);
    off = prv_round(off + n * sizeof(uint32_t));
    if (s != NULL) s->fa = (trk_prv_entry_t *)(void *)(base + off);
    off = prv_round(off + n * sizeof(trk_prv_entry_t));
    if (s != NULL) s->fb = (trk_prv_entry_t *)(void *)(base + off);
    off = prv_round(off + n * sizeof(trk_prv_entry_t));
    return off;
}

trk_status_t trk_scratch_size(const trk_site_t *site, size_t *size)
{
    if (site == NULL || size == NULL) {
        return TRK_E_ARG;
    }
    *size = prv_layout(site->n_cells, NULL, NULL);
    return TRK_OK;
}

trk_status_t trk_scratch_init(void *buf, size_t len, const trk_site_t *site, trk_scratch_t **out)
{
    trk_scratch_t *s;
    if (buf == NULL || site == NULL || out == NULL || ((uintptr_t)buf % TRK_ALIGN) != 0) {
        return TRK_E_ARG;
    }
    if (len < prv_layout(site->n_cells, NULL, NULL)) {
        return TRK_E_NOMEM;
    }
    /* Touching every page now keeps page faults out of the first updates (real time). */
    memset(buf, 0, prv_layout(site->n_cells, NULL, NULL));
    s = (trk_scratch_t *)buf;
    prv_layout(site->n_cells, s, (unsigned char *)buf);
    s->cap_cells = site->n_cells;
    s->epoch = 0;
    *out = s;
    return TRK_OK;
}

uint32_t trk_prv_scratch_epoch(trk_scratch_t *s)
{
    s->epoch++;
    if (s->epoch == 0) {
        /* After 2^32 steps old stamps could alias the new value: start over. */
        memset(s->stamp, 0, (size_t)s->cap_cells * sizeof(uint32_t));
        s->epoch = 1;
    }
    return s->epoch;
}
