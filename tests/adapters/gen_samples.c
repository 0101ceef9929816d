/* Writes the sample captures (data/) and fuzz seed corpora (corpus/) of tests/adapters, using
 * the library's own encoders on the real example frames of protocols.md. Run it again after a
 * deliberate format change and commit the result:  gen_samples tests/adapters */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "trka/adapter.h"
#include "trka/can.h"
#include "trka/encode.h"
#include "trka/mac.h"

/* nRF Sniffer README frame without its 2 trailing bytes. */
static const uint8_t nrf_mpdu[] = {0x49, 0xa8, 0x5d, 0x41, 0xa5, 0xff, 0xff, 0xf4, 0x11, 0x0f, 0x10, 0x27,
                                   0x00, 0x00, 0x36, 0x97, 0x56, 0xe6, 0x56, 0x19, 0xd0, 0x94, 0x28, 0xa0,
                                   0x4b, 0x30, 0x19, 0x51, 0x82, 0x1d, 0xb2, 0x34, 0x46, 0x0a, 0xa5, 0xec,
                                   0x4f, 0xf5, 0x06, 0x63, 0x1e, 0xf8, 0xad, 0xb2, 0x26, 0x74, 0x68};

typedef struct out {
    uint8_t b[8192];
    size_t n;
} out_t;

static void die(const char *what)
{
    fprintf(stderr, "gen_samples: %s\n", what);
    exit(1);
}

static void put(out_t *o, const void *p, size_t n)
{
    if (o->n + n > sizeof(o->b)) {
        die("buffer full");
    }
    memcpy(o->b + o->n, p, n);
    o->n += n;
}

static void write_file(const char *dir, const char *name, const void *p, size_t n)
{
    char path[1024];
    FILE *f;
    snprintf(path, sizeof(path), "%s/%s", dir, name);
    f = fopen(path, "wb");
    if (f == NULL || fwrite(p, 1, n, f) != n || fclose(f) != 0) {
        die(path);
    }
}

static void seed(const char *root, const char *target, const char *name, const void *p, size_t n)
{
    char dir[1024];
    snprintf(dir, sizeof(dir), "%s/corpus/%s", root, target);
    mkdir(dir, 0755);
    write_file(dir, name, p, n);
}

/* The example frames: nRF README frame, sensniff example, an extended-address tag. */
static trka_frame_t example(int which, int rep)
{
    trka_frame_t f;
    memset(&f, 0, sizeof(f));
    f.has_seq = 1;
    f.has_lqi = 1;
    f.has_pan = 1;
    f.t_kind = TRKA_T_DEVICE;
    if (which == 0) {
        f.tag = 0x11F4;
        f.tag_mode = TRKA_ADDR_SHORT;
        f.seq = 0x5D;
        f.pan = 0xA541;
        f.rssi_dbm = -39;
        f.lqi = 220;
        f.t = 15822687;
    } else if (which == 1) {
        f.tag = 0x0001;
        f.tag_mode = TRKA_ADDR_SHORT;
        f.seq = 0x5D;
        f.pan = 0x1234;
        f.rssi_dbm = -60;
        f.lqi = 105;
        f.t = 15900000;
    } else {
        f.tag = 0x0011223344556677u;
        f.tag_mode = TRKA_ADDR_EXT;
        f.seq = 0x12;
        f.pan = 0x1234;
        f.rssi_dbm = -72;
        f.lqi = 80;
        f.t = 15950000;
    }
    f.seq = (uint8_t)(f.seq + rep);
    f.t += (int64_t)rep * 100000;
    return f;
}

static void gen(const char *root, const char *adapter, const char *file, int legacy)
{
    const trka_adapter_t *a = trka_adapter_find(adapter);
    out_t o;
    int rep, w, k = 0;
    char name[32];
    o.n = 0;
    if (strcmp(adapter, "csv") == 0) {
        const char *h = trka_csv_header();
        put(&o, "# sample measurement log (tests/adapters/gen_samples.c)\n", 56);
        put(&o, h, strlen(h));
        put(&o, "\n", 1);
    } else if (strcmp(adapter, "nrf") == 0) {
        put(&o, "uart:~$ receive\r\n", 17);
    } else if (strcmp(adapter, "sensniff") == 0 && !legacy) {
        const uint8_t ch[] = {0xC1, 0x1F, 0xFE, 0x72, 0x02, 0x01, 0x00, 0x01, 0x0F};
        put(&o, ch, sizeof(ch));
    } else if (strcmp(adapter, "ti") == 0) {
        const uint8_t resp[] = {0x40, 0x53, 0x80, 0x01, 0x00, 0x00, 0x81, 0x40, 0x45};
        put(&o, resp, sizeof(resp));
    } else if (strcmp(adapter, "candump") == 0) {
        put(&o, "(1700000000.000000) can0 080#0102\n", 34);
    }
    for (rep = 0; rep < 3; rep++) {
        for (w = 0; w < 3; w++) {
            trka_frame_t f = example(w, rep);
            uint8_t b[TRKA_BUF_SIZE];
            size_t n = 0;
            trk_status_t st;
            const uint8_t *mpdu = w == 0 ? nrf_mpdu : NULL;
            size_t ml = w == 0 ? sizeof(nrf_mpdu) : 0;
            uint8_t mp[128];
            if (w == 0) {
                memcpy(mp, nrf_mpdu, ml);
                mp[2] = f.seq;
                mpdu = mp;
            }
            if (strcmp(adapter, "candump") == 0 || strcmp(adapter, "csv") == 0 ||
                strcmp(adapter, "node") == 0) {
                f.has_ap = 1;
                f.ap = (uint32_t)(strcmp(adapter, "node") == 0 ? 7 : 1 + w);
                f.has_pan = 0;
                f.pan = 0;
                if (strcmp(adapter, "node") != 0) {
                    f.t = 1700000000000000 + f.t;
                    f.t_kind = TRKA_T_UNIX;
                }
            }
            if (strcmp(adapter, "nrf") == 0) {
                st = trka_encode_nrf(&f, mpdu, ml, b, sizeof(b), &n);
            } else if (strcmp(adapter, "sensniff") == 0) {
                f.lqi &= 0x7F;
                st = legacy ? trka_encode_sensniff_legacy(&f, mpdu, ml, b, sizeof(b), &n)
                            : trka_encode_sensniff(&f, mpdu, ml, b, sizeof(b), &n);
            } else if (strcmp(adapter, "ti") == 0) {
                st = trka_encode_ti(&f, mpdu, ml, b, sizeof(b), &n);
            } else if (strncmp(adapter, "xbee", 4) == 0) {
                st =
                    trka_encode_xbee(&f, (const uint8_t *)"{test=1}", 8, adapter[4] == '2', b, sizeof(b), &n);
            } else {
                st = trka_encode(a, &f, b, sizeof(b), &n);
            }
            if (st != TRK_OK) {
                die(adapter);
            }
            put(&o, b, n);
            snprintf(name, sizeof(name), "unit%d%s", k++, legacy ? "-legacy" : "");
            seed(root, adapter, name, b, n);
        }
    }
    {
        char dir[1024];
        snprintf(dir, sizeof(dir), "%s/data", root);
        mkdir(dir, 0755);
        write_file(dir, file, o.b, o.n);
    }
    seed(root, adapter, legacy ? "sample-legacy" : "sample", o.b, o.n);
}

static void gen_mac_can(const char *root)
{
    const uint8_t ack[] = {0x02, 0x00, 0x5D};
    const uint8_t mp[] = {0xCD, 0x05, 0x34, 0x12, 8, 7, 6, 5, 4, 3, 2, 1};
    const uint8_t sec[] = {0x49, 0x98, 0x01, 0x34, 0x12, 0xFF, 0xFF, 0x01, 0x00, 0x1D, 1,  2,
                           3,    4,    5,    6,    7,    8,    9,    10,   11,   12,   13, 14};
    uint8_t b[64], raw[TRKA_CAN_FRAME_SIZE * 2];
    size_t n;
    trka_frame_t f = example(1, 0);
    trka_can_msg_t m;
    seed(root, "mac", "nrf_readme", nrf_mpdu, sizeof(nrf_mpdu));
    seed(root, "mac", "ack", ack, sizeof(ack));
    seed(root, "mac", "multipurpose", mp, sizeof(mp));
    seed(root, "mac", "security_v1", sec, sizeof(sec));
    if (trka_mac_build_data(&f, b, sizeof(b), &n) != TRK_OK) {
        die("mac");
    }
    seed(root, "mac", "sensniff_example", b, n);
    f = example(2, 0);
    if (trka_mac_build_data(&f, b, sizeof(b), &n) != TRK_OK) {
        die("mac");
    }
    seed(root, "mac", "ext_source", b, n);
    f = example(0, 0);
    f.has_ap = 1;
    f.ap = 1;
    if (trka_can_encode(&f, &m) != TRK_OK || trka_can_to_raw(&m, raw, 16) != TRK_OK) {
        die("can");
    }
    f = example(2, 0);
    f.has_ap = 1;
    f.ap = 2;
    if (trka_can_encode(&f, &m) != TRK_OK || trka_can_to_raw(&m, raw + 16, 16) != TRK_OK) {
        die("can");
    }
    seed(root, "can", "short_and_long", raw, sizeof(raw));
}

int main(int argc, char **argv)
{
    char dir[1024];
    if (argc != 2) {
        fprintf(stderr, "usage: gen_samples <tests/adapters directory>\n");
        return 2;
    }
    snprintf(dir, sizeof(dir), "%s/corpus", argv[1]);
    mkdir(dir, 0755);
    gen(argv[1], "nrf", "sample.nrf.txt", 0);
    gen(argv[1], "sensniff", "sample.sensniff.bin", 0);
    gen(argv[1], "sensniff", "sample.sensniff-legacy.bin", 1);
    gen(argv[1], "ti", "sample.ti.bin", 0);
    gen(argv[1], "xbee", "sample.xbee.bin", 0);
    gen(argv[1], "xbee2", "sample.xbee2.bin", 0);
    gen(argv[1], "node", "sample.node.bin", 0);
    gen(argv[1], "candump", "sample.candump.log", 0);
    gen(argv[1], "csv", "sample.csv", 0);
    gen_mac_can(argv[1]);
    return 0;
}
