/* trackd's learning module: learning jobs on a snapshot, held-back validation, the offset
 * guards, the switch and the crash-safe write, the worker thread (see relearn.h). */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "relearn_int.h"
#include "trk/sitefile.h"

/* Snapshot of the ring (calibrated copies) split into training and held-back walks. */
static trk_status_t prv_snapshot(const trkd_relearn_t *l, job_t *j)
{
    const trk_meas_t **src;
    uint32_t i, k, first = (l->head + l->o.max_meas - l->n) % l->o.max_meas;
    double sa = 0.0, sb = 0.0;
    uint32_t nc = 0;
    trk_status_t st;
    src = malloc((size_t)(l->n ? l->n : 1) * sizeof *src);
    if (!src)
        return TRK_E_NOMEM;
    for (i = 0; i < l->n; i++)
        src[i] = &l->ring[(first + i) % l->o.max_meas];
    st = trkd_split_build(
        src, l->n, l->o.chunk_s,
        (double)l->o.learn.tracker.restart_gap_s > 0 ? (double)l->o.learn.tracker.restart_gap_s : 1e30,
        l->o.holdback_every, &j->split);
    free(src);
    if (st != TRK_OK)
        return st;
    for (i = 0; i < j->split.n_train; i++)
        (void)trkd_relearn_calibrate_copy(l, &j->split.train[i]);
    for (i = 0; i < j->split.n_valid; i++)
        (void)trkd_relearn_calibrate_copy(l, &j->split.valid[i]);
    for (k = 0; k < l->n_tags; k++)
        if (l->tags[k].have) {
            sa += l->tags[k].c.a;
            sb += l->tags[k].c.b;
            nc++;
        }
    j->calib.a = nc ? (float)(sa / nc) : 1.0f;
    j->calib.b = nc ? (float)(sb / nc) : 0.0f;
    j->res.n_train = j->split.n_train;
    j->res.n_valid = j->split.n_valid;
    return TRK_OK;
}

static job_t *prv_job_new(const trkd_relearn_t *l)
{
    job_t *j = calloc(1, sizeof *j);
    if (!j)
        return NULL;
    j->off = malloc((l->n_pairs ? l->n_pairs : 1) * sizeof(float));
    j->rss = malloc((l->map_len ? l->map_len : 1) * sizeof(int16_t));
    if (!j->off || !j->rss) {
        free(j->off);
        free(j->rss);
        free(j);
        return NULL;
    }
    memcpy(j->off, l->live_off, l->n_pairs * sizeof(float));
    return j;
}

static void prv_job_free(job_t *j)
{
    if (!j)
        return;
    trkd_split_free(&j->split);
    free(j->off);
    free(j->rss);
    free(j);
}

/* Held-back scores of the live map and of j->rss. Reads l->base and l->live_rss only. */
static trk_status_t prv_validate(const trkd_relearn_t *l, job_t *j, void *ws, size_t ws_len)
{
    trk_site_t live = l->base, cand = l->base;
    trk_learn_stats_t a, b;
    trk_status_t st;
    live.rss = l->live_rss;
    cand.rss = j->rss;
    st = trk_learn_score(&live, &l->o.learn, j->split.wv, j->split.n_wv, ws, ws_len, &a);
    if (st == TRK_OK)
        st = trk_learn_score(&cand, &l->o.learn, j->split.wv, j->split.n_wv, ws, ws_len, &b);
    if (st != TRK_OK)
        return st;
    j->res.score_live = a.mse_db2;
    j->res.score_cand = b.mse_db2;
    return TRK_OK;
}

static void *prv_alloc_ws(const trkd_relearn_t *l, size_t *len)
{
    if (trk_learn_ws_size(&l->base, &l->o.learn, len) != TRK_OK)
        return NULL;
    return malloc(*len ? *len : 8);
}

/* The heavy part: learning and validation (worker thread or caller). */
static void prv_compute(const trkd_relearn_t *l, job_t *j)
{
    size_t ws_len = 0;
    void *ws;
    trk_status_t st;
    if (j->split.n_train < l->o.min_train_meas || j->split.n_valid == 0) {
        j->res.status = TRK_E_EMPTY;
        return;
    }
    ws = prv_alloc_ws(l, &ws_len);
    if (!ws) {
        j->res.status = TRK_E_NOMEM;
        return;
    }
    st = trk_learn_run(&l->base, &l->o.learn, j->split.wt, j->split.n_wt, ws, ws_len, j->off, j->rss,
                       &j->res.learn);
    if (st == TRK_OK)
        st = prv_validate(l, j, ws, ws_len);
    free(ws);
    j->res.status = st;
}

static trk_status_t prv_write_site(trkd_relearn_t *l, const job_t *j)
{
    trk_site_t s = l->base;
    trk_learn_prov_t p;
    size_t need = 0, wr = 0;
    void *buf;
    trk_status_t st;
    s.rss = j->rss;
    memset(&p, 0, sizeof p);
    p.base_crc = l->o.base_crc;
    p.iterations = j->res.learn.iterations;
    p.converged = j->res.learn.converged;
    p.n_walks = j->split.n_wt;
    p.n_positions = j->res.learn.n_positions;
    p.n_learned = j->res.learn.n_learned;
    p.n_readings = j->res.learn.n_readings;
    p.created_unix_s = (int64_t)time(NULL);
    p.calib_a = j->calib.a;
    p.calib_b = j->calib.b;
    p.mse_before_db2 = (float)j->res.score_live;
    p.mse_after_db2 = (float)j->res.score_cand;
    snprintf(p.tool, sizeof p.tool, "%s", l->tool ? l->tool : "trackd");
    snprintf(p.base, sizeof p.base, "%s", l->base_name ? l->base_name : "");
    if (l->source)
        snprintf(p.source, sizeof p.source, "%s", l->source);
    else
        snprintf(p.source, sizeof p.source, "trackd: %u measurements collected, %u held back",
                 (unsigned)(j->split.n_train + j->split.n_valid), (unsigned)j->split.n_valid);
    st = trk_learn_sitefile_size(&s, 1, &need);
    if (st != TRK_OK)
        return st;
    buf = malloc(need);
    if (!buf)
        return TRK_E_NOMEM;
    st = trk_learn_sitefile_write(&s, &p, j->off, buf, need, &wr);
    if (st == TRK_OK)
        st = trkd_write_file_atomic(l->out_path, buf, wr);
    free(buf);
    return st;
}

/* Mean and largest magnitude of the pairs that carry an offset (unlearned pairs are 0). */
static void prv_offset_stats(const float *off, size_t n, double *mean, double *max)
{
    double sum = 0.0;
    size_t i, c = 0;
    *max = 0.0;
    for (i = 0; i < n; i++)
        if (off[i] != 0.0f) {
            double a = fabs((double)off[i]);
            sum += a;
            c++;
            if (a > *max)
                *max = a;
        }
    *mean = c ? sum / (double)c : 0.0;
}

/* The offset guards (docs/learning.md "A stricter guard"). @return 1 if one rejects (logged). */
static int prv_offset_guard(const trkd_relearn_t *l, trkd_relearn_result_t *r)
{
    const char *what = NULL;
    double v = 0.0, lim = 0.0;
    if (l->o.max_mean_offset_db > 0.0f && r->mean_abs_off_db > (double)l->o.max_mean_offset_db) {
        what = "mean";
        v = r->mean_abs_off_db;
        lim = l->o.max_mean_offset_db;
    } else if (l->o.max_abs_offset_db > 0.0f && r->max_abs_off_db > (double)l->o.max_abs_offset_db) {
        what = "largest";
        v = r->max_abs_off_db;
        lim = l->o.max_abs_offset_db;
    }
    if (!what)
        return 0;
    r->guard_rejected = 1;
    trkd_relearn_logf(l, TRKD_LOG_INFO,
                      "learning: candidate rejected by the offset guard, %s |offset| %.2f dB > %.2f dB "
                      "(held-back score %.2f -> %.2f dB^2)",
                      what, v, lim, r->score_live, r->score_cand);
    return 1;
}

/* Caller's thread: switch if the candidate is better. */
static void prv_decide(trkd_relearn_t *l, job_t *j)
{
    trkd_relearn_result_t *r = &j->res;
    if (r->status != TRK_OK) {
        trkd_relearn_logf(l, r->status == TRK_E_EMPTY ? TRKD_LOG_DEBUG : TRKD_LOG_WARN,
                          "learning: nothing learned (%s; %u training, %u held-back measurements)",
                          trk_status_str(r->status), (unsigned)r->n_train, (unsigned)r->n_valid);
        return;
    }
    if (r->learn.iterations > 0 && r->learn.n_learned == 0) {
        /* A learning run (not trkd_relearn_consider()) that learned nothing: say why and what would help, rather than a score comparison of two equal maps. */
        trkd_relearn_logf(
            l, TRKD_LOG_INFO,
            "learning: nothing learned: no (zone, AP) pair got %u readings (%u positions, "
            "%llu readings matched, %u zones%s); more walking in the building, a lower min_samples "
            "or larger zones would help",
            (unsigned)l->o.learn.min_samples, (unsigned)r->learn.n_positions,
            (unsigned long long)r->learn.n_readings, (unsigned)l->n_zones,
            l->n_zones == 0 ? ": the site has no rooms and automatic zones are "
                              "off"
                            : "");
        return;
    }
    prv_offset_stats(j->off, l->n_pairs, &r->mean_abs_off_db, &r->max_abs_off_db);
    if (!l->o.force && !(r->score_cand < r->score_live * (1.0 - l->o.min_gain))) {
        trkd_relearn_logf(
            l, TRKD_LOG_INFO,
            "learning: candidate rejected, held-back score %.2f dB^2 vs live %.2f dB^2 (%u iterations)",
            r->score_cand, r->score_live, (unsigned)r->learn.iterations);
        return;
    }
    if (!l->o.force && prv_offset_guard(l, r))
        return;
    if (l->out_path) {
        trk_status_t st = prv_write_site(l, j);
        if (st != TRK_OK) {
            r->status = st;
            trkd_relearn_logf(l, TRKD_LOG_WARN, "learning: cannot write %s (%s); live map kept", l->out_path,
                              trk_status_str(st));
            return;
        }
        r->written = 1;
    }
    memcpy(l->prev_rss, l->live_rss, l->map_len * sizeof(int16_t));
    memcpy(l->prev_off, l->live_off, l->n_pairs * sizeof(float));
    memcpy(l->live_rss, j->rss, l->map_len * sizeof(int16_t));
    memcpy(l->live_off, j->off, l->n_pairs * sizeof(float));
    l->have_prev = 1;
    l->gen++;
    r->switched = 1;
    trkd_relearn_logf(l, TRKD_LOG_INFO,
                      "learning: map %u live, held-back score %.2f -> %.2f dB^2, %u (zone, AP) offsets from "
                      "%u measurements, %u iterations%s%s",
                      (unsigned)l->gen, r->score_live, r->score_cand, (unsigned)r->learn.n_learned,
                      (unsigned)r->n_train, (unsigned)r->learn.iterations, r->written ? ", written to " : "",
                      r->written ? l->out_path : "");
}

/* A job with the live offsets and a snapshot of the data. */
static trk_status_t prv_prepare(const trkd_relearn_t *l, job_t **out)
{
    job_t *j = prv_job_new(l);
    trk_status_t st;
    *out = NULL;
    if (!j)
        return TRK_E_NOMEM;
    st = prv_snapshot(l, j);
    if (st != TRK_OK) {
        prv_job_free(j);
        return st;
    }
    *out = j;
    return TRK_OK;
}

trk_status_t trkd_relearn_now(trkd_relearn_t *l, trkd_relearn_result_t *res)
{
    job_t *j;
    trk_status_t st;
    if (!l || !res)
        return TRK_E_ARG;
    if (l->running)
        return TRK_E_STATE;
    st = prv_prepare(l, &j);
    if (st != TRK_OK)
        return st;
    prv_compute(l, j);
    prv_decide(l, j);
    *res = j->res;
    prv_job_free(j);
    return TRK_OK;
}

trk_status_t trkd_relearn_consider(trkd_relearn_t *l, const int16_t *cand_rss, const float *cand_off,
                                   trkd_relearn_result_t *res)
{
    job_t *j;
    size_t ws_len = 0;
    void *ws;
    trk_status_t st;
    if (!l || !cand_rss || !res)
        return TRK_E_ARG;
    if (l->running)
        return TRK_E_STATE;
    st = prv_prepare(l, &j);
    if (st != TRK_OK)
        return st;
    memcpy(j->rss, cand_rss, l->map_len * sizeof(int16_t));
    if (cand_off)
        memcpy(j->off, cand_off, l->n_pairs * sizeof(float));
    ws = prv_alloc_ws(l, &ws_len);
    if (!ws) {
        prv_job_free(j);
        return TRK_E_NOMEM;
    }
    j->res.status = j->split.n_valid ? prv_validate(l, j, ws, ws_len) : TRK_E_EMPTY;
    free(ws);
    prv_decide(l, j);
    *res = j->res;
    prv_job_free(j);
    return TRK_OK;
}

static void *prv_worker(void *arg)
{
    trkd_relearn_t *l = arg;
    prv_compute(l, l->job);
    pthread_mutex_lock(&l->mu);
    l->done = 1;
    pthread_mutex_unlock(&l->mu);
    return NULL;
}

trk_status_t trkd_relearn_start(trkd_relearn_t *l)
{
    job_t *j;
    trk_status_t st;
    if (!l)
        return TRK_E_ARG;
    if (l->running)
        return TRK_E_STATE;
    st = prv_prepare(l, &j);
    if (st != TRK_OK)
        return st;
    l->job = j;
    l->done = 0;
    {
        /* An explicit stack: the default differs between libcs and emulators, and the
         * tracker keeps its per-update state on the stack. */
        pthread_attr_t at;
        int rc = pthread_attr_init(&at);
        if (rc == 0) {
            (void)pthread_attr_setstacksize(&at, TRKD_RELEARN_STACK);
            rc = pthread_create(&l->th, &at, prv_worker, l);
            pthread_attr_destroy(&at);
        }
        if (rc != 0) {
            l->job = NULL;
            prv_job_free(j);
            return TRK_E_IO;
        }
    }
    l->running = 1;
    return TRK_OK;
}

int trkd_relearn_poll(trkd_relearn_t *l, trkd_relearn_result_t *res)
{
    int done;
    if (!l || !l->running)
        return 0;
    pthread_mutex_lock(&l->mu);
    done = l->done;
    pthread_mutex_unlock(&l->mu);
    if (!done)
        return 0;
    pthread_join(l->th, NULL);
    l->running = 0;
    prv_decide(l, l->job);
    if (res)
        *res = l->job->res;
    prv_job_free(l->job);
    l->job = NULL;
    return 1;
}
