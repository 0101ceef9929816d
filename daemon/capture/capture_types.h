/**
 * @file capture_types.h
 * @brief The capture format's header and record types (docs/capture-format.md), shared by the
 *        line codec (capline.h) and the file reader and writer (capture.h).
 */
#ifndef TRKD_CAPTURE_TYPES_H
#define TRKD_CAPTURE_TYPES_H

#include <stddef.h>
#include <stdint.h>
#include "trk/status.h"

#define TRKD_CAPTURE_VERSION 1
#define TRKD_CAPTURE_MAX_SOURCES 64
#define TRKD_CAPTURE_NAME_MAX 32
#define TRKD_CAPTURE_LINE_MAX 4096
/** Writers split data into lines of at most this many bytes. */
#define TRKD_CAPTURE_CHUNK 64

/** One source declared in the header. Empty strings / 0 mean "not given". */
typedef struct trkd_capture_source {
    char name[TRKD_CAPTURE_NAME_MAX];
    char adapter[TRKD_CAPTURE_NAME_MAX];
    uint32_t ap; /**< fixed AP id, valid when has_ap */
    int has_ap;
    char device[256];
    uint32_t baud;
    char framing[8];
} trkd_capture_source_t;

/** The header of a capture. */
typedef struct trkd_capture_header {
    int version;
    char created[64];
    char command[1024];
    char site[256];
    char notes[1024]; /**< repeated notes lines joined with "\n" (truncated if longer) */
    unsigned n_sources;
    trkd_capture_source_t sources[TRKD_CAPTURE_MAX_SOURCES];
} trkd_capture_header_t;

typedef enum trkd_capture_kind { TRKD_CAPTURE_DATA = 0, TRKD_CAPTURE_EVENT = 1 } trkd_capture_kind_t;

/** One record. For data, data[0..len-1]; for events, event ("open", "close", "error") and text. */
typedef struct trkd_capture_rec {
    int64_t t_us;    /**< gateway time [microseconds since epoch], exact */
    unsigned source; /**< index into the header's sources */
    trkd_capture_kind_t kind;
    size_t len;
    uint8_t data[TRKD_CAPTURE_LINE_MAX / 2];
    char event[16];
    char text[256];
    unsigned long line; /**< line number of the record in the file */
} trkd_capture_rec_t;

#endif /* TRKD_CAPTURE_TYPES_H */
