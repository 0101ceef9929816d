/**
 * @file resume.h
 * @brief A learned map that survives a restart: read back the learned site file an earlier
 *        run wrote and check that it was learned from this very base map.
 *
 * The learned file (trk_learn_sitefile_write(), written by trkd_relearn on every switch) holds
 * the whole learned map. A learned map is the base map plus one offset per (zone, AP)
 * (trk_learn_apply_zones()), so the base it came from can be checked without trusting any
 * name: every cell of a zone must differ from this base by the same amount for each AP, and
 * cells outside every zone not at all. That check also recovers the offsets themselves,
 * including those of automatic zones, which the file's offset section (rooms only) lacks.
 */
#ifndef TRKD_RESUME_H
#define TRKD_RESUME_H

#include <stddef.h>
#include <stdint.h>
#include "trk/site.h"
#include "trk/learn.h"

/**
 * @brief Read and check a learned site file against a base map.
 * @param base     the base site (the configured one), with its radio map
 * @param base_crc CRC field of the base site file's header, 0 = unknown (a site compiled
 *                 from JSON at start): then only the map check decides
 * @param zones    zone of each cell ([base->n_cells]), or NULL for rooms only
 * @param n_zones  zones (ignored when @p zones is NULL: the site's rooms)
 * @param path     the learned site file
 * @param off      receives the offsets [n_zones * n_aps] in dB (0 for pairs without a mapped
 *                 cell), or NULL to check only
 * @param prov     receives the file's provenance, or NULL
 * @param err      message naming @p path and what is wrong; @param errlen its size
 * @return TRK_OK; TRK_E_NOTFOUND: no such file (nothing learned yet: not an error) or a
 *         compiled, not learned, site file; TRK_E_IO: unreadable; TRK_E_FORMAT,
 *         TRK_E_CHECKSUM, TRK_E_VERSION: a damaged file; TRK_E_STATE: a sound file learned
 *         from another base (other grid, APs, zones or map: the site was edited);
 *         TRK_E_NOMEM; TRK_E_ARG for NULL arguments.
 */
trk_status_t trkd_learned_read(const trk_site_t *base, uint32_t base_crc, const uint16_t *zones,
                               uint32_t n_zones, const char *path, float *off, trk_learn_prov_t *prov,
                               char *err, size_t errlen);

#endif
