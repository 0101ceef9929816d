/* Site JSON loader: the grid and radio sections (model, preset, parameters) as schema
 * tables (cfgtab.h), so their ranges and messages are the config file's. */
#include <stdio.h>
#include <string.h>

#include "cfgtab.h"
#include "preset.h"
#include "siteload_int.h"

/* clang-format off */
static const trkd_cfg_row_t k_grid_rows[] = {
    {.key = "cell_m", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trk_grid_params_t, cell_m), .min = 0, .max = 1000,
     .flags = TRKD_CFG_MIN_OPEN, .unit = "m", .help = "grid pitch"},
    {.key = "vmax_mps", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trk_grid_params_t, vmax_mps), .min = 0, .max = 1000,
     .flags = TRKD_CFG_MIN_OPEN, .unit = "m/s", .help = "maximum walking speed"},
    {.key = "dt_s", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trk_grid_params_t, dt_s), .min = 0, .max = 1000,
     .flags = TRKD_CFG_MIN_OPEN, .unit = "s", .help = "update interval"},
};
/* clang-format on */
static const trkd_cfg_table_t k_grid = TRKD_CFG_TABLE("grid", k_grid_rows, -1, NULL);

/* The radio map as written: the model's parameters and the reference level that may stand
 * for tx_dbm. */
typedef struct prv_radio {
    trk_radio_params_t p;
    double ref_dbm;
} prv_radio_t;

/* trk_radio_model_t order (trk_radio_model_name()). */
static const char *const k_models[] = {"free_space",    "seed_two_slope", "tgn", "multi_wall",
                                       "dominant_path", "survey",         NULL};

/* preset: applied before the parameters (a table row before theirs), so keys written next
 * to it override it. */
static trk_status_t prv_preset(trkd_ctx_t *cx, const trkd_node_t *n, void *base, const trkd_cfg_row_t *row)
{
    const trkd_radio_preset_t *pr = n->kind == TRKD_SCALAR ? trkd_radio_preset_find(n->text) : NULL;

    if (!pr)
        return trkd_cfg_fail(cx, row, n);
    trkd_radio_preset_apply(pr, &((prv_radio_t *)base)->p);
    return TRK_OK;
}

/* ref_dbm stands for tx_dbm - pl0_db, with pl0_db as finally read. */
static trk_status_t prv_radio_check(trkd_ctx_t *cx, const trkd_node_t *map, void *base)
{
    prv_radio_t *r = base;

    if (trkd_is_null(trkd_map_get(map, "ref_dbm")))
        return TRK_OK;
    if (trkd_map_get(map, "tx_dbm"))
        return trkd_fail(cx, trkd_map_get(map, "ref_dbm"),
                         "give either tx_dbm or ref_dbm (ref_dbm = tx_dbm - pl0_db)");
    r->p.tx_dbm = (float)r->ref_dbm + r->p.pl0_db;
    return TRK_OK;
}

#define RADIO(k, f, lo, hi, u)                                                                               \
    {                                                                                                        \
        .key = k, .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(prv_radio_t, p.f), .min = lo, .max = hi, .unit = u    \
    }
/* clang-format off */
static const trkd_cfg_row_t k_radio_rows[] = {
    {.key = "model", .type = TRKD_CFG_ENUM, TRKD_CFG_AT(prv_radio_t, p.model), .words = k_models},
    {.key = "preset", .type = TRKD_CFG_CUSTOM, .fn = prv_preset, .words = trkd_radio_preset_words},
    RADIO("freq_mhz", freq_mhz, 1, 100000, "MHz"),
    RADIO("tx_dbm", tx_dbm, -100, 100, "dBm"),
    RADIO("pl0_db", pl0_db, -100, 200, "dB"),
    RADIO("d0_m", d0_m, 0.01, 100, "m"),
    RADIO("gamma", gamma, 0.1, 10, NULL),
    RADIO("n1", n1, 0.1, 10, NULL),
    RADIO("n2", n2, 0.1, 10, NULL),
    RADIO("d_br_m", d_br_m, 0.01, 10000, "m"),
    RADIO("tgn_breakpoint_m", tgn_bp_m, 0.01, 10000, "m"),
    RADIO("interaction_db_per_90", interaction_db_per_90, 0, 100, "dB"),
    RADIO("floor_loss_db", floor_loss_db, 0, 200, "dB"),
    RADIO("rx_height_m", rx_height_m, -10, 100, "m"),
    RADIO("d_min_m", d_min_m, 0.001, 100, "m"),
    RADIO("none_below_dbm", none_below_dbm, -300, 100, "dBm"),
    RADIO("survey_idw_power", survey_idw_power, 0, 10, NULL),
    RADIO("survey_idw_radius_m", survey_idw_radius_m, 0.01, 10000, "m"),
    {.key = "ref_dbm", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(prv_radio_t, ref_dbm), .min = TRKD_REF_DBM_MIN,
     .max = TRKD_REF_DBM_MAX, .unit = "dBm"},
};
/* clang-format on */
#undef RADIO
static const trkd_cfg_table_t k_radio = TRKD_CFG_TABLE("radio", k_radio_rows, -1, prv_radio_check);

trk_status_t trkd_sl_load_grid_radio(ld_t *L, const trkd_node_t *root)
{
    trk_plan_t *p = &L->sp->plan;
    const trkd_node_t *g = trkd_map_get(root, "grid"), *r = trkd_map_get(root, "radio");
    prv_radio_t radio;

    p->grid = trk_grid_defaults();
    p->radio = trk_radio_defaults();
    if (!trkd_is_null(g))
        TRY(trkd_cfg_apply(&L->cx, &k_grid, g, &p->grid));
    if (!trkd_is_null(r)) {
        memset(&radio, 0, sizeof radio);
        radio.p = p->radio;
        TRY(trkd_cfg_apply(&L->cx, &k_radio, r, &radio));
        p->radio = radio.p;
    }
    return TRK_OK;
}
