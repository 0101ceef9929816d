/* Upper bound of the memory a configuration asks for: see budget.h. */
#include "budget.h"

#include <math.h>
#include <stdio.h>

#include "mqtt_queue.h"
#include "mqttsrc.h"
#include "rawpub.h"
#include "recfile.h"
#include "registry.h"
#include "sink.h"
#include "sock.h"
#include "trk/body.h"
#include "trk/meas.h"

/* A learner entry is a trk_meas_t plus its bookkeeping; the snapshot copies each once. */
#define LEARN_ENTRY_OVERHEAD 64

static size_t prv_slots_of(const trkd_config_t *c)
{
    return c->n_entities + (c->track_unknown ? c->max_unknown : 0);
}

uint64_t trkd_budget_pool_sums(const trkd_config_t *c)
{
    size_t n_tags = 0;

    for (unsigned i = 0; i < c->n_entities; i++)
        n_tags += c->entities[i].n_tags;
    return trkd_registry_pool_sums(n_tags, c->track_unknown ? c->max_unknown : 0, c->aps_per_tag,
                                   (int64_t)llround(c->window_s * 1e6), (int64_t)llround(c->grace_s * 1e6));
}

void trkd_budget_compute(const trkd_config_t *c, size_t tracker_size, size_t body_size, trkd_budget_t *b)
{
    unsigned n_tags = 0;
    size_t n_body = c->body_model != TRK_BODY_MODEL_NONE ? prv_slots_of(c) : 0;
    size_t slots = prv_slots_of(c);
    size_t clients = c->sock_max_clients ? c->sock_max_clients : TRKD_SOCK_DEFAULT_CLIENTS;
    size_t cbuf = c->sock_client_buf ? c->sock_client_buf : TRKD_SOCK_DEFAULT_BUF;
    size_t file_out = TRKD_SINK_DEFAULT_BUF + sizeof(trkd_recfile_t);

    for (unsigned i = 0; i < c->n_entities; i++) {
        int body = 0;
        n_tags += c->entities[i].n_tags;
        for (unsigned t = 0; t < c->entities[i].n_tags; t++)
            body |= c->entities[i].tags[t].body[0] != '\0';
        if (c->body_model == TRK_BODY_MODEL_NONE)
            n_body += (size_t)body;
    }
    b->registry = trkd_registry_mem(c->n_entities, n_tags, c->track_unknown, c->max_unknown,
                                    trkd_budget_pool_sums(c), c->combine == TRKD_COMBINE_MAX_PER_PACKET);
    b->trackers = c->site[0] ? slots * tracker_size + n_body * body_size : 0;
    b->learner =
        c->learn.enable ? 2 * (size_t)c->learn.max_meas * (sizeof(trk_meas_t) + LEARN_ENTRY_OVERHEAD) : 0;
    b->mqtt = c->mqtt_host[0] ? trkd_mqtt_queue_mem(c->mqtt_queue_max ? c->mqtt_queue_max : 256) : 0;
    if (c->mqtt_host[0] && c->raw.enable)
        b->mqtt += (c->raw.shards ? c->raw.shards : 1) * sizeof(trkd_rawpub_batch_t);
    for (unsigned i = 0; i < c->n_sources; i++)
        b->mqtt += c->sources[i].type == TRKD_SRC_MQTT ? trkd_mqttsrc_mem() : 0;
    b->socket = c->sock_path[0] || c->sock_tcp_port > 0 ? clients * cbuf : 0;
    b->outputs =
        (c->out_stdout ? c->out_stdout_buf : 0) + (c->record[0] ? file_out : 0) + (c->pcap[0] ? file_out : 0);
    b->total = b->registry + b->trackers + b->learner + b->mqtt + b->socket + b->outputs;
}

static double prv_mib(size_t n)
{
    return (double)n / (1024.0 * 1024.0);
}

int trkd_budget_check(const trkd_config_t *c, const trkd_budget_t *b, char *err, size_t errlen)
{
    if (b->total <= (size_t)c->memory_max_mb * 1024 * 1024)
        return 0;
    snprintf(err, errlen,
             "%s: the configuration needs up to %.1f MiB (entities and unknown-tag slots %.1f, "
             "trackers %.1f, learning %.1f, MQTT queue and sources %.1f, socket clients %.1f, output buffers "
             "%.1f), more than "
             "memory_max %u MiB: lower unknown_tags.max, mqtt.queue_max, socket.client_buf or "
             "learning.max_measurements, or raise memory_max",
             c->path, prv_mib(b->total), prv_mib(b->registry), prv_mib(b->trackers), prv_mib(b->learner),
             prv_mib(b->mqtt), prv_mib(b->socket), prv_mib(b->outputs), c->memory_max_mb);
    return -1;
}
