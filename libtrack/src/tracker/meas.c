/* Building measurements: small helpers so callers (the aggregator, tests, bindings) need
 * not touch the fixed arrays by hand. */
#include <string.h>
#include <math.h>
#include "trk/meas.h"

void trk_meas_clear(trk_meas_t *m, uint32_t entity, double t)
{
    memset(m, 0, sizeof(*m));
    m->entity = entity;
    m->t = t;
}

trk_status_t trk_meas_add(trk_meas_t *m, uint32_t tag, uint64_t tag_id, uint32_t ap_id, float rss_dbm)
{
    trk_meas_tag_t *tg;
    if (m == NULL || !(fabsf(rss_dbm) <= TRK_MEAS_MAX_ABS_DBM)) {
        return TRK_E_ARG;
    }
    if (tag >= TRK_MAX_TAGS) {
        return TRK_E_RANGE;
    }
    tg = &m->tags[tag];
    if (tg->n_aps >= TRK_MAX_MEAS_APS) {
        return TRK_E_RANGE;
    }
    while (m->n_tags <= tag) {
        /* A slot opened implicitly starts empty, so skipping a slot never leaves garbage. */
        m->tags[m->n_tags].n_aps = 0;
        m->n_tags++;
    }
    tg->tag_id = tag_id;
    tg->ap[tg->n_aps].ap_id = ap_id;
    tg->ap[tg->n_aps].rss_dbm = rss_dbm;
    tg->n_aps++;
    return TRK_OK;
}
