/* track-decode: decode a sniffer / node capture with a named adapter and print one JSON object
 * per frame, then the counters (like gpsd's gpsdecode). Reads a file or stdin.
 *
 * Exit codes: 0 all input decoded; 1 the input contained bad packets (each one is reported on
 * stderr with its byte offset), or every byte was skipped without a packet (the wrong adapter,
 * said on stderr); 2 usage error; 3 I/O error. */
#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "siteload.h"
#include "trk/status.h"
#include "trka/adapter.h"
#include "trka/tag.h"
#include "errbuf.h"

enum { EXIT_BAD = 1, EXIT_USAGE = 2, EXIT_IO = 3 };

typedef struct ctx {
    const char *adapter;
    const char *input;
    long fixed_ap; /* --ap: AP id for frames whose protocol does not name one; -1 none */
    int quiet;
    int failed;                  /* an output error happened (stdout closed) */
    const trka_parser_t *parser; /* for the error detail */
} ctx_t;

static void prv_usage(FILE *to)
{
    fprintf(to, "usage: track-decode -a ADAPTER [options] [FILE|-]\n"
                "       track-decode --list\n"
                "Decode FILE (or stdin) with ADAPTER and print one JSON object per frame\n"
                "({\"class\":\"FRAME\",...}), then {\"class\":\"COUNTERS\",...}.\n"
                "  -a, --adapter NAME  nrf, sensniff, ti, xbee, xbee2, node, candump, csv\n"
                "  -c, --channel N     channel to report for adapters whose frames do not say it\n"
                "      --ap N          AP id for frames whose protocol does not name the node\n"
                "      --site FILE     site JSON whose aps[].name a CSV log may use for the AP\n"
                "      --no-fcs        ti: do not verify the 802.15.4 FCS\n"
                "      --keep-bad-crc  keep frames the radio flagged with a CRC error\n"
                "  -q, --quiet         do not report bad packets on stderr\n"
                "  -l, --list          list the adapters and exit\n"
                "  -h, --help          show this help\n"
                "Exit status: 0 ok, 1 bad packets found or no packet at all (wrong adapter),\n"
                "2 usage error, 3 I/O error.\n");
}

static void prv_print_json(ctx_t *c, cJSON *o)
{
    char *s = cJSON_PrintUnformatted(o);
    if (s == NULL || puts(s) == EOF) {
        c->failed = 1;
    }
    free(s);
    cJSON_Delete(o);
}

/* Numbers cJSON would print through a double: 64-bit microseconds lose digits or turn into
 * exponents, and a float RSS shows binary noise (-67.30000305). */
static void prv_add_raw(cJSON *o, const char *key, const char *fmt_buf)
{
    cJSON_AddRawToObject(o, key, fmt_buf);
}

static void prv_add_u64(cJSON *o, const char *key, uint64_t v)
{
    char buf[32];
    snprintf(buf, sizeof(buf), "%" PRIu64, v);
    prv_add_raw(o, key, buf);
}

static void prv_add_hex(cJSON *o, const char *key, uint64_t v, int digits)
{
    char buf[24];
    snprintf(buf, sizeof(buf), "0x%0*" PRIx64, digits, v);
    cJSON_AddStringToObject(o, key, buf);
}

static void prv_on_frame(void *user, const trka_frame_t *f)
{
    ctx_t *c = user;
    cJSON *o = cJSON_CreateObject();
    if (o == NULL) {
        c->failed = 1;
        return;
    }
    cJSON_AddStringToObject(o, "class", "FRAME");
    cJSON_AddStringToObject(o, "adapter", c->adapter);
    if (f->has_ap) {
        cJSON_AddNumberToObject(o, "ap", (double)f->ap);
    } else if (c->fixed_ap >= 0) {
        cJSON_AddNumberToObject(o, "ap", (double)c->fixed_ap);
    }
    {
        char tag[TRKA_TAG_TEXT_MAX];
        (void)trka_tag_format(f->tag, f->tag_mode, tag, sizeof tag);
        cJSON_AddStringToObject(o, "tag", tag);
    }
    cJSON_AddNumberToObject(o, "tag_mode", f->tag_mode);
    if (f->has_seq) {
        cJSON_AddNumberToObject(o, "seq", f->seq);
    }
    {
        char buf[32];
        snprintf(buf, sizeof(buf), "%.7g", (double)f->rssi_dbm);
        prv_add_raw(o, "rssi_dbm", buf);
    }
    if (f->has_lqi) {
        cJSON_AddNumberToObject(o, "lqi", f->lqi);
    }
    if (f->t_kind != TRKA_T_NONE) {
        char buf[32];
        snprintf(buf, sizeof(buf), "%" PRId64, f->t);
        prv_add_raw(o, "t", buf);
        cJSON_AddStringToObject(o, "t_kind", f->t_kind == TRKA_T_UNIX ? "unix" : "device");
    }
    if (f->has_channel) {
        cJSON_AddNumberToObject(o, "channel", f->channel);
    }
    if (f->has_pan) {
        prv_add_hex(o, "pan", f->pan, 4);
    }
    prv_print_json(c, o);
}

static void prv_on_error(void *user, uint64_t offset, trk_status_t why)
{
    ctx_t *c = user;
    if (!c->quiet) {
        const char *d = trka_parser_error_detail(c->parser);
        fflush(stdout); /* keep the report next to the frames around it on a terminal */
        fprintf(stderr, "track-decode: %s: offset %" PRIu64 ": bad %s packet (%s)%s%s\n", c->input, offset,
                c->adapter, trk_status_str(why), d[0] ? ": " : "", d);
    }
}

static int prv_list_adapters(void)
{
    size_t i;
    for (i = 0; i < trka_adapter_count(); i++) {
        const trka_adapter_t *a = trka_adapter_at(i);
        printf("%-9s %s\n", trka_adapter_name(a), trka_adapter_description(a));
    }
    return 0;
}

static int prv_parse_num(const char *s, long lo, long hi, long *out)
{
    char *end;
    long v;
    errno = 0;
    v = strtol(s, &end, 0);
    if (errno != 0 || end == s || *end != '\0' || v < lo || v > hi) {
        return -1;
    }
    *out = v;
    return 0;
}

int main(int argc, char **argv)
{
    ctx_t c = {NULL, "-", -1, 0, 0, NULL};
    long channel = 0;
    uint32_t options = 0;
    const trka_adapter_t *a;
    trka_parser_t *p;
    trka_counters_t k;
    FILE *in;
    cJSON *o;
    int i, rc = 0, wrong;
    const char *file = NULL, *site_path = NULL;
    static trkd_site_plan_t site; /* AP names for --site; ~1 KiB of pointers, not on the stack */

    for (i = 1; i < argc; i++) {
        const char *s = argv[i];
        if (strcmp(s, "-h") == 0 || strcmp(s, "--help") == 0) {
            prv_usage(stdout);
            return 0;
        } else if (strcmp(s, "-l") == 0 || strcmp(s, "--list") == 0) {
            return prv_list_adapters();
        } else if ((strcmp(s, "-a") == 0 || strcmp(s, "--adapter") == 0) && i + 1 < argc) {
            c.adapter = argv[++i];
        } else if ((strcmp(s, "-c") == 0 || strcmp(s, "--channel") == 0) && i + 1 < argc) {
            if (prv_parse_num(argv[++i], 0, 26, &channel) != 0) {
                fprintf(stderr, "track-decode: bad channel '%s' (0..26)\n", argv[i]);
                return EXIT_USAGE;
            }
        } else if (strcmp(s, "--ap") == 0 && i + 1 < argc) {
            if (prv_parse_num(argv[++i], 0, 0x7FFFFFFFL, &c.fixed_ap) != 0) {
                fprintf(stderr, "track-decode: bad AP id '%s'\n", argv[i]);
                return EXIT_USAGE;
            }
        } else if (strcmp(s, "--site") == 0 && i + 1 < argc) {
            site_path = argv[++i];
        } else if (strcmp(s, "--no-fcs") == 0) {
            options |= TRKA_OPT_NO_FCS;
        } else if (strcmp(s, "--keep-bad-crc") == 0) {
            options |= TRKA_OPT_KEEP_BAD_CRC;
        } else if (strcmp(s, "-q") == 0 || strcmp(s, "--quiet") == 0) {
            c.quiet = 1;
        } else if ((s[0] != '-' || strcmp(s, "-") == 0) && file == NULL) {
            file = s;
        } else {
            fprintf(stderr, "track-decode: unknown or incomplete option '%s'\n", s);
            prv_usage(stderr);
            return EXIT_USAGE;
        }
    }
    if (c.adapter == NULL) {
        fprintf(stderr, "track-decode: no adapter given (-a NAME; --list shows them)\n");
        return EXIT_USAGE;
    }
    a = trka_adapter_find(c.adapter);
    if (a == NULL) {
        fprintf(stderr, "track-decode: unknown adapter '%s' (--list shows them)\n", c.adapter);
        return EXIT_USAGE;
    }
    if (site_path != NULL) {
        char err[TRKD_ERR_MAX];
        trk_status_t st = trkd_site_load(site_path, &site, err, sizeof err);
        if (st != TRK_OK) {
            fprintf(stderr, "track-decode: %s\n", err);
            trkd_site_plan_free(&site);
            return st == TRK_E_IO ? EXIT_IO : EXIT_USAGE;
        }
    }
    if (file == NULL || strcmp(file, "-") == 0) {
        in = stdin;
        c.input = "<stdin>";
    } else {
        in = fopen(file, "rb");
        c.input = file;
        if (in == NULL) {
            fprintf(stderr, "track-decode: %s: %s\n", file, strerror(errno));
            trkd_site_plan_free(&site);
            return EXIT_IO;
        }
    }
    /* The parser is ~600 bytes; on the heap here only because this is a host program. */
    p = malloc(sizeof(*p));
    c.parser = p;
    if (p == NULL || trka_parser_init(p, a, prv_on_frame, &c) != TRK_OK ||
        trka_parser_set_error_fn(p, prv_on_error) != TRK_OK ||
        trka_parser_set_options(p, options) != TRK_OK ||
        trka_parser_set_channel(p, (uint8_t)channel) != TRK_OK ||
        trka_parser_set_ap_names(p, site.ap_names, site.n_ap_names) != TRK_OK) {
        fprintf(stderr, "track-decode: cannot set up the parser\n");
        free(p);
        trkd_site_plan_free(&site);
        return EXIT_IO;
    }
    for (;;) {
        uint8_t buf[4096];
        size_t n = fread(buf, 1, sizeof(buf), in);
        if (n > 0) {
            (void)trka_parser_feed(p, buf, n);
        }
        if (n < sizeof(buf)) {
            if (ferror(in)) {
                fprintf(stderr, "track-decode: %s: read error: %s\n", c.input, strerror(errno));
                rc = EXIT_IO;
            }
            break;
        }
    }
    (void)trka_parser_finish(p);
    (void)trka_parser_counters(p, &k);
    wrong = trka_parser_wrong_adapter(p);
    o = cJSON_CreateObject();
    if (o != NULL) {
        cJSON_AddStringToObject(o, "class", "COUNTERS");
        cJSON_AddStringToObject(o, "adapter", c.adapter);
        prv_add_u64(o, "bytes", p->offset);
        prv_add_u64(o, "frames_good", k.frames_good);
        prv_add_u64(o, "frames_bad", k.frames_bad);
        prv_add_u64(o, "frames_ignored", k.frames_ignored);
        prv_add_u64(o, "bytes_skipped", k.bytes_skipped);
        prv_print_json(&c, o);
    }
    if (in != stdin) {
        fclose(in);
    }
    free(p);
    trkd_site_plan_free(&site);
    if (fflush(stdout) != 0 || c.failed) {
        fprintf(stderr, "track-decode: write error on stdout\n");
        return EXIT_IO;
    }
    if (rc == 0 && k.frames_bad > 0) {
        rc = EXIT_BAD;
    }
    if (rc == 0 && wrong) {
        fprintf(stderr,
                "track-decode: %s: all %" PRIu64 " bytes skipped, no %s packet found: wrong "
                "adapter? (--list shows them)\n",
                c.input, k.bytes_skipped, c.adapter);
        rc = EXIT_BAD;
    }
    return rc;
}
