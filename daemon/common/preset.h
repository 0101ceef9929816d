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

#include "doc.h"
#include "trk/plan.h"

/** One preset. */
typedef struct trkd_radio_preset {
    const char *name; /**< as written in the JSON */
    float ref_dbm;    /**< RSS at 1 m [dBm] */
    float gamma;      /**< path loss exponent */
    const char *what; /**< one line for messages and docs */
} trkd_radio_preset_t;

/** @brief The preset called @p name, or NULL. */
const trkd_radio_preset_t *trkd_radio_preset_find(const char *name);

/** @brief Applies @p pr to @p r: d0 1 m, pl0 free space at 1 m (40.05 dB at 2.4 GHz),
 *         tx_dbm = ref + pl0, gamma. */
void trkd_radio_preset_apply(const trkd_radio_preset_t *pr, trk_radio_params_t *r);

/** The preset names, NULL-terminated (messages: "expected zigbee, 802.15.4 or ble"). */
extern const char *const trkd_radio_preset_words[];

/** The range of a reference level at 1 m (`radio.ref_dbm`, `aps[i].ref_dbm`) [dBm]. */
#define TRKD_REF_DBM_MIN (-150.0)
#define TRKD_REF_DBM_MAX 30.0

/**
 * @brief `aps[i].ref_dbm` of AP map @p a (absent: nothing): folded into its offset,
 *        *offset_db += (site reference level) - ref.
 * @return TRK_OK; TRK_E_FORMAT "expected a value in [-150, 30] dBm, got '...'"
 */
trk_status_t trkd_ap_ref_load(trkd_ctx_t *cx, const trkd_node_t *a, const trk_radio_params_t *p,
                              double *offset_db);

#endif /* TRKD_PRESET_H */
