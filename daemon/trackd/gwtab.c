/* Gateways of an MQTT source and the cross-gateway duplicate filter: see gwtab.h. */
#include "gwtab.h"

#include <string.h>

void trkd_gwtab_init(trkd_gwtab_t *t, int synced, int64_t silent_us)
{
    memset(t, 0, sizeof *t);
    t->synced = synced;
    t->silent_us = silent_us;
}

trkd_gw_t *trkd_gwtab_heard(trkd_gwtab_t *t, const char *id, int64_t now_us, int *resumed)
{
    trkd_gw_t *g = NULL;
    int how = 0;

    /* Linear: a source follows tens of gateways, and each message carries many reports. */
    for (unsigned i = 0; i < t->n && !g; i++)
        if (strcmp(t->gw[i].id, id) == 0)
            g = &t->gw[i];
    if (!g) {
        if (t->n >= TRKD_GW_MAX || strlen(id) > TRKD_RAWREP_GW_MAX) {
            t->refused++;
            return NULL;
        }
        g = &t->gw[t->n++];
        memset(g, 0, sizeof *g);
        memcpy(g->id, id, strlen(id) + 1);
        how = 2;
    } else if (g->silent) {
        g->silent = 0;
        how = 1;
    }
    g->last_us = now_us;
    g->messages++;
    if (resumed)
        *resumed = how;
    return g;
}

void trkd_gwtab_sent(trkd_gwtab_t *t, trkd_gw_t *g, int64_t sent_us, int64_t now_us)
{
    if (!t->synced)
        (void)trkd_clocksync_map(&g->clock, sent_us, now_us);
}

int64_t trkd_gwtab_map(trkd_gwtab_t *t, trkd_gw_t *g, int64_t t_gw_us, int64_t now_us)
{
    int64_t m;

    if (t->synced)
        m = t_gw_us;
    else if (g->clock.init)
        m = t_gw_us + g->clock.offset_us;
    else
        m = now_us;
    return m < now_us ? m : now_us;
}

trkd_gw_t *trkd_gwtab_silence(trkd_gwtab_t *t, int64_t now_us)
{
    for (unsigned i = 0; i < t->n; i++) {
        trkd_gw_t *g = &t->gw[i];
        if (!g->silent && now_us - g->last_us >= t->silent_us) {
            g->silent = 1;
            g->silences++;
            return g;
        }
    }
    return NULL;
}

void trkd_xdedup_init(trkd_xdedup_t *d, int64_t horizon_us)
{
    memset(d->key, 0, sizeof d->key);
    memset(d->t_us, 0, sizeof d->t_us);
    d->horizon_us = horizon_us;
}

/* splitmix64's finaliser over h ^ v: every input bit reaches every output bit, so keys that
 * differ in one field differ everywhere (the free-slot bit below costs nothing). */
static uint64_t prv_mix(uint64_t h, uint64_t v)
{
    h ^= v + 0x9e3779b97f4a7c15ull;
    h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
    h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
    return h ^ (h >> 31);
}

/* Probes this many slots from the key's home slot. */
#define PRV_PROBE 8

int trkd_xdedup_check(trkd_xdedup_t *d, const trkd_rawrep_t *r, int64_t now_us)
{
    uint64_t k = prv_mix(prv_mix(prv_mix(0x51ed270b27a3c5e1ull, r->tag), r->tag_mode), r->ap);
    unsigned home, victim, i;
    int free_seen;

    if (r->t_kind != TRKD_RAWREP_T_NONE)
        k = prv_mix(prv_mix(k, r->t_kind), (uint64_t)r->t_sniffer);
    else if (r->has_seq)
        k = prv_mix(prv_mix(k, 0x100u), r->seq);
    else
        return 0;
    k |= 1; /* 0 marks a free slot */
    home = (unsigned)(k >> 40) & (TRKD_XDEDUP_SLOTS - 1);
    /* The whole neighbourhood is searched before a slot is taken: an older key that expired
     * may sit in front of this one. The slot taken is the first free or expired one, else
     * the oldest. */
    victim = home;
    for (i = 0, free_seen = 0; i < PRV_PROBE; i++) {
        unsigned s = (home + i) & (TRKD_XDEDUP_SLOTS - 1);
        int fresh = d->key[s] != 0 && now_us - d->t_us[s] <= d->horizon_us;
        if (fresh && d->key[s] == k)
            return 1;
        if (!fresh && !free_seen) {
            victim = s;
            free_seen = 1;
        } else if (fresh && !free_seen && d->t_us[s] < d->t_us[victim]) {
            victim = s;
        }
    }
    d->key[victim] = k;
    d->t_us[victim] = now_us;
    return 0;
}
