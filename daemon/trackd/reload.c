/* SIGHUP reload (see reload.h). */
#include <stdlib.h>

#include "reload.h"
#include "log.h"
#include "notify.h"

trkd_reload_result_t trkd_reload(trkd_app_t **app, trkd_config_t **cfg, trkd_reload_load_fn load, void *user,
                                 const char *name)
{
    trkd_config_t *nc = calloc(1, sizeof *nc);
    trkd_app_t *na = calloc(1, sizeof *na);
    int ok;

    trkd_log(TRKD_LOG_INFO, "SIGHUP: reloading %s", name);
    (void)trkd_notify("RELOADING=1");
    /* Validate as --check-config does (site, capture header) before touching the running set. */
    ok = nc && na && load(user, nc) == 0;
    if (ok) {
        ok = trkd_app_init(na, nc, 0) == TRK_OK;
        trkd_app_free(na);
        if (!ok)
            trkd_config_free(nc);
    }
    if (!ok) {
        trkd_log(TRKD_LOG_ERROR, "reload failed; keeping the running configuration");
        (void)trkd_notify("READY=1");
        free(nc);
        free(na);
        return TRKD_RELOAD_KEPT;
    }
    /* The old trackers' smoothed tails are published before the new set starts; ports and
     * publishers are closed first so the new set can open them again. */
    trkd_app_finish(*app);
    trkd_app_free(*app);
    trkd_log_set_level((trkd_log_level_t)nc->log_level);
    if (trkd_app_init(na, nc, 1) != TRK_OK) {
        trkd_app_free(na);
        trkd_config_free(nc);
        free(nc);
        free(na);
        trkd_log(TRKD_LOG_ERROR, "reload failed while opening; back to the previous configuration");
        trkd_log_set_level((trkd_log_level_t)(*cfg)->log_level);
        if (trkd_app_init(*app, *cfg, 1) != TRK_OK)
            return TRKD_RELOAD_FATAL;
        trkd_app_open_sources(*app);
        (void)trkd_notify("READY=1");
        return TRKD_RELOAD_RESTORED;
    }
    trkd_config_free(*cfg);
    free(*app);
    free(*cfg);
    *app = na;
    *cfg = nc;
    trkd_log(TRKD_LOG_INFO, "configuration reloaded: %u sources, %u entities", na->n_sources, nc->n_entities);
    trkd_app_open_sources(na);
    (void)trkd_notify("READY=1");
    return TRKD_RELOAD_SWITCHED;
}
