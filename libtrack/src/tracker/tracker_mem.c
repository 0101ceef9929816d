/* The tracker's memory: one layout for the size queries and init (so "memory used == size
 * query" by construction), with 16-bit cells on sites of at most TRK_PRV_CELL16_MAX cells and
 * 8-bit parent indices when max_paths <= TRK_PRV_PARENT8_MAX_PATHS (docs/tracker.md, "Memory"). */
#include <string.h>
#include "tracker_int.h"

static size_t prv_round(size_t v)
{
    return (v + (TRK_ALIGN - 1u)) & ~(size_t)(TRK_ALIGN - 1u);
}

/* One layout for the size query and init, so "memory used == size query" by construction.
 * c16: cells in 16 bits (sites of at most TRK_PRV_CELL16_MAX cells). */
static size_t prv_layout(const trk_tracker_cfg_t *cfg, int c16, trk_tracker_t *t, unsigned char *base)
{
    size_t slots = (size_t)cfg->lag + 1u, mp = cfg->max_paths;
    size_t cb = c16 ? sizeof(uint16_t) : sizeof(uint32_t);
    size_t off = prv_round(sizeof(trk_tracker_t));
    if (t != NULL)
        t->slot_t = (double *)(void *)(base + off);
    off = prv_round(off + slots * sizeof(double));
    if (t != NULL)
        t->cost = (float *)(void *)(base + off);
    off = prv_round(off + mp * sizeof(float));
    if (t != NULL)
        t->wa = (float *)(void *)(base + off);
    off = prv_round(off + mp * sizeof(float));
    if (t != NULL)
        t->widx = (uint16_t *)(void *)(base + off);
    off = prv_round(off + mp * sizeof(uint16_t));
    if (t != NULL) {
        t->prev32 = c16 ? NULL : (uint32_t *)(void *)(base + off);
        t->prev16 = c16 ? (uint16_t *)(void *)(base + off) : NULL;
    }
    off = prv_round(off + mp * cb);
    if (t != NULL)
        t->slot_n = (uint32_t *)(void *)(base + off);
    off = prv_round(off + slots * sizeof(uint32_t));
    if (t != NULL) {
        t->cells32 = c16 ? NULL : (uint32_t *)(void *)(base + off);
        t->cells16 = c16 ? (uint16_t *)(void *)(base + off) : NULL;
        t->cell16 = c16 ? 1u : 0u;
    }
    off = prv_round(off + slots * mp * cb);
    if (t != NULL) {
        t->parent8 = mp <= TRK_PRV_PARENT8_MAX_PATHS ? (uint8_t *)(void *)(base + off) : NULL;
        t->parent16 = mp <= TRK_PRV_PARENT8_MAX_PATHS ? NULL : (uint16_t *)(void *)(base + off);
    }
    off =
        prv_round(off + slots * mp * (mp <= TRK_PRV_PARENT8_MAX_PATHS ? sizeof(uint8_t) : sizeof(uint16_t)));
    return off;
}

trk_status_t trk_tracker_mem_size(const trk_tracker_cfg_t *cfg, size_t *size)
{
    trk_status_t st;
    if (size == NULL) {
        return TRK_E_ARG;
    }
    st = trk_tracker_cfg_check(cfg);
    if (st != TRK_OK) {
        return st;
    }
    *size = prv_layout(cfg, 0, NULL, NULL);
    return TRK_OK;
}

trk_status_t trk_tracker_mem_size_site(const trk_tracker_cfg_t *cfg, const trk_site_t *site, size_t *size)
{
    trk_status_t st;
    if (size == NULL || site == NULL) {
        return TRK_E_ARG;
    }
    st = trk_tracker_cfg_check(cfg);
    if (st != TRK_OK) {
        return st;
    }
    *size = prv_layout(cfg, site->n_cells <= TRK_PRV_CELL16_MAX, NULL, NULL);
    return TRK_OK;
}

void trk_tracker_reset(trk_tracker_t *t)
{
    if (t == NULL) {
        return;
    }
    t->started = 0;
    t->n_pending = 0;
    t->banked_s = 0.0;
    t->cost_offset = 0.0;
    t->head = 0;
    t->best = 0;
    t->last_k = 0;
    trk_prv_heading_reset(&t->h_rt);
    trk_prv_heading_reset(&t->h_sm);
}

trk_status_t trk_tracker_init(void *buf, size_t len, const trk_tracker_cfg_t *cfg, const trk_site_t *site,
                              trk_tracker_t **out)
{
    trk_tracker_t *t;
    trk_status_t st;
    int c16;
    if (buf == NULL || site == NULL || out == NULL || ((uintptr_t)buf % TRK_ALIGN) != 0 ||
        site->n_cells == 0) {
        return TRK_E_ARG;
    }
    st = trk_tracker_cfg_check(cfg);
    if (st != TRK_OK) {
        return st;
    }
    c16 = site->n_cells <= TRK_PRV_CELL16_MAX;
    if (len < prv_layout(cfg, c16, NULL, NULL)) {
        return TRK_E_NOMEM;
    }
    t = (trk_tracker_t *)buf;
    /* All of it, not just the header: no page faults and no stale bytes in later updates. */
    memset(buf, 0, prv_layout(cfg, c16, NULL, NULL));
    prv_layout(cfg, c16, t, (unsigned char *)buf);
    t->cfg = *cfg;
    t->site = site;
    t->n_slots = cfg->lag + 1u;
    t->sigma_db = cfg->rss_sigma_db;
    /* the running residual starts where rss_sigma_db puts it */
    t->resid_db2 = (double)(cfg->rss_sigma_db / TRK_TRACKER_SIGMA_AUTO_GAIN) *
                   (double)(cfg->rss_sigma_db / TRK_TRACKER_SIGMA_AUTO_GAIN);
    trk_tracker_reset(t);
    *out = t;
    return TRK_OK;
}
