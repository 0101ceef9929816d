/* A simulated walk with a strong body-shadowing model, shared by the body tests and the
 * body benchmark: a small office (corridor and eight rooms), a person walking at 1 m/s who
 * wears up to three tags (chest, back, right wrist) and faces where they walk, and the
 * measurement every second: model RSS at the exact position + true body gain + noise.
 * Host code (uses malloc through synth_site.c). */
#ifndef TRK_TEST_BODY_SIM_H
#define TRK_TEST_BODY_SIM_H

#include <stdint.h>
#include "trk/body.h"
#include "trk/baseline.h"
#include "../tracker/synth_site.h"

#define SIM_MAX_STEPS 256
#define SIM_TAGS 3

/* What is simulated ("truth") and how it is tracked. */
typedef struct sim_cfg {
    uint64_t seed;
    float noise_db;             /* std of the per-(tag, AP, update) noise [dB] */
    float true_a_max[SIM_TAGS]; /* true loss straight behind per tag (chest, back, wrist) [dB] */
    float true_k, true_m;       /* shape exponents of the true model */
    uint32_t tag_mask;          /* which of the three tags are worn (bit 0 chest, 1 back, 2 wrist) */
    uint32_t model;             /* trk_body_model_t used by the tracker */
    int calibrate;              /* 1: per-tag offset from a simulated rotation in place */
    float comp_db;              /* body.comp_db; also the table range (0: keep the parametric A_max) */
    int exact_heading;          /* 1: give the tracker the true heading (TRK_BODY_HEADING_EXTERNAL) */
    int fine;                   /* 1 (model table): the site geometry and fine grids (trk_body_fine_init()) */
} sim_cfg_t;

typedef struct sim_result {
    uint32_t n;                       /* updates */
    float err_basic[SIM_MAX_STEPS];   /* basic fingerprinting error per update [m] */
    float err_rt[SIM_MAX_STEPS];      /* tracker real-time error [m] */
    float err_sm[SIM_MAX_STEPS];      /* tracker smoothed error [m] */
    float err_heading[SIM_MAX_STEPS]; /* eq. 3.7 error of the heading used [deg], NaN if unknown */
    float offset_db[SIM_TAGS];        /* calibration offsets used */
} sim_result_t;

/* The site (built once; free with synth_free()). Returns 0 on success. */
int sim_build_site(synth_site_t *s);
/* Defaults: seed 1, noise 4 dB, true A_max 20/20/10 dB, k 1.5, m 1, all tags, model NONE,
 * no calibration, comp 6 dB, estimated heading. */
void sim_cfg_default(sim_cfg_t *c);
/* Runs the walk; returns 0 on success. */
int sim_run(const synth_site_t *s, const sim_cfg_t *c, sim_result_t *r);
/* The walk's measurements (no calibration turn) and truth (x, y, heading); returns the count. */
uint32_t sim_walk_meas(const synth_site_t *s, const sim_cfg_t *c, trk_meas_t *m, float (*truth)[3],
                       uint32_t cap);
/* Mean, standard deviation and percentile (0..100) of v[0..n), ignoring NaN. */
double sim_mean(const float *v, uint32_t n);
double sim_std(const float *v, uint32_t n);
double sim_pct(const float *v, uint32_t n, double p);

#endif
