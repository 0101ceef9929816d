/* Document tree over libyaml's document API, bounded in depth and size (see build_t). */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#include "doc.h"

static void prv_set_err(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    if (!err || !errlen)
        return;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
}

static char *prv_dupn(const char *s, size_t n)
{
    char *d = malloc(n + 1);
    if (d) {
        memcpy(d, s, n);
        d[n] = 0;
    }
    return d;
}

static char *prv_join_path(const char *parent, const char *key, long index)
{
    size_t n = strlen(parent) + (key ? strlen(key) : 0) + 24;
    char *p = malloc(n);
    if (!p)
        return NULL;
    if (key)
        snprintf(p, n, "%s%s%s", parent, parent[0] ? "." : "", key);
    else
        snprintf(p, n, "%s[%ld]", parent, index);
    return p;
}

static void prv_node_free(trkd_node_t *n)
{
    size_t i;
    if (!n)
        return;
    for (i = 0; i < n->n; i++) {
        prv_node_free(n->items[i]);
        if (n->keys)
            free(n->keys[i]);
    }
    free(n->items);
    free(n->keys);
    free(n->text);
    free(n->path);
    free(n);
}

/* Hostile or broken files must fail fast and small: nesting is checked on libyaml's event
 * stream before the document is loaded (libyaml's scanner slows down with the depth, so a
 * deep file is stopped at level 65 instead of being parsed whole), and the tree built from
 * the document may hold at most TRKD_DOC_MAX_NODES nodes, aliases counted at each use (an
 * "alias bomb" of nested anchors would otherwise expand exponentially). */
#define TRKD_DOC_MAX_DEPTH 64
#define TRKD_DOC_MAX_NODES 200000

typedef struct build {
    yaml_document_t *yd;
    const char *name;
    char *err;
    size_t errlen;
    int depth;
    size_t nodes;
} build_t;

static trk_status_t prv_build_node(build_t *b, yaml_node_t *yn, char *path, trkd_node_t **out)
{
    trkd_node_t *n = calloc(1, sizeof *n);
    trk_status_t st = TRK_OK;

    if (!n) {
        free(path);
        return TRK_E_NOMEM;
    }
    n->path = path;
    n->line = (unsigned)yn->start_mark.line + 1;
    n->col = (unsigned)yn->start_mark.column + 1;
    if (++b->depth > TRKD_DOC_MAX_DEPTH) {
        prv_set_err(b->err, b->errlen, "%s:%u: nesting deeper than %d levels", b->name, n->line,
                    TRKD_DOC_MAX_DEPTH);
        st = TRK_E_FORMAT;
        goto out;
    }
    if (++b->nodes > TRKD_DOC_MAX_NODES) {
        prv_set_err(b->err, b->errlen, "%s:%u: more than %d values (aliases counted at each use)", b->name,
                    n->line, TRKD_DOC_MAX_NODES);
        st = TRK_E_FORMAT;
        goto out;
    }
    switch (yn->type) {
    case YAML_SCALAR_NODE:
        n->kind = TRKD_SCALAR;
        n->text = prv_dupn((const char *)yn->data.scalar.value, yn->data.scalar.length);
        n->quoted = yn->data.scalar.style == YAML_SINGLE_QUOTED_SCALAR_STYLE ||
                    yn->data.scalar.style == YAML_DOUBLE_QUOTED_SCALAR_STYLE;
        if (!n->text)
            st = TRK_E_NOMEM;
        break;
    case YAML_SEQUENCE_NODE: {
        yaml_node_item_t *it;
        size_t cnt = (size_t)(yn->data.sequence.items.top - yn->data.sequence.items.start);
        n->kind = TRKD_SEQ;
        n->items = calloc(cnt ? cnt : 1, sizeof *n->items);
        if (!n->items) {
            st = TRK_E_NOMEM;
            break;
        }
        for (it = yn->data.sequence.items.start; it < yn->data.sequence.items.top; it++) {
            char *cp = prv_join_path(n->path, NULL, (long)n->n);
            if (!cp) {
                st = TRK_E_NOMEM;
                break;
            }
            st = prv_build_node(b, yaml_document_get_node(b->yd, *it), cp, &n->items[n->n]);
            if (st != TRK_OK)
                break;
            n->n++;
        }
        break;
    }
    case YAML_MAPPING_NODE: {
        yaml_node_pair_t *pr;
        size_t cnt = (size_t)(yn->data.mapping.pairs.top - yn->data.mapping.pairs.start), i;
        n->kind = TRKD_MAP;
        n->items = calloc(cnt ? cnt : 1, sizeof *n->items);
        n->keys = calloc(cnt ? cnt : 1, sizeof *n->keys);
        if (!n->items || !n->keys) {
            st = TRK_E_NOMEM;
            break;
        }
        for (pr = yn->data.mapping.pairs.start; pr < yn->data.mapping.pairs.top; pr++) {
            yaml_node_t *k = yaml_document_get_node(b->yd, pr->key);
            char *key, *cp;
            if (k->type != YAML_SCALAR_NODE) {
                prv_set_err(b->err, b->errlen, "%s:%u: key '%s': keys must be scalars", b->name,
                            (unsigned)k->start_mark.line + 1, n->path);
                st = TRK_E_FORMAT;
                break;
            }
            key = prv_dupn((const char *)k->data.scalar.value, k->data.scalar.length);
            if (!key) {
                st = TRK_E_NOMEM;
                break;
            }
            for (i = 0; i < n->n; i++) {
                if (strcmp(n->keys[i], key) == 0) {
                    cp = prv_join_path(n->path, key, 0);
                    prv_set_err(b->err, b->errlen, "%s:%u: key '%s': duplicate key", b->name,
                                (unsigned)k->start_mark.line + 1, cp ? cp : key);
                    free(cp);
                    free(key);
                    st = TRK_E_FORMAT;
                    goto out;
                }
            }
            cp = prv_join_path(n->path, key, 0);
            if (!cp) {
                free(key);
                st = TRK_E_NOMEM;
                break;
            }
            n->keys[n->n] = key;
            st = prv_build_node(b, yaml_document_get_node(b->yd, pr->value), cp, &n->items[n->n]);
            if (st != TRK_OK) {
                free(key);
                n->keys[n->n] = NULL;
                break;
            }
            n->n++;
        }
        break;
    }
    default:
        prv_set_err(b->err, b->errlen, "%s:%u: empty node", b->name, n->line);
        st = TRK_E_FORMAT;
        break;
    }
out:
    b->depth--;
    if (st != TRK_OK) {
        if (st == TRK_E_NOMEM)
            prv_set_err(b->err, b->errlen, "%s: out of memory", b->name);
        prv_node_free(n);
        *out = NULL;
        return st;
    }
    *out = n;
    return TRK_OK;
}

/* The event pass: syntax errors and nesting, without building anything. */
static trk_status_t prv_prescan(const char *name, const char *data, size_t len, char *err, size_t errlen)
{
    yaml_parser_t parser;
    yaml_event_t ev;
    trk_status_t st = TRK_OK;
    int depth = 0, done = 0;

    if (!yaml_parser_initialize(&parser))
        return TRK_E_NOMEM;
    yaml_parser_set_input_string(&parser, (const unsigned char *)data, len);
    while (!done && st == TRK_OK) {
        if (!yaml_parser_parse(&parser, &ev)) {
            prv_set_err(err, errlen, "%s:%u:%u: syntax error: %s%s%s", name,
                        (unsigned)parser.problem_mark.line + 1, (unsigned)parser.problem_mark.column + 1,
                        parser.problem ? parser.problem : "unknown", parser.context ? " " : "",
                        parser.context ? parser.context : "");
            st = TRK_E_FORMAT;
            break;
        }
        if (ev.type == YAML_SEQUENCE_START_EVENT || ev.type == YAML_MAPPING_START_EVENT) {
            if (++depth > TRKD_DOC_MAX_DEPTH) {
                prv_set_err(err, errlen, "%s:%u: nesting deeper than %d levels", name,
                            (unsigned)ev.start_mark.line + 1, TRKD_DOC_MAX_DEPTH);
                st = TRK_E_FORMAT;
            }
        } else if (ev.type == YAML_SEQUENCE_END_EVENT || ev.type == YAML_MAPPING_END_EVENT) {
            depth--;
        } else if (ev.type == YAML_STREAM_END_EVENT) {
            done = 1;
        }
        yaml_event_delete(&ev);
    }
    yaml_parser_delete(&parser);
    return st;
}

trk_status_t trkd_doc_parse(const char *name, const char *data, size_t len, trkd_doc_t **out, char *err,
                            size_t errlen)
{
    yaml_parser_t parser;
    yaml_document_t yd;
    yaml_node_t *root;
    trkd_doc_t *d;
    build_t b;
    trk_status_t st;

    if (!name || !data || !out)
        return TRK_E_ARG;
    *out = NULL;
    st = prv_prescan(name, data, len, err, errlen);
    if (st != TRK_OK)
        return st;
    if (!yaml_parser_initialize(&parser))
        return TRK_E_NOMEM;
    yaml_parser_set_input_string(&parser, (const unsigned char *)data, len);
    if (!yaml_parser_load(&parser, &yd)) {
        prv_set_err(err, errlen, "%s:%u:%u: syntax error: %s%s%s", name,
                    (unsigned)parser.problem_mark.line + 1, (unsigned)parser.problem_mark.column + 1,
                    parser.problem ? parser.problem : "unknown", parser.context ? " " : "",
                    parser.context ? parser.context : "");
        yaml_parser_delete(&parser);
        return TRK_E_FORMAT;
    }
    root = yaml_document_get_root_node(&yd);
    if (!root) {
        prv_set_err(err, errlen, "%s:1: empty document", name);
        yaml_document_delete(&yd);
        yaml_parser_delete(&parser);
        return TRK_E_FORMAT;
    }
    d = calloc(1, sizeof *d);
    if (!d || !(d->name = prv_dupn(name, strlen(name)))) {
        free(d);
        yaml_document_delete(&yd);
        yaml_parser_delete(&parser);
        return TRK_E_NOMEM;
    }
    b.yd = &yd;
    b.name = name;
    b.err = err;
    b.errlen = errlen;
    b.depth = 0;
    b.nodes = 0;
    st = prv_build_node(&b, root, prv_dupn("", 0), &d->root);
    yaml_document_delete(&yd);
    yaml_parser_delete(&parser);
    if (st != TRK_OK) {
        trkd_doc_free(d);
        return st;
    }
    *out = d;
    return TRK_OK;
}

char *trkd_read_file(const char *path, size_t *len, char *err, size_t errlen)
{
    FILE *f;
    char *buf = NULL;
    size_t n = 0, cap = 0;

    f = fopen(path, "rb");
    if (!f) {
        prv_set_err(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        return NULL;
    }
    for (;;) {
        size_t got;
        if (cap - n < 65536) {
            char *nb = realloc(buf, cap * 2 + 65536);
            if (!nb) {
                prv_set_err(err, errlen, "%s: out of memory", path);
                free(buf);
                fclose(f);
                return NULL;
            }
            buf = nb;
            cap = cap * 2 + 65536;
        }
        got = fread(buf + n, 1, cap - n, f);
        n += got;
        if (got == 0)
            break;
    }
    if (ferror(f)) {
        prv_set_err(err, errlen, "%s: read error", path);
        free(buf);
        fclose(f);
        return NULL;
    }
    fclose(f);
    *len = n;
    return buf;
}

trk_status_t trkd_doc_load(const char *path, trkd_doc_t **out, char *err, size_t errlen)
{
    char *buf;
    size_t len = 0;
    trk_status_t st;

    if (!path || !out)
        return TRK_E_ARG;
    buf = trkd_read_file(path, &len, err, errlen);
    if (!buf)
        return TRK_E_IO;
    st = trkd_doc_parse(path, buf, len, out, err, errlen);
    free(buf);
    return st;
}

void trkd_doc_free(trkd_doc_t *doc)
{
    if (!doc)
        return;
    prv_node_free(doc->root);
    free(doc->name);
    free(doc);
}

const trkd_node_t *trkd_map_get(const trkd_node_t *map, const char *key)
{
    size_t i;
    if (!map || map->kind != TRKD_MAP || !key)
        return NULL;
    for (i = 0; i < map->n; i++)
        if (strcmp(map->keys[i], key) == 0)
            return map->items[i];
    return NULL;
}

int trkd_is_null(const trkd_node_t *n)
{
    if (!n)
        return 1;
    if (n->kind != TRKD_SCALAR || n->quoted)
        return 0;
    return n->text[0] == 0 || strcmp(n->text, "null") == 0 || strcmp(n->text, "~") == 0 ||
           strcmp(n->text, "Null") == 0 || strcmp(n->text, "NULL") == 0;
}

static trk_status_t prv_vfail(trkd_ctx_t *cx, unsigned line, const char *path, const char *fmt, va_list ap)
{
    char msg[512];
    vsnprintf(msg, sizeof msg, fmt, ap);
    if (path && path[0])
        prv_set_err(cx->err, cx->errlen, "%s:%u: key '%s': %s", cx->doc->name, line, path, msg);
    else
        prv_set_err(cx->err, cx->errlen, "%s:%u: %s", cx->doc->name, line, msg);
    return TRK_E_FORMAT;
}

trk_status_t trkd_fail(trkd_ctx_t *cx, const trkd_node_t *n, const char *fmt, ...)
{
    va_list ap;
    trk_status_t st;
    va_start(ap, fmt);
    st = prv_vfail(cx, n ? n->line : 1, n ? n->path : "", fmt, ap);
    va_end(ap);
    return st;
}

static trk_status_t prv_fail_at(trkd_ctx_t *cx, unsigned line, const char *path, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
static trk_status_t prv_fail_at(trkd_ctx_t *cx, unsigned line, const char *path, const char *fmt, ...)
{
    va_list ap;
    trk_status_t st;
    va_start(ap, fmt);
    st = prv_vfail(cx, line, path, fmt, ap);
    va_end(ap);
    return st;
}

static const char *prv_kind_name(trkd_node_kind_t k)
{
    return k == TRKD_MAP ? "a map" : k == TRKD_SEQ ? "a list" : "a scalar";
}

trk_status_t trkd_expect(trkd_ctx_t *cx, const trkd_node_t *n, trkd_node_kind_t kind)
{
    if (n->kind != kind)
        return trkd_fail(cx, n, "expected %s, got %s", prv_kind_name(kind), prv_kind_name(n->kind));
    return TRK_OK;
}

trk_status_t trkd_check_keys(trkd_ctx_t *cx, const trkd_node_t *map, const char *const *allowed)
{
    size_t i, k;
    for (i = 0; i < map->n; i++) {
        int ok = 0;
        for (k = 0; allowed[k]; k++)
            if (strcmp(map->keys[i], allowed[k]) == 0)
                ok = 1;
        if (!ok) {
            char known[400];
            size_t len = 0;
            known[0] = '\0';
            for (k = 0; allowed[k] && len < sizeof known; k++) {
                int w = snprintf(known + len, sizeof known - len, "%s%s", k ? ", " : "", allowed[k]);
                if (w < 0)
                    break;
                len += (size_t)w;
            }
            return prv_fail_at(cx, map->items[i]->line, map->path, "unknown key '%s' (known: %s)",
                               map->keys[i], known);
        }
    }
    return TRK_OK;
}

trk_status_t trkd_node_double(trkd_ctx_t *cx, const trkd_node_t *n, double *out)
{
    char *end;
    double v;
    if (n->kind != TRKD_SCALAR)
        return trkd_fail(cx, n, "expected a number, got %s", prv_kind_name(n->kind));
    errno = 0;
    v = strtod(n->text, &end);
    if (n->quoted || end == n->text || *end || errno == ERANGE || !isfinite(v))
        return trkd_fail(cx, n, "expected a number, got '%s'", n->text);
    *out = v;
    return TRK_OK;
}

trk_status_t trkd_node_int(trkd_ctx_t *cx, const trkd_node_t *n, int64_t lo, int64_t hi, int64_t *out)
{
    char *end;
    long long v;
    if (n->kind == TRKD_SCALAR && !n->quoted) {
        errno = 0;
        v = strtoll(n->text, &end, 10);
        if (end != n->text && !*end && errno != ERANGE && v >= lo && v <= hi) {
            *out = v;
            return TRK_OK;
        }
    }
    return trkd_fail(cx, n, "expected an integer in [%" PRId64 ", %" PRId64 "], got '%s'", lo, hi,
                     n->kind == TRKD_SCALAR ? n->text : prv_kind_name(n->kind));
}

trk_status_t trkd_node_string(trkd_ctx_t *cx, const trkd_node_t *n, const char **out)
{
    if (n->kind != TRKD_SCALAR)
        return trkd_fail(cx, n, "expected a string, got %s", prv_kind_name(n->kind));
    *out = n->text;
    return TRK_OK;
}

trk_status_t trkd_node_bool(trkd_ctx_t *cx, const trkd_node_t *n, int *out)
{
    if (n->kind == TRKD_SCALAR && !n->quoted) {
        if (strcmp(n->text, "true") == 0) {
            *out = 1;
            return TRK_OK;
        }
        if (strcmp(n->text, "false") == 0) {
            *out = 0;
            return TRK_OK;
        }
    }
    return trkd_fail(cx, n, "expected true or false, got '%s'",
                     n->kind == TRKD_SCALAR ? n->text : prv_kind_name(n->kind));
}

trk_status_t trkd_fail_missing(trkd_ctx_t *cx, const trkd_node_t *map, const char *key)
{
    char *p = prv_join_path(map->path, key, 0);
    trk_status_t st = prv_fail_at(cx, map->line, p ? p : key, "required key missing");
    free(p);
    return st;
}

trk_status_t trkd_get_double(trkd_ctx_t *cx, const trkd_node_t *map, const char *key, int required,
                             double def, double *out)
{
    const trkd_node_t *n = trkd_map_get(map, key);
    if (trkd_is_null(n)) {
        if (required)
            return trkd_fail_missing(cx, map, key);
        *out = def;
        return TRK_OK;
    }
    return trkd_node_double(cx, n, out);
}

trk_status_t trkd_get_int(trkd_ctx_t *cx, const trkd_node_t *map, const char *key, int required, int64_t lo,
                          int64_t hi, int64_t def, int64_t *out)
{
    const trkd_node_t *n = trkd_map_get(map, key);
    if (trkd_is_null(n)) {
        if (required)
            return trkd_fail_missing(cx, map, key);
        *out = def;
        return TRK_OK;
    }
    return trkd_node_int(cx, n, lo, hi, out);
}

trk_status_t trkd_get_string(trkd_ctx_t *cx, const trkd_node_t *map, const char *key, int required,
                             const char *def, const char **out)
{
    const trkd_node_t *n = trkd_map_get(map, key);
    if (trkd_is_null(n)) {
        if (required)
            return trkd_fail_missing(cx, map, key);
        *out = def;
        return TRK_OK;
    }
    return trkd_node_string(cx, n, out);
}

trk_status_t trkd_get_bool(trkd_ctx_t *cx, const trkd_node_t *map, const char *key, int required, int def,
                           int *out)
{
    const trkd_node_t *n = trkd_map_get(map, key);
    if (trkd_is_null(n)) {
        if (required)
            return trkd_fail_missing(cx, map, key);
        *out = def;
        return TRK_OK;
    }
    return trkd_node_bool(cx, n, out);
}

trk_status_t trkd_get_node(trkd_ctx_t *cx, const trkd_node_t *map, const char *key, trkd_node_kind_t kind,
                           int required, const trkd_node_t **out)
{
    const trkd_node_t *n = trkd_map_get(map, key);
    *out = NULL;
    if (trkd_is_null(n)) {
        if (required)
            return trkd_fail_missing(cx, map, key);
        return TRK_OK;
    }
    if (n->kind != kind)
        return trkd_expect(cx, n, kind);
    *out = n;
    return TRK_OK;
}
