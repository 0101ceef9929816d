/* Tracking glue: see track.h. */
#include "track.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "log.h"
#include "position.h"
#include "relearn.h"
#include "tagcal.h"
#include "siteload.h"
#include "trk/sitefile.h"

/* What the JSON line of a position says about its update (looked up by its time). */
typedef struct prv_hist {
    double t;
    uint8_t n_tags, n_aps;
} prv_hist_t;

static size_t prv_align(size_t n)
{
    return (n + sizeof(max_align_t) - 1) / sizeof(max_align_t) * sizeof(max_align_t);
}

/* Per-entity state hung on trkd_entity_t::track, one allocation: this header, the tracker,
 * the history of the last lag + 2 updates that moved the track (a smoothed position is lag
 * updates old), and the body compensation state only for an entity that has one. */
typedef struct prv_ent {
    trk_tracker_t *t;
    trk_body_t *body; /* compensation state (the tracker's hook points here); NULL: none */
    prv_hist_t *hist; /* [n_hist] */
    double last_t;
    uint64_t n_updates; /* since the last (re)start, for the cost per update */
    int started;
    unsigned hist_next, n_hist;
    max_align_t buf[]; /* the tracker, the history, the body state */
} prv_ent_t;

/* Bytes of an entity's state (with body state if body), and with pe its pointers into base. */
static size_t prv_ent_layout(const trkd_track_t *tr, int body, prv_ent_t *pe, char *base)
{
    size_t n_hist = tr->cfg.lag + 2u, hist_off = prv_align(sizeof(prv_ent_t) + tr->tracker_size);
    size_t body_off = prv_align(hist_off + n_hist * sizeof(prv_hist_t));
    if (pe) {
        pe->hist = (prv_hist_t *)(void *)(base + hist_off);
        pe->n_hist = (unsigned)n_hist;
        pe->body = body ? (trk_body_t *)(void *)(base + body_off) : NULL;
    }
    return body_off + (body ? sizeof(trk_body_t) : 0);
}

static trk_status_t prv_read_file(const char *path, void **buf, size_t *len, char *err, size_t errlen)
{
    FILE *f = fopen(path, "rb");
    long sz;
    void *b;

    if (!f) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return TRK_E_IO;
    }
    if (fseek(f, 0, SEEK_END) != 0 || (sz = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0) {
        snprintf(err, errlen, "%s: cannot size the file", path);
        fclose(f);
        return TRK_E_IO;
    }
    b = malloc(sz > 0 ? (size_t)sz : 1); /* malloc memory is 8-byte aligned, as the loader wants */
    if (!b) {
        fclose(f);
        snprintf(err, errlen, "%s: out of memory", path);
        return TRK_E_NOMEM;
    }
    if (fread(b, 1, (size_t)sz, f) != (size_t)sz) {
        snprintf(err, errlen, "%s: read error", path);
        free(b);
        fclose(f);
        return TRK_E_IO;
    }
    fclose(f);
    *buf = b;
    *len = (size_t)sz;
    return TRK_OK;
}

static int prv_is_json(const char *p)
{
    size_t n = strlen(p);
    return (n > 5 && strcmp(p + n - 5, ".json") == 0) || (n > 5 && strcmp(p + n - 5, ".yaml") == 0);
}

static trk_status_t prv_compile(trkd_track_t *tr, const char *path, char *err, size_t errlen)
{
    trk_compile_stats_t stats;
    size_t ws = 0;
    trk_status_t st;

    tr->plan = calloc(1, sizeof *tr->plan);
    if (!tr->plan)
        return TRK_E_NOMEM;
    st = trkd_site_load(path, tr->plan, err, errlen);
    if (st != TRK_OK)
        return st;
    st = trk_site_compile_size(&tr->plan->plan, &ws);
    if (st == TRK_OK) {
        tr->site_buf = malloc(ws ? ws : 1);
        if (!tr->site_buf)
            st = TRK_E_NOMEM;
    }
    memset(&stats, 0, sizeof stats);
    if (st == TRK_OK)
        st = trk_site_compile(&tr->plan->plan, tr->site_buf, ws, &tr->store, &stats);
    if (st != TRK_OK && stats.bad_connector)
        snprintf(err, errlen, "%s: connector '%s': an end is not on a walkable cell of its floor", path,
                 tr->plan->plan.connectors[stats.bad_connector - 1].name);
    else if (st != TRK_OK)
        snprintf(err, errlen, "%s: cannot compile the site: %s", path, trk_status_str(st));
    return st;
}

trk_status_t trkd_track_init(trkd_track_t *tr, const char *site_path, const trk_tracker_cfg_t *cfg,
                             trkd_emit_t *emit, char *err, size_t errlen)
{
    size_t len = 0, ss = 0;
    trk_status_t st;

    memset(tr, 0, sizeof *tr);
    tr->emit = emit;
    tr->cfg = *cfg;
    if (!site_path || !site_path[0])
        return TRK_OK;
    snprintf(tr->site_name, sizeof tr->site_name, "%s", site_path);
    if (prv_is_json(site_path)) {
        st = prv_compile(tr, site_path, err, errlen);
        if (st != TRK_OK) {
            trkd_track_free(tr);
            return st;
        }
    } else {
        st = prv_read_file(site_path, &tr->site_buf, &len, err, errlen);
        if (st != TRK_OK)
            return st;
        tr->site_len = len;
        st = trk_sitefile_load(tr->site_buf, len, &tr->store);
        if (st != TRK_OK) {
            snprintf(err, errlen, "%s: not a loadable site file: %s", site_path, trk_status_str(st));
            trkd_track_free(tr);
            return st;
        }
    }
    tr->site = &tr->store.site;
    st = trk_tracker_mem_size_site(cfg, tr->site, &tr->tracker_size);
    if (st == TRK_OK)
        st = trk_scratch_size(tr->site, &ss);
    if (st != TRK_OK) {
        snprintf(err, errlen, "tracker settings: %s", trk_status_str(st));
        trkd_track_free(tr);
        return st;
    }
    tr->scratch_buf = malloc(ss ? ss : 1);
    tr->sm_cap = cfg->lag + 1;
    tr->sm = calloc(tr->sm_cap, sizeof *tr->sm);
    if (!tr->scratch_buf || !tr->sm ||
        trk_scratch_init(tr->scratch_buf, ss, tr->site, &tr->scratch) != TRK_OK) {
        snprintf(err, errlen, "cannot allocate the tracker scratch area (%zu bytes)", ss);
        trkd_track_free(tr);
        return TRK_E_NOMEM;
    }
    tr->entity_size = prv_ent_layout(tr, 0, NULL, NULL);
    tr->body_size = prv_ent_layout(tr, 1, NULL, NULL) - tr->entity_size;
    trkd_log(TRKD_LOG_INFO,
             "site %s: %u cells, %u APs, %u rooms; tracker %zu bytes per entity (%zu with its "
             "state)",
             site_path, (unsigned)tr->site->n_cells, (unsigned)tr->site->n_aps, (unsigned)tr->site->n_rooms,
             tr->tracker_size, tr->entity_size + tr->body_size);
    return TRK_OK;
}

trk_status_t trkd_track_calib_init(trkd_track_t *tr, const trkd_calib_cfg_t *cc, int create, char *err,
                                   size_t errlen)
{
    trkd_tagcal_opts_t o;
    trk_status_t st;

    if (!tr->site)
        return TRK_OK;
    if (!create) {
        if (!cc->state_dir[0])
            return TRK_OK;
        return trkd_tagcal_check_state(cc->state_dir, trkd_tagcal_map_crc(tr->site), err, errlen);
    }
    memset(&o, 0, sizeof o);
    o.joint = cc->joint;
    o.state_dir = cc->state_dir;
    o.warn_db = cc->warn_db;
    o.warn_windows = cc->warn_windows;
    o.refine_every = cc->refine_every;
    o.save_every_s = cc->save_every_s;
    o.sensitivity_dbm = (float)cc->sensitivity_dbm;
    o.strongest = cc->strongest;
    tr->tcm = malloc(sizeof *tr->tcm);
    st = tr->tcm ? trkd_tagcal_create(&o, tr->site, &tr->tagcal) : TRK_E_NOMEM;
    if (st != TRK_OK) {
        snprintf(err, errlen, "calibration: cannot start: %s", trk_status_str(st));
        return st;
    }
    tr->calib_joint = cc->joint;
    if (cc->node_reports) {
        st = trkd_nodecal_init(&tr->nodes, &tr->store.site, cc->node_fit_every_s, cc->node_slope);
        if (st != TRK_OK) {
            snprintf(err, errlen, "calibration: node-to-node: cannot start: %s", trk_status_str(st));
            return st;
        }
        trkd_log(TRKD_LOG_INFO,
                 "node-to-node: frames from the site's %u nodes are calibration readings, "
                 "fitted every %.0f s",
                 (unsigned)tr->site->n_aps, cc->node_fit_every_s);
    }
    if (cc->joint)
        trkd_log(TRKD_LOG_INFO, "calibration: joint (each tag's offset estimated with its position)%s%s",
                 cc->state_dir[0] ? ", state in " : "", cc->state_dir);
    return TRK_OK;
}

int trkd_track_node_frame(trkd_track_t *tr, uint32_t ap, uint64_t tag, float rss_dbm)
{
    return trkd_nodecal_frame(&tr->nodes, ap, tag, rss_dbm);
}

static void prv_publish(trkd_track_t *tr, const trkd_entity_t *e, prv_ent_t *pe, const trk_position_t *p)
{
    trkd_position_t out;
    double h = p->heading;

    memset(&out, 0, sizeof out);
    snprintf(out.entity, sizeof out.entity, "%s", e->name);
    out.t_us = (int64_t)llround(p->t * 1e6);
    out.kind = p->kind == TRK_KIND_SMOOTHED ? TRKD_KIND_SMOOTHED : TRKD_KIND_RT;
    out.x = p->x;
    out.y = p->y;
    out.floor = p->floor;
    if (p->room != TRK_ROOM_NONE && p->room < tr->site->n_rooms)
        snprintf(out.room, sizeof out.room, "%s", tr->site->rooms[p->room].name);
    if (isnan(h)) {
        out.heading_deg = NAN;
    } else {
        h = h * 180.0 / 3.14159265358979323846;
        if (h < 0)
            h += 360.0;
        out.heading_deg = (float)h;
    }
    out.cost = pe->n_updates ? (float)(p->cost / (double)pe->n_updates) : (float)p->cost;
    for (unsigned i = 0; i < pe->n_hist; i++) {
        if (pe->hist[i].t == p->t) {
            out.n_tags = pe->hist[i].n_tags;
            out.n_aps = pe->hist[i].n_aps;
            break;
        }
    }
    trkd_emit_position(tr->emit, &out);
}

/* A tag's configured offset reaches the tracker through its body hook when it has a body
 * position; a tag without one has no hook, so its offset is applied to the readings here,
 * before the tracker sees them (start, updates and fix alike). Slot t is entity tag t. */
static const trk_meas_t *prv_fixed_offsets(trkd_track_t *tr, const trkd_entity_t *e, const trk_meas_t *m)
{
    int any = 0;
    for (unsigned t = 0; t < e->n_tags && t < m->n_tags; t++)
        any |= !e->body[t][0] && e->offset_db[t] != 0.0f;
    if (!any)
        return m;
    tr->adj = *m;
    for (unsigned t = 0; t < e->n_tags && t < m->n_tags; t++) {
        if (e->body[t][0] || e->offset_db[t] == 0.0f)
            continue;
        for (uint32_t i = 0; i < tr->adj.tags[t].n_aps; i++)
            tr->adj.tags[t].ap[i].rss_dbm -= e->offset_db[t];
    }
    return &tr->adj;
}

void trkd_track_meas(trkd_track_t *tr, trkd_entity_t *e, int64_t t_us, const trk_meas_t *m)
{
    prv_ent_t *pe = e->track;
    trk_update_out_t out;
    double t = (double)t_us / 1e6, dt = 0.0;
    trk_status_t st;
    uint8_t n_tags = 0;

    if (!tr->site)
        return;
    if (!pe) {
        trk_tracker_cfg_t cfg = tr->cfg;
        int body = trkd_track_body_needed(tr, e);
        pe = calloc(1, prv_ent_layout(tr, body, NULL, NULL));
        if (pe) {
            prv_ent_layout(tr, body, pe, (char *)pe);
            if (pe->body)
                trkd_track_body_setup(tr, e, pe->body, &cfg);
        }
        if (!pe || trk_tracker_init(pe->buf, tr->tracker_size, &cfg, tr->site, &pe->t) != TRK_OK) {
            free(pe);
            tr->errors++;
            trkd_log(TRKD_LOG_ERROR, "%s: cannot create a tracker", e->name);
            return;
        }
        e->track = pe;
        tr->created++;
        tr->live++;
        trkd_log(TRKD_LOG_DEBUG, "%s: tracker created", e->name);
    }
    if (pe->started) {
        dt = t - pe->last_t;
        if (dt < 0) {
            /* The gateway clock stepped back: the old track's times mean nothing now. */
            trkd_log(TRKD_LOG_WARN, "%s: time went back %.3f s, track restarted", e->name, -dt);
            trk_tracker_reset(pe->t);
            dt = 0;
            pe->n_updates = 0;
        }
    }
    memset(&out, 0, sizeof out);
    out.smoothed = tr->sm;
    out.smoothed_cap = tr->sm_cap;
    if (tr->tagcal) {
        /* Tags with a configured offset are not estimated: their offset is known. */
        uint32_t skip = 0;
        for (unsigned i = 0; i < e->n_tags && i < 32; i++)
            skip |= (uint32_t)(e->offset_db[i] != 0.0f) << i;
        *tr->tcm = *m;
        (void)trkd_tagcal_apply(tr->tagcal, tr->tcm, skip);
        m = tr->tcm;
    }
    if (tr->learn) {
        /* The learner keeps the readings before its own calibration (it calibrates them
         * itself, unless the joint calibration already did); the trackers get the
         * calibrated copy. */
        (void)trkd_relearn_add(tr->learn, m);
        *tr->cal = *m;
        if (!tr->calib_joint)
            (void)trkd_relearn_calibrate(tr->learn, tr->cal);
        m = tr->cal;
    }
    m = prv_fixed_offsets(tr, e, m);
    if (pe->body)
        (void)trk_body_prepare(pe->body, m);
    st = trk_tracker_update(pe->t, tr->scratch, m, dt, &out);
    if (st == TRK_OK && pe->body)
        trk_body_observe(pe->body, &out);
    if (st != TRK_OK) {
        tr->errors++;
        trkd_log(TRKD_LOG_WARN, "%s: tracker update failed: %s", e->name, trk_status_str(st));
        return;
    }
    tr->updates++;
    tr->implausible += out.n_implausible;
    tr->clipped += out.n_clipped;
    pe->started = 1;
    pe->last_t = t;
    if (out.restarted)
        pe->n_updates = 0;
    for (uint32_t i = 0; i < m->n_tags; i++)
        n_tags += m->tags[i].n_aps > 0;
    /* Only updates that moved the track publish positions (one without readings banks its
     * time), so lag + 2 of them cover every smoothed position still to come. */
    if (out.has_rt) {
        pe->hist[pe->hist_next].t = t;
        pe->hist[pe->hist_next].n_tags = n_tags;
        pe->hist[pe->hist_next].n_aps = (uint8_t)(out.n_pairs > 255 ? 255 : out.n_pairs);
        pe->hist_next = (pe->hist_next + 1) % pe->n_hist;
    }
    /* Smoothed positions emitted now belong to older updates: publish them first so each
     * kind's stream stays in time order. */
    for (uint32_t i = 0; i < out.n_smoothed; i++)
        prv_publish(tr, e, pe, &tr->sm[i]);
    if (out.has_rt) {
        pe->n_updates++;
        prv_publish(tr, e, pe, &out.rt);
    }
}

void trkd_track_drop(trkd_track_t *tr, trkd_entity_t *e)
{
    prv_ent_t *pe = e->track;
    uint32_t n = 0;

    if (!pe)
        return;
    if (trk_tracker_flush(pe->t, tr->sm, tr->sm_cap, &n) == TRK_OK)
        for (uint32_t i = 0; i < n; i++)
            prv_publish(tr, e, pe, &tr->sm[i]);
    free(pe);
    e->track = NULL;
    tr->dropped++;
    tr->live--;
    trkd_log(TRKD_LOG_DEBUG, "%s: tracker dropped", e->name);
}

void trkd_track_free(trkd_track_t *tr)
{
    /* Waits for a running worker; the site's rss points into the learner until here. */
    trkd_relearn_destroy(tr->learn);
    tr->learn = NULL;
    tr->learn_running = 0;
    free(tr->cal);
    tr->cal = NULL;
    trkd_tagcal_destroy(tr->tagcal);
    tr->tagcal = NULL;
    if (tr->nodes.acc)
        tr->store.site.rss = tr->nodes.base_rss;
    trkd_nodecal_free(&tr->nodes);
    free(tr->tcm);
    tr->tcm = NULL;
    if (tr->plan) {
        trkd_site_plan_free(tr->plan);
        free(tr->plan);
        tr->plan = NULL;
    }
    free(tr->site_buf);
    free(tr->scratch_buf);
    free(tr->sm);
    trkd_track_body_free(tr);
    tr->site_buf = NULL;
    tr->scratch_buf = NULL;
    tr->sm = NULL;
    tr->site = NULL;
}
