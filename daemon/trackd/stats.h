/**
 * @file stats.h
 * @brief trackd's counters in one place: the STATS object of the socket protocol
 *        (docs/output-format.md) and the "outputs:" log line of SIGUSR1 and exit.
 *
 * Every loss the daemon can have is a counter here: frames (bad, skipped, without AP id,
 * late, over the unknown-tag limit), lines (stdout dropped or stopped), socket clients
 * dropped, live map events dropped for slow browsers, MQTT messages dropped from the queue, records of the recording and packets of
 * the pcapng export that were dropped, so "counts in = counts out + counted drops" can be
 * checked from outside.
 */
#ifndef TRKD_STATS_H
#define TRKD_STATS_H

#include <stddef.h>

struct trkd_app;

/**
 * @brief The STATS object, one line of JSON without newline.
 * @param a the daemon.
 * @param buf where to write.
 * @param cap its size.
 * @return the length; 0 when it does not fit.
 */
size_t trkd_stats_json(const struct trkd_app *a, char *buf, size_t cap);

/** @brief trkd_stats_json() as the socket's STATS callback (user is the trkd_app_t). */
size_t trkd_stats_sock_fn(void *user, char *buf, size_t cap);

/** @brief Log the outputs' counters (stdout, socket, MQTT, recording, pcapng) at info. */
void trkd_stats_log_outputs(const struct trkd_app *a);

#endif /* TRKD_STATS_H */
