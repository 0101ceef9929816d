/* track-learn input: frames from measurement logs and captures, aggregated into windows. */
#ifndef TRKL_INPUT_H
#define TRKL_INPUT_H

#include <stddef.h>
#include <stdint.h>
#include "trk/meas.h"
#include "trk/status.h"

typedef struct trkl_frame {
    uint64_t tag;
    int64_t t_us;
    uint32_t ap;
    float rss;
    int16_t seq; /* sequence number, -1 if the frame has none */
} trkl_frame_t;

typedef struct trkl_frames {
    trkl_frame_t *v;
    size_t n, cap;
    uint64_t bad;   /* packets the parsers rejected */
    uint64_t no_ap; /* frames without an AP id (sniffer port without a fixed AP) */
} trkl_frames_t;

/* Appends the frames of a measurement log CSV (`t,ap,tag,rssi`, docs/adapters.md). */
trk_status_t trkl_read_log(const char *path, trkl_frames_t *fr, char *err, size_t errlen);

/* Appends the frames of a capture file (docs/capture-format.md); times are the gateway's. */
trk_status_t trkl_read_capture(const char *path, trkl_frames_t *fr, char *err, size_t errlen);

/* Mean RSS per (tag, AP) in windows of window_s, the TRK_MAX_MEAS_APS strongest APs each;
 * one entity per tag. *out is malloc'ed, time-ordered per tag. Sorts fr. */
trk_status_t trkl_aggregate(trkl_frames_t *fr, double window_s, trk_meas_t **out, size_t *n,
                            uint32_t *n_tags);

/* trackd's aggregator.combine max_per_packet before trkl_aggregate(): the copies of one
 * packet that one AP reported (several receivers: the same seq, or, without one, within
 * gap_us of the packet's first reading) become one frame at the strongest copy, at the first
 * copy's time. Sorts fr by tag and time; returns the number of copies merged away. */
size_t trkl_merge_copies(trkl_frames_t *fr, int64_t gap_us);

void trkl_frames_free(trkl_frames_t *fr);

#endif
