/* See synth_site.h. Straightforward code for tests: clarity over speed, except the reach
 * table, which needs a bounded Dijkstra per cell to stay fast at 0.2 m. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <stdio.h>
#include "synth_site.h"

static const int k_dx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
static const int k_dy[8] = {0, 0, 1, -1, 1, -1, 1, -1};

int synth_crosses_wall(const synth_spec_t *spec, float ax, float ay, float bx, float by)
{
    uint32_t w;
    for (w = 0; w < spec->n_walls; w++) {
        const synth_wall_t *s = &spec->walls[w];
        if (s->y0 == s->y1) {
            float wy = s->y0, lo = fminf(s->x0, s->x1), hi = fmaxf(s->x0, s->x1), x;
            if ((ay - wy) * (by - wy) >= 0.0f)
                continue;
            x = ax + (bx - ax) * (wy - ay) / (by - ay);
            if (x >= lo - 1e-5f && x <= hi + 1e-5f)
                return 1;
        } else {
            float wx = s->x0, lo = fminf(s->y0, s->y1), hi = fmaxf(s->y0, s->y1), y;
            if ((ax - wx) * (bx - wx) >= 0.0f)
                continue;
            y = ay + (by - ay) * (wx - ax) / (bx - ax);
            if (y >= lo - 1e-5f && y <= hi + 1e-5f)
                return 1;
        }
    }
    return 0;
}

static uint32_t count_walls(const synth_spec_t *spec, float ax, float ay, float bx, float by)
{
    uint32_t w, n = 0;
    synth_spec_t one = *spec;
    for (w = 0; w < spec->n_walls; w++) {
        one.walls = &spec->walls[w];
        one.n_walls = 1;
        n += (uint32_t)synth_crosses_wall(&one, ax, ay, bx, by);
    }
    return n;
}

float synth_rss_dbm(const synth_site_t *s, uint32_t a, float x, float y)
{
    const synth_spec_t *sp = &s->spec;
    float dx = x - sp->ap_xy[a][0], dy = y - sp->ap_xy[a][1];
    float d = sqrtf(dx * dx + dy * dy + sp->ap_z * sp->ap_z);
    float pl = 40.05f + 20.0f * log10f(d < 0.1f ? 0.1f : d);
    pl += sp->wall_loss_db * (float)count_walls(sp, sp->ap_xy[a][0], sp->ap_xy[a][1], x, y);
    return -pl;
}

uint32_t synth_cell_at(const synth_site_t *s, float x, float y)
{
    long ix = (long)floorf(x / s->spec.pitch), iy = (long)floorf(y / s->spec.pitch);
    if (ix < 0)
        ix = 0;
    if (iy < 0)
        iy = 0;
    if (ix >= (long)s->nx)
        ix = (long)s->nx - 1;
    if (iy >= (long)s->ny)
        iy = (long)s->ny - 1;
    return (uint32_t)iy * s->nx + (uint32_t)ix;
}

int synth_reachable(const synth_site_t *s, uint32_t a, uint32_t b)
{
    uint32_t j;
    for (j = s->reach_off[a]; j < s->reach_off[a + 1]; j++) {
        if (s->reach_idx[j] == b)
            return 1;
    }
    return 0;
}

/* ---- bounded Dijkstra over the 8-connected grid ---- */
typedef struct {
    float d;
    uint32_t w;
} hent_t;

static void heap_push(hent_t *h, uint32_t *n, hent_t e)
{
    uint32_t i = (*n)++;
    while (i > 0) {
        uint32_t p = (i - 1) / 2;
        if (h[p].d <= e.d)
            break;
        h[i] = h[p];
        i = p;
    }
    h[i] = e;
}

static hent_t heap_pop(hent_t *h, uint32_t *n)
{
    hent_t top = h[0], last = h[--(*n)];
    uint32_t i = 0;
    for (;;) {
        uint32_t c = 2 * i + 1;
        if (c >= *n)
            break;
        if (c + 1 < *n && h[c + 1].d < h[c].d)
            c++;
        if (last.d <= h[c].d)
            break;
        h[i] = h[c];
        i = c;
    }
    h[i] = last;
    return top;
}

static int cmp_u32(const void *a, const void *b)
{
    uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return (x > y) - (x < y);
}

static int build_reach(synth_site_t *s)
{
    const synth_spec_t *sp = &s->spec;
    uint32_t n = s->nx * s->ny, c, cap = n * 16u, used = 0;
    int R = (int)ceilf(sp->step_m / sp->pitch) + 1, W = 2 * R + 1;
    uint8_t *blocked = calloc(n, 1);
    float *dist = malloc((size_t)W * W * sizeof(float));
    hent_t *heap = malloc((size_t)W * W * 8 * sizeof(hent_t));
    uint32_t *list = malloc((size_t)W * W * sizeof(uint32_t));
    s->reach_off = malloc((size_t)(n + 1) * sizeof(uint32_t));
    s->reach_idx = malloc((size_t)cap * sizeof(uint32_t));
    if (!blocked || !dist || !heap || !list || !s->reach_off || !s->reach_idx)
        return -1;
    for (c = 0; c < n; c++) {
        int k;
        for (k = 0; k < 8; k++) {
            int ix = (int)(c % s->nx) + k_dx[k], iy = (int)(c / s->nx) + k_dy[k];
            if (ix < 0 || iy < 0 || ix >= (int)s->nx || iy >= (int)s->ny ||
                synth_crosses_wall(sp, s->cells[c].x, s->cells[c].y, (float)(ix + 0.5) * sp->pitch,
                                   (float)(iy + 0.5) * sp->pitch)) {
                blocked[c] |= (uint8_t)(1u << k);
            }
        }
    }
    for (c = 0; c < n; c++) {
        int cx = (int)(c % s->nx), cy = (int)(c / s->nx), i;
        uint32_t hn = 0, nl = 0;
        hent_t e;
        for (i = 0; i < W * W; i++)
            dist[i] = INFINITY;
        e.d = 0.0f;
        e.w = (uint32_t)(R * W + R);
        dist[e.w] = 0.0f;
        heap_push(heap, &hn, e);
        while (hn > 0) {
            hent_t cur = heap_pop(heap, &hn);
            int wx = (int)(cur.w % (uint32_t)W), wy = (int)(cur.w / (uint32_t)W), k;
            uint32_t gc = (uint32_t)(cy + wy - R) * s->nx + (uint32_t)(cx + wx - R);
            if (cur.d > dist[cur.w])
                continue;
            list[nl++] = gc;
            for (k = 0; k < 8; k++) {
                int nx = wx + k_dx[k], ny = wy + k_dy[k];
                float nd = cur.d + sp->pitch * (k < 4 ? 1.0f : 1.41421356f);
                uint32_t nw;
                if (blocked[gc] & (1u << k))
                    continue;
                if (nx < 0 || ny < 0 || nx >= W || ny >= W)
                    continue;
                if (nd > sp->step_m + 1e-4f)
                    continue;
                nw = (uint32_t)(ny * W + nx);
                if (nd < dist[nw]) {
                    hent_t ne;
                    dist[nw] = nd;
                    ne.d = nd;
                    ne.w = nw;
                    heap_push(heap, &hn, ne);
                }
            }
        }
        qsort(list, nl, sizeof(uint32_t), cmp_u32);
        if (used + nl > cap) {
            uint32_t *grown;
            cap = (used + nl) * 2u;
            grown = realloc(s->reach_idx, (size_t)cap * sizeof(uint32_t));
            if (!grown)
                return -1;
            s->reach_idx = grown;
        }
        s->reach_off[c] = used;
        memcpy(s->reach_idx + used, list, nl * sizeof(uint32_t));
        used += nl;
    }
    s->reach_off[n] = used;
    free(blocked);
    free(dist);
    free(heap);
    free(list);
    return 0;
}

int synth_build(const synth_spec_t *spec, synth_site_t *s)
{
    uint32_t c, a, n;
    memset(s, 0, sizeof(*s));
    s->spec = *spec;
    s->nx = (uint32_t)floorf(spec->width / spec->pitch + 1e-4f);
    s->ny = (uint32_t)floorf(spec->height / spec->pitch + 1e-4f);
    n = s->nx * s->ny;
    s->cells = calloc(n, sizeof(trk_cell_t));
    s->aps = calloc(spec->n_aps, sizeof(trk_ap_t));
    s->rooms = calloc(spec->n_rooms ? spec->n_rooms : 1, sizeof(trk_room_t));
    s->rss = malloc((size_t)n * spec->n_aps * sizeof(int16_t));
    if (!s->cells || !s->aps || !s->rooms || !s->rss)
        return -1;
    for (c = 0; c < n; c++) {
        trk_cell_t *cl = &s->cells[c];
        cl->x = ((float)(c % s->nx) + 0.5f) * spec->pitch;
        cl->y = ((float)(c / s->nx) + 0.5f) * spec->pitch;
        cl->room = spec->room_of ? spec->room_of(cl->x, cl->y) : 0;
    }
    for (a = 0; a < (spec->n_rooms ? spec->n_rooms : 1u); a++) {
        snprintf(s->rooms[a].name, sizeof(s->rooms[a].name), "room%u", (unsigned)a);
    }
    for (a = 0; a < spec->n_aps; a++) {
        s->aps[a].id = 1000u + a;
        s->aps[a].x = spec->ap_xy[a][0];
        s->aps[a].y = spec->ap_xy[a][1];
        s->aps[a].z = spec->ap_z;
    }
    for (c = 0; c < n; c++) {
        for (a = 0; a < spec->n_aps; a++) {
            float v = synth_rss_dbm(s, a, s->cells[c].x, s->cells[c].y);
            s->rss[(size_t)c * spec->n_aps + a] = (int16_t)lrintf(v * (float)TRK_RSS_SCALE);
        }
    }
    if (build_reach(s) != 0)
        return -1;
    s->site.n_cells = n;
    s->site.n_aps = (uint16_t)spec->n_aps;
    s->site.n_rooms = spec->n_rooms ? spec->n_rooms : 1;
    s->site.n_floors = 1;
    s->site.cell_size_m = spec->pitch;
    s->site.step_m = spec->step_m;
    s->site.dt_s = spec->dt_s;
    s->site.cells = s->cells;
    s->site.aps = s->aps;
    s->site.rooms = s->rooms;
    s->site.rss = s->rss;
    s->site.reach_off = s->reach_off;
    s->site.reach_idx = s->reach_idx;
    return 0;
}

void synth_free(synth_site_t *s)
{
    free(s->cells);
    free(s->aps);
    free(s->rooms);
    free(s->rss);
    free(s->reach_off);
    free(s->reach_idx);
    memset(s, 0, sizeof(*s));
}

/* ---- the two standard sites ---- */
static const synth_wall_t k_test_walls[] = {{5.0f, 1.0f, 5.0f, 6.0f}};
static const float k_test_aps[6][2] = {{0.5f, 0.5f}, {9.5f, 0.7f}, {0.8f, 5.5f},
                                       {9.2f, 5.4f}, {3.1f, 3.3f}, {7.3f, 2.6f}};

static uint16_t test_room(float x, float y)
{
    (void)y;
    return x < 5.0f ? 0 : 1;
}

int synth_build_test_site(synth_site_t *out)
{
    synth_spec_t sp;
    memset(&sp, 0, sizeof(sp));
    sp.width = 10.0f;
    sp.height = 6.0f;
    sp.pitch = 1.0f;
    sp.step_m = 2.0f;
    sp.dt_s = 1.0f;
    sp.walls = k_test_walls;
    sp.n_walls = 1;
    sp.ap_xy = k_test_aps;
    sp.n_aps = 6;
    sp.ap_z = 1.0f;
    sp.wall_loss_db = 6.0f;
    sp.room_of = test_room;
    sp.n_rooms = 2;
    return synth_build(&sp, out);
}

#define OFFICE_ROOMS 15
static synth_wall_t g_office_walls[6 * OFFICE_ROOMS];
static float g_office_aps[57][2];

static uint16_t office_room(float x, float y)
{
    int i = (int)(x / 6.0f);
    if (i >= OFFICE_ROOMS)
        i = OFFICE_ROOMS - 1;
    if (y >= 6.0f && y < 8.0f)
        return 0;
    return (uint16_t)(y < 6.0f ? 1 + i : 1 + OFFICE_ROOMS + i);
}

int synth_build_office(float pitch, synth_site_t *out)
{
    synth_spec_t sp;
    uint32_t nw = 0, i;
    for (i = 0; i < OFFICE_ROOMS; i++) {
        float x0 = 6.0f * (float)i;
        /* corridor walls with a 2 m door at [x0 + 2, x0 + 4] */
        synth_wall_t a = {x0, 6.0f, x0 + 2.0f, 6.0f}, b = {x0 + 4.0f, 6.0f, x0 + 6.0f, 6.0f};
        synth_wall_t c = {x0, 8.0f, x0 + 2.0f, 8.0f}, d = {x0 + 4.0f, 8.0f, x0 + 6.0f, 8.0f};
        g_office_walls[nw++] = a;
        g_office_walls[nw++] = b;
        g_office_walls[nw++] = c;
        g_office_walls[nw++] = d;
    }
    for (i = 1; i < OFFICE_ROOMS; i++) {
        synth_wall_t s = {6.0f * (float)i, 0.0f, 6.0f * (float)i, 6.0f};
        synth_wall_t n = {6.0f * (float)i, 8.0f, 6.0f * (float)i, 17.0f};
        g_office_walls[nw++] = s;
        g_office_walls[nw++] = n;
    }
    for (i = 0; i < 57; i++) {
        static const float ys[3] = {3.0f, 7.0f, 12.5f};
        g_office_aps[i][0] = 2.4f + 4.8f * (float)(i / 3);
        g_office_aps[i][1] = ys[i % 3];
    }
    memset(&sp, 0, sizeof(sp));
    sp.width = 90.0f;
    sp.height = 17.0f;
    sp.pitch = pitch;
    sp.step_m = 2.0f;
    sp.dt_s = 1.0f;
    sp.walls = g_office_walls;
    sp.n_walls = nw;
    sp.ap_xy = (const float(*)[2])g_office_aps;
    sp.n_aps = 57;
    sp.ap_z = 1.0f;
    sp.wall_loss_db = 3.0f;
    sp.room_of = office_room;
    sp.n_rooms = 1 + 2 * OFFICE_ROOMS;
    return synth_build(&sp, out);
}
