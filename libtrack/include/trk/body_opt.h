/**
 * @file trk/body_opt.h
 * @brief Compile-time maxima and defaults of the body-shadowing compensation (trk/body.h).
 *
 * Same convention as trk/opt.h: define a value before including this header (or in the
 * "trk_opts.h" picked up with -DTRK_HAVE_OPTS_H) to override it. The table maxima fix the
 * size of trk_body_table_t (4 * MAX_AZ * MAX_EL bytes of values: 5.5 kB with the defaults).
 */
#ifndef TRK_BODY_OPT_H
#define TRK_BODY_OPT_H

#include "trk/tracker_opt.h"

/** Maximum azimuth samples of a direction table (72: every 5 degrees). */
#ifndef TRK_BODY_TABLE_MAX_AZ
#define TRK_BODY_TABLE_MAX_AZ 72
#endif
/** Maximum elevation rows of a direction table (19: -90..90 every 10 degrees). */
#ifndef TRK_BODY_TABLE_MAX_EL
#define TRK_BODY_TABLE_MAX_EL 19
#endif
/** Default compensation range [dB] (seed eq. 3.8: 6 dB, also the range S4L tables are scaled to). */
#ifndef TRK_BODY_DEFAULT_COMP_DB
#define TRK_BODY_DEFAULT_COMP_DB 6.0f
#endif
/** Default number of entity updates after which a tag that never reported is flagged. */
#ifndef TRK_BODY_DEFAULT_NEVER_AFTER
#define TRK_BODY_DEFAULT_NEVER_AFTER 10u
#endif
/** Most tag heights one trk_body_geom_t holds (the mounts' defaults need two). */
#ifndef TRK_BODY_GEOM_MAX_HEIGHTS
#define TRK_BODY_GEOM_MAX_HEIGHTS 8
#endif

/** Most direction tables one trk_body_fine_t holds (one per mount: TRK_MOUNT_COUNT). */
#ifndef TRK_BODY_FINE_MAX_TABLES
#define TRK_BODY_FINE_MAX_TABLES 8
#endif

#if TRK_BODY_FINE_MAX_TABLES < 1 || TRK_BODY_FINE_MAX_TABLES > 64
#error "TRK_BODY_FINE_MAX_TABLES must be in 1..64"
#endif
#if TRK_BODY_GEOM_MAX_HEIGHTS < 1 || TRK_BODY_GEOM_MAX_HEIGHTS > 64
#error "TRK_BODY_GEOM_MAX_HEIGHTS must be in 1..64"
#endif
#if TRK_BODY_TABLE_MAX_AZ < 4 || TRK_BODY_TABLE_MAX_AZ > 3600
#error "TRK_BODY_TABLE_MAX_AZ must be in 4..3600"
#endif
#if TRK_BODY_TABLE_MAX_EL < 1 || TRK_BODY_TABLE_MAX_EL > 1801
#error "TRK_BODY_TABLE_MAX_EL must be in 1..1801"
#endif

#endif /* TRK_BODY_OPT_H */
