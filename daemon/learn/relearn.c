/* trackd's learning module (see relearn.h). */
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "relearn.h"
#include "autozones.h"
#include "split.h"
#include "trk/sitefile.h"
#include "trka/tag.h"

/* Worker thread stack [bytes]. */
#define TRKD_RELEARN_STACK (8u << 20)

typedef struct tagcal {
    uint64_t id;         /* the full tag address: two tags sharing the low half differ */
    uint32_t last_n;     /* readings at the last calibration attempt */
    int have;
    trk_calib_t c;
    trk_hist_t h;
} tagcal_t;

/* One learning job: inputs snapshotted on the caller's thread, outputs read back there. */
typedef struct job {
    trkd_split_t split;
    float *off;          /* [n_pairs] in: live offsets, out: candidate */
    int16_t *rss;        /* [map_len] candidate */
    trkd_relearn_result_t res;
    trk_calib_t calib;   /* mean calibration applied (provenance) */
} job_t;

struct trkd_relearn {
    trkd_relearn_opts_t o;
    char *out_path, *base_name, *tool, *source;
    trk_site_t base;
    size_t map_len, n_pairs;
    uint16_t *zones;     /* [n_cells] automatic zones (o.learn.zones points here), or NULL */
    uint32_t n_zones;
    int16_t *base_rss, *live_rss, *prev_rss;
    float *live_off, *prev_off;
    int have_prev;
    uint32_t gen;
    trk_meas_t *ring;
    uint32_t head, n;
    tagcal_t *tags;
    uint32_t n_tags, tags_dropped;
    trk_hist_t ref;
    int ref_ok;
    /* worker */
    pthread_t th;
    int running;
    pthread_mutex_t mu;
    int done;
    job_t *job;
};

static void logf_(const trkd_relearn_t *l, int level, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

static void logf_(const trkd_relearn_t *l, int level, const char *fmt, ...)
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
    o->max_meas = 36000;
    o->chunk_s = 120.0;
    o->holdback_every = 5;
    o->min_gain = 0.02;
    o->min_train_meas = 300;
    o->calib = TRKD_CALIB_SHIFT;
    o->sensitivity_dbm = -97.0f;
    o->calib_min_count = 200;
    o->zone_m = TRK_LEARN_DEFAULT_ZONE_M;
}

static char *dup_or_null(const char *s)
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

trk_status_t trkd_relearn_create(const trkd_relearn_opts_t *o, const trk_site_t *base,
                                 trkd_relearn_t **out)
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
    l->out_path = dup_or_null(o->out_path);
    l->base_name = dup_or_null(o->base_name);
    l->o.out_path = l->out_path;
    l->o.base_name = l->base_name;
    l->tool = dup_or_null(o->tool);
    l->source = dup_or_null(o->source);
    l->o.tool = l->tool;
    l->o.source = l->source;
    l->map_len = (size_t)base->n_cells * base->n_aps;
    l->o.learn.zones = NULL;
    {
        uint32_t roomless = 0;
        trk_status_t zst = trkd_autozones(base, o->zone_m, &l->zones, &l->n_zones, &roomless);
        if (zst != TRK_OK) {
            logf_(l, 0, "learning: cannot partition the grid into %.1f m zones (%s): set a larger "
                  "zone size or draw rooms", (double)o->zone_m, trk_status_str(zst));
            trkd_relearn_destroy(l);
            return zst;
        }
        if (l->zones) {
            l->o.learn.zones = l->zones;
            l->o.learn.n_zones = l->n_zones;
            logf_(l, 2, "learning: %u cells outside any room are learned in %u automatic zones of "
                  "%.1f m (docs/learning.md, \"Automatic zones\")", (unsigned)roomless,
                  (unsigned)(l->n_zones - base->n_rooms), (double)o->zone_m);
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
    if ((o->out_path && !l->out_path) || (o->base_name && !l->base_name) ||
        (o->tool && !l->tool) || (o->source && !l->source) || !l->base_rss ||
        !l->live_rss || !l->prev_rss || !l->live_off || !l->prev_off || !l->ring || !l->tags) {
        trkd_relearn_destroy(l);
        return TRK_E_NOMEM;
    }
    memcpy(l->base_rss, base->rss, l->map_len * sizeof(int16_t));
    memcpy(l->live_rss, base->rss, l->map_len * sizeof(int16_t));
    l->base = *base;
    l->base.rss = l->base_rss;
    l->ref_ok = trk_hist_from_map(&l->base, o->learn.tracker.n_strongest, o->sensitivity_dbm,
                                  &l->ref) == TRK_OK;
    *out = l;
    return TRK_OK;
}

static tagcal_t *find_tag(trkd_relearn_t *l, uint64_t id, int create)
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

static void update_calib(trkd_relearn_t *l, tagcal_t *tc)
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
        logf_(l, 2, "calibration tag %s: rss' = %.3f * rss %+.2f dB (%u readings, quantile fit %.2f dB)",
              tag, (double)c.a, (double)c.b, (unsigned)c.n, (double)c.resid_db);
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
        tc = find_tag(l, m->tags[t].tag_id, 1);
        if (!tc)
            continue;
        (void)trk_hist_add_meas(&tc->h, &l->base, m, t, l->o.learn.tracker.n_strongest, NULL);
        update_calib(l, tc);
    }
    return TRK_OK;
}

static uint32_t calibrate(const trkd_relearn_t *l, trk_meas_t *m)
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
    return (l && m) ? calibrate(l, m) : 0;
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

/* Snapshot of the ring (calibrated copies) split into training and held-back walks. */
static trk_status_t snapshot(const trkd_relearn_t *l, job_t *j)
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
    st = trkd_split_build(src, l->n, l->o.chunk_s, (double)l->o.learn.tracker.restart_gap_s > 0
                          ? (double)l->o.learn.tracker.restart_gap_s : 1e30,
                          l->o.holdback_every, &j->split);
    free(src);
    if (st != TRK_OK)
        return st;
    for (i = 0; i < j->split.n_train; i++)
        (void)calibrate(l, &j->split.train[i]);
    for (i = 0; i < j->split.n_valid; i++)
        (void)calibrate(l, &j->split.valid[i]);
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

static job_t *job_new(const trkd_relearn_t *l)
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

static void job_free(job_t *j)
{
    if (!j)
        return;
    trkd_split_free(&j->split);
    free(j->off);
    free(j->rss);
    free(j);
}

/* Held-back scores of the live map and of j->rss. Reads l->base and l->live_rss only. */
static trk_status_t validate(const trkd_relearn_t *l, job_t *j, void *ws, size_t ws_len)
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

static void *alloc_ws(const trkd_relearn_t *l, size_t *len)
{
    if (trk_learn_ws_size(&l->base, &l->o.learn, len) != TRK_OK)
        return NULL;
    return malloc(*len ? *len : 8);
}

/* The heavy part: learning and validation (worker thread or caller). */
static void compute(const trkd_relearn_t *l, job_t *j)
{
    size_t ws_len = 0;
    void *ws;
    trk_status_t st;
    if (j->split.n_train < l->o.min_train_meas || j->split.n_valid == 0) {
        j->res.status = TRK_E_EMPTY;
        return;
    }
    ws = alloc_ws(l, &ws_len);
    if (!ws) {
        j->res.status = TRK_E_NOMEM;
        return;
    }
    st = trk_learn_run(&l->base, &l->o.learn, j->split.wt, j->split.n_wt, ws, ws_len, j->off,
                       j->rss, &j->res.learn);
    if (st == TRK_OK)
        st = validate(l, j, ws, ws_len);
    free(ws);
    j->res.status = st;
}

static trk_status_t write_site(trkd_relearn_t *l, const job_t *j)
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
static void offset_stats(const float *off, size_t n, double *mean, double *max)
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
static int offset_guard(const trkd_relearn_t *l, trkd_relearn_result_t *r)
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
    logf_(l, 2, "learning: candidate rejected by the offset guard, %s |offset| %.2f dB > %.2f dB "
          "(held-back score %.2f -> %.2f dB^2)", what, v, lim, r->score_live, r->score_cand);
    return 1;
}

/* Caller's thread: switch if the candidate is better. */
static void decide(trkd_relearn_t *l, job_t *j)
{
    trkd_relearn_result_t *r = &j->res;
    if (r->status != TRK_OK) {
        logf_(l, r->status == TRK_E_EMPTY ? 3 : 1, "learning: nothing learned (%s; %u training, %u held-back measurements)",
              trk_status_str(r->status), (unsigned)r->n_train, (unsigned)r->n_valid);
        return;
    }
    if (r->learn.iterations > 0 && r->learn.n_learned == 0) {
        /* A learning run (not trkd_relearn_consider()) that learned nothing: say why and what would help, rather than a score comparison of two equal maps. */
        logf_(l, 2, "learning: nothing learned: no (zone, AP) pair got %u readings (%u positions, "
              "%llu readings matched, %u zones%s); more walking in the building, a lower min_samples "
              "or larger zones would help", (unsigned)l->o.learn.min_samples,
              (unsigned)r->learn.n_positions, (unsigned long long)r->learn.n_readings,
              (unsigned)l->n_zones, l->n_zones == 0 ? ": the site has no rooms and automatic zones are "
              "off" : "");
        return;
    }
    offset_stats(j->off, l->n_pairs, &r->mean_abs_off_db, &r->max_abs_off_db);
    if (!l->o.force && !(r->score_cand < r->score_live * (1.0 - l->o.min_gain))) {
        logf_(l, 2, "learning: candidate rejected, held-back score %.2f dB^2 vs live %.2f dB^2 (%u iterations)",
              r->score_cand, r->score_live, (unsigned)r->learn.iterations);
        return;
    }
    if (!l->o.force && offset_guard(l, r))
        return;
    if (l->out_path) {
        trk_status_t st = write_site(l, j);
        if (st != TRK_OK) {
            r->status = st;
            logf_(l, 1, "learning: cannot write %s (%s); live map kept", l->out_path,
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
    logf_(l, 2, "learning: map %u live, held-back score %.2f -> %.2f dB^2, %u (zone, AP) offsets from %u measurements, %u iterations%s%s",
          (unsigned)l->gen, r->score_live, r->score_cand, (unsigned)r->learn.n_learned,
          (unsigned)r->n_train, (unsigned)r->learn.iterations,
          r->written ? ", written to " : "", r->written ? l->out_path : "");
}

/* A job with the live offsets and a snapshot of the data. */
static trk_status_t prepare(const trkd_relearn_t *l, job_t **out)
{
    job_t *j = job_new(l);
    trk_status_t st;
    *out = NULL;
    if (!j)
        return TRK_E_NOMEM;
    st = snapshot(l, j);
    if (st != TRK_OK) {
        job_free(j);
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
    st = prepare(l, &j);
    if (st != TRK_OK)
        return st;
    compute(l, j);
    decide(l, j);
    *res = j->res;
    job_free(j);
    return TRK_OK;
}

trk_status_t trkd_relearn_consider(trkd_relearn_t *l, const int16_t *cand_rss,
                                   const float *cand_off, trkd_relearn_result_t *res)
{
    job_t *j;
    size_t ws_len = 0;
    void *ws;
    trk_status_t st;
    if (!l || !cand_rss || !res)
        return TRK_E_ARG;
    if (l->running)
        return TRK_E_STATE;
    st = prepare(l, &j);
    if (st != TRK_OK)
        return st;
    memcpy(j->rss, cand_rss, l->map_len * sizeof(int16_t));
    if (cand_off)
        memcpy(j->off, cand_off, l->n_pairs * sizeof(float));
    ws = alloc_ws(l, &ws_len);
    if (!ws) {
        job_free(j);
        return TRK_E_NOMEM;
    }
    j->res.status = j->split.n_valid ? validate(l, j, ws, ws_len) : TRK_E_EMPTY;
    free(ws);
    decide(l, j);
    *res = j->res;
    job_free(j);
    return TRK_OK;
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
    logf_(l, 2, "learning: previous map restored (map %u)", (unsigned)l->gen);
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

static void *worker(void *arg)
{
    trkd_relearn_t *l = arg;
    compute(l, l->job);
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
    st = prepare(l, &j);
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
            rc = pthread_create(&l->th, &at, worker, l);
            pthread_attr_destroy(&at);
        }
        if (rc != 0) {
            l->job = NULL;
            job_free(j);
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
    decide(l, l->job);
    if (res)
        *res = l->job->res;
    job_free(l->job);
    l->job = NULL;
    return 1;
}
