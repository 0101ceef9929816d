/**
 * @file gwtab.h
 * @brief What a tracking trackd keeps per gateway of an MQTT source (mqttsrc.h): its clock
 *        mapping, when it was last heard, whether it is silent; and the filter that drops a
 *        report heard via two gateways. Pure logic (no I/O), so it is unit-tested alone.
 *
 * Clock mapping (docs/trackd.md, "Several gateways"): a report carries the frame's time on
 * its gateway's clock, and its message the gateway time it was sent at. With `clock: map`
 * each gateway gets its own trkd_clocksync_t (agg.h) from gateway time to this tracker's
 * clock, fed with (sent, arrival) of every message: offset = the smallest (arrival - sent)
 * seen, i.e. the gateway's clock offset plus the fastest delivery through the broker,
 * creeping up slowly and re-seeded after a jump (a gateway rebooted with another clock). A
 * report is placed at its gateway time + that offset: how long it waited in its batch does
 * not matter, so every report of a gateway keeps its timing relative to the others. With
 * `clock: synced` the gateways' clocks are taken as this tracker's (NTP or PTP on the
 * site's network). Either way a time later than the tracker's clock is clamped to it, as
 * any frame time is.
 */
#ifndef TRKD_GWTAB_H
#define TRKD_GWTAB_H

#include <stddef.h>
#include <stdint.h>

#include "agg.h"
#include "rawrep.h"
#include "trk/status.h"

/** Gateways one MQTT source follows at most (more are refused and counted). */
#define TRKD_GW_MAX 256

typedef struct trkd_gw {
    char id[TRKD_RAWREP_GW_MAX + 1];
    trkd_clocksync_t clock;
    int64_t last_us;     /**< tracker time of its last message */
    int silent;          /**< 1 after trkd_gwtab_silence() reported it, until it is heard again */
    uint64_t messages;   /**< messages received */
    uint64_t reports;    /**< records handed on */
    uint64_t duplicates; /**< records dropped as another gateway's copy */
    uint64_t silences;   /**< times it went silent */
} trkd_gw_t;

typedef struct trkd_gwtab {
    trkd_gw_t gw[TRKD_GW_MAX];
    unsigned n;
    int synced;        /**< 1: clock: synced */
    int64_t silent_us; /**< a gateway unheard this long is silent */
    uint64_t refused;  /**< messages of gateways beyond TRKD_GW_MAX */
} trkd_gwtab_t;

/**
 * @brief Empties @p t.
 * @param synced    1 for clock: synced, 0 for clock: map
 * @param silent_us silence after which a gateway counts as lost (> 0)
 */
void trkd_gwtab_init(trkd_gwtab_t *t, int synced, int64_t silent_us);

/**
 * @brief The gateway of a message received at @p now_us, added when new.
 * @param t  the table
 * @param id gateway id
 * @param now_us tracker clock
 * @param resumed receives 1 when the gateway was silent (or new: 2), else 0 (may be NULL)
 * @return the gateway; NULL when the table is full (counted in t->refused)
 */
trkd_gw_t *trkd_gwtab_heard(trkd_gwtab_t *t, const char *id, int64_t now_us, int *resumed);

/**
 * @brief A message of @p g sent at @p sent_us on its clock arrived at @p now_us: the clock
 *        mapping (clock: map) learns from it. Call before mapping its reports.
 */
void trkd_gwtab_sent(trkd_gwtab_t *t, trkd_gw_t *g, int64_t sent_us, int64_t now_us);

/**
 * @brief Tracker time of a frame stamped @p t_gw_us by gateway @p g, received at @p now_us
 *        (map: t_gw_us + the gateway's offset; synced: t_gw_us; before any message of @p g
 *        was seen by trkd_gwtab_sent() under map: @p now_us).
 * @return a time <= @p now_us.
 */
int64_t trkd_gwtab_map(trkd_gwtab_t *t, trkd_gw_t *g, int64_t t_gw_us, int64_t now_us);

/**
 * @brief The next gateway that went silent by @p now_us (not heard for silent_us), marked
 *        silent and counted; call until NULL.
 * @return the gateway or NULL.
 */
trkd_gw_t *trkd_gwtab_silence(trkd_gwtab_t *t, int64_t now_us);

/** Slots of the cross-gateway duplicate filter (a power of two). */
#define TRKD_XDEDUP_SLOTS 8192

/**
 * Reports of one packet heard via two gateways (an AP bridged to both, a QoS 1 message
 * delivered twice) are the same (AP, tag, sniffer time) -- or, without a sniffer time, the
 * same (AP, tag, seq) -- within the horizon. A report with neither is never called a
 * duplicate: two readings of one AP cannot be told from one reading sent twice. Keys are
 * 64-bit hashes in an open-addressed table; a full neighbourhood forgets its oldest key, so
 * memory is fixed and a miss costs at most one duplicate counted twice.
 */
typedef struct trkd_xdedup {
    uint64_t key[TRKD_XDEDUP_SLOTS];
    int64_t t_us[TRKD_XDEDUP_SLOTS];
    int64_t horizon_us;
} trkd_xdedup_t;

/** @brief Empties @p d; copies further apart than @p horizon_us (> 0) are different packets. */
void trkd_xdedup_init(trkd_xdedup_t *d, int64_t horizon_us);

/**
 * @brief Checks and remembers one report.
 * @param d the filter
 * @param r the report
 * @param now_us tracker clock
 * @return 1 when it is a copy of a report seen within the horizon, else 0
 */
int trkd_xdedup_check(trkd_xdedup_t *d, const trkd_rawrep_t *r, int64_t now_us);

#endif /* TRKD_GWTAB_H */
