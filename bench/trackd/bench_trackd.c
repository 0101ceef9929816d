/* bench_trackd: replay throughput and resident memory of the real trackd binary with 100
 * entities tracked at once (trkd-gen-capture's crowd scenarios: 100 people, one tag each,
 * 60 s, 10 packets/s), on a virtual clock (--speed fast).
 *
 *   bench_trackd [RUNS]        (default 3 runs per case)
 *
 * Cases: the test site (tests/trackd/site.json: 72 cells, 4 APs; four sensniff ports) and,
 * when it compiles, the example office (examples/office: one node line carrying every AP).
 * Per run: wall time (CLOCK_MONOTONIC around posix_spawn .. wait4), frames decoded (the
 * sources' counters trackd logs at the end), positions, the capture's simulated time span,
 * and the child's peak RSS (wait4's ru_maxrss). Prints numbers only. */
#include <fcntl.h>
#include <inttypes.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

extern char **environ;

typedef struct {
    double wall_s;
    uint64_t frames, positions;
    long maxrss_kb;
    unsigned entities; /* distinct entities with a position */
} run_t;

static double mono_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec / 1e9;
}

/* Runs argv with stdout/stderr to files; returns the exit status (-1 if it did not run). */
static int run(char *const argv[], const char *out, const char *err, struct rusage *ru)
{
    posix_spawn_file_actions_t fa;
    pid_t pid;
    int status = 0;

    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (posix_spawn(&pid, argv[0], &fa, NULL, argv, environ) != 0) {
        posix_spawn_file_actions_destroy(&fa);
        return -1;
    }
    posix_spawn_file_actions_destroy(&fa);
    if (wait4(pid, &status, 0, ru) != pid)
        return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

static int exists(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 && st.st_size > 0;
}

/* First and last record times of a capture [s]: the simulated span. */
static double capture_span_s(const char *path)
{
    FILE *f = fopen(path, "r");
    char line[8192];
    double first = -1, last = -1, t;

    if (!f)
        return 0;
    while (fgets(line, sizeof line, f)) {
        if (line[0] == '#' || sscanf(line, "%lf", &t) != 1)
            continue;
        if (first < 0)
            first = t;
        last = t;
    }
    fclose(f);
    return first < 0 ? 0 : last - first;
}

/* Sums "N frames" of the source counter lines; positions from the aggregator line. */
static void parse_log(const char *path, run_t *r)
{
    FILE *f = fopen(path, "r");
    char line[2048];

    if (!f)
        return;
    while (fgets(line, sizeof line, f)) {
        const char *p = strstr(line, " bytes, ");
        uint64_t n;
        if (p && sscanf(p, " bytes, %" SCNu64 " frames", &n) == 1)
            r->frames += n;
        p = strstr(line, " windows; ");
        if (p && sscanf(p, " windows; %" SCNu64 " positions", &n) == 1)
            r->positions = n;
    }
    fclose(f);
}

/* Distinct "entity" values of the POSITION lines (at most 4096 tracked). */
static unsigned count_entities(const char *path)
{
    static char seen[4096][64];
    unsigned n = 0;
    char line[2048];
    FILE *f = fopen(path, "r");

    if (!f)
        return 0;
    while (fgets(line, sizeof line, f)) {
        const char *p = strstr(line, "\"class\":\"POSITION\",\"entity\":\"");
        char name[64];
        size_t len;
        unsigned i;
        if (!p)
            continue;
        p += strlen("\"class\":\"POSITION\",\"entity\":\"");
        len = strcspn(p, "\"");
        if (len >= sizeof name)
            continue;
        memcpy(name, p, len);
        name[len] = '\0';
        for (i = 0; i < n && strcmp(seen[i], name) != 0; i++) {
        }
        if (i == n && n < 4096)
            snprintf(seen[n++], sizeof seen[0], "%s", name);
    }
    fclose(f);
    return n;
}

static int cmp_run(const void *a, const void *b)
{
    double x = ((const run_t *)a)->wall_s, y = ((const run_t *)b)->wall_s;
    return x < y ? -1 : x > y;
}

static void bench_case(const char *title, const char *site_json, const char *scenario, int runs)
{
    char site[1024], cap[1024], cfg[1024], out[1024], err[1024], json[1024], scen[64];
    run_t r[16];
    double span;
    struct rusage ru;
    FILE *f;

    snprintf(json, sizeof json, "%s", site_json);
    snprintf(scen, sizeof scen, "%s", scenario);
    snprintf(site, sizeof site, "%s/%s.site", TRKD_BENCH_WORK, scenario);
    snprintf(cap, sizeof cap, "%s/%s.trkcap", TRKD_BENCH_WORK, scenario);
    snprintf(cfg, sizeof cfg, "%s/%s.yaml", TRKD_BENCH_WORK, scenario);
    snprintf(out, sizeof out, "%s/%s.out", TRKD_BENCH_WORK, scenario);
    snprintf(err, sizeof err, "%s/%s.err", TRKD_BENCH_WORK, scenario);
    if (!exists(site)) {
        char *argv[] = {TRKD_BENCH_SITE_TOOL, "compile", json, "-o", site, NULL};
        if (run(argv, "/dev/null", err, &ru) != 0) {
            printf("%s: cannot compile %s (see %s)\n", title, site_json, err);
            return;
        }
    }
    if (!exists(cap)) {
        char *argv[] = {TRKD_BENCH_GEN, site, scen, cap, NULL};
        if (run(argv, "/dev/null", err, &ru) != 0) {
            printf("%s: trkd-gen-capture failed (see %s)\n", title, err);
            return;
        }
    }
    /* The crowd's tags are in no config: every one becomes an entity of its own. */
    f = fopen(cfg, "w");
    if (!f) {
        printf("%s: cannot write %s\n", title, cfg);
        return;
    }
    fprintf(f,
            "sources: [{name: replay, type: replay, path: %s.trkcap}]\n"
            "unknown_tags: {track: true, max: 200}\nlog: {level: info}\n",
            scenario);
    fclose(f);
    span = capture_span_s(cap);
    for (int i = 0; i < runs; i++) {
        char *argv[] = {TRKD_BENCH_TRACKD, "-c", cfg, "--site", site, NULL};
        double t0 = mono_s();
        int rc = run(argv, out, err, &ru);
        memset(&r[i], 0, sizeof r[i]);
        r[i].wall_s = mono_s() - t0;
        if (rc != 0) {
            printf("%s: trackd exited with %d (see %s)\n", title, rc, err);
            return;
        }
        r[i].maxrss_kb = ru.ru_maxrss;
        parse_log(err, &r[i]);
        r[i].entities = count_entities(out);
    }
    printf("%s: capture %s, %.1f s simulated\n", title, cap, span);
    printf("  %-4s %10s %8s %12s %16s %12s %10s %9s\n", "run", "frames", "wall s", "frames/s",
           "sim h / wall s", "positions", "entities", "maxRSS MB");
    for (int i = 0; i < runs; i++)
        printf("  %-4d %10" PRIu64 " %8.3f %12.0f %16.3f %12" PRIu64 " %10u %9.1f\n", i + 1, r[i].frames,
               r[i].wall_s, (double)r[i].frames / r[i].wall_s, span / 3600.0 / r[i].wall_s, r[i].positions,
               r[i].entities, r[i].maxrss_kb / 1024.0);
    qsort(r, (size_t)runs, sizeof r[0], cmp_run);
    printf("  median: %.0f frames/s, %.3f simulated hours (%.0f s) per wall second, peak RSS %.1f MB\n",
           (double)r[runs / 2].frames / r[runs / 2].wall_s, span / 3600.0 / r[runs / 2].wall_s,
           span / r[runs / 2].wall_s, r[runs / 2].maxrss_kb / 1024.0);
}

int main(int argc, char **argv)
{
    int runs = argc > 1 ? atoi(argv[1]) : 3;

    if (runs < 1 || runs > 16) {
        fprintf(stderr, "usage: bench_trackd [RUNS 1..16]\n");
        return 2;
    }
    bench_case("test site (72 cells, 4 APs), 4 sensniff ports", TRKD_BENCH_TEST_SITE, "crowd", runs);
    bench_case("examples/office, 1 node line", TRKD_BENCH_OFFICE, "crowd-node", runs);
    /* issue 15 item 4: 1 h x 3 people x every AP (57) x 10 packets/s, target <= 2 s wall */
    bench_case("examples/office, 1 h x 3 people x 57 APs, 1 node line", TRKD_BENCH_OFFICE, "hour3", runs);
    return 0;
}
