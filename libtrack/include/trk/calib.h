/**
 * @file trk/calib.h
 * @brief Device self-calibration from RSS histograms (seed sec. 4.3.3, eq. 4.6; Laoudias,
 *        Piche, Panayiotou 2013), without ground truth.
 *
 * A device (tag, or tag + sniffer type) reports RSS with an unknown bias. Collected during
 * ordinary walking, the distribution of its readings resembles the distribution of the radio
 * map values over the building, so the quantile functions of the two can be matched:
 *  - shift (seed eq. 4.6): bias = median over y in {0.1, ..., 0.9} of Q_ref(y) - Q_meas(y);
 *    calibrated RSS = RSS + bias.
 *  - linear (the original method): Q_ref(y) ~ a Q_meas(y) + b by least squares over the
 *    same nine quantiles; calibrated RSS = a RSS + b.
 * The seed works in path loss (-RSS); in RSS the sign of the bias flips once more, so the
 * formulas above already give the value to add to a measured RSS.
 *
 * Histograms have 1 dB bins over [TRK_HIST_MIN_DBM, TRK_HIST_MAX_DBM]; values outside are
 * counted in the edge bins. The struct has a fixed size, so one per device can live in
 * static memory on a small board.
 *
 * "seed": the thesis this library implements; full citation and equation table in
 * docs/references.md.
 */
#ifndef TRK_CALIB_H
#define TRK_CALIB_H

#include <stdint.h>
#include "trk/status.h"
#include "trk/site.h"
#include "trk/meas.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Lowest histogram bin centre [dBm]. */
#define TRK_HIST_MIN_DBM (-150)
/** Highest histogram bin centre [dBm]; raw readers of badly offset radios may report > 0. */
#define TRK_HIST_MAX_DBM 30
/** Number of 1 dB bins. */
#define TRK_HIST_BINS (TRK_HIST_MAX_DBM - TRK_HIST_MIN_DBM + 1)
/** Quantiles matched by both calibrations: y = 0.1, 0.2, ..., 0.9 (seed eq. 4.6). */
#define TRK_CALIB_QUANTILES 9
/** Readings a device needs before a calibration is attempted by default (seed: ~14 s at
 *  5 Hz with several APs per packet is a few hundred readings). */
#define TRK_CALIB_DEFAULT_MIN_COUNT 200u

/** A 1 dB histogram of RSS values. Zero-initialise or trk_hist_clear(). */
typedef struct trk_hist {
    uint32_t n;                    /**< values counted */
    uint32_t count[TRK_HIST_BINS]; /**< count[i]: values rounding to TRK_HIST_MIN_DBM + i */
} trk_hist_t;

/** Result of a calibration: calibrated RSS = a * RSS + b. */
typedef struct trk_calib {
    float a;        /**< slope (1 for the shift calibration) */
    float b;        /**< offset [dB] (the bias of eq. 4.6 for the shift calibration) */
    float resid_db; /**< RMS over the nine quantiles of Q_ref - (a Q_meas + b) [dB] */
    uint32_t n;     /**< readings the measured histogram held */
} trk_calib_t;

/** @brief Empties @p h. NULL is ignored. */
void trk_hist_clear(trk_hist_t *h);

/**
 * @brief Counts one value.
 * @param h histogram; @param dbm value [dBm] (clamped into the edge bins)
 * @return TRK_OK; TRK_E_ARG for NULL or a non-finite value; TRK_E_RANGE when the count
 *         would overflow 32 bits (the value is not counted)
 */
trk_status_t trk_hist_add(trk_hist_t *h, float dbm);

/**
 * @brief Adds @p src into @p dst (e.g. several devices of one type).
 * @return TRK_OK; TRK_E_ARG for NULL; TRK_E_RANGE on overflow (dst unchanged)
 */
trk_status_t trk_hist_merge(trk_hist_t *dst, const trk_hist_t *src);

/**
 * @brief Quantile function Q(y), linear inside a 1 dB bin (bin i spans its centre +-0.5 dB).
 * @param h histogram; @param y probability in [0, 1]; @param q receives Q(y) [dBm]
 * @return TRK_OK; TRK_E_ARG for NULL or y outside [0, 1]; TRK_E_EMPTY if h is empty
 */
trk_status_t trk_hist_quantile(const trk_hist_t *h, float y, float *q);

/**
 * @brief Counts the readings of tag slot @p tag of @p m whose AP is in @p site, after the
 *        AP's offset_db (what the tracker compares with the map): the @p n_strongest
 *        strongest of them (all for 0). Use the same n_strongest as for the reference
 *        (trk_hist_from_map()): the tracker, and so the reference, sees only the strongest
 *        APs, and weak readings would drag the measured quantiles down. Unknown APs are skipped.
 * @param h histogram; @param site site; @param m measurement; @param tag slot (< m->n_tags)
 * @param n_strongest readings counted at most, 0 = all
 * @param n_added if not NULL, receives the readings counted
 * @return TRK_OK; TRK_E_ARG for NULL or tag >= m->n_tags; TRK_E_RANGE on count overflow
 */
trk_status_t trk_hist_add_meas(trk_hist_t *h, const trk_site_t *site, const trk_meas_t *m, uint32_t tag,
                               uint32_t n_strongest, uint32_t *n_added);

/**
 * @brief Reference histogram: the radio map values a receiver could report.
 *
 * For every cell, the @p n_strongest largest map values of the cell that are >= @p min_dbm
 * are counted (all of them for n_strongest 0). Mirroring the daemon's selection (it keeps the
 * strongest APs of a window; radios miss what is below their sensitivity) keeps the two
 * distributions comparable; TRK_RSS_NONE values are never counted.
 * @param site site with its radio map; @param n_strongest per cell, 0 = all
 * @param min_dbm sensitivity [dBm] (e.g. -97 for a CC2538); @param h receives the histogram
 * @return TRK_OK; TRK_E_ARG for NULL or a non-finite min_dbm; TRK_E_EMPTY if nothing counted
 */
trk_status_t trk_hist_from_map(const trk_site_t *site, uint32_t n_strongest, float min_dbm, trk_hist_t *h);

/**
 * @brief Shift calibration (seed eq. 4.6): out->a = 1, out->b = median_y(Q_ref - Q_meas).
 * @param ref reference histogram (trk_hist_from_map()); @param meas the device's readings
 * @param min_count readings @p meas needs (0 = TRK_CALIB_DEFAULT_MIN_COUNT)
 * @param out receives the calibration
 * @return TRK_OK; TRK_E_ARG for NULL; TRK_E_EMPTY if ref is empty or meas holds fewer than
 *         min_count readings (out unchanged)
 */
trk_status_t trk_calib_shift(const trk_hist_t *ref, const trk_hist_t *meas, uint32_t min_count,
                             trk_calib_t *out);

/**
 * @brief Linear calibration (Laoudias et al.): least-squares a, b with Q_ref ~ a Q_meas + b
 *        over the nine quantiles. Falls back to the shift (a = 1) when the measured quantiles
 *        span less than 1 dB (a slope cannot be seen), or when the fitted slope leaves
 *        [0.5, 2] (an implausible radio; the shift is the safer answer).
 * @param ref, meas, min_count, out as trk_calib_shift()
 * @return as trk_calib_shift()
 */
trk_status_t trk_calib_linear(const trk_hist_t *ref, const trk_hist_t *meas, uint32_t min_count,
                              trk_calib_t *out);

/**
 * @brief Applies @p c to every reading of tag slot @p tag: rss = a rss + b (kept within
 *        +-TRK_MEAS_MAX_ABS_DBM).
 * @return TRK_OK; TRK_E_ARG for NULL, tag >= m->n_tags or a non-finite a or b
 */
trk_status_t trk_calib_apply(const trk_calib_t *c, trk_meas_t *m, uint32_t tag);

#ifdef __cplusplus
}
#endif
#endif /* TRK_CALIB_H */
