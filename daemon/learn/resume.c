/* A learned map read back at start (see resume.h). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "resume.h"
#include "doc.h"
#include "trk/sitefile.h"

/* The learned map against the base: one difference per (zone, AP), recovered into off. */
static trk_status_t prv_match(const trk_site_t *base, const trk_site_t *learned, const uint16_t *zones,
                              uint32_t n_zones, const char *path, float *off, char *err, size_t errlen)
{
    size_t n_pairs = (size_t)n_zones * base->n_aps;
    int32_t *d = malloc((n_pairs ? n_pairs : 1) * sizeof *d);
    uint32_t c, a;

    if (!d) {
        snprintf(err, errlen, "%s: out of memory", path);
        return TRK_E_NOMEM;
    }
    for (size_t i = 0; i < n_pairs; i++)
        d[i] = INT32_MIN; /* no mapped cell seen yet */
    for (c = 0; c < base->n_cells; c++) {
        uint16_t z = zones ? zones[c] : base->cells[c].room;
        for (a = 0; a < base->n_aps; a++) {
            size_t k = (size_t)c * base->n_aps + a;
            int32_t b = base->rss[k], v = learned->rss[k];
            int ok;
            if (b == TRK_RSS_NONE || z == TRK_ROOM_NONE || z >= n_zones) {
                ok = v == b; /* never learned: must be the base's value */
            } else if (v == INT16_MAX || v == INT16_MIN + 1) {
                ok = 1; /* clamped by trk_learn_apply_zones(): says nothing about the offset */
            } else {
                int32_t *p = &d[(size_t)z * base->n_aps + a];
                if (*p == INT32_MIN)
                    *p = v - b;
                ok = *p == v - b;
            }
            if (!ok) {
                snprintf(err, errlen,
                         "%s: learned from another map than this site's (cell %u at "
                         "(%.1f, %.1f), AP %u: %.2f dBm here, %.2f dBm there); the site changed "
                         "since: the file is not used",
                         path, (unsigned)c, (double)base->cells[c].x, (double)base->cells[c].y,
                         (unsigned)base->aps[a].id, (double)b / TRK_RSS_SCALE, (double)v / TRK_RSS_SCALE);
                free(d);
                return TRK_E_STATE;
            }
        }
    }
    if (off)
        for (size_t i = 0; i < n_pairs; i++)
            off[i] = d[i] == INT32_MIN ? 0.0f : (float)d[i] / (float)TRK_RSS_SCALE;
    free(d);
    return TRK_OK;
}

trk_status_t trkd_learned_read(const trk_site_t *base, uint32_t base_crc, const uint16_t *zones,
                               uint32_t n_zones, const char *path, float *off, trk_learn_prov_t *prov,
                               char *err, size_t errlen)
{
    trk_site_store_t store;
    trk_learn_prov_t p;
    struct stat sb;
    size_t len = 0;
    char *buf;
    trk_status_t st;

    if (!base || !base->rss || !path || !err || errlen == 0)
        return TRK_E_ARG;
    if (!zones)
        n_zones = base->n_rooms;
    if (stat(path, &sb) != 0 && errno == ENOENT) {
        snprintf(err, errlen, "%s: no learned map yet", path);
        return TRK_E_NOTFOUND;
    }
    buf = trkd_read_file(path, &len, err, errlen);
    if (!buf)
        return TRK_E_IO;
    /* malloc() memory is aligned as the zero-copy loader wants. */
    st = trk_sitefile_load(buf, len, &store);
    if (st != TRK_OK) {
        snprintf(err, errlen, "%s: damaged learned site file (%s)", path, trk_status_str(st));
        free(buf);
        return st;
    }
    st = trk_learn_prov_read(buf, len, &p, NULL, 0, NULL);
    if (st != TRK_OK) {
        snprintf(err, errlen, "%s: %s", path,
                 st == TRK_E_NOTFOUND ? "a compiled site file, not a learned one (no provenance section)"
                                      : "damaged provenance section");
        free(buf);
        return TRK_E_FORMAT;
    }
    if (base_crc && p.base_crc && p.base_crc != base_crc) {
        snprintf(err, errlen,
                 "%s: learned from another site file (base CRC 0x%08x, this site 0x%08x); "
                 "the site changed since: the file is not used",
                 path, (unsigned)p.base_crc, (unsigned)base_crc);
        st = TRK_E_STATE;
    } else if (store.site.n_cells != base->n_cells || store.site.n_aps != base->n_aps) {
        snprintf(err, errlen,
                 "%s: learned on another grid (%u cells, %u APs; this site %u cells, %u APs): "
                 "the file is not used",
                 path, (unsigned)store.site.n_cells, (unsigned)store.site.n_aps, (unsigned)base->n_cells,
                 (unsigned)base->n_aps);
        st = TRK_E_STATE;
    } else {
        st = prv_match(base, &store.site, zones, n_zones, path, off, err, errlen);
    }
    if (st == TRK_OK && prov)
        *prov = p;
    free(buf);
    return st;
}
