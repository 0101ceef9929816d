/* The `calibration:` section of the config (docs/config.md): its own file, so config.c
 * stays one parser per concern. */
#include <stdio.h>
#include <string.h>

#include "config.h"
#include "doc.h"
#include "trk/opt.h"

trk_status_t trkd_config_calibration(trkd_ctx_t *cx, trkd_config_t *c, const trkd_node_t *n)
{
    static const char *const keys[] = {"mode", "state_dir", "warn_offset", "warn_windows",
                                       "save_every", "sensitivity", "strongest", "node_reports",
                                       "node_fit_every", "node_slope", "refine_every", NULL};
    trkd_calib_cfg_t *k = &c->calib;
    const trkd_node_t *v;
    const char *s = NULL;
    int64_t i;
    trk_status_t st;

    if ((st = trkd_expect(cx, n, TRKD_MAP)) != TRK_OK || (st = trkd_check_keys(cx, n, keys)) != TRK_OK)
        return st;
    k->line = n->line;
    if ((v = trkd_map_get(n, "mode")) && !trkd_is_null(v)) {
        if (v->kind != TRKD_SCALAR || (strcmp(v->text, "none") != 0 && strcmp(v->text, "joint") != 0))
            return trkd_fail(cx, v, "expected none or joint");
        k->joint = strcmp(v->text, "joint") == 0;
    }
    if ((st = trkd_get_string(cx, n, "state_dir", 0, NULL, &s)) != TRK_OK)
        return st;
    if (s) {
        if (strlen(s) >= sizeof k->state_dir - 1)
            return trkd_fail(cx, trkd_map_get(n, "state_dir"), "longer than %zu characters",
                             sizeof k->state_dir - 2);
        snprintf(k->state_dir, sizeof k->state_dir, "%s", s);
    }
    if ((st = trkd_get_double(cx, n, "warn_offset", 0, k->warn_db, &k->warn_db)) != TRK_OK)
        return st;
    if (k->warn_db < 1.0 || k->warn_db > 60.0)
        return trkd_fail(cx, trkd_map_get(n, "warn_offset"), "expected a value in [1, 60], got %g", k->warn_db);
    if ((st = trkd_get_int(cx, n, "warn_windows", 0, 1, 100000, k->warn_windows, &i)) != TRK_OK)
        return st;
    k->warn_windows = (unsigned)i;
    if ((st = trkd_get_double(cx, n, "save_every", 0, k->save_every_s, &k->save_every_s)) != TRK_OK)
        return st;
    if (k->save_every_s < 1.0 || k->save_every_s > 86400.0)
        return trkd_fail(cx, trkd_map_get(n, "save_every"), "expected a value in [1, 86400], got %g",
                         k->save_every_s);
    if ((st = trkd_get_double(cx, n, "sensitivity", 0, k->sensitivity_dbm, &k->sensitivity_dbm)) != TRK_OK)
        return st;
    if (k->sensitivity_dbm != -1000.0 && (k->sensitivity_dbm < -150.0 || k->sensitivity_dbm > 0.0))
        return trkd_fail(cx, trkd_map_get(n, "sensitivity"), "expected a value in [-150, 0] dBm, got %g",
                         k->sensitivity_dbm);
    if ((st = trkd_get_int(cx, n, "refine_every", 0, 1, 100000, k->refine_every, &i)) != TRK_OK)
        return st;
    k->refine_every = (unsigned)i;
    if ((st = trkd_get_int(cx, n, "strongest", 0, 0, TRK_MAX_MEAS_APS, k->strongest, &i)) != TRK_OK)
        return st;
    k->strongest = (unsigned)i;
    if ((st = trkd_get_bool(cx, n, "node_reports", 0, k->node_reports, &k->node_reports)) != TRK_OK)
        return st;
    if ((st = trkd_get_bool(cx, n, "node_slope", 0, k->node_slope, &k->node_slope)) != TRK_OK)
        return st;
    if ((st = trkd_get_double(cx, n, "node_fit_every", 0, k->node_fit_every_s, &k->node_fit_every_s)) != TRK_OK)
        return st;
    if (k->node_fit_every_s < 1.0 || k->node_fit_every_s > 86400.0)
        return trkd_fail(cx, trkd_map_get(n, "node_fit_every"), "expected a value in [1, 86400], got %g",
                         k->node_fit_every_s);
    return TRK_OK;
}
