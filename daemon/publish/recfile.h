/**
 * @file recfile.h
 * @brief A file output whose records are formatted with stdio (the capture writer, the
 *        pcapng writer take a FILE *) and go out whole through a bounded non-blocking sink.
 *
 * Each record is written into a memory stream (fmemopen) between trkd_recfile_begin() and
 * trkd_recfile_end(), then handed to the sink as one unit: so the file, whatever happens to
 * the disk, ends on a record boundary (sink.h), and a FIFO whose reader stalls never stops
 * the daemon. Regular files are written in batches and flushed once per second of the
 * caller's clock (trkd_recfile_tick()) so a crash or a power cut loses about a second.
 */
#ifndef TRKD_RECFILE_H
#define TRKD_RECFILE_H

#include <stdint.h>
#include <stdio.h>

#include "sink.h"

/** Longest record: a capture header with 64 sources, or one 4 KiB read as capture text. */
#define TRKD_RECFILE_REC_MAX 32768

typedef struct trkd_recfile {
    trkd_sink_t sink;
    FILE *mem; /**< NULL: not open */
    char rec[TRKD_RECFILE_REC_MAX];
    int64_t flushed_us; /**< caller's clock at the last flush */
    uint64_t too_long;  /**< records that did not fit rec (dropped, counted) */
} trkd_recfile_t;

/**
 * @brief Create (truncate) the file.
 * @param r the output (caller memory).
 * @param path the file.
 * @param name short name for log lines ("record", "pcap").
 * @param cap sink buffer [bytes]; 0 = TRKD_SINK_DEFAULT_BUF.
 * @param log where drops and errors are reported.
 * @return TRK_OK; TRK_E_IO (errno set); TRK_E_NOMEM.
 */
trk_status_t trkd_recfile_open(trkd_recfile_t *r, const char *path, const char *name, size_t cap,
                               const trkd_pub_log_t *log);

/** @brief 1 while the output takes records (open, no write error). */
int trkd_recfile_on(const trkd_recfile_t *r);

/** @brief Start a record: the stream to format it into, or NULL when the output is off. */
FILE *trkd_recfile_begin(trkd_recfile_t *r);

/**
 * @brief Hand the record formatted since trkd_recfile_begin() to the sink.
 * @return as trkd_sink_write(); TRK_E_RANGE when it exceeded TRKD_RECFILE_REC_MAX (dropped).
 */
trk_status_t trkd_recfile_end(trkd_recfile_t *r);

/** @brief Flush the batch when a second of @p now_us has passed since the last one. */
void trkd_recfile_tick(trkd_recfile_t *r, int64_t now_us);

/**
 * @brief Write the rest (at most @p wait_ms of waiting for a FIFO reader) and close.
 * @return 0; -1 when records were lost or the file could not be closed (logged).
 */
int trkd_recfile_close(trkd_recfile_t *r, int wait_ms);

#endif /* TRKD_RECFILE_H */
