/* Seed tables 3.1 and 3.2 on the simulated walk (tests/body/body_sim.c): accuracy with 1, 2
 * and 3 tags (all combinations of chest, back, right wrist, pooled), basic fingerprinting vs
 * the tracker, and the tracker without and with body compensation. Prints numbers only.
 * Usage: bench_body [seeds (default 5)] [noise_db (default 4)]
 *        bench_body --cost-only [0|1|2|3|4] (only the cost per update: all models, or one of
 *                                            none / o/u / table / table with trk_body_geom_t /
 *                                            table with trk_body_fine_t, e.g. under callgrind) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "body_sim.h"
#include "../tracker/test_util.h"

#define MAX_SEEDS 50
#define POOL (SIM_MAX_STEPS * MAX_SEEDS * 3)

enum { S_BASIC, S_RT, S_NONE, S_OFFSET, S_OU, S_TABLE, S_TABLE_FINE, S_TABLE_EXACT, S_COUNT };
static const char *const k_names[S_COUNT] = {"basic",
                                             "tracker RT, no comp",
                                             "tracker, no comp",
                                             "offset only",
                                             "offset + o/u (eq. 3.8)",
                                             "offset + table (eq. 3.9)",
                                             "offset + table, fine grids",
                                             "offset + table, exact heading"};

typedef struct {
    double mu, sd, p50, p95;
    uint32_t n;
} stats_t;

static float g_pool[S_COUNT][4][POOL];
static uint32_t g_n[S_COUNT][4];
static float g_head[4][POOL];
static uint32_t g_nh[4];

static int cmp_f(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

static stats_t stats(float *v, uint32_t n)
{
    stats_t s;
    uint32_t i;
    double sum = 0, ss = 0;
    memset(&s, 0, sizeof(s));
    if (n == 0)
        return s;
    qsort(v, n, sizeof(float), cmp_f);
    for (i = 0; i < n; i++)
        sum += v[i];
    s.mu = sum / n;
    for (i = 0; i < n; i++)
        ss += (v[i] - s.mu) * (v[i] - s.mu);
    s.sd = n > 1 ? sqrt(ss / (n - 1)) : 0;
    s.p50 = v[(uint32_t)(0.50 * (n - 1) + 0.5)];
    s.p95 = v[(uint32_t)(0.95 * (n - 1) + 0.5)];
    s.n = n;
    return s;
}

static void add(float *pool, uint32_t *n, const float *v, uint32_t cnt)
{
    uint32_t i;
    for (i = 0; i < cnt; i++) {
        if (!isnan(v[i]) && *n < POOL)
            pool[(*n)++] = v[i];
    }
}

static double imp(double a, double b)
{
    return 100.0 * (a - b) / a;
}

static void row4(const stats_t *s)
{
    printf(" %5.2f %5.2f %5.2f %5.2f ", s->mu, s->sd, s->p50, s->p95);
}

static void rowimp(const stats_t *a, const stats_t *b)
{
    printf(" %5.1f %5.1f %5.1f %5.1f", imp(a->mu, b->mu), imp(a->sd, b->sd), imp(a->p50, b->p50),
           imp(a->p95, b->p95));
}

/* CPU time per update [us] of 3 tags hearing all 57 APs (the tracker defaults choose each tag's readings) on the 90 x 17 m office (1 m grid,
 * 57 APs, MP 100), walking the corridor and back, with model NONE (no hook), o/u and table. */
static void bench_cost(int only_model)
{
    static const char *const names[5] = {"none (no hook)", "o/u", "table", "table + geometry",
                                         "table + fine grid"};
    static trk_body_table_t tab;
    static trk_meas_t ms[176];
    trk_position_t sm[TRK_TRACKER_DEFAULT_LAG + 1u];
    synth_site_t office;
    uint32_t k, n = 0, model, b, a;
    rng_t rng;
    rng.s = 7;
    if (synth_build_office(1.0f, &office) != 0)
        return;
    for (k = 0; k < 176; k++, n++) {
        float x = k < 88 ? 1.5f + (float)k : 88.5f - (float)(k - 88);
        uint32_t c = synth_cell_at(&office, x, 7.5f);
        trk_meas_clear(&ms[k], 7, (double)k);
        for (b = 0; b < 3; b++) {
            for (a = 0; a < office.site.n_aps && a < TRK_MAX_MEAS_APS; a++) {
                float v = (float)office.rss[(size_t)c * office.site.n_aps + a] / TRK_RSS_SCALE;
                (void)trk_meas_add(&ms[k], b, 101 + b, office.aps[a].id, v + 4.0f * (float)rng_gauss(&rng));
            }
        }
    }
    (void)trk_body_table_parametric(&tab, 12.0f, 1.5f, 1.0f, 72, 19);
    (void)trk_body_table_normalize(&tab, 6.0f);
    printf(
        "\nCost: 3 tags hearing 57 APs (default readings), 90 x 17 m office, 1 m grid, MP 100, %u updates\n",
        (unsigned)n);
    const trk_body_geom_t *geom = NULL;
    const trk_body_fine_t *fine = NULL;
    void *geom_buf = NULL, *fine_buf = NULL;
    size_t geom_sz = 0, fine_sz = 0;
    for (model = 0; model < 5; model++) {
        trk_tracker_cfg_t cfg;
        if (only_model >= 0 && (uint32_t)only_model != model)
            continue;
        trk_body_t body;
        trk_tracker_t *t;
        trk_scratch_t *s;
        size_t tsz, ssz;
        void *tb, *sb;
        clock_t c0;
        double us;
        trk_body_init(&body);
        body.model = model < 3 ? model : TRK_BODY_MODEL_TABLE;
        for (b = 0; b < 3; b++) {
            static const uint32_t mounts[3] = {TRK_MOUNT_CHEST, TRK_MOUNT_BACK, TRK_MOUNT_RIGHT_WRIST};
            uint32_t idx;
            (void)trk_body_add_tag(&body, 101 + b, mounts[b], &idx);
            body.tags[idx].table = &tab;
        }
        if (model >= 3) {
            /* the mounts' two heights (chest = back, wrist), shared by all entities of a site */
            float h[2];
            h[0] = body.tags[0].height_m;
            h[1] = body.tags[2].height_m;
            if (geom_buf == NULL && trk_body_geom_size(&office.site, 2, &geom_sz) == TRK_OK) {
                geom_buf = malloc(geom_sz);
                if (geom_buf == NULL ||
                    trk_body_geom_init(geom_buf, geom_sz, &office.site, h, 2, &geom) != TRK_OK) {
                    geom = NULL;
                }
            }
            body.geom = geom;
        }
        if (model == 4 && geom != NULL) {
            /* the one table of the three tags, resampled once for the site */
            const trk_body_table_t *tabs[1];
            tabs[0] = &tab;
            if (fine_buf == NULL && trk_body_fine_size(geom, 1, &fine_sz) == TRK_OK) {
                fine_buf = malloc(fine_sz);
                if (fine_buf == NULL ||
                    trk_body_fine_init(fine_buf, fine_sz, geom, tabs, 1, &fine) != TRK_OK) {
                    fine = NULL;
                }
            }
            body.fine = fine;
        }
        trk_tracker_cfg_default(&cfg);
        (void)trk_body_install(&body, &cfg);
        (void)trk_tracker_mem_size(&cfg, &tsz);
        (void)trk_scratch_size(&office.site, &ssz);
        tb = malloc(tsz);
        sb = malloc(ssz);
        if (tb == NULL || sb == NULL || trk_tracker_init(tb, tsz, &cfg, &office.site, &t) != TRK_OK ||
            trk_scratch_init(sb, ssz, &office.site, &s) != TRK_OK) {
            free(tb);
            free(sb);
            break;
        }
        c0 = clock();
        for (k = 0; k < n; k++) {
            trk_update_out_t out;
            memset(&out, 0, sizeof(out));
            out.smoothed = sm;
            out.smoothed_cap = cfg.lag + 1u;
            (void)trk_body_prepare(&body, &ms[k]);
            if (trk_tracker_update(t, s, &ms[k], 1.0, &out) != TRK_OK || !out.has_rt) {
                printf("  update %u failed\n", (unsigned)k);
                break;
            }
            if (k + 1 == n)
                printf("  (last update: %u paths, error %.1f m)\n", (unsigned)out.n_paths,
                       (double)fabsf(out.rt.x - 88.5f + (float)(k - 88)));
            trk_body_observe(&body, &out);
        }
        us = (double)(clock() - c0) / CLOCKS_PER_SEC * 1e6 / n;
        printf("  %-16s %8.0f us/update", names[model], us);
        if (model == 3)
            printf("  (geometry: %.2f MB, shared by every entity on the site)", (double)geom_sz / 1e6);
        if (model == 4)
            printf("  (and the grids: %.2f MB, shared)", (double)fine_sz / 1e6);
        printf("\n");
        free(tb);
        free(sb);
    }
    free(geom_buf);
    free(fine_buf);
    synth_free(&office);
}

int main(int argc, char **argv)
{
    static const uint32_t masks[3][3] = {{1, 2, 4}, {3, 5, 6}, {7, 0, 0}};
    static const uint32_t n_masks[3] = {3, 3, 1};
    uint32_t seeds, sd, nt, mi, sc;
    float noise = argc > 2 ? (float)atof(argv[2]) : 4.0f;
    stats_t st[S_COUNT][4];
    synth_site_t site;
    static sim_result_t r;

    if (argc > 1 && strcmp(argv[1], "--cost-only") == 0) {
        /* optional model index 0 none, 1 o/u, 2 table: one model per process for callgrind */
        bench_cost(argc > 2 ? atoi(argv[2]) : -1);
        return 0;
    }
    seeds = argc > 1 ? (uint32_t)atoi(argv[1]) : 5u;
    if (seeds < 1 || seeds > MAX_SEEDS || sim_build_site(&site) != 0) {
        fprintf(stderr, "usage: bench_body [seeds 1..%d] [noise_db]\n", MAX_SEEDS);
        return 2;
    }
    for (nt = 1; nt <= 3; nt++) {
        for (mi = 0; mi < n_masks[nt - 1]; mi++) {
            for (sd = 1; sd <= seeds; sd++) {
                for (sc = S_NONE; sc < S_COUNT; sc++) {
                    sim_cfg_t c;
                    sim_cfg_default(&c);
                    c.seed = sd;
                    c.noise_db = noise;
                    c.tag_mask = masks[nt - 1][mi];
                    c.calibrate = sc >= S_OFFSET;
                    c.model = sc == S_OU      ? TRK_BODY_MODEL_OU
                              : sc >= S_TABLE ? TRK_BODY_MODEL_TABLE
                                              : TRK_BODY_MODEL_NONE;
                    c.exact_heading = sc == S_TABLE_EXACT;
                    c.fine = sc == S_TABLE_FINE;
                    if (sim_run(&site, &c, &r) != 0) {
                        fprintf(stderr, "simulation failed\n");
                        return 1;
                    }
                    add(g_pool[sc][nt], &g_n[sc][nt], r.err_sm, r.n);
                    if (sc == S_NONE) {
                        add(g_pool[S_BASIC][nt], &g_n[S_BASIC][nt], r.err_basic, r.n);
                        add(g_pool[S_RT][nt], &g_n[S_RT][nt], r.err_rt, r.n);
                    }
                    if (sc == S_TABLE)
                        add(g_head[nt], &g_nh[nt], r.err_heading, r.n);
                }
            }
        }
    }
    for (sc = 0; sc < S_COUNT; sc++) {
        for (nt = 1; nt <= 3; nt++)
            st[sc][nt] = stats(g_pool[sc][nt], g_n[sc][nt]);
    }
    printf("simulated walk: %u m, 24 x 12 m office, 10 APs, noise %.1f dB, true body loss behind "
           "20/20/10 dB (chest/back/wrist), seeds 1..%u, all tag combinations pooled\n",
           (unsigned)r.n, noise, (unsigned)seeds);
    printf("\nTable 3.1 shape: errors [m] (mu sigma 50th 95th); tracker = smoothed (L = 9)\n");
    printf("# tags |          basic          |     tracker, no comp    | improvement [%%]\n");
    for (nt = 1; nt <= 3; nt++) {
        printf("%6u |", (unsigned)nt);
        row4(&st[S_BASIC][nt]);
        printf("|");
        row4(&st[S_NONE][nt]);
        printf("|");
        rowimp(&st[S_BASIC][nt], &st[S_NONE][nt]);
        printf("\n");
    }
    {
        static const uint32_t pa[3][2] = {{2, 1}, {3, 2}, {3, 1}};
        static const char *const pn[3] = {"2 vs 1", "3 vs 2", "3 vs 1"};
        uint32_t q;
        for (q = 0; q < 3; q++) {
            printf("%6s |", pn[q]);
            rowimp(&st[S_BASIC][pa[q][1]], &st[S_BASIC][pa[q][0]]);
            printf("  |");
            rowimp(&st[S_NONE][pa[q][1]], &st[S_NONE][pa[q][0]]);
            printf("\n");
        }
    }
    printf("\nTable 3.2 shape: tracker without / with compensation (offset + parametric table, "
           "6 dB range, estimated heading)\n");
    printf("# tags |      no compensation    |       compensation      | improvement [%%]\n");
    for (nt = 1; nt <= 3; nt++) {
        printf("%6u |", (unsigned)nt);
        row4(&st[S_NONE][nt]);
        printf("|");
        row4(&st[S_TABLE][nt]);
        printf("|");
        rowimp(&st[S_NONE][nt], &st[S_TABLE][nt]);
        printf("\n");
    }
    printf("\nAll scenarios, mean error [m] for 1 / 2 / 3 tags:\n");
    for (sc = 0; sc < S_COUNT; sc++) {
        printf("  %-32s %5.2f %5.2f %5.2f\n", k_names[sc], st[sc][1].mu, st[sc][2].mu, st[sc][3].mu);
    }
    for (nt = 1; nt <= 3; nt++) {
        stats_t h = stats(g_head[nt], g_nh[nt]);
        printf("  median orientation error (eq. 3.7), %u tag(s): %.0f deg (sigma %.0f)\n", (unsigned)nt,
               h.p50, h.sd);
    }
    synth_free(&site);
    bench_cost(-1);
    return 0;
}
