/* Site compile benchmark: compile time (wall and process CPU, the latter being stable on a
 * shared machine) and table bytes of the example office at grid
 * 0.2 / 0.5 / 1 / 2 m (and each radio model at 1 m). Prints a table; no assertions.
 *   bench_site [SITE.json]   (default: examples/office/office.json) */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "siteload.h"
#include "trk/compile.h"
#include "trk/sitefile.h"

#ifndef TRK_BENCH_OFFICE
#define TRK_BENCH_OFFICE "examples/office/office.json"
#endif

static double now_s(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

static int run(trkd_site_plan_t *sp, float cell, uint32_t model)
{
    trk_site_store_t st;
    trk_compile_stats_t cs;
    size_t need, fbytes = 0;
    void *ws;
    double t0, t1, c0, c1;
    sp->plan.grid.cell_m = cell;
    sp->plan.radio.model = model;
    t0 = now_s(CLOCK_MONOTONIC);
    c0 = now_s(CLOCK_PROCESS_CPUTIME_ID);
    if (trk_site_compile_size(&sp->plan, &need) != TRK_OK)
        return -1;
    ws = malloc(need);
    if (!ws || trk_site_compile(&sp->plan, ws, need, &st, &cs) != TRK_OK) {
        free(ws);
        return -1;
    }
    t1 = now_s(CLOCK_MONOTONIC);
    c1 = now_s(CLOCK_PROCESS_CPUTIME_ID);
    trk_sitefile_size(&st.site, &fbytes);
    printf("%6.2f  %-15s %8u %10u %6.1f %11zu %11zu %11zu %11zu %8.3f %8.3f\n", (double)cell,
           trk_radio_model_name(model), (unsigned)cs.n_cells, (unsigned)cs.n_reach,
           cs.n_cells ? (double)cs.n_reach / cs.n_cells : 0.0, (size_t)cs.n_cells * st.site.n_aps * 2u,
           ((size_t)cs.n_cells + 1 + cs.n_reach) * 4u, cs.table_bytes, fbytes, t1 - t0, c1 - c0);
    free(ws);
    return 0;
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : TRK_BENCH_OFFICE;
    static const float cells[4] = {0.2f, 0.5f, 1.0f, 2.0f};
    trkd_site_plan_t sp;
    char err[512];
    uint32_t model, m;
    int i;
    if (trkd_site_load(path, &sp, err, sizeof err) != TRK_OK) {
        fprintf(stderr, "bench_site: %s\n", err);
        return 1;
    }
    model = sp.plan.radio.model;
    printf("site %s: %u APs, %u walls, %u doors\n", path, (unsigned)sp.plan.n_aps, (unsigned)sp.plan.n_walls,
           (unsigned)sp.plan.n_doors);
    printf("%6s  %-15s %8s %10s %6s %11s %11s %11s %11s %8s %8s\n", "cell_m", "model", "cells", "reach",
           "/cell", "rss_B", "reach_B", "tables_B", "file_B", "wall_s", "cpu_s");
    for (i = 0; i < 4; i++)
        if (run(&sp, cells[i], model) != 0)
            fprintf(stderr, "bench_site: compile failed at %.1f m\n", (double)cells[i]);
    for (m = TRK_RADIO_FREE_SPACE; m <= TRK_RADIO_DOMINANT_PATH; m++)
        if (m != model && run(&sp, 1.0f, m) != 0)
            fprintf(stderr, "bench_site: compile failed for %s\n", trk_radio_model_name(m));
    trkd_site_plan_free(&sp);
    return 0;
}
