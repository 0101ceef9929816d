/* The per-thread scratch area: O(n_cells) tables indexed by cell. Between expansion steps
 * every cell's best cost is +inf (and its origin none); a step resets only what it touched. */
#include <math.h>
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
    if (s != NULL)
        s->cell = (trk_prv_cell_t *)(void *)(base + off);
    off = prv_round(off + n * sizeof(trk_prv_cell_t));
    if (s != NULL)
        s->touched = (uint32_t *)(void *)(base + off);
    /* one more than the cells: the branchless relaxation (expand.c) writes the next slot
     * before it knows whether the cell is new */
    off = prv_round(off + (n + 1u) * sizeof(uint32_t));
    if (s != NULL)
        s->fa = (trk_prv_entry_t *)(void *)(base + off);
    off = prv_round(off + n * sizeof(trk_prv_entry_t));
    if (s != NULL)
        s->fb = (trk_prv_entry_t *)(void *)(base + off);
    off = prv_round(off + n * sizeof(trk_prv_entry_t));
    if (s != NULL)
        s->pred = (trk_prv_pred_t *)(void *)(base + off);
    off = prv_round(off + n * sizeof(trk_prv_pred_t));
    if (s != NULL)
        s->prev = (uint32_t *)(void *)(base + off);
    off = prv_round(off + n * sizeof(uint32_t));
    return off;
}

static void prv_release_all(trk_scratch_t *s)
{
    uint32_t c;
    for (c = 0; c < s->cap_cells; c++) {
        s->cell[c].best = INFINITY;
        s->cell[c].from = TRK_PRV_FROM_NONE;
    }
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
    prv_release_all(s);
    *out = s;
    return TRK_OK;
}

void trk_prv_scratch_release(trk_scratch_t *s, uint32_t n_touched)
{
    uint32_t i;
    for (i = 0; i < n_touched; i++) {
        trk_prv_cell_t *p = &s->cell[s->touched[i]];
        p->best = INFINITY;
        p->from = TRK_PRV_FROM_NONE;
    }
}
