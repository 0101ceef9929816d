/* Frames per second per adapter: a stream of encoded frames (the library's own encoders) is
 * parsed in 4 KiB chunks, as a serial reader would hand it over. Prints a table; no
 * assertions. Usage: bench_adapters [frames per adapter, default 200000] */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "trka/adapter.h"
#include "trka/mac.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static void count(void *user, const trka_frame_t *f)
{
    uint64_t *n = user;
    (void)f;
    (*n)++;
}

static uint32_t rng = 1;
static uint32_t rnd(void)
{
    rng = rng * 1664525u + 1013904223u;
    return rng >> 8;
}

static trka_frame_t make_frame(const char *name, size_t i)
{
    trka_frame_t f;
    memset(&f, 0, sizeof(f));
    f.tag_mode = (i & 3) == 0 ? TRKA_ADDR_EXT : TRKA_ADDR_SHORT;
    f.tag = f.tag_mode == TRKA_ADDR_EXT ? 0x0011223344550000u + rnd() : rnd() & 0xFFFF;
    f.seq = (uint8_t)i;
    f.has_seq = 1;
    f.pan = 0x1234;
    f.has_pan = 1;
    f.rssi_dbm = (float)(-30 - (int)(rnd() % 60));
    f.lqi = (uint8_t)(rnd() & 0x7F);
    f.has_lqi = 1;
    f.ap = 1 + (uint32_t)(rnd() % 100);
    f.has_ap = 1;
    f.t = strcmp(name, "candump") == 0 || strcmp(name, "csv") == 0 ? 1700000000000000 + (int64_t)i * 1000
                                                                   : (int64_t)i * 1000;
    f.t_kind = strcmp(name, "candump") == 0 || strcmp(name, "csv") == 0 ? TRKA_T_UNIX : TRKA_T_DEVICE;
    return f;
}

int main(int argc, char **argv)
{
    size_t nframes = argc > 1 ? (size_t)strtoul(argv[1], NULL, 10) : 200000u;
    size_t ai;
    printf("%-9s %10s %10s %12s %14s %8s\n", "adapter", "frames", "bytes", "frames/s", "MB/s", "B/frame");
    for (ai = 0; ai < trka_adapter_count(); ai++) {
        const trka_adapter_t *a = trka_adapter_at(ai);
        const char *name = trka_adapter_name(a);
        size_t cap = nframes * 160 + 64, n = 0, i, off;
        uint8_t *buf = malloc(cap);
        trka_parser_t p;
        uint64_t got = 0;
        double t0, dt;
        if (buf == NULL) {
            return 1;
        }
        if (strcmp(name, "csv") == 0) {
            const char *h = "t,ap,tag,rssi,lqi,seq,channel\n";
            memcpy(buf, h, strlen(h));
            n = strlen(h);
        }
        for (i = 0; i < nframes; i++) {
            trka_frame_t f = make_frame(name, i);
            size_t len;
            if (trka_encode(a, &f, buf + n, cap - n, &len) != TRK_OK) {
                fprintf(stderr, "%s: encode failed\n", name);
                return 1;
            }
            n += len;
        }
        trka_parser_init(&p, a, count, &got);
        t0 = now_s();
        for (off = 0; off < n; off += 4096) {
            trka_parser_feed(&p, buf + off, n - off < 4096 ? n - off : 4096);
        }
        trka_parser_finish(&p);
        dt = now_s() - t0;
        printf("%-9s %10" PRIu64 " %10zu %12.0f %14.1f %8.1f\n", name, got, n, (double)got / dt,
               (double)n / dt / 1e6, (double)n / (double)nframes);
        free(buf);
    }
    {
        static const uint8_t m[] = {0x41, 0x88, 0x5D, 0x34, 0x12, 0xFF, 0xFF, 0x01, 0x00, 0x68, 0x69};
        trka_mac_hdr_t h;
        size_t i, iters = nframes * 20;
        unsigned sink = 0;
        double t0 = now_s(), dt;
        for (i = 0; i < iters; i++) {
            trka_mac_decode(m, sizeof(m) - (i & 1), &h);
            sink += h.seq;
        }
        dt = now_s() - t0;
        /* sink is printed so the compiler cannot drop the loop */
        printf("%-9s %10zu %10s %12.0f %14s %8s   (MAC header decodes/s; sum %u)\n", "mac", iters, "-",
               (double)iters / dt, "-", "-", sink);
    }
    printf("reference: a 921600 baud 8N1 line carries 92160 B/s; 3 Mbaud 300000 B/s\n");
    return 0;
}
