/* Stand-ins for what a board provides (flash image, RAM buffers, the output), so the
 * tracker firmware links for the footprint. Sizes are those of the example office at 1 m
 * with the default settings (docs/tracker.md, Memory). */
#include <stddef.h>
#include <stdint.h>
#include "trk/tracker.h"

const unsigned char trk_fw_site_file[16] = {0};
const size_t trk_fw_site_len = sizeof trk_fw_site_file;
uint64_t trk_fw_tracker_mem[8192 / 8];
const size_t trk_fw_tracker_len = sizeof trk_fw_tracker_mem;
uint64_t trk_fw_scratch_mem[8];
const size_t trk_fw_scratch_len = sizeof trk_fw_scratch_mem;
const trk_meas_t *volatile trk_fw_next_meas;
volatile float trk_fw_last_x;

void trk_fw_publish(const trk_position_t *p);
void trk_fw_publish(const trk_position_t *p)
{
    trk_fw_last_x = p->x;
}
