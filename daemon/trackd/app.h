/**
 * @file app.h
 * @brief The running daemon: sources, registry, trackers, outputs, recording, clock.
 *
 * Data path (docs/design.md): source bytes -> (recorded) -> adapter parser -> frame -> AP id
 * (the protocol's, or the port's fixed one) -> sniffer clock mapped to the gateway clock
 * (agg.h) -> registry window sums -> measurement per entity per window -> tracker ->
 * positions -> publishers. Everything runs on one thread, driven by loop.c.
 */
#ifndef TRKD_APP_H
#define TRKD_APP_H

#include <stdint.h>
#include <stdio.h>

#include "capture.h"
#include "config.h"
#include "recfile.h"
#include "registry.h"
#include "source.h"
#include "track.h"
#include "emit.h"
#include "rawpub.h"

#define TRKD_APP_MAX_SOURCES (TRKD_MAX_SOURCES + TRKD_CAPTURE_MAX_SOURCES)

typedef struct trkd_app {
    trkd_config_t cfg;
    unsigned n_sources;
    trkd_source_t src[TRKD_APP_MAX_SOURCES];
    trkd_registry_t reg;
    trkd_track_t track;
    trkd_emit_t emit;
    trkd_rawpub_t raw;                 /**< raw reports to MQTT (output.mqtt.raw_reports) */
    trkd_recfile_t *record;            /**< capture being written (bounded, non-blocking), or NULL */
    int64_t now_us;                    /**< gateway clock (virtual during a fast replay) */
    int virtual_clock;                 /**< 1: fast replay, the clock follows the capture */
    void (*drain)(struct trkd_app *a); /**< fast replay: waits until the stdout buffer has room
                                            (set by the loop, used by trkd_app_finish()) */
    /* replay */
    int replay_idx; /**< index of the replay source config, -1 if none */
    trkd_capture_reader_t *replay;
    trkd_capture_rec_t *rec; /**< the next record, when rec_pending */
    int rec_pending;
    unsigned replay_base;    /**< src[] index of the capture's first source */
    int64_t replay_t0_us;    /**< real-speed replay: time of the first record ... */
    int64_t replay_wall0_us; /**< ... and the wall time it was replayed at */
    uint64_t frames_total;
    trkd_ratelimit_t rl_unknown; /**< "frames of unconfigured tags" log lines */
    trkd_ratelimit_t rl_pool;    /**< "window pool full" log lines */
} trkd_app_t;

/**
 * @brief Builds the daemon from a checked config: loads the site, opens the replay
 *        capture's header, creates the registry, the tracking glue and the outputs.
 *        Does not open live ports (trkd_app_open_sources()).
 * @param a       the daemon (caller memory)
 * @param cfg     a checked configuration (copied)
 * @param outputs 1: also open the publishers and the recording; 0 (--check-config): do not
 * @return TRK_OK or an error already logged.
 */
trk_status_t trkd_app_init(trkd_app_t *a, const trkd_config_t *cfg, int outputs);

/** @brief Opens every live source; failures are logged and put into retry. */
void trkd_app_open_sources(trkd_app_t *a);

/** @brief Reopens lost ports whose retry time has come (quietly: the loss was logged). */
void trkd_app_retry(trkd_app_t *a);

/** @brief Handles bytes read from source @p s at the current clock. */
void trkd_app_bytes(trkd_app_t *a, trkd_source_t *s, const uint8_t *data, size_t len);

/**
 * @brief The adapters' frame callback (appframe.c): @p user is the trkd_source_t. The frame
 *        gets its AP id (the protocol's or the port's), its time on the gateway clock, goes
 *        to the raw-report publisher when that is on, then to the aggregator.
 */
void trkd_app_on_frame(void *user, const trka_frame_t *f);

/**
 * @brief Aggregates one frame that arrives already decoded, with its time already on this
 *        gateway's clock (an MQTT source's reports, mqttsrc.h).
 * @param f    the frame, with f->has_ap set
 * @param t_us its time (<= a->now_us)
 */
void trkd_app_report(trkd_app_t *a, trkd_source_t *s, const trka_frame_t *f, int64_t t_us);

/** @brief A source went away (unplug, EOF, read error): one log line, retry unless @p eof. */
void trkd_app_lost(trkd_app_t *a, trkd_source_t *s, const char *why, int eof);

/**
 * @brief Appends an event record ("open", "close", "error") of source @p s to the recording.
 * @param text free text or NULL.
 */
void trkd_app_record_event(trkd_app_t *a, const trkd_source_t *s, const char *ev, const char *text);

/** @brief Advances the gateway clock to @p now_us (never backwards) and closes windows. */
void trkd_app_advance(trkd_app_t *a, int64_t now_us);

/** @brief End of run (SIGTERM, end of replay): close all windows, flush every tracker. */
void trkd_app_finish(trkd_app_t *a);

/** @brief Frees everything. */
void trkd_app_free(trkd_app_t *a);

/** @brief Logs the counters of every source and of the registry (at info level). */
void trkd_app_stats(const trkd_app_t *a);

/** @brief Gateway wall clock [us since epoch]. */
int64_t trkd_wall_us(void);

#endif /* TRKD_APP_H */
