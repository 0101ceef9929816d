/**
 * @file sitejson.h
 * @brief The loaded site's geometry as the live map's /site.json (docs/trackd.md,
 *        "Live map"): floors with their outline and grid, walls, doors, rooms, obstacles and
 *        APs, in site coordinates (metres, x east, y north), numbers with 2 decimals.
 */
#ifndef TRKD_SITEJSON_H
#define TRKD_SITEJSON_H

#include <stddef.h>
#include <stdint.h>

#include "trk/site.h"

/**
 * @brief Build the JSON text.
 * @param site a loaded or compiled site (its plan supplies the geometry; without a plan only
 *        the APs and rooms' names are written)
 * @param name the site's name as shown on the page
 * @return malloc()ed NUL-terminated text; NULL when out of memory.
 */
char *trkd_site_json(const trk_site_t *site, const char *name);

/**
 * @brief The site's AP ids, for the per-AP status of the live map.
 * @param site the site; @param n receives the count.
 * @return malloc()ed array (NULL with *n 0 when the site has no AP or memory ran out).
 */
uint32_t *trkd_site_ap_ids(const trk_site_t *site, size_t *n);

#endif /* TRKD_SITEJSON_H */
