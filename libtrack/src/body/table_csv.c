/* CSV direction tables from a caller buffer (format: docs/body.md). Two passes over the text:
 * the first collects the azimuth and elevation axes, the second fills the grid, so no
 * memory beyond the caller's table is needed. Numbers are parsed here rather than with
 * strtod so the result does not depend on the C locale of the host program. */
#include <math.h>
#include <string.h>
#include "trk/body.h"

#define PRV_HEADER "azimuth_deg,elevation_deg,gain_db"
#define PRV_AXIS_EPS 1e-3f /* [deg] two axis values closer than this are the same */
#define PRV_DUP_EPS 0.05f  /* [dB] a repeated sample may differ by this much (export rounding) */

typedef struct prv_line {
    const char *p;
    size_t n;
    uint32_t no;
} prv_line_t;

typedef struct prv_cursor {
    const char *text;
    size_t len, pos;
    uint32_t no;
} prv_cursor_t;

/* ---- messages ---- */

static void prv_app(char *dst, const char *s)
{
    size_t n = strlen(dst), cap = sizeof(((trk_body_csv_err_t *)0)->msg);
    while (*s != '\0' && n + 1u < cap) {
        dst[n++] = *s++;
    }
    dst[n] = '\0';
}

/* Appends v with one decimal (enough for axis values in messages). */
static void prv_app_num(char *dst, float v)
{
    char buf[24];
    long t = (long)floorf(fabsf(v) * 10.0f + 0.5f);
    int i = (int)sizeof(buf) - 1;
    buf[i] = '\0';
    buf[--i] = (char)('0' + t % 10);
    buf[--i] = '.';
    t /= 10;
    do {
        buf[--i] = (char)('0' + t % 10);
        t /= 10;
    } while (t > 0 && i > 1);
    if (v < 0.0f) {
        buf[--i] = '-';
    }
    prv_app(dst, &buf[i]);
}

static trk_status_t prv_fail(trk_body_csv_err_t *err, trk_status_t st, uint32_t line, const char *what)
{
    if (err != NULL) {
        err->line = line;
        err->msg[0] = '\0';
        prv_app(err->msg, what);
    }
    return st;
}

/* ---- lexing ---- */

static int prv_next_line(prv_cursor_t *c, prv_line_t *l)
{
    size_t s;
    if (c->pos >= c->len) {
        return 0;
    }
    s = c->pos;
    while (c->pos < c->len && c->text[c->pos] != '\n') {
        c->pos++;
    }
    l->p = c->text + s;
    l->n = c->pos - s;
    if (c->pos < c->len) {
        c->pos++; /* the '\n' */
    }
    if (l->n > 0 && l->p[l->n - 1u] == '\r') {
        l->n--;
    }
    l->no = ++c->no;
    return 1;
}

static int prv_space(char ch)
{
    return ch == ' ' || ch == '\t';
}

static void prv_trim(const char **p, size_t *n)
{
    while (*n > 0 && prv_space(**p)) {
        (*p)++;
        (*n)--;
    }
    while (*n > 0 && prv_space((*p)[*n - 1u])) {
        (*n)--;
    }
}

/* A strict decimal number: [+-]digits[.digits][(e|E)[+-]digits], nothing else. */
static int prv_number(const char *p, size_t n, float *out)
{
    size_t i = 0;
    double v = 0.0, scale = 1.0;
    int neg = 0, digits = 0, eneg = 0;
    long ex = 0;
    if (i < n && (p[i] == '+' || p[i] == '-')) {
        neg = p[i] == '-';
        i++;
    }
    while (i < n && p[i] >= '0' && p[i] <= '9') {
        v = v * 10.0 + (double)(p[i++] - '0');
        digits++;
    }
    if (i < n && p[i] == '.') {
        i++;
        while (i < n && p[i] >= '0' && p[i] <= '9') {
            scale /= 10.0;
            v += (double)(p[i++] - '0') * scale;
            digits++;
        }
    }
    if (digits == 0) {
        return 0;
    }
    if (i < n && (p[i] == 'e' || p[i] == 'E')) {
        int ed = 0;
        i++;
        if (i < n && (p[i] == '+' || p[i] == '-')) {
            eneg = p[i] == '-';
            i++;
        }
        while (i < n && p[i] >= '0' && p[i] <= '9') {
            if (ex < 1000) {
                ex = ex * 10 + (p[i] - '0');
            }
            i++;
            ed++;
        }
        if (ed == 0) {
            return 0;
        }
    }
    if (i != n) {
        return 0;
    }
    v *= pow(10.0, (double)(eneg ? -ex : ex));
    if (neg) {
        v = -v;
    }
    if (!isfinite(v) || fabs(v) > 1e30) {
        return 0;
    }
    *out = (float)v;
    return 1;
}

static int prv_skip(const prv_line_t *l)
{
    const char *p = l->p;
    size_t n = l->n;
    prv_trim(&p, &n);
    return n == 0 || p[0] == '#';
}

static const char *const k_cols[3] = {"azimuth_deg", "elevation_deg", "gain_db"};

/* Splits a line into exactly three comma-separated fields, each trimmed. 0 if not three. */
static int prv_fields(const prv_line_t *l, const char *fp[3], size_t fn[3])
{
    const char *p = l->p, *end = l->p + l->n;
    uint32_t f;
    for (f = 0; f < 3; f++) {
        const char *q = p;
        while (q < end && *q != ',') {
            q++;
        }
        if ((f < 2 && q == end) || (f == 2 && q != end)) {
            return 0;
        }
        fp[f] = p;
        fn[f] = (size_t)(q - p);
        prv_trim(&fp[f], &fn[f]);
        p = q + 1;
    }
    return 1;
}

/* Parses a data row into its three numbers; on failure writes the message. */
static trk_status_t prv_row(const prv_line_t *l, float v[3], trk_body_csv_err_t *err)
{
    const char *fp[3];
    size_t fn[3];
    uint32_t f;
    if (!prv_fields(l, fp, fn)) {
        return prv_fail(err, TRK_E_FORMAT, l->no, "expected 3 comma-separated fields");
    }
    for (f = 0; f < 3; f++) {
        if (!prv_number(fp[f], fn[f], &v[f])) {
            char msg[64] = "";
            prv_app(msg, k_cols[f]);
            prv_app(msg, " is not a number");
            return prv_fail(err, TRK_E_FORMAT, l->no, msg);
        }
    }
    if (v[1] < -90.0f || v[1] > 90.0f) {
        return prv_fail(err, TRK_E_FORMAT, l->no, "elevation_deg out of [-90, 90]");
    }
    if (v[0] < -360.0f || v[0] > 360.0f) {
        return prv_fail(err, TRK_E_FORMAT, l->no, "azimuth_deg out of [-360, 360]");
    }
    v[0] = fmodf(v[0], 360.0f);
    if (v[0] < 0.0f) {
        v[0] += 360.0f;
    }
    if (v[0] > 360.0f - PRV_AXIS_EPS) {
        v[0] = 0.0f;
    }
    return TRK_OK;
}

/* Index of v in the sorted axis a[0..*n), inserting it if absent and there is room.
 * Returns the index, or -1 if the axis is full. */
static int prv_axis(float *a, uint32_t *n, uint32_t cap, float v)
{
    uint32_t i, k;
    for (i = 0; i < *n; i++) {
        if (fabsf(a[i] - v) < PRV_AXIS_EPS) {
            return (int)i;
        }
        if (a[i] > v) {
            break;
        }
    }
    if (*n >= cap) {
        return -1;
    }
    for (k = *n; k > i; k--) {
        a[k] = a[k - 1u];
    }
    a[i] = v;
    (*n)++;
    return (int)i;
}

static int prv_find(const float *a, uint32_t n, float v)
{
    uint32_t i;
    for (i = 0; i < n; i++) {
        if (fabsf(a[i] - v) < PRV_AXIS_EPS) {
            return (int)i;
        }
    }
    return -1;
}

/* 1 if the line is the header: the three column names, spaces around them allowed. */
static int prv_is_header(const prv_line_t *l)
{
    const char *fp[3];
    size_t fn[3];
    uint32_t f;
    if (!prv_fields(l, fp, fn)) {
        return 0;
    }
    for (f = 0; f < 3; f++) {
        if (fn[f] != strlen(k_cols[f]) || memcmp(fp[f], k_cols[f], fn[f]) != 0) {
            return 0;
        }
    }
    return 1;
}

/* Skips comments up to the header and checks it. Returns the status; the cursor is after it. */
static trk_status_t prv_header(prv_cursor_t *c, trk_body_csv_err_t *err)
{
    prv_line_t l;
    while (prv_next_line(c, &l)) {
        if (prv_skip(&l)) {
            continue;
        }
        if (!prv_is_header(&l)) {
            return prv_fail(err, TRK_E_FORMAT, l.no, "expected the header '" PRV_HEADER "'");
        }
        return TRK_OK;
    }
    return prv_fail(err, TRK_E_FORMAT, c->no, "no header '" PRV_HEADER "'");
}

trk_status_t trk_body_table_parse_csv(const char *text, size_t len, trk_body_table_t *t,
                                      trk_body_csv_err_t *err)
{
    float az[TRK_BODY_TABLE_MAX_AZ], v[3];
    uint32_t n_az = 0, n_el = 0, i, j, rows = 0;
    prv_cursor_t c;
    prv_line_t l;
    trk_status_t st;
    size_t body;
    uint32_t body_no;

    if (text == NULL || t == NULL) {
        return TRK_E_ARG;
    }
    if (err != NULL) {
        err->line = 0;
        err->msg[0] = '\0';
    }
    c.text = text;
    c.len = len;
    c.pos = 0;
    c.no = 0;
    st = prv_header(&c, err);
    if (st != TRK_OK) {
        return st;
    }
    body = c.pos;
    body_no = c.no;

    /* Pass 1: the axes. */
    while (prv_next_line(&c, &l)) {
        if (prv_skip(&l)) {
            continue;
        }
        st = prv_row(&l, v, err);
        if (st != TRK_OK) {
            return st;
        }
        if (prv_axis(az, &n_az, TRK_BODY_TABLE_MAX_AZ, v[0]) < 0) {
            return prv_fail(err, TRK_E_RANGE, l.no, "too many distinct azimuths (TRK_BODY_TABLE_MAX_AZ)");
        }
        if (prv_axis(t->el_deg, &n_el, TRK_BODY_TABLE_MAX_EL, v[1]) < 0) {
            return prv_fail(err, TRK_E_RANGE, l.no, "too many distinct elevations (TRK_BODY_TABLE_MAX_EL)");
        }
        rows++;
    }
    if (rows == 0) {
        return prv_fail(err, TRK_E_FORMAT, 0, "no data rows");
    }
    if (n_az < 4) {
        return prv_fail(err, TRK_E_FORMAT, 0, "fewer than 4 distinct azimuths");
    }
    for (i = 0; i < n_az; i++) {
        float want = 360.0f * (float)i / (float)n_az;
        if (fabsf(az[i] - want) > 0.01f) {
            char msg[96] = "azimuths must be uniform from 0: expected ";
            prv_app_num(msg, want);
            prv_app(msg, ", found ");
            prv_app_num(msg, az[i]);
            return prv_fail(err, TRK_E_FORMAT, 0, msg);
        }
    }
    t->n_az = (uint16_t)n_az;
    t->n_el = (uint16_t)n_el;
    for (i = 0; i < n_az * n_el; i++) {
        t->gain_db[i] = NAN;
    }

    /* Pass 2: the values. */
    c.pos = body;
    c.no = body_no;
    while (prv_next_line(&c, &l)) {
        float *slot;
        int ia, ie;
        if (prv_skip(&l)) {
            continue;
        }
        (void)prv_row(&l, v, err); /* valid: checked in pass 1 */
        ia = prv_find(az, n_az, v[0]);
        ie = prv_find(t->el_deg, n_el, v[1]);
        slot = &t->gain_db[(size_t)ie * n_az + (size_t)ia];
        if (isnan(*slot)) {
            *slot = v[2];
        } else if (fabsf(*slot - v[2]) > PRV_DUP_EPS) {
            return prv_fail(err, TRK_E_FORMAT, l.no,
                            "same azimuth and elevation as an earlier row, different gain");
        }
    }
    for (j = 0; j < n_el; j++) {
        for (i = 0; i < n_az; i++) {
            if (isnan(t->gain_db[(size_t)j * n_az + i])) {
                char msg[96] = "missing sample at azimuth_deg ";
                prv_app_num(msg, az[i]);
                prv_app(msg, ", elevation_deg ");
                prv_app_num(msg, t->el_deg[j]);
                return prv_fail(err, TRK_E_FORMAT, 0, msg);
            }
        }
    }
    return TRK_OK;
}
