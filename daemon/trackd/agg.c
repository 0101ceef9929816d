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

/* The (slot, ap) entry, NULL if the tag has none in this window. */
static trkd_aggap_t *prv_find(trkd_aggtag_t *t, uint32_t ap)
{
    for (uint32_t i = 0; i < t->n_aps; i++)
        if (t->ap[i].ap == ap)
            return &t->ap[i];
    return NULL;
}

/* A new entry holding one packet, or NULL (counted as overflow) when the tag is full. */
static trkd_aggap_t *prv_new(trkd_aggtag_t *t, uint32_t ap, float rss_dbm, int64_t t_us, int has_seq,
                             uint8_t seq)
{
    trkd_aggap_t *a;
    if (t->n_aps >= TRKD_AGG_MAX_APS) {
        t->overflow++;
        return NULL;
    }
    a = &t->ap[t->n_aps++];
    a->ap = ap;
    a->n = 1;
    a->sum = rss_dbm;
    a->pkt_t_us = t_us;
    a->pkt_max = rss_dbm;
    a->pkt_seq = seq;
    a->pkt_has_seq = (uint8_t)(has_seq != 0);
    return a;
}

trk_status_t trkd_aggwin_add(trkd_aggwin_t *w, unsigned slot, uint32_t ap, float rss_dbm)
{
    trkd_aggap_t *a;

    if (slot >= TRK_MAX_TAGS)
        return TRK_E_ARG;
    a = prv_find(&w->tag[slot], ap);
    if (a) {
        a->n++;
        a->sum += rss_dbm;
    } else if (!prv_new(&w->tag[slot], ap, rss_dbm, 0, 0, 0)) {
        return TRK_E_RANGE;
    }
    w->n_frames++;
    return TRK_OK;
}

/* Is a reading at t_us (seq if has_seq) another copy of a's last packet? */
static int prv_same_packet(const trkd_aggap_t *a, int64_t t_us, int has_seq, uint8_t seq, int64_t gap_us)
{
    int64_t dt = t_us - a->pkt_t_us;
    if (has_seq && a->pkt_has_seq)
        return seq == a->pkt_seq;
    return (dt < 0 ? -dt : dt) <= gap_us;
}

trk_status_t trkd_aggwin_add_packet(trkd_aggwin_t *w, unsigned slot, uint32_t ap, float rss_dbm,
                                    int64_t t_us, int has_seq, uint8_t seq, int64_t gap_us,
                                    int merge_only, int *merged)
{
    trkd_aggap_t *a;

    if (merged)
        *merged = 0;
    if (slot >= TRK_MAX_TAGS)
        return TRK_E_ARG;
    a = prv_find(&w->tag[slot], ap);
    if (a && prv_same_packet(a, t_us, has_seq, seq, gap_us)) {
        /* The sum holds the packet's strongest reading so far: swap it for a stronger one. */
        if (rss_dbm > a->pkt_max) {
            a->sum += (double)rss_dbm - (double)a->pkt_max;
            a->pkt_max = rss_dbm;
        }
        w->n_frames++;
        if (merged)
            *merged = 1;
        return TRK_OK;
    }
    if (merge_only)
        return TRK_E_NOTFOUND;
    if (a) {
        a->n++;
        a->sum += rss_dbm;
        a->pkt_t_us = t_us;
        a->pkt_max = rss_dbm;
        a->pkt_seq = seq;
        a->pkt_has_seq = (uint8_t)(has_seq != 0);
    } else if (!prv_new(&w->tag[slot], ap, rss_dbm, t_us, has_seq, seq)) {
        return TRK_E_RANGE;
    }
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
