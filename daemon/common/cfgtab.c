/* The table-driven applier of cfgtab.h: one parse, one range check and one message per
 * row type, so every key of every section is refused in the same words. */
#include "cfgtab.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *trkd_cfg_words(const char *const *words, int quote, char *out, size_t cap)
{
    size_t n = 0, len = 0;
    const char *q = quote ? "`" : "";

    out[0] = '\0';
    while (words && words[n])
        n++;
    for (size_t i = 0; i < n && len < cap; i++) {
        const char *sep = i == 0 ? "" : i + 1 == n ? " or " : ", ";
        int w = snprintf(out + len, cap - len, "%s%s%s%s", sep, q, words[i], q);
        if (w < 0)
            break;
        len += (size_t)w;
    }
    return out;
}

const char *trkd_cfg_allowed(const trkd_cfg_row_t *row, char *out, size_t cap)
{
    const char *u = row->unit ? row->unit : "";
    const char *sp = row->unit ? " " : "";

    switch (row->type) {
    case TRKD_CFG_BOOL: snprintf(out, cap, "true or false"); break;
    case TRKD_CFG_INT:
    case TRKD_CFG_UINT:
        snprintf(out, cap, "an integer in [%lld, %lld]%s%s", (long long)row->min, (long long)row->max, sp, u);
        break;
    case TRKD_CFG_DOUBLE:
    case TRKD_CFG_MS:
        snprintf(out, cap, "a value in %c%g, %g]%s%s", (row->flags & TRKD_CFG_MIN_OPEN) ? '(' : '[', row->min,
                 row->max, sp, u);
        break;
    case TRKD_CFG_STRING:
    case TRKD_CFG_PATH: snprintf(out, cap, "a string"); break;
    case TRKD_CFG_SECTION: snprintf(out, cap, "a map"); break;
    default: trkd_cfg_words(row->words, 0, out, cap); break;
    }
    return out;
}

static const char *prv_kind(const trkd_node_t *n)
{
    return n->kind == TRKD_MAP ? "a map" : n->kind == TRKD_SEQ ? "a list" : "a scalar";
}

/* A quoted scalar that would be a number or a boolean without its quotes. */
static int prv_quoted_value(const trkd_node_t *n)
{
    char *end;
    if (!n->quoted)
        return 0;
    if (strcmp(n->text, "true") == 0 || strcmp(n->text, "false") == 0)
        return 1;
    (void)strtod(n->text, &end);
    return end != n->text && *end == '\0';
}

trk_status_t trkd_cfg_fail(trkd_ctx_t *cx, const trkd_cfg_row_t *row, const trkd_node_t *n)
{
    char allowed[256];

    trkd_cfg_allowed(row, allowed, sizeof allowed);
    if (n->kind != TRKD_SCALAR)
        return trkd_fail(cx, n, "expected %s, got %s", allowed, prv_kind(n));
    /* A number or a boolean in quotes is text: say so, or "got '5'" would puzzle. */
    if (prv_quoted_value(n))
        return trkd_fail(cx, n, "expected %s, got the string '%s'", allowed, n->text);
    return trkd_fail(cx, n, "expected %s, got '%s'", allowed, n->text);
}

/* Relative paths in a file are relative to the file's directory ("-" is stdout/stdin). */
void trkd_cfg_path(const char *file, const char *p, char *out, size_t cap)
{
    const char *slash = strrchr(file, '/');
    if (p[0] == '/' || p[0] == '\0' || strcmp(p, "-") == 0 || !slash)
        snprintf(out, cap, "%s", p);
    else
        snprintf(out, cap, "%.*s/%s", (int)(slash - file), file, p);
}

static void prv_store_int(void *field, size_t size, int is_signed, long long v)
{
    if (size == 8 && is_signed) {
        int64_t x = (int64_t)v;
        memcpy(field, &x, sizeof x);
    } else if (size == 8) {
        uint64_t x = (uint64_t)v;
        memcpy(field, &x, sizeof x);
    } else if (is_signed) {
        int32_t x = (int32_t)v;
        memcpy(field, &x, sizeof x);
    } else {
        uint32_t x = (uint32_t)v;
        memcpy(field, &x, sizeof x);
    }
}

static void prv_store_double(void *field, size_t size, double v)
{
    if (size == sizeof(float)) {
        float f = (float)v;
        memcpy(field, &f, sizeof f);
    } else {
        memcpy(field, &v, sizeof v);
    }
}

static void prv_store_ms(void *field, double s)
{
    unsigned ms = (unsigned)llround(s * 1000.0);
    memcpy(field, &ms, sizeof ms);
}

static int prv_in_range(const trkd_cfg_row_t *row, double v)
{
    int lo_ok = (row->flags & TRKD_CFG_MIN_OPEN) ? v > row->min : v >= row->min;
    return (lo_ok && v <= row->max) || ((row->flags & TRKD_CFG_DEF_OK) && v == row->def);
}

int trkd_cfg_number(const trkd_node_t *n, double *out)
{
    char *end;
    double v;
    if (n->kind != TRKD_SCALAR || n->quoted)
        return -1;
    errno = 0;
    v = strtod(n->text, &end);
    if (end == n->text || *end || errno == ERANGE || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

static int prv_integer(const trkd_node_t *n, long long *out)
{
    char *end;
    long long v;
    if (n->kind != TRKD_SCALAR || n->quoted)
        return 0;
    errno = 0;
    v = strtoll(n->text, &end, 10);
    if (end == n->text || *end || errno == ERANGE)
        return 0;
    *out = v;
    return 1;
}

static trk_status_t prv_string(trkd_ctx_t *cx, const trkd_cfg_row_t *row, const trkd_node_t *n, char *field)
{
    size_t max = row->max > 0 ? (size_t)row->max : row->size - 1;
    size_t len;

    if (n->kind != TRKD_SCALAR)
        return trkd_cfg_fail(cx, row, n);
    len = strlen(n->text);
    if (len > max)
        return trkd_fail(cx, n, "expected a string of at most %zu characters, got %zu characters", max, len);
    if (row->type == TRKD_CFG_PATH)
        trkd_cfg_path(cx->doc->name, n->text, field, row->size);
    else
        snprintf(field, row->size, "%s", n->text);
    return TRK_OK;
}

trk_status_t trkd_cfg_apply_value(trkd_ctx_t *cx, const trkd_cfg_row_t *row, const trkd_node_t *n, void *base)
{
    char *field = (char *)base + row->off;
    double d;
    long long i;

    switch (row->type) {
    case TRKD_CFG_BOOL:
        if (n->kind != TRKD_SCALAR || n->quoted ||
            (strcmp(n->text, "true") != 0 && strcmp(n->text, "false") != 0))
            return trkd_cfg_fail(cx, row, n);
        prv_store_int(field, row->size, 1, strcmp(n->text, "true") == 0);
        return TRK_OK;
    case TRKD_CFG_INT:
    case TRKD_CFG_UINT:
        if (!prv_integer(n, &i) || !prv_in_range(row, (double)i))
            return trkd_cfg_fail(cx, row, n);
        prv_store_int(field, row->size, row->type == TRKD_CFG_INT, i);
        return TRK_OK;
    case TRKD_CFG_DOUBLE:
    case TRKD_CFG_MS:
        if (trkd_cfg_number(n, &d) != 0 || !prv_in_range(row, d))
            return trkd_cfg_fail(cx, row, n);
        if (row->type == TRKD_CFG_MS)
            prv_store_ms(field, d);
        else
            prv_store_double(field, row->size, d);
        return TRK_OK;
    case TRKD_CFG_STRING:
    case TRKD_CFG_PATH: return prv_string(cx, row, n, field);
    case TRKD_CFG_ENUM:
        for (i = 0; n->kind == TRKD_SCALAR && row->words[i]; i++)
            if (strcmp(n->text, row->words[i]) == 0) {
                prv_store_int(field, row->size, 1, i);
                return TRK_OK;
            }
        return trkd_cfg_fail(cx, row, n);
    case TRKD_CFG_SECTION: return trkd_cfg_apply(cx, row->sub, n, field);
    case TRKD_CFG_CUSTOM: return row->fn(cx, n, base, row);
    }
    return trkd_cfg_fail(cx, row, n);
}

trk_status_t trkd_cfg_apply_row(trkd_ctx_t *cx, const trkd_cfg_row_t *row, const trkd_node_t *map, void *base)
{
    const trkd_node_t *n = trkd_map_get(map, row->key);

    if (trkd_is_null(n))
        return (row->flags & TRKD_CFG_REQUIRED) ? trkd_fail_missing(cx, map, row->key) : TRK_OK;
    return trkd_cfg_apply_value(cx, row, n, base);
}

/* "unknown key 'x' (known: a, b, c)" at the key's line, named by the section's path. */
static trk_status_t prv_unknown(trkd_ctx_t *cx, const trkd_cfg_table_t *t, const trkd_node_t *map, size_t i)
{
    char known[512];
    size_t len = 0;
    trkd_node_t at = *map;

    known[0] = '\0';
    for (size_t r = 0; r < t->n_rows && len < sizeof known; r++) {
        int w = snprintf(known + len, sizeof known - len, "%s%s", r ? ", " : "", t->rows[r].key);
        if (w < 0)
            break;
        len += (size_t)w;
    }
    at.line = map->items[i]->line;
    return trkd_fail(cx, &at, "unknown key '%s' (known: %s)", map->keys[i], known);
}

trk_status_t trkd_cfg_apply(trkd_ctx_t *cx, const trkd_cfg_table_t *t, const trkd_node_t *map, void *base)
{
    trk_status_t st;

    if ((st = trkd_expect(cx, map, TRKD_MAP)) != TRK_OK)
        return st;
    for (size_t i = 0; i < map->n; i++) {
        size_t r = 0;
        while (r < t->n_rows && strcmp(t->rows[r].key, map->keys[i]) != 0)
            r++;
        if (r == t->n_rows)
            return prv_unknown(cx, t, map, i);
    }
    for (size_t r = 0; r < t->n_rows; r++)
        if (t->rows[r].flags & TRKD_CFG_DEF_GIVEN)
            trkd_cfg_default_field(&t->rows[r], (char *)base + t->rows[r].off);
    if (t->line_off >= 0) {
        unsigned long line = map->line;
        memcpy((char *)base + t->line_off, &line, sizeof line);
    }
    for (size_t r = 0; r < t->n_rows; r++) {
        const trkd_cfg_row_t *row = &t->rows[r];
        const trkd_node_t *n = trkd_map_get(map, row->key);
        if (trkd_is_null(n)) {
            if (row->flags & TRKD_CFG_REQUIRED)
                return trkd_fail_missing(cx, map, row->key);
            continue;
        }
        if ((st = trkd_cfg_apply_value(cx, row, n, base)) != TRK_OK)
            return st;
    }
    return t->check ? t->check(cx, map, base) : TRK_OK;
}

void trkd_cfg_default_field(const trkd_cfg_row_t *row, void *field)
{
    switch (row->type) {
    case TRKD_CFG_BOOL:
    case TRKD_CFG_INT:
    case TRKD_CFG_ENUM: prv_store_int(field, row->size, 1, (long long)row->def); break;
    case TRKD_CFG_UINT: prv_store_int(field, row->size, 0, (long long)row->def); break;
    case TRKD_CFG_DOUBLE: prv_store_double(field, row->size, row->def); break;
    case TRKD_CFG_MS: prv_store_ms(field, row->def); break;
    case TRKD_CFG_STRING:
    case TRKD_CFG_PATH: snprintf(field, row->size, "%s", row->def_str ? row->def_str : ""); break;
    default: break;
    }
}

void trkd_cfg_defaults(const trkd_cfg_table_t *t, void *base)
{
    for (size_t r = 0; r < t->n_rows; r++) {
        const trkd_cfg_row_t *row = &t->rows[r];
        char *field = (char *)base + row->off;
        if (row->flags & (TRKD_CFG_NODEF | TRKD_CFG_DEF_GIVEN))
            continue;
        if (row->type == TRKD_CFG_SECTION)
            trkd_cfg_defaults(row->sub, field);
        else
            trkd_cfg_default_field(row, field);
    }
}
