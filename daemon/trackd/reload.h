/**
 * @file reload.h
 * @brief SIGHUP: switch the running daemon to a new configuration, or keep the old one.
 *
 * The new file is validated first as --check-config does (site, capture header), without
 * touching the running set; only then are the old trackers flushed (their pending smoothed
 * positions published) and its ports and publishers closed, and the new set opened. If the
 * new set cannot open, the old configuration is started again.
 */
#ifndef TRKD_RELOAD_H
#define TRKD_RELOAD_H

#include "app.h"
#include "config.h"

/** Reads the configuration into @p c (the file plus the command-line overrides); 0 = ok. */
typedef int (*trkd_reload_load_fn)(void *user, trkd_config_t *c);

typedef enum trkd_reload_result {
    TRKD_RELOAD_KEPT = 0,     /**< the new file was invalid: the running set goes on */
    TRKD_RELOAD_SWITCHED = 1, /**< the new configuration runs (*app and *cfg replaced) */
    TRKD_RELOAD_RESTORED = 2, /**< the new set could not open: the old one was started again */
    TRKD_RELOAD_FATAL = -1    /**< neither could open: exit with a runtime error (*app is safe to free) */
} trkd_reload_result_t;

/**
 * @brief Reloads: @p load reads the new configuration, which replaces *@p cfg and *@p app
 *        (both malloc()ed; the old ones are freed) if it is valid and opens.
 * @param app  the running daemon (its sources are reopened in every case but FATAL)
 * @param cfg  its configuration
 * @param load reads the new configuration; @param user its argument
 * @param name the configuration file, for the log
 * @return what happened (each outcome is logged and notified to systemd)
 */
trkd_reload_result_t trkd_reload(trkd_app_t **app, trkd_config_t **cfg, trkd_reload_load_fn load, void *user,
                                 const char *name);

#endif
