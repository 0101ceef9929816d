/**
 * @file loop.h
 * @brief The event loop: poll() over the live sources and a signal self-pipe, timers for the
 *        aggregator windows, port retries and real-speed replay; or, for a fast replay, a
 *        plain loop over the capture on a virtual clock.
 */
#ifndef TRKD_LOOP_H
#define TRKD_LOOP_H

#include "app.h"

typedef enum trkd_loop_result {
    TRKD_LOOP_DONE = 0, /**< all input ended (replay, stdin) */
    TRKD_LOOP_STOP,     /**< SIGTERM / SIGINT */
    TRKD_LOOP_RELOAD,   /**< SIGHUP */
    TRKD_LOOP_ERROR     /**< a damaged capture, or poll() failed */
} trkd_loop_result_t;

/** @brief Installs the signal handlers (TERM, INT, HUP, USR1 = log the counters; PIPE
 *  ignored). @return 0 or -1. */
int trkd_loop_signals(void);

/** @brief Runs until input ends, a signal arrives or an error happens. */
trkd_loop_result_t trkd_loop_run(trkd_app_t *a);

#endif /* TRKD_LOOP_H */
