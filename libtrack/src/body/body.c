/* The entity's tags: mounts, settings, binding measurement slots to tags, tag flags and the
 * heading handed from one tracker update to the next. */
#include <math.h>
#include <string.h>
#include "trk/body.h"
#include "body_int.h"

typedef struct prv_mount {
    const char *name;
    float normal_deg;
    float height_m;
    float a_max_db;
} prv_mount_t;

/* Indexed by trk_body_mount_t. Normals follow trk-sim's mounts; A_max: the parametric default of docs/body.md (an estimate). */
static const prv_mount_t k_mounts[TRK_MOUNT_COUNT] = {
    {"chest", 0.0f, 1.3f, 12.0f},      {"back", 180.0f, 1.3f, 12.0f}, {"right_wrist", -90.0f, 1.0f, 6.0f},
    {"left_wrist", 90.0f, 1.0f, 6.0f}, {"hand", 0.0f, 1.1f, 8.0f},    {"custom", 0.0f, 1.2f, 8.0f},
};

void trk_body_init(trk_body_t *b)
{
    uint32_t i;
    memset(b, 0, sizeof(*b));
    b->model = TRK_BODY_MODEL_NONE;
    b->comp_db = TRK_BODY_DEFAULT_COMP_DB;
    b->heading_src = TRK_BODY_HEADING_TRACKER;
    b->never_after = TRK_BODY_DEFAULT_NEVER_AFTER;
    b->heading = NAN;
    for (i = 0; i < TRK_MAX_TAGS; i++) {
        b->slot_tag[i] = -1;
    }
}

trk_status_t trk_body_mount_defaults(uint32_t mount, float *normal_deg, float *height_m, float *a_max_db)
{
    if (mount >= TRK_MOUNT_COUNT) {
        return TRK_E_ARG;
    }
    if (normal_deg != NULL)
        *normal_deg = k_mounts[mount].normal_deg;
    if (height_m != NULL)
        *height_m = k_mounts[mount].height_m;
    if (a_max_db != NULL)
        *a_max_db = k_mounts[mount].a_max_db;
    return TRK_OK;
}

trk_status_t trk_body_mount_parse(const char *name, trk_body_mount_t *mount)
{
    uint32_t i;
    if (name == NULL || mount == NULL) {
        return TRK_E_ARG;
    }
    if (strcmp(name, "handheld") == 0) {
        *mount = TRK_MOUNT_HAND;
        return TRK_OK;
    }
    for (i = 0; i < TRK_MOUNT_COUNT; i++) {
        if (strcmp(name, k_mounts[i].name) == 0) {
            *mount = (trk_body_mount_t)i;
            return TRK_OK;
        }
    }
    return TRK_E_NOTFOUND;
}

const char *trk_body_mount_name(uint32_t mount)
{
    return mount < TRK_MOUNT_COUNT ? k_mounts[mount].name : "?";
}

static int prv_find(const trk_body_t *b, uint64_t tag_id)
{
    uint32_t i;
    for (i = 0; i < b->n_tags && i < TRK_MAX_TAGS; i++) {
        if (b->tags[i].tag_id == tag_id) {
            return (int)i;
        }
    }
    return -1;
}

trk_status_t trk_body_add_tag(trk_body_t *b, uint64_t tag_id, uint32_t mount, uint32_t *index)
{
    trk_body_tag_t *t;
    if (b == NULL || mount >= TRK_MOUNT_COUNT || prv_find(b, tag_id) >= 0) {
        return TRK_E_ARG;
    }
    if (b->n_tags >= TRK_MAX_TAGS) {
        return TRK_E_RANGE;
    }
    t = &b->tags[b->n_tags];
    memset(t, 0, sizeof(*t));
    t->tag_id = tag_id;
    t->mount = (uint8_t)mount;
    (void)trk_body_mount_defaults(mount, &t->normal_deg, &t->height_m, NULL);
    t->offset_db = 0.0f;
    t->table = NULL;
    if (index != NULL) {
        *index = b->n_tags;
    }
    b->n_tags++;
    return TRK_OK;
}

trk_status_t trk_body_check(const trk_body_t *b)
{
    uint32_t i, j;
    if (b == NULL || b->model > TRK_BODY_MODEL_TABLE || b->heading_src > TRK_BODY_HEADING_EXTERNAL ||
        !isfinite(b->comp_db) || b->comp_db < 0.0f || b->never_after == 0) {
        return TRK_E_ARG;
    }
    if (b->n_tags > TRK_MAX_TAGS) {
        return TRK_E_RANGE;
    }
    for (i = 0; i < b->n_tags; i++) {
        const trk_body_tag_t *t = &b->tags[i];
        if (t->mount >= TRK_MOUNT_COUNT || !isfinite(t->normal_deg) || !isfinite(t->height_m) ||
            !isfinite(t->offset_db)) {
            return TRK_E_ARG;
        }
        for (j = 0; j < i; j++) {
            if (b->tags[j].tag_id == t->tag_id) {
                return TRK_E_ARG;
            }
        }
        if (b->model == TRK_BODY_MODEL_TABLE && t->table != NULL &&
            trk_body_table_check(t->table) != TRK_OK) {
            return TRK_E_STATE;
        }
    }
    return TRK_OK;
}

int trk_body_active(const trk_body_t *b)
{
    uint32_t i;
    if (b == NULL) {
        return 0;
    }
    if (b->model != TRK_BODY_MODEL_NONE) {
        return 1;
    }
    for (i = 0; i < b->n_tags && i < TRK_MAX_TAGS; i++) {
        if (b->tags[i].offset_db != 0.0f) {
            return 1;
        }
    }
    return 0;
}

trk_status_t trk_body_install(trk_body_t *b, trk_tracker_cfg_t *cfg)
{
    trk_status_t st;
    if (cfg == NULL) {
        return TRK_E_ARG;
    }
    st = trk_body_check(b);
    if (st != TRK_OK) {
        return st;
    }
    if (trk_body_active(b)) {
        cfg->comp_fn = trk_body_comp;
        cfg->comp_cell_fn = trk_body_comp_cell;
        cfg->comp_user = b;
    } else {
        cfg->comp_fn = NULL;
        cfg->comp_cell_fn = NULL;
        cfg->comp_user = NULL;
    }
    return TRK_OK;
}

/* The o/u model only needs the side of the tag an AP is on: caching the normal's direction
 * per tag spares the hook a cosf/sinf/atan2f per (cell, tag, AP) pair. */
static void prv_refresh(trk_body_t *b)
{
    uint32_t i;
    for (i = 0; i < b->n_tags && i < TRK_MAX_TAGS; i++) {
        float a = b->heading + b->tags[i].normal_deg * TRK_PRV_DEG;
        b->n_cos[i] = cosf(a);
        b->n_sin[i] = sinf(a);
    }
    trk_prv_fine_refresh(b);
}

trk_status_t trk_body_prepare(trk_body_t *b, const trk_meas_t *m)
{
    uint32_t s, i, unknown = 0;
    uint8_t seen[TRK_MAX_TAGS];
    if (b == NULL || m == NULL || m->n_tags > TRK_MAX_TAGS) {
        return TRK_E_ARG;
    }
    memset(seen, 0, sizeof(seen));
    b->n_updates++;
    for (s = 0; s < TRK_MAX_TAGS; s++) {
        b->slot_tag[s] = -1;
    }
    for (s = 0; s < m->n_tags; s++) {
        int k;
        if (m->tags[s].n_aps == 0) {
            continue; /* an empty slot says nothing about its tag */
        }
        k = prv_find(b, m->tags[s].tag_id);
        if (k < 0) {
            unknown++;
            continue;
        }
        b->slot_tag[s] = (int16_t)k;
        seen[k] = 1;
    }
    for (i = 0; i < b->n_tags && i < TRK_MAX_TAGS; i++) {
        if (seen[i]) {
            b->reports[i]++;
            b->last_seen[i] = b->n_updates;
        }
    }
    b->n_unknown_tags = unknown;
    prv_refresh(b);
    return TRK_OK;
}

void trk_body_observe(trk_body_t *b, const trk_update_out_t *out)
{
    if (b == NULL || out == NULL || b->heading_src != TRK_BODY_HEADING_TRACKER) {
        return;
    }
    if (out->restarted) {
        b->heading = NAN;
    }
    if (out->has_rt) {
        b->heading = out->rt.heading;
    }
    prv_refresh(b);
}

trk_status_t trk_body_set_heading(trk_body_t *b, float heading_rad)
{
    if (b == NULL || isinf(heading_rad)) {
        return TRK_E_ARG;
    }
    if (b->heading_src != TRK_BODY_HEADING_EXTERNAL) {
        return TRK_E_STATE;
    }
    b->heading = heading_rad;
    prv_refresh(b);
    return TRK_OK;
}

uint32_t trk_body_tag_flags(const trk_body_t *b, uint32_t index)
{
    uint32_t f = 0;
    if (b == NULL || index >= b->n_tags || index >= TRK_MAX_TAGS) {
        return 0;
    }
    if (b->reports[index] == 0 && b->n_updates >= b->never_after) {
        f |= TRK_BODY_TAG_NEVER;
    }
    if (b->n_updates > 0 && b->last_seen[index] != b->n_updates) {
        f |= TRK_BODY_TAG_MISSING;
    }
    return f;
}
