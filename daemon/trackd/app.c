/* The running daemon: see app.h. */
#include "app.h"

#include <errno.h>
#include <math.h>
#include <inttypes.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "budget.h"
#include "publish.h"
#include "emitweb.h"
#include "log.h"
#include "siteload.h"
#include "srcops.h"
#include "stats.h"
#include "errbuf.h"

int64_t trkd_wall_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

static void prv_on_meas(void *user, trkd_entity_t *e, int64_t t_us, const trk_meas_t *m)
{
    trkd_app_t *a = user;
    trkd_emit_meas(&a->emit, e, t_us, m);
    trkd_track_meas(&a->track, e, t_us, m);
}

static void prv_on_drop(void *user, trkd_entity_t *e)
{
    trkd_app_t *a = user;
    /* Smoothed tail first, then "not_home": the last state must be the away one. */
    trkd_track_drop(&a->track, e);
    trkd_emit_away(&a->emit, e->name);
}

static void prv_on_tag(void *user, const trkd_entity_t *e, unsigned slot, int state, int64_t now_us)
{
    trkd_app_t *a = user;
    char tag[32];
    static const char *const names[] = {"reporting", "silent", "never seen"};
    trkd_tagkey_format(e->keys[slot], tag, sizeof tag);
    trkd_log(state == 0 ? TRKD_LOG_INFO : TRKD_LOG_WARN, "%s: tag %s %s", e->name, tag,
             (unsigned)state < 3 ? names[state] : "?");
    trkd_emit_tag(&a->emit, e, slot, state, now_us);
}

/* Garbage is reported from the parser's counters after each read, at most once per
 * TRKD_GARBAGE_LOG_US per source, so a port that floods noise costs one line per period. */
static void prv_check_garbage(trkd_source_t *s)
{
    trka_counters_t c;
    uint64_t n;

    const char *detail = trka_parser_error_detail(&s->parser); /* csv: column and value */

    trka_parser_counters(&s->parser, &c);
    if (c.frames_bad == s->bad_logged && c.bytes_skipped == s->skipped_logged)
        return;
    n = trkd_ratelimit_hit(&s->rl_bad, s->app->now_us);
    if (!n)
        return;
    trkd_log(
        TRKD_LOG_WARN,
        "%s: bad data: %" PRIu64 " bad packets%s%s%s%s%s, %" PRIu64 " bytes skipped%s;"
        " reported at most every %d s",
        s->cfg.name, c.frames_bad - s->bad_logged, c.frames_bad > s->bad_logged ? " (last: " : "",
        c.frames_bad > s->bad_logged ? trk_status_str(s->parser.last_error) : "",
        c.frames_bad > s->bad_logged && detail[0] ? ": " : "", c.frames_bad > s->bad_logged ? detail : "",
        c.frames_bad > s->bad_logged ? ")" : "", c.bytes_skipped - s->skipped_logged,
        s->bad_logged || s->skipped_logged ? " since the last report" : "", TRKD_GARBAGE_LOG_US / 1000000);
    s->bad_logged = c.frames_bad;
    s->skipped_logged = c.bytes_skipped;
}

static trk_status_t prv_source_setup(trkd_app_t *a, trkd_source_t *s, const trkd_source_cfg_t *c)
{
    memset(s, 0, sizeof *s);
    s->cfg = *c;
    s->ops = trkd_source_ops(c->type);
    s->fd = -1;
    s->app = a;
    if (!s->ops) {
        trkd_log(TRKD_LOG_ERROR, "%s: a replay is not a source of its own", c->name);
        return TRK_E_CONFIG;
    }
    s->state = TRKD_ST_CLOSED;
    trkd_ratelimit_init(&s->rl_bad, TRKD_GARBAGE_LOG_US);
    if (s->ops->flags & TRKD_SRCF_REPORTS)
        return TRK_OK; /* decoded reports: no adapter, the parser stays unused */
    s->adapter = trka_adapter_find(c->adapter);
    if (!s->adapter) {
        trkd_log(TRKD_LOG_ERROR, "%s: unknown adapter \"%s\"", c->name, c->adapter);
        return TRK_E_CONFIG;
    }
    trka_parser_init(&s->parser, s->adapter, trkd_app_on_frame, s);
    if (c->channel > 0 && c->channel <= 26)
        trka_parser_set_channel(&s->parser, (uint8_t)c->channel);
    return TRK_OK;
}

/* AP names of a site JSON (aps[].name) for the sources whose logs may name APs (csv). A
 * compiled site file keeps no names: rows naming an AP are then bad, and say which name. */
static void prv_set_ap_names(trkd_app_t *a)
{
    const struct trkd_site_plan *sp = a->track.plan;
    if (!sp || sp->n_ap_names == 0)
        return;
    for (unsigned i = 0; i < a->n_sources; i++)
        (void)trka_parser_set_ap_names(&a->src[i].parser, sp->ap_names, sp->n_ap_names);
}

/* Bounded copy that truncates silently (header fields have their own, shorter limits). */
static void prv_scopy(char *dst, size_t cap, const char *src)
{
    size_t n = strlen(src);
    if (n >= cap)
        n = cap - 1;
    memcpy(dst, src, n);
    dst[n] = '\0';
}

static void prv_record_header(trkd_app_t *a)
{
    trkd_capture_header_t *h = calloc(1, sizeof *h);
    /* The wall time the recording was made, also during a replay: a->now_us follows the
     * replayed capture on a virtual clock (and is 0 before its first record). The replayed
     * capture's own creation time goes into the notes instead. */
    time_t now = (time_t)(trkd_wall_us() / 1000000);
    struct tm tm;

    if (!h)
        return;
    h->version = TRKD_CAPTURE_VERSION;
    gmtime_r(&now, &tm);
    strftime(h->created, sizeof h->created, "%Y-%m-%dT%H:%M:%SZ", &tm);
    if (a->cfg.command[0])
        prv_scopy(h->command, sizeof h->command, a->cfg.command);
    else
        snprintf(h->command, sizeof h->command, "trackd -c %.*s", (int)(sizeof h->command - 16), a->cfg.path);
    prv_scopy(h->site, sizeof h->site, a->cfg.site);
    if (a->replay)
        snprintf(h->notes, sizeof h->notes, "recorded by trackd, replaying %.400s (created %.64s)",
                 a->replay->path, a->replay->hdr.created[0] ? a->replay->hdr.created : "unknown");
    else
        snprintf(h->notes, sizeof h->notes, "recorded by trackd");
    for (unsigned i = 0; i < a->n_sources && h->n_sources < TRKD_CAPTURE_MAX_SOURCES; i++) {
        const trkd_source_t *s = &a->src[i];
        trkd_capture_source_t *cs;
        if (s->ops->flags & TRKD_SRCF_REPORTS)
            continue;
        cs = &h->sources[h->n_sources++];
        snprintf(cs->name, sizeof cs->name, "%s", s->cfg.name);
        snprintf(cs->adapter, sizeof cs->adapter, "%s", s->cfg.adapter);
        cs->has_ap = s->cfg.has_ap;
        cs->ap = s->cfg.ap;
        if (s->ops->flags & TRKD_SRCF_DEVICE)
            prv_scopy(cs->device, sizeof cs->device, s->cfg.device);
        cs->baud = s->cfg.baud;
        snprintf(cs->framing, sizeof cs->framing, "%s", s->cfg.framing);
    }
    if (trkd_capture_write_header(trkd_recfile_begin(a->record), h) != TRK_OK ||
        trkd_recfile_end(a->record) != TRK_OK)
        trkd_log(TRKD_LOG_ERROR, "record: cannot write the header");
    free(h);
}

static trk_status_t prv_open_replay(trkd_app_t *a, const trkd_source_cfg_t *rc)
{
    char err[TRKD_ERR_MAX];
    trk_status_t st;

    a->replay = calloc(1, sizeof *a->replay);
    a->rec = calloc(1, sizeof *a->rec);
    if (!a->replay || !a->rec)
        return TRK_E_NOMEM;
    st = trkd_capture_open(a->replay, rc->device, err, sizeof err);
    if (st != TRK_OK) {
        trkd_log(TRKD_LOG_ERROR, "%s", err);
        return st;
    }
    a->replay_base = a->n_sources;
    for (unsigned i = 0; i < a->replay->hdr.n_sources; i++) {
        const trkd_capture_source_t *cs = &a->replay->hdr.sources[i];
        trkd_source_cfg_t c;
        if (a->n_sources >= TRKD_APP_MAX_SOURCES)
            return TRK_E_RANGE;
        for (unsigned j = 0; j < a->n_sources; j++)
            if (strcmp(a->src[j].cfg.name, cs->name) == 0) {
                /* Names key the log and a recording's header: they must stay unique. */
                trkd_log(TRKD_LOG_ERROR,
                         "%s: capture source '%s' has the name of a configured source; rename one",
                         rc->device, cs->name);
                return TRK_E_CONFIG;
            }
        memset(&c, 0, sizeof c);
        c.type = TRKD_SRC_CAPTURED;
        snprintf(c.name, sizeof c.name, "%s", cs->name);
        snprintf(c.adapter, sizeof c.adapter, "%s", cs->adapter);
        snprintf(c.device, sizeof c.device, "%s", rc->device);
        snprintf(c.framing, sizeof c.framing, "%s", cs->framing);
        c.baud = cs->baud;
        c.ap = cs->ap;
        c.has_ap = cs->has_ap;
        c.channel = rc->channel;
        st = prv_source_setup(a, &a->src[a->n_sources], &c);
        if (st != TRK_OK)
            return st;
        a->src[a->n_sources].state = TRKD_ST_OPEN;
        a->src[a->n_sources].how = "capture";
        a->n_sources++;
    }
    a->virtual_clock = rc->speed <= 0;
    if (a->virtual_clock)
        trkd_log(TRKD_LOG_INFO, "replaying %s (%u sources) on a virtual clock, as fast as possible",
                 rc->device, a->replay->hdr.n_sources);
    else
        trkd_log(TRKD_LOG_INFO, "replaying %s (%u sources) at %g x real speed", rc->device,
                 a->replay->hdr.n_sources, rc->speed);
    return TRK_OK;
}

trk_status_t trkd_app_init(trkd_app_t *a, const trkd_config_t *cfg, int outputs)
{
    trkd_registry_cfg_t rc;
    char err[TRKD_ERR_MAX];
    trk_status_t st;

    memset(a, 0, sizeof *a);
    a->cfg = *cfg;
    a->replay_idx = -1;
    a->now_us = trkd_wall_us();
    trkd_ratelimit_init(&a->rl_unknown, 60000000);
    trkd_ratelimit_init(&a->rl_pool, 60000000);
    a->emit.out = cfg->out_stdout ? stdout : NULL;
    a->emit.out_buf = cfg->out_stdout_buf;
    a->emit.close_wait_ms = (int)cfg->out_exit_wait_ms;
    a->emit.stats_fn = trkd_stats_sock_fn;
    a->emit.stats_user = a;
    a->emit.measurements = cfg->out_measurements;
    a->emit.rt = cfg->out_rt;
    a->emit.smoothed = cfg->out_smoothed;
    for (unsigned i = 0; i < cfg->n_sources; i++) {
        const trkd_source_cfg_t *c = &cfg->sources[i];
        if (c->type == TRKD_SRC_REPLAY) {
            a->replay_idx = (int)i;
            st = prv_open_replay(a, c);
        } else {
            st = prv_source_setup(a, &a->src[a->n_sources++], c);
        }
        if (st != TRK_OK)
            return st;
    }
    if (a->virtual_clock)
        a->now_us = 0; /* the capture's first record sets the clock */
    memset(&rc, 0, sizeof rc);
    rc.window_us = (int64_t)llround(cfg->window_s * 1e6);
    rc.grace_us = (int64_t)llround(cfg->grace_s * 1e6);
    rc.timeout_us = (int64_t)llround(cfg->timeout_s * 1e6);
    rc.dedup_us = (int64_t)llround(cfg->dedup_s * 1e6);
    rc.combine = cfg->combine;
    rc.packet_gap_us = (int64_t)llround(cfg->packet_gap_s * 1e6);
    rc.track_unknown = cfg->track_unknown;
    rc.max_unknown = cfg->max_unknown;
    rc.n_entities = cfg->n_entities;
    rc.entities = cfg->entities;
    rc.pool_sums = trkd_budget_pool_sums(cfg);
    st = trkd_registry_init(&a->reg, &rc, prv_on_meas, prv_on_drop, a);
    if (st != TRK_OK) {
        trkd_log(TRKD_LOG_ERROR, "entity registry: %s", trk_status_str(st));
        return st;
    }
    trkd_registry_set_tag_fn(&a->reg, prv_on_tag);
    st = trkd_track_init(&a->track, cfg->site, &cfg->tracker, &a->emit, err, sizeof err);
    if (st != TRK_OK) {
        trkd_log(TRKD_LOG_ERROR, "%s", err);
        return st;
    }
    prv_set_ap_names(a);
    if (trkd_track_set_body(&a->track, (uint32_t)cfg->body_model, cfg->body_comp_db) != TRK_OK) {
        trkd_log(TRKD_LOG_ERROR, "body compensation: invalid settings");
        return TRK_E_CONFIG;
    }
    /* --check-config and the SIGHUP pre-check only validate: no learner, no memory for it. */
    st = trkd_track_calib_init(&a->track, &cfg->calib, outputs, err, sizeof err);
    if (st != TRK_OK) {
        trkd_log(TRKD_LOG_ERROR, "%s", err);
        return st;
    }
    st = trkd_track_learn_init(&a->track, &cfg->learn, outputs, err, sizeof err);
    if (st != TRK_OK) {
        trkd_log(TRKD_LOG_ERROR, "%s", err);
        return st;
    }
    if (!cfg->site[0])
        trkd_log(TRKD_LOG_INFO, "no site configured: aggregating only, no positions");
    {
        /* In --check-config (the unit's ExecStartPre) and at every start: settings whose
         * memory could exceed the ceiling are refused, not discovered by the OOM killer. */
        trkd_budget_t b;
        trkd_budget_compute(cfg, a->track.entity_size, a->track.body_size, &b);
        if (trkd_budget_check(cfg, &b, err, sizeof err) != 0) {
            trkd_log(TRKD_LOG_ERROR, "%s", err);
            return TRK_E_CONFIG;
        }
        trkd_log(TRKD_LOG_DEBUG, "memory bound %.1f MiB of memory_max %u MiB", (double)b.total / 1048576.0,
                 cfg->memory_max_mb);
    }
    a->emit.site = a->track.site;
    if (!outputs) /* --check-config: the live map's page must be there too */
        return trkd_emit_web_check(cfg, a->track.site);
    if (trkd_emit_open(&a->emit, cfg) != TRK_OK)
        return TRK_E_IO;
    st = trkd_rawpub_init(&a->raw, cfg);
    if (st != TRK_OK) {
        trkd_log(
            TRKD_LOG_ERROR, "output.mqtt.raw_reports: %s",
            st == TRK_E_NOMEM
                ? "out of memory"
                : "the gateway id or the topic is invalid (too long, or characters topics do not allow)");
        return st;
    }
    if (a->raw.on)
        trkd_log(TRKD_LOG_INFO, "raw reports of gateway %s to %s%s", a->raw.gateway, a->raw.topic,
                 a->raw.shards > 1 ? "/<shard>" : "");
    if (cfg->record[0]) {
        const trkd_pub_log_t log = {trkd_emit_publog, NULL};
        a->record = calloc(1, sizeof *a->record);
        if (!a->record || trkd_recfile_open(a->record, cfg->record, "record", 0, &log) != TRK_OK) {
            trkd_log(TRKD_LOG_ERROR, "record: %s: %s", cfg->record,
                     a->record ? strerror(errno) : "out of memory");
            free(a->record);
            a->record = NULL;
            return TRK_E_IO;
        }
    }
    return TRK_OK;
}

/* A failed write is logged by the sink (once, "record: write failed (...); output stopped")
 * and the file ends at the last whole record; drops and losses are counted there. */
static void prv_record_data(trkd_app_t *a, const trkd_source_t *s, const uint8_t *data, size_t len)
{
    FILE *f = trkd_recfile_begin(a->record);

    if (f && trkd_capture_write_data(f, a->now_us, s->cfg.name, data, len) == TRK_OK)
        (void)trkd_recfile_end(a->record);
}

void trkd_app_record_event(trkd_app_t *a, const trkd_source_t *s, const char *ev, const char *text)
{
    FILE *f = s->ops->flags & TRKD_SRCF_REPORTS ? NULL : trkd_recfile_begin(a->record);

    if (f && trkd_capture_write_event(f, a->now_us, s->cfg.name, ev, text) == TRK_OK)
        (void)trkd_recfile_end(a->record);
}

static trk_status_t prv_open_one(trkd_app_t *a, trkd_source_t *s, int quiet)
{
    char err[TRKD_ERR_MAX];
    trk_status_t st;

    err[0] = '\0';
    if (!s->ops->open)
        return TRK_OK; /* fed by the replay driver */
    st = s->ops->open(a, s, err, sizeof err);
    if (st == TRK_E_CONFIG) {
        /* Not a port at all (trkd_serial_not_port()): retrying cannot help. */
        trkd_log(TRKD_LOG_ERROR, "%s: %s; not opened", s->cfg.name, err);
        s->state = TRKD_ST_EOF;
        return st;
    }
    if (st != TRK_OK) {
        if (!quiet)
            trkd_log(TRKD_LOG_WARN, "%s: %s; retrying every %d s", s->cfg.name, err, TRKD_RETRY_US / 1000000);
        s->state = TRKD_ST_RETRY;
        s->retry_at_us = a->now_us + TRKD_RETRY_US;
        return st;
    }
    s->state = TRKD_ST_OPEN;
    if (s->ops->started)
        s->ops->started(s);
    if (s->cfg.usb_vid)
        trkd_log(TRKD_LOG_INFO, "%s: %s is %s, opened (%s, adapter %s)", s->cfg.name, s->cfg.device,
                 s->usb_dev, s->how, s->cfg.adapter);
    else
        trkd_log(TRKD_LOG_INFO, "%s: %s opened (%s%s%s)", s->cfg.name,
                 (s->ops->flags & TRKD_SRCF_DEVICE) ? s->cfg.device : s->ops->name, s->how,
                 s->cfg.adapter[0] ? ", adapter " : "", s->cfg.adapter);
    trkd_app_record_event(a, s, "open", s->how);
    return TRK_OK;
}

void trkd_app_open_sources(trkd_app_t *a)
{
    if (a->record)
        prv_record_header(a);
    for (unsigned i = 0; i < a->n_sources; i++)
        if (a->src[i].state == TRKD_ST_CLOSED)
            (void)prv_open_one(a, &a->src[i], 0);
}

void trkd_app_retry(trkd_app_t *a)
{
    for (unsigned i = 0; i < a->n_sources; i++) {
        trkd_source_t *s = &a->src[i];
        if (s->state == TRKD_ST_RETRY && (s->ops->flags & TRKD_SRCF_REOPEN) && a->now_us >= s->retry_at_us)
            (void)prv_open_one(a, s, 1); /* quiet: the loss was logged once */
    }
}

void trkd_app_bytes(trkd_app_t *a, trkd_source_t *s, const uint8_t *data, size_t len)
{
    s->bytes += len;
    prv_record_data(a, s, data, len);
    trkd_registry_advance(&a->reg, a->now_us);
    /* After the windows closed: no tracker is mid-update here, so a learned map may switch. */
    trkd_track_learn_tick(&a->track, a->now_us);
    (void)trka_parser_feed(&s->parser, data, len);
    prv_check_garbage(s);
}

void trkd_app_lost(trkd_app_t *a, trkd_source_t *s, const char *why, int eof)
{
    /* A text line cut by the unplug is complete as far as it goes; binary leftovers are
     * dropped. The next bytes after a replug start a new stream. */
    (void)trka_parser_finish(&s->parser);
    trkd_app_record_event(a, s, "close", why);
    s->ops->close(s);
    if (eof) {
        s->state = TRKD_ST_EOF;
        trkd_log(TRKD_LOG_INFO, "%s: end of input (%s)", s->cfg.name, why);
    } else {
        s->state = TRKD_ST_RETRY;
        s->retry_at_us = a->now_us + TRKD_RETRY_US;
        trkd_log(TRKD_LOG_WARN, "%s: lost (%s); retrying every %d s", s->cfg.name, why,
                 TRKD_RETRY_US / 1000000);
    }
}

void trkd_app_advance(trkd_app_t *a, int64_t now_us)
{
    if (now_us > a->now_us)
        a->now_us = now_us;
    trkd_registry_advance(&a->reg, a->now_us);
    /* After the windows closed: no tracker is mid-update here, so a learned map may switch. */
    trkd_track_learn_tick(&a->track, a->now_us);
    /* A recording should survive a crash or a power cut up to the last second or so. */
    trkd_recfile_tick(a->record, a->now_us);
    trkd_rawpub_tick(&a->raw, trkd_publish_mqtt(a->emit.pub), a->now_us, 0);
    trkd_emit_tick(&a->emit, a->now_us);
}

/* The end of a fast replay publishes every entity's pending smoothed positions at once, more
 * than a stdout buffer holds: let the reader take them entity by entity, as the replay
 * itself does (trkd_app_t::drain). */
static void prv_finish_step(void *user)
{
    trkd_app_t *a = user;
    if (a->drain)
        a->drain(a);
}

void trkd_app_finish(trkd_app_t *a)
{
    a->reg.on_finish_step = prv_finish_step;
    for (unsigned i = 0; i < a->n_sources; i++)
        if (a->src[i].state == TRKD_ST_OPEN)
            (void)trka_parser_finish(&a->src[i].parser);
    trkd_rawpub_tick(&a->raw, trkd_publish_mqtt(a->emit.pub), a->now_us, 1);
    trkd_registry_finish(&a->reg);
    trkd_track_learn_finish(&a->track);
    if (trkd_recfile_on(a->record))
        (void)trkd_sink_flush(&a->record->sink);
}

void trkd_app_stats(const trkd_app_t *a)
{
    const trkd_registry_stats_t *r = &a->reg.stats;
    for (unsigned i = 0; i < a->n_sources; i++) {
        const trkd_source_t *s = &a->src[i];
        trka_counters_t c;
        if (s->ops && s->ops->stats) {
            s->ops->stats(s);
            continue;
        }
        trka_parser_counters(&s->parser, &c);
        trkd_log(TRKD_LOG_INFO,
                 "%s: %" PRIu64 " bytes, %" PRIu64 " frames, %" PRIu64 " bad, %" PRIu64 " ignored, %" PRIu64
                 " bytes skipped, %" PRIu64 " without AP id",
                 s->cfg.name, s->bytes, c.frames_good, c.frames_bad, c.frames_ignored, c.bytes_skipped,
                 s->no_ap);
    }
    trkd_log(TRKD_LOG_INFO,
             "aggregator: %" PRIu64 " frames used, %" PRIu64 " duplicates, %" PRIu64 " late, %" PRIu64
             " unknown tags, %" PRIu64 " over the unknown-tag limit, %" PRIu64
             " merged receiver copies, %" PRIu64 " over the APs of a tag, %" PRIu64
             " window pool full; %" PRIu64 " windows; %" PRIu64 " positions",
             r->used, r->duplicate, r->late, r->unknown_tag, r->unknown_full, r->merged, r->ap_overflow,
             r->pool_full, r->windows, a->emit.positions);
    trkd_log(TRKD_LOG_INFO,
             "tracker: %" PRIu64 " updates, %" PRIu64 " implausible readings dropped, %" PRIu64
             " clipped pairs, %" PRIu64 " errors",
             a->track.updates, a->track.implausible, a->track.clipped, a->track.errors);
    if (a->raw.on)
        trkd_log(TRKD_LOG_INFO,
                 "raw reports: %" PRIu64 " reports in %" PRIu64 " messages to %s%s, %" PRIu64 " refused",
                 a->raw.reports, a->raw.messages, a->raw.topic, a->raw.shards > 1 ? "/<shard>" : "",
                 a->raw.refused);
    trkd_stats_log_outputs(a);
}

void trkd_app_free(trkd_app_t *a)
{
    for (unsigned i = 0; i < a->n_sources; i++) {
        trkd_source_t *s = &a->src[i];
        if (s->state == TRKD_ST_OPEN && s->ops)
            s->ops->close(s);
        if (s->ops && s->ops->destroy)
            s->ops->destroy(s);
    }
    trkd_rawpub_free(&a->raw);
    if (a->replay)
        trkd_capture_close(a->replay);
    free(a->replay);
    free(a->rec);
    a->replay = NULL;
    a->rec = NULL;
    if (a->record) {
        (void)trkd_recfile_close(a->record, a->emit.close_wait_ms); /* losses are logged there */
        free(a->record);
    }
    a->record = NULL;
    trkd_registry_free(&a->reg);
    trkd_track_free(&a->track);
    trkd_emit_close(&a->emit);
}
