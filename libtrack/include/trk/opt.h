/**
 * @file trk/opt.h
 * @brief Compile-time maxima and defaults of libtrack.
 *
 * Every value can be overridden by defining it before this header is included, or by
 * providing a "trk_opts.h" in the include path and compiling with -DTRK_HAVE_OPTS_H
 * (the lwgps/lwrb convention). Sizes of every fixed table follow from these values, so
 * memory use is known at build time.
 */
#ifndef TRK_OPT_H
#define TRK_OPT_H

#ifdef TRK_HAVE_OPTS_H
#include "trk_opts.h"
#endif

/** Maximum number of access points (ceiling nodes) in one site. */
#ifndef TRK_MAX_APS
#define TRK_MAX_APS 256
#endif
/** Maximum number of rooms in one site. */
#ifndef TRK_MAX_ROOMS
#define TRK_MAX_ROOMS 512
#endif
/** Maximum number of floors in one site. */
#ifndef TRK_MAX_FLOORS
#define TRK_MAX_FLOORS 8
#endif
/** Maximum number of connectors (stairs, lifts) between floors in one site. */
#ifndef TRK_MAX_CONNECTORS
#define TRK_MAX_CONNECTORS 64
#endif
/** Maximum transit cells of one connector: a traversal of at most this many + 1 updates. */
#ifndef TRK_MAX_TRANSIT
#define TRK_MAX_TRANSIT 120
#endif
/** Bytes of a room / AP-set name, including the terminating NUL. */
#ifndef TRK_NAME_MAX
#define TRK_NAME_MAX 32
#endif
/** Maximum APs per tag in one measurement (the aggregator keeps the strongest beyond it).
 *  64: a dense ceiling grid hears 50-60 nodes, and choosing a subset by the measured value
 *  biases the cost towards readings with positive noise (docs/tracker.md). */
#ifndef TRK_MAX_MEAS_APS
#define TRK_MAX_MEAS_APS 64
#endif

#if TRK_MAX_APS > 65535
#error "TRK_MAX_APS must fit in uint16_t"
#endif
#if TRK_MAX_ROOMS > 65534
#error "TRK_MAX_ROOMS must fit in uint16_t (0xFFFF means no room)"
#endif
#if TRK_MAX_MEAS_APS < 1 || TRK_MAX_MEAS_APS > 64
#error "TRK_MAX_MEAS_APS must be in 1..64 (the learner marks used readings in a 64-bit mask)"
#endif
#if TRK_NAME_MAX < 8
#error "TRK_NAME_MAX must be at least 8"
#endif

#endif /* TRK_OPT_H */
