/**
 * @file registry.h
 * @brief The entity registry and the per-window aggregation on top of it.
 *
 * Entities are the configured people/assets, each wearing 1..TRK_MAX_TAGS tags (with a body
 * position), plus, when enabled, one entity per unknown tag up to a maximum, so memory stays
 * bounded under a flood of new tag ids. Frames are summed per entity, per tag, per AP in
 * windows of W microseconds aligned to multiples of W on the gateway clock; window k closes
 * when the clock reaches (k + 1) W + grace, and is then handed to the measurement callback.
 * A frame for a window that has already closed is late: counted and dropped. An entity not
 * heard for the silence timeout is dropped (drop callback: the tracking glue flushes and
 * frees its tracker); an unknown-tag entity also gives its slot back.
 *
 * Memory: trkd_registry_init() allocates the entity table (about 300 bytes per configured
 * entity and per unknown-tag slot, plus 2 hash entries of 24 bytes per tag), the window
 * state of the configured entities and the window pool. The window state (trkd_entstate_t:
 * the open windows' heads, 192 bytes, and one 424-byte duplicate filter per tag) of an
 * unknown-tag entity is taken when the tag is first heard and given back to a free list when
 * it is dropped; at most max_unknown states exist at once. The (tag, AP) sums of every open
 * window live in one pool shared by all entities (agg.h, trkd_aggpool_t), sized at init
 * (cfg.pool_sums; trkd_registry_pool_sums() is the default): a reading that needs a sum when
 * the pool is full is refused and counted (stats.pool_full), as one beyond TRKD_AGG_MAX_APS
 * per tag is (stats.ap_overflow). trkd_registry_mem() is the bound --check-config compares.
 */
#ifndef TRKD_REGISTRY_H
#define TRKD_REGISTRY_H

#include <stddef.h>
#include <stdint.h>
#include "agg.h"
#include "trk/meas.h"
#include "trk/status.h"

#define TRKD_BODY_MAX 16
/** Entity name length, = TRKD_ENTITY_NAME_MAX of position.h (checked in emit.c). */
#define TRKD_REG_NAME_MAX 64

/** A tag address as the adapters deliver it (trka_frame_t::tag, tag_mode 16, 48 or 64). */
typedef struct trkd_tagkey {
    uint64_t tag;
    uint8_t mode;
} trkd_tagkey_t;

typedef struct trkd_tag_cfg {
    trkd_tagkey_t key;
    char body[TRKD_BODY_MAX]; /**< body mount (trk_body_mount_parse() name), "" if not given */
    float offset_db;          /**< calibration offset of the tag (seed sec. 3.6.2.2) [dB] */
} trkd_tag_cfg_t;

typedef struct trkd_entity_cfg {
    char name[TRKD_REG_NAME_MAX];
    unsigned n_tags;
    trkd_tag_cfg_t tags[TRK_MAX_TAGS];
} trkd_entity_cfg_t;

typedef struct trkd_registry_cfg {
    int64_t window_us;     /**< W, > 0 */
    int64_t grace_us;      /**< 0 .. (TRKD_AGG_NWIN - 1) * W - 1 */
    int64_t timeout_us;    /**< silence after which an entity is dropped, > 0 */
    int64_t dedup_us;      /**< duplicate horizon */
    int combine;           /**< trkd_combine_t: several receivers' copies of one packet (agg.h) */
    int64_t packet_gap_us; /**< MAX_PER_PACKET: copies without sequence numbers within this are one packet */
    int track_unknown;     /**< 1: unknown tags become entities */
    unsigned max_unknown;  /**< at most this many at once */
    unsigned n_entities;
    const trkd_entity_cfg_t *entities; /**< copied by init */
    uint64_t pool_sums; /**< (tag, AP) sums the window pool holds; 0 = trkd_registry_pool_sums()
                                 with TRKD_POOL_APS_PER_TAG */
} trkd_registry_cfg_t;

/** Default of aggregator.aps_per_tag: APs the window pool is sized for per tag and open window. */
#define TRKD_POOL_APS_PER_TAG 32
/** The pool holds at least this many sums (256 KiB), so a small site never runs short. */
#define TRKD_POOL_MIN_SUMS 16384

/**
 * @brief Sums the window pool needs so that every tag slot (@p n_tags configured tags plus
 *        @p n_unknown unknown-tag slots) can be heard by @p aps_per_tag APs in each window
 *        open at once (1 + ceil(grace / window)), at least TRKD_POOL_MIN_SUMS.
 */
uint64_t trkd_registry_pool_sums(size_t n_tags, size_t n_unknown, unsigned aps_per_tag, int64_t window_us,
                                 int64_t grace_us);

/** An entity's open windows (their sums are in the registry's pool) and its tags' duplicate
 *  filters, one per tag (allocated with the entity's tag count). */
typedef struct trkd_entstate {
    trkd_aggwin_t win[TRKD_AGG_NWIN];
    struct trkd_entstate *next_free; /**< on the registry's free list */
    trkd_dedup_t dedup[];
} trkd_entstate_t;

typedef struct trkd_entity {
    uint32_t id; /**< index in the registry */
    char name[TRKD_REG_NAME_MAX];
    int configured;
    int active; /**< heard since the last drop */
    unsigned n_tags;
    trkd_tagkey_t keys[TRK_MAX_TAGS];
    char body[TRK_MAX_TAGS][TRKD_BODY_MAX];
    float offset_db[TRK_MAX_TAGS];
    int64_t tag_seen_us[TRK_MAX_TAGS]; /**< last time each tag was heard, 0 = never */
    uint8_t tag_state[TRK_MAX_TAGS];   /**< trkd_tag_state_t last reported, TRKD_TAG_UNREPORTED before */
    struct trkd_entstate *st;          /**< window sums and duplicate filter; NULL for a
                                              free unknown-tag slot */
    int64_t last_heard_us;
    void *track; /**< owned by the tracking glue */
} trkd_entity_t;

/** Registry-wide frame counters. */
typedef struct trkd_registry_stats {
    uint64_t used, duplicate, late, unknown_tag, unknown_full, ap_overflow;
    uint64_t merged;    /**< MAX_PER_PACKET: another receiver's copy of a packet already counted */
    uint64_t pool_full; /**< dropped: the window pool had no free sum */
    uint64_t windows, drops;
} trkd_registry_stats_t;

/** Called for each closed window with data: @p t_us is the window centre. */
typedef void (*trkd_meas_fn)(void *user, trkd_entity_t *e, int64_t t_us, const trk_meas_t *m);
/** Called when an entity is dropped after its silence timeout (or at shutdown). */
typedef void (*trkd_drop_fn)(void *user, trkd_entity_t *e);

/** tag_state before any status was reported. The other values are position.h's
 *  trkd_tag_state_t: 0 reporting, 1 silent, 2 never_seen. */
#define TRKD_TAG_UNREPORTED 0xFF
/**
 * Called when a configured tag changes state: reporting (heard, first time or after a
 * silence), silent (not heard for the silence timeout), never_seen (not heard during the
 * first silence timeout since the start). @p state is a trkd_tag_state_t value.
 */
typedef void (*trkd_tag_fn)(void *user, const trkd_entity_t *e, unsigned slot, int state, int64_t now_us);

typedef struct trkd_registry {
    trkd_registry_cfg_t cfg;
    trkd_entity_cfg_t *ecfg;
    trkd_entity_t *ent;
    unsigned n_ent;               /**< configured + max_unknown */
    unsigned n_unknown;           /**< unknown-tag entities in use */
    trkd_aggpool_t pool;          /**< the (tag, AP) sums of every open window */
    trkd_entstate_t *free_states; /**< unknown-tag states given back, for reuse */
    size_t n_unknown_states;      /**< unknown-tag states allocated (<= max_unknown) */
    struct trkd_slot {
        trkd_tagkey_t key;
        uint32_t ent;
        uint8_t tag;
        uint8_t used;
    } * hash;
    size_t hash_mask;
    trkd_meas_fn on_meas;
    trkd_drop_fn on_drop;
    trkd_tag_fn on_tag;
    void (*on_finish_step)(void *user); /**< optional: called by finish() before each burst of output
                                             (the windows' close, each entity's drop), e.g. to let a
                                             slow reader catch up during a fast replay */
    void *user;
    int64_t start_us;      /* first clock value seen by advance(), 0 before */
    int64_t next_check_us; /* next pass over tags and silence timeouts */
    int64_t kmin;          /* smallest open window index of any entity, or TRKD_WIN_NONE */
    trkd_registry_stats_t stats;
    trk_meas_t meas; /* scratch, too large for small stacks */
} trkd_registry_t;

/** Outcome of one frame. */
typedef enum trkd_frame_result {
    TRKD_FRAME_USED = 0,
    TRKD_FRAME_DUPLICATE,
    TRKD_FRAME_LATE,
    TRKD_FRAME_UNKNOWN,      /**< tag not configured and unknown tags not tracked */
    TRKD_FRAME_UNKNOWN_FULL, /**< unknown tag, but max_unknown are already tracked */
    TRKD_FRAME_AP_OVERFLOW,
    TRKD_FRAME_MERGED,   /**< MAX_PER_PACKET: a copy of a packet the AP already reported */
    TRKD_FRAME_POOL_FULL /**< the window pool had no free sum (stats.pool_full) */
} trkd_frame_result_t;

/**
 * @brief Allocates and fills the registry.
 * @return TRK_OK; TRK_E_ARG for NULL or bad cfg values; TRK_E_CONFIG if a tag is worn by two
 *         entities; TRK_E_NOMEM if allocation fails (the pool: cfg.pool_sums too large).
 */
trk_status_t trkd_registry_init(trkd_registry_t *r, const trkd_registry_cfg_t *cfg, trkd_meas_fn on_meas,
                                trkd_drop_fn on_drop, void *user);

/**
 * @brief The most memory a registry with these settings can use [bytes]: tables at start,
 *        a window state for every configured entity and every unknown-tag slot, and the
 *        window pool of @p pool_sums sums (@p packets: combine max_per_packet, 32 instead
 *        of 16 bytes a sum).
 */
size_t trkd_registry_mem(unsigned n_entities, unsigned n_tags, int track_unknown, unsigned max_unknown,
                         uint64_t pool_sums, int packets);

/** @brief Sets the tag status callback (optional). */
void trkd_registry_set_tag_fn(trkd_registry_t *r, trkd_tag_fn on_tag);

/** @brief Frees what init allocated (no callbacks). Safe on a zeroed registry. */
void trkd_registry_free(trkd_registry_t *r);

/**
 * @brief Adds one frame. Call trkd_registry_advance(@p now_us) first, so windows whose
 *        grace ran out are closed and the late test is exact.
 * @param key     tag address
 * @param ap      AP id that heard it
 * @param has_seq 1 if @p seq is valid (else the duplicate filter is skipped). Under
 *                TRKD_COMBINE_MAX_PER_PACKET a copy of the AP's last packet of this tag
 *                (same seq, or within the packet gap; in this window or the one before,
 *                while it is open) is merged (the stronger copy counts) before the
 *                duplicate filter is asked.
 * @param seq     sequence number
 * @param rss_dbm RSS
 * @param t_us    frame time on the gateway clock (<= now)
 * @param now_us  gateway clock
 */
trkd_frame_result_t trkd_registry_frame(trkd_registry_t *r, trkd_tagkey_t key, uint32_t ap, int has_seq,
                                        uint8_t seq, float rss_dbm, int64_t t_us, int64_t now_us);

/** @brief Closes every window whose grace ended by @p now_us, then drops silent entities. */
void trkd_registry_advance(trkd_registry_t *r, int64_t now_us);

/** @brief Earliest time at which advance() has something to do, INT64_MAX if never. */
int64_t trkd_registry_next_deadline(const trkd_registry_t *r);

/** @brief End of input: closes all open windows now, then drops every active entity
 *         (calling on_finish_step, when set, before each of these bursts). */
void trkd_registry_finish(trkd_registry_t *r);

/** @brief Looks a tag up. @return the entity or NULL; @p slot receives the tag slot. */
trkd_entity_t *trkd_registry_lookup(trkd_registry_t *r, trkd_tagkey_t key, unsigned *slot);

/** @brief Formats a tag address in its one text form (trka/tag.h): "0x11f4" (short),
 *         "0x00124b0001020304" (extended), "aa:bb:cc:dd:ee:ff" (BLE); "?" for a bad mode. */
void trkd_tagkey_format(trkd_tagkey_t key, char *buf, size_t len);

/**
 * @brief Parses a tag address as trka_tag_parse() does without TRKA_TAG_LOOSE: "0x" + 1..4
 *        hex digits (short), 16 hex digits with or without "0x" or eight ':'-separated octets
 *        (extended), 12 hex digits or six octets (BLE).
 * @return TRK_OK; TRK_E_FORMAT; TRK_E_ARG for NULL.
 */
trk_status_t trkd_tagkey_parse(const char *s, trkd_tagkey_t *key);

#endif /* TRKD_REGISTRY_H */
