/**
 * @file preset.h
 * @brief Named radio presets of the site JSON (`radio.preset`, docs/site-format.md): the
 *        radio model's reference level and slope per radio type, so a plan-only site starts
 *        near the readings of its radios (issue 14 item 4). Host code (C11).
 *
 * The reference level is the RSS at d0_m (1 m) from the AP: tx_dbm - pl0_db. A preset sets
 * tx_dbm, pl0_db, d0_m and gamma; keys given next to it override them; `ref_dbm` sets the
 * reference level directly (tx_dbm = ref_dbm + pl0_db).
 */
#ifndef TRKD_PRESET_H
#define TRKD_PRESET_H

#include "trk/plan.h"

/** One preset. */
typedef struct trkd_radio_preset {
    const char *name;     /**< as written in the JSON */
    float ref_dbm;        /**< RSS at 1 m [dBm] */
    float gamma;          /**< path loss exponent */
    const char *what;     /**< one line for messages and docs */
} trkd_radio_preset_t;

/** @brief The preset called @p name, or NULL. */
const trkd_radio_preset_t *trkd_radio_preset_find(const char *name);

/** @brief Applies @p pr to @p r: d0 1 m, pl0 free space at 1 m (40.05 dB at 2.4 GHz),
 *         tx_dbm = ref + pl0, gamma. */
void trkd_radio_preset_apply(const trkd_radio_preset_t *pr, trk_radio_params_t *r);

/** @brief "zigbee, 802.15.4, ble" (for messages). */
const char *trkd_radio_preset_names(void);

#endif /* TRKD_PRESET_H */
