/**
 * @file emitweb.h
 * @brief The live map's server settings (daemon/publish/web.h) from the config's `web:`
 *        section and the loaded site: the page directory, /site.json and the AP ids.
 */
#ifndef TRKD_EMITWEB_H
#define TRKD_EMITWEB_H

#include <stdint.h>

#include "config.h"
#include "trk/site.h"
#include "web.h"

typedef struct trkd_emit_web {
    trkd_web_cfg_t wc;        /**< ready for trkd_web_open() (log and stats not set) */
    char root[TRKD_PATH_MAX]; /**< the page directory wc.root points at */
    char *site_json;          /**< wc.site_json (NULL without a site) */
    uint32_t *ap_ids;         /**< wc.ap_ids */
} trkd_emit_web_t;

/**
 * @brief Fill @p ew. The page directory is web.root, or found with trkd_web_find_root().
 * @param cfg the configuration; @param site the loaded site or NULL; @param ew receives it.
 * @return TRK_OK; TRK_E_CONFIG when no page directory holds index.html (logged, naming the
 *         places looked at); TRK_E_NOMEM.
 */
trk_status_t trkd_emit_web_cfg(const trkd_config_t *cfg, const trk_site_t *site, trkd_emit_web_t *ew);

/**
 * @brief --check-config's part: with web.enable, that the page is found (and /site.json can be
 *        built). @return TRK_OK (also when the live map is off); as trkd_emit_web_cfg().
 */
trk_status_t trkd_emit_web_check(const trkd_config_t *cfg, const trk_site_t *site);

/** @brief Free what trkd_emit_web_cfg() allocated. */
void trkd_emit_web_free(trkd_emit_web_t *ew);

#endif /* TRKD_EMITWEB_H */
