/**
 * @file webaps.h
 * @brief The live map's per-AP status: when each AP of the site was last heard, as the APS
 *        object of the event stream (docs/trackd.md, "Live map"):
 *        {"class":"APS","t":..,"aps":[{"id":11,"last":..,"frames":..},..]}
 *        t is the gateway time of the newest frame, last is omitted for an AP never heard.
 * No allocation after init; lookups are a binary search over the sorted ids.
 */
#ifndef TRKD_WEBAPS_H
#define TRKD_WEBAPS_H

#include <stddef.h>
#include <stdint.h>

#include "trk/status.h"

typedef struct trkd_webaps {
    size_t n;
    uint32_t *ids;    /**< [n] ascending */
    int64_t *last_us; /**< [n] INT64_MIN: never heard */
    uint64_t *frames; /**< [n] */
    int64_t now_us;   /**< newest frame time, INT64_MIN before the first */
    int64_t sent_us;  /**< time of the last APS event that was due */
    char *json;       /**< the object written by trkd_webaps_json() */
    size_t json_cap;
} trkd_webaps_t;

/**
 * @brief Copy and sort the site's AP ids (duplicates kept once).
 * @param a the table (caller memory); @param ids the ids (may be NULL when n is 0); @param n count.
 * @return TRK_OK; TRK_E_ARG; TRK_E_NOMEM.
 */
trk_status_t trkd_webaps_init(trkd_webaps_t *a, const uint32_t *ids, size_t n);

/** @brief Free the arrays (a zeroed table is fine). */
void trkd_webaps_free(trkd_webaps_t *a);

/**
 * @brief A frame of AP @p ap at @p t_us.
 * @return 1 when an APS event is due (a second of gateway time since the last one, or the
 *         first frame), 0 otherwise (also for ids not in the site).
 */
int trkd_webaps_heard(trkd_webaps_t *a, uint32_t ap, int64_t t_us);

/** @brief Write the APS object into a->json. @return its length; 0 when it does not fit. */
size_t trkd_webaps_json(trkd_webaps_t *a);

#endif /* TRKD_WEBAPS_H */
