/* The counters as a STATS object and as log lines: see stats.h. */
#include "stats.h"

#include <cjson/cJSON.h>
#include <inttypes.h>
#include <stdio.h>
#include <string.h>

#include "app.h"
#include "json.h"
#include "log.h"
#include "mqttsrc.h"
#include "publish.h"

static const char *const g_state_names[] = {"closed", "open", "retry", "eof"};

/* Counters are integers; cJSON stores doubles, exact up to 2^53, which any counter here
 * stays below for centuries. */
static void prv_num(cJSON *o, const char *k, uint64_t v)
{
    cJSON_AddNumberToObject(o, k, (double)v);
}

/* A group of counters: keys and values side by side, so each group is one table. */
static void prv_nums(cJSON *o, const char *const *keys, const uint64_t *vals, size_t n)
{
    for (size_t i = 0; o != NULL && i < n; i++)
        prv_num(o, keys[i], vals[i]);
}

static void prv_sink_json(cJSON *parent, const char *key, const trkd_sink_stats_t *st, int on)
{
    cJSON *o = cJSON_AddObjectToObject(parent, key);

    if (o == NULL)
        return;
    {
        static const char *const k[] = {"records", "dropped", "lost", "bytes", "unwritten"};
        const uint64_t v[] = {st->records, st->dropped, st->lost, st->bytes, st->unwritten};
        prv_nums(o, k, v, sizeof v / sizeof v[0]);
    }
    cJSON_AddBoolToObject(o, "running", on);
    if (st->stop_errno != 0)
        cJSON_AddStringToObject(o, "error", strerror(st->stop_errno));
}

static cJSON *prv_tree(const trkd_app_t *a)
{
    const trkd_registry_stats_t *r = &a->reg.stats;
    trkd_publish_t *pub = a->emit.pub;
    const trkd_out_t *out = trkd_publish_out(pub);
    trkd_sock_t *sock = trkd_publish_sock(pub);
    trkd_mqtt_t *mq = trkd_publish_mqtt(pub);
    char t[TRKD_JSON_NUM_MAX];
    cJSON *o = cJSON_CreateObject(), *arr, *g;

    if (o == NULL)
        return NULL;
    trkd_json_time_text(a->now_us, t, sizeof t);
    cJSON_AddStringToObject(o, "class", "STATS");
    cJSON_AddRawToObject(o, "t", t);
    arr = cJSON_AddArrayToObject(o, "sources");
    for (unsigned i = 0; arr != NULL && i < a->n_sources; i++) {
        const trkd_source_t *s = &a->src[i];
        cJSON *so = cJSON_CreateObject();
        trka_counters_t c;

        if (so == NULL || !cJSON_AddItemToArray(arr, so)) {
            cJSON_Delete(so);
            break;
        }
        trka_parser_counters(&s->parser, &c);
        cJSON_AddStringToObject(so, "name", s->cfg.name);
        cJSON_AddStringToObject(so, "state", (unsigned)s->state < 4 ? g_state_names[s->state] : "?");
        {
            /* An mqtt source's frames are the reports it handed on (no parser). */
            static const char *const k[] = {"bytes", "frames", "bad", "ignored", "skipped", "no_ap"};
            const uint64_t v[] = {s->bytes,        s->cfg.type == TRKD_SRC_MQTT ? s->frames : c.frames_good,
                                  c.frames_bad,    c.frames_ignored,
                                  c.bytes_skipped, s->no_ap};
            prv_nums(so, k, v, sizeof v / sizeof v[0]);
        }
        if (s->cfg.type == TRKD_SRC_MQTT)
            trkd_mqttsrc_json(s, so);
    }
    if (a->raw.on) {
        static const char *const k[] = {"reports", "messages", "refused"};
        const uint64_t v[] = {a->raw.reports, a->raw.messages, a->raw.refused};
        prv_nums(cJSON_AddObjectToObject(o, "raw_reports"), k, v, sizeof v / sizeof v[0]);
    }
    {
        static const char *const k[] = {"used",   "duplicate",   "late",      "unknown_tag", "unknown_full",
                                        "merged", "ap_overflow", "pool_full", "windows"};
        const uint64_t v[] = {r->used,   r->duplicate,   r->late,      r->unknown_tag, r->unknown_full,
                              r->merged, r->ap_overflow, r->pool_full, r->windows};
        prv_nums(cJSON_AddObjectToObject(o, "aggregator"), k, v, sizeof v / sizeof v[0]);
    }
    prv_num(o, "positions", a->emit.positions);
    if (out != NULL)
        prv_sink_json(o, "stdout", &out->sink.st, trkd_sink_running(&out->sink));
    if (sock != NULL) {
        static const char *const k[] = {"clients", "accepted", "rejected", "dropped", "lines", "commands"};
        trkd_sock_stats_t ss;
        if (trkd_sock_stats(sock, &ss) == TRK_OK) {
            const uint64_t v[] = {ss.clients, ss.accepted, ss.rejected, ss.dropped, ss.lines, ss.commands};
            prv_nums(cJSON_AddObjectToObject(o, "socket"), k, v, sizeof v / sizeof v[0]);
        }
    }
    if (mq != NULL) {
        static const char *const k[] = {"connects", "disconnects", "published",
                                        "queued",   "dropped",     "superseded"};
        trkd_mqtt_stats_t ms;
        if (trkd_mqtt_stats(mq, &ms) == TRK_OK && (g = cJSON_AddObjectToObject(o, "mqtt")) != NULL) {
            const uint64_t v[] = {ms.connects, ms.disconnects, ms.published,
                                  ms.queued,   ms.dropped,     ms.superseded};
            cJSON_AddBoolToObject(g, "connected", ms.connected);
            prv_nums(g, k, v, sizeof v / sizeof v[0]);
        }
    }
    if (trkd_publish_web(pub) != NULL) {
        static const char *const k[] = {"clients", "accepted", "rejected", "requests",
                                        "refused", "events",   "dropped"};
        trkd_web_stats_t ws;
        if (trkd_web_stats(trkd_publish_web(pub), &ws) == TRK_OK) {
            const uint64_t v[] = {ws.clients, ws.accepted, ws.rejected, ws.requests,
                                  ws.refused, ws.events,   ws.dropped};
            prv_nums(cJSON_AddObjectToObject(o, "web"), k, v, sizeof v / sizeof v[0]);
        }
    }
    if (a->record != NULL)
        prv_sink_json(o, "record", &a->record->sink.st, trkd_recfile_on(a->record));
    if (a->emit.pcap != NULL)
        prv_sink_json(o, "pcap", &a->emit.pcap->sink.st, trkd_recfile_on(a->emit.pcap));
    return o;
}

size_t trkd_stats_json(const trkd_app_t *a, char *buf, size_t cap)
{
    cJSON *o = prv_tree(a);
    int ok =
        o != NULL && cap > 0 && cJSON_PrintPreallocated(o, buf, (int)(cap > 1u << 30 ? 1u << 30 : cap), 0);

    cJSON_Delete(o);
    return ok ? strlen(buf) : 0;
}

size_t trkd_stats_sock_fn(void *user, char *buf, size_t cap)
{
    return trkd_stats_json(user, buf, cap);
}

static void prv_log_sink(const char *name, const trkd_sink_stats_t *st)
{
    trkd_log(TRKD_LOG_INFO,
             "%s: %" PRIu64 " records, %" PRIu64 " dropped (buffer full or stopped), %" PRIu64
             " lost (write error); %" PRIu64 " bytes written%s%s",
             name, st->records, st->dropped, st->lost, st->bytes, st->stop_errno ? "; stopped: " : "",
             st->stop_errno ? strerror(st->stop_errno) : "");
}

void trkd_stats_log_outputs(const trkd_app_t *a)
{
    trkd_publish_t *pub = a->emit.pub;
    const trkd_out_t *out = trkd_publish_out(pub);
    trkd_sock_t *sock = trkd_publish_sock(pub);
    trkd_mqtt_t *mq = trkd_publish_mqtt(pub);

    if (out != NULL)
        prv_log_sink("stdout", &out->sink.st);
    if (sock != NULL) {
        trkd_sock_stats_t ss;
        if (trkd_sock_stats(sock, &ss) == TRK_OK)
            trkd_log(TRKD_LOG_INFO,
                     "socket: %zu clients, %" PRIu64 " accepted, %" PRIu64 " rejected, %" PRIu64
                     " dropped (too slow), %" PRIu64 " lines",
                     ss.clients, ss.accepted, ss.rejected, ss.dropped, ss.lines);
    }
    if (mq != NULL) {
        trkd_mqtt_stats_t ms;
        if (trkd_mqtt_stats(mq, &ms) == TRK_OK)
            trkd_log(TRKD_LOG_INFO,
                     "mqtt: %s, %" PRIu64 " connects, %" PRIu64 " disconnects, %" PRIu64
                     " published, %zu queued, %" PRIu64 " dropped (queue full), %" PRIu64 " superseded",
                     ms.connected ? "connected" : "not connected", ms.connects, ms.disconnects, ms.published,
                     ms.queued, ms.dropped, ms.superseded);
    }
    if (trkd_publish_web(pub) != NULL) {
        trkd_web_stats_t ws;
        if (trkd_web_stats(trkd_publish_web(pub), &ws) == TRK_OK)
            trkd_log(TRKD_LOG_INFO,
                     "web: %zu live map clients, %" PRIu64 " requests (%" PRIu64 " refused: token), %" PRIu64
                     " streams (%" PRIu64 " refused: full), %" PRIu64 " events, %" PRIu64
                     " dropped (too slow)",
                     ws.clients, ws.requests, ws.refused, ws.accepted, ws.rejected, ws.events, ws.dropped);
    }
    if (a->record != NULL)
        prv_log_sink("record", &a->record->sink.st);
    if (a->emit.pcap != NULL)
        prv_log_sink("pcap", &a->emit.pcap->sink.st);
}
