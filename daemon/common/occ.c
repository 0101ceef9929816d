/* ROS map_server occupancy maps: YAML metadata + PGM image -> walkable bitmap. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cfgtab.h"
#include "doc.h"
#include "siteload.h"

typedef struct rd {
    const unsigned char *d;
    size_t len, at;
} rd_t;

static void prv_skip_ws(rd_t *r)
{
    while (r->at < r->len) {
        unsigned char c = r->d[r->at];
        if (c == '#') {
            while (r->at < r->len && r->d[r->at] != '\n')
                r->at++;
        } else if (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
            r->at++;
        } else {
            break;
        }
    }
}

static int prv_read_uint(rd_t *r, unsigned long *v)
{
    unsigned long x = 0;
    size_t start;
    prv_skip_ws(r);
    start = r->at;
    while (r->at < r->len && r->d[r->at] >= '0' && r->d[r->at] <= '9') {
        x = x * 10 + (unsigned long)(r->d[r->at] - '0');
        if (x > 100000000ul)
            return 0;
        r->at++;
    }
    *v = x;
    return r->at > start;
}

trk_status_t trkd_pgm_decode(const char *name, const unsigned char *data, size_t len, uint32_t *w,
                             uint32_t *h, uint8_t **pix, char *err, size_t errlen)
{
    rd_t r = {data, len, 2};
    unsigned long W, H, maxv;
    int ascii;
    size_t n, i;
    uint8_t *out;

    *pix = NULL;
    if (len < 2 || data[0] != 'P' || (data[1] != '5' && data[1] != '2')) {
        char m[3] = {0, 0, 0};
        m[0] = len > 0 && data[0] >= 32 && data[0] < 127 ? (char)data[0] : '?';
        m[1] = len > 1 && data[1] >= 32 && data[1] < 127 ? (char)data[1] : '?';
        snprintf(err, errlen, "%s: not a PGM file (magic '%s', expected 'P5' or 'P2')", name, m);
        return TRK_E_FORMAT;
    }
    ascii = data[1] == '2';
    if (!prv_read_uint(&r, &W) || !prv_read_uint(&r, &H) || !prv_read_uint(&r, &maxv)) {
        snprintf(err, errlen, "%s: bad PGM header (expected width, height and maxval)", name);
        return TRK_E_FORMAT;
    }
    if (W == 0 || H == 0 || W > 65536 || H > 65536) {
        snprintf(err, errlen, "%s: bad image size %lux%lu", name, W, H);
        return TRK_E_FORMAT;
    }
    if (maxv == 0 || maxv > 255) {
        snprintf(err, errlen, "%s: maxval %lu not supported (8-bit PGM only)", name, maxv);
        return TRK_E_FORMAT;
    }
    n = (size_t)W * H;
    out = malloc(n);
    if (!out) {
        snprintf(err, errlen, "%s: out of memory", name);
        return TRK_E_NOMEM;
    }
    if (ascii) {
        for (i = 0; i < n; i++) {
            unsigned long v;
            if (!prv_read_uint(&r, &v) || v > maxv) {
                snprintf(err, errlen, "%s: bad or missing pixel %zu of %zu", name, i, n);
                free(out);
                return TRK_E_FORMAT;
            }
            out[i] = (uint8_t)(v * 255 / maxv);
        }
    } else {
        /* Exactly one whitespace byte separates maxval from the raster. */
        if (r.at >= len ||
            !(data[r.at] == ' ' || data[r.at] == '\n' || data[r.at] == '\r' || data[r.at] == '\t')) {
            snprintf(err, errlen, "%s: bad PGM header (no whitespace after maxval)", name);
            free(out);
            return TRK_E_FORMAT;
        }
        r.at++;
        if (len - r.at < n) {
            snprintf(err, errlen, "%s: truncated pixel data: %zu of %zu bytes", name, len - r.at, n);
            free(out);
            return TRK_E_FORMAT;
        }
        for (i = 0; i < n; i++)
            out[i] = (uint8_t)((unsigned long)data[r.at + i] * 255 / maxv);
    }
    *w = (uint32_t)W;
    *h = (uint32_t)H;
    *pix = out;
    return TRK_OK;
}

#define TRY(x)                                                                                               \
    do {                                                                                                     \
        trk_status_t st_ = (x);                                                                              \
        if (st_ != TRK_OK)                                                                                   \
            goto fail;                                                                                       \
    } while (0)

/* The map's cell size, with the tables' parse and message. */
static const trkd_cfg_row_t k_res_row = {.key = "resolution",
                                         .type = TRKD_CFG_DOUBLE,
                                         .size = sizeof(double),
                                         .min = 0,
                                         .max = 100,
                                         .flags = TRKD_CFG_REQUIRED | TRKD_CFG_MIN_OPEN,
                                         .unit = "m"};

trk_status_t trkd_occ_load(const char *yaml_path, trk_occmap_t *occ, uint8_t **pixels, char *err,
                           size_t errlen)
{
    static const char *const keys[] = {"image",           "resolution",  "origin", "negate",
                                       "occupied_thresh", "free_thresh", "mode",   NULL};
    trkd_doc_t *doc = NULL;
    trkd_ctx_t cx;
    const trkd_node_t *root, *org;
    const char *image, *mode;
    double res, ox, oy, yaw, occ_t, free_t;
    int64_t negate;
    char *pgm_path = NULL, *slash;
    unsigned char *raw = NULL;
    size_t raw_len = 0;
    uint8_t *img = NULL, *walk = NULL;
    uint32_t w = 0, h = 0, row, col;
    trk_status_t st;

    *pixels = NULL;
    memset(occ, 0, sizeof *occ);
    st = trkd_doc_load(yaml_path, &doc, err, errlen);
    if (st != TRK_OK)
        return st;
    cx.doc = doc;
    cx.err = err;
    cx.errlen = errlen;
    root = doc->root;
    st = TRK_E_FORMAT;
    TRY(trkd_expect(&cx, root, TRKD_MAP));
    TRY(trkd_check_keys(&cx, root, keys));
    TRY(trkd_get_string(&cx, root, "image", 1, NULL, &image));
    TRY(trkd_cfg_apply_row(&cx, &k_res_row, root, &res));
    TRY(trkd_get_node(&cx, root, "origin", TRKD_SEQ, 1, &org));
    if (org->n != 3) {
        trkd_fail(&cx, org, "expected [x, y, yaw]");
        goto fail;
    }
    TRY(trkd_node_double(&cx, org->items[0], &ox));
    TRY(trkd_node_double(&cx, org->items[1], &oy));
    TRY(trkd_node_double(&cx, org->items[2], &yaw));
    if (fabs(yaw) > 1e-9) {
        trkd_fail(&cx, org->items[2], "rotated maps (yaw %g) are not supported", yaw);
        st = TRK_E_UNSUPPORTED;
        goto fail;
    }
    TRY(trkd_get_int(&cx, root, "negate", 0, 0, 1, 0, &negate));
    TRY(trkd_get_double(&cx, root, "occupied_thresh", 0, 0.65, &occ_t));
    TRY(trkd_get_double(&cx, root, "free_thresh", 0, 0.196, &free_t));
    if (!(free_t >= 0 && free_t <= occ_t && occ_t <= 1)) {
        trkd_fail(&cx, root, "need 0 <= free_thresh <= occupied_thresh <= 1");
        goto fail;
    }
    TRY(trkd_get_string(&cx, root, "mode", 0, "trinary", &mode));
    if (strcmp(mode, "trinary") != 0 && strcmp(mode, "scale") != 0) {
        trkd_fail(&cx, trkd_map_get(root, "mode"), "mode '%s' not supported (trinary, scale)", mode);
        st = TRK_E_UNSUPPORTED;
        goto fail;
    }
    pgm_path = malloc(strlen(yaml_path) + strlen(image) + 2);
    if (!pgm_path) {
        st = TRK_E_NOMEM;
        goto fail;
    }
    strcpy(pgm_path, yaml_path);
    slash = strrchr(pgm_path, '/');
    if (image[0] == '/' || !slash)
        strcpy(pgm_path, image);
    else
        strcpy(slash + 1, image);
    raw = (unsigned char *)trkd_read_file(pgm_path, &raw_len, err, errlen);
    if (!raw) {
        st = TRK_E_IO;
        goto fail;
    }
    st = trkd_pgm_decode(pgm_path, raw, raw_len, &w, &h, &img, err, errlen);
    if (st != TRK_OK)
        goto fail;
    walk = malloc((size_t)w * h);
    if (!walk) {
        st = TRK_E_NOMEM;
        goto fail;
    }
    for (row = 0; row < h; row++) {
        for (col = 0; col < w; col++) {
            double v = img[(size_t)(h - 1 - row) * w + col] / 255.0;
            double p = negate ? v : 1.0 - v;
            walk[(size_t)row * w + col] = p < free_t ? 1 : 0;
        }
    }
    occ->width = w;
    occ->height = h;
    occ->resolution_m = (float)res;
    occ->x0 = (float)ox;
    occ->y0 = (float)oy;
    occ->walkable = walk;
    *pixels = walk;
    walk = NULL;
    st = TRK_OK;
fail:
    free(walk);
    free(img);
    free(raw);
    free(pgm_path);
    trkd_doc_free(doc);
    return st;
}
