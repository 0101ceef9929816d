/* Automatic zones for the learning module (autozones.h). */
#include <stdlib.h>
#include "autozones.h"
#include "trk/learn.h"

trk_status_t trkd_autozones(const trk_site_t *site, float zone_m, uint16_t **zones, uint32_t *n_zones,
                            uint32_t *n_roomless)
{
    uint32_t c, roomless = 0, nz = 0;
    trk_status_t st;
    *zones = NULL;
    *n_zones = site->n_rooms;
    for (c = 0; c < site->n_cells; c++)
        roomless += site->cells[c].room == TRK_ROOM_NONE || site->cells[c].room >= site->n_rooms;
    *n_roomless = roomless;
    /* A site whose cells all have rooms learns exactly as without automatic zones. */
    if (!(zone_m > 0.0f) || roomless == 0)
        return TRK_OK;
    *zones = malloc((site->n_cells ? site->n_cells : 1) * sizeof **zones);
    if (!*zones)
        return TRK_E_NOMEM;
    st = trk_learn_zones(site, zone_m, *zones, &nz);
    if (st != TRK_OK) {
        free(*zones);
        *zones = NULL;
        return st;
    }
    *n_zones = nz;
    return TRK_OK;
}
