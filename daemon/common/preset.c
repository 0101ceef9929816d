/* Named radio presets (preset.h): reference level at 1 m and slope per radio type. */
#include <string.h>

#include "cfgtab.h"
#include "preset.h"

/* 802.15.4 / ZigBee radios transmit at 0 dBm by default (CC2420, CC2538, nRF52 802.15.4):
 * free space at 1 m and 2.4 GHz loses 40.05 dB. BLE beacons advertise their "measured
 * power", the RSS at 1 m (iBeacon's common factory value -59 dBm); a beacon with another
 * value sets `ref_dbm` next to the preset. Slope 2 (free space) in both: walls are in the
 * plan, and the dominant-path model adds them. */
const char *const trkd_radio_preset_words[] = {"zigbee", "802.15.4", "ble", NULL};

/* In the order of trkd_radio_preset_words. */
static const trkd_radio_preset_t k_presets[] = {
    {"zigbee", -40.05f, 2.0f, "802.15.4 / ZigBee at 0 dBm: -40.05 dBm at 1 m, slope 2"},
    {"802.15.4", -40.05f, 2.0f, "the same as zigbee"},
    {"ble", -59.0f, 2.0f,
     "BLE beacon, measured power -59 dBm at 1 m (set ref_dbm to the "
     "beacon's advertised value), slope 2"},
};

const trkd_radio_preset_t *trkd_radio_preset_find(const char *name)
{
    size_t i;
    for (i = 0; name && i < sizeof k_presets / sizeof k_presets[0]; i++)
        if (strcmp(name, k_presets[i].name) == 0)
            return &k_presets[i];
    return NULL;
}

void trkd_radio_preset_apply(const trkd_radio_preset_t *pr, trk_radio_params_t *r)
{
    r->d0_m = 1.0f;
    r->pl0_db = 40.05f;
    r->tx_dbm = pr->ref_dbm + r->pl0_db;
    r->gamma = pr->gamma;
}

trk_status_t trkd_ap_ref_load(trkd_ctx_t *cx, const trkd_node_t *a, const trk_radio_params_t *p,
                              double *offset_db)
{
    static const trkd_cfg_row_t row = {.key = "ref_dbm",
                                       .type = TRKD_CFG_DOUBLE,
                                       .min = TRKD_REF_DBM_MIN,
                                       .max = TRKD_REF_DBM_MAX,
                                       .unit = "dBm"};
    const trkd_node_t *n = trkd_map_get(a, "ref_dbm");
    double v;

    if (trkd_is_null(n))
        return TRK_OK;
    if (trkd_cfg_number(n, &v) != 0 || v < row.min || v > row.max)
        return trkd_cfg_fail(cx, &row, n);
    /* A receiver whose reference level differs from the site's (another radio, an antenna
     * gain): shifting its readings by the difference is the same as shifting its map, for
     * every model, so it folds into the AP's offset. */
    *offset_db += (double)(p->tx_dbm - p->pl0_db) - v;
    return TRK_OK;
}
