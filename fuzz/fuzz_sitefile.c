/* libFuzzer target for the compiled site file loader (trk_sitefile_load()). A gateway may be
 * handed any file, so on arbitrary bytes the loader must never read outside the buffer, and a
 * site it accepts must be safe for every reader of its tables. Checks, beyond "no crash":
 *  - a refusal is one of the documented statuses;
 *  - an accepted site has every index in range and every name terminated (walked here, element by element, so ASan sees
 *    any table that extends past the buffer) and answers the site queries without error;
 *  - an accepted site writes back (trk_sitefile_write()) into a file that loads again with the
 *    same counts.
 * The CRC would make almost every mutation stop at TRK_E_CHECKSUM, so each input is tried a
 * second time with its CRC recomputed: that is how the fuzzer reaches the section checks.
 * Seeds (tests/adapters/corpus/sitefile/): tests/site/data/fuzz_seed_tiny.json compiled with
 * `track-site compile ... --cell 1` (as is, and with "dominant_path" as the model), the survey
 * test site (tests/site/data/survey_site.json, --cell 2), and truncations of the first. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "trk/sitefile.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check(int ok)
{
    if (!ok) {
        abort();
    }
}

static uint64_t le64(const uint8_t *p)
{
    uint64_t v = 0;
    int i;
    for (i = 7; i >= 0; i--) {
        v = (v << 8) | p[i];
    }
    return v;
}

/* Touching every element (and summing, so the reads are not optimised away). */
static uint32_t sum(const void *p, size_t bytes)
{
    const uint8_t *b = p;
    uint32_t s = 0;
    size_t i;
    for (i = 0; i < bytes; i++) {
        s += b[i];
    }
    return s;
}

/* every accepted name is a C string within its array (readers print them with %s) */
static void name_ok(const char *name)
{
    check(memchr(name, 0, TRK_NAME_MAX) != NULL);
}

static void poly_ok(const trk_plan_t *p, const trk_poly_t *g)
{
    check(g->count == 0 || (g->first <= p->n_verts && g->count <= p->n_verts - g->first));
    if (g->count) {
        (void)sum(p->verts + g->first, g->count * sizeof(trk_pt_t));
    }
}

static uint32_t walk(const trk_site_store_t *st)
{
    const trk_site_t *s = &st->site;
    const trk_plan_t *p = s->plan;
    uint32_t i, acc = 0, words = ((uint32_t)s->n_aps + 31u) / 32u + 1u;
    uint32_t mask[TRK_MAX_APS / 32 + 2];

    check(p == &st->plan && s->n_floors >= 1 && s->n_floors <= TRK_MAX_FLOORS);
    check(s->n_aps <= TRK_MAX_APS && s->n_rooms <= TRK_MAX_ROOMS);
    acc += sum(s->cells, (size_t)s->n_cells * sizeof(trk_cell_t));
    acc += sum(s->aps, (size_t)s->n_aps * sizeof(trk_ap_t));
    acc += sum(s->rooms, (size_t)s->n_rooms * sizeof(trk_room_t));
    acc += sum(s->rss, (size_t)s->n_cells * s->n_aps * sizeof(int16_t));
    acc += sum(s->reach_off, ((size_t)s->n_cells + 1) * sizeof(uint32_t));
    acc += sum(s->floors, (size_t)s->n_floors * sizeof(trk_floor_t));
    acc += sum(s->grid_map, (size_t)s->grid_map_len * sizeof(uint32_t));
    check(s->reach_off[0] == 0 && s->reach_off[s->n_cells] == s->n_reach);
    for (i = 0; i < s->n_cells; i++) {
        uint32_t k;
        check(s->reach_off[i] <= s->reach_off[i + 1]);
        check(s->cells[i].floor < s->n_floors);
        check(s->cells[i].room == TRK_ROOM_NONE || s->cells[i].room < s->n_rooms);
        for (k = s->reach_off[i]; k < s->reach_off[i + 1]; k++) {
            check(s->reach_idx[k] < s->n_cells);
        }
        /* the point query maps a cell centre to a cell (itself, or NONE for rounding) */
        k = trk_site_cell_at(s, s->cells[i].floor, s->cells[i].x, s->cells[i].y);
        check(k == TRK_CELL_NONE || k < s->n_cells);
    }
    for (i = 0; i < s->grid_map_len; i++) {
        check(s->grid_map[i] == TRK_CELL_NONE || s->grid_map[i] < s->n_cells);
    }
    for (i = 0; i < p->n_walls; i++) {
        check(p->walls[i].material < p->n_materials && p->walls[i].floor < s->n_floors);
    }
    for (i = 0; i < p->n_doors; i++) {
        check(p->doors[i].material < p->n_materials && p->doors[i].floor < s->n_floors);
    }
    for (i = 0; i < p->n_rooms; i++) {
        poly_ok(p, &p->rooms[i].poly);
        name_ok(p->rooms[i].name);
        name_ok(s->rooms[i].name);
    }
    for (i = 0; i < p->n_materials; i++) {
        name_ok(p->materials[i].name);
    }
    for (i = 0; i < p->n_obstacles; i++) {
        poly_ok(p, &p->obstacles[i]);
    }
    for (i = 0; i < s->n_floors; i++) {
        poly_ok(p, &s->floors[i].outline);
        name_ok(s->floors[i].name);
    }
    acc += sum(p->materials, (size_t)p->n_materials * sizeof(trk_material_t));
    acc += sum(p->apset_members, (size_t)p->n_apset_members * sizeof(uint16_t));
    for (i = 0; i < p->n_apsets; i++) {
        char name[TRK_NAME_MAX + 1];
        uint32_t n = 0;
        trk_status_t q;
        name_ok(p->apsets[i].name);
        check(p->apsets[i].first <= p->n_apset_members &&
              p->apsets[i].count <= p->n_apset_members - p->apsets[i].first);
        /* the stored name need not be terminated: the query gets a terminated copy */
        memcpy(name, p->apsets[i].name, TRK_NAME_MAX);
        name[TRK_NAME_MAX] = '\0';
        q = trk_site_apset_mask(s, name, mask, words, &n);
        check(q == TRK_OK || q == TRK_E_NOTFOUND);
        check(q != TRK_OK || n <= s->n_aps);
    }
    check(trk_site_apset_mask(s, "all", mask, words, NULL) == TRK_OK);
    if (st->aux.survey) {
        acc += sum(st->survey.pts, (size_t)st->survey.n_points * sizeof(trk_pt_t));
        acc += sum(st->survey.floors, st->survey.n_points);
        acc += sum(st->aux.resid, (size_t)st->survey.n_points * s->n_aps * sizeof(float));
    }
    if (st->aux.fit) {
        acc += sum(st->aux.fit, (size_t)s->n_aps * sizeof(trk_ap_fit_t));
    }
    if (st->aux.dp_labels) {
        acc += sum(st->aux.dp_labels,
                   (size_t)s->n_aps * st->aux.n_dp_nodes * TRK_DP_LAMBDAS * sizeof(trk_dp_label_t));
    }
    /* The point model reads geometry, fits, survey and labels: a few APs at a few points
     * (bounded, so one input stays fast with the dominant-path model). */
    for (i = 0; i < s->n_aps && i < 4u; i++) {
        uint32_t c;
        for (c = 0; c < s->n_cells && c < 3u; c++) {
            float rss = 0.0f;
            trk_status_t q =
                trk_site_model_rss(s, i, s->cells[c].x, s->cells[c].y, 1.0f, s->cells[c].floor, &rss);
            check(q == TRK_OK); /* ap and floor are in range, the plan is there */
        }
    }
    return acc;
}

static void round_trip(const trk_site_store_t *st)
{
    size_t n = 0, written = 0;
    uint64_t *out;
    trk_site_store_t again;
    trk_status_t q = trk_sitefile_size(&st->site, &n);

    if (q == TRK_E_RANGE) {
        return;
    }
    check(q == TRK_OK && n >= TRK_SITEFILE_HEADER_SIZE);
    out = malloc(n);
    check(out != NULL);
    check(trk_sitefile_write(&st->site, out, n, &written) == TRK_OK && written == n);
    check(trk_sitefile_load(out, n, &again) == TRK_OK);
    check(again.site.n_cells == st->site.n_cells && again.site.n_aps == st->site.n_aps &&
          again.site.n_reach == st->site.n_reach && again.plan.n_walls == st->plan.n_walls);
    free(out);
}

static void try_load(const uint8_t *buf, size_t size)
{
    trk_site_store_t st;
    trk_status_t q = trk_sitefile_load(buf, size, &st);

    if (q == TRK_OK) {
        (void)walk(&st);
        round_trip(&st);
    } else {
        check(q == TRK_E_FORMAT || q == TRK_E_VERSION || q == TRK_E_NOMEM || q == TRK_E_CHECKSUM);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* An exact-size heap copy: 8-byte aligned (the loader's contract), and ASan flags any
     * read one byte past the end. */
    uint8_t *buf = calloc(size ? size : 1, 1);
    uint64_t total;

    check(buf != NULL && ((uintptr_t)buf & 7u) == 0);
    if (size) {
        memcpy(buf, data, size);
    }
    try_load(buf, size);
    if (size >= TRK_SITEFILE_HEADER_SIZE) {
        total = le64(buf + 16);
        if (total >= 16 && total <= size) {
            uint32_t crc = trk_crc32(0, buf + 16, (size_t)total - 16);
            buf[12] = (uint8_t)crc;
            buf[13] = (uint8_t)(crc >> 8);
            buf[14] = (uint8_t)(crc >> 16);
            buf[15] = (uint8_t)(crc >> 24);
            try_load(buf, size);
        }
    }
    free(buf);
    return 0;
}
