/**
 * @file autozones.h
 * @brief The automatic zones learning uses for cells outside any room (trk_learn_zones(),
 *        docs/learning.md "Automatic zones"), for the learning module.
 */
#ifndef TRKD_AUTOZONES_H
#define TRKD_AUTOZONES_H

#include <stdint.h>
#include "trk/site.h"
#include "trk/status.h"

/**
 * @brief The zones of @p site with squares of @p zone_m metres, when some cell has no room.
 * @param zones receives a malloc()ed [n_cells] array, or NULL when learning needs none (every
 *        cell has a room, or zone_m is 0): the rooms are the zones then
 * @param n_zones receives the zones (n_rooms when *zones is NULL)
 * @param n_roomless receives the cells outside any room
 * @return TRK_OK; TRK_E_NOMEM; errors of trk_learn_zones() (TRK_E_RANGE: too many zones)
 */
trk_status_t trkd_autozones(const trk_site_t *site, float zone_m, uint16_t **zones, uint32_t *n_zones,
                            uint32_t *n_roomless);

#endif /* TRKD_AUTOZONES_H */
