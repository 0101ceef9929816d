/**
 * @file budget.h
 * @brief The most memory a configuration can make trackd use, per part, so that
 *        `--check-config` can refuse settings beyond `memory_max` before they are tried.
 *
 * Every limit in the configuration has a fixed cost per unit (docs/config.md "Memory"):
 * entities and unknown-tag slots (registry.h, one tracker each), the MQTT queue
 * (mqtt_queue.h), socket clients (client_buf each), the output buffers (sink.h), the
 * learner's measurements (two copies while re-learning). The sum is an upper bound of what
 * those parts allocate; the code, libraries and the site come on top (a few MB; the site's
 * size is in the start-up log line).
 */
#ifndef TRKD_BUDGET_H
#define TRKD_BUDGET_H

#include <stddef.h>

#include "config.h"

typedef struct trkd_budget {
    size_t registry; /**< entity table, hash, window states, the shared window pool */
    size_t trackers; /**< one tracker (and its state) per entity and unknown-tag slot (with a site) */
    size_t learner;  /**< collected measurements and the re-learning snapshot */
    size_t mqtt;     /**< the message queue, raw-report batches, MQTT sources (mqttsrc.h) */
    size_t socket;   /**< client output buffers */
    size_t outputs;  /**< stdout, recording and pcapng buffers */
    size_t total;
} trkd_budget_t;

/** @brief The (tag, AP) sums of the shared window pool for a configuration (aggregator.aps_per_tag,
 *         registry.h trkd_registry_pool_sums()). */
uint64_t trkd_budget_pool_sums(const trkd_config_t *c);

/**
 * @brief The bound for a configuration.
 * @param c the checked configuration.
 * @param tracker_size bytes of one entity's tracking state (trkd_track_t::entity_size: the tracker
 *        of trk_tracker_mem_size_site() and its history); 0 without a site.
 * @param body_size bytes more for an entity with body compensation (a tag with `body`, or a
 *        body model, which applies to every entity: trkd_track_t::body_size).
 * @param b receives the parts and the total.
 */
void trkd_budget_compute(const trkd_config_t *c, size_t tracker_size, size_t body_size, trkd_budget_t *b);

/**
 * @brief Check the bound against c->memory_max_mb.
 * @param err receives "needs up to N MiB (parts) ..." when it is exceeded.
 * @return 0 within the ceiling; -1 beyond it.
 */
int trkd_budget_check(const trkd_config_t *c, const trkd_budget_t *b, char *err, size_t errlen);

#endif /* TRKD_BUDGET_H */
