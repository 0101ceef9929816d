/* bench_tracker: microseconds per update, bytes per tracker and accuracy for grid 0.2/0.5/1/2 m
 * x MP 10/100/1000 on a synthetic office of the seed's size (90 x 17 m, 57 APs).
 *
 *   bench_tracker [--csv FILE] [--default-only] [--laps N]
 *
 * --default-only runs only 1 m / MP 100 (what scripts/bench.sh runs under callgrind).
 * Prints numbers only; no assertions. */
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "trk/tracker.h"
#include "trk/baseline.h"
#include "synth_site.h"

#define HEARD 25   /* APs that hear the tag per window (seed: 25 of 57 on average) */
#define SIGMA 4.0  /* dB of measurement noise */

typedef struct { float x, y; } pt_t;

/* A walk through corridor and rooms (doors at x0+2..x0+4 of each 6 m room). */
static const pt_t k_way[] = {
    {3, 7}, {21, 7}, {21, 3}, {19, 1.5f}, {23, 4}, {21, 7}, {51, 7}, {51, 12}, {53, 15.5f},
    {49, 13}, {51, 7}, {87, 7}, {87, 3}, {85, 1.5f}, {87, 7}, {3, 7}};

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

/* Positions at 1 s intervals walking at 1.1 m/s along k_way, `laps` times. */
static size_t make_walk(pt_t *out, size_t cap, int laps)
{
    size_t n = 0;
    int lap;
    for (lap = 0; lap < laps; lap++) {
        size_t i;
        double carry = 0.0;
        for (i = 0; i + 1 < sizeof(k_way) / sizeof(k_way[0]); i++) {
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

/* The HEARD strongest APs at the true point, with noise, rounded to 1 dB like real radios. */
static void measure(const synth_site_t *s, pt_t p, double t, trk_meas_t *m)
{
    float v[64];
    int idx[64];
    uint32_t a, n = s->site.n_aps, i, j;
    for (a = 0; a < n; a++) {
        v[a] = roundf((float)(synth_rss_dbm(s, a, p.x, p.y) + SIGMA * rnd_gauss()));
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
    for (i = 0; i < HEARD && i < n; i++) {
        (void)trk_meas_add(m, 0, 1, s->aps[idx[i]].id, v[idx[i]]);
    }
}

static double now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e6 + (double)ts.tv_nsec / 1e3;
}

typedef struct {
    double us_mean, us_max, us_start, err_rt, err_sm, err_basic;
    size_t bytes, scratch;
    size_t updates;
} result_t;

static int run(const synth_site_t *s, const pt_t *walk, const trk_meas_t *ms, size_t n,
               uint32_t mp, int timing, result_t *r)
{
    trk_tracker_cfg_t cfg;
    trk_update_out_t o;
    trk_position_t sm[TRK_TRACKER_MAX_LAG + 1];
    trk_tracker_t *t;
    trk_scratch_t *sc;
    void *buf, *sbuf;
    size_t i, n_sm = 0, k;
    uint32_t nf;
    double sum = 0.0, err_rt = 0.0, err_sm = 0.0, err_b = 0.0;

    trk_tracker_cfg_default(&cfg);
    cfg.max_paths = mp;
    if (trk_tracker_mem_size(&cfg, &r->bytes) != TRK_OK ||
        trk_scratch_size(&s->site, &r->scratch) != TRK_OK) {
        return -1;
    }
    buf = malloc(r->bytes);
    sbuf = malloc(r->scratch);
    if (!buf || !sbuf || trk_tracker_init(buf, r->bytes, &cfg, &s->site, &t) != TRK_OK ||
        trk_scratch_init(sbuf, r->scratch, &s->site, &sc) != TRK_OK) {
        return -1;
    }
    r->us_max = 0.0;
    for (i = 0; i < n; i++) {
        double t0 = 0.0, dt;
        memset(&o, 0, sizeof(o));
        o.smoothed = sm;
        o.smoothed_cap = TRK_TRACKER_MAX_LAG + 1;
        if (timing) t0 = now_us();
        if (trk_tracker_update(t, sc, &ms[i], 1.0, &o) != TRK_OK) return -1;
        if (timing) {
            dt = now_us() - t0;
            if (i == 0) {
                r->us_start = dt;
            } else {
                sum += dt;
                if (dt > r->us_max) r->us_max = dt;
            }
        }
        err_rt += hypot(o.rt.x - walk[i].x, o.rt.y - walk[i].y);
        for (k = 0; k < o.n_smoothed; k++, n_sm++) {
            err_sm += hypot(sm[k].x - walk[n_sm].x, sm[k].y - walk[n_sm].y);
        }
    }
    if (trk_tracker_flush(t, sm, TRK_TRACKER_MAX_LAG + 1, &nf) != TRK_OK) return -1;
    for (k = 0; k < nf; k++, n_sm++) {
        err_sm += hypot(sm[k].x - walk[n_sm].x, sm[k].y - walk[n_sm].y);
    }
    if (timing) {
        for (i = 0; i < n; i++) {
            trk_fix_t f;
            if (trk_baseline_basic(&s->site, NULL, &ms[i], &f) == TRK_OK) {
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
    return 0;
}

int main(int argc, char **argv)
{
    static const float grids[] = {0.2f, 0.5f, 1.0f, 2.0f};
    static const uint32_t mps[] = {10, 100, 1000};
    const char *csv_path = NULL;
    int default_only = 0, laps = 2, a;
    FILE *csv = NULL;
    size_t gi, mi, n;
    pt_t *walk;
    trk_meas_t *ms;

    for (a = 1; a < argc; a++) {
        if (strcmp(argv[a], "--csv") == 0 && a + 1 < argc) {
            csv_path = argv[++a];
        } else if (strcmp(argv[a], "--default-only") == 0) {
            default_only = 1;
        } else if (strcmp(argv[a], "--laps") == 0 && a + 1 < argc) {
            laps = atoi(argv[++a]);
        } else {
            fprintf(stderr, "usage: %s [--csv FILE] [--default-only] [--laps N]\n", argv[0]);
            return 2;
        }
    }
    walk = malloc(10000 * sizeof(pt_t));
    n = make_walk(walk, 10000, laps);
    ms = malloc(n * sizeof(trk_meas_t));
    if (!walk || !ms) return 1;
    if (csv_path != NULL) {
        csv = fopen(csv_path, "w");
        if (csv == NULL) {
            perror(csv_path);
            return 1;
        }
        fprintf(csv,
                "# bench_tracker: synthetic office 90x17 m (57 APs, free space + 3 dB/wall), walk at 1.1 m/s,\n"
                "# 1 update/s, %d APs heard per update (noise %.1f dB, 1 dB steps), N strongest = %d, L = %d.\n"
                "# grid_m: cell pitch; mp: paths kept; n_cells: walkable cells; reach_avg: mean cells reachable per step;\n"
                "# updates: updates timed (+1 start); us_mean/us_max: microseconds per update after the start;\n"
                "# us_start: the robust start update; tracker_bytes: trk_tracker_mem_size; scratch_bytes: trk_scratch_size;\n"
                "# err_rt_m/err_smoothed_m/err_basic_m: mean distance to the true position of RT, smoothed and basic fingerprinting.\n",
                HEARD, SIGMA, TRK_TRACKER_DEFAULT_STRONGEST, TRK_TRACKER_DEFAULT_LAG);
        fprintf(csv, "grid_m,mp,n_cells,reach_avg,updates,us_mean,us_max,us_start,tracker_bytes,scratch_bytes,"
                     "err_rt_m,err_smoothed_m,err_basic_m\n");
    }
    if (!default_only) {
        printf("tracker benchmark: synthetic office 90 x 17 m, 57 APs (%d heard, 10 used), %zu updates, L = 9\n",
               HEARD, n);
        printf("%6s %5s %7s %6s %10s %10s %10s %8s %9s %7s %7s %7s\n", "grid", "MP", "cells", "reach",
               "us_mean", "us_max", "us_start", "bytes", "scratch", "err_rt", "err_sm", "err_bas");
    }
    for (gi = 0; gi < sizeof(grids) / sizeof(grids[0]); gi++) {
        synth_site_t s;
        size_t i;
        if (default_only && grids[gi] != 1.0f) continue;
        if (synth_build_office(grids[gi], &s) != 0) return 1;
        g_rng = 12345;
        for (i = 0; i < n; i++) measure(&s, walk[i], (double)i, &ms[i]);
        for (mi = 0; mi < sizeof(mps) / sizeof(mps[0]); mi++) {
            result_t r;
            double reach = (double)s.site.reach_off[s.site.n_cells] / s.site.n_cells;
            if (default_only && mps[mi] != 100) continue;
            memset(&r, 0, sizeof(r));
            if (run(&s, walk, ms, n, mps[mi], !default_only, &r) != 0) {
                fprintf(stderr, "run failed\n");
                return 1;
            }
            if (default_only) {
                printf("default run (1 m, MP 100, 10 APs): %zu updates\n", r.updates);
                continue;
            }
            printf("%6.1f %5" PRIu32 " %7" PRIu32 " %6.1f %10.2f %10.2f %10.2f %8zu %9zu %7.2f %7.2f %7.2f\n",
                   grids[gi], mps[mi], s.site.n_cells, reach, r.us_mean, r.us_max, r.us_start, r.bytes,
                   r.scratch, r.err_rt, r.err_sm, r.err_basic);
            fflush(stdout);
            if (csv) {
                fprintf(csv, "%.1f,%" PRIu32 ",%" PRIu32 ",%.1f,%zu,%.3f,%.3f,%.3f,%zu,%zu,%.3f,%.3f,%.3f\n",
                        grids[gi], mps[mi], s.site.n_cells, reach, r.updates - 1, r.us_mean, r.us_max,
                        r.us_start, r.bytes, r.scratch, r.err_rt, r.err_sm, r.err_basic);
            }
        }
        synth_free(&s);
    }
    if (csv) fclose(csv);
    free(walk);
    free(ms);
    return 0;
}
