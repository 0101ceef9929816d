/**
 * @file trk/compile.h
 * @brief The site compiler: plan -> grid, rooms, radio map, reachability (trk_site_t).
 *
 * Everything is built in one caller workspace: ask trk_site_compile_size() first, then
 * pass at least that many bytes (8-byte aligned) to trk_site_compile(). The workspace
 * holds the result tables afterwards, so it must outlive the site; it is not relocatable
 * (the store points into it and into the caller's plan arrays).
 */
#ifndef TRK_COMPILE_H
#define TRK_COMPILE_H

#include <stddef.h>
#include "trk/status.h"
#include "trk/site.h"
#include "trk/plan.h"
#include "trk/radio.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * Everything a compiled or loaded site consists of. `site` points at `plan`, `aux` and
 * `survey` of the same store, so a store must not be copied or moved after filling.
 */
typedef struct trk_site_store {
    trk_site_t site;     /**< the tracker's view */
    trk_plan_t plan;     /**< geometry (arrays in the plan or in the file buffer) */
    trk_radio_aux_t aux; /**< model state for trk_site_model_rss() */
    trk_survey_t survey; /**< survey points (survey model only) */
} trk_site_store_t;

/** Figures of one compile, for the CLI and the benchmark. */
typedef struct trk_compile_stats {
    uint32_t n_cells;       /**< walkable cells */
    uint32_t n_reach;       /**< reachability entries */
    size_t ws_used;         /**< workspace bytes actually used */
    size_t table_bytes;     /**< bytes of cells + rss + reach tables */
    uint32_t bad_connector; /**< also on failure: 1 + index of the connector whose end is not
                                 on a walkable cell (TRK_E_FORMAT), else 0 */
} trk_compile_stats_t;

/**
 * @brief Workspace bytes trk_site_compile() needs for @p plan.
 *
 * Walks the grid (cheap) to count cells; bounds the reachability table by the cells
 * within octile distance step_m of each cell (exact for an open floor).
 * @param plan checked plan (must not be NULL)
 * @param bytes receives the size (must not be NULL)
 * @return TRK_OK; TRK_E_ARG for NULL; errors of trk_plan_check(); TRK_E_RANGE if the
 *         size does not fit size_t; TRK_E_EMPTY if the plan has no walkable cell
 */
trk_status_t trk_site_compile_size(const trk_plan_t *plan, size_t *bytes);

/**
 * @brief Compile @p plan into @p store using @p ws as the only memory.
 * @param plan  plan (arrays must outlive the store)
 * @param ws    workspace, 8-byte aligned; @param ws_len its size
 * @param store receives the site (must not be NULL)
 * @param stats if not NULL, receives figures of the compile
 * @return TRK_OK; TRK_E_ARG for NULL or a misaligned ws; TRK_E_NOMEM if ws_len is short;
 *         errors of trk_plan_check(); TRK_E_EMPTY without walkable cells; TRK_E_FORMAT
 *         if a connector's end is not on a walkable cell of its floor
 *         (stats->bad_connector). With the survey model every AP gets a fit: an AP heard
 *         at one distance only keeps the site's gamma (the intercept is fitted), an AP no
 *         point heard keeps the site's pl0_db and gamma (its fit has n_used 0)
 */
trk_status_t trk_site_compile(const trk_plan_t *plan, void *ws, size_t ws_len, trk_site_store_t *store,
                              trk_compile_stats_t *stats);

/**
 * @brief Cell containing point (x, y) on @p floor, via the grid map.
 * @return cell index, or TRK_CELL_NONE when the square is not walkable or outside
 */
uint32_t trk_site_cell_at(const trk_site_t *site, uint32_t floor, float x, float y);

/**
 * @brief Bit mask of the APs of a named AP set: mask[a / 32] bit (a % 32) set for AP index a.
 * @param site  site with a plan; @param name NUL-terminated set name ("all" always exists:
 *              every AP, unless the site defines its own "all")
 * @param mask  receives the mask; @param mask_words its size in 32-bit words
 *              (>= (n_aps + 31) / 32)
 * @param n_members if not NULL, receives the number of APs in the set
 * @return TRK_OK; TRK_E_ARG for NULL; TRK_E_NOMEM if mask_words is short;
 *         TRK_E_NOTFOUND for an unknown name
 */
trk_status_t trk_site_apset_mask(const trk_site_t *site, const char *name, uint32_t *mask,
                                 uint32_t mask_words, uint32_t *n_members);

/**
 * @brief AP index of wire id @p id.
 * @return TRK_OK; TRK_E_ARG for NULL; TRK_E_NOTFOUND if no AP has that id
 */
trk_status_t trk_site_ap_index(const trk_site_t *site, uint32_t id, uint32_t *index);

#ifdef __cplusplus
}
#endif
#endif /* TRK_COMPILE_H */
