/* trackd's learning module, internal: the state shared by relearn.c (collection, tag
 * calibration, the live map) and relearn_job.c (learning jobs, validation, the switch, the
 * worker thread). Not a public header: relearn.h is the interface. */
#ifndef TRKD_RELEARN_INT_H
#define TRKD_RELEARN_INT_H

#include <pthread.h>
#include "relearn.h"
#include "split.h"

/* Worker thread stack [bytes]. */
#define TRKD_RELEARN_STACK (8u << 20)

typedef struct tagcal {
    uint64_t id;     /* the full tag address: two tags sharing the low half differ */
    uint32_t last_n; /* readings at the last calibration attempt */
    int have;
    trk_calib_t c;
    trk_hist_t h;
} tagcal_t;

/* One learning job: inputs snapshotted on the caller's thread, outputs read back there. */
typedef struct job {
    trkd_split_t split;
    float *off;   /* [n_pairs] in: live offsets, out: candidate */
    int16_t *rss; /* [map_len] candidate */
    trkd_relearn_result_t res;
    trk_calib_t calib; /* mean calibration applied (provenance) */
} job_t;

struct trkd_relearn {
    trkd_relearn_opts_t o;
    char *out_path, *base_name, *tool, *source;
    trk_site_t base;
    size_t map_len, n_pairs;
    uint16_t *zones; /* [n_cells] automatic zones (o.learn.zones points here), or NULL */
    uint32_t n_zones;
    int16_t *base_rss, *live_rss, *prev_rss;
    float *live_off, *prev_off;
    int have_prev;
    uint32_t gen;
    trk_meas_t *ring;
    uint32_t head, n;
    tagcal_t *tags;
    uint32_t n_tags, tags_dropped;
    trk_hist_t ref;
    int ref_ok;
    /* worker */
    pthread_t th;
    int running;
    pthread_mutex_t mu;
    int done;
    job_t *job;
};

/* Logs through opts.log (level 0 error .. 3 debug); nothing without a sink. */
void trkd_relearn_logf(const trkd_relearn_t *l, trkd_log_level_t level, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Applies the tag's known calibration to a measurement in place (trkd_relearn_calibrate()). */
uint32_t trkd_relearn_calibrate_copy(const trkd_relearn_t *l, trk_meas_t *m);

#endif
