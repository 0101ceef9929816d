/* The adapter tests' example packets: real ones from the public format descriptions
 * (protocols.md) and hand-built ones, per adapter, with the frames they give (examples.c). */
#ifndef TRKA_TEST_EXAMPLES_H
#define TRKA_TEST_EXAMPLES_H

#include <stddef.h>
#include <stdint.h>

#include "trka/adapter.h"

typedef struct unit {
    const uint8_t *b;
    size_t n;
    uint8_t frames; /* frames this unit yields */
} unit_t;

typedef struct acase {
    const char *adapter;
    const unit_t *u;
    size_t nu;
    const trka_frame_t *want;
    size_t nwant;
    uint64_t ignored;    /* frames_ignored of the clean input */
    uint64_t skipped;    /* bytes_skipped of the clean input */
    int has_check;       /* a checksum / terminator / syntax catches garbage inside */
    const char *garbage; /* adapter-appropriate noise */
} acase_t;

#define N(x) (sizeof(x) / sizeof((x)[0]))

/* Adapter-appropriate noise of the binary adapters (holds NUL bytes: not a C string). */
extern const char bin_garbage[19];
/* Every adapter's examples in stream order, with the counters of the clean input. */
extern const acase_t cases[8];

/* The packets the adapter-specific and driver tests alter or feed: ti2 a ti data packet; xb1
 * an xbee API mode 1 receive packet, xb_want the frames of the xbee examples (xb1's first);
 * nd1 a node packet of two readings (docs/node-protocol.md), nd_want the frames of nd1 twice. */
extern const uint8_t ti2[29];
extern const uint8_t xb1[17];
extern const trka_frame_t xb_want[2];
extern const uint8_t nd1[46];
extern const trka_frame_t nd_want[4];

#endif
