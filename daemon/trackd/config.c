/* trackd's config file: the entry points, the defaults, and the two lists (sources,
 * entities) whose entries depend on each other; every single key is a row of a schema
 * table (config_tab.c, applied by daemon/common/cfgtab.c). */
#include "config.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <sys/sysmacros.h>
#include <sys/stat.h>

#include "config_int.h"
#include "doc.h"
#include "log.h"
#include "trk/body.h"
#include "trka/adapter.h"

static const char *const type_names[] = {"serial", "can", "stdin", "replay", "capture", "mqtt"};

const char *trkd_src_type_name(trkd_src_type_t t)
{
    return (unsigned)t < sizeof type_names / sizeof type_names[0] ? type_names[t] : "?";
}

void trkd_config_defaults(trkd_config_t *c)
{
    memset(c, 0, sizeof *c);
    /* The tracker's defaults are libtrack's (its rows leave them); the rest are the rows'. */
    trk_tracker_cfg_default(&c->tracker);
    trkd_cfg_defaults(&trkd_config_table, c);
    /* The two keys parsed by code (log.level, output.kinds): their rows document these. */
    c->log_level = TRKD_LOG_INFO;
    c->out_rt = 1;
    c->out_smoothed = 1;
    /* output.mqtt.raw_reports: off, its defaults from config_mqttsrc.c (no document given). */
    (void)trkd_config_raw_reports(NULL, c, NULL);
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

/* One `sources:` entry as written: the keys of every type, sorted out by prv_source_check. */
typedef struct prv_src_keys {
    trkd_source_cfg_t s;
    char device[TRKD_PATH_MAX], interface[TRKD_PATH_MAX], path[TRKD_PATH_MAX];
    char usb[96];
    double speed;
} prv_src_keys_t;

/* The types a user writes, and their trkd_src_type_t (TRKD_SRC_CAPTURED is made at run time;
 * an mqtt entry is read by config_mqttsrc.c before this table, its word is here for the message). */
static const char *const k_src_types[] = {"serial", "can", "stdin", "replay", "mqtt", NULL};
static const trkd_src_type_t k_src_type_values[] = {TRKD_SRC_SERIAL, TRKD_SRC_CAN, TRKD_SRC_STDIN,
                                                    TRKD_SRC_REPLAY, TRKD_SRC_MQTT};

static trk_status_t prv_src_type(trkd_ctx_t *cx, const trkd_node_t *n, void *base, const trkd_cfg_row_t *row)
{
    prv_src_keys_t *k = base;
    for (size_t i = 0; n->kind == TRKD_SCALAR && k_src_types[i]; i++)
        if (strcmp(n->text, k_src_types[i]) == 0) {
            k->s.type = k_src_type_values[i];
            return TRK_OK;
        }
    return trkd_cfg_fail(cx, row, n);
}
static const char *const k_speeds[] = {"fast", "real", "a factor > 0", NULL};

/* speed: fast (0), real (1) or a factor > 0. */
static trk_status_t prv_speed(trkd_ctx_t *cx, const trkd_node_t *n, void *base, const trkd_cfg_row_t *row)
{
    prv_src_keys_t *k = base;
    char *end;
    double v;

    if (n->kind != TRKD_SCALAR)
        return trkd_cfg_fail(cx, row, n);
    if (strcmp(n->text, "fast") == 0 || strcmp(n->text, "real") == 0) {
        k->speed = n->text[0] == 'r';
        return TRK_OK;
    }
    v = strtod(n->text, &end);
    if (n->quoted || end == n->text || *end || !isfinite(v) || v <= 0)
        return trkd_cfg_fail(cx, row, n);
    k->speed = v;
    return TRK_OK;
}

/* "1915:154b" or "1915:154b:SERIAL" into the source's USB id; the port is looked up at open. */
static trk_status_t prv_usb(trkd_ctx_t *cx, const trkd_node_t *n, prv_src_keys_t *k)
{
    trkd_source_cfg_t *s = &k->s;
    const trkd_node_t *un = trkd_map_get(n, "usb");
    unsigned vid, pid;
    int used = 0;

    if (sscanf(k->usb, "%4x:%4x%n", &vid, &pid, &used) != 2 ||
        (k->usb[used] != '\0' && k->usb[used] != ':') || vid == 0 ||
        strlen(k->usb + used) > sizeof s->usb_serial)
        return trkd_fail(cx, un, "expected VID:PID or VID:PID:SERIAL in hex, like 1915:154b, got '%s'",
                         k->usb);
    s->usb_vid = (int)vid;
    s->usb_pid = (int)pid;
    if (k->usb[used] == ':')
        snprintf(s->usb_serial, sizeof s->usb_serial, "%s", k->usb + used + 1);
    if (trkd_map_get(n, "device"))
        return trkd_fail(cx, un, "give either device or usb, not both");
    snprintf(s->device, sizeof s->device, "usb:%s", k->usb);
    return TRK_OK;
}

/* The keys each type needs, and what the values must be together. */
static trk_status_t prv_source_check(trkd_ctx_t *cx, const trkd_node_t *n, void *base)
{
    prv_src_keys_t *k = base;
    trkd_source_cfg_t *s = &k->s;
    const trka_adapter_t *ad;
    trk_status_t st;

    if (!prv_name_ok(s->name, sizeof s->name))
        return trkd_fail(cx, trkd_map_get(n, "name"),
                         "'%s' is not a valid name (1..31 of A-Z a-z 0-9 _ . : -)", s->name);
    switch (s->type) {
    case TRKD_SRC_SERIAL:
        if (k->usb[0]) {
            if ((st = prv_usb(cx, n, k)) != TRK_OK)
                return st;
            break;
        }
        if (!k->device[0])
            return trkd_fail_missing(cx, n, "device");
        snprintf(s->device, sizeof s->device, "%s", k->device);
        if (prv_not_a_port(s->device))
            return trkd_fail(cx, trkd_map_get(n, "device"),
                             "%s is not a serial port (a regular file, a "
                             "directory or a device that is no terminal); replay captures with type: replay",
                             s->device);
        break;
    case TRKD_SRC_CAN:
        if (!k->interface[0])
            return trkd_fail_missing(cx, n, "interface");
        snprintf(s->device, sizeof s->device, "%s", k->interface);
        snprintf(s->adapter, sizeof s->adapter, "candump");
        break;
    case TRKD_SRC_REPLAY:
        if (!k->path[0])
            return trkd_fail_missing(cx, n, "path");
        snprintf(s->device, sizeof s->device, "%s", k->path);
        s->adapter[0] = '\0'; /* the capture's header names each source's adapter */
        s->speed = k->speed;
        break;
    default: break;
    }
    if (s->type == TRKD_SRC_SERIAL || s->type == TRKD_SRC_STDIN) {
        if (!s->adapter[0])
            return trkd_fail_missing(cx, n, "adapter");
        if (!trka_adapter_find(s->adapter)) {
            char list[256] = "";
            for (size_t i = 0; i < trka_adapter_count(); i++) {
                strncat(list, i ? ", " : "", sizeof list - strlen(list) - 1);
                strncat(list, trka_adapter_name(trka_adapter_at(i)), sizeof list - strlen(list) - 1);
            }
            return trkd_fail(cx, trkd_map_get(n, "adapter"), "unknown adapter '%s' (known: %s)", s->adapter,
                             list);
        }
    }
    s->has_ap = !trkd_is_null(trkd_map_get(n, "ap"));
    /* Sniffer protocols report what they heard, not who they are: without ap: every frame
     * of the port would be dropped. The node protocol, CAN reports and CSV rows name it. */
    ad = trka_adapter_find(s->adapter);
    if (!s->has_ap && (s->type == TRKD_SRC_SERIAL || s->type == TRKD_SRC_STDIN) && ad &&
        !trka_adapter_names_ap(ad))
        return trkd_fail(cx, n,
                         "adapter '%s' does not say which AP heard a packet: give this port's AP id (ap:)",
                         s->adapter);
    if (s->framing[0] && (strlen(s->framing) != 3 || s->framing[0] < '5' || s->framing[0] > '8' ||
                          !strchr("NEO", s->framing[1]) || (s->framing[2] != '1' && s->framing[2] != '2')))
        return trkd_fail(cx, trkd_map_get(n, "framing"),
                         "expected data bits, parity, stop bits like 8N1, got '%s'", s->framing);
    return TRK_OK;
}

/* clang-format off */
static const trkd_cfg_row_t k_source_rows[] = {
    {.key = "name", .type = TRKD_CFG_STRING, TRKD_CFG_AT(prv_src_keys_t, s.name), .flags = TRKD_CFG_REQUIRED,
     .doc_type = "name",
     .help = "1..31 of `A-Z a-z 0-9 _ . : -`, unique; it appears in logs and in recorded captures"},
    {.key = "type", .type = TRKD_CFG_CUSTOM, .fn = prv_src_type, .words = k_src_types,
     .doc_type = "`serial`, `can`, `stdin`, `replay` or `mqtt`", .doc_def = "`serial`",
     .help = "what the source reads, see the table above"},
    {.key = "device", .type = TRKD_CFG_STRING, TRKD_CFG_AT(prv_src_keys_t, device),
     .help = "`serial`: the port (required unless `usb` is given)"},
    {.key = "usb", .type = TRKD_CFG_STRING, TRKD_CFG_AT(prv_src_keys_t, usb), .doc_type = "VID:PID[:SERIAL]",
     .help = "`serial`: pick the port by USB id instead of `device`"},
    {.key = "interface", .type = TRKD_CFG_STRING, TRKD_CFG_AT(prv_src_keys_t, interface),
     .help = "`can`: the SocketCAN interface (required)"},
    {.key = "path", .type = TRKD_CFG_PATH, TRKD_CFG_AT(prv_src_keys_t, path),
     .help = "`replay`: the capture file (required)"},
    {.key = "adapter", .type = TRKD_CFG_STRING, TRKD_CFG_AT(prv_src_keys_t, s.adapter),
     .help = "`serial`, `stdin`: the wire protocol (required), one of `trackd --list-adapters`"},
    {.key = "ap", .type = TRKD_CFG_UINT, TRKD_CFG_AT(prv_src_keys_t, s.ap), .min = 0, .max = 4294967295.0,
     .doc_def = "none", .help = "the AP id of a port whose protocol does not name the node that heard a packet"},
    {.key = "baud", .type = TRKD_CFG_UINT, TRKD_CFG_AT(prv_src_keys_t, s.baud), .min = 50, .max = 12000000,
     .doc_def = "per adapter", .help = "`serial`: line speed"},
    {.key = "framing", .type = TRKD_CFG_STRING, TRKD_CFG_AT(prv_src_keys_t, s.framing), .doc_type = "like `8N1`",
     .doc_def = "`8N1`", .help = "`serial`: data bits, parity, stop bits"},
    {.key = "channel", .type = TRKD_CFG_INT, TRKD_CFG_AT(prv_src_keys_t, s.channel), .min = 0, .max = 26,
     .help = "radio channel sent to the sniffer at start; 0 = leave it alone"},
    {.key = "speed", .type = TRKD_CFG_CUSTOM, .fn = prv_speed, .words = k_speeds,
     .doc_type = "`fast`, `real` or a factor > 0",
     .doc_def = "`fast`",
     .help = "`replay`: as fast as possible on a virtual clock, real time, or a factor of it"},
};
/* clang-format on */
const trkd_cfg_table_t trkd_config_source_table =
    TRKD_CFG_TABLE("sources", k_source_rows, (long)offsetof(prv_src_keys_t, s.line), prv_source_check);

trk_status_t trkd_config_sources(trkd_ctx_t *cx, const trkd_node_t *n, void *base, const trkd_cfg_row_t *row)
{
    trkd_config_t *c = base;
    trk_status_t st;

    (void)row;
    if ((st = trkd_expect(cx, n, TRKD_SEQ)) != TRK_OK)
        return st;
    if (n->n == 0 || n->n > TRKD_MAX_SOURCES)
        return trkd_fail(cx, n, "expected 1..%d sources", TRKD_MAX_SOURCES);
    for (size_t i = 0; i < n->n; i++) {
        const trkd_node_t *tn = n->items[i]->kind == TRKD_MAP ? trkd_map_get(n->items[i], "type") : NULL;
        prv_src_keys_t k;
        memset(&k, 0, sizeof k);
        if (tn && tn->kind == TRKD_SCALAR && strcmp(tn->text, "mqtt") == 0) {
            /* raw reports of other gateways: keys of their own (config_mqttsrc.c) */
            if ((st = trkd_config_mqtt_source(cx, c, n->items[i], (unsigned)i)) != TRK_OK)
                return st;
            k.s = c->sources[i];
        } else if ((st = trkd_cfg_apply(cx, &trkd_config_source_table, n->items[i], &k)) != TRK_OK) {
            return st;
        }
        for (size_t j = 0; j < i; j++)
            if (strcmp(c->sources[j].name, k.s.name) == 0)
                return trkd_fail(cx, trkd_map_get(n->items[i], "name"), "source name '%s' is used twice",
                                 k.s.name);
        c->sources[i] = k.s;
        c->n_sources = (unsigned)i + 1;
    }
    return TRK_OK;
}

/* A tag's address, written as the entry itself ("- 0x11f4") or as its `id:`. */
static trk_status_t prv_tag_id(trkd_ctx_t *cx, const trkd_node_t *n, void *base, const trkd_cfg_row_t *row)
{
    trkd_tag_cfg_t *t = base;

    (void)row;
    if (n->kind != TRKD_SCALAR)
        return trkd_expect(cx, n, TRKD_SCALAR);
    if (trkd_tagkey_parse(n->text, &t->key) != TRK_OK)
        return trkd_fail(cx, n,
                         "'%s' is not a tag address (0x1234 short, 16 hex digits / 8 octets aa:bb:.. "
                         "extended, 12 hex digits / 6 octets aa:bb:cc:dd:ee:ff BLE)",
                         n->text);
    return TRK_OK;
}

/* body: a mount name of trk_body_mount_parse(). */
static trk_status_t prv_tag_body(trkd_ctx_t *cx, const trkd_node_t *n, void *base, const trkd_cfg_row_t *row)
{
    trkd_tag_cfg_t *t = base;
    const char *s;
    trk_body_mount_t mt;
    trk_status_t st;

    (void)row;
    if ((st = trkd_node_string(cx, n, &s)) != TRK_OK)
        return st;
    if (strlen(s) >= sizeof t->body || trk_body_mount_parse(s, &mt) != TRK_OK)
        return trkd_fail(
            cx, n, "unknown body position '%s' (chest, back, right_wrist, left_wrist, hand, custom)", s);
    snprintf(t->body, sizeof t->body, "%s", s);
    return TRK_OK;
}

/* In the order the entry was always checked: the address last. */
/* clang-format off */
static const trkd_cfg_row_t k_tag_rows[] = {
    {.key = "body", .type = TRKD_CFG_CUSTOM, .fn = prv_tag_body, .doc_type = "body position",
     .help = "where the tag is worn, for body-shadow compensation (see above)"},
    {.key = "offset", .type = TRKD_CFG_DOUBLE, TRKD_CFG_AT(trkd_tag_cfg_t, offset_db), .min = -50, .max = 50,
     .unit = "dB", .help = "the tag's calibration offset, subtracted from its RSS"},
    {.key = "id", .type = TRKD_CFG_CUSTOM, .fn = prv_tag_id, .flags = TRKD_CFG_REQUIRED, .doc_type = "tag address",
     .help = "the tag's address (see above)"},
};
/* clang-format on */
const trkd_cfg_table_t trkd_config_tag_table = TRKD_CFG_TABLE("tags", k_tag_rows, -1, NULL);

static trk_status_t prv_tags(trkd_ctx_t *cx, const trkd_node_t *n, void *base, const trkd_cfg_row_t *row)
{
    trkd_entity_cfg_t *e = base;
    trk_status_t st;

    (void)row;
    if ((st = trkd_expect(cx, n, TRKD_SEQ)) != TRK_OK)
        return st;
    if (n->n == 0 || n->n > TRK_MAX_TAGS)
        return trkd_fail(cx, n, "an entity wears 1..%d tags", TRK_MAX_TAGS);
    e->n_tags = (unsigned)n->n;
    for (size_t t = 0; t < n->n; t++) {
        const trkd_node_t *tn = n->items[t];
        st = tn->kind == TRKD_SCALAR ? prv_tag_id(cx, tn, &e->tags[t], row)
                                     : trkd_cfg_apply(cx, &trkd_config_tag_table, tn, &e->tags[t]);
        if (st != TRK_OK)
            return st;
    }
    return TRK_OK;
}

/* clang-format off */
static const trkd_cfg_row_t k_entity_rows[] = {
    {.key = "id", .type = TRKD_CFG_STRING, TRKD_CFG_AT(trkd_entity_cfg_t, name), .flags = TRKD_CFG_REQUIRED,
     .doc_type = "name", .help = "`A-Z a-z 0-9 _ . : -`, unique; used in JSON and MQTT topics"},
    {.key = "tags", .type = TRKD_CFG_CUSTOM, .fn = prv_tags, .flags = TRKD_CFG_REQUIRED, .doc_type = "list, 1..4",
     .help = "the tags it wears: each an address, or a map of `id`, `body`, `offset` (the next table)"},
};
/* clang-format on */
const trkd_cfg_table_t trkd_config_entity_table = TRKD_CFG_TABLE("entities", k_entity_rows, -1, NULL);

/* The node of tag @p t of entity node @p en: the entry itself or its id. */
static const trkd_node_t *prv_tag_node(const trkd_node_t *en, size_t t)
{
    const trkd_node_t *tn = trkd_map_get(en, "tags")->items[t];
    return tn->kind == TRKD_SCALAR ? tn : trkd_map_get(tn, "id");
}

trk_status_t trkd_config_entities(trkd_ctx_t *cx, const trkd_node_t *seq, void *base,
                                  const trkd_cfg_row_t *row)
{
    trkd_config_t *c = base;
    trk_status_t st;

    (void)row;
    if ((st = trkd_expect(cx, seq, TRKD_SEQ)) != TRK_OK)
        return st;
    if (seq->n > TRKD_MAX_ENTITIES)
        return trkd_fail(cx, seq, "at most %d entities", TRKD_MAX_ENTITIES);
    c->entities = calloc(seq->n ? seq->n : 1, sizeof *c->entities);
    if (!c->entities)
        return trkd_fail(cx, seq, "out of memory");
    for (size_t i = 0; i < seq->n; i++) {
        const trkd_node_t *en = seq->items[i];
        trkd_entity_cfg_t *e = &c->entities[i];
        c->n_entities = (unsigned)i + 1;
        if ((st = trkd_cfg_apply(cx, &trkd_config_entity_table, en, e)) != TRK_OK)
            return st;
        if (!prv_name_ok(e->name, sizeof e->name))
            return trkd_fail(cx, trkd_map_get(en, "id"),
                             "'%s' is not a valid entity id (A-Z a-z 0-9 _ . : -)", e->name);
        for (size_t j = 0; j < i; j++)
            if (strcmp(c->entities[j].name, e->name) == 0)
                return trkd_fail(cx, trkd_map_get(en, "id"), "entity id '%s' is used twice", e->name);
        for (size_t t = 0; t < e->n_tags; t++)
            for (size_t j = 0; j <= i; j++)
                for (size_t u = 0; u < (j == i ? t : c->entities[j].n_tags); u++)
                    if (c->entities[j].tags[u].key.tag == e->tags[t].key.tag &&
                        c->entities[j].tags[u].key.mode == e->tags[t].key.mode)
                        return trkd_fail(cx, prv_tag_node(en, t), "tag %s is already worn by '%s'",
                                         prv_tag_node(en, t)->text, c->entities[j].name);
    }
    return TRK_OK;
}

/* Cross-section rule: the learned map is state like the tag offsets, so it lives in the state
 * directory unless the operator names another file. */
trk_status_t trkd_config_check_root(trkd_ctx_t *cx, const trkd_node_t *root, void *base)
{
    trkd_config_t *c = base;

    if (c->learn.enable && !c->learn.output[0]) {
        if (!c->calib.state_dir[0])
            return trkd_fail(cx, trkd_map_get(trkd_map_get(root, "learning"), "enable"),
                             "needs learning.output (the learned site file) or calibration.state_dir "
                             "(the learned map is then kept there as learned.site)");
        /* The length check is snprintf's own result: gcc -O0 (make coverage) cannot prove a
         * separate strlen() check and fails the build with -Wformat-truncation. */
        if (snprintf(c->learn.output, sizeof c->learn.output, "%s/learned.site", c->calib.state_dir) >=
            (int)sizeof c->learn.output)
            return trkd_fail(cx, trkd_map_get(root, "calibration"),
                             "state_dir too long for the learned map's path");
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
    st = trkd_cfg_apply(&cx, &trkd_config_table, doc->root, c);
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
        const trkd_source_cfg_t **one = s->type == TRKD_SRC_REPLAY  ? &replay
                                        : s->type == TRKD_SRC_STDIN ? &stdin_src
                                                                    : NULL;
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
        snprintf(err, errlen,
                 "%s:%lu: key 'sources': a replay as fast as possible runs on a virtual clock and "
                 "cannot be mixed with live sources (use speed: real)",
                 c->path, replay->line);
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
        snprintf(err, errlen, "%s:%lu: key 'learning.output': must not be the site file itself (%s)", c->path,
                 c->learn.line, c->site);
        return TRK_E_CONFIG;
    }
    if (trk_tracker_cfg_check(&c->tracker) != TRK_OK) {
        snprintf(err, errlen, "%s: key 'tracker': invalid combination of settings", c->path);
        return TRK_E_CONFIG;
    }
    return TRK_OK;
}
