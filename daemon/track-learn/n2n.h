/* track-learn n2n: fit each AP from node-to-node frames, write the corrected site file. */
#ifndef TRKL_N2N_H
#define TRKL_N2N_H

#include <stdint.h>
#include "input.h"
#include "trk/site.h"

/* 1 if the frame's transmitter is a node of the site (tag address == an AP id). */
int trkl_is_node(const trk_site_t *site, uint64_t tag);

/* Drops the node-to-node frames of fr (they are no tags); returns how many. */
size_t trkl_drop_node_frames(const trk_site_t *site, trkl_frames_t *fr);

/* Fits every AP from the node-to-node frames of fr (trk/n2n.h), prints the fits as CSV on
 * stdout, writes site + corrections to out as a learned site file (provenance: base_name,
 * base_crc, source). Returns the exit status: 0 written, 1 error, 3 no AP could be fitted. */
int trkl_n2n(const trk_site_t *site, const trkl_frames_t *fr, const char *out, const char *base_name,
             uint32_t base_crc, const char *source);

#endif
