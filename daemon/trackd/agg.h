/**
 * @file agg.h
 * @brief Aggregator building blocks: sniffer clock mapping, duplicate filter, window sums.
 *
 * Clocks (docs/trackd.md, "Clocks"): every frame carries the gateway time at which its bytes
 * were read. Sniffers that stamp frames with their own clock (microseconds since their boot)
 * let us undo the read latency (USB batching, a node buffering 15 reports in one packet):
 * per source we track offset = min(gateway - device) over the recent past, which is the
 * smallest transport latency seen, and place each frame at device + offset. The estimate may
 * only creep upward slowly (TRKD_CLOCK_CREEP_PPM) so a burst of delayed reads does not move
 * it, and it is re-seeded when the device clock jumps (reboot, wrap the parser could not
 * see, a replug). The mapped time is never later than the read time. Sources without a
 * device clock use the read time as is. Windows are then cut on the gateway time line,
 * which is common to all sources.
 */
#ifndef TRKD_AGG_H
#define TRKD_AGG_H

#include <stddef.h>
#include <stdint.h>
#include "trk/meas.h"
#include "trk/status.h"

/** (tag, AP) pairs one tag can collect in one window; more are counted as overflow. */
#define TRKD_AGG_MAX_APS (TRK_MAX_MEAS_APS + 32)
/** Windows open at once per entity: the current one and the ones still in their grace. */
#define TRKD_AGG_NWIN 4
/** Recent (AP, seq) pairs remembered per tag for the duplicate filter. */
#define TRKD_DEDUP_RING 32
/** A device-minus-gateway step larger than this re-seeds the clock mapping [us]. */
#define TRKD_CLOCK_RESEED_US 2000000
/** Upward creep allowed to the latency estimate, in microseconds per second of gateway time. */
#define TRKD_CLOCK_CREEP_PPM 2000

/** Maps one source's device clock onto the gateway clock. Zero-initialise. */
typedef struct trkd_clocksync {
    int init;
    int64_t offset_us;  /**< gateway - device, smallest latency seen (creeping up slowly) */
    int64_t last_gw_us; /**< gateway time of the previous frame */
} trkd_clocksync_t;

/**
 * @brief Gateway time of a frame stamped @p dev_us on the device clock, read at @p gw_us.
 * @return a time <= @p gw_us.
 */
int64_t trkd_clocksync_map(trkd_clocksync_t *cs, int64_t dev_us, int64_t gw_us);

/** Duplicate filter of one tag: the same (AP, seq) within a horizon is the same packet.
 *  Kept as parallel arrays (424 bytes instead of 520 for an array of padded records). */
typedef struct trkd_dedup {
    int64_t t_us[TRKD_DEDUP_RING];
    uint32_t ap[TRKD_DEDUP_RING];
    uint8_t seq[TRKD_DEDUP_RING];
    unsigned next;
    unsigned n;
} trkd_dedup_t;

/**
 * @brief Checks and remembers one packet.
 * @param d        the tag's filter (zero-initialised before first use)
 * @param ap       AP id that heard it
 * @param seq      802.15.4 sequence number
 * @param t_us     frame time
 * @param horizon_us two copies further apart than this are different packets (the 8-bit
 *                 sequence number wraps every 25.6 s at 10 packets/s)
 * @return 1 if this (ap, seq) was seen within the horizon (a duplicate), else 0.
 */
int trkd_dedup_check(trkd_dedup_t *d, uint32_t ap, uint8_t seq, int64_t t_us, int64_t horizon_us);

/**
 * How the readings of one (tag, AP) pair in a window become its RSS. An AP with several
 * receivers (two radio modules, one per antenna) reports each packet once per receiver that
 * heard it, a few milliseconds apart.
 * - TRKD_COMBINE_MEAN: the mean of every reading (each receiver's copy counts).
 * - TRKD_COMBINE_MAX_PER_PACKET: the readings of one packet are first reduced to their
 *   strongest, then the packets are averaged. Two readings are one packet when both carry a
 *   sequence number and it is the same (within the window), or, when either has none, when
 *   they are at most the packet gap apart (measured from the packet's first reading).
 *   With a single receiver per AP both give the same value.
 */
typedef enum trkd_combine { TRKD_COMBINE_MEAN = 0, TRKD_COMBINE_MAX_PER_PACKET = 1 } trkd_combine_t;

/** Sum of one (tag, AP) pair in a window. */
typedef struct trkd_aggap {
    double sum;
    uint32_t ap;
    uint32_t n; /**< packets (MAX_PER_PACKET) or readings (MEAN) in the sum */
} trkd_aggap_t;

/** TRKD_COMBINE_MAX_PER_PACKET only: the packet the pair heard last. */
typedef struct trkd_aggpkt {
    int64_t t_us; /**< first reading of the last packet */
    float max;    /**< its strongest reading so far (already in sum) */
    uint8_t seq;
    uint8_t has_seq;
} trkd_aggpkt_t;

/** Sums per pool block: a tag's sums in one window are a chain of blocks. */
#define TRKD_AGG_BLOCK 8
/** No block (end of a chain, empty tag). */
#define TRKD_AGG_NOBLK UINT32_MAX

/**
 * The (tag, AP) sums of every open window of every entity, in blocks of TRKD_AGG_BLOCK taken
 * from one free list (docs/trackd.md, "Memory"): an entity uses what it hears, not the
 * 4 windows x 4 tags x TRKD_AGG_MAX_APS it could. Bounded: a reading that needs a new block
 * when none is free is refused and counted (n_full), never lost silently.
 */
typedef struct trkd_aggpool {
    trkd_aggap_t *ap;   /**< [n_blocks * TRKD_AGG_BLOCK] */
    trkd_aggpkt_t *pkt; /**< [n_blocks * TRKD_AGG_BLOCK], NULL unless made for MAX_PER_PACKET */
    uint32_t *next;     /**< [n_blocks] next block of a chain or of the free list */
    uint32_t n_blocks;
    uint32_t free_head;
    uint32_t n_free;
    uint32_t min_free; /**< fewest blocks free so far (the peak use is n_blocks - min_free) */
    uint64_t n_full;   /**< readings refused because no block was free */
} trkd_aggpool_t;

/** @brief Blocks holding at least @p n_sums sums. */
uint32_t trkd_aggpool_blocks(uint64_t n_sums);

/** @brief Bytes trkd_aggpool_init() allocates for @p n_blocks blocks (@p packets: with the
 *         MAX_PER_PACKET records). */
size_t trkd_aggpool_mem(uint32_t n_blocks, int packets);

/**
 * @brief Allocates a pool of @p n_blocks (>= 1) blocks, all free.
 * @param packets 1: also the packet records TRKD_COMBINE_MAX_PER_PACKET needs
 * @return TRK_OK; TRK_E_ARG; TRK_E_NOMEM
 */
trk_status_t trkd_aggpool_init(trkd_aggpool_t *p, uint32_t n_blocks, int packets);

/** @brief Frees the pool's arrays. Safe on a zeroed pool. */
void trkd_aggpool_free(trkd_aggpool_t *p);

/** One tag's sums in a window: a chain of pool blocks. */
/** A tag's sums in one window: a chain of pool blocks, and where its next reading most likely
 *  goes. 16-bit counts (at most TRKD_AGG_MAX_APS): 12 bytes, 4 windows x 4 tags per entity. */
typedef struct trkd_aggtag {
    uint32_t head;     /**< first block, TRKD_AGG_NOBLK when empty */
    uint32_t next_e;   /**< pool index of the entry after the one used last, when next_pos < n_aps */
    uint16_t n_aps;    /**< entries in the chain */
    uint16_t next_pos; /**< that entry's position in the chain (none if >= n_aps) */
} trkd_aggtag_t;
#if TRKD_AGG_MAX_APS > 65535
#error "TRKD_AGG_MAX_APS must fit trkd_aggtag_t's 16-bit counts"
#endif

/** No window: value of trkd_aggwin_t::k when the slot is free. */
#define TRKD_WIN_NONE INT64_MIN

/** One entity's sums for window k = [k W, (k+1) W). */
typedef struct trkd_aggwin {
    int64_t k;
    uint32_t n_frames;
    trkd_aggtag_t tag[TRK_MAX_TAGS];
} trkd_aggwin_t;

/** @brief Makes @p w an empty free window (k = TRKD_WIN_NONE) owning no blocks; once,
 *         before its first trkd_aggwin_reset(). */
void trkd_aggwin_init(trkd_aggwin_t *w);

/** @brief Empties @p w, giving its blocks back to @p p, and gives it window index @p k
 *         (TRKD_WIN_NONE frees it). */
void trkd_aggwin_reset(trkd_aggwin_t *w, trkd_aggpool_t *p, int64_t k);

/**
 * @brief Sum of (tag slot, AP) in @p w, NULL if it has none.
 */
const trkd_aggap_t *trkd_aggwin_find(const trkd_aggwin_t *w, const trkd_aggpool_t *p, unsigned slot,
                                     uint32_t ap);

/**
 * @brief Adds one RSS reading.
 * @param w    window
 * @param p    the pool its blocks come from
 * @param slot tag slot of the entity (< TRK_MAX_TAGS)
 * @param ap   AP id
 * @param rss_dbm reading
 * @return TRK_OK; TRK_E_ARG for a bad slot; TRK_E_RANGE when the tag already has
 *         TRKD_AGG_MAX_APS APs in this window; TRK_E_NOMEM when the reading needs a new
 *         block and the pool has none free (counted in p->n_full). Nothing changes on error.
 */
trk_status_t trkd_aggwin_add(trkd_aggwin_t *w, trkd_aggpool_t *p, unsigned slot, uint32_t ap, float rss_dbm);

/**
 * @brief Adds one reading under TRKD_COMBINE_MAX_PER_PACKET: a new packet, or another
 *        receiver's copy of the (tag, AP) pair's last packet, which replaces that packet's
 *        value when stronger.
 * @param w, p, slot, ap, rss_dbm as trkd_aggwin_add() (@p p made with packets = 1)
 * @param t_us     reading time
 * @param has_seq  1 if @p seq is valid
 * @param seq      sequence number
 * @param gap_us   readings without sequence numbers at most this far apart are one packet
 * @param merge_only 1: only merge into the last packet, never start a new one
 * @param merged   receives 1 if the reading was another copy of the last packet (may be NULL)
 * @return TRK_OK; TRK_E_ARG (also for a pool without packet records); TRK_E_RANGE and
 *         TRK_E_NOMEM as trkd_aggwin_add(); TRK_E_NOTFOUND with
 *         @p merge_only when it is not a copy of the last packet (nothing changed).
 */
trk_status_t trkd_aggwin_add_packet(trkd_aggwin_t *w, trkd_aggpool_t *p, unsigned slot, uint32_t ap,
                                    float rss_dbm, int64_t t_us, int has_seq, uint8_t seq, int64_t gap_us,
                                    int merge_only, int *merged);

/**
 * @brief Converts the sums into a measurement: per tag, the mean RSS per AP, strongest
 *        first, at most TRK_MAX_MEAS_APS APs (the weakest beyond that are dropped).
 * @param w       window
 * @param p       its pool
 * @param n_tags  tag slots of the entity (<= TRK_MAX_TAGS)
 * @param tag_ids wire ids (full 64-bit tag addresses) of the slots
 * @param entity  entity id put into the measurement
 * @param t_s     measurement time [s]
 * @param m       receives the measurement; tags without readings get n_aps = 0
 */
void trkd_aggwin_meas(const trkd_aggwin_t *w, const trkd_aggpool_t *p, unsigned n_tags,
                      const uint64_t *tag_ids, uint32_t entity, double t_s, trk_meas_t *m);

#endif /* TRKD_AGG_H */
