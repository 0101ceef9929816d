/* Per-AP last-heard table for the live map: see webaps.h. */
#include "webaps.h"

#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "json.h"

/* Longest entry: {"id":4294967295,"last":<time>,"frames":<u64>}, plus a comma. */
#define ENTRY_MAX (40 + 2 * TRKD_JSON_NUM_MAX)

static int prv_cmp(const void *x, const void *y)
{
    uint32_t a = *(const uint32_t *)x, b = *(const uint32_t *)y;

    return a < b ? -1 : a > b;
}

trk_status_t trkd_webaps_init(trkd_webaps_t *a, const uint32_t *ids, size_t n)
{
    size_t i, k = 0;

    if (a == NULL || (ids == NULL && n > 0))
        return TRK_E_ARG;
    memset(a, 0, sizeof *a);
    a->now_us = a->sent_us = INT64_MIN;
    a->json_cap = 64 + TRKD_JSON_NUM_MAX + (n + 1) * ENTRY_MAX;
    a->ids = malloc((n + 1) * sizeof *a->ids);
    a->last_us = malloc((n + 1) * sizeof *a->last_us);
    a->frames = calloc(n + 1, sizeof *a->frames);
    a->json = malloc(a->json_cap);
    if (a->ids == NULL || a->last_us == NULL || a->frames == NULL || a->json == NULL) {
        trkd_webaps_free(a);
        return TRK_E_NOMEM;
    }
    if (n > 0)
        memcpy(a->ids, ids, n * sizeof *ids);
    qsort(a->ids, n, sizeof *a->ids, prv_cmp);
    for (i = 0; i < n; i++)
        if (k == 0 || a->ids[k - 1] != a->ids[i])
            a->ids[k++] = a->ids[i];
    a->n = k;
    for (i = 0; i < k; i++)
        a->last_us[i] = INT64_MIN;
    return TRK_OK;
}

void trkd_webaps_free(trkd_webaps_t *a)
{
    if (a == NULL)
        return;
    free(a->ids);
    free(a->last_us);
    free(a->frames);
    free(a->json);
    memset(a, 0, sizeof *a);
}

int trkd_webaps_heard(trkd_webaps_t *a, uint32_t ap, int64_t t_us)
{
    const uint32_t *p;
    size_t i;

    if (a == NULL || a->n == 0)
        return 0;
    p = bsearch(&ap, a->ids, a->n, sizeof *a->ids, prv_cmp);
    if (p == NULL)
        return 0;
    i = (size_t)(p - a->ids);
    a->frames[i]++;
    if (t_us > a->last_us[i])
        a->last_us[i] = t_us;
    if (t_us > a->now_us)
        a->now_us = t_us;
    if (a->sent_us != INT64_MIN && a->now_us - a->sent_us < 1000000)
        return 0;
    a->sent_us = a->now_us;
    return 1;
}

size_t trkd_webaps_json(trkd_webaps_t *a)
{
    char t[TRKD_JSON_NUM_MAX];
    size_t len, i;
    int n;

    if (a == NULL || a->json == NULL)
        return 0;
    n = snprintf(a->json, a->json_cap, "{\"class\":\"APS\"");
    len = (size_t)n;
    if (a->now_us != INT64_MIN) {
        trkd_json_time_text(a->now_us, t, sizeof t);
        len += (size_t)snprintf(a->json + len, a->json_cap - len, ",\"t\":%s", t);
    }
    len += (size_t)snprintf(a->json + len, a->json_cap - len, ",\"aps\":[");
    for (i = 0; i < a->n && len < a->json_cap; i++) {
        n = snprintf(a->json + len, a->json_cap - len, "%s{\"id\":%" PRIu32, i ? "," : "", a->ids[i]);
        len += (size_t)n;
        if (a->last_us[i] != INT64_MIN && len < a->json_cap) {
            trkd_json_time_text(a->last_us[i], t, sizeof t);
            len += (size_t)snprintf(a->json + len, a->json_cap - len, ",\"last\":%s", t);
        }
        if (len < a->json_cap)
            len +=
                (size_t)snprintf(a->json + len, a->json_cap - len, ",\"frames\":%" PRIu64 "}", a->frames[i]);
    }
    if (len < a->json_cap)
        len += (size_t)snprintf(a->json + len, a->json_cap - len, "]}");
    return len < a->json_cap ? len : 0;
}
