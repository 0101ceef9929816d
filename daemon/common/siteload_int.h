/* The site JSON loader's shared state and helpers (siteload.c and the files it is split
 * into: siteload_floors.c, siteload_radio.c, siteload_survey.c). Not a public header. */
#ifndef TRKD_SITELOAD_INT_H
#define TRKD_SITELOAD_INT_H

#include <stddef.h>
#include <stdint.h>
#include "doc.h"
#include "siteload.h"

/* Loader state: the document, the plan being filled and the arrays' counts and capacities. */
typedef struct ld {
    trkd_ctx_t cx;
    trkd_site_plan_t *sp;
    const char *dir; /* directory of the JSON, for relative paths */
    size_t n_floors, c_floors, n_verts, c_verts, n_mat, c_mat, n_walls, c_walls;
    size_t n_doors, c_doors, n_rooms, c_rooms, n_obst, c_obst, n_aps, c_aps, c_apn;
    size_t n_sets, c_sets, n_mem, c_mem, n_conn, c_conn;
} ld_t;

#define GROW(arr, n, cap) (((n) < (cap)) ? 1 : trkd_sl_grow((void **)&(arr), &(cap), sizeof(*(arr))))
#define TRY(x)                                                                                               \
    do {                                                                                                     \
        trk_status_t st_ = (x);                                                                              \
        if (st_ != TRK_OK)                                                                                   \
            return st_;                                                                                      \
    } while (0)
#define OOM(cx) trkd_sl_oom(cx)

/* Doubles *cap (from 16) and reallocates *arr; 0 when out of memory (the array is kept). */
int trkd_sl_grow(void **arr, size_t *cap, size_t elem);
/* "file: out of memory" into cx's error buffer; TRK_E_NOMEM. */
trk_status_t trkd_sl_oom(trkd_ctx_t *cx);
/* Copies a name of 1 .. TRK_NAME_MAX-1 bytes into dst (zero-padded), else names n's line. */
trk_status_t trkd_sl_copy_name(trkd_ctx_t *cx, const trkd_node_t *n, char *dst, const char *s);
/* A point [x, y]. */
trk_status_t trkd_sl_get_pt(ld_t *L, const trkd_node_t *n, trk_pt_t *p);
/* The optional "floor" of map (index or floor name; default 0). */
trk_status_t trkd_sl_get_floor(ld_t *L, const trkd_node_t *map, uint8_t *floor);
/* A polygon (>= 3 points) appended to the shared vertex array. */
trk_status_t trkd_sl_get_poly(ld_t *L, const trkd_node_t *n, uint8_t floor, trk_poly_t *g);
/* A material by name (n for the message). */
trk_status_t trkd_sl_find_material(ld_t *L, const trkd_node_t *n, const char *name, uint16_t *m);
/* The optional "material" of map (default def). */
trk_status_t trkd_sl_get_material(ld_t *L, const trkd_node_t *map, const char *def, uint16_t *m);
/* dir/rel (rel when absolute or dir empty), malloc()ed; NULL when out of memory. */
char *trkd_sl_resolve(const char *dir, const char *rel);

/* Sections, in load order: grid and radio (siteload_radio.c), floors with their slab losses
 * (siteload_floors.c), connectors between floors (after the floors, walls and rooms:
 * siteload_floors.c), survey (siteload_survey.c, after the APs). */
trk_status_t trkd_sl_load_grid_radio(ld_t *L, const trkd_node_t *root);
trk_status_t trkd_sl_load_floors(ld_t *L, const trkd_node_t *root);
trk_status_t trkd_sl_load_connectors(ld_t *L, const trkd_node_t *root);
trk_status_t trkd_sl_load_survey(ld_t *L, const trkd_node_t *root);

#endif
