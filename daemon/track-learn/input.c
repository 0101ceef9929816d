/* Frames from logs and captures through the project's adapters; window aggregation. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "capture.h"
#include "input.h"
#include "trka/adapter.h"

typedef struct sink {
    trkl_frames_t *fr;
    int64_t t_us; /* record time (captures), or INT64_MIN: use the frame's */
    uint32_t fixed_ap;
    int has_fixed_ap;
    int oom;
} sink_t;

static void prv_on_frame(void *user, const trka_frame_t *f)
{
    sink_t *s = user;
    trkl_frames_t *fr = s->fr;
    trkl_frame_t *e;
    if (!f->has_ap && !s->has_fixed_ap) {
        fr->no_ap++;
        return;
    }
    if (fr->n == fr->cap) {
        size_t cap = fr->cap ? fr->cap * 2 : 4096;
        trkl_frame_t *v = realloc(fr->v, cap * sizeof *v);
        if (!v) {
            s->oom = 1;
            return;
        }
        fr->v = v;
        fr->cap = cap;
    }
    e = &fr->v[fr->n++];
    e->tag = f->tag;
    e->t_us = s->t_us == INT64_MIN ? f->t : s->t_us;
    e->ap = f->has_ap ? f->ap : s->fixed_ap;
    e->rss = f->rssi_dbm;
    e->seq = f->has_seq ? (int16_t)f->seq : -1;
}

static trka_parser_t *prv_new_parser(const char *adapter, sink_t *s)
{
    const trka_adapter_t *a = trka_adapter_find(adapter);
    trka_parser_t *p;
    if (!a)
        return NULL;
    p = malloc(trka_parser_size());
    if (!p || trka_parser_init(p, a, prv_on_frame, s) != TRK_OK) {
        free(p);
        return NULL;
    }
    return p;
}

static void prv_count_bad(trkl_frames_t *fr, const trka_parser_t *p)
{
    trka_counters_t c;
    if (trka_parser_counters(p, &c) == TRK_OK)
        fr->bad += c.frames_bad;
}

trk_status_t trkl_read_log(const char *path, trkl_frames_t *fr, char *err, size_t errlen)
{
    FILE *f = fopen(path, "rb");
    sink_t s = {fr, INT64_MIN, 0, 0, 0};
    trka_parser_t *p;
    uint8_t buf[4096];
    size_t n;
    if (!f) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return TRK_E_IO;
    }
    p = prv_new_parser("csv", &s);
    if (!p) {
        fclose(f);
        snprintf(err, errlen, "csv adapter unavailable");
        return TRK_E_NOMEM;
    }
    while ((n = fread(buf, 1, sizeof buf, f)) > 0)
        (void)trka_parser_feed(p, buf, n);
    (void)trka_parser_finish(p);
    prv_count_bad(fr, p);
    free(p);
    fclose(f);
    if (s.oom) {
        snprintf(err, errlen, "%s: out of memory", path);
        return TRK_E_NOMEM;
    }
    return TRK_OK;
}

trk_status_t trkl_read_capture(const char *path, trkl_frames_t *fr, char *err, size_t errlen)
{
    trkd_capture_reader_t *r = calloc(1, sizeof *r);
    trkd_capture_rec_t *rec = calloc(1, sizeof *rec);
    trka_parser_t *p[TRKD_CAPTURE_MAX_SOURCES];
    sink_t s[TRKD_CAPTURE_MAX_SOURCES];
    trk_status_t st;
    unsigned i;
    memset(p, 0, sizeof p);
    if (!r || !rec) {
        free(r);
        free(rec);
        snprintf(err, errlen, "out of memory");
        return TRK_E_NOMEM;
    }
    st = trkd_capture_open(r, path, err, errlen);
    if (st != TRK_OK) {
        free(r);
        free(rec);
        return st;
    }
    for (i = 0; i < r->hdr.n_sources; i++) {
        const trkd_capture_source_t *src = &r->hdr.sources[i];
        s[i].fr = fr;
        s[i].t_us = 0;
        s[i].fixed_ap = src->ap;
        s[i].has_fixed_ap = src->has_ap;
        s[i].oom = 0;
        p[i] = prv_new_parser(src->adapter, &s[i]);
        if (!p[i])
            fprintf(stderr, "track-learn: %s: source %s: unknown adapter '%s', skipped\n", path, src->name,
                    src->adapter);
    }
    while ((st = trkd_capture_next(r, rec, err, errlen)) == TRK_OK) {
        if (rec->kind != TRKD_CAPTURE_DATA || rec->source >= r->hdr.n_sources || !p[rec->source])
            continue;
        s[rec->source].t_us = rec->t_us;
        (void)trka_parser_feed(p[rec->source], rec->data, rec->len);
    }
    for (i = 0; i < r->hdr.n_sources; i++)
        if (p[i]) {
            (void)trka_parser_finish(p[i]);
            prv_count_bad(fr, p[i]);
            if (s[i].oom)
                st = TRK_E_NOMEM;
            free(p[i]);
        }
    trkd_capture_close(r);
    free(r);
    free(rec);
    /* trkd_capture_next() ends with TRK_E_EMPTY at the end of the file. */
    return st == TRK_E_EMPTY ? TRK_OK : st;
}

static int prv_cmp_frame(const void *a, const void *b)
{
    const trkl_frame_t *x = a, *y = b;
    if (x->tag != y->tag)
        return x->tag < y->tag ? -1 : 1;
    return (x->t_us > y->t_us) - (x->t_us < y->t_us);
}

typedef struct apsum {
    uint32_t ap;
    uint32_t n;
    double sum;
} apsum_t;

#define WIN_APS 128

static void prv_emit(const apsum_t *a, uint32_t na, uint32_t entity, uint64_t tag, double t, trk_meas_t *m)
{
    uint32_t used = 0, k;
    uint8_t taken[WIN_APS];
    memset(taken, 0, sizeof taken);
    trk_meas_clear(m, entity, t);
    for (k = 0; k < TRK_MAX_MEAS_APS; k++) {
        uint32_t i, best = UINT32_MAX;
        for (i = 0; i < na; i++)
            if (!taken[i] && (best == UINT32_MAX || a[i].sum / a[i].n > a[best].sum / a[best].n))
                best = i;
        if (best == UINT32_MAX)
            break;
        taken[best] = 1;
        (void)trk_meas_add(m, 0, tag, a[best].ap, (float)(a[best].sum / a[best].n));
        used++;
    }
    (void)used;
}

size_t trkl_merge_copies(trkl_frames_t *fr, int64_t gap_us)
{
    struct {
        uint32_t ap;
        size_t at;
    } last[WIN_APS];
    size_t i, w = 0;
    uint32_t nl = 0;
    if (fr->n == 0)
        return 0;
    qsort(fr->v, fr->n, sizeof *fr->v, prv_cmp_frame);
    for (i = 0; i < fr->n; i++) {
        trkl_frame_t f = fr->v[i];
        uint32_t k;
        if (i > 0 && f.tag != fr->v[i - 1].tag)
            nl = 0; /* frames are grouped by tag: a new tag starts a new table */
        for (k = 0; k < nl && last[k].ap != f.ap; k++)
            ;
        if (k < nl) {
            trkl_frame_t *p = &fr->v[last[k].at];
            int64_t dt = f.t_us - p->t_us;
            int same = (f.seq >= 0 && p->seq >= 0) ? f.seq == p->seq : (dt < 0 ? -dt : dt) <= gap_us;
            if (same) {
                if (f.rss > p->rss)
                    p->rss = f.rss;
                continue;
            }
        } else if (nl < WIN_APS) {
            last[nl].ap = f.ap;
            nl++;
        } else {
            fr->v[w++] = f; /* more APs than the table: kept as they are */
            continue;
        }
        last[k].at = w;
        fr->v[w++] = f;
    }
    i = fr->n - w;
    fr->n = w;
    return i;
}

trk_status_t trkl_aggregate(trkl_frames_t *fr, double window_s, trk_meas_t **out, size_t *n, uint32_t *n_tags)
{
    trk_meas_t *m;
    apsum_t a[WIN_APS];
    size_t i, cnt = 0;
    uint32_t na = 0, entity = 0;
    int64_t win = 0, w_us = (int64_t)llround(window_s * 1e6);
    *out = NULL;
    *n = 0;
    *n_tags = 0;
    if (fr->n == 0)
        return TRK_OK;
    if (w_us <= 0)
        return TRK_E_ARG;
    qsort(fr->v, fr->n, sizeof *fr->v, prv_cmp_frame);
    /* Upper bound: one measurement per frame. */
    m = malloc(fr->n * sizeof *m);
    if (!m)
        return TRK_E_NOMEM;
    for (i = 0; i <= fr->n; i++) {
        const trkl_frame_t *f = i < fr->n ? &fr->v[i] : NULL;
        int64_t w = f ? (f->t_us >= 0 ? f->t_us / w_us : -((-f->t_us + w_us - 1) / w_us)) : 0;
        int new_tag = i == 0 || !f || f->tag != fr->v[i - 1].tag;
        if (i > 0 && (new_tag || w != win) && na) {
            prv_emit(a, na, entity, fr->v[i - 1].tag, ((double)win + 0.5) * (double)w_us / 1e6, &m[cnt++]);
            na = 0;
        }
        if (!f)
            break;
        if (new_tag && i > 0)
            entity++;
        win = w;
        {
            uint32_t k;
            for (k = 0; k < na && a[k].ap != f->ap; k++)
                ;
            if (k == na) {
                if (na == WIN_APS)
                    continue;
                a[na].ap = f->ap;
                a[na].n = 0;
                a[na].sum = 0.0;
                na++;
            }
            a[k].n++;
            a[k].sum += f->rss;
        }
    }
    *out = m;
    *n = cnt;
    *n_tags = entity + 1;
    return TRK_OK;
}

void trkl_frames_free(trkl_frames_t *fr)
{
    free(fr->v);
    memset(fr, 0, sizeof *fr);
}
