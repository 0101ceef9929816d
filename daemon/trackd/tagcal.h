/**
 * @file tagcal.h
 * @brief trackd's per-tag calibration (config `calibration:`, docs/learning.md "Fast
 *        calibration"): each tag's RSS offset estimated jointly with its position from the
 *        first window on (trk/devcal.h), applied to its readings, logged, persisted in the
 *        state directory and restored at start; and the "map far off the readings" warning.
 *
 * Mode joint: every window of every tag without a configured `offset` refines its estimate,
 * and its readings are corrected with it before the tracker sees them. Mode none: nothing is
 * corrected, but the first warn_windows windows of each tag are still estimated, so a map
 * that is far off the readings (a BLE tag against the 0 dBm model) is reported.
 *
 * State file `<state_dir>/tagcal.state` (text, written atomically: temp file, fsync,
 * rename; the previous version kept as tagcal.state.prev):
 *
 *     trk-tagcal 1
 *     map 0x1A2B3C4D
 *     tag 0x1001 16.23 0.21 120
 *     tag 0x00124b0001020304 -3.10 0.40 600
 *
 * `map` is the CRC-32 of the radio map the offsets were estimated against (a state of
 * another map is ignored with a message); each `tag` line: id, offset [dB] (added to the
 * readings), its spread [dB], windows behind it. The id is in the one text form of trka/tag.h
 * (full 64 bits, BLE addresses as aa:bb:..).
 */
#ifndef TRKD_TAGCAL_H
#define TRKD_TAGCAL_H

#include <stddef.h>
#include <stdint.h>
#include "trk/meas.h"
#include "trk/site.h"
#include "trk/status.h"

/** Tags whose calibration is kept; further tags are neither estimated nor corrected. */
#define TRKD_TAGCAL_MAX_TAGS 256
/** Name of the state file inside the state directory. */
#define TRKD_TAGCAL_FILE "tagcal.state"

/** Settings (config `calibration:`). */
typedef struct trkd_tagcal_opts {
    int joint;             /**< 1: estimate and correct (mode joint); 0: estimate the first
                                   warn_windows windows for the warning only (mode none) */
    const char *state_dir; /**< directory of the state file, NULL or "" = not persisted */
    double warn_db;        /**< warn when |offset| exceeds this after warn_windows windows [dB] */
    unsigned warn_windows; /**< windows before the warning is decided, >= 1 */
    double save_every_s;   /**< state written at most this often while it changes [s] */
    float sensitivity_dbm; /**< trk_devcal_cfg_t::floor_dbm (-1000 = off) */
    unsigned strongest;    /**< trk_devcal_cfg_t::n_strongest (0 = all) */
    unsigned refine_every; /**< mode joint: after a tag's first 30 windows, only every this many
                                   windows refine its estimate (1 = every window) */
} trkd_tagcal_opts_t;

typedef struct trkd_tagcal trkd_tagcal_t;

/**
 * @brief Creates the module for @p site (read on every window; must outlive the module) and
 *        restores the state file if the state directory holds one. A state file that cannot
 *        be used is logged as an error naming file:line, and the tags start uncalibrated.
 * @return TRK_OK; TRK_E_ARG for NULL or bad options; TRK_E_NOMEM
 */
trk_status_t trkd_tagcal_create(const trkd_tagcal_opts_t *o, const trk_site_t *site, trkd_tagcal_t **out);

/** Writes the state one last time (if it changed) and frees everything. NULL is ignored. */
void trkd_tagcal_destroy(trkd_tagcal_t *c);

/**
 * @brief One window: estimates each tag slot of @p m whose bit in @p skip_mask is clear
 *        (slot t: bit t; set for tags with a configured offset) and, in mode joint,
 *        corrects its readings in place (rss += offset).
 * @return the number of slots corrected
 */
uint32_t trkd_tagcal_apply(trkd_tagcal_t *c, trk_meas_t *m, uint32_t skip_mask);

/** @brief Writes the state if it changed and save_every_s passed since the last write
 *         (gateway time @p now_us), or always with @p force. Errors are logged. */
void trkd_tagcal_tick(trkd_tagcal_t *c, int64_t now_us, int force);

/**
 * @brief The offset applied to tag @p tag_id now.
 * @return TRK_OK; TRK_E_NOTFOUND (tag not seen); TRK_E_EMPTY (no estimate yet); TRK_E_ARG
 */
trk_status_t trkd_tagcal_offset(const trkd_tagcal_t *c, uint64_t tag_id, float *offset_db);

/**
 * @brief Checks a state file (for --check-config and at start): header, map CRC @p map_crc,
 *        every line. A missing file is fine (first start).
 * @param dir state directory; @param map_crc CRC-32 of the radio map (trkd_tagcal_map_crc())
 * @param err receives "dir/tagcal.state:3: <what>" when the file is refused
 * @return TRK_OK (valid or absent); TRK_E_FORMAT (corrupt); TRK_E_VERSION (another format
 *         version); TRK_E_STATE (estimated against another radio map); TRK_E_IO (the
 *         directory does not exist or is not writable)
 */
trk_status_t trkd_tagcal_check_state(const char *dir, uint32_t map_crc, char *err, size_t errlen);

/** @brief CRC-32 of @p site's radio map (the state file's `map` line). */
uint32_t trkd_tagcal_map_crc(const trk_site_t *site);

#endif /* TRKD_TAGCAL_H */
