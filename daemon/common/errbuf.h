/**
 * @file errbuf.h
 * @brief The size of the daemon side's error-message buffers, one for every program.
 *
 * A message names a file (up to TRKD_PATH_MAX, 512 bytes), often a line and a key, sometimes a
 * second file or a message of a lower layer, and says what is wrong; 1536 bytes hold the
 * longest of them without cutting the part that says what to do.
 */
#ifndef TRKD_ERRBUF_H
#define TRKD_ERRBUF_H

#define TRKD_ERR_MAX 1536

#endif /* TRKD_ERRBUF_H */
