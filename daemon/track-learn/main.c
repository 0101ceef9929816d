/* track-learn: unsupervised radio map learning offline (docs/learning.md).
 *
 *   track-learn learn --site SITE (--log LOG.csv | --capture CAP)... -o OUT [options]
 *   track-learn n2n --site SITE (--log LOG.csv | --capture CAP)... -o OUT
 *   track-learn info FILE
 *
 * The learning, validation and file writing are trackd's learning module (daemon/learn), so
 * the offline tool and the daemon decide the same way. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "input.h"
#include "n2n.h"
#include "relearn.h"
#include "siteload.h"
#include "trka/tag.h"
#include "trk/compile.h"
#include "trk/sitefile.h"
#include "errbuf.h"

#define MAX_INPUTS 64

enum { EXIT_REJECTED = 2, EXIT_NODATA = 3 };

typedef struct site_in {
    void *buf;
    trkd_site_plan_t plan;
    int have_plan;
    trk_site_store_t store;
    uint32_t crc;
} site_in_t;

static void prv_usage(FILE *f)
{
    fputs("usage: track-learn learn --site SITE (--log LOG.csv | --capture CAPTURE)... -o OUT\n"
          "                         [--calib none|shift|linear] [--sensitivity DBM] [--window S]\n"
          "                         [--iter N] [--tol DB] [--min-samples N] [--paths N] [--lag N]\n"
          "                         [--strongest N] [--chunk S] [--holdback-every N]\n"
          "                         [--min-gain F] [--zone M] [--tag TAG]... [--force] [--offsets]\n"
          "                         [--combine mean|max_per_packet] [--packet-gap S] [--nodes]\n"
          "       track-learn calib --site SITE (--log LOG.csv | --capture CAPTURE)...\n"
          "                         [--sensitivity DBM] [--strongest N] [--window S] [--tag TAG]...\n"
          "                         [--combine mean|max_per_packet] [--packet-gap S] [--nodes]\n"
          "       track-learn n2n --site SITE (--log LOG.csv | --capture CAPTURE)... -o OUT\n"
          "       track-learn info FILE\n"
          "Learns per-zone, per-AP offsets from unlabeled data (seed ch. 4) and writes a learned\n"
          "site file with its provenance. Zones are the rooms, and squares of --zone M metres\n"
          "(default 4, 0 = off) for the cells outside any room (docs/learning.md). The learned\n"
          "file carries the provenance. Exit: 0 written, 1 error, 2 rejected by validation,\n"
          "3 too little data. `calib` prints each tag's histogram self-calibration (seed\n"
          "eq. 4.6 shift and the linear variant) as CSV. `n2n` fits each AP's level and slope\n"
          "from node-to-node frames (tag address = a node's AP id), prints the fits as CSV and\n"
          "writes the corrected map as a site file (exit 3: nothing to fit). With --nodes, `learn`\n"
          "and `calib` leave node-to-node frames out (as trackd's calibration.node_reports does;\n"
          "without it a tag whose address equals a node id is an ordinary tag).\n",
          f);
}

static int prv_ends_with(const char *s, const char *suf)
{
    size_t a = strlen(s), b = strlen(suf);
    return a >= b && strcmp(s + a - b, suf) == 0;
}

static void *prv_slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    long sz;
    void *b;
    if (!f)
        return NULL;
    if (fseek(f, 0, SEEK_END) != 0 || (sz = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0) {
        fclose(f);
        return NULL;
    }
    b = malloc(sz > 0 ? (size_t)sz : 1); /* malloc memory is 8-byte aligned */
    if (b && fread(b, 1, (size_t)sz, f) != (size_t)sz) {
        free(b);
        b = NULL;
    }
    fclose(f);
    *len = (size_t)sz;
    return b;
}

static int prv_load_site(const char *path, site_in_t *s)
{
    char err[TRKD_ERR_MAX];
    trk_status_t st;
    memset(s, 0, sizeof *s);
    if (prv_ends_with(path, ".json") || prv_ends_with(path, ".yaml") || prv_ends_with(path, ".yml")) {
        size_t need = 0;
        st = trkd_site_load(path, &s->plan, err, sizeof err);
        if (st != TRK_OK) {
            fprintf(stderr, "track-learn: %s\n", err);
            return -1;
        }
        s->have_plan = 1;
        st = trk_site_compile_size(&s->plan.plan, &need);
        if (st == TRK_OK && !(s->buf = malloc(need)))
            st = TRK_E_NOMEM;
        if (st == TRK_OK)
            st = trk_site_compile(&s->plan.plan, s->buf, need, &s->store, NULL);
    } else {
        size_t len = 0;
        s->buf = prv_slurp(path, &len);
        if (!s->buf) {
            fprintf(stderr, "track-learn: %s: %s\n", path, strerror(errno));
            return -1;
        }
        st = trk_sitefile_load(s->buf, len, &s->store);
        if (st == TRK_OK && len >= 16)
            s->crc = (uint32_t)((const unsigned char *)s->buf)[12] |
                     (uint32_t)((const unsigned char *)s->buf)[13] << 8 |
                     (uint32_t)((const unsigned char *)s->buf)[14] << 16 |
                     (uint32_t)((const unsigned char *)s->buf)[15] << 24;
    }
    if (st != TRK_OK) {
        fprintf(stderr, "track-learn: %s: %s\n", path, trk_status_str(st));
        return -1;
    }
    return 0;
}

static void prv_free_site(site_in_t *s)
{
    if (s->have_plan)
        trkd_site_plan_free(&s->plan);
    free(s->buf);
}

static void prv_log_stderr(void *user, trkd_log_level_t level, const char *msg)
{
    (void)user;
    (void)level;
    fprintf(stderr, "track-learn: %s\n", msg);
}

static int prv_cmd_info(const char *path)
{
    size_t len = 0;
    void *buf = prv_slurp(path, &len);
    trk_site_store_t st;
    trk_learn_prov_t p;
    uint32_t n_off = 0;
    trk_status_t s;
    if (!buf) {
        fprintf(stderr, "track-learn: %s: %s\n", path, strerror(errno));
        return 1;
    }
    s = trk_sitefile_load(buf, len, &st);
    if (s == TRK_OK)
        s = trk_learn_prov_read(buf, len, &p, NULL, 0, &n_off);
    if (s != TRK_OK) {
        fprintf(stderr, "track-learn: %s: %s\n", path,
                s == TRK_E_NOTFOUND ? "a compiled site without learning provenance" : trk_status_str(s));
        free(buf);
        return 1;
    }
    printf("file: %s\ntool: %s\nbase: %s (crc 0x%08x)\nsource: %s\ncreated: %lld\n"
           "iterations: %u%s\nwalks: %u\npositions: %u\nreadings: %llu\nlearned pairs: %u of %u\n"
           "calibration: rss' = %.3f * rss %+.2f dB\nvalidation: %.3f -> %.3f dB^2\n",
           path, p.tool, p.base, (unsigned)p.base_crc, p.source, (long long)p.created_unix_s,
           (unsigned)p.iterations, p.converged ? " (converged)" : "", (unsigned)p.n_walks,
           (unsigned)p.n_positions, (unsigned long long)p.n_readings, (unsigned)p.n_learned, (unsigned)n_off,
           (double)p.calib_a, (double)p.calib_b, (double)p.mse_before_db2, (double)p.mse_after_db2);
    free(buf);
    return 0;
}

/* One row per zone: rooms by name, automatic zones as zone:<index>@<x>,<y> (the centre of
 * the zone's first cell, so a user can find it on the plan). */
static void prv_print_offsets(const trk_site_t *s, const float *off, const uint16_t *zones, uint32_t n_zones)
{
    uint32_t r, a, c;
    printf("zone");
    for (a = 0; a < s->n_aps; a++)
        printf(",ap%u", (unsigned)s->aps[a].id);
    printf("\n");
    for (r = 0; r < n_zones; r++) {
        if (r < s->n_rooms) {
            printf("%s", s->rooms[r].name);
        } else {
            for (c = 0; zones && c < s->n_cells && zones[c] != r; c++)
                ;
            printf("zone:%u@%.1f;%.1f", (unsigned)r, c < s->n_cells ? (double)s->cells[c].x : 0.0,
                   c < s->n_cells ? (double)s->cells[c].y : 0.0);
        }
        for (a = 0; a < s->n_aps; a++)
            printf(",%.2f", (double)off[(size_t)r * s->n_aps + a]);
        printf("\n");
    }
}

static int prv_parse_u32(const char *s, uint32_t *v)
{
    char *end;
    unsigned long x;
    errno = 0;
    x = strtoul(s, &end, 10);
    if (errno || end == s || *end || x > 0xFFFFFFFFul)
        return -1;
    *v = (uint32_t)x;
    return 0;
}

static int prv_parse_f(const char *s, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    return (errno || end == s || *end || !isfinite(*v)) ? -1 : 0;
}

/* Per-tag self-calibration of the aggregated measurements, both variants. */
static int prv_print_calib(const trk_site_t *site, const trkd_relearn_opts_t *o, const trk_meas_t *m,
                           size_t n)
{
    trk_hist_t ref, *h;
    uint64_t *ids;
    uint32_t n_ids = 0, k;
    size_t i;
    int rc = 0;
    if (trk_hist_from_map(site, o->learn.tracker.n_strongest, o->sensitivity_dbm, &ref) != TRK_OK) {
        fprintf(stderr, "track-learn: the map has no value above %.1f dBm\n", (double)o->sensitivity_dbm);
        return 1;
    }
    h = calloc(n ? n : 1, sizeof *h);
    ids = calloc(n ? n : 1, sizeof *ids);
    if (!h || !ids) {
        free(h);
        free(ids);
        return 1;
    }
    for (i = 0; i < n; i++) {
        uint64_t id = m[i].tags[0].tag_id;
        for (k = 0; k < n_ids && ids[k] != id; k++)
            ;
        if (k == n_ids)
            ids[n_ids++] = id;
        (void)trk_hist_add_meas(&h[k], site, &m[i], 0, o->learn.tracker.n_strongest, NULL);
    }
    printf("tag,readings,shift_db,shift_fit_db,linear_a,linear_b_db,linear_fit_db\n");
    for (k = 0; k < n_ids; k++) {
        trk_calib_t cs, cl;
        char tag[TRKA_TAG_TEXT_MAX];
        (void)trka_tag_format_id(ids[k], tag, sizeof tag);
        if (trk_calib_shift(&ref, &h[k], o->calib_min_count, &cs) != TRK_OK ||
            trk_calib_linear(&ref, &h[k], o->calib_min_count, &cl) != TRK_OK) {
            printf("%s,%u,,,,,\n", tag, (unsigned)h[k].n);
            rc = EXIT_NODATA;
            continue;
        }
        printf("%s,%u,%.2f,%.2f,%.3f,%.2f,%.2f\n", tag, (unsigned)h[k].n, (double)cs.b, (double)cs.resid_db,
               (double)cl.a, (double)cl.b, (double)cl.resid_db);
    }
    free(h);
    free(ids);
    return rc;
}

enum { MODE_LEARN = 0, MODE_CALIB = 1, MODE_N2N = 2 };

static int prv_cmd_learn(int argc, char **argv, int mode)
{
    int calib_only = mode == MODE_CALIB;
    static const struct option lo[] = {{"site", required_argument, 0, 's'},
                                       {"log", required_argument, 0, 'l'},
                                       {"capture", required_argument, 0, 'c'},
                                       {"output", required_argument, 0, 'o'},
                                       {"calib", required_argument, 0, 'C'},
                                       {"sensitivity", required_argument, 0, 'S'},
                                       {"window", required_argument, 0, 'w'},
                                       {"iter", required_argument, 0, 'i'},
                                       {"tol", required_argument, 0, 't'},
                                       {"min-samples", required_argument, 0, 'm'},
                                       {"paths", required_argument, 0, 'p'},
                                       {"lag", required_argument, 0, 'L'},
                                       {"strongest", required_argument, 0, 'n'},
                                       {"chunk", required_argument, 0, 'k'},
                                       {"holdback-every", required_argument, 0, 'H'},
                                       {"min-gain", required_argument, 0, 'g'},
                                       {"zone", required_argument, 0, 'Z'},
                                       {"tag", required_argument, 0, 'T'},
                                       {"force", no_argument, 0, 'f'},
                                       {"offsets", no_argument, 0, 'O'},
                                       {"combine", required_argument, 0, 'M'},
                                       {"packet-gap", required_argument, 0, 'G'},
                                       {"nodes", no_argument, 0, 'N'},
                                       {"help", no_argument, 0, 'h'},
                                       {0, 0, 0, 0}};
    const char *site_path = NULL, *out = NULL, *inputs[MAX_INPUTS];
    int is_cap[MAX_INPUTS], n_in = 0, c, print_off = 0, rc = 1, n_keep = 0;
    uint64_t keep[MAX_INPUTS];
    double window = 1.0, gap = 0.005, d;
    int max_per_packet = 0, skip_nodes = 0;
    trkd_relearn_opts_t o;
    site_in_t site;
    trkl_frames_t fr;
    trk_meas_t *meas = NULL;
    size_t n_meas = 0, i;
    uint32_t n_tags = 0;
    trkd_relearn_t *l = NULL;
    trkd_relearn_result_t res;
    char source[TRK_PROV_TEXT_MAX], err[512];
    trk_status_t st;

    trkd_relearn_opts_default(&o);
    o.chunk_s = 60.0;
    o.min_train_meas = 60;
    o.tool = "track-learn";
    optind = 1;
    while ((c = getopt_long(argc, argv, "s:l:c:o:h", lo, NULL)) != -1) {
        int bad = 0;
        switch (c) {
        case 's': site_path = optarg; break;
        case 'l':
        case 'c':
            if (n_in == MAX_INPUTS) {
                fprintf(stderr, "track-learn: at most %d inputs\n", MAX_INPUTS);
                return 1;
            }
            is_cap[n_in] = c == 'c';
            inputs[n_in++] = optarg;
            break;
        case 'o': out = optarg; break;
        case 'C':
            if (!strcmp(optarg, "none"))
                o.calib = TRKD_CALIB_NONE;
            else if (!strcmp(optarg, "shift"))
                o.calib = TRKD_CALIB_SHIFT;
            else if (!strcmp(optarg, "linear"))
                o.calib = TRKD_CALIB_LINEAR;
            else
                bad = 1;
            break;
        case 'S':
            bad = prv_parse_f(optarg, &d);
            o.sensitivity_dbm = (float)d;
            break;
        case 'w': bad = prv_parse_f(optarg, &window) || !(window > 0); break;
        case 'M':
            max_per_packet = !strcmp(optarg, "max_per_packet");
            bad = !max_per_packet && strcmp(optarg, "mean") != 0;
            break;
        case 'G': bad = prv_parse_f(optarg, &gap) || !(gap >= 0 && gap <= 0.1); break;
        case 'i': bad = prv_parse_u32(optarg, &o.learn.max_iter); break;
        case 't':
            bad = prv_parse_f(optarg, &d);
            o.learn.tol_db = (float)d;
            break;
        case 'm': bad = prv_parse_u32(optarg, &o.learn.min_samples); break;
        case 'p': bad = prv_parse_u32(optarg, &o.learn.tracker.max_paths); break;
        case 'L': bad = prv_parse_u32(optarg, &o.learn.tracker.lag); break;
        case 'n': bad = prv_parse_u32(optarg, &o.learn.tracker.n_strongest); break;
        case 'k': bad = prv_parse_f(optarg, &o.chunk_s); break;
        case 'H': bad = prv_parse_u32(optarg, &o.holdback_every); break;
        case 'g': bad = prv_parse_f(optarg, &o.min_gain); break;
        case 'Z':
            bad = prv_parse_f(optarg, &d) || d < 0.0 || d > 1000.0;
            o.zone_m = (float)d;
            break;
        case 'T': {
            char *end;
            errno = 0;
            if (n_keep == MAX_INPUTS) {
                bad = 1;
                break;
            }
            keep[n_keep++] = strtoull(optarg, &end, 0);
            bad = errno || end == optarg || *end;
            break;
        }
        case 'f': o.force = 1; break;
        case 'N': skip_nodes = 1; break;
        case 'O': print_off = 1; break;
        case 'h': prv_usage(stdout); return 0;
        default: prv_usage(stderr); return 1;
        }
        if (bad) {
            fprintf(stderr, "track-learn: bad value '%s'\n", optarg);
            return 1;
        }
    }
    if (!site_path || (!out && mode != MODE_CALIB) || n_in == 0 || optind != argc) {
        prv_usage(stderr);
        return 1;
    }
    if (trk_learn_cfg_check(&o.learn) != TRK_OK) {
        fprintf(stderr, "track-learn: learning settings out of range (docs/learning.md)\n");
        return 1;
    }
    if (prv_load_site(site_path, &site) != 0)
        return 1;
    memset(&fr, 0, sizeof fr);
    for (c = 0; c < n_in; c++) {
        st = is_cap[c] ? trkl_read_capture(inputs[c], &fr, err, sizeof err)
                       : trkl_read_log(inputs[c], &fr, err, sizeof err);
        if (st != TRK_OK) {
            fprintf(stderr, "track-learn: %s\n", err);
            goto done;
        }
    }
    if (mode == MODE_N2N) {
        snprintf(source, sizeof source, "%s%s", inputs[0], n_in > 1 ? " (+ more)" : "");
        rc = trkl_n2n(&site.store.site, &fr, out, site_path, site.crc, source);
        goto done;
    }
    if (skip_nodes) {
        size_t dropped = trkl_drop_node_frames(&site.store.site, &fr);
        if (dropped)
            fprintf(stderr, "track-learn: %zu node-to-node frames (tag address = a node id) left out\n",
                    dropped);
    }
    if (n_keep) {
        size_t k, w = 0;
        for (k = 0; k < fr.n; k++) {
            int j, hit = 0;
            for (j = 0; j < n_keep; j++)
                hit |= fr.v[k].tag == keep[j];
            if (hit)
                fr.v[w++] = fr.v[k];
        }
        fr.n = w;
    }
    if (max_per_packet)
        fprintf(calib_only ? stderr : stdout, "combine: max_per_packet: %zu receiver copies merged\n",
                trkl_merge_copies(&fr, (int64_t)llround(gap * 1e6)));
    st = trkl_aggregate(&fr, window, &meas, &n_meas, &n_tags);
    if (st != TRK_OK) {
        fprintf(stderr, "track-learn: aggregation: %s\n", trk_status_str(st));
        goto done;
    }
    /* calib prints CSV on stdout; the summary goes to stderr then. */
    fprintf(calib_only ? stderr : stdout, "site: %s: %u cells, %u APs, %u rooms\n", site_path,
            (unsigned)site.store.site.n_cells, (unsigned)site.store.site.n_aps,
            (unsigned)site.store.site.n_rooms);
    fprintf(calib_only ? stderr : stdout,
            "data: %zu frames (%llu bad packets, %llu without AP), %zu measurements of %u tags\n", fr.n,
            (unsigned long long)fr.bad, (unsigned long long)fr.no_ap, n_meas, (unsigned)n_tags);
    if (calib_only) {
        rc = prv_print_calib(&site.store.site, &o, meas, n_meas);
        goto done;
    }
    snprintf(source, sizeof source, "%s%s", inputs[0], n_in > 1 ? " (+ more)" : "");
    o.source = source;
    o.out_path = out;
    o.base_name = site_path;
    o.base_crc = site.crc;
    o.max_meas = n_meas ? (uint32_t)n_meas : 1;
    o.log = prv_log_stderr;
    st = trkd_relearn_create(&o, &site.store.site, &l);
    if (st != TRK_OK) {
        fprintf(stderr, "track-learn: %s\n", trk_status_str(st));
        goto done;
    }
    for (i = 0; i < n_meas; i++)
        (void)trkd_relearn_add(l, &meas[i]);
    st = trkd_relearn_now(l, &res);
    if (st != TRK_OK) {
        fprintf(stderr, "track-learn: %s\n", trk_status_str(st));
        goto done;
    }
    printf("split: %u training, %u held-back measurements\n", (unsigned)res.n_train, (unsigned)res.n_valid);
    if (res.status == TRK_E_EMPTY) {
        fprintf(stderr,
                "track-learn: too little data (need %u training measurements and a held-back chunk)\n",
                (unsigned)o.min_train_meas);
        rc = EXIT_NODATA;
        goto done;
    }
    if (res.status != TRK_OK) {
        rc = 1;
        goto done;
    }
    printf("learning: %u iterations%s, last change %.3f dB, %u (zone, AP) pairs in %u zones\n",
           (unsigned)res.learn.iterations, res.learn.converged ? " (converged)" : "",
           (double)res.learn.last_change_db, (unsigned)res.learn.n_learned, (unsigned)res.learn.n_rooms);
    printf("validation: held-back mean squared difference %.3f -> %.3f dB^2\n", res.score_live,
           res.score_cand);
    if (res.learn.n_learned == 0)
        fprintf(stderr,
                "track-learn: nothing learned: no (zone, AP) pair got %u readings along the "
                "reconstructed walks (%u positions, %llu readings matched to %u zones); record "
                "longer walks through the building, lower --min-samples, or use larger --zone "
                "squares%s\n",
                (unsigned)o.learn.min_samples, (unsigned)res.learn.n_positions,
                (unsigned long long)res.learn.n_readings, (unsigned)trkd_relearn_n_zones(l),
                trkd_relearn_n_zones(l) == 0 ? " (the site has no rooms and --zone 0: draw rooms "
                                               "or give --zone)"
                                             : "");
    if (print_off)
        prv_print_offsets(&site.store.site, trkd_relearn_live_offsets(l), trkd_relearn_zones(l),
                          trkd_relearn_n_zones(l));
    if (!res.switched) {
        fprintf(stderr,
                "track-learn: the learned map does not validate better; %s not written (--force writes it)\n",
                out);
        rc = EXIT_REJECTED;
        goto done;
    }
    printf("written: %s\n", out);
    rc = 0;
done:
    trkd_relearn_destroy(l);
    free(meas);
    trkl_frames_free(&fr);
    prv_free_site(&site);
    return rc;
}

int main(int argc, char **argv)
{
    if (argc >= 2 && !strcmp(argv[1], "learn"))
        return prv_cmd_learn(argc - 1, argv + 1, MODE_LEARN);
    if (argc >= 2 && !strcmp(argv[1], "calib"))
        return prv_cmd_learn(argc - 1, argv + 1, MODE_CALIB);
    if (argc >= 2 && !strcmp(argv[1], "n2n"))
        return prv_cmd_learn(argc - 1, argv + 1, MODE_N2N);
    if (argc == 3 && !strcmp(argv[1], "info"))
        return prv_cmd_info(argv[2]);
    if (argc >= 2 && (!strcmp(argv[1], "-h") || !strcmp(argv[1], "--help"))) {
        prv_usage(stdout);
        return 0;
    }
    prv_usage(stderr);
    return 1;
}
