/* Aggregator building blocks; the clock handling is explained in agg.h. */
#include "agg.h"

#include <stdlib.h>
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
    unsigned any = 0;
    /* A packet mostly matches no remembered AP: one pass over the AP ids alone, the whole
     * (zero-initialised) ring, a fixed count the compiler vectorises, rules that out first. */
    for (unsigned i = 0; i < TRKD_DEDUP_RING; i++)
        any |= d->ap[i] == ap;
    for (unsigned i = 0; any && i < d->n; i++) {
        int64_t dt = t_us - d->t_us[i];
        if (dt < 0)
            dt = -dt;
        if (d->ap[i] == ap && d->seq[i] == seq && dt <= horizon_us)
            return 1;
    }
    d->ap[d->next] = ap;
    d->seq[d->next] = seq;
    d->t_us[d->next] = t_us;
    d->next = (d->next + 1) % TRKD_DEDUP_RING;
    if (d->n < TRKD_DEDUP_RING)
        d->n++;
    return 0;
}

uint32_t trkd_aggpool_blocks(uint64_t n_sums)
{
    uint64_t b = (n_sums + TRKD_AGG_BLOCK - 1) / TRKD_AGG_BLOCK;
    return b < 1 ? 1u : b > UINT32_MAX - 1u ? UINT32_MAX - 1u : (uint32_t)b;
}

size_t trkd_aggpool_mem(uint32_t n_blocks, int packets)
{
    size_t per =
        TRKD_AGG_BLOCK * (sizeof(trkd_aggap_t) + (packets ? sizeof(trkd_aggpkt_t) : 0)) + sizeof(uint32_t);
    return (size_t)n_blocks * per;
}

trk_status_t trkd_aggpool_init(trkd_aggpool_t *p, uint32_t n_blocks, int packets)
{
    if (!p || n_blocks == 0 || n_blocks == TRKD_AGG_NOBLK)
        return TRK_E_ARG;
    memset(p, 0, sizeof *p);
    /* calloc: the kernel maps pages as blocks are first used, so resident memory follows the
     * peak use, while the bound --check-config reports is the whole pool. */
    p->ap = calloc((size_t)n_blocks * TRKD_AGG_BLOCK, sizeof *p->ap);
    p->pkt = packets ? calloc((size_t)n_blocks * TRKD_AGG_BLOCK, sizeof *p->pkt) : NULL;
    p->next = malloc((size_t)n_blocks * sizeof *p->next);
    if (!p->ap || !p->next || (packets && !p->pkt)) {
        trkd_aggpool_free(p);
        return TRK_E_NOMEM;
    }
    for (uint32_t b = 0; b < n_blocks; b++)
        p->next[b] = b + 1 < n_blocks ? b + 1 : TRKD_AGG_NOBLK;
    p->n_blocks = n_blocks;
    p->free_head = 0;
    p->n_free = p->min_free = n_blocks;
    return TRK_OK;
}

void trkd_aggpool_free(trkd_aggpool_t *p)
{
    if (!p)
        return;
    free(p->ap);
    free(p->pkt);
    free(p->next);
    memset(p, 0, sizeof *p);
    p->free_head = TRKD_AGG_NOBLK;
}

void trkd_aggwin_init(trkd_aggwin_t *w)
{
    w->k = TRKD_WIN_NONE;
    w->n_frames = 0;
    for (unsigned i = 0; i < TRK_MAX_TAGS; i++) {
        w->tag[i].n_aps = 0;
        w->tag[i].head = TRKD_AGG_NOBLK;
        w->tag[i].next_pos = 0;
        w->tag[i].next_e = TRKD_AGG_NOBLK;
    }
}

void trkd_aggwin_reset(trkd_aggwin_t *w, trkd_aggpool_t *p, int64_t k)
{
    w->k = k;
    w->n_frames = 0;
    for (unsigned i = 0; i < TRK_MAX_TAGS; i++) {
        uint32_t b = w->tag[i].head;
        /* The chain goes back to the front of the free list: the blocks used last are
         * reused first, so the pages touched stay few. */
        while (b != TRKD_AGG_NOBLK) {
            uint32_t nb = p->next[b];
            p->next[b] = p->free_head;
            p->free_head = b;
            p->n_free++;
            b = nb;
        }
        w->tag[i].n_aps = 0;
        w->tag[i].head = TRKD_AGG_NOBLK;
        w->tag[i].next_pos = 0;
        w->tag[i].next_e = TRKD_AGG_NOBLK;
    }
}

/* Index in the pool of the tag's entry for ap, or TRKD_AGG_NOBLK; *pos receives its position
 * in the tag's list, *last the tag's last block (TRKD_AGG_NOBLK for an empty tag) when there
 * is no entry. The entry after the one used last is tried first (next_e). */
static uint32_t prv_find(const trkd_aggtag_t *t, const trkd_aggpool_t *p, uint32_t ap, uint32_t *last,
                         uint32_t *pos)
{
    uint32_t b = t->head, left = t->n_aps;
    if (t->next_pos < t->n_aps && p->ap[t->next_e].ap == ap) {
        *pos = t->next_pos;
        return t->next_e;
    }
    *last = TRKD_AGG_NOBLK;
    while (b != TRKD_AGG_NOBLK) {
        /* every block but the last is full: one bound per block, not per entry */
        const trkd_aggap_t *e = &p->ap[(size_t)b * TRKD_AGG_BLOCK];
        uint32_t m = left < TRKD_AGG_BLOCK ? left : TRKD_AGG_BLOCK;
        for (uint32_t j = 0; j < m; j++)
            if (e[j].ap == ap) {
                *pos = t->n_aps - left + j;
                return b * TRKD_AGG_BLOCK + j;
            }
        left -= m;
        *last = b;
        b = p->next[b];
    }
    return TRKD_AGG_NOBLK;
}

/* The tag's entry e at position pos took a reading: the next one is the guess for the next
 * reading (one line reports its APs in the same order packet after packet, so the search
 * through the tag's list, up to 57 entries here, mostly ends at the first look). A guess that
 * misses costs one comparison. */
static void prv_used(trkd_aggtag_t *t, const trkd_aggpool_t *p, uint32_t e, uint32_t pos)
{
    uint32_t nb = p->next[e / TRKD_AGG_BLOCK];
    t->next_pos = (uint16_t)(pos + 1);
    if ((e + 1) % TRKD_AGG_BLOCK != 0)
        t->next_e = e + 1;
    else
        t->next_e = nb == TRKD_AGG_NOBLK ? TRKD_AGG_NOBLK : nb * TRKD_AGG_BLOCK;
}

const trkd_aggap_t *trkd_aggwin_find(const trkd_aggwin_t *w, const trkd_aggpool_t *p, unsigned slot,
                                     uint32_t ap)
{
    uint32_t last, pos, e;
    if (slot >= TRK_MAX_TAGS)
        return NULL;
    e = prv_find(&w->tag[slot], p, ap, &last, &pos);
    return e == TRKD_AGG_NOBLK ? NULL : &p->ap[e];
}

/* A new entry holding one packet, or TRKD_AGG_NOBLK (TRK_E_RANGE / TRK_E_NOMEM in *st) when
 * the tag is full or the pool has no free block. last: the tag's last block. */
static uint32_t prv_new(trkd_aggtag_t *t, trkd_aggpool_t *p, uint32_t last, uint32_t ap, float rss_dbm,
                        int64_t t_us, int has_seq, uint8_t seq, trk_status_t *st)
{
    uint32_t e;
    if (t->n_aps >= TRKD_AGG_MAX_APS) {
        *st = TRK_E_RANGE;
        return TRKD_AGG_NOBLK;
    }
    if (t->n_aps % TRKD_AGG_BLOCK == 0) {
        uint32_t b = p->free_head;
        if (b == TRKD_AGG_NOBLK) {
            p->n_full++;
            *st = TRK_E_NOMEM;
            return TRKD_AGG_NOBLK;
        }
        p->free_head = p->next[b];
        if (--p->n_free < p->min_free)
            p->min_free = p->n_free;
        p->next[b] = TRKD_AGG_NOBLK;
        if (last == TRKD_AGG_NOBLK)
            t->head = b;
        else
            p->next[last] = b;
        last = b;
    }
    e = last * TRKD_AGG_BLOCK + t->n_aps % TRKD_AGG_BLOCK;
    t->n_aps++;
    p->ap[e].ap = ap;
    p->ap[e].n = 1;
    p->ap[e].sum = rss_dbm;
    if (p->pkt) {
        p->pkt[e].t_us = t_us;
        p->pkt[e].max = rss_dbm;
        p->pkt[e].seq = seq;
        p->pkt[e].has_seq = (uint8_t)(has_seq != 0);
    }
    *st = TRK_OK;
    return e;
}

trk_status_t trkd_aggwin_add(trkd_aggwin_t *w, trkd_aggpool_t *p, unsigned slot, uint32_t ap, float rss_dbm)
{
    trk_status_t st = TRK_OK;
    trkd_aggtag_t *t;
    uint32_t last, pos, e;

    if (slot >= TRK_MAX_TAGS)
        return TRK_E_ARG;
    t = &w->tag[slot];
    e = prv_find(t, p, ap, &last, &pos);
    if (e != TRKD_AGG_NOBLK) {
        p->ap[e].n++;
        p->ap[e].sum += rss_dbm;
    } else if ((e = prv_new(t, p, last, ap, rss_dbm, 0, 0, 0, &st)) == TRKD_AGG_NOBLK) {
        return st;
    } else {
        pos = t->n_aps - 1;
    }
    prv_used(t, p, e, pos);
    w->n_frames++;
    return TRK_OK;
}

/* Is a reading at t_us (seq if has_seq) another copy of the last packet k? */
static int prv_same_packet(const trkd_aggpkt_t *k, int64_t t_us, int has_seq, uint8_t seq, int64_t gap_us)
{
    int64_t dt = t_us - k->t_us;
    if (has_seq && k->has_seq)
        return seq == k->seq;
    return (dt < 0 ? -dt : dt) <= gap_us;
}

trk_status_t trkd_aggwin_add_packet(trkd_aggwin_t *w, trkd_aggpool_t *p, unsigned slot, uint32_t ap,
                                    float rss_dbm, int64_t t_us, int has_seq, uint8_t seq, int64_t gap_us,
                                    int merge_only, int *merged)
{
    trk_status_t st = TRK_OK;
    trkd_aggtag_t *t;
    uint32_t last, pos, e;

    if (merged)
        *merged = 0;
    if (slot >= TRK_MAX_TAGS || !p->pkt)
        return TRK_E_ARG;
    t = &w->tag[slot];
    e = prv_find(t, p, ap, &last, &pos);
    if (e != TRKD_AGG_NOBLK && prv_same_packet(&p->pkt[e], t_us, has_seq, seq, gap_us)) {
        /* The sum holds the packet's strongest reading so far: swap it for a stronger one. */
        if (rss_dbm > p->pkt[e].max) {
            p->ap[e].sum += (double)rss_dbm - (double)p->pkt[e].max;
            p->pkt[e].max = rss_dbm;
        }
        prv_used(t, p, e, pos);
        w->n_frames++;
        if (merged)
            *merged = 1;
        return TRK_OK;
    }
    if (merge_only)
        return TRK_E_NOTFOUND;
    if (e != TRKD_AGG_NOBLK) {
        p->ap[e].n++;
        p->ap[e].sum += rss_dbm;
        p->pkt[e].t_us = t_us;
        p->pkt[e].max = rss_dbm;
        p->pkt[e].seq = seq;
        p->pkt[e].has_seq = (uint8_t)(has_seq != 0);
    } else if ((e = prv_new(t, p, last, ap, rss_dbm, t_us, has_seq, seq, &st)) == TRKD_AGG_NOBLK) {
        return st;
    } else {
        pos = t->n_aps - 1;
    }
    prv_used(t, p, e, pos);
    w->n_frames++;
    return TRK_OK;
}

void trkd_aggwin_meas(const trkd_aggwin_t *w, const trkd_aggpool_t *p, unsigned n_tags,
                      const uint64_t *tag_ids, uint32_t entity, double t_s, trk_meas_t *m)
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
        for (uint32_t i = 0, b = t->head; i < t->n_aps; i++) {
            const trkd_aggap_t *a = &p->ap[(size_t)b * TRKD_AGG_BLOCK + i % TRKD_AGG_BLOCK];
            float mean = (float)(a->sum / a->n);
            uint32_t id = a->ap;
            uint32_t pos = mt->n_aps;
            if (i % TRKD_AGG_BLOCK == TRKD_AGG_BLOCK - 1)
                b = p->next[b];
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
