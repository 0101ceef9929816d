/* One SSE client's bounded output: see websse.h. */
#include "websse.h"

#include <stdlib.h>
#include <string.h>

trk_status_t trkd_websse_init(trkd_websse_t *c, size_t cap)
{
    if (c == NULL || cap == 0)
        return TRK_E_ARG;
    memset(c, 0, sizeof *c);
    c->buf = malloc(cap);
    if (c->buf == NULL)
        return TRK_E_NOMEM;
    c->cap = cap;
    return TRK_OK;
}

void trkd_websse_free(trkd_websse_t *c)
{
    if (c == NULL)
        return;
    free(c->buf);
    c->buf = NULL;
    c->cap = c->off = c->len = 0;
}

/* Room for @p need more bytes at the end, moving the pending bytes to the front if that
 * makes it; 0 when they do not fit at all. */
static int prv_room(trkd_websse_t *c, size_t need)
{
    if (need > c->cap - (c->len - c->off))
        return 0;
    if (need > c->cap - c->len) {
        memmove(c->buf, c->buf + c->off, c->len - c->off);
        c->len -= c->off;
        c->off = 0;
    }
    return 1;
}

trk_status_t trkd_websse_event(trkd_websse_t *c, const char *json, size_t len)
{
    static const char head[] = "data: ", tail[] = "\n\n";
    size_t need = sizeof head - 1 + len + sizeof tail - 1;

    if (c == NULL || c->buf == NULL || json == NULL || len == 0 || memchr(json, '\n', len) != NULL)
        return TRK_E_ARG;
    if (!prv_room(c, need)) {
        c->dropped++;
        return TRK_E_NOMEM;
    }
    memcpy(c->buf + c->len, head, sizeof head - 1);
    memcpy(c->buf + c->len + sizeof head - 1, json, len);
    memcpy(c->buf + c->len + sizeof head - 1 + len, tail, sizeof tail - 1);
    c->len += need;
    c->events++;
    return TRK_OK;
}

trk_status_t trkd_websse_raw(trkd_websse_t *c, const char *text, size_t len)
{
    if (c == NULL || c->buf == NULL || text == NULL || len == 0)
        return TRK_E_ARG;
    if (!prv_room(c, len))
        return TRK_E_NOMEM;
    memcpy(c->buf + c->len, text, len);
    c->len += len;
    return TRK_OK;
}

size_t trkd_websse_take(trkd_websse_t *c, char *out, size_t max)
{
    size_t n;

    if (c == NULL || c->buf == NULL || out == NULL)
        return 0;
    n = c->len - c->off;
    if (n > max)
        n = max;
    memcpy(out, c->buf + c->off, n);
    c->off += n;
    if (c->off == c->len)
        c->off = c->len = 0;
    return n;
}

size_t trkd_websse_pending(const trkd_websse_t *c)
{
    return c != NULL ? c->len - c->off : 0;
}
