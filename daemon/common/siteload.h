/**
 * @file siteload.h
 * @brief Host loaders: site JSON (docs/site-format.md) -> trk_plan_t, and ROS map_server
 *        occupancy maps (YAML + PGM) -> trk_occmap_t. All arrays are malloc()ed and owned
 *        by the trkd_site_plan_t. Messages name file:line: key 'path'.
 */
#ifndef TRKD_SITELOAD_H
#define TRKD_SITELOAD_H

#include <stdint.h>
#include "trk/plan.h"
#include "trka/adapter.h"

typedef struct trkd_site_plan {
    trk_plan_t plan; /**< ready for trk_site_compile() */
    char name[64];   /**< site "name" */
    trk_floor_t *floors;
    trk_pt_t *verts;
    trk_material_t *materials;
    trk_wall_t *walls;
    trk_door_t *doors;
    trk_plan_room_t *rooms;
    trk_poly_t *obstacles;
    trk_ap_t *aps;
    char (*ap_name_text)[TRK_NAME_MAX]; /**< aps[i]'s "name", "" when it has none */
    trka_ap_name_t *ap_names;           /**< the named APs, for trka_parser_set_ap_names() (CSV logs
                                   may name an AP instead of giving its id) */
    size_t n_ap_names;
    trk_apset_t *apsets;
    uint16_t *members;
    trk_occmap_t occ;
    uint8_t *occ_pixels;
    trk_survey_t survey;
    trk_pt_t *survey_pts;
    uint8_t *survey_floors;
    float *survey_rss;
    trk_connector_t *connectors; /**< stairs and lifts (plan.connectors) */
    float *slabs;                /**< [TRK_MAX_FLOORS] slab loss under each floor, or NULL */
} trkd_site_plan_t;

/**
 * @brief Load a site JSON (or YAML) file.
 * @param path file; relative paths inside it (occupancy yaml) are resolved against its directory
 * @param out zeroed and filled; free with trkd_site_plan_free() (also after errors)
 * @param err,errlen message buffer
 * @return TRK_OK; TRK_E_IO unreadable file; TRK_E_FORMAT bad content (message names
 *         file:line: key); TRK_E_NOMEM out of memory; TRK_E_RANGE over a trk/opt.h maximum
 */
trk_status_t trkd_site_load(const char *path, trkd_site_plan_t *out, char *err, size_t errlen);

/** @brief Free everything a trkd_site_plan_t owns (NULL is fine); leaves it zeroed. */
void trkd_site_plan_free(trkd_site_plan_t *sp);

/**
 * @brief Load a ROS map_server map: YAML (image, resolution, origin [x, y, yaw], negate,
 *        occupied_thresh, free_thresh, optional mode "trinary") and its PGM (P5 8-bit or P2).
 *        A pixel is walkable when its occupancy p = (255 - v) / 255 (v / 255 with negate)
 *        is below free_thresh; row 0 of the result is the image's bottom line.
 * @param yaml_path YAML file; @param occ receives the map (floor 0); @param pixels receives
 *        the malloc()ed walkable array (occ->walkable points at it)
 * @return TRK_OK; TRK_E_IO; TRK_E_FORMAT ("map.pgm: ..." or "map.yaml:3: key 'origin': ...");
 *         TRK_E_UNSUPPORTED for a rotated origin (yaw != 0) or mode other than trinary
 */
trk_status_t trkd_occ_load(const char *yaml_path, trk_occmap_t *occ, uint8_t **pixels, char *err,
                           size_t errlen);

/**
 * @brief Decode a PGM image held in memory (P5 maxval <= 255, or P2).
 * @param name for messages; @param data,len bytes; @param w,h receive the size;
 * @param pix receives malloc()ed w*h bytes scaled to 0..255, top line first
 * @return TRK_OK; TRK_E_FORMAT with "name: <problem>"; TRK_E_NOMEM
 */
trk_status_t trkd_pgm_decode(const char *name, const unsigned char *data, size_t len, uint32_t *w,
                             uint32_t *h, uint8_t **pix, char *err, size_t errlen);

#endif /* TRKD_SITELOAD_H */
