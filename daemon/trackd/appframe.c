/* The frame path of the daemon (app.h): a decoded frame, or an MQTT source's report, to the
 * pcapng export, the raw-report publisher and the aggregator. */
#include "app.h"

#include <inttypes.h>
#include <string.h>

#include "log.h"
#include "publish.h"

/* No time yet: prv_frame() maps the frame's own. */
#define PRV_T_UNSET INT64_MIN

/* A frame with its AP id into the aggregator; @p t is its gateway time or PRV_T_UNSET. */
static void prv_frame(trkd_app_t *a, trkd_source_t *s, const trka_frame_t *f, uint32_t ap, int64_t t)
{
    trkd_tagkey_t key;
    trkd_frame_result_t res;

    trkd_emit_ap_heard(&a->emit, ap, a->now_us);
    if (trkd_track_node_frame(&a->track, ap, f->tag, (float)f->rssi_dbm)) {
        s->frames++;
        a->frames_total++;
        return;
    }
    if (t == PRV_T_UNSET)
        t = f->t_kind == TRKA_T_NONE ? a->now_us : trkd_clocksync_map(&s->clock, f->t, a->now_us);
    key.tag = f->tag;
    key.mode = f->tag_mode;
    s->frames++;
    a->frames_total++;
    /* An edge-only gateway (raw reports on, no entity, no unknown tags tracked) publishes
     * what it hears and aggregates nothing. */
    if (a->raw.on && a->cfg.n_entities == 0 && !a->cfg.track_unknown)
        return;
    res = trkd_registry_frame(&a->reg, key, ap, f->has_seq, f->seq, f->rssi_dbm, t, a->now_us);
    if (res == TRKD_FRAME_UNKNOWN || res == TRKD_FRAME_UNKNOWN_FULL) {
        /* Name one offending tag now and then: the usual cause is a tag missing from the
         * config, which the operator wants to hear about, but not 10 times a second. */
        uint64_t n = trkd_ratelimit_hit(&a->rl_unknown, a->now_us);
        if (n) {
            char tag[32];
            trkd_tagkey_format(key, tag, sizeof tag);
            trkd_log(TRKD_LOG_INFO,
                     "%s: frames of tags no entity wears are %s (%" PRIu64 " since the last "
                     "report, e.g. %s)%s",
                     s->cfg.name, res == TRKD_FRAME_UNKNOWN ? "ignored" : "dropped", n, tag,
                     res == TRKD_FRAME_UNKNOWN ? "; unknown_tags.track would track them"
                                               : ": unknown_tags.max reached");
        }
    } else if (res == TRKD_FRAME_POOL_FULL) {
        uint64_t n = trkd_ratelimit_hit(&a->rl_pool, a->now_us);
        if (n)
            trkd_log(TRKD_LOG_WARN,
                     "aggregator: the window pool (%" PRIu64 " sums) is full: %" PRIu64 " readings "
                     "dropped since the last report; raise aggregator.aps_per_tag",
                     (uint64_t)a->reg.pool.n_blocks * TRKD_AGG_BLOCK, n);
    }
}

static void prv_pcap(trkd_app_t *a, const trkd_source_t *s, const trka_frame_t *f)
{
    /* Every decoded frame, also those no entity wears or without an AP id. */
    trka_frame_t pf = *f;
    if (!pf.has_ap && s->cfg.has_ap) {
        pf.ap = s->cfg.ap;
        pf.has_ap = 1;
    }
    trkd_emit_frame(&a->emit, &s->parser, &pf, a->now_us);
}

/* The edge's report of a frame: its time mapped here, as the aggregator would have it. */
static int64_t prv_raw(trkd_app_t *a, trkd_source_t *s, const trka_frame_t *f, uint32_t ap)
{
    trkd_rawrep_t r = {.ap = ap,
                       .tag = f->tag,
                       .tag_mode = f->tag_mode,
                       .has_seq = f->has_seq,
                       .seq = f->seq,
                       .t_kind = f->t_kind,
                       .rss_dbm = f->rssi_dbm};

    if (f->t_kind == TRKA_T_NONE) {
        r.t_gw_us = a->now_us;
    } else {
        r.t_sniffer = f->t;
        r.t_gw_us = trkd_clocksync_map(&s->clock, f->t, a->now_us);
    }
    trkd_rawpub_add(&a->raw, trkd_publish_mqtt(a->emit.pub), &r, a->now_us);
    return r.t_gw_us;
}

void trkd_app_on_frame(void *user, const trka_frame_t *f)
{
    trkd_source_t *s = user;
    trkd_app_t *a = s->app;
    uint32_t ap;

    if (trkd_emit_pcap_on(&a->emit))
        prv_pcap(a, s, f);
    if (f->has_ap) {
        ap = f->ap;
    } else if (s->cfg.has_ap) {
        ap = s->cfg.ap;
    } else {
        s->no_ap++;
        return;
    }
    prv_frame(a, s, f, ap, a->raw.on ? prv_raw(a, s, f, ap) : PRV_T_UNSET);
}

void trkd_app_report(trkd_app_t *a, trkd_source_t *s, const trka_frame_t *f, int64_t t_us)
{
    if (trkd_emit_pcap_on(&a->emit))
        prv_pcap(a, s, f);
    prv_frame(a, s, f, f->ap, t_us);
}
