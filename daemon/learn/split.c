/* Training / held-back split of the collected measurements (see relearn.h). */
#include <stdlib.h>
#include <string.h>
#include "split.h"

typedef struct ord {
    const trk_meas_t *m;
    uint32_t arrival;
    uint32_t chunk;
    uint8_t valid;
} ord_t;

static int prv_cmp_ord(const void *a, const void *b)
{
    const ord_t *x = a, *y = b;
    if (x->m->entity != y->m->entity)
        return x->m->entity < y->m->entity ? -1 : 1;
    if (x->m->t != y->m->t)
        return x->m->t < y->m->t ? -1 : 1;
    return x->arrival < y->arrival ? -1 : (x->arrival > y->arrival);
}

void trkd_split_free(trkd_split_t *s)
{
    if (!s)
        return;
    free(s->train);
    free(s->valid);
    free(s->wt);
    free(s->wv);
    memset(s, 0, sizeof *s);
}

static void prv_add(trk_meas_t *arr, uint32_t *n, trk_learn_walk_t *w, uint32_t *nw, int new_walk,
                    const trk_meas_t *m)
{
    arr[*n] = *m;
    if (new_walk) {
        w[*nw].meas = &arr[*n];
        w[*nw].n = 0;
        (*nw)++;
    }
    w[*nw - 1].n++;
    (*n)++;
}

trk_status_t trkd_split_build(const trk_meas_t *const *src, uint32_t n, double chunk_s, double gap_s,
                              uint32_t every, trkd_split_t *out)
{
    ord_t *o;
    uint32_t i, chunk = 0, nt = 0, nv = 0, ct = 0, cv = 0;
    double t0 = 0.0;
    memset(out, 0, sizeof *out);
    if (n == 0)
        return TRK_OK;
    o = malloc((size_t)n * sizeof *o);
    if (!o)
        return TRK_E_NOMEM;
    for (i = 0; i < n; i++) {
        o[i].m = src[i];
        o[i].arrival = i;
    }
    qsort(o, n, sizeof *o, prv_cmp_ord);
    for (i = 0; i < n; i++) {
        int cut = i == 0 || o[i].m->entity != o[i - 1].m->entity || o[i].m->t - t0 >= chunk_s ||
                  o[i].m->t - o[i - 1].m->t > gap_s;
        if (cut && i) {
            chunk++;
        }
        if (cut) {
            t0 = o[i].m->t;
            if (every && chunk % every == every - 1)
                cv++;
            else
                ct++;
        }
        o[i].chunk = chunk;
        o[i].valid = every && chunk % every == every - 1;
        if (o[i].valid)
            nv++;
        else
            nt++;
    }
    out->train = malloc((size_t)(nt ? nt : 1) * sizeof *out->train);
    out->valid = malloc((size_t)(nv ? nv : 1) * sizeof *out->valid);
    out->wt = malloc((size_t)(ct ? ct : 1) * sizeof *out->wt);
    out->wv = malloc((size_t)(cv ? cv : 1) * sizeof *out->wv);
    if (!out->train || !out->valid || !out->wt || !out->wv) {
        free(o);
        trkd_split_free(out);
        return TRK_E_NOMEM;
    }
    for (i = 0; i < n; i++) {
        int new_walk = i == 0 || o[i].chunk != o[i - 1].chunk;
        if (o[i].valid)
            prv_add(out->valid, &out->n_valid, out->wv, &out->n_wv, new_walk, o[i].m);
        else
            prv_add(out->train, &out->n_train, out->wt, &out->n_wt, new_walk, o[i].m);
    }
    free(o);
    return TRK_OK;
}
