/* libFuzzer target for one adapter (TRKA_FUZZ_ADAPTER names it). Checks, beyond "no crash":
 *  - feeding in chunks gives exactly the frames and counters of feeding all at once;
 *  - every byte fed is accounted for in the stream offset;
 *  - every decoded frame that the adapter's encoder accepts decodes back without error. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "trka/adapter.h"

#ifndef TRKA_FUZZ_ADAPTER
#error "define TRKA_FUZZ_ADAPTER to an adapter name"
#endif

#define KEEP 64

typedef struct got {
    trka_frame_t f[KEEP];
    size_t n;
} got_t;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void keep(void *user, const trka_frame_t *f)
{
    got_t *g = user;
    if (g->n < KEEP) {
        g->f[g->n] = *f;
    }
    g->n++;
}

static void check(int ok)
{
    if (!ok) {
        abort();
    }
}

static int same(const trka_frame_t *a, const trka_frame_t *b)
{
    return a->tag == b->tag && a->t == b->t && a->ap == b->ap && a->pan == b->pan &&
           a->tag_mode == b->tag_mode && a->seq == b->seq && a->lqi == b->lqi && a->channel == b->channel &&
           a->t_kind == b->t_kind && a->has_ap == b->has_ap && a->has_seq == b->has_seq &&
           a->has_lqi == b->has_lqi && a->has_channel == b->has_channel && a->has_pan == b->has_pan &&
           memcmp(&a->rssi_dbm, &b->rssi_dbm, sizeof(float)) == 0;
}

static void run(const trka_adapter_t *a, const uint8_t *d, size_t n, size_t chunk, got_t *g,
                trka_counters_t *c)
{
    static trka_parser_t p;
    size_t i;
    memset(g, 0, sizeof(*g));
    check(trka_parser_init(&p, a, keep, g) == TRK_OK);
    if (chunk == 0) {
        check(trka_parser_feed(&p, d, n) == TRK_OK);
    } else {
        for (i = 0; i < n; i += chunk) {
            check(trka_parser_feed(&p, d + i, n - i < chunk ? n - i : chunk) == TRK_OK);
        }
    }
    check(trka_parser_finish(&p) == TRK_OK);
    check(p.offset == n);
    check(trka_parser_counters(&p, c) == TRK_OK);
    check(c->frames_good == g->n);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static got_t whole, parts, back;
    const trka_adapter_t *a = trka_adapter_find(TRKA_FUZZ_ADAPTER);
    trka_counters_t cw, cp, cb;
    size_t i, chunk;

    check(a != NULL);
    chunk = size > 0 ? (size_t)data[0] % 23u + 1u : 1u;
    run(a, data, size, 0, &whole, &cw);
    run(a, data, size, chunk, &parts, &cp);
    check(memcmp(&cw, &cp, sizeof(cw)) == 0);
    for (i = 0; i < whole.n && i < KEEP; i++) {
        check(same(&whole.f[i], &parts.f[i]));
    }
    for (i = 0; i < whole.n && i < 8; i++) {
        uint8_t enc[TRKA_BUF_SIZE];
        size_t n;
        if (trka_encode(a, &whole.f[i], enc, sizeof(enc), &n) == TRK_OK) {
            run(a, enc, n, 0, &back, &cb);
            check(cb.frames_good == 1 && cb.frames_bad == 0);
        }
    }
    return 0;
}
