/* trkd-cfgdoc: prints trackd's config schema (config_tab.c, config.c) as the markdown
 * tables of docs/config.md, so the doc's keys, ranges and defaults are the parser's own.
 *
 *   trkd-cfgdoc                 every table, each between its markers
 *   trkd-cfgdoc --check FILE    exit 1 naming each marked block of FILE that differs
 *   trkd-cfgdoc --write FILE    rewrite the marked blocks of FILE in place
 *
 * A block is the text between "<!-- cfgdoc:NAME -->" and "<!-- /cfgdoc:NAME -->". */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "config_int.h"

typedef struct prv_buf {
    char *s;
    size_t len, cap;
} prv_buf_t;

static void prv_putn(prv_buf_t *b, const char *s, size_t n)
{
    if (b->len + n + 1 > b->cap) {
        size_t cap = (b->len + n + 1) * 2;
        char *p = realloc(b->s, cap);
        if (!p) {
            fprintf(stderr, "trkd-cfgdoc: out of memory\n");
            exit(2);
        }
        b->s = p;
        b->cap = cap;
    }
    memcpy(b->s + b->len, s, n);
    b->len += n;
    b->s[b->len] = '\0';
}

static void prv_put(prv_buf_t *b, const char *s)
{
    prv_putn(b, s, strlen(s));
}

static const char *prv_num(double v, char *out, size_t cap)
{
    snprintf(out, cap, "%.15g", v);
    return out;
}

/* The type column: what may be written, with its range and unit. */
static void prv_type(const trkd_cfg_row_t *r, char *out, size_t cap)
{
    char lo[32], hi[32], w[256];
    const char *sp = r->unit ? " " : "", *u = r->unit ? r->unit : "";

    if (r->doc_type) {
        snprintf(out, cap, "%s", r->doc_type);
        return;
    }
    prv_num(r->min, lo, sizeof lo);
    prv_num(r->max, hi, sizeof hi);
    switch (r->type) {
    case TRKD_CFG_BOOL: snprintf(out, cap, "bool"); break;
    case TRKD_CFG_INT:
    case TRKD_CFG_UINT: snprintf(out, cap, "integer, %s..%s%s%s", lo, hi, sp, u); break;
    case TRKD_CFG_DOUBLE:
    case TRKD_CFG_MS: snprintf(out, cap, "number, %s..%s%s%s", lo, hi, sp, u); break;
    case TRKD_CFG_STRING: snprintf(out, cap, "string"); break;
    case TRKD_CFG_PATH: snprintf(out, cap, "path"); break;
    case TRKD_CFG_SECTION: snprintf(out, cap, "map"); break;
    default: snprintf(out, cap, "%s", r->words ? trkd_cfg_words(r->words, 1, w, sizeof w) : ""); break;
    }
}

/* The default column: the value trkd_config_defaults() leaves in the field. */
static void prv_default(const trkd_cfg_row_t *r, const char *base, char *out, size_t cap)
{
    char given[TRKD_PATH_MAX];
    const char *f = base + r->off;
    const char *sp = r->unit ? " " : "", *u = r->unit ? r->unit : "";
    char num[32];
    int32_t i32;
    uint32_t u32;
    double d;
    float fl;

    if (r->doc_def || (r->flags & TRKD_CFG_REQUIRED)) {
        snprintf(out, cap, "%s", r->doc_def ? r->doc_def : "required");
        return;
    }
    /* A default that applies once the section is given is the row's, not the struct's. */
    if ((r->flags & TRKD_CFG_DEF_GIVEN) && r->size <= sizeof given) {
        trkd_cfg_default_field(r, given);
        f = given;
    }
    switch (r->type) {
    case TRKD_CFG_BOOL:
        memcpy(&i32, f, sizeof i32);
        snprintf(out, cap, "`%s`", i32 ? "true" : "false");
        break;
    case TRKD_CFG_INT:
        memcpy(&i32, f, sizeof i32);
        snprintf(out, cap, "%ld%s%s", (long)i32, sp, u);
        break;
    case TRKD_CFG_UINT:
        memcpy(&u32, f, sizeof u32);
        snprintf(out, cap, "%lu%s%s", (unsigned long)u32, sp, u);
        break;
    case TRKD_CFG_DOUBLE:
        if (r->size == sizeof fl) {
            memcpy(&fl, f, sizeof fl);
            d = fl;
        } else {
            memcpy(&d, f, sizeof d);
        }
        /* %g: a float default prints as the short decimal it was written as. */
        snprintf(out, cap, "%g%s%s", d, sp, u);
        break;
    case TRKD_CFG_MS:
        memcpy(&u32, f, sizeof u32);
        snprintf(out, cap, "%s%s%s", prv_num(u32 / 1000.0, num, sizeof num), sp, u);
        break;
    case TRKD_CFG_STRING:
    case TRKD_CFG_PATH:
        if (f[0])
            snprintf(out, cap, "`%s`", f);
        else
            snprintf(out, cap, "none");
        break;
    case TRKD_CFG_ENUM:
    case TRKD_CFG_CUSTOM: /* a custom row over one int field with words stores its index too */
        memcpy(&i32, f, sizeof i32);
        out[0] = '\0';
        for (int32_t k = 0; r->words && r->size == sizeof i32 && r->words[k]; k++)
            if (k == i32)
                snprintf(out, cap, "`%s`", r->words[k]);
        break;
    default: out[0] = '\0'; break;
    }
}

static void prv_rows(prv_buf_t *b, const trkd_cfg_table_t *t, const char *base, const char *prefix)
{
    char line[4096], type[512], def[TRKD_PATH_MAX + 16], key[128];

    for (size_t i = 0; i < t->n_rows; i++) {
        const trkd_cfg_row_t *r = &t->rows[i];
        snprintf(key, sizeof key, "%s%s", prefix, r->key);
        if (r->type == TRKD_CFG_SECTION && !r->sub->name) {
            char sub[sizeof key + 1];
            snprintf(sub, sizeof sub, "%s.", key);
            prv_rows(b, r->sub, base + r->off, sub);
            continue;
        }
        prv_type(r, type, sizeof type);
        prv_default(r, base, def, sizeof def);
        snprintf(line, sizeof line, "| `%s` | %s | %s | %s |\n", key, type, def, r->help ? r->help : "");
        prv_put(b, line);
    }
}

static void prv_table(prv_buf_t *b, const trkd_cfg_table_t *t, const void *base)
{
    prv_put(b, "| key | type | default | meaning |\n|---|---|---|---|\n");
    prv_rows(b, t, base, "");
}

/* Every named table, found by walking the sections from the top. */
typedef struct prv_named {
    const trkd_cfg_table_t *t;
    const char *base;
} prv_named_t;

static size_t prv_collect(const trkd_cfg_table_t *t, const char *base, prv_named_t *out, size_t n, size_t cap)
{
    if (t->name && n < cap)
        out[n++] = (prv_named_t){t, base};
    for (size_t i = 0; i < t->n_rows; i++)
        if (t->rows[i].type == TRKD_CFG_SECTION && t->rows[i].sub->name)
            n = prv_collect(t->rows[i].sub, base + t->rows[i].off, out, n, cap);
    return n;
}

/* The struct behind the list entries' tables: their defaults are all zero. */
static const char k_zero[4096];

static size_t prv_all(const trkd_config_t *c, prv_named_t *out, size_t cap)
{
    size_t n = prv_collect(&trkd_config_table, (const char *)c, out, 0, cap);
    const trkd_cfg_table_t *lists[] = {&trkd_config_source_table, &trkd_config_entity_table,
                                       &trkd_config_tag_table};
    for (size_t i = 0; i < sizeof lists / sizeof lists[0] && n < cap; i++)
        out[n++] = (prv_named_t){lists[i], k_zero};
    return n;
}

static char *prv_read(const char *path)
{
    char err[512];
    size_t len;
    char *s = trkd_read_file(path, &len, err, sizeof err);
    if (!s) {
        fprintf(stderr, "trkd-cfgdoc: %s\n", err);
        exit(2);
    }
    return s;
}

int main(int argc, char **argv)
{
    static trkd_config_t c;
    prv_named_t tabs[32];
    size_t n;
    prv_buf_t out = {NULL, 0, 0};
    int check = argc == 3 && strcmp(argv[1], "--check") == 0;
    int write = argc == 3 && strcmp(argv[1], "--write") == 0;
    char *doc, *p;
    int bad = 0;

    if (argc != 1 && !check && !write) {
        fprintf(stderr, "usage: trkd-cfgdoc [--check FILE | --write FILE]\n");
        return 2;
    }
    trkd_config_defaults(&c);
    n = prv_all(&c, tabs, sizeof tabs / sizeof tabs[0]);
    if (argc == 1) {
        for (size_t i = 0; i < n; i++) {
            printf("<!-- cfgdoc:%s -->\n", tabs[i].t->name);
            prv_table(&out, tabs[i].t, tabs[i].base);
            fputs(out.s, stdout);
            out.len = 0;
            printf("<!-- /cfgdoc:%s -->\n\n", tabs[i].t->name);
        }
        free(out.s);
        return 0;
    }
    doc = prv_read(argv[2]);
    p = doc;
    for (;;) {
        char open[96], close[96], name[64];
        char *a = strstr(p, "<!-- cfgdoc:"), *e, *z;
        size_t k;
        prv_buf_t gen = {NULL, 0, 0};
        if (!a)
            break;
        e = strstr(a, " -->");
        if (!e || (size_t)(e - a) - 12 >= sizeof name) {
            fprintf(stderr, "trkd-cfgdoc: %s: a cfgdoc marker without its end\n", argv[2]);
            return 2;
        }
        snprintf(name, sizeof name, "%.*s", (int)(e - a - 12), a + 12);
        snprintf(open, sizeof open, "<!-- cfgdoc:%s -->\n", name);
        snprintf(close, sizeof close, "<!-- /cfgdoc:%s -->", name);
        z = strstr(a, close);
        for (k = 0; k < n && strcmp(tabs[k].t->name, name) != 0; k++) {
        }
        if (!z || k == n || strncmp(a, open, strlen(open)) != 0) {
            fprintf(stderr, "trkd-cfgdoc: %s: block '%s' has no end marker or no table\n", argv[2], name);
            return 2;
        }
        prv_table(&gen, tabs[k].t, tabs[k].base);
        a += strlen(open);
        prv_putn(&out, p, (size_t)(a - p));
        if (((size_t)(z - a) != gen.len || memcmp(a, gen.s, gen.len) != 0) && ++bad && !write)
            fprintf(stderr,
                    "trkd-cfgdoc: %s: table '%s' is not what the schema gives (run trkd-cfgdoc --write %s)\n",
                    argv[2], name, argv[2]);
        prv_put(&out, gen.s);
        free(gen.s);
        p = z;
    }
    prv_put(&out, p);
    if (write && bad) { /* only a changed file is written */
        FILE *f = fopen(argv[2], "w");
        if (!f || fputs(out.s, f) == EOF || fclose(f) != 0) {
            fprintf(stderr, "trkd-cfgdoc: %s: cannot write\n", argv[2]);
            return 2;
        }
        bad = 0;
    }
    free(out.s);
    free(doc);
    return bad != 0;
}
