/* track-site: compile a site JSON into a compiled site file, inspect it, export CSV. */
#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "siteload.h"
#include "trk/compile.h"
#include "trk/radio.h"
#include "trk/sitefile.h"
#include "errbuf.h"

static void prv_usage(FILE *f)
{
    fputs("usage:\n"
          "  track-site compile SITE.json -o OUT.site [--cell M] [--model NAME]\n"
          "  track-site info FILE.site\n"
          "  track-site export FILE.site [--cells CELLS.csv] [--rss RSS.csv [--ap ID]] [--floor F]\n"
          "  track-site rss FILE.site --ap ID X Y [Z]\n"
          "models: free_space seed_two_slope tgn multi_wall dominant_path survey\n",
          f);
}

static double prv_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

/* The radio parameters the map was built with, per AP: the site's reference level (RSS at
 * d0) and slope, or the survey fit, and the AP's offset (docs/site-format.md, presets). The
 * "reads as" level is what a reading of this AP at 1 m should be: ref - offset_db, since
 * the offset is added to readings before they meet the map. */
static void prv_print_ap_params(const trk_site_t *s)
{
    const trk_plan_t *p = s->plan;
    const trk_ap_fit_t *fit = s->aux ? s->aux->fit : NULL;
    float ref = p->radio.tx_dbm - p->radio.pl0_db;
    uint32_t a;
    printf("radio        tx %.2f dBm, pl0 %.2f dB at %.2f m, gamma %.2f: reference level %.2f dBm "
           "at %.2f m\n",
           (double)p->radio.tx_dbm, (double)p->radio.pl0_db, (double)p->radio.d0_m, (double)p->radio.gamma,
           (double)ref, (double)p->radio.d0_m);
    for (a = 0; a < s->n_aps; a++) {
        const trk_ap_t *ap = &s->aps[a];
        float r = ref, g = p->radio.gamma;
        if (fit && fit[a].n_used > 0) {
            r = p->radio.tx_dbm - fit[a].pl0_db;
            g = fit[a].gamma;
        }
        printf("ap %-9" PRIu32 " (%.2f, %.2f, %.2f) floor %u: ref %.2f dBm, gamma %.2f, offset %+.2f dB, "
               "reads %.2f dBm at 1 m",
               ap->id, (double)ap->x, (double)ap->y, (double)ap->z, (unsigned)ap->floor, (double)r, (double)g,
               (double)ap->offset_db, (double)(r - ap->offset_db));
        if (fit && fit[a].n_used)
            printf("; survey fit over %" PRIu32 " points, rmse %.2f dB\n", fit[a].n_used,
                   (double)fit[a].rmse_db);
        else if (fit)
            printf("; survey: no point heard it (site defaults)\n");
        else
            printf("\n");
    }
}

/* One floor: its grid, what is on it, and the slab under it. */
static void prv_print_floor(const trk_site_t *s, uint32_t f)
{
    const trk_plan_t *p = s->plan;
    uint32_t c, n_cells = 0, n_rooms = 0, n_aps = 0, i;
    for (c = 0; c < s->n_cells; c++)
        n_cells += s->cells[c].floor == f && !(s->cells[c].flags & TRK_CELL_TRANSIT);
    for (i = 0; i < s->n_rooms; i++)
        n_rooms += s->rooms[i].floor == f;
    for (i = 0; i < s->n_aps; i++)
        n_aps += s->aps[i].floor == f;
    printf("floor %-6" PRIu32 " '%s' z %.2f m, grid %" PRIu32 " x %" PRIu32 " at (%.2f, %.2f): %" PRIu32
           " cells, %" PRIu32 " rooms, %" PRIu32 " APs",
           f, s->floors[f].name, (double)s->floors[f].z_m, s->floors[f].nx, s->floors[f].ny,
           (double)s->floors[f].x0, (double)s->floors[f].y0, n_cells, n_rooms, n_aps);
    if (f > 0)
        printf(", slab below %.1f dB",
               (double)(p->slab_loss_db ? p->slab_loss_db[f] : p->radio.floor_loss_db));
    printf("\n");
}

static void prv_print_connector(const trk_site_t *s, const trk_connector_t *c)
{
    printf("connector    %s (%s): '%s' (%.2f, %.2f) cell %" PRIu32 " -> '%s' (%.2f, %.2f) cell %" PRIu32
           ", %.1f s = %" PRIu32 " updates (%" PRIu32 " transit cells)\n",
           c->name, c->kind == TRK_CONNECTOR_LIFT ? "lift" : "stairs", s->floors[c->floor_a].name,
           (double)c->a.x, (double)c->a.y, c->cell_a, s->floors[c->floor_b].name, (double)c->b.x,
           (double)c->b.y, c->cell_b, (double)c->travel_s, c->n_cells + 1u, c->n_cells);
}

static void prv_print_tables(const trk_site_t *s, size_t file_bytes)
{
    const trk_plan_t *p = s->plan;
    size_t cells = (size_t)s->n_cells * sizeof(trk_cell_t);
    size_t rss = (size_t)s->n_cells * s->n_aps * sizeof(int16_t);
    size_t roff = ((size_t)s->n_cells + 1) * 4, ridx = (size_t)s->n_reach * 4;
    size_t gmap = (size_t)s->grid_map_len * 4;
    uint32_t f;

    printf("cells        %" PRIu32 " (cell %.2f m)\n", s->n_cells, (double)s->cell_size_m);
    for (f = 0; f < s->n_floors; f++)
        prv_print_floor(s, f);
    for (f = 0; f < p->n_connectors; f++)
        prv_print_connector(s, &p->connectors[f]);
    printf("aps          %u\n", (unsigned)s->n_aps);
    printf("rooms        %u\n", (unsigned)s->n_rooms);
    printf("ap sets     ");
    for (f = 0; f < p->n_apsets; f++)
        printf(" %s(%" PRIu32 ")", p->apsets[f].name, p->apsets[f].count);
    printf("\n");
    printf("geometry     %" PRIu32 " walls, %" PRIu32 " doors, %" PRIu32 " obstacles, %" PRIu32
           " materials\n",
           p->n_walls, p->n_doors, p->n_obstacles, p->n_materials);
    printf("radio model  %s\n", trk_radio_model_name(p->radio.model));
    prv_print_ap_params(s);
    printf("reach        step %.2f m (vmax %.2f m/s x dt %.2f s), %" PRIu32 " entries, %.1f per cell\n",
           (double)s->step_m, (double)p->grid.vmax_mps, (double)s->dt_s, s->n_reach,
           s->n_cells ? (double)s->n_reach / s->n_cells : 0.0);
    printf("table bytes  cells %zu, rss %zu, reach_off %zu, reach_idx %zu, grid_map %zu, "
           "total %zu\n",
           cells, rss, roff, ridx, gmap, cells + rss + roff + ridx + gmap);
    if (file_bytes)
        printf("file bytes   %zu\n", file_bytes);
}

static int prv_load_site_file(const char *path, void **buf, trk_site_store_t *store)
{
    FILE *f = fopen(path, "rb");
    long n;
    trk_status_t st;
    size_t got;
    if (!f) {
        fprintf(stderr, "track-site: %s: cannot open: %s\n", path, strerror(errno));
        return -1;
    }
    if (fseek(f, 0, SEEK_END) != 0 || (n = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0) {
        fprintf(stderr, "track-site: %s: cannot read\n", path);
        fclose(f);
        return -1;
    }
    *buf = malloc(n ? (size_t)n : 1); /* malloc memory satisfies the 8-byte alignment */
    if (!*buf) {
        fclose(f);
        return -1;
    }
    got = fread(*buf, 1, (size_t)n, f);
    fclose(f);
    st = trk_sitefile_load(*buf, got, store);
    switch (st) {
    case TRK_OK: return 0;
    case TRK_E_FORMAT:
        fprintf(stderr,
                "track-site: %s: not a valid compiled site file (bad magic or "
                "inconsistent sections)\n",
                path);
        break;
    case TRK_E_VERSION:
        fprintf(stderr,
                "track-site: %s: unsupported site file version %u.%u (this build "
                "reads %u.x)\n",
                path, (unsigned)((unsigned char *)*buf)[8], (unsigned)((unsigned char *)*buf)[10],
                TRK_SITEFILE_VERSION_MAJOR);
        break;
    case TRK_E_CHECKSUM: fprintf(stderr, "track-site: %s: checksum mismatch (file corrupted)\n", path); break;
    case TRK_E_NOMEM: fprintf(stderr, "track-site: %s: truncated (%zu bytes)\n", path, got); break;
    default: fprintf(stderr, "track-site: %s: %s\n", path, trk_status_str(st)); break;
    }
    free(*buf);
    *buf = NULL;
    return -1;
}

static int prv_cmd_compile(int argc, char **argv)
{
    const char *in = NULL, *out = NULL, *model = NULL;
    double cell = 0;
    char err[TRKD_ERR_MAX] = "";
    trkd_site_plan_t sp;
    trk_site_store_t store;
    trk_compile_stats_t stats;
    size_t need, fbytes;
    void *ws, *fbuf;
    trk_status_t st;
    double t0, t1;
    int i;
    FILE *f;

    for (i = 0; i < argc; i++) {
        if (strcmp(argv[i], "-o") == 0 && i + 1 < argc)
            out = argv[++i];
        else if (strcmp(argv[i], "--cell") == 0 && i + 1 < argc)
            cell = atof(argv[++i]);
        else if (strcmp(argv[i], "--model") == 0 && i + 1 < argc)
            model = argv[++i];
        else if (argv[i][0] != '-' && !in)
            in = argv[i];
        else {
            prv_usage(stderr);
            return 2;
        }
    }
    if (!in || !out) {
        prv_usage(stderr);
        return 2;
    }
    st = trkd_site_load(in, &sp, err, sizeof err);
    if (st != TRK_OK) {
        fprintf(stderr, "track-site: %s\n", err);
        trkd_site_plan_free(&sp);
        return 1;
    }
    if (cell > 0)
        sp.plan.grid.cell_m = (float)cell;
    if (model && trk_radio_model_parse(model, &sp.plan.radio.model) != TRK_OK) {
        fprintf(stderr, "track-site: unknown model '%s'\n", model);
        trkd_site_plan_free(&sp);
        return 2;
    }
    if (sp.plan.radio.model == TRK_RADIO_SURVEY && !sp.plan.survey) {
        fprintf(stderr, "track-site: %s: model 'survey' needs a 'survey' section\n", in);
        trkd_site_plan_free(&sp);
        return 1;
    }
    t0 = prv_now_s();
    st = trk_site_compile_size(&sp.plan, &need);
    if (st != TRK_OK) {
        const char *what = "";
        trk_plan_check(&sp.plan, &what);
        fprintf(stderr, "track-site: %s: cannot compile: %s (%s)\n", in, trk_status_str(st), what);
        trkd_site_plan_free(&sp);
        return 1;
    }
    ws = malloc(need ? need : 8);
    if (!ws) {
        fprintf(stderr, "track-site: out of memory (%zu bytes)\n", need);
        trkd_site_plan_free(&sp);
        return 1;
    }
    st = trk_site_compile(&sp.plan, ws, need, &store, &stats);
    t1 = prv_now_s();
    if (st != TRK_OK) {
        if (stats.bad_connector)
            fprintf(stderr, "track-site: %s: connector '%s': an end is not on a walkable cell of its floor\n",
                    in, sp.plan.connectors[stats.bad_connector - 1].name);
        else
            fprintf(stderr, "track-site: %s: compile failed: %s\n", in, trk_status_str(st));
        free(ws);
        trkd_site_plan_free(&sp);
        return 1;
    }
    trk_sitefile_size(&store.site, &fbytes);
    fbuf = malloc(fbytes);
    if (!fbuf || trk_sitefile_write(&store.site, fbuf, fbytes, NULL) != TRK_OK) {
        fprintf(stderr, "track-site: cannot serialise the site\n");
        free(fbuf);
        free(ws);
        trkd_site_plan_free(&sp);
        return 1;
    }
    f = fopen(out, "wb");
    if (!f || fwrite(fbuf, 1, fbytes, f) != fbytes || fclose(f) != 0) {
        fprintf(stderr, "track-site: %s: cannot write: %s\n", out, strerror(errno));
        free(fbuf);
        free(ws);
        trkd_site_plan_free(&sp);
        return 1;
    }
    printf("site         %s (%s)\n", sp.name[0] ? sp.name : "-", in);
    prv_print_tables(&store.site, fbytes);
    printf("workspace    %zu bytes\n", need);
    printf("build time   %.3f s\n", t1 - t0);
    printf("wrote        %s\n", out);
    free(fbuf);
    free(ws);
    trkd_site_plan_free(&sp);
    return 0;
}

static int prv_cmd_info(int argc, char **argv)
{
    trk_site_store_t store;
    void *buf;
    size_t fbytes = 0;
    if (argc != 1) {
        prv_usage(stderr);
        return 2;
    }
    if (prv_load_site_file(argv[0], &buf, &store) != 0)
        return 1;
    trk_sitefile_size(&store.site, &fbytes);
    printf("file         %s (format %u.%u)\n", argv[0], TRK_SITEFILE_VERSION_MAJOR,
           (unsigned)((unsigned char *)buf)[10]);
    prv_print_tables(&store.site, fbytes);
    free(buf);
    return 0;
}

static int prv_parse_ap(const trk_site_t *s, const char *arg, uint32_t *index)
{
    char *end;
    unsigned long id = strtoul(arg, &end, 10);
    if (end == arg || *end || trk_site_ap_index(s, (uint32_t)id, index) != TRK_OK) {
        fprintf(stderr, "track-site: unknown AP id '%s'\n", arg);
        return -1;
    }
    return 0;
}

/* --floor: an index or a floor's name. */
static int prv_parse_floor(const trk_site_t *s, const char *arg, uint32_t *out)
{
    char *end;
    unsigned long v = strtoul(arg, &end, 10);
    uint32_t f;
    if (end != arg && *end == '\0' && v < s->n_floors) {
        *out = (uint32_t)v;
        return 0;
    }
    for (f = 0; f < s->n_floors; f++)
        if (strcmp(s->floors[f].name, arg) == 0) {
            *out = f;
            return 0;
        }
    fprintf(stderr, "track-site: --floor %s: no such floor (0..%u or a floor name)\n", arg,
            (unsigned)s->n_floors - 1u);
    return -1;
}

/* The connector a transit cell belongs to, "" for a floor's cell. */
static const char *prv_connector_of(const trk_site_t *s, uint32_t c)
{
    uint32_t i;
    if (!(s->cells[c].flags & TRK_CELL_TRANSIT))
        return "";
    for (i = 0; i < s->plan->n_connectors; i++) {
        const trk_connector_t *k = &s->plan->connectors[i];
        if (c >= k->first_cell && c < k->first_cell + k->n_cells)
            return k->name;
    }
    return "";
}

static int prv_cmd_export(int argc, char **argv)
{
    const char *file = NULL, *cells = NULL, *rss = NULL, *ap = NULL, *floor_arg = NULL;
    trk_site_store_t store;
    const trk_site_t *s;
    void *buf;
    uint32_t c, a, a0 = 0, a1, only = 0, fl = UINT32_MAX;
    int i, rc = 0;
    for (i = 0; i < argc; i++) {
        if (strcmp(argv[i], "--cells") == 0 && i + 1 < argc)
            cells = argv[++i];
        else if (strcmp(argv[i], "--floor") == 0 && i + 1 < argc)
            floor_arg = argv[++i];
        else if (strcmp(argv[i], "--rss") == 0 && i + 1 < argc)
            rss = argv[++i];
        else if (strcmp(argv[i], "--ap") == 0 && i + 1 < argc)
            ap = argv[++i];
        else if (argv[i][0] != '-' && !file)
            file = argv[i];
        else {
            prv_usage(stderr);
            return 2;
        }
    }
    if (!file || (!cells && !rss)) {
        prv_usage(stderr);
        return 2;
    }
    if (prv_load_site_file(file, &buf, &store) != 0)
        return 1;
    s = &store.site;
    a1 = s->n_aps;
    if (floor_arg && prv_parse_floor(s, floor_arg, &fl) != 0) {
        free(buf);
        return 1;
    }
    if (ap) {
        if (prv_parse_ap(s, ap, &only) != 0) {
            free(buf);
            return 1;
        }
        a0 = only;
        a1 = only + 1;
    }
    if (cells) {
        FILE *f = strcmp(cells, "-") ? fopen(cells, "w") : stdout;
        if (!f) {
            fprintf(stderr, "track-site: %s: %s\n", cells, strerror(errno));
            free(buf);
            return 1;
        }
        fprintf(f, "cell,x,y,floor,room,room_name,reach,connector\n");
        for (c = 0; c < s->n_cells; c++) {
            const trk_cell_t *e = &s->cells[c];
            if (fl != UINT32_MAX && e->floor != fl)
                continue;
            fprintf(f, "%" PRIu32 ",%.3f,%.3f,%u,%d,%s,%" PRIu32 ",%s\n", c, (double)e->x, (double)e->y,
                    (unsigned)e->floor, e->room == TRK_ROOM_NONE ? -1 : e->room,
                    e->room == TRK_ROOM_NONE ? "" : s->rooms[e->room].name,
                    s->reach_off[c + 1] - s->reach_off[c], prv_connector_of(s, c));
        }
        if (f != stdout && fclose(f) != 0)
            rc = 1;
    }
    if (rss) {
        FILE *f = strcmp(rss, "-") ? fopen(rss, "w") : stdout;
        if (!f) {
            fprintf(stderr, "track-site: %s: %s\n", rss, strerror(errno));
            free(buf);
            return 1;
        }
        fprintf(f, "cell,x,y,floor,ap,rss_dbm\n");
        for (c = 0; c < s->n_cells; c++) {
            if (fl != UINT32_MAX && s->cells[c].floor != fl)
                continue;
            for (a = a0; a < a1; a++) {
                int16_t v = trk_site_rss_raw(s, c, (uint16_t)a);
                if (v == TRK_RSS_NONE)
                    continue;
                fprintf(f, "%" PRIu32 ",%.3f,%.3f,%u,%" PRIu32 ",%.2f\n", c, (double)s->cells[c].x,
                        (double)s->cells[c].y, (unsigned)s->cells[c].floor, s->aps[a].id,
                        v / (double)TRK_RSS_SCALE);
            }
        }
        if (f != stdout && fclose(f) != 0)
            rc = 1;
    }
    free(buf);
    return rc;
}

static int prv_cmd_rss(int argc, char **argv)
{
    trk_site_store_t store;
    void *buf;
    uint32_t a;
    float v;
    double z;
    if (argc < 5 || strcmp(argv[1], "--ap") != 0) {
        prv_usage(stderr);
        return 2;
    }
    if (prv_load_site_file(argv[0], &buf, &store) != 0)
        return 1;
    if (prv_parse_ap(&store.site, argv[2], &a) != 0) {
        free(buf);
        return 1;
    }
    z = argc > 5 ? atof(argv[5]) : (double)store.plan.radio.rx_height_m;
    if (trk_site_model_rss(&store.site, a, (float)atof(argv[3]), (float)atof(argv[4]), (float)z, 0, &v) !=
        TRK_OK) {
        fprintf(stderr, "track-site: cannot evaluate the model\n");
        free(buf);
        return 1;
    }
    printf("%.2f\n", (double)v);
    free(buf);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        prv_usage(stderr);
        return 2;
    }
    if (strcmp(argv[1], "compile") == 0)
        return prv_cmd_compile(argc - 2, argv + 2);
    if (strcmp(argv[1], "info") == 0)
        return prv_cmd_info(argc - 2, argv + 2);
    if (strcmp(argv[1], "export") == 0)
        return prv_cmd_export(argc - 2, argv + 2);
    if (strcmp(argv[1], "rss") == 0)
        return prv_cmd_rss(argc - 2, argv + 2);
    if (strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "--help") == 0) {
        prv_usage(stdout);
        return 0;
    }
    prv_usage(stderr);
    return 2;
}
