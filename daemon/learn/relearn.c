/* trackd's learning module: collection, per-tag calibration, the live map (see relearn.h;
 * the learning jobs and the switch are relearn_job.c). */
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "relearn_int.h"
#include "autozones.h"
#include "trka/tag.h"

void trkd_relearn_logf(const trkd_relearn_t *l, trkd_log_level_t level, const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    if (!l->o.log)
        return;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    l->o.log(l->o.log_user, level, msg);
}

void trkd_relearn_opts_default(trkd_relearn_opts_t *o)
{
    memset(o, 0, sizeof *o);
    trk_learn_cfg_default(&o->learn);
    o->max_meas = TRKD_RELEARN_DEF_MAX_MEAS;
    o->chunk_s = TRKD_RELEARN_DEF_CHUNK_S;
    o->holdback_every = TRKD_RELEARN_DEF_HOLDBACK;
    o->min_gain = TRKD_RELEARN_DEF_MIN_GAIN;
    o->min_train_meas = TRKD_RELEARN_DEF_MIN_TRAIN;
    o->calib = TRKD_CALIB_SHIFT;
    o->sensitivity_dbm = -97.0f;
    o->calib_min_count = 200;
    o->zone_m = TRK_LEARN_DEFAULT_ZONE_M;
}

static char *prv_dup_or_null(const char *s)
{
    char *d;
    if (!s)
        return NULL;
    d = malloc(strlen(s) + 1);
    if (d)
        strcpy(d, s);
    return d;
}

void trkd_relearn_destroy(trkd_relearn_t *l)
{
    if (!l)
        return;
    if (l->running) {
        pthread_join(l->th, NULL);
        if (l->job) {
            trkd_split_free(&l->job->split);
            free(l->job->off);
            free(l->job->rss);
            free(l->job);
        }
    }
    pthread_mutex_destroy(&l->mu);
    free(l->out_path);
    free(l->base_name);
    free(l->tool);
    free(l->source);
    free(l->base_rss);
    free(l->live_rss);
    free(l->prev_rss);
    free(l->live_off);
    free(l->prev_off);
    free(l->zones);
    free(l->ring);
    free(l->tags);
    free(l);
}

trk_status_t trkd_relearn_create(const trkd_relearn_opts_t *o, const trk_site_t *base, trkd_relearn_t **out)
{
    trkd_relearn_t *l;
    trk_status_t st;
    if (!o || !base || !out || !base->rss || o->max_meas == 0 || o->holdback_every < 2 ||
        !(o->chunk_s > 0.0) || !(o->min_gain >= 0.0) || o->calib > TRKD_CALIB_LINEAR)
        return TRK_E_ARG;
    st = trk_learn_cfg_check(&o->learn);
    if (st != TRK_OK)
        return st;
    *out = NULL;
    l = calloc(1, sizeof *l);
    if (!l)
        return TRK_E_NOMEM;
    pthread_mutex_init(&l->mu, NULL);
    l->o = *o;
    l->out_path = prv_dup_or_null(o->out_path);
    l->base_name = prv_dup_or_null(o->base_name);
    l->o.out_path = l->out_path;
    l->o.base_name = l->base_name;
    l->tool = prv_dup_or_null(o->tool);
    l->source = prv_dup_or_null(o->source);
    l->o.tool = l->tool;
    l->o.source = l->source;
    l->map_len = (size_t)base->n_cells * base->n_aps;
    l->o.learn.zones = NULL;
    {
        uint32_t roomless = 0;
        trk_status_t zst = trkd_autozones(base, o->zone_m, &l->zones, &l->n_zones, &roomless);
        if (zst != TRK_OK) {
            trkd_relearn_logf(l, TRKD_LOG_ERROR,
                              "learning: cannot partition the grid into %.1f m zones (%s): set a larger "
                              "zone size or draw rooms",
                              (double)o->zone_m, trk_status_str(zst));
            trkd_relearn_destroy(l);
            return zst;
        }
        if (l->zones) {
            l->o.learn.zones = l->zones;
            l->o.learn.n_zones = l->n_zones;
            trkd_relearn_logf(l, TRKD_LOG_INFO,
                              "learning: %u cells outside any room are learned in %u automatic zones of "
                              "%.1f m (docs/learning.md, \"Automatic zones\")",
                              (unsigned)roomless, (unsigned)(l->n_zones - base->n_rooms), (double)o->zone_m);
        }
    }
    l->n_pairs = (size_t)l->n_zones * base->n_aps;
    l->base_rss = malloc((l->map_len ? l->map_len : 1) * sizeof(int16_t));
    l->live_rss = malloc((l->map_len ? l->map_len : 1) * sizeof(int16_t));
    l->prev_rss = malloc((l->map_len ? l->map_len : 1) * sizeof(int16_t));
    l->live_off = calloc(l->n_pairs ? l->n_pairs : 1, sizeof(float));
    l->prev_off = calloc(l->n_pairs ? l->n_pairs : 1, sizeof(float));
    l->ring = malloc((size_t)o->max_meas * sizeof *l->ring);
    l->tags = calloc(TRKD_RELEARN_MAX_TAGS, sizeof *l->tags);
    if ((o->out_path && !l->out_path) || (o->base_name && !l->base_name) || (o->tool && !l->tool) ||
        (o->source && !l->source) || !l->base_rss || !l->live_rss || !l->prev_rss || !l->live_off ||
        !l->prev_off || !l->ring || !l->tags) {
        trkd_relearn_destroy(l);
        return TRK_E_NOMEM;
    }
    memcpy(l->base_rss, base->rss, l->map_len * sizeof(int16_t));
    memcpy(l->live_rss, base->rss, l->map_len * sizeof(int16_t));
    l->base = *base;
    l->base.rss = l->base_rss;
    l->ref_ok =
        trk_hist_from_map(&l->base, o->learn.tracker.n_strongest, o->sensitivity_dbm, &l->ref) == TRK_OK;
    *out = l;
    return TRK_OK;
}

static tagcal_t *prv_find_tag(trkd_relearn_t *l, uint64_t id, int create)
{
    uint32_t i;
    for (i = 0; i < l->n_tags; i++)
        if (l->tags[i].id == id)
            return &l->tags[i];
    if (!create)
        return NULL;
    if (l->n_tags == TRKD_RELEARN_MAX_TAGS) {
        l->tags_dropped++;
        return NULL;
    }
    memset(&l->tags[l->n_tags], 0, sizeof l->tags[0]);
    l->tags[l->n_tags].id = id;
    return &l->tags[l->n_tags++];
}

static void prv_update_calib(trkd_relearn_t *l, tagcal_t *tc)
{
    trk_calib_t c;
    trk_status_t st;
    /* Re-fit after every further calib_min_count readings: cheap, and the log stays quiet. */
    if (l->o.calib == TRKD_CALIB_NONE || !l->ref_ok || tc->h.n < tc->last_n + l->o.calib_min_count)
        return;
    tc->last_n = tc->h.n;
    st = l->o.calib == TRKD_CALIB_LINEAR ? trk_calib_linear(&l->ref, &tc->h, l->o.calib_min_count, &c)
                                         : trk_calib_shift(&l->ref, &tc->h, l->o.calib_min_count, &c);
    if (st != TRK_OK)
        return;
    if (!tc->have || fabsf(c.b - tc->c.b) > 0.5f || fabsf(c.a - tc->c.a) > 0.02f) {
        char tag[TRKA_TAG_TEXT_MAX]; /* the canonical text (trka/tag.h) */
        (void)trka_tag_format_id(tc->id, tag, sizeof tag);
        trkd_relearn_logf(
            l, TRKD_LOG_INFO,
            "calibration tag %s: rss' = %.3f * rss %+.2f dB (%u readings, quantile fit %.2f dB)", tag,
            (double)c.a, (double)c.b, (unsigned)c.n, (double)c.resid_db);
    }
    tc->c = c;
    tc->have = 1;
}

trk_status_t trkd_relearn_add(trkd_relearn_t *l, const trk_meas_t *m)
{
    uint32_t t;
    if (!l || !m)
        return TRK_E_ARG;
    l->ring[l->head] = *m;
    l->head = (l->head + 1) % l->o.max_meas;
    if (l->n < l->o.max_meas)
        l->n++;
    for (t = 0; t < m->n_tags && t < TRK_MAX_TAGS; t++) {
        tagcal_t *tc;
        if (m->tags[t].n_aps == 0)
            continue;
        tc = prv_find_tag(l, m->tags[t].tag_id, 1);
        if (!tc)
            continue;
        (void)trk_hist_add_meas(&tc->h, &l->base, m, t, l->o.learn.tracker.n_strongest, NULL);
        prv_update_calib(l, tc);
    }
    return TRK_OK;
}

uint32_t trkd_relearn_calibrate_copy(const trkd_relearn_t *l, trk_meas_t *m)
{
    uint32_t t, n = 0;
    for (t = 0; t < m->n_tags && t < TRK_MAX_TAGS; t++) {
        uint32_t i;
        for (i = 0; i < l->n_tags; i++)
            if (l->tags[i].id == m->tags[t].tag_id && l->tags[i].have) {
                if (trk_calib_apply(&l->tags[i].c, m, t) == TRK_OK)
                    n++;
                break;
            }
    }
    return n;
}

uint32_t trkd_relearn_calibrate(const trkd_relearn_t *l, trk_meas_t *m)
{
    return (l && m) ? trkd_relearn_calibrate_copy(l, m) : 0;
}

trk_status_t trkd_relearn_tag_calib(const trkd_relearn_t *l, uint64_t tag_id, trk_calib_t *out)
{
    uint32_t i;
    if (!l || !out)
        return TRK_E_ARG;
    for (i = 0; i < l->n_tags; i++)
        if (l->tags[i].id == tag_id) {
            if (!l->tags[i].have)
                return TRK_E_EMPTY;
            *out = l->tags[i].c;
            return TRK_OK;
        }
    return TRK_E_NOTFOUND;
}

uint32_t trkd_relearn_count(const trkd_relearn_t *l)
{
    return l ? l->n : 0;
}

const int16_t *trkd_relearn_live_rss(const trkd_relearn_t *l)
{
    return l ? l->live_rss : NULL;
}

uint32_t trkd_relearn_n_zones(const trkd_relearn_t *l)
{
    return l ? l->n_zones : 0;
}

const uint16_t *trkd_relearn_zones(const trkd_relearn_t *l)
{
    return l ? l->zones : NULL;
}

const float *trkd_relearn_live_offsets(const trkd_relearn_t *l)
{
    return l ? l->live_off : NULL;
}

uint32_t trkd_relearn_generation(const trkd_relearn_t *l)
{
    return l ? l->gen : 0;
}
trk_status_t trkd_relearn_rollback(trkd_relearn_t *l)
{
    if (!l)
        return TRK_E_ARG;
    if (!l->have_prev || l->running)
        return TRK_E_STATE;
    memcpy(l->live_rss, l->prev_rss, l->map_len * sizeof(int16_t));
    memcpy(l->live_off, l->prev_off, l->n_pairs * sizeof(float));
    l->have_prev = 0;
    l->gen++;
    trkd_relearn_logf(l, TRKD_LOG_INFO, "learning: previous map restored (map %u)", (unsigned)l->gen);
    return TRK_OK;
}

trk_status_t trkd_relearn_set_map(trkd_relearn_t *l, const int16_t *base_rss, const float *off)
{
    trk_status_t st;
    if (!l || (!base_rss && !off))
        return TRK_E_ARG;
    if (l->running)
        return TRK_E_STATE;
    for (size_t i = 0; off && i < l->n_pairs; i++)
        if (!isfinite(off[i]))
            return TRK_E_ARG;
    memcpy(l->prev_rss, l->live_rss, l->map_len * sizeof(int16_t));
    memcpy(l->prev_off, l->live_off, l->n_pairs * sizeof(float));
    if (base_rss)
        memcpy(l->base_rss, base_rss, l->map_len * sizeof(int16_t));
    if (off)
        memcpy(l->live_off, off, l->n_pairs * sizeof(float));
    st = trk_learn_apply_zones(&l->base, l->zones, l->n_zones, l->live_off, l->live_rss);
    if (st != TRK_OK)
        return st;
    l->have_prev = 1;
    l->gen++;
    return TRK_OK;
}
