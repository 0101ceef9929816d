/* bench_tracker: microseconds per update, bytes per tracker and accuracy for MP 10/100/1000 on
 * compiled site files (the example office at 0.2/0.5/1/2 m, made by scripts/bench.sh with
 * track-site), or, without --site, on a synthetic office of the same size built here.
 *
 *   bench_tracker [--site FILE]... [--csv FILE] [--default-only] [--count] [--mp N] [--heard N] [--repeat R] [--laps N]
 *
 * Times are the fastest of R replays of the same track per update (default 3), which keeps
 * other processes' preemptions out of the numbers on a shared machine.
 *
 * Measurements come from the site's own radio model at the true (continuous) position
 * (trk_site_model_rss), so every grid sees the same signals. --default-only runs only MP 100
 * on the 1 m site (what scripts/bench.sh runs under callgrind); --count runs every selected
 * configuration once, untimed and without the baseline (for callgrind on the other sizes);
 * --mp N runs MP N alone, any value. Prints numbers only. */
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "trk/tracker.h"
#include "trk/baseline.h"
#include "trk/sitefile.h"
#include "trk/radio.h"
#include "synth_site.h"

/* APs that hear the tag per window: 20 by default (the ~20 ceiling nodes a person hears in
 * the office; the seed reports 25 of 57), chosen by the tracker defaults (the 10 strongest and
 * the map's 5 nearest). */
#define HEARD_DEFAULT 20
static int g_heard = HEARD_DEFAULT;
#define SIGMA 4.0 /* dB of measurement noise */

typedef struct {
    float x, y;
} pt_t;

/* Walks through corridor and rooms. Synthetic office: doors at x0+2..x0+4 of each 6 m room.
 * examples/office: corridor y 7.2..9.6, 1 m doors (S03 at x 22..23, N06 at 49..50, S12 at 85..86). */
static const pt_t k_way_office[] = {{3, 8.4f},      {22.5f, 8.4f}, {22.5f, 5},    {16, 4.5f},
                                    {22.5f, 5},     {22.5f, 8.4f}, {49.5f, 8.4f}, {49.5f, 12},
                                    {52.5f, 15.5f}, {49.5f, 12},   {49.5f, 8.4f}, {85.5f, 8.4f},
                                    {87, 3.5f},     {85.5f, 6},    {85.5f, 8.4f}, {3, 8.4f}};
static const pt_t k_way_synth[] = {{3, 7},  {21, 7},    {21, 3},     {19, 1.5f}, {23, 4}, {21, 7},
                                   {51, 7}, {51, 12},   {53, 15.5f}, {49, 13},   {51, 7}, {87, 7},
                                   {87, 3}, {85, 1.5f}, {87, 7},     {3, 7}};

static uint64_t g_rng = 12345;

static double rnd_u01(void)
{
    g_rng = g_rng * 6364136223846793005ull + 1442695040888963407ull;
    return ((double)(g_rng >> 11) + 0.5) / 9007199254740992.0;
}

static double rnd_gauss(void)
{
    double u = rnd_u01(), v = rnd_u01();
    return sqrt(-2.0 * log(u)) * cos(6.283185307179586 * v);
}

/* Positions at 1 s intervals walking at 1.1 m/s along the waypoints, `laps` times. */
static size_t make_walk(const pt_t *k_way, size_t n_way, pt_t *out, size_t cap, int laps)
{
    size_t n = 0;
    int lap;
    for (lap = 0; lap < laps; lap++) {
        size_t i;
        double carry = 0.0;
        for (i = 0; i + 1 < n_way; i++) {
            double dx = k_way[i + 1].x - k_way[i].x, dy = k_way[i + 1].y - k_way[i].y;
            double len = sqrt(dx * dx + dy * dy), s;
            for (s = carry; s < len && n < cap; s += 1.1) {
                out[n].x = (float)(k_way[i].x + dx * s / len);
                out[n].y = (float)(k_way[i].y + dy * s / len);
                n++;
            }
            carry = s - len;
        }
    }
    return n;
}

/* The g_heard strongest APs at the true point, with noise, rounded to 1 dB like real radios. */
static void measure(const trk_site_t *site, const synth_site_t *syn, pt_t p, double t, trk_meas_t *m)
{
    float v[TRK_MAX_APS];
    int idx[TRK_MAX_APS];
    uint32_t a, n = site->n_aps, i, j;
    for (a = 0; a < n; a++) {
        float model = -200.0f;
        if (syn != NULL) {
            model = synth_rss_dbm(syn, a, p.x, p.y);
        } else if (trk_site_model_rss(site, a, p.x, p.y, 1.5f, 0, &model) != TRK_OK) {
            model = -200.0f;
        }
        v[a] = roundf((float)(model + SIGMA * rnd_gauss()));
        idx[a] = (int)a;
    }
    for (i = 0; i < n; i++) {
        for (j = i + 1; j < n; j++) {
            if (v[idx[j]] > v[idx[i]]) {
                int t2 = idx[i];
                idx[i] = idx[j];
                idx[j] = t2;
            }
        }
    }
    trk_meas_clear(m, 1, t);
    for (i = 0; i < (uint32_t)g_heard && i < n; i++) {
        (void)trk_meas_add(m, 0, 1, site->aps[idx[i]].id, v[idx[i]]);
    }
}

static double now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e6 + (double)ts.tv_nsec / 1e3;
}

typedef struct {
    double us_mean, us_median, us_max, us_start, err_rt, err_sm, err_basic;
    size_t bytes, scratch;
    size_t updates;
} result_t;

static int cmp_dbl(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The track is replayed `repeat` times (the tracker is deterministic, so every replay does
 * the same work) and each update keeps its fastest time: a preemption by another process
 * would have to hit the same update in every replay to show. */
static int run(const trk_site_t *site, const pt_t *walk, const trk_meas_t *ms, size_t n, uint32_t mp,
               int timing, int repeat, result_t *r)
{
    trk_tracker_cfg_t cfg;
    trk_update_out_t o;
    trk_position_t sm[TRK_TRACKER_MAX_LAG + 1];
    trk_tracker_t *t;
    trk_scratch_t *sc;
    void *buf, *sbuf;
    double *best = malloc(n * sizeof(double)), *sorted = malloc(n * sizeof(double));
    size_t i, n_sm = 0, k;
    uint32_t nf;
    int rep;
    double sum = 0.0, err_rt = 0.0, err_sm = 0.0, err_b = 0.0;

    trk_tracker_cfg_default(&cfg);
    cfg.max_paths = mp;
    if (!best || !sorted || trk_tracker_mem_size_site(&cfg, site, &r->bytes) != TRK_OK ||
        trk_scratch_size(site, &r->scratch) != TRK_OK) {
        return -1;
    }
    buf = malloc(r->bytes);
    sbuf = malloc(r->scratch);
    if (!buf || !sbuf || trk_scratch_init(sbuf, r->scratch, site, &sc) != TRK_OK) {
        return -1;
    }
    for (i = 0; i < n; i++)
        best[i] = INFINITY;
    for (rep = 0; rep < (timing ? repeat : 1); rep++) {
        if (trk_tracker_init(buf, r->bytes, &cfg, site, &t) != TRK_OK)
            return -1;
        for (i = 0; i < n; i++) {
            double t0 = 0.0, dt;
            memset(&o, 0, sizeof(o));
            o.smoothed = sm;
            o.smoothed_cap = TRK_TRACKER_MAX_LAG + 1;
            if (timing)
                t0 = now_us();
            if (trk_tracker_update(t, sc, &ms[i], 1.0, &o) != TRK_OK)
                return -1;
            if (timing) {
                dt = now_us() - t0;
                if (dt < best[i])
                    best[i] = dt;
            }
            if (rep > 0)
                continue;
            err_rt += hypot(o.rt.x - walk[i].x, o.rt.y - walk[i].y);
            for (k = 0; k < o.n_smoothed; k++, n_sm++) {
                err_sm += hypot(sm[k].x - walk[n_sm].x, sm[k].y - walk[n_sm].y);
            }
        }
        if (trk_tracker_flush(t, sm, TRK_TRACKER_MAX_LAG + 1, &nf) != TRK_OK)
            return -1;
        for (k = 0; rep == 0 && k < nf; k++, n_sm++) {
            err_sm += hypot(sm[k].x - walk[n_sm].x, sm[k].y - walk[n_sm].y);
        }
    }
    r->us_max = 0.0;
    r->us_start = best[0];
    for (i = 1; i < n; i++) {
        sum += best[i];
        if (best[i] > r->us_max)
            r->us_max = best[i];
        sorted[i - 1] = best[i];
    }
    if (n > 1) {
        qsort(sorted, n - 1, sizeof(double), cmp_dbl);
        r->us_median = sorted[(n - 1) / 2];
    }
    if (timing) {
        for (i = 0; i < n; i++) {
            trk_fix_t f;
            if (trk_baseline_basic(site, NULL, &ms[i], &f) == TRK_OK) {
                err_b += hypot(f.x - walk[i].x, f.y - walk[i].y);
            }
        }
    }
    r->updates = n;
    r->us_mean = n > 1 ? sum / (double)(n - 1) : 0.0;
    r->err_rt = err_rt / (double)n;
    r->err_sm = n_sm ? err_sm / (double)n_sm : NAN;
    r->err_basic = err_b / (double)n;
    free(buf);
    free(sbuf);
    free(best);
    free(sorted);
    return 0;
}

/* A loaded site file: the buffer must stay alive as long as the site. */
typedef struct {
    void *buf;
    trk_site_store_t store;
} loaded_t;

static int load_site(const char *path, loaded_t *l)
{
    FILE *f = fopen(path, "rb");
    long len;
    trk_status_t st;
    if (f == NULL || fseek(f, 0, SEEK_END) != 0 || (len = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0) {
        perror(path);
        return -1;
    }
    l->buf = malloc((size_t)len);
    if (l->buf == NULL || fread(l->buf, 1, (size_t)len, f) != (size_t)len) {
        fprintf(stderr, "%s: read failed\n", path);
        fclose(f);
        return -1;
    }
    fclose(f);
    st = trk_sitefile_load(l->buf, (size_t)len, &l->store);
    if (st != TRK_OK) {
        fprintf(stderr, "%s: %s\n", path, trk_status_str(st));
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    static const float grids[] = {0.2f, 0.5f, 1.0f, 2.0f};
    uint32_t mps[] = {10, 100, 1000};
    const char *csv_path = NULL, *sites[8];
    int default_only = 0, count_only = 0, laps = 2, a, n_sites = 0, n_runs, ri;
    long only_mp = 0;
    size_t n_mps = sizeof(mps) / sizeof(mps[0]);
    int repeat = 3;
    FILE *csv = NULL;
    size_t mi, n;
    pt_t *walk;
    trk_meas_t *ms;

    for (a = 1; a < argc; a++) {
        if (strcmp(argv[a], "--csv") == 0 && a + 1 < argc) {
            csv_path = argv[++a];
        } else if (strcmp(argv[a], "--site") == 0 && a + 1 < argc && n_sites < 8) {
            sites[n_sites++] = argv[++a];
        } else if (strcmp(argv[a], "--default-only") == 0) {
            default_only = 1;
        } else if (strcmp(argv[a], "--count") == 0) {
            count_only = 1;
        } else if (strcmp(argv[a], "--repeat") == 0 && a + 1 < argc) {
            repeat = atoi(argv[++a]);
            if (repeat < 1)
                repeat = 1;
        } else if (strcmp(argv[a], "--mp") == 0 && a + 1 < argc) {
            only_mp = atol(argv[++a]);
        } else if (strcmp(argv[a], "--heard") == 0 && a + 1 < argc) {
            g_heard = atoi(argv[++a]);
            if (g_heard < 1)
                g_heard = 1;
        } else if (strcmp(argv[a], "--laps") == 0 && a + 1 < argc) {
            laps = atoi(argv[++a]);
        } else {
            fprintf(stderr,
                    "usage: %s [--site FILE]... [--csv FILE] [--default-only] [--count] [--mp N] [--heard N] "
                    "[--repeat R] [--laps N]\n",
                    argv[0]);
            return 2;
        }
    }
    walk = malloc(10000 * sizeof(pt_t));
    if (walk == NULL)
        return 1;
    if (n_sites > 0) {
        n = make_walk(k_way_office, sizeof(k_way_office) / sizeof(k_way_office[0]), walk, 10000, laps);
    } else {
        n = make_walk(k_way_synth, sizeof(k_way_synth) / sizeof(k_way_synth[0]), walk, 10000, laps);
    }
    ms = malloc(n * sizeof(trk_meas_t));
    if (ms == NULL)
        return 1;
    if (csv_path != NULL) {
        csv = fopen(csv_path, "w");
        if (csv == NULL) {
            perror(csv_path);
            return 1;
        }
        fprintf(
            csv,
            "# bench_tracker on %s; walk at 1.1 m/s through corridor and rooms,\n"
            "# 1 update/s, %d strongest APs heard per update (model RSS at the true point + %.1f dB noise, 1 "
            "dB steps),\n"
            "# N strongest used = %d (0: every heard AP), L = %d. Columns:\n"
            "# site: site file (or 'synthetic'); grid_m: cell pitch; mp: paths kept; n_cells: walkable "
            "cells;\n"
            "# reach_avg: mean cells reachable per step; updates: updates timed (after the start update);\n"
            "# us_mean/us_median/us_max: microseconds per update after the start (each update: fastest of %d "
            "replays);\n"
            "# us_start: the robust start update;\n"
            "# tracker_bytes: trk_tracker_mem_size_site; scratch_bytes: trk_scratch_size;\n"
            "# err_rt_m/err_smoothed_m/err_basic_m: mean distance to the true position of RT, smoothed, "
            "basic fingerprinting.\n",
            n_sites > 0 ? "compiled site files (examples/office via track-site)"
                        : "a synthetic office 90x17 m (57 APs, free space + 3 dB/wall)",
            g_heard, SIGMA, TRK_TRACKER_DEFAULT_STRONGEST, TRK_TRACKER_DEFAULT_LAG, repeat);
        fprintf(csv, "site,grid_m,mp,n_cells,reach_avg,updates,us_mean,us_median,us_max,us_start,tracker_"
                     "bytes,scratch_bytes,"
                     "err_rt_m,err_smoothed_m,err_basic_m\n");
    }
    if (!default_only && !count_only) {
        printf("tracker benchmark: %s, %zu updates, %d APs heard, default readings (10 strongest + 5 "
               "nearest), L = 9\n",
               n_sites > 0 ? "examples/office (compiled site files)" : "synthetic office 90 x 17 m, 57 APs",
               n, g_heard);
        printf(
            "(us: per update after the start, fastest of %d replays; err: mean distance to the truth [m])\n",
            repeat);
        printf("%6s %5s %7s %6s %9s %9s %9s %9s %8s %9s %7s %7s %7s\n", "grid", "MP", "cells", "reach",
               "us_mean", "us_med", "us_max", "us_start", "bytes", "scratch", "err_rt", "err_sm", "err_bas");
    }
    n_runs = n_sites > 0 ? n_sites : (int)(sizeof(grids) / sizeof(grids[0]));
    for (ri = 0; ri < n_runs; ri++) {
        synth_site_t syn;
        loaded_t *ld = NULL;
        const trk_site_t *site;
        const char *name = n_sites > 0 ? sites[ri] : "synthetic";
        size_t i;
        if (n_sites > 0) {
            ld = malloc(sizeof(*ld));
            if (ld == NULL || load_site(sites[ri], ld) != 0)
                return 1;
            site = &ld->store.site;
        } else {
            if (default_only && grids[ri] != 1.0f)
                continue;
            if (synth_build_office(grids[ri], &syn) != 0)
                return 1;
            site = &syn.site;
        }
        if (default_only && fabsf(site->cell_size_m - 1.0f) > 1e-3f) {
            continue;
        }
        g_rng = 12345;
        for (i = 0; i < n; i++)
            measure(site, n_sites > 0 ? NULL : &syn, walk[i], (double)i, &ms[i]);
        if (only_mp > 0) {
            /* --mp N: that MP alone, any value (to size a board between the table's rows) */
            mps[0] = (uint32_t)only_mp;
            n_mps = 1;
        }
        for (mi = 0; mi < n_mps; mi++) {
            result_t r;
            double reach = (double)site->reach_off[site->n_cells] / site->n_cells;
            if (default_only && mps[mi] != 100)
                continue;
            memset(&r, 0, sizeof(r));
            if (run(site, walk, ms, n, mps[mi], !default_only && !count_only, repeat, &r) != 0) {
                fprintf(stderr, "run failed\n");
                return 1;
            }
            if (default_only || count_only) {
                printf("%s run (%s, %.1f m, MP %u, %d APs heard): %zu updates; err rt %.3f sm %.3f\n",
                       default_only ? "default" : "count", name, site->cell_size_m, (unsigned)mps[mi],
                       g_heard, r.updates, r.err_rt, r.err_sm);
                continue;
            }
            printf("%6.1f %5" PRIu32 " %7" PRIu32
                   " %6.1f %9.2f %9.2f %9.2f %9.2f %8zu %9zu %7.2f %7.2f %7.2f\n",
                   site->cell_size_m, mps[mi], site->n_cells, reach, r.us_mean, r.us_median, r.us_max,
                   r.us_start, r.bytes, r.scratch, r.err_rt, r.err_sm, r.err_basic);
            fflush(stdout);
            if (csv) {
                fprintf(
                    csv,
                    "%s,%.1f,%" PRIu32 ",%" PRIu32 ",%.1f,%zu,%.3f,%.3f,%.3f,%.3f,%zu,%zu,%.3f,%.3f,%.3f\n",
                    name, site->cell_size_m, mps[mi], site->n_cells, reach, r.updates - 1, r.us_mean,
                    r.us_median, r.us_max, r.us_start, r.bytes, r.scratch, r.err_rt, r.err_sm, r.err_basic);
            }
        }
        if (ld != NULL) {
            free(ld->buf);
            free(ld);
        } else {
            synth_free(&syn);
        }
    }
    if (csv)
        fclose(csv);
    free(walk);
    free(ms);
    return 0;
}
