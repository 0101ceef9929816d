/* Aggregator building blocks; the clock handling is explained in agg.h. */
#include "agg.h"

#include <string.h>

int64_t trkd_clocksync_map(trkd_clocksync_t *cs, int64_t dev_us, int64_t gw_us)
{
    int64_t d = gw_us - dev_us;

    if (!cs->init || d < cs->offset_us - TRKD_CLOCK_RESEED_US || d > cs->offset_us + TRKD_CLOCK_RESEED_US) {
        cs->init = 1;
        cs->offset_us = d;
    } else if (d < cs->offset_us) {
        cs->offset_us = d;
    } else {
        /* Let the estimate follow a slower transport or a drifting crystal, but only slowly:
         * one late read must not shift every later frame. */
        int64_t el = gw_us - cs->last_gw_us;
        int64_t creep = el > 0 ? el / (1000000 / TRKD_CLOCK_CREEP_PPM) : 0;
        cs->offset_us += (d - cs->offset_us) < creep ? (d - cs->offset_us) : creep;
    }
    cs->last_gw_us = gw_us;
    return dev_us + cs->offset_us;
}

int trkd_dedup_check(trkd_dedup_t *d, uint32_t ap, uint8_t seq, int64_t t_us, int64_t horizon_us)
{
    for (unsigned i = 0; i < d->n; i++) {
        int64_t dt = t_us - d->e[i].t_us;
        if (dt < 0)
            dt = -dt;
        if (d->e[i].ap == ap && d->e[i].seq == seq && dt <= horizon_us)
            return 1;
    }
    d->e[d->next].ap = ap;
    d->e[d->next].seq = seq;
    d->e[d->next].t_us = t_us;
    d->next = (d->next + 1) % TRKD_DEDUP_RING;
    if (d->n < TRKD_DEDUP_RING)
        d->n++;
    return 0;
}

void trkd_aggwin_reset(trkd_aggwin_t *w, int64_t k)
{
    w->k = k;
    w->n_frames = 0;
    for (unsigned i = 0; i < TRK_MAX_TAGS; i++) {
        w->tag[i].n_aps = 0;
        w->tag[i].overflow = 0;
    }
}

trk_status_t trkd_aggwin_add(trkd_aggwin_t *w, unsigned slot, uint32_t ap, float rss_dbm)
{
    trkd_aggtag_t *t;

    if (slot >= TRK_MAX_TAGS)
        return TRK_E_ARG;
    t = &w->tag[slot];
    for (uint32_t i = 0; i < t->n_aps; i++) {
        if (t->ap[i].ap == ap) {
            t->ap[i].n++;
            t->ap[i].sum += rss_dbm;
            w->n_frames++;
            return TRK_OK;
        }
    }
    if (t->n_aps >= TRKD_AGG_MAX_APS) {
        t->overflow++;
        return TRK_E_RANGE;
    }
    t->ap[t->n_aps].ap = ap;
    t->ap[t->n_aps].n = 1;
    t->ap[t->n_aps].sum = rss_dbm;
    t->n_aps++;
    w->n_frames++;
    return TRK_OK;
}

void trkd_aggwin_meas(const trkd_aggwin_t *w, unsigned n_tags, const uint64_t *tag_ids,
                      uint32_t entity, double t_s, trk_meas_t *m)
{
    trk_meas_clear(m, entity, t_s);
    if (n_tags > TRK_MAX_TAGS)
        n_tags = TRK_MAX_TAGS;
    m->n_tags = n_tags;
    for (unsigned s = 0; s < n_tags; s++) {
        const trkd_aggtag_t *t = &w->tag[s];
        trk_meas_tag_t *mt = &m->tags[s];
        mt->tag_id = tag_ids[s];
        mt->n_aps = 0;
        /* Insertion into a list kept sorted strongest first, ties by AP id so the order
         * never depends on arrival order. */
        for (uint32_t i = 0; i < t->n_aps; i++) {
            float mean = (float)(t->ap[i].sum / t->ap[i].n);
            uint32_t id = t->ap[i].ap;
            uint32_t pos = mt->n_aps;
            while (pos > 0 && (mt->ap[pos - 1].rss_dbm < mean ||
                               (mt->ap[pos - 1].rss_dbm == mean && mt->ap[pos - 1].ap_id > id)))
                pos--;
            if (pos >= TRK_MAX_MEAS_APS)
                continue;
            if (mt->n_aps < TRK_MAX_MEAS_APS)
                mt->n_aps++;
            memmove(&mt->ap[pos + 1], &mt->ap[pos], (mt->n_aps - 1 - pos) * sizeof mt->ap[0]);
            mt->ap[pos].ap_id = id;
            mt->ap[pos].rss_dbm = mean;
        }
    }
}
