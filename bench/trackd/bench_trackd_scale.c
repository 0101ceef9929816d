/* bench_trackd_scale: N people at 1 Hz through trackd's real data path, in one process on one
 * thread: frames -> the registry's duplicate filter and window sums (the aggregator) ->
 * one libtrack tracker per entity -> POSITION JSON lines (the real emitter) on stdout, which
 * this program points at /dev/null.
 *
 *   bench_trackd_scale --site FILE [--entities N] [--seconds S] [--aps A] [--quiet]
 *   valgrind --tool=callgrind --toggle-collect=run_steady bench_trackd_scale ...  (instructions
 *   of the steady state: divide by the "steady updates" printed)
 *
 * Defaults: 10 000 entities, 20 simulated seconds, 20 APs hearing each packet. Every entity
 * wears one tag sending one packet a second; it random-walks over the site's reach relation
 * (one step a second) and each of the A strongest APs at its cell hears the packet at the
 * radio map's value + 4 dB noise, rounded to 1 dB like a radio. Frames of one entity's packet
 * arrive together, entities spread evenly over the second. The first second (every tracker's
 * robust start) is reported apart from the steady state.
 *
 * Prints: CPU seconds per simulated second in steady state (= the share of one core needed to
 * run in real time), updates/s, microseconds per update end to end, the frame generation's own
 * share (measured alone and subtracted), resident memory per entity (RSS growth over the run
 * / N) and the structure sizes behind it, the bound --check-config computes for the same
 * settings, and the shared window pool's size and peak use. Numbers only, no pass/fail. */
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include "app.h"
#include "budget.h"
#include "log.h"
#include "trk/site.h"

#define MAX_HEARD 64

typedef struct {
    uint32_t cell;
    uint8_t seq;
} person_t;

typedef struct {
    const trk_site_t *site;
    uint32_t n_aps_heard;
    uint16_t *top; /* [n_cells * n_aps_heard] strongest APs per cell */
    uint64_t rng;
} gen_t;

static double cpu_s(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double)ru.ru_utime.tv_sec + ru.ru_utime.tv_usec / 1e6 + (double)ru.ru_stime.tv_sec +
           ru.ru_stime.tv_usec / 1e6;
}

static long rss_kb(void)
{
    FILE *f = fopen("/proc/self/statm", "r");
    long pages = 0, res = 0;
    if (f) {
        if (fscanf(f, "%ld %ld", &pages, &res) != 2)
            res = 0;
        fclose(f);
    }
    return res * (sysconf(_SC_PAGESIZE) / 1024);
}

static uint32_t rnd32(gen_t *g)
{
    g->rng = g->rng * 6364136223846793005ull + 1442695040888963407ull;
    return (uint32_t)(g->rng >> 33);
}

/* Sum of 4 uniforms, centred and scaled: a cheap near-Gaussian with unit variance. */
static float rnd_noise(gen_t *g)
{
    uint32_t s = 0;
    for (int i = 0; i < 4; i++)
        s += rnd32(g) & 0xFFFFu;
    return ((float)s / 65536.0f - 2.0f) * 1.7320508f;
}

static int gen_init(gen_t *g, const trk_site_t *site, uint32_t heard)
{
    uint32_t n = site->n_aps;
    g->site = site;
    g->n_aps_heard = heard < n ? heard : n;
    g->rng = 12345;
    g->top = malloc((size_t)site->n_cells * g->n_aps_heard * sizeof *g->top);
    if (!g->top)
        return -1;
    for (uint32_t c = 0; c < site->n_cells; c++) {
        const int16_t *row = site->rss + (size_t)c * n;
        uint16_t *t = &g->top[(size_t)c * g->n_aps_heard];
        uint32_t k = 0;
        for (uint32_t a = 0; a < n; a++) {
            /* insertion into the strongest-first list of length n_aps_heard */
            uint32_t j = k < g->n_aps_heard ? k++ : g->n_aps_heard;
            while (j > 0 && row[t[j - 1]] < row[a]) {
                if (j < g->n_aps_heard)
                    t[j] = t[j - 1];
                j--;
            }
            if (j < g->n_aps_heard)
                t[j] = (uint16_t)a;
        }
    }
    return 0;
}

static void person_step(gen_t *g, person_t *p)
{
    const trk_site_t *s = g->site;
    uint32_t lo = s->reach_off[p->cell], hi = s->reach_off[p->cell + 1];
    if (hi > lo)
        p->cell = s->reach_idx[lo + rnd32(g) % (hi - lo)];
    p->seq++;
}

/* One simulated second: every person steps and sends one packet, heard by its A strongest APs.
 * With app == NULL only the frames are generated (to measure the generator alone). */
static uint64_t run_second(trkd_app_t *app, gen_t *g, person_t *ps, uint32_t n, int64_t t0_us)
{
    uint64_t frames = 0;
    for (uint32_t i = 0; i < n; i++) {
        person_t *p = &ps[i];
        int64_t t = t0_us + (int64_t)((1000000.0 * i) / n);
        const uint16_t *top;
        trkd_tagkey_t key;
        person_step(g, p);
        top = &g->top[(size_t)p->cell * g->n_aps_heard];
        key.tag = 0x00124b0000000000ull + i;
        key.mode = 64;
        if (app)
            trkd_app_advance(app, t);
        for (uint32_t k = 0; k < g->n_aps_heard; k++) {
            uint32_t a = top[k];
            int16_t r = g->site->rss[(size_t)p->cell * g->site->n_aps + a];
            float rss =
                roundf((r == TRK_RSS_NONE ? -100.0f : (float)r / TRK_RSS_SCALE) + 4.0f * rnd_noise(g));
            if (app)
                (void)trkd_registry_frame(&app->reg, key, g->site->aps[a].id, 1, p->seq, rss, t, t);
            else
                frames += (uint64_t)(rss < 1e9f);
            frames++;
        }
    }
    return frames;
}

/* Seconds 1 .. secs-1 and the last windows' close: the steady state (callgrind
 * --toggle-collect=run_steady counts exactly this). Not inlined, so the toggle finds it. */
__attribute__((noinline)) static uint64_t run_steady(trkd_app_t *app, gen_t *g, person_t *ps, uint32_t n,
                                                     uint32_t secs, int64_t grace_us)
{
    uint64_t frames = 0;
    for (uint32_t s = 1; s < secs; s++)
        frames += run_second(app, g, ps, n, 1000000 + (int64_t)s * 1000000);
    trkd_app_advance(app, 1000000 + (int64_t)secs * 1000000 + grace_us + 1);
    return frames;
}

int main(int argc, char **argv)
{
    const char *site = NULL;
    uint32_t n = 10000, secs = 20, heard = 20;
    int quiet = 0;
    static trkd_app_t app;
    trkd_config_t cfg;
    gen_t g;
    person_t *ps;
    double c0, c1, c2, gen_cpu, w0;
    long rss0, rss1;
    uint64_t frames = 0, upd0;
    struct timespec ts;

    for (int a = 1; a < argc; a++) {
        if (!strcmp(argv[a], "--site") && a + 1 < argc)
            site = argv[++a];
        else if (!strcmp(argv[a], "--entities") && a + 1 < argc)
            n = (uint32_t)strtoul(argv[++a], NULL, 10);
        else if (!strcmp(argv[a], "--seconds") && a + 1 < argc)
            secs = (uint32_t)strtoul(argv[++a], NULL, 10);
        else if (!strcmp(argv[a], "--aps") && a + 1 < argc)
            heard = (uint32_t)strtoul(argv[++a], NULL, 10);
        else if (!strcmp(argv[a], "--quiet"))
            quiet = 1;
        else {
            fprintf(
                stderr,
                "usage: bench_trackd_scale --site FILE [--entities N] [--seconds S] [--aps A] [--quiet]\n");
            return 2;
        }
    }
    if (!site || n < 1 || n > 100000 || secs < 2 || heard < 1 || heard > MAX_HEARD) {
        fprintf(stderr, "bench_trackd_scale: --site is required; 1 <= N <= 100000, S >= 2, 1 <= A <= %d\n",
                MAX_HEARD);
        return 2;
    }
    /* The emitter's JSON goes to stdout: formatted and written, then discarded by the kernel. */
    if (!freopen("/dev/null", "w", stdout)) {
        perror("/dev/null");
        return 1;
    }
    trkd_log_set_level(TRKD_LOG_WARN);
    trkd_config_defaults(&cfg);
    snprintf(cfg.site, sizeof cfg.site, "%s", site);
    cfg.track_unknown = 1;
    cfg.max_unknown = n;
    cfg.timeout_s = 30.0;
    cfg.log_level = TRKD_LOG_WARN;
    /* 10 000 people need more than the 512 MiB default ceiling (memory_max, meant for a
     * gateway); the bench reports what they use. */
    cfg.memory_max_mb = 8192;
    rss0 = rss_kb();
    if (trkd_app_init(&app, &cfg, 1) != TRK_OK) {
        fprintf(stderr, "bench_trackd_scale: trackd init failed\n");
        return 1;
    }
    /* A virtual clock, as in a fast replay: the frames' times drive the windows. */
    app.virtual_clock = 1;
    app.now_us = 0;
    ps = calloc(n, sizeof *ps);
    if (!ps || !app.track.site || gen_init(&g, app.track.site, heard) != 0) {
        fprintf(stderr, "bench_trackd_scale: no site or no memory\n");
        return 1;
    }
    for (uint32_t i = 0; i < n; i++)
        ps[i].cell = rnd32(&g) % app.track.site->n_cells;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    w0 = (double)ts.tv_sec + ts.tv_nsec / 1e9;
    /* Second 0: every tracker is created and runs its robust start. */
    c0 = cpu_s();
    frames += run_second(&app, &g, ps, n, 1000000);
    trkd_app_advance(&app, 2000000 + (int64_t)(cfg.grace_s * 1e6) + 1);
    c1 = cpu_s();
    upd0 = app.track.updates;
    frames += run_steady(&app, &g, ps, n, secs, (int64_t)(cfg.grace_s * 1e6));
    c2 = cpu_s();
    clock_gettime(CLOCK_MONOTONIC, &ts);
    rss1 = rss_kb();
    /* The generator alone, same work without trackd, to subtract. */
    {
        double g0 = cpu_s();
        uint64_t sink = 0;
        for (uint32_t s = 1; s < secs; s++)
            sink += run_second(NULL, &g, ps, n, 0);
        gen_cpu = cpu_s() - g0;
        if (sink == 0)
            gen_cpu = 0.0;
    }
    {
        double steady = c2 - c1 - gen_cpu, per_s = steady / (secs - 1);
        uint64_t upd = app.track.updates - upd0;
        fprintf(stderr,
                "trackd end to end: %u entities at 1 Hz, %u APs heard each, %u s simulated (%.1f s wall), "
                "%" PRIu64 " frames, %" PRIu64 " tracker updates\n",
                n, g.n_aps_heard, secs, (double)ts.tv_sec + ts.tv_nsec / 1e9 - w0, frames, app.track.updates);
        fprintf(stderr, "  first second (robust starts): %.2f CPU s\n", c1 - c0);
        fprintf(stderr,
                "  steady state: %.3f CPU s per simulated second = %.0f %% of one core at real time "
                "(frame generation, %.3f s/s, subtracted)\n",
                per_s, 100.0 * per_s, gen_cpu / (secs - 1));
        fprintf(stderr,
                "  %.0f updates/s of CPU, %.1f us per update end to end (aggregation + tracker + JSON); "
                "steady updates: %" PRIu64 "\n",
                per_s > 0 ? (double)upd / steady : 0.0, upd ? 1e6 * steady / (double)upd : 0.0, upd);
        trkd_budget_t b;
        const trkd_aggpool_t *pool = &app.reg.pool;
        trkd_budget_compute(&cfg, app.track.entity_size, app.track.body_size, &b);
        fprintf(stderr,
                "  memory: RSS +%.1f MiB = %.1f KiB per entity (registry entity %zu B, tracker %zu B, "
                "site and scratch shared)\n",
                (rss1 - rss0) / 1024.0, (double)(rss1 - rss0) / n, sizeof(trkd_entity_t),
                app.track.tracker_size);
        fprintf(stderr,
                "  bound (--check-config): registry %.1f MiB + trackers %.1f MiB = %.1f KiB per entity; "
                "window pool %u sums (%.1f MiB), at most %u in use, %" PRIu64 " refused\n",
                b.registry / 1048576.0, b.trackers / 1048576.0,
                (double)(b.registry + b.trackers) / 1024.0 / n, pool->n_blocks * TRKD_AGG_BLOCK,
                trkd_aggpool_mem(pool->n_blocks, pool->pkt != NULL) / 1048576.0,
                (pool->n_blocks - pool->min_free) * TRKD_AGG_BLOCK, pool->n_full);
        if (!quiet)
            fprintf(stderr,
                    "  registry: %" PRIu64 " frames used, %" PRIu64 " late, %" PRIu64 " duplicate, "
                    "%" PRIu64 " unknown_full, %" PRIu64 " windows\n",
                    app.reg.stats.used, app.reg.stats.late, app.reg.stats.duplicate,
                    app.reg.stats.unknown_full, app.reg.stats.windows);
    }
    trkd_app_finish(&app);
    trkd_app_free(&app);
    free(g.top);
    free(ps);
    return 0;
}
