/**
 * @file mqttsrc.h
 * @brief A source of type mqtt: the raw reports (rawrep.h) of any number of gateways,
 *        subscribed to through a broker and handed to this trackd's one aggregator
 *        (docs/trackd.md, "Several gateways").
 *
 * Runs inside the event loop like the MQTT publisher: libmosquitto's non-threaded calls on
 * the broker socket (mosquitto_loop_read/write/misc), no thread. Per message: its gateway
 * is looked up (gwtab.h: first message, silent, heard again are logged), each record is
 * kept or not by the shard filter, dropped when another gateway already delivered it
 * (gwtab.h, trkd_xdedup_t), mapped to this tracker's clock and aggregated. A lost broker
 * is a lost port: logged once, reconnected every TRKD_RETRY_US without blocking the loop.
 */
#ifndef TRKD_MQTTSRC_H
#define TRKD_MQTTSRC_H

#include <stddef.h>

#include "srcops.h"

/** @brief Bytes one mqtt source allocates (at its first connection): its client state, gateway
 *         table and duplicate filter (budget.h). */
size_t trkd_mqttsrc_mem(void);

struct cJSON;
struct trkd_source;

/**
 * @brief Adds an mqtt source's counters to its STATS entry @p so (docs/output-format.md):
 *        `messages`, `bad_messages`, `bad_lines`, `copies`, `other_shard` and `gateways`
 *        (per gateway: `id`, `silent`, `messages`, `reports`, `copies`, `silences`).
 */
void trkd_mqttsrc_json(const struct trkd_source *s, struct cJSON *so);

/** @brief The operations of type mqtt (srcops.h). */
const trkd_source_ops_t *trkd_mqttsrc_ops(void);

#endif /* TRKD_MQTTSRC_H */
