/* Tracking glue, the learning part: the learner's start (resuming a learned map), its timer
 * and the switches it makes (see track.h, docs/learning.md "In trackd"). */
#include "track.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "log.h"
#include "autozones.h"
#include "relearn.h"
#include "resume.h"
#include "tagcal.h"
#include "errbuf.h"

static void prv_learn_log(void *user, trkd_log_level_t level, const char *msg)
{
    (void)user;
    trkd_log(level, "%s", msg);
}

/* The CRC field of the loaded site file's header, as the learned file's provenance names its
 * base (bytes 12..15, as track-learn records it); a site compiled from JSON at start has no
 * file: 0. */
static uint32_t prv_base_crc(const trkd_track_t *tr)
{
    const unsigned char *b = tr->site_buf;
    if (tr->site_len < 16)
        return 0;
    return (uint32_t)b[12] | (uint32_t)b[13] << 8 | (uint32_t)b[14] << 16 | (uint32_t)b[15] << 24;
}

/* --check-config: a learned map that a start would resume must be sound. One learned from
 * another base (the site was edited since) is only reported: the start ignores it and the
 * next switch replaces it, so it must not block a reload. */
static trk_status_t prv_check_learned(const trkd_track_t *tr, const trkd_learn_cfg_t *lc, uint32_t crc,
                                      char *err, size_t errlen)
{
    uint16_t *zones = NULL;
    uint32_t n_zones = 0, roomless = 0;
    trk_status_t st = trkd_autozones(tr->site, (float)lc->zone_m, &zones, &n_zones, &roomless);
    if (st != TRK_OK) {
        snprintf(err, errlen, "learning: cannot partition the grid into %.1f m zones: %s", lc->zone_m,
                 trk_status_str(st));
        return st;
    }
    st = trkd_learned_read(tr->site, crc, zones, n_zones, lc->output, NULL, NULL, err, errlen);
    free(zones);
    if (st == TRK_E_STATE)
        trkd_log(TRKD_LOG_WARN, "learning: %s; a start begins from the site's map", err);
    if (st == TRK_E_NOTFOUND || st == TRK_E_STATE) {
        err[0] = '\0';
        return TRK_OK;
    }
    return st;
}

/* Start from the map an earlier run learned (learning.resume), if it was learned from this
 * site; anything else is logged and the learner starts from the site's map. */
static void prv_resume(trkd_track_t *tr, const trkd_learn_cfg_t *lc)
{
    size_t n_pairs = (size_t)trkd_relearn_n_zones(tr->learn) * tr->site->n_aps, n_set = 0;
    float *off = calloc(n_pairs ? n_pairs : 1, sizeof *off);
    double sum = 0.0;
    trk_learn_prov_t p;
    char err[TRKD_ERR_MAX];
    trk_status_t st;

    if (!off) {
        trkd_log(TRKD_LOG_ERROR, "learning: out of memory reading %s; starting from the site's map",
                 lc->output);
        return;
    }
    st = trkd_learned_read(tr->site, prv_base_crc(tr), trkd_relearn_zones(tr->learn),
                           trkd_relearn_n_zones(tr->learn), lc->output, off, &p, err, sizeof err);
    if (st == TRK_OK)
        st = trkd_relearn_set_map(tr->learn, NULL, off);
    if (st == TRK_OK) {
        for (size_t i = 0; i < n_pairs; i++)
            if (off[i] != 0.0f) {
                sum += fabs(off[i]);
                n_set++;
            }
        tr->store.site.rss = trkd_relearn_live_rss(tr->learn);
        trkd_log(TRKD_LOG_INFO,
                 "learning: resumed the learned map %s (%s, %llu readings, held-back score "
                 "%.2f -> %.2f dB^2): %zu (zone, AP) offsets, mean |offset| %.2f dB",
                 lc->output, p.tool, (unsigned long long)p.n_readings, (double)p.mse_before_db2,
                 (double)p.mse_after_db2, n_set, n_set ? sum / (double)n_set : 0.0);
    } else if (st == TRK_E_NOTFOUND) {
        trkd_log(TRKD_LOG_INFO, "learning: %s; starting from the site's map", err);
    } else {
        trkd_log(st == TRK_E_STATE ? TRKD_LOG_WARN : TRKD_LOG_ERROR,
                 "learning: %s; starting from the site's map", err);
    }
    free(off);
}

trk_status_t trkd_track_learn_init(trkd_track_t *tr, const trkd_learn_cfg_t *lc, int create, char *err,
                                   size_t errlen)
{
    trkd_relearn_opts_t o;
    char guard[96];
    trk_status_t st;

    if (!lc->enable || !tr->site)
        return TRK_OK;
    trkd_relearn_opts_default(&o);
    o.learn.tracker = tr->cfg;
    o.learn.max_iter = lc->iterations;
    o.max_meas = lc->max_meas;
    o.min_train_meas = lc->min_meas;
    o.chunk_s = lc->chunk_s;
    o.holdback_every = lc->holdback_every;
    o.min_gain = lc->min_gain;
    o.max_mean_offset_db = (float)lc->max_mean_offset_db;
    o.max_abs_offset_db = (float)lc->max_offset_db;
    o.zone_m = (float)lc->zone_m;
    /* With the joint calibration the learner gets corrected readings: calibrating them
     * again would count the offset twice. */
    o.calib = tr->calib_joint ? TRKD_CALIB_NONE : (trkd_calib_method_t)lc->calib;
    o.out_path = lc->output;
    o.base_name = tr->site_name;
    o.base_crc = prv_base_crc(tr);
    o.log = prv_learn_log;
    if (!create) {
        st = trk_learn_cfg_check(&o.learn);
        if (st != TRK_OK) {
            snprintf(err, errlen, "learning: the tracker settings cannot be used for learning: %s",
                     trk_status_str(st));
            return st;
        }
        return lc->resume ? prv_check_learned(tr, lc, o.base_crc, err, errlen) : TRK_OK;
    }
    tr->cal = malloc(sizeof *tr->cal);
    if (!tr->cal) {
        snprintf(err, errlen, "learning: out of memory");
        return TRK_E_NOMEM;
    }
    st = trkd_relearn_create(&o, tr->site, &tr->learn);
    if (st != TRK_OK) {
        snprintf(err, errlen, "learning: cannot start: %s", trk_status_str(st));
        return st;
    }
    /* From here on the trackers read the learner's live table; a switch rewrites it
     * between two updates (trkd_track_learn_tick()), never during one. */
    tr->store.site.rss = trkd_relearn_live_rss(tr->learn);
    if (lc->resume)
        prv_resume(tr, lc);
    tr->learn_every_us = (int64_t)llround(lc->every_s * 1e6);
    tr->learn_next_us = 0;
    tr->learn_blocking = lc->blocking;
    guard[0] = '\0';
    if (lc->max_offset_db > 0)
        snprintf(guard, sizeof guard, " and |offset| <= %.1f dB", lc->max_offset_db);
    if (lc->max_mean_offset_db > 0)
        snprintf(guard + strlen(guard), sizeof guard - strlen(guard), " and mean |offset| <= %.1f dB",
                 lc->max_mean_offset_db);
    trkd_log(TRKD_LOG_INFO,
             "learning: every %.0f s (%s), %u..%u measurements, every %u-th %.0f s chunk "
             "held back, switch on %.1f %% gain%s, calibration %s, learned site %s",
             lc->every_s, lc->blocking ? "blocking" : "worker thread", lc->min_meas, lc->max_meas,
             lc->holdback_every, lc->chunk_s, lc->min_gain * 100.0, guard,
             tr->calib_joint  ? "joint (calibration:)"
             : lc->calib == 0 ? "none"
             : lc->calib == 1 ? "shift"
                              : "linear",
             lc->output);
    return TRK_OK;
}

static void prv_learn_result(trkd_track_t *tr, const trkd_relearn_result_t *r)
{
    tr->relearns++;
    if (!r->switched)
        return;
    /* Single-threaded: no tracker is inside trk_tracker_update() now. The learner rewrote
     * its live table in place, and the previous map is kept in its own table, so the
     * pointer is only refreshed in case the module ever moves it. */
    tr->store.site.rss = trkd_relearn_live_rss(tr->learn);
    tr->switches++;
    trkd_log(TRKD_LOG_INFO,
             "learning: trackers switched to map %u (held-back score %.2f -> %.2f dB^2, "
             "%u live trackers)",
             (unsigned)trkd_relearn_generation(tr->learn), r->score_live, r->score_cand, tr->live);
}

/* Only while no worker runs: the worker reads the learner's base. */
static void prv_rebase(trkd_track_t *tr)
{
    trk_status_t st = trkd_relearn_set_map(tr->learn, tr->nodes.rss, NULL);
    tr->learn_rebase = 0;
    if (st != TRK_OK) {
        trkd_log(TRKD_LOG_WARN, "learning: cannot take the node-to-node correction as the base: %s",
                 trk_status_str(st));
        return;
    }
    tr->store.site.rss = trkd_relearn_live_rss(tr->learn);
    trkd_log(TRKD_LOG_INFO,
             "learning: the node-to-node correction is the learner's base now (map %u: "
             "corrected base + learned offsets)",
             (unsigned)trkd_relearn_generation(tr->learn));
}

void trkd_track_learn_tick(trkd_track_t *tr, int64_t now_us)
{
    trkd_relearn_result_t r;
    trk_status_t st;

    trkd_tagcal_tick(tr->tagcal, now_us, 0);
    /* With a learner the node-to-node correction becomes its base (the live map is that
     * base plus the learned offsets); meanwhile the trackers stay on the learner's map. */
    if (trkd_nodecal_tick(&tr->nodes, &tr->store.site, now_us, tr->learn == NULL) && tr->learn)
        tr->learn_rebase = 1;
    if (!tr->learn)
        return;
    if (tr->learn_running) {
        if (trkd_relearn_poll(tr->learn, &r) != 1)
            return;
        tr->learn_running = 0;
        prv_learn_result(tr, &r);
    }
    if (tr->learn_rebase)
        prv_rebase(tr);
    /* The period starts at the first tick with a clock (a virtual clock starts at 0). */
    if (tr->learn_next_us == 0) {
        if (now_us > 0)
            tr->learn_next_us = now_us + tr->learn_every_us;
        return;
    }
    if (now_us < tr->learn_next_us)
        return;
    /* A clock that jumped far ahead does not run the missed re-learns one by one. */
    while (tr->learn_next_us <= now_us)
        tr->learn_next_us += tr->learn_every_us;
    trkd_log(TRKD_LOG_DEBUG, "learning: re-learning from %u measurements",
             (unsigned)trkd_relearn_count(tr->learn));
    if (tr->learn_blocking) {
        memset(&r, 0, sizeof r);
        st = trkd_relearn_now(tr->learn, &r);
        if (st == TRK_OK)
            prv_learn_result(tr, &r);
        else
            trkd_log(TRKD_LOG_WARN, "learning: %s", trk_status_str(st));
        return;
    }
    st = trkd_relearn_start(tr->learn);
    if (st == TRK_OK)
        tr->learn_running = 1;
    else
        trkd_log(TRKD_LOG_WARN, "learning: cannot start the worker: %s", trk_status_str(st));
}

void trkd_track_learn_finish(trkd_track_t *tr)
{
    trkd_relearn_result_t r;
    const struct timespec ts = {0, 10 * 1000 * 1000};

    if (!tr->learn || !tr->learn_running)
        return;
    trkd_log(TRKD_LOG_INFO, "learning: waiting for the running re-learn");
    while (trkd_relearn_poll(tr->learn, &r) != 1)
        (void)nanosleep(&ts, NULL);
    tr->learn_running = 0;
    prv_learn_result(tr, &r);
}

int trkd_track_learn_busy(const trkd_track_t *tr)
{
    return tr->learn_running;
}
