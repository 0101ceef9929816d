/* Config file parser over the document tree of daemon/common (file:line: key messages). */
#include "config.h"

#include <ctype.h>
#include <limits.h>
#include <math.h>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <sys/sysmacros.h>
#include <sys/stat.h>

#include "doc.h"
#include "log.h"
#include "trk/body.h"
#include "trk/learn.h"
#include "trka/adapter.h"
#include "web.h"

static const char *const type_names[] = {"serial", "can", "stdin", "replay", "capture", "mqtt"};

const char *trkd_src_type_name(trkd_src_type_t t)
{
    return (unsigned)t < sizeof type_names / sizeof type_names[0] ? type_names[t] : "?";
}

void trkd_config_defaults(trkd_config_t *c)
{
    memset(c, 0, sizeof *c);
    c->window_s = 1.0;
    c->grace_s = 0.3;
    c->timeout_s = 30.0;
    c->dedup_s = 2.0;
    c->combine = TRKD_COMBINE_MEAN;
    c->packet_gap_s = 0.005;
    c->aps_per_tag = TRKD_POOL_APS_PER_TAG;
    c->max_unknown = 16;
    trk_tracker_cfg_default(&c->tracker);
    c->body_model = TRK_BODY_MODEL_NONE;
    c->body_comp_db = TRK_BODY_DEFAULT_COMP_DB;
    c->out_stdout = 1;
    c->out_stdout_buf = 1048576;
    c->memory_max_mb = 512;
    c->out_exit_wait_ms = 1000;
    c->out_rt = 1;
    c->out_smoothed = 1;
    c->log_level = TRKD_LOG_INFO;
    c->mqtt_port = 1883;
    snprintf(c->mqtt_prefix, sizeof c->mqtt_prefix, "trackd");
    c->mqtt_discovery = 1;
    /* Defaults of trkd_relearn_opts_default() (daemon/learn), but hourly. */
    c->learn.every_s = 3600.0;
    c->learn.min_meas = 300;
    c->learn.max_meas = 36000;
    c->learn.chunk_s = 120.0;
    c->learn.holdback_every = 5;
    c->learn.min_gain = 0.02;
    c->learn.calib = 1;
    c->learn.iterations = 10;
    /* docs/learning.md "A stricter guard": 18 simulated runs, failures >= 26.8 dB, good <= 21.5. */
    c->learn.max_offset_db = 24.0;
    c->learn.zone_m = TRK_LEARN_DEFAULT_ZONE_M;
    c->learn.resume = 1;
    c->calib.joint = 1;
    c->calib.warn_db = 10.0;
    c->calib.warn_windows = 10;
    c->calib.refine_every = 60;
    c->calib.strongest = 10;
    c->calib.save_every_s = 60.0;
    snprintf(c->web.addr, sizeof c->web.addr, "127.0.0.1");
    c->web.port = TRKD_WEB_DEFAULT_PORT;
    c->web.max_clients = TRKD_WEB_DEFAULT_CLIENTS;
    c->web.client_buf = TRKD_WEB_DEFAULT_BUF;
    c->calib.sensitivity_dbm = -1000.0;
    c->calib.node_fit_every_s = 60.0;
    c->calib.node_slope = 1;
}

void trkd_config_free(trkd_config_t *c)
{
    free(c->entities);
    c->entities = NULL;
    c->n_entities = 0;
}

/* Names appear in capture files, JSON and MQTT topics: keep them to a safe alphabet. */
static int prv_name_ok(const char *s, size_t max)
{
    size_t n = strlen(s);
    if (n == 0 || n >= max)
        return 0;
    for (; *s; s++)
        if (!isalnum((unsigned char)*s) && !strchr("_.:-", *s))
            return 0;
    return 1;
}

/* Relative paths in the file are relative to the file's directory. */
static void prv_path(const char *cfgpath, const char *p, char *out, size_t cap)
{
    const char *slash = strrchr(cfgpath, '/');
    if (p[0] == '/' || p[0] == '\0' || strcmp(p, "-") == 0 || !slash)
        snprintf(out, cap, "%s", p);
    else
        snprintf(out, cap, "%.*s/%s", (int)(slash - cfgpath), cfgpath, p);
}

static trk_status_t prv_str(trkd_ctx_t *cx, const trkd_node_t *map, const char *key, int req,
                            char *out, size_t cap)
{
    const char *s = NULL;
    trk_status_t st = trkd_get_string(cx, map, key, req, NULL, &s);
    if (st != TRK_OK)
        return st;
    if (!s)
        return TRK_OK;
    if (strlen(s) >= cap)
        return trkd_fail(cx, trkd_map_get(map, key), "longer than %zu characters", cap - 1);
    snprintf(out, cap, "%s", s);
    return TRK_OK;
}

/* A device path that exists and certainly is no tty: a regular file, a directory, or a
 * character device whose sysfs class is not "tty" (/dev/null is "mem"). Checked without
 * opening it: opening a real port would toggle its modem lines. Unknown (missing, ptys
 * without a sysfs entry): accepted here, decided when it is opened. */
static int prv_not_a_port(const char *dev)
{
    char link[64], target[256];
    struct stat sb;
    ssize_t n;

    if (stat(dev, &sb) != 0)
        return 0;
    if (S_ISREG(sb.st_mode) || S_ISDIR(sb.st_mode))
        return 1;
    if (!S_ISCHR(sb.st_mode))
        return 0;
    snprintf(link, sizeof link, "/sys/dev/char/%u:%u/subsystem", major(sb.st_rdev), minor(sb.st_rdev));
    n = readlink(link, target, sizeof target - 1);
    if (n <= 0)
        return 0;
    target[n] = '\0';
    return strcmp(strrchr(target, '/') ? strrchr(target, '/') + 1 : target, "tty") != 0;
}

static trk_status_t prv_source(trkd_ctx_t *cx, trkd_config_t *c, const trkd_node_t *n, unsigned idx)
{
    static const char *const keys[] = {"name", "type", "device", "usb", "interface", "path", "adapter", "ap",
                                       "baud", "framing", "channel", "speed", NULL};
    trkd_source_cfg_t *s = &c->sources[idx];
    char type[16] = "serial";
    int64_t v;
    trk_status_t st;
    const trkd_node_t *an;

    memset(s, 0, sizeof *s);
    s->line = n->line;
    if ((st = trkd_expect(cx, n, TRKD_MAP)) != TRK_OK)
        return st;
    if ((an = trkd_map_get(n, "type")) && an->kind == TRKD_SCALAR && strcmp(an->text, "mqtt") == 0)
        return trkd_config_mqtt_source(cx, c, n, idx); /* config_mqttsrc.c */
    if ((st = trkd_check_keys(cx, n, keys)) != TRK_OK)
        return st;
    if ((st = prv_str(cx, n, "type", 0, type, sizeof type)) != TRK_OK)
        return st;
    for (v = 0; v < 4 && strcmp(type, type_names[v]) != 0; v++) {
    }
    if (v == 4)
        return trkd_fail(cx, trkd_map_get(n, "type"), "unknown source type '%s' (serial, can, stdin, replay, mqtt)", type);
    s->type = (trkd_src_type_t)v;
    if ((st = prv_str(cx, n, "name", 1, s->name, sizeof s->name)) != TRK_OK)
        return st;
    if (!prv_name_ok(s->name, sizeof s->name))
        return trkd_fail(cx, trkd_map_get(n, "name"), "'%s' is not a valid name (1..31 of A-Z a-z 0-9 _ . : -)", s->name);
    for (unsigned i = 0; i < idx; i++)
        if (strcmp(c->sources[i].name, s->name) == 0)
            return trkd_fail(cx, trkd_map_get(n, "name"), "source name '%s' is used twice", s->name);
    switch (s->type) {
    case TRKD_SRC_SERIAL: {
        char usb[96] = "";
        const trkd_node_t *un = trkd_map_get(n, "usb");
        if ((st = prv_str(cx, n, "usb", 0, usb, sizeof usb)) != TRK_OK)
            return st;
        if (usb[0]) {
            unsigned vid, pid;
            int used = 0;
            if (sscanf(usb, "%4x:%4x%n", &vid, &pid, &used) != 2 || (usb[used] != '\0' && usb[used] != ':') ||
                vid == 0 || strlen(usb + used) > sizeof s->usb_serial)
                return trkd_fail(cx, un, "expected VID:PID or VID:PID:SERIAL in hex, like 1915:154b, got '%s'", usb);
            s->usb_vid = (int)vid;
            s->usb_pid = (int)pid;
            if (usb[used] == ':')
                snprintf(s->usb_serial, sizeof s->usb_serial, "%s", usb + used + 1);
            if (trkd_map_get(n, "device"))
                return trkd_fail(cx, un, "give either device or usb, not both");
            snprintf(s->device, sizeof s->device, "usb:%s", usb);
            st = TRK_OK;
        } else {
            st = prv_str(cx, n, "device", 1, s->device, sizeof s->device);
            if (st == TRK_OK && prv_not_a_port(s->device))
                return trkd_fail(cx, trkd_map_get(n, "device"), "%s is not a serial port (a regular file, a "
                                 "directory or a device that is no terminal); replay captures with type: replay",
                                 s->device);
        }
        break;
    }
    case TRKD_SRC_CAN:
        st = prv_str(cx, n, "interface", 1, s->device, sizeof s->device);
        snprintf(s->adapter, sizeof s->adapter, "candump");
        break;
    case TRKD_SRC_REPLAY: {
        char p[TRKD_PATH_MAX];
        st = prv_str(cx, n, "path", 1, p, sizeof p);
        if (st == TRK_OK)
            prv_path(c->path, p, s->device, sizeof s->device);
        break;
    }
    default:
        break;
    }
    if (st != TRK_OK)
        return st;
    if (s->type == TRKD_SRC_SERIAL || s->type == TRKD_SRC_STDIN) {
        if ((st = prv_str(cx, n, "adapter", 1, s->adapter, sizeof s->adapter)) != TRK_OK)
            return st;
        if (!trka_adapter_find(s->adapter)) {
            char list[256] = "";
            for (size_t i = 0; i < trka_adapter_count(); i++) {
                strncat(list, i ? ", " : "", sizeof list - strlen(list) - 1);
                strncat(list, trka_adapter_name(trka_adapter_at(i)), sizeof list - strlen(list) - 1);
            }
            return trkd_fail(cx, trkd_map_get(n, "adapter"), "unknown adapter '%s' (known: %s)", s->adapter, list);
        }
    }
    an = trkd_map_get(n, "ap");
    if (an && !trkd_is_null(an)) {
        if ((st = trkd_node_int(cx, an, 0, UINT32_MAX, &v)) != TRK_OK)
            return st;
        s->ap = (uint32_t)v;
        s->has_ap = 1;
    }
    /* Sniffer protocols report what they heard, not who they are: without ap: every frame
     * of the port would be dropped. The node protocol, CAN reports and CSV rows name it. */
    if (!s->has_ap && (s->type == TRKD_SRC_SERIAL || s->type == TRKD_SRC_STDIN) &&
        trka_adapter_find(s->adapter) && !trka_adapter_names_ap(trka_adapter_find(s->adapter)))
        return trkd_fail(cx, n, "adapter '%s' does not say which AP heard a packet: give this port's AP id (ap:)", s->adapter);
    if ((st = trkd_get_int(cx, n, "baud", 0, 50, 12000000, 0, &v)) != TRK_OK)
        return st;
    s->baud = (uint32_t)v;
    if ((st = prv_str(cx, n, "framing", 0, s->framing, sizeof s->framing)) != TRK_OK)
        return st;
    if (s->framing[0] && (strlen(s->framing) != 3 || s->framing[0] < '5' || s->framing[0] > '8' ||
                          !strchr("NEO", s->framing[1]) || (s->framing[2] != '1' && s->framing[2] != '2')))
        return trkd_fail(cx, trkd_map_get(n, "framing"), "expected data bits, parity, stop bits like 8N1, got '%s'", s->framing);
    if ((st = trkd_get_int(cx, n, "channel", 0, 0, 26, 0, &v)) != TRK_OK)
        return st;
    s->channel = (int)v;
    if (s->type == TRKD_SRC_REPLAY) {
        const trkd_node_t *sp = trkd_map_get(n, "speed");
        s->speed = 0;
        if (sp && !trkd_is_null(sp)) {
            if (sp->kind == TRKD_SCALAR && strcmp(sp->text, "fast") == 0)
                s->speed = 0;
            else if (sp->kind == TRKD_SCALAR && strcmp(sp->text, "real") == 0)
                s->speed = 1;
            else if ((st = trkd_node_double(cx, sp, &s->speed)) != TRK_OK)
                return st;
            else if (s->speed <= 0)
                return trkd_fail(cx, sp, "expected fast, real or a factor > 0");
        }
    }
    return TRK_OK;
}

static trk_status_t prv_entities(trkd_ctx_t *cx, trkd_config_t *c, const trkd_node_t *seq)
{
    static const char *const ekeys[] = {"id", "tags", NULL};
    static const char *const tkeys[] = {"id", "body", "offset", NULL};
    trk_status_t st;

    if ((st = trkd_expect(cx, seq, TRKD_SEQ)) != TRK_OK)
        return st;
    if (seq->n > TRKD_MAX_ENTITIES)
        return trkd_fail(cx, seq, "at most %d entities", TRKD_MAX_ENTITIES);
    c->entities = calloc(seq->n ? seq->n : 1, sizeof *c->entities);
    if (!c->entities)
        return trkd_fail(cx, seq, "out of memory");
    for (size_t i = 0; i < seq->n; i++) {
        const trkd_node_t *en = seq->items[i], *tags;
        trkd_entity_cfg_t *e = &c->entities[i];
        if ((st = trkd_expect(cx, en, TRKD_MAP)) != TRK_OK || (st = trkd_check_keys(cx, en, ekeys)) != TRK_OK ||
            (st = prv_str(cx, en, "id", 1, e->name, sizeof e->name)) != TRK_OK ||
            (st = trkd_get_node(cx, en, "tags", TRKD_SEQ, 1, &tags)) != TRK_OK)
            return st;
        c->n_entities = (unsigned)i + 1;
        if (!prv_name_ok(e->name, sizeof e->name))
            return trkd_fail(cx, trkd_map_get(en, "id"), "'%s' is not a valid entity id (A-Z a-z 0-9 _ . : -)", e->name);
        for (size_t j = 0; j < i; j++)
            if (strcmp(c->entities[j].name, e->name) == 0)
                return trkd_fail(cx, trkd_map_get(en, "id"), "entity id '%s' is used twice", e->name);
        if (tags->n == 0 || tags->n > TRK_MAX_TAGS)
            return trkd_fail(cx, tags, "an entity wears 1..%d tags", TRK_MAX_TAGS);
        e->n_tags = (unsigned)tags->n;
        for (size_t t = 0; t < tags->n; t++) {
            const trkd_node_t *tn = tags->items[t], *idn;
            const char *id = NULL;
            if (tn->kind == TRKD_SCALAR) {
                idn = tn; /* shorthand: "- 0x11f4" */
            } else {
                if ((st = trkd_expect(cx, tn, TRKD_MAP)) != TRK_OK || (st = trkd_check_keys(cx, tn, tkeys)) != TRK_OK ||
                    (st = prv_str(cx, tn, "body", 0, e->tags[t].body, sizeof e->tags[t].body)) != TRK_OK ||
                    (st = trkd_get_node(cx, tn, "id", TRKD_SCALAR, 1, &idn)) != TRK_OK)
                    return st;
                if (e->tags[t].body[0]) {
                    trk_body_mount_t mt;
                    if (trk_body_mount_parse(e->tags[t].body, &mt) != TRK_OK)
                        return trkd_fail(cx, trkd_map_get(tn, "body"), "unknown body position '%s' (chest, back, "
                                         "right_wrist, left_wrist, hand, custom)", e->tags[t].body);
                }
                {
                    double off = 0;
                    if ((st = trkd_get_double(cx, tn, "offset", 0, 0.0, &off)) != TRK_OK)
                        return st;
                    if (off < -50 || off > 50)
                        return trkd_fail(cx, trkd_map_get(tn, "offset"), "expected a value in [-50, 50] dB, got %g", off);
                    e->tags[t].offset_db = (float)off;
                }
            }
            id = idn->text;
            if (trkd_tagkey_parse(id, &e->tags[t].key) != TRK_OK)
                return trkd_fail(cx, idn, "'%s' is not a tag address (0x1234 short, 16 hex digits / 8 octets aa:bb:.. extended, 12 hex digits / 6 octets aa:bb:cc:dd:ee:ff BLE)", id);
            for (size_t j = 0; j <= i; j++)
                for (size_t u = 0; u < (j == i ? t : c->entities[j].n_tags); u++)
                    if (c->entities[j].tags[u].key.tag == e->tags[t].key.tag &&
                        c->entities[j].tags[u].key.mode == e->tags[t].key.mode)
                        return trkd_fail(cx, idn, "tag %s is already worn by '%s'", id, c->entities[j].name);
        }
    }
    return TRK_OK;
}

static trk_status_t prv_tracker(trkd_ctx_t *cx, trkd_config_t *c, const trkd_node_t *n)
{
    static const char *const keys[] = {"max_paths", "lag", "strongest", "start_levels", "start_spacing",
                                       "restart_gap", "gate_mse", "missing_rss", "rss_sigma", "rss_clip",
                                       "rss_norm", "rss_min", "rss_max", "rss_floor", "rss_span", "nearest", "rss_sigma_auto", "motion_persistence", "motion_sigma", "soft_rt",
                                       "soft_smoothed", "body_model", "body_comp", NULL};
    trk_tracker_cfg_t *t = &c->tracker;
    int64_t v;
    double d;
    trk_status_t st;

    if ((st = trkd_expect(cx, n, TRKD_MAP)) != TRK_OK || (st = trkd_check_keys(cx, n, keys)) != TRK_OK)
        return st;
#define INT_KEY(k, lo, hi, field)                                                   \
    if ((st = trkd_get_int(cx, n, k, 0, lo, hi, t->field, &v)) != TRK_OK)          \
        return st;                                                                  \
    t->field = (uint32_t)v;
#define DBL_KEY(k, lo, hi, field)                                                   \
    if ((st = trkd_get_double(cx, n, k, 0, t->field, &d)) != TRK_OK)               \
        return st;                                                                  \
    if (d < (lo) || d > (hi))                                                       \
        return trkd_fail(cx, trkd_map_get(n, k), "expected a value in [%g, %g], got %g", (double)(lo), (double)(hi), d); \
    t->field = (float)d;
    INT_KEY("max_paths", 1, TRK_TRACKER_MAX_PATHS, max_paths)
    INT_KEY("lag", 0, TRK_TRACKER_MAX_LAG, lag)
    INT_KEY("strongest", 0, TRK_MAX_MEAS_APS, n_strongest)
    INT_KEY("nearest", 0, TRK_MAX_MEAS_APS, n_nearest)
    INT_KEY("start_levels", 0, TRK_TRACKER_MAX_START_LEVELS, start_levels)
    DBL_KEY("start_spacing", 0.01, 100.0, start_spacing_m)
    DBL_KEY("restart_gap", 0.0, 86400.0, restart_gap_s)
    DBL_KEY("gate_mse", 0.0, 1e6, gate_mse_db2)
    DBL_KEY("missing_rss", -200.0, 0.0, missing_rss_dbm)
    DBL_KEY("rss_sigma", 0.1, 100.0, rss_sigma_db)
    DBL_KEY("rss_clip", 0.0, 100.0, rss_clip_sigma)
    DBL_KEY("rss_min", -200.0, 100.0, rss_min_dbm)
    DBL_KEY("rss_max", -200.0, 100.0, rss_max_dbm)
    DBL_KEY("motion_sigma", 0.0, 100.0, motion_sigma_m)
    DBL_KEY("rss_floor", -1000.0, 0.0, rss_floor_dbm)
    DBL_KEY("rss_span", 0.0, 200.0, rss_span_db)
    DBL_KEY("motion_persistence", 0.0, 1.0, motion_persistence)
#undef INT_KEY
#undef DBL_KEY
    if (t->rss_min_dbm >= t->rss_max_dbm)
        return trkd_fail(cx, trkd_map_get(n, "rss_min") ? trkd_map_get(n, "rss_min") : trkd_map_get(n, "rss_max"),
                         "expected rss_min < rss_max, got %g >= %g", (double)t->rss_min_dbm,
                         (double)t->rss_max_dbm);
    {
        static const char *const norms[] = {"mean", "sqrt", "sum"}; /* TRK_RSS_NORM_* order */
        const trkd_node_t *rn = trkd_map_get(n, "rss_norm");
        int b;
        if (rn && !trkd_is_null(rn)) {
            int found = -1;
            for (int i = 0; i < 3; i++)
                if (rn->kind == TRKD_SCALAR && strcmp(rn->text, norms[i]) == 0)
                    found = i;
            if (found < 0)
                return trkd_fail(cx, rn, "expected mean, sqrt or sum");
            t->rss_norm = (uint32_t)found;
        }
        b = t->rss_sigma_auto != 0;
        if ((st = trkd_get_bool(cx, n, "rss_sigma_auto", 0, b, &b)) != TRK_OK)
            return st;
        t->rss_sigma_auto = (uint32_t)b;
        b = t->soft_rt != 0;
        if ((st = trkd_get_bool(cx, n, "soft_rt", 0, b, &b)) != TRK_OK)
            return st;
        t->soft_rt = (uint32_t)b;
        b = t->soft_smoothed != 0;
        if ((st = trkd_get_bool(cx, n, "soft_smoothed", 0, b, &b)) != TRK_OK)
            return st;
        t->soft_smoothed = (uint32_t)b;
    }
    {
        static const char *const models[] = {"none", "ou", "table"};
        const trkd_node_t *bm = trkd_map_get(n, "body_model");
        if (bm && !trkd_is_null(bm)) {
            int found = -1;
            for (int i = 0; i < 3; i++)
                if (bm->kind == TRKD_SCALAR && strcmp(bm->text, models[i]) == 0)
                    found = i;
            if (found < 0)
                return trkd_fail(cx, bm, "expected none, ou or table");
            c->body_model = found; /* the order of trk_body_model_t */
        }
        if ((st = trkd_get_double(cx, n, "body_comp", 0, c->body_comp_db, &d)) != TRK_OK)
            return st;
        if (d < 0 || d > 60)
            return trkd_fail(cx, trkd_map_get(n, "body_comp"), "expected a value in [0, 60] dB, got %g", d);
        c->body_comp_db = (float)d;
    }
    return TRK_OK;
}

static trk_status_t prv_range(trkd_ctx_t *cx, const trkd_node_t *map, const char *key, double lo,
                              double hi, double *v)
{
    trk_status_t st = trkd_get_double(cx, map, key, 0, *v, v);
    if (st == TRK_OK && (*v < lo || *v > hi))
        return trkd_fail(cx, trkd_map_get(map, key), "expected a value in [%g, %g], got %g", lo, hi, *v);
    return st;
}

/* Seconds in the file, milliseconds for the publisher. */
static trk_status_t prv_ms(trkd_ctx_t *cx, const trkd_node_t *map, const char *key, double lo, double hi,
                           unsigned *ms)
{
    double v = *ms / 1000.0;
    trk_status_t st = prv_range(cx, map, key, lo, hi, &v);
    if (st == TRK_OK)
        *ms = (unsigned)llround(v * 1000.0);
    return st;
}

static trk_status_t prv_socket(trkd_ctx_t *cx, trkd_config_t *c, const trkd_node_t *s)
{
    static const char *const skeys[] = {"path", "tcp_port", "tcp_addr", "max_clients", "client_buf", NULL};
    struct in_addr ia;
    int64_t v;
    trk_status_t st;

    if ((st = trkd_expect(cx, s, TRKD_MAP)) != TRK_OK || (st = trkd_check_keys(cx, s, skeys)) != TRK_OK ||
        (st = prv_str(cx, s, "path", 0, c->sock_path, sizeof c->sock_path)) != TRK_OK ||
        (st = trkd_get_int(cx, s, "tcp_port", 0, 0, 65535, 0, &v)) != TRK_OK)
        return st;
    c->sock_tcp_port = (int)v;
    if ((st = prv_str(cx, s, "tcp_addr", 0, c->sock_tcp_addr, sizeof c->sock_tcp_addr)) != TRK_OK)
        return st;
    /* The publisher binds an IPv4 literal; a host name would fail only at start. */
    if (c->sock_tcp_addr[0] && inet_pton(AF_INET, c->sock_tcp_addr, &ia) != 1)
        return trkd_fail(cx, trkd_map_get(s, "tcp_addr"), "expected an IPv4 address like 127.0.0.1, got '%s'",
                         c->sock_tcp_addr);
    if (c->sock_tcp_addr[0] && c->sock_tcp_port == 0)
        return trkd_fail(cx, trkd_map_get(s, "tcp_addr"), "tcp_addr needs tcp_port");
    /* trackd's poll set reserves room for this many clients (loop.c). */
    if ((st = trkd_get_int(cx, s, "max_clients", 0, 1, TRKD_SOCK_MAX_CLIENTS, 0, &v)) != TRK_OK)
        return st;
    c->sock_max_clients = (unsigned)v;
    if ((st = trkd_get_int(cx, s, "client_buf", 0, 4096, 16777216, 0, &v)) != TRK_OK)
        return st;
    c->sock_client_buf = (unsigned)v;
    return TRK_OK;
}

/* Characters the publisher accepts in a node id (discovery topics, unique ids). */
static int prv_node_id_ok(const char *s)
{
    for (; *s; s++)
        if (!isalnum((unsigned char)*s) && *s != '_' && *s != '-')
            return 0;
    return 1;
}

static trk_status_t prv_mqtt(trkd_ctx_t *cx, trkd_config_t *c, const trkd_node_t *m)
{
    static const char *const mkeys[] = {"host", "port", "prefix", "username", "password", "cafile", "capath",
                                        "certfile", "keyfile", "discovery", "node_id", "client_id", "qos",
                                        "keepalive", "queue_max", "backoff_min", "backoff_max", "persistent",
                                        "raw_reports", NULL};
    int64_t v;
    trk_status_t st;

    if ((st = trkd_expect(cx, m, TRKD_MAP)) != TRK_OK || (st = trkd_check_keys(cx, m, mkeys)) != TRK_OK ||
        (st = prv_str(cx, m, "host", 1, c->mqtt_host, sizeof c->mqtt_host)) != TRK_OK ||
        (st = trkd_get_int(cx, m, "port", 0, 1, 65535, c->mqtt_port, &v)) != TRK_OK)
        return st;
    c->mqtt_port = (int)v;
    if ((st = prv_str(cx, m, "prefix", 0, c->mqtt_prefix, sizeof c->mqtt_prefix)) != TRK_OK ||
        (st = prv_str(cx, m, "username", 0, c->mqtt_user, sizeof c->mqtt_user)) != TRK_OK ||
        (st = prv_str(cx, m, "password", 0, c->mqtt_password, sizeof c->mqtt_password)) != TRK_OK ||
        (st = prv_str(cx, m, "cafile", 0, c->mqtt_cafile, sizeof c->mqtt_cafile)) != TRK_OK ||
        (st = prv_str(cx, m, "capath", 0, c->mqtt_capath, sizeof c->mqtt_capath)) != TRK_OK ||
        (st = trkd_get_bool(cx, m, "discovery", 0, c->mqtt_discovery, &c->mqtt_discovery)) != TRK_OK ||
        (st = prv_str(cx, m, "node_id", 0, c->mqtt_node_id, sizeof c->mqtt_node_id)) != TRK_OK ||
        (st = prv_str(cx, m, "client_id", 0, c->mqtt_client_id, sizeof c->mqtt_client_id)) != TRK_OK)
        return st;
    if ((st = prv_str(cx, m, "certfile", 0, c->mqtt_certfile, sizeof c->mqtt_certfile)) != TRK_OK ||
        (st = prv_str(cx, m, "keyfile", 0, c->mqtt_keyfile, sizeof c->mqtt_keyfile)) != TRK_OK)
        return st;
    if (!c->mqtt_certfile[0] != !c->mqtt_keyfile[0])
        return trkd_fail(cx, trkd_map_get(m, c->mqtt_certfile[0] ? "certfile" : "keyfile"),
                         "a TLS client certificate needs both certfile and keyfile");
    if (c->mqtt_certfile[0] && !c->mqtt_cafile[0] && !c->mqtt_capath[0])
        return trkd_fail(cx, trkd_map_get(m, "certfile"), "a client certificate needs TLS: give cafile or capath");
    if (c->mqtt_password[0] && !c->mqtt_user[0])
        return trkd_fail(cx, trkd_map_get(m, "password"), "a password needs a username");
    if (c->mqtt_node_id[0] && !prv_node_id_ok(c->mqtt_node_id))
        return trkd_fail(cx, trkd_map_get(m, "node_id"), "'%s' is not a valid node id (A-Z a-z 0-9 _ -)",
                         c->mqtt_node_id);
    if ((st = trkd_get_int(cx, m, "qos", 0, 0, 1, c->mqtt_qos, &v)) != TRK_OK)
        return st;
    c->mqtt_qos = (int)v;
    if ((st = trkd_get_int(cx, m, "keepalive", 0, 5, 65535, 15, &v)) != TRK_OK ||
        (st = trkd_get_bool(cx, m, "persistent", 0, 0, &c->mqtt_persistent)) != TRK_OK)
        return st;
    c->mqtt_keepalive_s = (int)v;
    if ((st = trkd_get_int(cx, m, "queue_max", 0, 1, 1000000, 256, &v)) != TRK_OK)
        return st;
    c->mqtt_queue_max = (unsigned)v;
    c->mqtt_backoff_min_ms = 1000;
    c->mqtt_backoff_max_ms = 15000;
    if ((st = prv_ms(cx, m, "backoff_min", 0.1, 3600.0, &c->mqtt_backoff_min_ms)) != TRK_OK ||
        (st = prv_ms(cx, m, "backoff_max", 0.1, 3600.0, &c->mqtt_backoff_max_ms)) != TRK_OK)
        return st;
    if (c->mqtt_backoff_max_ms < c->mqtt_backoff_min_ms)
        return trkd_fail(cx, trkd_map_get(m, trkd_map_get(m, "backoff_max") ? "backoff_max" : "backoff_min"),
                         "backoff_max (%g s) is shorter than backoff_min (%g s)", c->mqtt_backoff_max_ms / 1000.0,
                         c->mqtt_backoff_min_ms / 1000.0);
    return trkd_config_raw_reports(cx, c, trkd_map_get(m, "raw_reports")); /* config_mqttsrc.c */
}

static trk_status_t prv_output(trkd_ctx_t *cx, trkd_config_t *c, const trkd_node_t *n)
{
    static const char *const keys[] = {"stdout", "measurements", "kinds", "socket", "mqtt", "pcap",
                                       "stdout_buffer", "exit_wait", NULL};
    const trkd_node_t *k, *s, *m;
    char p[TRKD_PATH_MAX];
    int64_t v;
    trk_status_t st;

    if ((st = trkd_expect(cx, n, TRKD_MAP)) != TRK_OK || (st = trkd_check_keys(cx, n, keys)) != TRK_OK ||
        (st = trkd_get_bool(cx, n, "stdout", 0, c->out_stdout, &c->out_stdout)) != TRK_OK ||
        (st = trkd_get_bool(cx, n, "measurements", 0, c->out_measurements, &c->out_measurements)) != TRK_OK ||
        (st = trkd_get_int(cx, n, "stdout_buffer", 0, 65536, 1073741824, c->out_stdout_buf, &v)) != TRK_OK)
        return st;
    c->out_stdout_buf = (unsigned)v;
    if ((st = prv_ms(cx, n, "exit_wait", 0.0, 30.0, &c->out_exit_wait_ms)) != TRK_OK)
        return st;
    k = trkd_map_get(n, "kinds");
    if (k && !trkd_is_null(k)) {
        if ((st = trkd_expect(cx, k, TRKD_SEQ)) != TRK_OK)
            return st;
        c->out_rt = c->out_smoothed = 0;
        for (size_t i = 0; i < k->n; i++) {
            const trkd_node_t *it = k->items[i];
            if (it->kind == TRKD_SCALAR && strcmp(it->text, "rt") == 0)
                c->out_rt = 1;
            else if (it->kind == TRKD_SCALAR && strcmp(it->text, "smoothed") == 0)
                c->out_smoothed = 1;
            else
                return trkd_fail(cx, it, "expected rt or smoothed");
        }
    }
    p[0] = '\0';
    if ((st = prv_str(cx, n, "pcap", 0, p, sizeof p)) != TRK_OK)
        return st;
    prv_path(c->path, p, c->pcap, sizeof c->pcap);
    s = trkd_map_get(n, "socket");
    if (s && !trkd_is_null(s) && (st = prv_socket(cx, c, s)) != TRK_OK)
        return st;
    m = trkd_map_get(n, "mqtt");
    if (m && !trkd_is_null(m) && (st = prv_mqtt(cx, c, m)) != TRK_OK)
        return st;
    return TRK_OK;
}

/* Picks one of @p names (NULL-terminated) for @p key; leaves *out alone when absent. */
static trk_status_t prv_choice(trkd_ctx_t *cx, const trkd_node_t *map, const char *key,
                               const char *const *names, const char *what, int *out)
{
    const trkd_node_t *n = trkd_map_get(map, key);
    if (!n || trkd_is_null(n))
        return TRK_OK;
    for (int i = 0; names[i]; i++)
        if (n->kind == TRKD_SCALAR && strcmp(n->text, names[i]) == 0) {
            *out = i;
            return TRK_OK;
        }
    return trkd_fail(cx, n, "expected %s", what);
}

static trk_status_t prv_learning(trkd_ctx_t *cx, trkd_config_t *c, const trkd_node_t *n)
{
    static const char *const keys[] = {"enable", "output", "every", "mode", "min_measurements",
                                       "max_measurements", "chunk", "holdback_every", "min_gain",
                                       "calibration", "iterations", "max_mean_offset", "max_offset",
                                       "zone", "resume", NULL};
    static const char *const modes[] = {"thread", "blocking", NULL};
    static const char *const calibs[] = {"none", "shift", "linear", NULL};
    trkd_learn_cfg_t *l = &c->learn;
    char buf[TRKD_PATH_MAX];
    int64_t v;
    trk_status_t st;

    if ((st = trkd_expect(cx, n, TRKD_MAP)) != TRK_OK || (st = trkd_check_keys(cx, n, keys)) != TRK_OK)
        return st;
    l->line = n->line;
    buf[0] = '\0';
    if ((st = trkd_get_bool(cx, n, "enable", 0, l->enable, &l->enable)) != TRK_OK ||
        (st = trkd_get_bool(cx, n, "resume", 0, l->resume, &l->resume)) != TRK_OK ||
        (st = prv_str(cx, n, "output", 0, buf, sizeof buf)) != TRK_OK ||
        (st = prv_range(cx, n, "every", 1.0, 7.0 * 86400.0, &l->every_s)) != TRK_OK ||
        (st = prv_choice(cx, n, "mode", modes, "thread or blocking", &l->blocking)) != TRK_OK ||
        (st = prv_range(cx, n, "chunk", 1.0, 86400.0, &l->chunk_s)) != TRK_OK ||
        (st = prv_range(cx, n, "min_gain", 0.0, 0.99, &l->min_gain)) != TRK_OK ||
        (st = prv_range(cx, n, "max_mean_offset", 0.0, 60.0, &l->max_mean_offset_db)) != TRK_OK ||
        (st = prv_range(cx, n, "max_offset", 0.0, 60.0, &l->max_offset_db)) != TRK_OK ||
        (st = prv_range(cx, n, "zone", 0.0, 1000.0, &l->zone_m)) != TRK_OK ||
        (st = prv_choice(cx, n, "calibration", calibs, "none, shift or linear", &l->calib)) != TRK_OK)
        return st;
    prv_path(c->path, buf, l->output, sizeof l->output);
    if ((st = trkd_get_int(cx, n, "max_measurements", 0, 10, 10000000, l->max_meas, &v)) != TRK_OK)
        return st;
    l->max_meas = (unsigned)v;
    if ((st = trkd_get_int(cx, n, "min_measurements", 0, 1, 10000000, l->min_meas, &v)) != TRK_OK)
        return st;
    l->min_meas = (unsigned)v;
    if ((st = trkd_get_int(cx, n, "holdback_every", 0, 2, 1000, l->holdback_every, &v)) != TRK_OK)
        return st;
    l->holdback_every = (unsigned)v;
    if ((st = trkd_get_int(cx, n, "iterations", 0, 1, TRK_LEARN_MAX_ITER, l->iterations, &v)) != TRK_OK)
        return st;
    l->iterations = (unsigned)v;
    if (l->min_meas >= l->max_meas)
        return trkd_fail(cx, trkd_map_get(n, "min_measurements"),
                         "must be below max_measurements (%u)", l->max_meas);
    return TRK_OK;
}

static trk_status_t prv_root(trkd_ctx_t *cx, trkd_config_t *c, const trkd_node_t *root)
{
    static const char *const keys[] = {"site", "log", "sources", "aggregator", "entities", "unknown_tags",
                                       "silence_timeout", "tracker", "output", "record", "learning",
                                       "memory_max", "calibration", "web", NULL};
    static const char *const akeys[] = {"window", "grace", "duplicate_horizon", "combine", "packet_gap",
                                        "aps_per_tag", NULL};
    static const char *const combines[] = {"mean", "max_per_packet", NULL};
    static const char *const ukeys[] = {"track", "max", NULL};
    static const char *const lkeys[] = {"level", NULL};
    const trkd_node_t *n;
    char buf[TRKD_PATH_MAX];
    int64_t v;
    trk_status_t st;

    if ((st = trkd_expect(cx, root, TRKD_MAP)) != TRK_OK || (st = trkd_check_keys(cx, root, keys)) != TRK_OK)
        return st;
    buf[0] = '\0';
    if ((st = prv_str(cx, root, "site", 0, buf, sizeof buf)) != TRK_OK)
        return st;
    prv_path(c->path, buf, c->site, sizeof c->site);
    buf[0] = '\0';
    if ((st = prv_str(cx, root, "record", 0, buf, sizeof buf)) != TRK_OK)
        return st;
    prv_path(c->path, buf, c->record, sizeof c->record);
    if ((n = trkd_map_get(root, "log")) && !trkd_is_null(n)) {
        char lv[16] = "info";
        trkd_log_level_t l;
        if ((st = trkd_expect(cx, n, TRKD_MAP)) != TRK_OK || (st = trkd_check_keys(cx, n, lkeys)) != TRK_OK ||
            (st = prv_str(cx, n, "level", 0, lv, sizeof lv)) != TRK_OK)
            return st;
        if (trkd_log_parse_level(lv, &l) != 0)
            return trkd_fail(cx, trkd_map_get(n, "level"), "expected error, warning, info or debug, got '%s'", lv);
        c->log_level = (int)l;
    }
    if ((st = trkd_get_node(cx, root, "sources", TRKD_SEQ, 1, &n)) != TRK_OK)
        return st;
    if (n->n == 0 || n->n > TRKD_MAX_SOURCES)
        return trkd_fail(cx, n, "expected 1..%d sources", TRKD_MAX_SOURCES);
    for (size_t i = 0; i < n->n; i++) {
        if ((st = prv_source(cx, c, n->items[i], (unsigned)i)) != TRK_OK)
            return st;
        c->n_sources = (unsigned)i + 1;
    }
    if ((n = trkd_map_get(root, "aggregator")) && !trkd_is_null(n)) {
        if ((st = trkd_expect(cx, n, TRKD_MAP)) != TRK_OK || (st = trkd_check_keys(cx, n, akeys)) != TRK_OK ||
            (st = prv_range(cx, n, "window", 0.05, 60.0, &c->window_s)) != TRK_OK ||
            (st = prv_range(cx, n, "grace", 0.0, 60.0, &c->grace_s)) != TRK_OK ||
            (st = prv_range(cx, n, "duplicate_horizon", 0.0, 20.0, &c->dedup_s)) != TRK_OK ||
            (st = prv_choice(cx, n, "combine", combines, "mean or max_per_packet", &c->combine)) != TRK_OK ||
            (st = prv_range(cx, n, "packet_gap", 0.0, 0.1, &c->packet_gap_s)) != TRK_OK ||
            (st = trkd_get_int(cx, n, "aps_per_tag", 0, 1, TRKD_AGG_MAX_APS, c->aps_per_tag, &v)) != TRK_OK)
            return st;
        c->aps_per_tag = (unsigned)v;
        if (c->grace_s >= (TRKD_AGG_NWIN - 1) * c->window_s)
            return trkd_fail(cx, trkd_map_get(n, "grace"), "must be shorter than %d windows", TRKD_AGG_NWIN - 1);
    }
    if ((n = trkd_map_get(root, "entities")) && !trkd_is_null(n))
        if ((st = prv_entities(cx, c, n)) != TRK_OK)
            return st;
    if ((n = trkd_map_get(root, "unknown_tags")) && !trkd_is_null(n)) {
        if ((st = trkd_expect(cx, n, TRKD_MAP)) != TRK_OK || (st = trkd_check_keys(cx, n, ukeys)) != TRK_OK ||
            (st = trkd_get_bool(cx, n, "track", 0, c->track_unknown, &c->track_unknown)) != TRK_OK ||
            (st = trkd_get_int(cx, n, "max", 0, 0, 100000, c->max_unknown, &v)) != TRK_OK)
            return st;
        c->max_unknown = (unsigned)v;
    }
    if ((st = prv_range(cx, root, "silence_timeout", 1.0, 86400.0, &c->timeout_s)) != TRK_OK ||
        (st = trkd_get_int(cx, root, "memory_max", 0, 16, 1048576, c->memory_max_mb, &v)) != TRK_OK)
        return st;
    c->memory_max_mb = (unsigned)v;
    if ((n = trkd_map_get(root, "tracker")) && !trkd_is_null(n))
        if ((st = prv_tracker(cx, c, n)) != TRK_OK)
            return st;
    if ((n = trkd_map_get(root, "output")) && !trkd_is_null(n))
        if ((st = prv_output(cx, c, n)) != TRK_OK)
            return st;
    if ((n = trkd_map_get(root, "learning")) && !trkd_is_null(n))
        if ((st = prv_learning(cx, c, n)) != TRK_OK)
            return st;
    if ((n = trkd_map_get(root, "calibration")) && !trkd_is_null(n)) {
        if ((st = trkd_config_calibration(cx, c, n)) != TRK_OK)
            return st;
        snprintf(buf, sizeof buf, "%s", c->calib.state_dir);
        prv_path(c->path, buf, c->calib.state_dir, sizeof c->calib.state_dir);
    }
    if ((n = trkd_map_get(root, "web")) && !trkd_is_null(n)) {
        if ((st = trkd_config_web(cx, c, n)) != TRK_OK)
            return st;
        snprintf(buf, sizeof buf, "%s", c->web.root);
        prv_path(c->path, buf, c->web.root, sizeof c->web.root);
    }
    /* The learned map is state like the tag offsets: it lives in the state directory unless
     * the operator names another file. */
    if (c->learn.enable && !c->learn.output[0]) {
        if (!c->calib.state_dir[0])
            return trkd_fail(cx, trkd_map_get(trkd_map_get(root, "learning"), "enable"),
                             "needs learning.output (the learned site file) or calibration.state_dir "
                             "(the learned map is then kept there as learned.site)");
        /* The length check is snprintf's own result: gcc -O0 (make coverage) cannot prove a
         * separate strlen() check and fails the build with -Wformat-truncation. */
        if (snprintf(c->learn.output, sizeof c->learn.output, "%s/learned.site", c->calib.state_dir) >=
            (int)sizeof c->learn.output)
            return trkd_fail(cx, trkd_map_get(root, "calibration"), "state_dir too long for the learned map's path");
    }
    return TRK_OK;
}

/* Both entry points end here: the document, over the defaults, then the cross checks. */
static trk_status_t prv_from_doc(trkd_config_t *c, trkd_doc_t *doc, char *err, size_t errlen)
{
    trkd_ctx_t cx;
    trk_status_t st;

    cx.doc = doc;
    cx.err = err;
    cx.errlen = errlen;
    st = prv_root(&cx, c, doc->root);
    trkd_doc_free(doc);
    if (st != TRK_OK)
        return TRK_E_CONFIG;
    return trkd_config_check(c, err, errlen);
}

trk_status_t trkd_config_load(trkd_config_t *c, const char *path, char *err, size_t errlen)
{
    trkd_doc_t *doc = NULL;
    trk_status_t st;

    trkd_config_defaults(c);
    snprintf(c->path, sizeof c->path, "%s", path);
    st = trkd_doc_load(path, &doc, err, errlen);
    return st != TRK_OK ? st : prv_from_doc(c, doc, err, errlen);
}

trk_status_t trkd_config_parse(trkd_config_t *c, const char *name, const char *data, size_t len, char *err,
                               size_t errlen)
{
    trkd_doc_t *doc = NULL;
    trk_status_t st;

    trkd_config_defaults(c);
    snprintf(c->path, sizeof c->path, "%s", name);
    st = trkd_doc_parse(name, data, len, &doc, err, errlen);
    return st != TRK_OK ? st : prv_from_doc(c, doc, err, errlen);
}

trk_status_t trkd_config_check(const trkd_config_t *c, char *err, size_t errlen)
{
    const trkd_source_cfg_t *replay = NULL, *stdin_src = NULL;
    unsigned n_live = 0;

    for (unsigned i = 0; i < c->n_sources; i++) {
        const trkd_source_cfg_t *s = &c->sources[i];
        const trkd_source_cfg_t **one = s->type == TRKD_SRC_REPLAY ? &replay
                                        : s->type == TRKD_SRC_STDIN ? &stdin_src : NULL;
        if (s->type != TRKD_SRC_REPLAY)
            n_live++;
        if (one && *one) {
            snprintf(err, errlen, "%s:%lu: key 'sources[%u]': at most one %s source", c->path, s->line, i,
                     trkd_src_type_name(s->type));
            return TRK_E_CONFIG;
        }
        if (one)
            *one = s;
    }
    /* A virtual clock that jumps to each record's time cannot serve live ports as well. */
    if (replay && replay->speed <= 0 && n_live) {
        snprintf(err, errlen, "%s:%lu: key 'sources': a replay as fast as possible runs on a virtual clock and "
                 "cannot be mixed with live sources (use speed: real)", c->path, replay->line);
        return TRK_E_CONFIG;
    }
    if (c->track_unknown && c->max_unknown == 0) {
        snprintf(err, errlen, "%s: key 'unknown_tags.max': must be > 0 when track is true", c->path);
        return TRK_E_CONFIG;
    }
    /* Learning needs a map to improve, and must not write over the file it started from:
     * that one is the provenance's base and the operator's fallback. */
    if (c->learn.enable && !c->site[0]) {
        snprintf(err, errlen, "%s:%lu: key 'learning.enable': learning needs a site (site:)", c->path,
                 c->learn.line);
        return TRK_E_CONFIG;
    }
    if (c->learn.enable && strcmp(c->learn.output, c->site) == 0) {
        snprintf(err, errlen, "%s:%lu: key 'learning.output': must not be the site file itself (%s)",
                 c->path, c->learn.line, c->site);
        return TRK_E_CONFIG;
    }
    if (trk_tracker_cfg_check(&c->tracker) != TRK_OK) {
        snprintf(err, errlen, "%s: key 'tracker': invalid combination of settings", c->path);
        return TRK_E_CONFIG;
    }
    return TRK_OK;
}
