/* Output of positions and measurements. */
#include "emit.h"

#include <inttypes.h>
#include <string.h>
#include "json.h"

_Static_assert(TRKD_REG_NAME_MAX == TRKD_ENTITY_NAME_MAX, "entity name sizes differ");

static void prv_line(trkd_emit_t *em, const char *s, size_t len)
{
    if (!em->out)
        return;
    if (fwrite(s, 1, len, em->out) != len || fputc('\n', em->out) == EOF || fflush(em->out) != 0) {
        em->errors++;
        clearerr(em->out);
    }
}

void trkd_emit_position(trkd_emit_t *em, const trkd_position_t *p)
{
    char buf[TRKD_JSON_MAX];
    size_t len;

    if ((p->kind == TRKD_KIND_RT && !em->rt) || (p->kind == TRKD_KIND_SMOOTHED && !em->smoothed))
        return;
    if (trkd_json_position(p, buf, sizeof buf, &len) != TRK_OK) {
        em->errors++;
        return;
    }
    em->positions++;
    prv_line(em, buf, len);
}

void trkd_emit_meas(trkd_emit_t *em, const trkd_entity_t *e, int64_t t_us, const trk_meas_t *m)
{
    /* 4 tags x 32 APs x ~16 characters fit easily. */
    char buf[8192];
    size_t n = 0;

    if (!em->measurements)
        return;
    n += (size_t)snprintf(buf + n, sizeof buf - n,
                          "{\"class\":\"MEASUREMENT\",\"entity\":\"%s\",\"t\":%" PRId64 ".%03" PRId64 ",\"tags\":[",
                          e->name, t_us / 1000000, (t_us % 1000000) / 1000);
    for (uint32_t i = 0; i < m->n_tags && i < e->n_tags; i++) {
        char tag[32];
        trkd_tagkey_format(e->keys[i], tag, sizeof tag);
        n += (size_t)snprintf(buf + n, sizeof buf - n, "%s{\"tag\":\"%s\"", i ? "," : "", tag);
        if (e->body[i][0])
            n += (size_t)snprintf(buf + n, sizeof buf - n, ",\"body\":\"%s\"", e->body[i]);
        n += (size_t)snprintf(buf + n, sizeof buf - n, ",\"aps\":[");
        for (uint32_t j = 0; j < m->tags[i].n_aps; j++)
            n += (size_t)snprintf(buf + n, sizeof buf - n, "%s[%" PRIu32 ",%.2f]", j ? "," : "",
                                  m->tags[i].ap[j].ap_id, (double)m->tags[i].ap[j].rss_dbm);
        n += (size_t)snprintf(buf + n, sizeof buf - n, "]}");
    }
    n += (size_t)snprintf(buf + n, sizeof buf - n, "]}");
    em->meas++;
    prv_line(em, buf, n);
}
