/* track-pcap: decoded frames as pcapng (link type 283, IEEE 802.15.4 TAP) for Wireshark.
 *
 * Input is a capture (docs/capture-format.md): every source is decoded with the adapter its
 * header line names, its fixed AP id fills in frames that do not name their node, and the
 * packet times are the capture's gateway times. With -a, the input is raw adapter bytes
 * instead (a file or stdin), and the packet times are the frames' own UNIX times; frames on a
 * sniffer clock only are placed on the wall clock as the nRF host does (the first one at the
 * start time, --start or now, the others at their sniffer-clock distance from it), so none is
 * stamped 1970. Sniffer adapters that carry the frame (nrf, sensniff, ti) are written with the
 * MPDU as heard; the others with the minimal data frame of docs/output-format.md.
 *
 * Exit codes: 0 ok; 1 bad input (bad packets, unknown adapter in the capture, input that
 * yields no frame at all: the wrong adapter); 2 usage; 3 I/O error. */
#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "capture.h"
#include "pcapng.h"
#include "siteload.h"
#include "trka/adapter.h"
#include "errbuf.h"

enum { EXIT_BAD = 1, EXIT_USAGE = 2, EXIT_IO = 3 };

typedef struct src_ctx {
    struct tool *tool;
    trka_parser_t parser;
    int64_t fixed_ap; /* -1: none; 64 bits so every uint32 AP id fits on 32-bit hosts */
    int64_t t_us;     /* gateway time of the bytes being fed; -1: use the frame's */
    int have_dev0;    /* dev0_us is set */
    int64_t dev0_us;  /* first sniffer-clock time of this source */
    int64_t last_us;  /* packet time of the previous frame (for frames without a time) */
} src_ctx_t;

typedef struct tool {
    trkd_pcapng_t w;
    int io_error;
    uint64_t bad;
    int64_t start_us;      /* wall-clock time of the first sniffer-clock frame (-a) */
    trkd_site_plan_t site; /* --site: AP names for CSV logs that name APs */
} tool_t;

static void prv_usage(FILE *to)
{
    fprintf(to, "usage: track-pcap [-o OUT.pcapng] CAPTURE.trkcap\n"
                "       track-pcap -a ADAPTER [-c CHANNEL] [--ap N] [-o OUT.pcapng] [FILE|-]\n"
                "Write the decoded frames as pcapng (link type 283, IEEE 802.15.4 TAP).\n"
                "  -o, --output FILE   output file (default: stdout, which must not be a terminal)\n"
                "  -a, --adapter NAME  input is raw bytes for this adapter, not a capture\n"
                "  -c, --channel N     channel for adapters whose frames do not carry it\n"
                "      --ap N          AP id for frames that do not name their node (with -a)\n"
                "      --site FILE     site JSON whose aps[].name a CSV log may use for the AP\n"
                "      --start T       with -a: packet time [s since 1970] of the first frame on a\n"
                "                      sniffer clock (default: now); later ones follow its clock\n"
                "  -h, --help          show this help\n"
                "Exit status: 0 ok, 1 bad input (bad packets, or no packet at all: the wrong\n"
                "adapter), 2 usage error, 3 I/O error.\n");
}

/* Packet time of a raw-input frame: its UNIX time, or its sniffer clock anchored at the
 * start time (nrf802154_sniffer.py's correct_time() anchors at the host clock the same way). */
static int64_t prv_raw_time(src_ctx_t *s, const trka_frame_t *fr)
{
    int64_t ts = s->last_us > 0 ? s->last_us : s->tool->start_us;

    if (fr->t_kind == TRKA_T_UNIX) {
        ts = fr->t;
    } else if (fr->t_kind == TRKA_T_DEVICE) {
        if (!s->have_dev0) {
            s->dev0_us = fr->t;
            s->have_dev0 = 1;
        }
        ts = s->tool->start_us + (fr->t - s->dev0_us);
    }
    s->last_us = ts;
    return ts;
}

static void prv_on_frame(void *user, const trka_frame_t *f)
{
    src_ctx_t *s = user;
    trka_frame_t fr = *f;
    int64_t ts = s->t_us;

    if (!fr.has_ap && s->fixed_ap >= 0) {
        fr.ap = (uint32_t)s->fixed_ap;
        fr.has_ap = 1;
    }
    if (ts < 0)
        ts = prv_raw_time(s, &fr);
    if (trkd_pcapng_write_heard(&s->tool->w, &s->parser, &fr, ts) == TRK_E_IO)
        s->tool->io_error = 1;
}

static void prv_on_error(void *user, uint64_t offset, trk_status_t why)
{
    src_ctx_t *s = user;

    const char *d = trka_parser_error_detail(&s->parser);

    s->tool->bad++;
    fprintf(stderr, "track-pcap: bad packet at byte %" PRIu64 ": %s%s%s\n", offset, trk_status_str(why),
            d[0] ? ": " : "", d);
}

/* After trka_parser_finish(): input of another adapter is a failure, not an empty file. */
static int prv_src_check(src_ctx_t *s, const char *what)
{
    if (!trka_parser_wrong_adapter(&s->parser))
        return 0;
    fprintf(stderr,
            "track-pcap: %s: all %" PRIu64 " bytes skipped, no %s packet found: wrong adapter? "
            "(track-decode --list)\n",
            what, s->parser.offset, trka_adapter_name(s->parser.adapter));
    return EXIT_BAD;
}

static int prv_src_init(src_ctx_t *s, tool_t *t, const char *adapter, int channel, int64_t ap)
{
    const trka_adapter_t *a = trka_adapter_find(adapter);

    if (a == NULL) {
        fprintf(stderr, "track-pcap: unknown adapter '%s' (track-decode --list)\n", adapter);
        return EXIT_BAD;
    }
    memset(s, 0, sizeof *s);
    s->tool = t;
    s->fixed_ap = ap;
    s->t_us = -1;
    if (trka_parser_init(&s->parser, a, prv_on_frame, s) != TRK_OK ||
        trka_parser_set_error_fn(&s->parser, prv_on_error) != TRK_OK ||
        (channel > 0 && trka_parser_set_channel(&s->parser, (uint8_t)channel) != TRK_OK) ||
        trka_parser_set_ap_names(&s->parser, t->site.ap_names, t->site.n_ap_names) != TRK_OK) {
        fprintf(stderr, "track-pcap: bad adapter settings\n");
        return EXIT_USAGE;
    }
    return 0;
}

static int prv_run_raw(tool_t *t, const char *adapter, int channel, int64_t ap, const char *in)
{
    src_ctx_t s;
    uint8_t buf[4096];
    size_t n;
    FILE *f = strcmp(in, "-") == 0 ? stdin : fopen(in, "rb");
    int rc;

    if (f == NULL) {
        fprintf(stderr, "track-pcap: %s: %s\n", in, strerror(errno));
        return EXIT_IO;
    }
    rc = prv_src_init(&s, t, adapter, channel, ap);
    while (rc == 0 && (n = fread(buf, 1, sizeof buf, f)) > 0)
        trka_parser_feed(&s.parser, buf, n);
    if (rc == 0 && ferror(f)) {
        fprintf(stderr, "track-pcap: %s: read error\n", in);
        rc = EXIT_IO;
    }
    if (rc == 0) {
        trka_parser_finish(&s.parser);
        rc = prv_src_check(&s, strcmp(in, "-") == 0 ? "<stdin>" : in);
    }
    if (f != stdin)
        fclose(f);
    return rc;
}

static int prv_run_capture(tool_t *t, int channel, const char *in)
{
    static trkd_capture_reader_t r;
    static trkd_capture_rec_t rec;
    static src_ctx_t srcs[TRKD_CAPTURE_MAX_SOURCES];
    char err[TRKD_ERR_MAX];
    unsigned i;
    int rc = 0;
    trk_status_t st;

    if (trkd_capture_open(&r, in, err, sizeof err) != TRK_OK) {
        fprintf(stderr, "track-pcap: %s\n", err);
        return EXIT_BAD;
    }
    for (i = 0; i < r.hdr.n_sources && rc == 0; i++) {
        const trkd_capture_source_t *cs = &r.hdr.sources[i];
        rc = prv_src_init(&srcs[i], t, cs->adapter, channel, cs->has_ap ? (int64_t)cs->ap : -1);
    }
    while (rc == 0 && (st = trkd_capture_next(&r, &rec, err, sizeof err)) == TRK_OK) {
        if (rec.kind != TRKD_CAPTURE_DATA || rec.source >= r.hdr.n_sources)
            continue;
        srcs[rec.source].t_us = rec.t_us;
        trka_parser_feed(&srcs[rec.source].parser, rec.data, rec.len);
    }
    if (rc == 0 && st != TRK_E_EMPTY) {
        fprintf(stderr, "track-pcap: %s\n", err);
        rc = st == TRK_E_IO ? EXIT_IO : EXIT_BAD;
    }
    for (i = 0; i < r.hdr.n_sources && rc == 0; i++)
        trka_parser_finish(&srcs[i].parser);
    if (rc == 0) {
        for (i = 0; i < r.hdr.n_sources; i++) {
            char what[600];
            snprintf(what, sizeof what, "%s: source %s", in, r.hdr.sources[i].name);
            if (prv_src_check(&srcs[i], what) != 0)
                rc = EXIT_BAD; /* every such source is named */
        }
    }
    trkd_capture_close(&r);
    return rc;
}

int main(int argc, char **argv)
{
    const char *out = NULL, *adapter = NULL, *in = NULL;
    int64_t ap = -1;
    int64_t start_us = -1;
    const char *site_path = NULL;
    int channel = 0, i, rc;
    tool_t t;
    FILE *of;

    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        int has_val = i + 1 < argc;

        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            prv_usage(stdout);
            return 0;
        } else if ((!strcmp(a, "-o") || !strcmp(a, "--output")) && has_val) {
            out = argv[++i];
        } else if ((!strcmp(a, "-a") || !strcmp(a, "--adapter")) && has_val) {
            adapter = argv[++i];
        } else if ((!strcmp(a, "-c") || !strcmp(a, "--channel")) && has_val) {
            channel = atoi(argv[++i]);
        } else if (!strcmp(a, "--ap") && has_val) {
            ap = strtoll(argv[++i], NULL, 0);
        } else if (!strcmp(a, "--site") && has_val) {
            site_path = argv[++i];
        } else if (!strcmp(a, "--start") && has_val) {
            char *end;
            double v = strtod(argv[++i], &end);
            if (*end != '\0' || !(v >= 0 && v < 1e11)) {
                prv_usage(stderr);
                return EXIT_USAGE;
            }
            start_us = (int64_t)(v * 1e6 + 0.5);
        } else if ((a[0] != '-' || !strcmp(a, "-")) && in == NULL) {
            in = a;
        } else {
            prv_usage(stderr);
            return EXIT_USAGE;
        }
    }
    if (in == NULL && adapter != NULL)
        in = "-";
    if (in == NULL || channel < 0 || channel > 26 || ap < -1 || ap > (int64_t)UINT32_MAX) {
        prv_usage(stderr);
        return EXIT_USAGE;
    }
    of = out == NULL || !strcmp(out, "-") ? stdout : fopen(out, "wb");
    if (of == stdout && isatty(STDOUT_FILENO)) {
        fprintf(stderr, "track-pcap: not writing pcapng to a terminal; use -o FILE\n");
        return EXIT_USAGE;
    }
    if (of == NULL) {
        fprintf(stderr, "track-pcap: %s: %s\n", out, strerror(errno));
        return EXIT_IO;
    }
    memset(&t, 0, sizeof t);
    if (site_path != NULL) {
        char err[TRKD_ERR_MAX];
        trk_status_t st = trkd_site_load(site_path, &t.site, err, sizeof err);
        if (st != TRK_OK) {
            fprintf(stderr, "track-pcap: %s\n", err);
            trkd_site_plan_free(&t.site);
            if (of != stdout)
                fclose(of);
            return st == TRK_E_IO ? EXIT_IO : EXIT_USAGE;
        }
    }
    if (start_us < 0) {
        struct timespec now;
        clock_gettime(CLOCK_REALTIME, &now);
        start_us = (int64_t)now.tv_sec * 1000000 + now.tv_nsec / 1000;
    }
    t.start_us = start_us;
    if (trkd_pcapng_open(&t.w, of) != TRK_OK) {
        fprintf(stderr, "track-pcap: cannot write the output\n");
        trkd_site_plan_free(&t.site);
        return EXIT_IO;
    }
    rc = adapter != NULL ? prv_run_raw(&t, adapter, channel, ap, in) : prv_run_capture(&t, channel, in);
    trkd_site_plan_free(&t.site);
    if (fclose(of) != 0 || t.io_error) {
        fprintf(stderr, "track-pcap: write error\n");
        return EXIT_IO;
    }
    fprintf(stderr, "track-pcap: %" PRIu64 " frames written, %" PRIu64 " bad packets\n", t.w.packets, t.bad);
    return rc != 0 ? rc : t.bad ? EXIT_BAD : 0;
}
