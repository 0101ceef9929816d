/* Named radio presets (preset.h): reference level at 1 m and slope per radio type. */
#include <string.h>

#include "preset.h"

/* 802.15.4 / ZigBee radios transmit at 0 dBm by default (CC2420, CC2538, nRF52 802.15.4):
 * free space at 1 m and 2.4 GHz loses 40.05 dB. BLE beacons advertise their "measured
 * power", the RSS at 1 m (iBeacon's common factory value -59 dBm); a beacon with another
 * value sets `ref_dbm` next to the preset. Slope 2 (free space) in both: walls are in the
 * plan, and the dominant-path model adds them. */
static const trkd_radio_preset_t k_presets[] = {
    {"zigbee", -40.05f, 2.0f, "802.15.4 / ZigBee at 0 dBm: -40.05 dBm at 1 m, slope 2"},
    {"802.15.4", -40.05f, 2.0f, "the same as zigbee"},
    {"ble", -59.0f, 2.0f, "BLE beacon, measured power -59 dBm at 1 m (set ref_dbm to the "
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

const char *trkd_radio_preset_names(void)
{
    return "zigbee, 802.15.4, ble";
}

trk_status_t trkd_radio_preset_load(trkd_ctx_t *cx, const trkd_node_t *r, trk_radio_params_t *p)
{
    const char *name = NULL;
    const trkd_radio_preset_t *pr;
    trk_status_t st = trkd_get_string(cx, r, "preset", 0, NULL, &name);
    if (st != TRK_OK || !name)
        return st;
    pr = trkd_radio_preset_find(name);
    if (!pr)
        return trkd_fail(cx, trkd_map_get(r, "preset"), "unknown preset '%s' (%s)", name,
                         trkd_radio_preset_names());
    trkd_radio_preset_apply(pr, p);
    return TRK_OK;
}

/* `ref_dbm` of map @p m [dBm]; *absent = 1 when it is not given. */
static trk_status_t get_ref(trkd_ctx_t *cx, const trkd_node_t *m, double *v, int *absent)
{
    const trkd_node_t *n = trkd_map_get(m, "ref_dbm");
    trk_status_t st;
    *absent = !n || trkd_is_null(n);
    if (*absent)
        return TRK_OK;
    st = trkd_get_double(cx, m, "ref_dbm", 0, 0, v);
    if (st == TRK_OK && !(*v >= -150 && *v <= 30))
        return trkd_fail(cx, n, "must be in [-150, 30], got %g", *v);
    return st;
}

trk_status_t trkd_radio_ref_load(trkd_ctx_t *cx, const trkd_node_t *r, trk_radio_params_t *p)
{
    double v = 0;
    int absent;
    trk_status_t st = get_ref(cx, r, &v, &absent);
    if (st != TRK_OK || absent)
        return st;
    if (trkd_map_get(r, "tx_dbm"))
        return trkd_fail(cx, trkd_map_get(r, "ref_dbm"),
                         "give either tx_dbm or ref_dbm (ref_dbm = tx_dbm - pl0_db)");
    p->tx_dbm = (float)v + p->pl0_db;
    return TRK_OK;
}

trk_status_t trkd_ap_ref_load(trkd_ctx_t *cx, const trkd_node_t *a, const trk_radio_params_t *p,
                              double *offset_db)
{
    double v = 0;
    int absent;
    trk_status_t st = get_ref(cx, a, &v, &absent);
    /* A receiver whose reference level differs from the site's (another radio, an antenna
     * gain): shifting its readings by the difference is the same as shifting its map, for
     * every model, so it folds into the AP's offset. */
    if (st == TRK_OK && !absent)
        *offset_db += (double)(p->tx_dbm - p->pl0_db) - v;
    return st;
}
