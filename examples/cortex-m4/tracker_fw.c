/* The smallest firmware that tracks: load a compiled site file from flash, one tracker, one
 * scratch, updates from measurements. Linked (not run) by the Cortex-M4 build with section
 * garbage collection, so its text is what a board pays for the site loader and the tracker
 * alone: no site compiler, no learning, no CSV readers, no body models (scripts/fw-size.sh
 * prints it). A real firmware supplies the buffers, the radio driver and the output. */
#include <stddef.h>
#include <stdint.h>
#include "trk/sitefile.h"
#include "trk/tracker.h"

/* Where the board keeps things; volatile so the link keeps every call. */
extern const unsigned char trk_fw_site_file[];
extern const size_t trk_fw_site_len;
extern uint64_t trk_fw_tracker_mem[];
extern const size_t trk_fw_tracker_len;
extern uint64_t trk_fw_scratch_mem[];
extern const size_t trk_fw_scratch_len;
extern const trk_meas_t *volatile trk_fw_next_meas;

void trk_fw_publish(const trk_position_t *p);

static trk_site_store_t g_store;
static trk_position_t g_sm[TRK_TRACKER_DEFAULT_LAG + 1];

/* The firmware's entry: returns on an error, otherwise tracks forever. */
int trk_fw_main(void);
int trk_fw_main(void)
{
    trk_tracker_cfg_t cfg;
    trk_tracker_t *t;
    trk_scratch_t *s;
    if (trk_sitefile_load(trk_fw_site_file, trk_fw_site_len, &g_store) != TRK_OK) {
        return 1;
    }
    trk_tracker_cfg_default(&cfg);
    if (trk_tracker_init(trk_fw_tracker_mem, trk_fw_tracker_len, &cfg, &g_store.site, &t) != TRK_OK ||
        trk_scratch_init(trk_fw_scratch_mem, trk_fw_scratch_len, &g_store.site, &s) != TRK_OK) {
        return 2;
    }
    for (;;) {
        const trk_meas_t *m = trk_fw_next_meas;
        trk_update_out_t out = {0};
        uint32_t i;
        if (m == NULL) {
            uint32_t n;
            (void)trk_tracker_flush(t, g_sm, cfg.lag + 1u, &n);
            for (i = 0; i < n; i++) {
                trk_fw_publish(&g_sm[i]);
            }
            return 0;
        }
        out.smoothed = g_sm;
        out.smoothed_cap = cfg.lag + 1u;
        if (trk_tracker_update(t, s, m, 1.0, &out) != TRK_OK) {
            return 3;
        }
        if (out.has_rt) {
            trk_fw_publish(&out.rt);
        }
        for (i = 0; i < out.n_smoothed; i++) {
            trk_fw_publish(&g_sm[i]);
        }
    }
}
