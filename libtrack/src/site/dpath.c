/* Dominant path (WHIPP-like) search over door nodes.
 *
 * Path loss of a path = PL0 + 10 gamma log10(length) + additive losses (walls, doors,
 * interactions). The log term is concave in the length, so the optimum over all paths is a
 * vertex of the lower convex hull of their (length, additive) pairs, and every such vertex
 * minimises additive + lambda * length for some lambda >= 0. A Dijkstra per lambda (the sweep
 * of trk__dp_lambda()) therefore finds the true minimum up to the sweep's resolution, which a
 * single Dijkstra on loss cannot (docs/site.md). The search state is (node,
 * predecessor) so the interaction loss of every turn is exact. */
#include <math.h>
#include <string.h>
#include "site_int.h"

#define NOT_IN_HEAP 0xFFFFFFFFu
/* Up to this many door nodes the turn losses are tabulated (n^3 floats, 1 MiB at 64). */
#define TURN_MAX 64u
#define DONE 0xFFFFFFFEu

typedef struct dp_ws {
    uint32_t n;             /* door nodes */
    float *leg_loss;        /* [n*n] loss of the leg i->j, excluding doors i and j; <0: other floor */
    float *leg_len;         /* [n*n] */
    float *ap_loss;         /* [n] */
    float *turn;            /* [n*n*n] interaction pred->node->next, or NULL (n > TURN_MAX) */
    float *ap_turn;         /* [n*n] interaction AP->node->next for the current AP */
    float *key, *add, *len; /* [S] */
    uint32_t *heap, *pos;   /* [S] */
    uint32_t heap_n;
} dp_ws_t;

size_t trk__dp_ws_bytes(const trk_plan_t *p)
{
    size_t n = p->n_doors, s = n * (n + 1), t = 0;
    trk_size_add(&t, n * n, sizeof(float));
    trk_size_add(&t, n * n, sizeof(float));
    trk_size_add(&t, n, sizeof(float));
    trk_size_add(&t, s, sizeof(float));
    trk_size_add(&t, s, sizeof(float));
    trk_size_add(&t, s, sizeof(float));
    trk_size_add(&t, s, sizeof(uint32_t));
    trk_size_add(&t, s, sizeof(uint32_t));
    trk_size_add(&t, n * n, sizeof(float));
    if (n <= TURN_MAX)
        trk_size_add(&t, n * n * n, sizeof(float));
    return t;
}

static void prv_heap_swap(dp_ws_t *w, uint32_t i, uint32_t j)
{
    uint32_t a = w->heap[i], b = w->heap[j];
    w->heap[i] = b;
    w->heap[j] = a;
    w->pos[b] = i;
    w->pos[a] = j;
}

static void prv_heap_up(dp_ws_t *w, uint32_t i)
{
    while (i > 0) {
        uint32_t par = (i - 1) / 2;
        if (w->key[w->heap[par]] <= w->key[w->heap[i]])
            break;
        prv_heap_swap(w, i, par);
        i = par;
    }
}

static void prv_heap_down(dp_ws_t *w, uint32_t i)
{
    for (;;) {
        uint32_t l = 2 * i + 1, r = l + 1, m = i;
        if (l < w->heap_n && w->key[w->heap[l]] < w->key[w->heap[m]])
            m = l;
        if (r < w->heap_n && w->key[w->heap[r]] < w->key[w->heap[m]])
            m = r;
        if (m == i)
            break;
        prv_heap_swap(w, i, m);
        i = m;
    }
}

static void prv_heap_push_or_decrease(dp_ws_t *w, uint32_t s)
{
    if (w->pos[s] == NOT_IN_HEAP) {
        w->heap[w->heap_n] = s;
        w->pos[s] = w->heap_n;
        w->heap_n++;
    }
    prv_heap_up(w, w->pos[s]);
}

static uint32_t prv_heap_pop(dp_ws_t *w)
{
    uint32_t s = w->heap[0];
    w->heap_n--;
    if (w->heap_n > 0) {
        prv_heap_swap(w, 0, w->heap_n);
        prv_heap_down(w, 0);
    }
    w->pos[s] = DONE;
    return s;
}

static void prv_unit(float dx, float dy, float *ux, float *uy)
{
    double l = sqrt((double)dx * dx + (double)dy * dy);
    if (l < 1e-9) {
        *ux = 1.0f;
        *uy = 0.0f;
        return;
    }
    *ux = (float)(dx / l);
    *uy = (float)(dy / l);
}

/* out[m] = interaction at node for the turn from (from -> node) to (node -> door m). */
static void prv_turn_row(const trk_plan_t *p, float *out, trk_pt_t from, uint32_t node)
{
    trk_pt_t b = trk__door_mid(&p->doors[node]);
    float inx, iny, ox, oy;
    uint32_t m;
    prv_unit(b.x - from.x, b.y - from.y, &inx, &iny);
    for (m = 0; m < p->n_doors; m++) {
        trk_pt_t c = trk__door_mid(&p->doors[m]);
        prv_unit(c.x - b.x, c.y - b.y, &ox, &oy);
        out[m] = trk__interaction(&p->radio, inx, iny, ox, oy);
    }
}

static void prv_run_lambda(const trk_plan_t *p, const trk_ap_t *ap, dp_ws_t *w, float lambda,
                           trk_dp_label_t *out, uint32_t k)
{
    const trk_radio_params_t *r = &p->radio;
    uint32_t n = w->n, np1 = n + 1, s, i, m;
    size_t S = (size_t)n * np1;

    for (s = 0; s < S; s++) {
        w->key[s] = INFINITY;
        w->pos[s] = NOT_IN_HEAP;
    }
    w->heap_n = 0;
    for (i = 0; i < n; i++) {
        trk_pt_t mi;
        float dx, dy;
        if (w->ap_loss[i] < 0.0f)
            continue;
        mi = trk__door_mid(&p->doors[i]);
        dx = mi.x - ap->x;
        dy = mi.y - ap->y;
        s = i * np1 + n;
        w->len[s] = (float)sqrt((double)dx * dx + (double)dy * dy);
        w->add[s] = w->ap_loss[i] + p->materials[p->doors[i].material].loss_db;
        w->key[s] = w->add[s] + lambda * w->len[s];
        prv_heap_push_or_decrease(w, s);
    }
    while (w->heap_n > 0) {
        uint32_t cur = prv_heap_pop(w), node = cur / np1, pred = cur % np1;
        trk_pt_t a, b;
        float inx, iny;
        trk_dp_label_t *lb = &out[(size_t)node * TRK_DP_LAMBDAS + k];

        b = trk__door_mid(&p->doors[node]);
        if (pred == n) {
            a.x = ap->x;
            a.y = ap->y;
        } else {
            a = trk__door_mid(&p->doors[pred]);
        }
        prv_unit(b.x - a.x, b.y - a.y, &inx, &iny);
        /* The first state popped for a node is its best label for this lambda. */
        if (lb->len_m < 0.0f) {
            lb->len_m = w->len[cur];
            lb->add_db = w->add[cur];
            lb->dir_x = inx;
            lb->dir_y = iny;
        }
        for (m = 0; m < n; m++) {
            float ll = w->leg_loss[(size_t)node * n + m], ox, oy, nadd, nlen, nkey;
            uint32_t ns;
            trk_pt_t c;
            if (m == node || ll < 0.0f)
                continue;
            ns = m * np1 + node;
            if (w->pos[ns] == DONE)
                continue;
            if (pred == n) {
                nadd = w->ap_turn[(size_t)node * n + m];
            } else if (w->turn) {
                nadd = w->turn[((size_t)pred * n + node) * n + m];
            } else {
                c = trk__door_mid(&p->doors[m]);
                prv_unit(c.x - b.x, c.y - b.y, &ox, &oy);
                nadd = trk__interaction(r, inx, iny, ox, oy);
            }
            nadd += w->add[cur] + ll + p->materials[p->doors[m].material].loss_db;
            nlen = w->len[cur] + w->leg_len[(size_t)node * n + m];
            nkey = nadd + lambda * nlen;
            if (nkey < w->key[ns]) {
                w->key[ns] = nkey;
                w->add[ns] = nadd;
                w->len[ns] = nlen;
                prv_heap_push_or_decrease(w, ns);
            }
        }
    }
}

trk_status_t trk__dp_build(const trk_plan_t *p, trk_dp_label_t *labels, void *ws)
{
    dp_ws_t w;
    unsigned char *b = (unsigned char *)ws;
    uint32_t n = p->n_doors, i, j, a, k;
    size_t S = (size_t)n * (n + 1), off = 0;

#define TAKE(ptr, type, cnt)                                                                                 \
    do {                                                                                                     \
        ptr = (type *)(void *)(b + off);                                                                     \
        off += (((cnt) * sizeof(type)) + 7u) & ~(size_t)7u;                                                  \
    } while (0)
    w.n = n;
    TAKE(w.leg_loss, float, (size_t)n *n);
    TAKE(w.leg_len, float, (size_t)n *n);
    TAKE(w.ap_loss, float, (size_t)n);
    TAKE(w.key, float, S);
    TAKE(w.add, float, S);
    TAKE(w.len, float, S);
    TAKE(w.heap, uint32_t, S);
    TAKE(w.pos, uint32_t, S);
    TAKE(w.ap_turn, float, (size_t)n *n);
    w.turn = NULL;
    if (n <= TURN_MAX)
        TAKE(w.turn, float, (size_t)n *n *n);
#undef TAKE
    for (i = 0; i < n; i++) {
        trk_pt_t mi = trk__door_mid(&p->doors[i]);
        for (j = 0; j < n; j++) {
            trk_pt_t mj = trk__door_mid(&p->doors[j]);
            size_t ij = (size_t)i * n + j;
            if (i == j || p->doors[i].floor != p->doors[j].floor) {
                w.leg_loss[ij] = -1.0f;
                w.leg_len[ij] = 0.0f;
                continue;
            }
            if (j < i) {
                w.leg_loss[ij] = w.leg_loss[(size_t)j * n + i];
                w.leg_len[ij] = w.leg_len[(size_t)j * n + i];
                continue;
            }
            w.leg_loss[ij] = trk__segment_loss(p, p->doors[i].floor, &mi, &mj, i, j);
            w.leg_len[ij] = trk_pt_dist(&mi, &mj);
        }
    }
    if (w.turn) {
        for (i = 0; i < n; i++)     /* pred */
            for (j = 0; j < n; j++) /* node */
                prv_turn_row(p, &w.turn[((size_t)i * n + j) * n], trk__door_mid(&p->doors[i]), j);
    }
    for (a = 0; a < p->n_aps; a++) {
        const trk_ap_t *ap = &p->aps[a];
        trk_dp_label_t *out = &labels[(size_t)a * n * TRK_DP_LAMBDAS];
        trk_pt_t apt;
        apt.x = ap->x;
        apt.y = ap->y;
        for (i = 0; i < n * TRK_DP_LAMBDAS; i++) {
            out[i].len_m = -1.0f;
            out[i].add_db = 0.0f;
            out[i].dir_x = 1.0f;
            out[i].dir_y = 0.0f;
        }
        for (i = 0; i < n; i++) {
            trk_pt_t mi = trk__door_mid(&p->doors[i]);
            w.ap_loss[i] = p->doors[i].floor == ap->floor
                               ? trk__segment_loss(p, ap->floor, &apt, &mi, i, TRK_NO_DOOR)
                               : -1.0f;
        }
        for (j = 0; j < n; j++)
            prv_turn_row(p, &w.ap_turn[(size_t)j * n], apt, j);
        for (k = 0; k < TRK_DP_LAMBDAS; k++)
            prv_run_lambda(p, ap, &w, trk__dp_lambda(&p->radio, k), out, k);
    }
    return TRK_OK;
}
