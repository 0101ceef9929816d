/**
 * @file trka/opt.h
 * @brief Compile-time maxima of firmware-adapters.
 *
 * Override any value by defining it before including a trka header, or provide "trka_opts.h"
 * and compile with -DTRKA_HAVE_OPTS_H (the lwgps convention). The parser handle size follows
 * from these values, so its memory use is known at build time.
 */
#ifndef TRKA_OPT_H
#define TRKA_OPT_H

#ifdef TRKA_HAVE_OPTS_H
#include "trka_opts.h"
#endif

/**
 * Bytes the parser buffers while it waits for the rest of a packet or line. It must hold the
 * largest unit of every adapter: a 127-byte PSDU as nRF hex text (~330 characters), a TI
 * packet (~150), an escaped XBee frame (~230), a CSV or candump line.
 */
#ifndef TRKA_BUF_SIZE
#define TRKA_BUF_SIZE 512
#endif

/** Longest text line (nrf, candump, csv), terminator excluded; longer lines are bad frames. */
#ifndef TRKA_LINE_MAX
#define TRKA_LINE_MAX 400
#endif

/** Maximum columns in a CSV header (extra columns are ignored when they are not needed). */
#ifndef TRKA_CSV_MAX_COLS
#define TRKA_CSV_MAX_COLS 16
#endif

/**
 * CRC-16 of the node protocol (trka_crc16_ccitt()): 8 = slicing by 8, eight 256-entry
 * constant tables (4096 bytes of read-only data; the node decoder ~2x faster than with one
 * table in bench_adapters), 1 = one 256-entry table (512 bytes; 4x to 9x faster than bitwise),
 * 0 = the bitwise loop without a table. The default is 8, except on Cortex-M (M-profile ARM),
 * where the CRC only covers the node's own few packets per second and a table would add
 * flash for no gain. docs/node-protocol.md has the measurements.
 */
#ifndef TRKA_NODE_CRC_TABLE
#if defined(__ARM_ARCH_PROFILE) && __ARM_ARCH_PROFILE == 'M'
#define TRKA_NODE_CRC_TABLE 0
#else
#define TRKA_NODE_CRC_TABLE 8
#endif
#endif
#if TRKA_NODE_CRC_TABLE != 0 && TRKA_NODE_CRC_TABLE != 1 && TRKA_NODE_CRC_TABLE != 8
#error "TRKA_NODE_CRC_TABLE must be 0 (bitwise), 1 (one table) or 8 (slicing by 8)"
#endif

#if TRKA_BUF_SIZE < 300
#error "TRKA_BUF_SIZE must hold the largest packet of every adapter (>= 300)"
#endif
#if TRKA_LINE_MAX + 2 > TRKA_BUF_SIZE
#error "TRKA_LINE_MAX + 2 must fit in TRKA_BUF_SIZE"
#endif
#if TRKA_CSV_MAX_COLS < 4 || TRKA_CSV_MAX_COLS > 255
#error "TRKA_CSV_MAX_COLS must be in 4..255"
#endif

#endif /* TRKA_OPT_H */
