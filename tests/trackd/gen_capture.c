/* trkd-gen-capture: writes the regression captures of tests/trackd/captures/ from a compiled
 * site, with the adapters' own encoders. People walk along fixed waypoints at 1 m/s; each tag
 * sends 10 packets/s; every AP hears a packet with the site's model RSS plus Gaussian noise
 * (seeded, so the files are reproducible). Sniffer ports deliver their bytes in reads every
 * 50 ms, as a USB CDC port does.
 *
 *   trkd-gen-capture SITE.site SCENARIO OUT.trkcap
 * Scenarios: sensniff nrf ti node candump multi garbage (regression captures), crowd
 * (benchmark input: 100 people, 60 s, four sniffers), crowd-node (the same on one node line
 * carrying every AP of any site), hour3 (3 people for an hour on one node line).
 */
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "capture.h"
#include "trk/compile.h"
#include "trk/radio.h"
#include "trk/sitefile.h"
#include "trka/adapter.h"
#include "trka/can.h"
#include "trka/node.h"

#define T0_US INT64_C(1700000000000000)
#define MAX_PORTS 8
#define MAX_TAGS 128

typedef struct {
    float x, y;
} pt_t;

typedef struct {
    uint16_t tag;
    int path;      /* index into paths */
    float body_db; /* constant extra loss of this tag (worn on the back, say) */
} tag_t;

typedef struct {
    const char *name, *adapter;
    uint32_t ap;         /* AP served; 0 = a node port carrying every AP (has_ap in protocol) */
    int64_t boot_us;     /* device clock = gateway time - boot_us */
    uint8_t buf[262144]; /* one read's bytes; a node line with 57 APs and 100 tags needs ~50 KB */
    size_t len;
    int64_t gap_from, gap_to; /* unplugged between these times (0 = never) */
    int garbage;              /* inject garbage bursts */
    int dup;                  /* report every packet twice (two radios behind one AP id) */
    trka_node_report_t pend[TRKA_NODE_MAX_REPORTS];
    uint32_t pend_ap;
    size_t n_pend;
} port_t;

static const pt_t paths[][5] = {
    {{1.5f, 2.5f},
     {5.0f, 2.5f},
     {8.0f, 2.5f},
     {10.5f, 4.0f},
     {10.5f, 1.0f}}, /* west -> east through the door */
    {{10.5f, 1.5f}, {7.5f, 2.5f}, {4.0f, 2.5f}, {2.0f, 4.5f}, {1.5f, 1.5f}}, /* east -> west */
    {{3.0f, 4.0f}, {3.0f, 1.5f}, {4.5f, 1.5f}, {4.5f, 4.5f}, {3.0f, 4.0f}},  /* loops in the west room */
};

static uint64_t g_rng = 0x9E3779B97F4A7C15u;

static double prv_uniform(void)
{
    g_rng ^= g_rng << 13;
    g_rng ^= g_rng >> 7;
    g_rng ^= g_rng << 17;
    return ((double)(g_rng >> 11) + 0.5) / 9007199254740992.0;
}

static double prv_gauss(void)
{
    return sqrt(-2.0 * log(prv_uniform())) * cos(2.0 * 3.14159265358979323846 * prv_uniform());
}

/* Position on a closed polyline of 5 points at 1 m/s, t seconds after the start. */
static pt_t prv_pos(int path, double t)
{
    const pt_t *p = paths[path];
    double len[5], total = 0;
    for (int i = 0; i < 5; i++) {
        const pt_t *a = &p[i], *b = &p[(i + 1) % 5];
        len[i] = hypot(b->x - a->x, b->y - a->y);
        total += len[i];
    }
    t = fmod(t, total);
    for (int i = 0; i < 5; i++) {
        if (t <= len[i]) {
            const pt_t *a = &p[i], *b = &p[(i + 1) % 5];
            double f = len[i] > 0 ? t / len[i] : 0;
            pt_t r = {(float)(a->x + f * (b->x - a->x)), (float)(a->y + f * (b->y - a->y))};
            return r;
        }
        t -= len[i];
    }
    return p[0];
}

static void prv_flush_node(port_t *pt)
{
    uint8_t out[TRKA_NODE_PACKET_SIZE(TRKA_NODE_MAX_REPORTS)];
    size_t n;
    if (pt->n_pend == 0)
        return;
    if (trka_node_encode(pt->pend_ap, 15, pt->pend, pt->n_pend, out, sizeof out, &n) == TRK_OK &&
        pt->len + n <= sizeof pt->buf) {
        memcpy(pt->buf + pt->len, out, n);
        pt->len += n;
    }
    pt->n_pend = 0;
}

static void prv_emit(port_t *pt, uint32_t ap, const trka_frame_t *f, int64_t t_us)
{
    uint8_t out[TRKA_BUF_SIZE];
    size_t n = 0;

    if (strcmp(pt->adapter, "node") == 0) {
        trka_node_report_t *r;
        if (pt->n_pend && (pt->pend_ap != ap || pt->n_pend == TRKA_NODE_MAX_REPORTS))
            prv_flush_node(pt);
        pt->pend_ap = ap;
        r = &pt->pend[pt->n_pend++];
        memset(r, 0, sizeof *r);
        r->tag = f->tag;
        r->t_us = (uint32_t)(t_us - pt->boot_us);
        r->rssi_dbm = (int8_t)lrintf(f->rssi_dbm);
        r->seq = f->seq;
        r->lqi = f->lqi;
        r->flags = TRKA_NODE_F_LQI | TRKA_NODE_F_TIME | TRKA_NODE_F_SEQ;
        return;
    }
    if (strcmp(pt->adapter, "candump") == 0) {
        trka_can_msg_t m;
        trka_frame_t g = *f;
        g.ap = ap;
        g.has_ap = 1;
        if (trka_can_encode(&g, &m) != TRK_OK)
            return;
        n = (size_t)snprintf((char *)out, sizeof out, "(%" PRId64 ".%06" PRId64 ") can0 %03" PRIX32 "#",
                             t_us / 1000000, t_us % 1000000, m.id);
        for (unsigned i = 0; i < m.dlc; i++)
            n += (size_t)snprintf((char *)out + n, sizeof out - n, "%02X", m.data[i]);
        out[n++] = '\n';
    } else {
        trka_frame_t g = *f;
        g.t = t_us - pt->boot_us;
        g.t_kind = TRKA_T_DEVICE;
        if (trka_encode(trka_adapter_find(pt->adapter), &g, out, sizeof out, &n) != TRK_OK)
            return;
    }
    if (pt->len + n <= sizeof pt->buf) {
        memcpy(pt->buf + pt->len, out, n);
        pt->len += n;
    }
}

typedef struct {
    const char *name, *notes;
    int n_ports;
    port_t ports[MAX_PORTS];
    int n_tags;
    tag_t tags[MAX_TAGS];
    double seconds;
} scen_t;

static void prv_port(scen_t *s, const char *name, const char *adapter, uint32_t ap)
{
    port_t *p = &s->ports[s->n_ports++];
    memset(p, 0, sizeof *p);
    p->name = name;
    p->adapter = adapter;
    p->ap = ap;
    p->boot_us = T0_US - (int64_t)(s->n_ports * 1234567);
}

static int prv_scenario(scen_t *s, const char *name)
{
    memset(s, 0, sizeof *s);
    s->name = name;
    s->seconds = 20;
    if (strcmp(name, "sensniff") == 0 || strcmp(name, "nrf") == 0 || strcmp(name, "ti") == 0) {
        s->notes = "one person (tag 0x11f4) walks from the west room to the east room; one sniffer per AP";
        prv_port(s, "ap11", name, 11);
        prv_port(s, "ap12", name, 12);
        prv_port(s, "ap13", name, 13);
        prv_port(s, "ap14", name, 14);
        s->tags[s->n_tags++] = (tag_t){0x11f4, 0, 0};
    } else if (strcmp(name, "node") == 0) {
        s->notes =
            "one person (tag 0x11f4) walks west to east; four ceiling nodes report over one serial line";
        prv_port(s, "bus", "node", 0);
        s->tags[s->n_tags++] = (tag_t){0x11f4, 0, 0};
    } else if (strcmp(name, "candump") == 0) {
        s->notes = "one person (tag 0x11f4) walks west to east; four ceiling nodes report on CAN";
        prv_port(s, "can0", "candump", 0);
        s->tags[s->n_tags++] = (tag_t){0x11f4, 0, 0};
    } else if (strcmp(name, "multi") == 0) {
        s->notes = "three people on four adapters: alice (0x11f4), bob wears three tags (0x2201 chest, "
                   "0x2202 back, 0x2203 arm), carol (0x3301); port ap12 is unplugged from t+8 s to t+11 s; "
                   "the node port reports every packet twice; tag 0x7777 is not configured";
        s->seconds = 25;
        prv_port(s, "ap11", "sensniff", 11);
        prv_port(s, "ap12", "nrf", 12);
        prv_port(s, "ap13", "ti", 13);
        prv_port(s, "node14", "node", 0);
        s->ports[1].gap_from = T0_US + 8000000;
        s->ports[1].gap_to = T0_US + 11000000;
        s->ports[3].dup = 1;
        s->tags[s->n_tags++] = (tag_t){0x11f4, 0, 0};
        s->tags[s->n_tags++] = (tag_t){0x2201, 1, 0};
        s->tags[s->n_tags++] = (tag_t){0x2202, 1, 6};
        s->tags[s->n_tags++] = (tag_t){0x2203, 1, 2};
        s->tags[s->n_tags++] = (tag_t){0x3301, 2, 0};
        s->tags[s->n_tags++] = (tag_t){0x7777, 2, 0};
    } else if (strcmp(name, "garbage") == 0) {
        s->notes =
            "one person (tag 0x11f4); port ap11 (sensniff) carries bursts of random bytes between packets";
        prv_port(s, "ap11", "sensniff", 11);
        prv_port(s, "ap12", "nrf", 12);
        prv_port(s, "ap13", "sensniff", 13);
        prv_port(s, "ap14", "nrf", 14);
        s->ports[0].garbage = 1;
        s->ports[1].garbage = 1;
        s->tags[s->n_tags++] = (tag_t){0x11f4, 0, 0};
    } else if (strcmp(name, "crowd-node") == 0) {
        /* Benchmark input for any site: 100 people, one node line reporting every AP. */
        s->notes =
            "100 people (tags 0x5000..0x5063) heard by every AP of the site, reported on one node line, 60 s";
        s->seconds = 60;
        prv_port(s, "bus", "node", 0);
        for (int i = 0; i < 100; i++)
            s->tags[s->n_tags++] = (tag_t){(uint16_t)(0x5000 + i), i % 3, 0};
    } else if (strcmp(name, "hour3") == 0) {
        /* Benchmark input (issue 15): an hour of three people, one node line reporting every AP. */
        s->notes =
            "3 people (tags 0x5000..0x5002) heard by every AP of the site, reported on one node line, 1 h";
        s->seconds = 3600;
        prv_port(s, "bus", "node", 0);
        for (int i = 0; i < 3; i++)
            s->tags[s->n_tags++] = (tag_t){(uint16_t)(0x5000 + i), i % 3, 0};
    } else if (strcmp(name, "crowd") == 0) {
        /* Benchmark input (not a regression capture): 100 people, one tag each, 60 s. */
        s->notes = "100 people (tags 0x5000..0x5063, one each) on four sensniff sniffers, 60 s";
        s->seconds = 60;
        prv_port(s, "ap11", "sensniff", 11);
        prv_port(s, "ap12", "sensniff", 12);
        prv_port(s, "ap13", "sensniff", 13);
        prv_port(s, "ap14", "sensniff", 14);
        for (int i = 0; i < 100; i++)
            s->tags[s->n_tags++] = (tag_t){(uint16_t)(0x5000 + i), i % 3, 0};
    } else {
        return -1;
    }
    return 0;
}

static port_t *prv_port_for(scen_t *s, uint32_t ap_id)
{
    for (int i = 0; i < s->n_ports; i++)
        if (s->ports[i].ap == ap_id)
            return &s->ports[i];
    for (int i = 0; i < s->n_ports; i++)
        if (s->ports[i].ap == 0)
            return &s->ports[i];
    return NULL;
}

int main(int argc, char **argv)
{
    static trkd_capture_header_t hdr;
    static trk_site_store_t store;
    static scen_t sc; /* 2 MB of port buffers: not on the stack */
    FILE *in, *out;
    void *buf;
    long sz;
    const trk_site_t *site;
    const int64_t read_us = 50000, pkt_us = 100000;

    if (argc != 4) {
        fprintf(stderr, "usage: trkd-gen-capture SITE.site SCENARIO OUT.trkcap\n");
        return 2;
    }
    if (prv_scenario(&sc, argv[2]) != 0) {
        fprintf(stderr, "unknown scenario %s\n", argv[2]);
        return 2;
    }
    in = fopen(argv[1], "rb");
    if (!in || fseek(in, 0, SEEK_END) != 0 || (sz = ftell(in)) <= 0 || fseek(in, 0, SEEK_SET) != 0 ||
        !(buf = malloc((size_t)sz)) || fread(buf, 1, (size_t)sz, in) != (size_t)sz ||
        trk_sitefile_load(buf, (size_t)sz, &store) != TRK_OK) {
        fprintf(stderr, "%s: cannot load the site\n", argv[1]);
        return 1;
    }
    fclose(in);
    site = &store.site;
    out = fopen(argv[3], "w");
    if (!out)
        return 1;
    hdr.version = 1;
    snprintf(hdr.created, sizeof hdr.created, "2023-11-14T22:13:20Z");
    snprintf(hdr.command, sizeof hdr.command,
             "trkd-gen-capture tests/trackd/site.json(compiled) %s %s (scripts/regen-expected.sh --captures)",
             sc.name, "tests/trackd/captures/<scenario>.trkcap");
    snprintf(hdr.site, sizeof hdr.site, "tests/trackd/site.json");
    snprintf(hdr.notes, sizeof hdr.notes, "%s", sc.notes);
    hdr.n_sources = (unsigned)sc.n_ports;
    for (int i = 0; i < sc.n_ports; i++) {
        trkd_capture_source_t *cs = &hdr.sources[i];
        snprintf(cs->name, sizeof cs->name, "%s", sc.ports[i].name);
        snprintf(cs->adapter, sizeof cs->adapter, "%s", sc.ports[i].adapter);
        cs->has_ap = sc.ports[i].ap != 0;
        cs->ap = sc.ports[i].ap;
    }
    trkd_capture_write_header(out, &hdr);
    for (int i = 0; i < sc.n_ports; i++)
        trkd_capture_write_event(out, T0_US, sc.ports[i].name, "open", NULL);
    {
        int64_t end = T0_US + (int64_t)(sc.seconds * 1e6);
        int64_t next_read = T0_US + read_us;
        uint8_t seq[MAX_TAGS] = {0};
        for (int64_t t = T0_US; t < end; t += pkt_us / 10) {
            /* Tags send every 100 ms, staggered by 10 ms each. */
            for (int k = 0; k < sc.n_tags; k++) {
                tag_t *tg = &sc.tags[k];
                pt_t p;
                if ((t - T0_US) % pkt_us != (k * 10000) % pkt_us)
                    continue;
                p = prv_pos(tg->path, (double)(t - T0_US) / 1e6 + (k >= 8 ? 0.37 * k : 0.0));
                seq[k]++;
                for (uint16_t a = 0; a < site->n_aps; a++) {
                    float rss;
                    trka_frame_t f;
                    port_t *pt = prv_port_for(&sc, site->aps[a].id);
                    if (!pt || trk_site_model_rss(site, a, p.x, p.y, 1.2f, 0, &rss) != TRK_OK)
                        continue;
                    rss += (float)(2.0 * prv_gauss()) - tg->body_db;
                    if (rss < -95.0f)
                        continue;
                    memset(&f, 0, sizeof f);
                    f.tag = tg->tag;
                    f.tag_mode = 16;
                    f.seq = seq[k];
                    f.has_seq = 1;
                    f.rssi_dbm = (float)lrintf(rss);
                    f.lqi = 100;
                    f.has_lqi = 1;
                    f.channel = 15;
                    f.has_channel = 1;
                    f.pan = 0xABCD;
                    f.has_pan = 1;
                    if (pt->gap_from && t >= pt->gap_from && t < pt->gap_to)
                        continue;
                    prv_emit(pt, site->aps[a].id, &f, t);
                    if (pt->dup)
                        prv_emit(pt, site->aps[a].id, &f, t + 3000);
                }
            }
            if (t + pkt_us / 10 >= next_read) {
                for (int i = 0; i < sc.n_ports; i++) {
                    port_t *pt = &sc.ports[i];
                    int64_t rt = next_read + 1000 * i;
                    if (pt->gap_from && rt >= pt->gap_from && rt - read_us < pt->gap_from) {
                        trkd_capture_write_event(out, pt->gap_from, pt->name, "close", "unplugged");
                        pt->len = 0; /* what the port had not delivered is lost with it */
                        pt->n_pend = 0;
                    }
                    if (pt->gap_from && rt >= pt->gap_to && rt - read_us < pt->gap_to)
                        trkd_capture_write_event(out, pt->gap_to, pt->name, "open", "replugged");
                    prv_flush_node(pt);
                    if (pt->garbage && prv_uniform() < 0.3) {
                        size_t n = 5 + (size_t)(prv_uniform() * 60);
                        for (size_t j = 0; j < n && pt->len < sizeof pt->buf; j++)
                            pt->buf[pt->len++] = (uint8_t)(prv_uniform() * 256);
                    }
                    if (pt->len) {
                        trkd_capture_write_data(out, rt, pt->name, pt->buf, pt->len);
                        pt->len = 0;
                    }
                }
                next_read += read_us;
            }
        }
    }
    fclose(out);
    free(buf);
    return 0;
}
