/* trackd's body-shadow compensation (seed ch. 3, docs/body.md): the mounts' direction
 * tables, the site geometry and fine grids shared by every entity, and each entity's body
 * state set up from its tags' body positions. */
#include <stdlib.h>

#include "log.h"
#include "track.h"

trk_status_t trkd_track_set_body(trkd_track_t *tr, uint32_t model, float comp_db)
{
    if (model > TRK_BODY_MODEL_TABLE || !(comp_db >= 0))
        return TRK_E_ARG;
    tr->body_model = model;
    tr->body_comp_db = comp_db;
    if (model == TRK_BODY_MODEL_TABLE && !tr->tables) {
        tr->tables = calloc(TRK_MOUNT_COUNT, sizeof *tr->tables);
        if (!tr->tables)
            return TRK_E_NOMEM;
        for (uint32_t mt = 0; mt < TRK_MOUNT_COUNT; mt++) {
            float a_max = 8.0f;
            trk_status_t st;
            (void)trk_body_mount_defaults(mt, NULL, NULL, &a_max);
            /* 10 degree azimuth steps, 30 degree elevation rows; zero mean per row so the
             * calibration offset stays unbiased (docs/body.md). */
            st = trk_body_table_parametric(&tr->tables[mt], a_max, 1.5f, 1.0f, 36, 7);
            if (st == TRK_OK)
                st = trk_body_table_normalize(&tr->tables[mt], 0.0f);
            if (st != TRK_OK)
                return st;
        }
    }
    if (model == TRK_BODY_MODEL_TABLE && tr->site && !tr->geom_buf) {
        /* The angles of every (cell, AP) for the mounts' heights, once for all entities: the
         * table compensation then costs a table lookup per (cell, tag, AP), bit-identical to
         * computing the angles each time (docs/body.md). Without memory it is computed. */
        float h[TRK_BODY_GEOM_MAX_HEIGHTS];
        uint32_t nh = 0;
        size_t sz;
        for (uint32_t mt = 0; mt < TRK_MOUNT_COUNT; mt++) {
            float hm = 0.0f;
            uint32_t j = 0;
            (void)trk_body_mount_defaults(mt, NULL, &hm, NULL);
            while (j < nh && h[j] != hm)
                j++;
            if (j == nh && nh < TRK_BODY_GEOM_MAX_HEIGHTS)
                h[nh++] = hm;
        }
        if (nh > 0 && trk_body_geom_size(tr->site, nh, &sz) == TRK_OK) {
            tr->geom_buf = malloc(sz);
            if (tr->geom_buf && trk_body_geom_init(tr->geom_buf, sz, tr->site, h, nh, &tr->geom) != TRK_OK) {
                free(tr->geom_buf);
                tr->geom_buf = NULL;
                tr->geom = NULL;
            }
        }
    }
    if (tr->geom && !tr->fine_buf) {
        /* Every mount's table on a fine grid, the site's angles quantised to it: the term of
         * a (cell, tag, AP) is then a few integer operations and one load, within 0.1 dB of
         * the bilinear table (docs/body.md). Without memory the geometry path is used. */
        const trk_body_table_t *tabs[TRK_MOUNT_COUNT];
        size_t sz;
        for (uint32_t mt = 0; mt < TRK_MOUNT_COUNT; mt++)
            tabs[mt] = &tr->tables[mt];
        if (trk_body_fine_size(tr->geom, TRK_MOUNT_COUNT, &sz) == TRK_OK &&
            (tr->fine_buf = malloc(sz)) != NULL) {
            if (trk_body_fine_init(tr->fine_buf, sz, tr->geom, tabs, TRK_MOUNT_COUNT, &tr->fine) != TRK_OK) {
                free(tr->fine_buf);
                tr->fine_buf = NULL;
                tr->fine = NULL;
            } else {
                trkd_log(TRKD_LOG_INFO,
                         "body compensation: direction tables of %u mounts on fine grids, %.1f MB "
                         "with the site's angles",
                         (unsigned)TRK_MOUNT_COUNT, (double)sz / 1e6);
            }
        }
    }
    return TRK_OK;
}

void trkd_track_body_free(trkd_track_t *tr)
{
    free(tr->tables);
    tr->tables = NULL;
    free(tr->fine_buf);
    tr->fine_buf = NULL;
    tr->fine = NULL;
    free(tr->geom_buf);
    tr->geom_buf = NULL;
    tr->geom = NULL;
}

/* Tags with a body position get compensation; the others are matched as measured. An
 * entity without any active term installs no hook (tracked bit for bit as without it). */
/* Does the entity need body state: a tag with a body position, or a model that applies to
 * every entity (trk_body_active()). Without, no hook is installed either way. */
int trkd_track_body_needed(const trkd_track_t *tr, const trkd_entity_t *e)
{
    int any = tr->body_model != TRK_BODY_MODEL_NONE;
    for (unsigned t = 0; t < e->n_tags; t++)
        any |= e->body[t][0] != '\0';
    return any;
}

void trkd_track_body_setup(const trkd_track_t *tr, const trkd_entity_t *e, trk_body_t *body,
                           trk_tracker_cfg_t *cfg)
{
    trk_body_init(body);
    body->model = tr->body_model;
    body->comp_db = tr->body_comp_db;
    for (unsigned t = 0; t < e->n_tags; t++) {
        trk_body_mount_t mt;
        uint32_t idx;
        if (!e->body[t][0] || trk_body_mount_parse(e->body[t], &mt) != TRK_OK)
            continue;
        if (trk_body_add_tag(body, e->keys[t].tag, mt, &idx) != TRK_OK)
            continue;
        body->tags[idx].offset_db = e->offset_db[t];
        if (tr->tables)
            body->tags[idx].table = &tr->tables[mt];
    }
    body->geom = tr->geom;
    body->fine = tr->fine;
    if (trk_body_install(body, cfg) != TRK_OK) {
        trkd_log(TRKD_LOG_WARN, "%s: body compensation settings rejected; tracking without", e->name);
        cfg->comp_fn = NULL;
        cfg->comp_cell_fn = NULL;
        cfg->comp_user = NULL;
    }
}
