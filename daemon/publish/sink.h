/**
 * @file sink.h
 * @brief A bounded, non-blocking output for one byte stream: stdout, a recording, the pcapng
 *        export. What every file-like output of trackd goes through.
 *
 * Records (a JSON line, a capture record, a pcapng block) are appended whole to a buffer of
 * a fixed size and written with non-blocking write(2) calls as the descriptor takes them, so
 * a consumer that stops reading (a stalled pipe, a suspended terminal) never stops the
 * daemon. Policies, the same for every sink:
 *  - **full buffer: the new record is dropped** (counted, logged at most every 10 s). The
 *    records already buffered stay whole and in order, so a consumer never sees half a line;
 *    after a stall it gets the buffered backlog, then a gap, then fresh records.
 *  - **write error** (reader gone, disk full, file size limit): the sink stops, says why
 *    once, and counts every later record as dropped. A regular file is truncated back to the
 *    end of the last record written completely, so a recording or an export always ends on
 *    a record boundary.
 *  - regular files never wait (the kernel takes the write or fails it); pipes, sockets and
 *    terminals are written non-blocking and polled for POLLOUT while bytes are pending.
 * Single-threaded; no allocation after trkd_sink_init().
 */
#ifndef TRKD_SINK_H
#define TRKD_SINK_H

#include <poll.h>
#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>

#include "publog.h"
#include "trk/status.h"

/** Default buffer of a sink [bytes]: about 3500 POSITION lines. */
#define TRKD_SINK_DEFAULT_BUF (1u << 20)
/** Smallest buffer: one record of every kind must fit. */
#define TRKD_SINK_MIN_BUF 65536u

/** Counters. Every record handed to the sink is counted once in records or dropped, and
 *  of the records, those that never reached the descriptor whole are counted in lost. */
typedef struct trkd_sink_stats {
    uint64_t records;   /**< records accepted into the buffer */
    uint64_t dropped;   /**< records refused: buffer full, or the sink had stopped */
    uint64_t lost;      /**< accepted records not written completely: cut by a write
                                  error, or still buffered at close */
    uint64_t bytes;     /**< bytes written to the descriptor */
    uint64_t unwritten; /**< bytes still buffered when the sink was closed */
    int stop_errno;     /**< errno that stopped the sink; 0 while it runs */
} trkd_sink_stats_t;

typedef struct trkd_sink {
    int fd;        /**< -1: closed */
    int owns_fd;   /**< close fd in trkd_sink_close() */
    int regular;   /**< a regular file: never polled, truncated on error */
    int sock;      /**< a socket: written with send(MSG_DONTWAIT), left blocking */
    char name[32]; /**< in log lines: "stdout", "record", "pcap" */
    char *buf;
    size_t cap, off, len; /**< pending bytes are buf[off .. len) */
    uint64_t stream_off;  /**< bytes written since open (the file offset of a new file) */
    uint64_t boundary;    /**< stream offset after the last record written completely */
    struct trkd_sink_end {
        uint64_t end;
        uint64_t n;
    } * ends;
    /**< ring of stream offsets where buffered records end (n: how
                                  many records end there or since the entry before), oldest
                                  first: cap / 128 entries (records average over 128 bytes; if
                                  not, the newest entry is overwritten and the boundary after
                                  an error lies a little further back, still on a record) */
    size_t ends_cap, ends_head, n_ends;
    uint64_t pending_records; /**< records buffered, not yet written completely */
    uint64_t drops_unlogged;  /**< drops since the last log line */
    int64_t drop_logged_ms;   /**< monotonic time of that line; 0: never */
    trkd_sink_stats_t st;
    trkd_pub_log_t log;
} trkd_sink_t;

/**
 * @brief Set up a sink on an open descriptor. A pipe or terminal is reopened non-blocking
 *        through /proc/self/fd (the shell's file description, often shared with stderr,
 *        stays blocking); a socket is written with MSG_DONTWAIT.
 * @param s the sink (caller memory).
 * @param fd the descriptor; it is replaced (dup2) when reopened.
 * @param owns_fd 1: close it in trkd_sink_close().
 * @param name short name for log lines.
 * @param cap buffer size; 0 = TRKD_SINK_DEFAULT_BUF; at least TRKD_SINK_MIN_BUF.
 * @param log where drops and errors are reported.
 * @return TRK_OK; TRK_E_ARG; TRK_E_NOMEM.
 */
trk_status_t trkd_sink_init(trkd_sink_t *s, int fd, int owns_fd, const char *name, size_t cap,
                            const trkd_pub_log_t *log);

/**
 * @brief Create (truncate) a file and set up a sink on it.
 * @return TRK_OK; TRK_E_IO when it cannot be opened (errno kept; a FIFO without a reader
 *         gives ENXIO); as trkd_sink_init() otherwise.
 */
trk_status_t trkd_sink_create(trkd_sink_t *s, const char *path, const char *name, size_t cap,
                              const trkd_pub_log_t *log);

/**
 * @brief Append one whole record and write what the descriptor takes now.
 * @param s the sink.
 * @param rec the bytes.
 * @param len their count (> 0).
 * @return TRK_OK; TRK_E_NOMEM when it was dropped because the buffer is full; TRK_E_IO when
 *         the sink has stopped (now or before); TRK_E_ARG.
 */
trk_status_t trkd_sink_write(trkd_sink_t *s, const void *rec, size_t len);

/** @brief Write pending bytes now (non-blocking). @return 0, or -1 when the sink stopped. */
int trkd_sink_flush(trkd_sink_t *s);

/** @brief Bytes waiting in the buffer. */
size_t trkd_sink_pending(const trkd_sink_t *s);

/** @brief 1 while running (no write error yet). */
int trkd_sink_running(const trkd_sink_t *s);

/**
 * @brief The pollfd entry while bytes wait for a descriptor that can block.
 * @return entries wanted (0 or 1); written only when cap >= 1.
 */
size_t trkd_sink_pollfds(const trkd_sink_t *s, struct pollfd *fds, size_t cap);

/** @brief After poll(): write if our descriptor is writable (other entries are ignored). */
void trkd_sink_handle(trkd_sink_t *s, const struct pollfd *fds, size_t n);

/**
 * @brief Write what is pending, waiting at most @p wait_ms in total for a slow consumer,
 *        then close. Bytes left over are counted in unwritten and logged.
 * @param s the sink; a closed one is ignored.
 * @param wait_ms the bound (SIGTERM must end the daemon in bounded time).
 * @return 0; -1 when bytes were lost or the sink had stopped.
 */
int trkd_sink_close(trkd_sink_t *s, int wait_ms);

#endif /* TRKD_SINK_H */
