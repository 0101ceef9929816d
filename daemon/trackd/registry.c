/* Entity registry and window aggregation: see registry.h. */
#include "registry.h"
#include "trka/tag.h"

#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int64_t prv_floordiv(int64_t a, int64_t b)
{
    int64_t q = a / b;
    return (a % b != 0 && ((a < 0) != (b < 0))) ? q - 1 : q;
}

static size_t prv_hash(trkd_tagkey_t k, size_t mask)
{
    uint64_t h = (k.tag ^ ((uint64_t)k.mode << 56)) * UINT64_C(0x9E3779B97F4A7C15);
    return (size_t)(h >> 32) & mask;
}

static int prv_key_eq(trkd_tagkey_t a, trkd_tagkey_t b)
{
    return a.tag == b.tag && a.mode == b.mode;
}

static struct trkd_slot *prv_find(const trkd_registry_t *r, trkd_tagkey_t k)
{
    for (size_t i = prv_hash(k, r->hash_mask);; i = (i + 1) & r->hash_mask) {
        struct trkd_slot *s = &r->hash[i];
        if (!s->used)
            return NULL;
        if (prv_key_eq(s->key, k))
            return s;
    }
}

static int prv_insert(trkd_registry_t *r, trkd_tagkey_t k, uint32_t ent, uint8_t tag)
{
    for (size_t i = prv_hash(k, r->hash_mask);; i = (i + 1) & r->hash_mask) {
        struct trkd_slot *s = &r->hash[i];
        if (!s->used) {
            s->used = 1;
            s->key = k;
            s->ent = ent;
            s->tag = tag;
            return 0;
        }
        if (prv_key_eq(s->key, k))
            return -1;
    }
}

/* Linear probing delete with backward shift, so lookups never need tombstones. */
static void prv_remove(trkd_registry_t *r, trkd_tagkey_t k)
{
    size_t i = prv_hash(k, r->hash_mask);
    while (r->hash[i].used && !prv_key_eq(r->hash[i].key, k))
        i = (i + 1) & r->hash_mask;
    if (!r->hash[i].used)
        return;
    for (;;) {
        size_t j = i;
        r->hash[i].used = 0;
        for (;;) {
            size_t home;
            j = (j + 1) & r->hash_mask;
            if (!r->hash[j].used)
                return;
            home = prv_hash(r->hash[j].key, r->hash_mask);
            /* Move j back to i unless its home lies cyclically in (i, j]. */
            if (i <= j ? (i < home && home <= j) : (i < home || home <= j))
                continue;
            break;
        }
        r->hash[i] = r->hash[j];
        i = j;
    }
}

void trkd_tagkey_format(trkd_tagkey_t key, char *buf, size_t len)
{
    if (trka_tag_format(key.tag, key.mode, buf, len) != TRK_OK && len > 0)
        snprintf(buf, len, "?");
}

trk_status_t trkd_tagkey_parse(const char *s, trkd_tagkey_t *key)
{
    if (!s || !key)
        return TRK_E_ARG;
    return trka_tag_parse(s, strlen(s), 0, &key->tag, &key->mode) == TRK_OK ? TRK_OK : TRK_E_FORMAT;
}

static void prv_entity_clear(trkd_registry_t *r, trkd_entity_t *e)
{
    if (!e->st)
        return;
    for (unsigned w = 0; w < TRKD_AGG_NWIN; w++)
        trkd_aggwin_reset(&e->st->win[w], &r->pool, TRKD_WIN_NONE);
    memset(e->st->dedup, 0, e->n_tags * sizeof e->st->dedup[0]);
}

static size_t prv_state_size(unsigned n_tags)
{
    return sizeof(trkd_entstate_t) + n_tags * sizeof(trkd_dedup_t);
}

/* A window state for n_tags tags, its windows free and owning no blocks. */
static trkd_entstate_t *prv_state_new(unsigned n_tags)
{
    trkd_entstate_t *st = calloc(1, prv_state_size(n_tags));
    if (st)
        for (unsigned w = 0; w < TRKD_AGG_NWIN; w++)
            trkd_aggwin_init(&st->win[w]);
    return st;
}

uint64_t trkd_registry_pool_sums(size_t n_tags, size_t n_unknown, unsigned aps_per_tag, int64_t window_us,
                                 int64_t grace_us)
{
    uint64_t open = 1 + (window_us > 0 ? (uint64_t)((grace_us + window_us - 1) / window_us) : 0);
    uint64_t n = open * (uint64_t)aps_per_tag * ((uint64_t)n_tags + n_unknown);
    return n > TRKD_POOL_MIN_SUMS ? n : TRKD_POOL_MIN_SUMS;
}

static size_t prv_hash_cap(size_t n_keys)
{
    size_t cap = 16;

    while (cap < 2 * n_keys + 2)
        cap *= 2;
    return cap;
}

size_t trkd_registry_mem(unsigned n_entities, unsigned n_tags, int track_unknown, unsigned max_unknown,
                         uint64_t pool_sums, int packets)
{
    size_t n_ent = (size_t)n_entities + (track_unknown ? max_unknown : 0);

    return n_ent * sizeof(trkd_entity_t) + n_entities * sizeof(trkd_entstate_t) +
           n_tags * sizeof(trkd_dedup_t) + (n_ent - n_entities) * prv_state_size(1) +
           prv_hash_cap(n_tags + n_ent - n_entities) * sizeof(((trkd_registry_t *)0)->hash[0]) +
           n_entities * sizeof(trkd_entity_cfg_t) + trkd_aggpool_mem(trkd_aggpool_blocks(pool_sums), packets);
}

void trkd_registry_set_tag_fn(trkd_registry_t *r, trkd_tag_fn on_tag)
{
    r->on_tag = on_tag;
}

/* Tag states are reported for configured tags only: an unknown tag's entity comes and goes
 * with the tag itself. The statuses are TRKD_TAG_* of position.h (0, 1, 2). */
static void prv_tag_state(trkd_registry_t *r, trkd_entity_t *e, unsigned slot, int state, int64_t now_us)
{
    if (!e->configured || e->tag_state[slot] == state)
        return;
    e->tag_state[slot] = (uint8_t)state;
    if (r->on_tag)
        r->on_tag(r->user, e, slot, state, now_us);
}

static void prv_drop(trkd_registry_t *r, trkd_entity_t *e);

/* Tag states and silence timeouts: once per second of gateway time is precise enough for
 * timeouts of seconds, and keeps the per-read cost independent of the number of entities. */
static void prv_periodic(trkd_registry_t *r, int64_t now_us)
{
    if (r->start_us == 0)
        r->start_us = now_us;
    if (now_us < r->next_check_us)
        return;
    r->next_check_us = now_us + 1000000;
    for (unsigned i = 0; i < r->cfg.n_entities; i++) {
        trkd_entity_t *e = &r->ent[i];
        for (unsigned t = 0; t < e->n_tags; t++) {
            if (e->tag_seen_us[t] == 0) {
                if (now_us - r->start_us >= r->cfg.timeout_us)
                    prv_tag_state(r, e, t, 2, now_us);
            } else if (now_us - e->tag_seen_us[t] >= r->cfg.timeout_us) {
                prv_tag_state(r, e, t, 1, now_us);
            }
        }
    }
    for (unsigned i = 0; i < r->n_ent; i++) {
        trkd_entity_t *e = &r->ent[i];
        int open = 0;
        if (!e->active || now_us - e->last_heard_us < r->cfg.timeout_us)
            continue;
        for (unsigned w = 0; w < TRKD_AGG_NWIN; w++)
            open |= e->st->win[w].k != TRKD_WIN_NONE;
        if (!open)
            prv_drop(r, e);
    }
}

trk_status_t trkd_registry_init(trkd_registry_t *r, const trkd_registry_cfg_t *cfg, trkd_meas_fn on_meas,
                                trkd_drop_fn on_drop, void *user)
{
    size_t n_keys = 0, n_tags = 0, cap;
    uint64_t sums;

    if (!r || !cfg || cfg->window_us <= 0 || cfg->grace_us < 0 ||
        cfg->grace_us >= (TRKD_AGG_NWIN - 1) * cfg->window_us || cfg->timeout_us <= 0 ||
        (cfg->n_entities && !cfg->entities))
        return TRK_E_ARG;
    memset(r, 0, sizeof *r);
    r->cfg = *cfg;
    r->kmin = TRKD_WIN_NONE;
    r->on_meas = on_meas;
    r->on_drop = on_drop;
    r->user = user;
    r->n_ent = cfg->n_entities + (cfg->track_unknown ? cfg->max_unknown : 0);
    for (unsigned i = 0; i < cfg->n_entities; i++) {
        if (cfg->entities[i].n_tags == 0 || cfg->entities[i].n_tags > TRK_MAX_TAGS)
            return TRK_E_ARG;
        n_keys += cfg->entities[i].n_tags;
    }
    n_tags = n_keys;
    n_keys += r->n_ent - cfg->n_entities;
    cap = prv_hash_cap(n_keys);
    r->hash = calloc(cap, sizeof *r->hash);
    r->hash_mask = cap - 1;
    r->ent = calloc(r->n_ent ? r->n_ent : 1, sizeof *r->ent);
    r->ecfg = calloc(cfg->n_entities ? cfg->n_entities : 1, sizeof *r->ecfg);
    sums = cfg->pool_sums ? cfg->pool_sums
                          : trkd_registry_pool_sums(n_tags, r->n_ent - cfg->n_entities, TRKD_POOL_APS_PER_TAG,
                                                    cfg->window_us, cfg->grace_us);
    if (!r->hash || !r->ent || !r->ecfg ||
        trkd_aggpool_init(&r->pool, trkd_aggpool_blocks(sums), cfg->combine == TRKD_COMBINE_MAX_PER_PACKET) !=
            TRK_OK) {
        trkd_registry_free(r);
        return TRK_E_NOMEM;
    }
    if (cfg->n_entities)
        memcpy(r->ecfg, cfg->entities, cfg->n_entities * sizeof *r->ecfg);
    r->cfg.entities = r->ecfg;
    for (unsigned i = 0; i < r->n_ent; i++) {
        trkd_entity_t *e = &r->ent[i];
        e->id = i;
        if (i < cfg->n_entities) {
            const trkd_entity_cfg_t *c = &cfg->entities[i];
            e->st = prv_state_new(c->n_tags);
            if (!e->st) {
                trkd_registry_free(r);
                return TRK_E_NOMEM;
            }
            e->configured = 1;
            snprintf(e->name, sizeof e->name, "%s", c->name);
            e->n_tags = c->n_tags;
            memset(e->tag_state, TRKD_TAG_UNREPORTED, sizeof e->tag_state);
            for (unsigned t = 0; t < c->n_tags; t++) {
                e->keys[t] = c->tags[t].key;
                snprintf(e->body[t], sizeof e->body[t], "%s", c->tags[t].body);
                e->offset_db[t] = c->tags[t].offset_db;
                if (prv_insert(r, c->tags[t].key, i, (uint8_t)t) != 0) {
                    trkd_registry_free(r);
                    return TRK_E_CONFIG;
                }
            }
        }
    }
    return TRK_OK;
}

void trkd_registry_free(trkd_registry_t *r)
{
    if (!r)
        return;
    for (unsigned i = 0; r->ent && i < r->n_ent; i++)
        free(r->ent[i].st);
    while (r->free_states) {
        trkd_entstate_t *n = r->free_states->next_free;
        free(r->free_states);
        r->free_states = n;
    }
    free(r->hash);
    free(r->ent);
    free(r->ecfg);
    trkd_aggpool_free(&r->pool);
    r->hash = NULL;
    r->ent = NULL;
    r->ecfg = NULL;
}

trkd_entity_t *trkd_registry_lookup(trkd_registry_t *r, trkd_tagkey_t key, unsigned *slot)
{
    struct trkd_slot *s = prv_find(r, key);
    if (!s)
        return NULL;
    if (slot)
        *slot = s->tag;
    return &r->ent[s->ent];
}

/* A window state for a new unknown-tag entity: a given-back one, else a new one (at most
 * max_unknown exist, as there are at most that many unknown-tag entities). */
static trkd_entstate_t *prv_take_state(trkd_registry_t *r)
{
    trkd_entstate_t *st = r->free_states;

    if (st) {
        r->free_states = st->next_free;
        return st;
    }
    st = prv_state_new(1);
    if (st)
        r->n_unknown_states++;
    return st;
}

static trkd_entity_t *prv_new_unknown(trkd_registry_t *r, trkd_tagkey_t key)
{
    char tag[32];
    /* A flood of new tag ids meets a full table here at once, not after a scan of it. */
    if (r->n_unknown >= r->n_ent - r->cfg.n_entities)
        return NULL;
    for (unsigned i = r->cfg.n_entities; i < r->n_ent; i++) {
        trkd_entity_t *e = &r->ent[i];
        if (e->n_tags == 0) {
            e->st = prv_take_state(r);
            if (!e->st)
                return NULL; /* out of memory: counted as over the limit */
            e->n_tags = 1;
            e->keys[0] = key;
            e->body[0][0] = '\0';
            trkd_tagkey_format(key, tag, sizeof tag);
            snprintf(e->name, sizeof e->name, "tag-%s", tag);
            prv_entity_clear(r, e);
            prv_insert(r, key, i, 0);
            r->n_unknown++;
            return e;
        }
    }
    return NULL;
}

/* The window slot of index k (it holds k, an older closed window, or nothing). */
static trkd_aggwin_t *prv_win(trkd_entity_t *e, int64_t k)
{
    return &e->st->win[(size_t)(((k % TRKD_AGG_NWIN) + TRKD_AGG_NWIN) % TRKD_AGG_NWIN)];
}

static void prv_heard(trkd_registry_t *r, trkd_entity_t *e, unsigned slot, int64_t now_us)
{
    e->active = 1;
    e->last_heard_us = now_us;
    e->tag_seen_us[slot] = now_us;
    prv_tag_state(r, e, slot, 0, now_us);
}

/* MAX_PER_PACKET: merges a copy of the AP's last packet of this tag, in window k or, for a
 * packet whose copies straddle the boundary, in window k - 1 while that is still open.
 * Returns 1 if merged. Never opens a window. */
static int prv_merge(trkd_registry_t *r, trkd_entity_t *e, unsigned slot, int64_t k, uint32_t ap, int has_seq,
                     uint8_t seq, float rss_dbm, int64_t t_us)
{
    for (int64_t j = k; j >= k - 1; j--) {
        trkd_aggwin_t *w = prv_win(e, j);
        if (w->k == j && trkd_aggwin_add_packet(w, &r->pool, slot, ap, rss_dbm, t_us, has_seq, seq,
                                                r->cfg.packet_gap_us, 1, NULL) == TRK_OK)
            return 1;
    }
    return 0;
}

trkd_frame_result_t trkd_registry_frame(trkd_registry_t *r, trkd_tagkey_t key, uint32_t ap, int has_seq,
                                        uint8_t seq, float rss_dbm, int64_t t_us, int64_t now_us)
{
    const int64_t W = r->cfg.window_us;
    unsigned slot = 0;
    trkd_entity_t *e = trkd_registry_lookup(r, key, &slot);
    int64_t k;
    trkd_aggwin_t *w;
    trk_status_t st;
    int dup;

    if (t_us > now_us)
        t_us = now_us;
    k = prv_floordiv(t_us, W);
    if ((k + 1) * W + r->cfg.grace_us <= now_us) {
        r->stats.late++;
        return TRKD_FRAME_LATE;
    }
    if (!e) {
        if (!r->cfg.track_unknown) {
            r->stats.unknown_tag++;
            return TRKD_FRAME_UNKNOWN;
        }
        e = prv_new_unknown(r, key);
        if (!e) {
            r->stats.unknown_full++;
            return TRKD_FRAME_UNKNOWN_FULL;
        }
        slot = 0;
    }
    dup = has_seq && trkd_dedup_check(&e->st->dedup[slot], ap, seq, t_us, r->cfg.dedup_us);
    if (r->cfg.combine == TRKD_COMBINE_MAX_PER_PACKET &&
        prv_merge(r, e, slot, k, ap, has_seq, seq, rss_dbm, t_us)) {
        prv_heard(r, e, slot, now_us);
        r->stats.merged++;
        return TRKD_FRAME_MERGED;
    }
    if (dup) {
        r->stats.duplicate++;
        return TRKD_FRAME_DUPLICATE;
    }
    w = prv_win(e, k);
    if (w->k != k) {
        /* The slot can only hold an older window already closed by advance(): the grace
         * bound in init() guarantees windows k - NWIN + 1 .. k-1 are the only open ones. */
        trkd_aggwin_reset(w, &r->pool, k);
        if (r->kmin == TRKD_WIN_NONE || k < r->kmin)
            r->kmin = k;
    }
    prv_heard(r, e, slot, now_us);
    st = r->cfg.combine == TRKD_COMBINE_MAX_PER_PACKET
             ? trkd_aggwin_add_packet(w, &r->pool, slot, ap, rss_dbm, t_us, has_seq, seq,
                                      r->cfg.packet_gap_us, 0, NULL)
             : trkd_aggwin_add(w, &r->pool, slot, ap, rss_dbm);
    if (st == TRK_E_NOMEM) {
        r->stats.pool_full++;
        return TRKD_FRAME_POOL_FULL;
    }
    if (st != TRK_OK) {
        r->stats.ap_overflow++;
        return TRKD_FRAME_AP_OVERFLOW;
    }
    r->stats.used++;
    return TRKD_FRAME_USED;
}

static void prv_close(trkd_registry_t *r, trkd_entity_t *e, trkd_aggwin_t *w)
{
    uint64_t ids[TRK_MAX_TAGS];
    const int64_t W = r->cfg.window_us;
    int64_t t_us = w->k * W + W / 2;

    for (unsigned t = 0; t < e->n_tags; t++)
        ids[t] = e->keys[t].tag;
    trkd_aggwin_meas(w, &r->pool, e->n_tags, ids, e->id, (double)t_us / 1e6, &r->meas);
    trkd_aggwin_reset(w, &r->pool, TRKD_WIN_NONE);
    r->stats.windows++;
    if (r->on_meas)
        r->on_meas(r->user, e, t_us, &r->meas);
}

/* Smallest open window index over all entities, TRKD_WIN_NONE if none is open. */
static int64_t prv_min_open(const trkd_registry_t *r)
{
    int64_t kmin = TRKD_WIN_NONE;
    for (unsigned i = 0; i < r->n_ent; i++) {
        const trkd_entity_t *e = &r->ent[i];
        if (!e->active)
            continue;
        for (unsigned w = 0; w < TRKD_AGG_NWIN; w++)
            if (e->st->win[w].k != TRKD_WIN_NONE && (kmin == TRKD_WIN_NONE || e->st->win[w].k < kmin))
                kmin = e->st->win[w].k;
    }
    return kmin;
}

/* Closes windows in time order, entities in registry order within one window, so the
 * output order is deterministic for the regression tests. */
static void prv_close_until(trkd_registry_t *r, int64_t now_us, int all)
{
    const int64_t W = r->cfg.window_us;
    /* r->kmin makes the common case (nothing due) O(1); the full scan runs once per closed
     * window index. */
    if (r->kmin == TRKD_WIN_NONE || (!all && (r->kmin + 1) * W + r->cfg.grace_us > now_us))
        return;
    for (;;) {
        int64_t k = prv_min_open(r);
        r->kmin = k;
        if (k == TRKD_WIN_NONE || (!all && (k + 1) * W + r->cfg.grace_us > now_us))
            return;
        for (unsigned i = 0; i < r->n_ent; i++) {
            trkd_entity_t *e = &r->ent[i];
            if (!e->active)
                continue;
            for (unsigned w = 0; w < TRKD_AGG_NWIN; w++)
                if (e->st->win[w].k == k)
                    prv_close(r, e, &e->st->win[w]);
        }
    }
}

static void prv_drop(trkd_registry_t *r, trkd_entity_t *e)
{
    if (r->on_drop)
        r->on_drop(r->user, e);
    r->stats.drops++;
    e->active = 0;
    e->last_heard_us = 0;
    prv_entity_clear(r, e);
    if (!e->configured) {
        prv_remove(r, e->keys[0]);
        e->n_tags = 0;
        e->name[0] = '\0';
        e->st->next_free = r->free_states;
        r->free_states = e->st;
        e->st = NULL;
        r->n_unknown--;
    }
}

void trkd_registry_advance(trkd_registry_t *r, int64_t now_us)
{
    prv_close_until(r, now_us, 0);
    prv_periodic(r, now_us);
}

int64_t trkd_registry_next_deadline(const trkd_registry_t *r)
{
    int64_t d = INT64_MAX;
    if (r->kmin != TRKD_WIN_NONE)
        d = (r->kmin + 1) * r->cfg.window_us + r->cfg.grace_us;
    /* The periodic pass is only needed while someone can time out or a tag can change. */
    if (r->next_check_us != 0)
        for (unsigned i = 0; i < r->n_ent; i++)
            if (r->ent[i].active || r->ent[i].configured) {
                if (r->next_check_us < d)
                    d = r->next_check_us;
                break;
            }
    return d;
}

void trkd_registry_finish(trkd_registry_t *r)
{
    if (r->on_finish_step)
        r->on_finish_step(r->user);
    prv_close_until(r, 0, 1);
    for (unsigned i = 0; i < r->n_ent; i++)
        if (r->ent[i].active) {
            if (r->on_finish_step)
                r->on_finish_step(r->user);
            prv_drop(r, &r->ent[i]);
        }
}
