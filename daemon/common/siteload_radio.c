/* Site JSON loader: the grid and radio sections (model, preset, parameters). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "siteload_int.h"
#include "preset.h"

trk_status_t trkd_sl_load_grid_radio(ld_t *L, const trkd_node_t *root)
{
    static const char *const gkeys[] = {"cell_m", "vmax_mps", "dt_s", NULL};
    static const char *const rkeys[] = {
        "model", "freq_mhz", "tx_dbm", "pl0_db", "d0_m", "gamma", "n1", "n2", "d_br_m",
        "tgn_breakpoint_m", "interaction_db_per_90", "floor_loss_db", "rx_height_m", "d_min_m",
        "none_below_dbm", "survey_idw_power", "survey_idw_radius_m", "preset", "ref_dbm", NULL};
    trk_plan_t *p = &L->sp->plan;
    const trkd_node_t *g, *r;
    double v;
    p->grid = trk_grid_defaults();
    p->radio = trk_radio_defaults();
    TRY(trkd_get_node(&L->cx, root, "grid", TRKD_MAP, 0, &g));
    if (g) {
        TRY(trkd_check_keys(&L->cx, g, gkeys));
#define GPOS(key, field) do { TRY(trkd_get_double(&L->cx, g, key, 0, p->grid.field, &v)); \
        if (!(v > 0) || v > 1000) return trkd_fail(&L->cx, trkd_map_get(g, key), \
        "must be in (0, 1000], got %g", v); p->grid.field = (float)v; } while (0)
        GPOS("cell_m", cell_m);
        GPOS("vmax_mps", vmax_mps);
        GPOS("dt_s", dt_s);
#undef GPOS
    }
    TRY(trkd_get_node(&L->cx, root, "radio", TRKD_MAP, 0, &r));
    if (r) {
        const char *model;
        TRY(trkd_check_keys(&L->cx, r, rkeys));
        TRY(trkd_get_string(&L->cx, r, "model", 0, trk_radio_model_name(p->radio.model), &model));
        if (trk_radio_model_parse(model, &p->radio.model) != TRK_OK)
            return trkd_fail(&L->cx, trkd_map_get(r, "model"),
                             "unknown model '%s' (free_space, seed_two_slope, tgn, multi_wall, "
                             "dominant_path, survey)", model);
        TRY(trkd_radio_preset_load(&L->cx, r, &p->radio));
#define RNUM(key, field, lo, hi) do { TRY(trkd_get_double(&L->cx, r, key, 0, p->radio.field, &v)); \
        if (!(v >= (lo) && v <= (hi))) return trkd_fail(&L->cx, trkd_map_get(r, key), \
        "must be in [%g, %g], got %g", (double)(lo), (double)(hi), v); \
        p->radio.field = (float)v; } while (0)
        RNUM("freq_mhz", freq_mhz, 1, 100000);
        RNUM("tx_dbm", tx_dbm, -100, 100);
        RNUM("pl0_db", pl0_db, -100, 200);
        RNUM("d0_m", d0_m, 0.01, 100);
        RNUM("gamma", gamma, 0.1, 10);
        RNUM("n1", n1, 0.1, 10);
        RNUM("n2", n2, 0.1, 10);
        RNUM("d_br_m", d_br_m, 0.01, 10000);
        RNUM("tgn_breakpoint_m", tgn_bp_m, 0.01, 10000);
        RNUM("interaction_db_per_90", interaction_db_per_90, 0, 100);
        RNUM("floor_loss_db", floor_loss_db, 0, 200);
        RNUM("rx_height_m", rx_height_m, -10, 100);
        RNUM("d_min_m", d_min_m, 0.001, 100);
        RNUM("none_below_dbm", none_below_dbm, -300, 100);
        RNUM("survey_idw_power", survey_idw_power, 0, 10);
        RNUM("survey_idw_radius_m", survey_idw_radius_m, 0.01, 10000);
#undef RNUM
        TRY(trkd_radio_ref_load(&L->cx, r, &p->radio));
    }
    return TRK_OK;
}
