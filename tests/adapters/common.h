/* Shared helpers of the adapter tests: a frame sink and chunked feeding. */
#ifndef TRKA_TEST_COMMON_H
#define TRKA_TEST_COMMON_H

#include <stddef.h>
#include <stdint.h>

#include "trka/adapter.h"

#define SINK_MAX 64

typedef struct sink {
    trka_frame_t f[SINK_MAX];
    size_t n;
} sink_t;

void sink_fn(void *user, const trka_frame_t *f);

/* Feed in pieces of `chunk` bytes (0: all at once), then finish; returns the counters. */
trka_counters_t run_chunked(const char *adapter, const uint8_t *in, size_t len, size_t chunk, sink_t *s);
/* Feed in two pieces split at byte `cut`, then finish. */
trka_counters_t run_split(const char *adapter, const uint8_t *in, size_t len, size_t cut, sink_t *s);
/* Field-by-field comparison with a readable failure message. */
void assert_frame_eq(const trka_frame_t *want, const trka_frame_t *got);

#endif
