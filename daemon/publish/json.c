/* JSON objects of trackd. Numbers go in as raw text formatted here, not through cJSON's
 * double printer: its output for a float (1.2300000190734863) differs between cJSON
 * versions and is not what a reader wants. The C locale is assumed (trackd never calls
 * setlocale), so the decimal point is '.'. */
#include "json.h"

#include <cjson/cJSON.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "trka/tag.h"

const char *trkd_kind_name(trkd_kind_t kind)
{
    switch (kind) {
    case TRKD_KIND_RT: return "rt";
    case TRKD_KIND_SMOOTHED: return "smoothed";
    }
    return NULL;
}

static const char *prv_tag_state_name(trkd_tag_state_t st)
{
    switch (st) {
    case TRKD_TAG_REPORTING: return "reporting";
    case TRKD_TAG_SILENT: return "silent";
    case TRKD_TAG_NEVER_SEEN: return "never_seen";
    }
    return NULL;
}

void trkd_json_time_text(int64_t t_us, char *buf, size_t cap)
{
    int64_t ms = t_us / 1000, rem = t_us % 1000; /* no overflow even at INT64_MAX */
    uint64_t a;

    ms += rem >= 500 ? 1 : rem <= -500 ? -1 : 0;
    a = ms < 0 ? (uint64_t)(-(ms + 1)) + 1u : (uint64_t)ms;
    snprintf(buf, cap, "%s%" PRIu64 ".%03u", ms < 0 ? "-" : "", a / 1000u, (unsigned)(a % 1000u));
}

void trkd_json_fixed_text(double v, int decimals, char *buf, size_t cap)
{
    if (cap == 0)
        return;
    snprintf(buf, cap, "%.*f", decimals, v);
    if (buf[0] == '-' && strspn(buf + 1, "0.") == strlen(buf + 1))
        memmove(buf, buf + 1, strlen(buf));
}

/* Microseconds to seconds with 3 decimals, rounded to the nearest millisecond. */
static cJSON *prv_add_time(cJSON *obj, const char *key, int64_t t_us)
{
    char txt[TRKD_JSON_NUM_MAX];

    trkd_json_time_text(t_us, txt, sizeof txt);
    return cJSON_AddRawToObject(obj, key, txt);
}

/* A finite value with a fixed number of decimals; "-0.00" is written as "0.00". */
static cJSON *prv_add_fixed(cJSON *obj, const char *key, double v, int decimals)
{
    char txt[TRKD_JSON_NUM_MAX];

    trkd_json_fixed_text(v, decimals, txt, sizeof txt);
    return cJSON_AddRawToObject(obj, key, txt);
}

static cJSON *prv_add_uint(cJSON *obj, const char *key, unsigned v)
{
    char txt[16];

    snprintf(txt, sizeof txt, "%u", v);
    return cJSON_AddRawToObject(obj, key, txt);
}

/* Print obj into buf and free it. */
static trk_status_t prv_finish(cJSON *obj, int ok, char *buf, size_t cap, size_t *len)
{
    trk_status_t st = TRK_OK;

    buf[0] = '\0';
    if (!ok)
        st = TRK_E_IO;
    else if (cap > (size_t)INT32_MAX || !cJSON_PrintPreallocated(obj, buf, (int)cap, 0)) {
        buf[0] = '\0';
        st = TRK_E_NOMEM;
    }
    cJSON_Delete(obj);
    if (len != NULL)
        *len = st == TRK_OK ? strlen(buf) : 0;
    return st;
}

trk_status_t trkd_json_position(const trkd_position_t *p, char *buf, size_t cap, size_t *len)
{
    cJSON *o;
    const char *kind;
    int ok;

    if (p == NULL || buf == NULL || cap == 0)
        return TRK_E_ARG;
    kind = trkd_kind_name(p->kind);
    if (kind == NULL || memchr(p->entity, '\0', sizeof p->entity) == NULL ||
        memchr(p->room, '\0', sizeof p->room) == NULL)
        return TRK_E_ARG;
    o = cJSON_CreateObject();
    ok = o != NULL && cJSON_AddStringToObject(o, "class", "POSITION") != NULL &&
         cJSON_AddStringToObject(o, "entity", p->entity) != NULL && prv_add_time(o, "t", p->t_us) != NULL &&
         cJSON_AddStringToObject(o, "kind", kind) != NULL;
    if (ok && isfinite(p->x) && isfinite(p->y))
        ok = prv_add_fixed(o, "x", p->x, 2) != NULL && prv_add_fixed(o, "y", p->y, 2) != NULL;
    ok = ok && prv_add_uint(o, "floor", p->floor) != NULL;
    if (ok && p->room[0] != '\0')
        ok = cJSON_AddStringToObject(o, "room", p->room) != NULL;
    if (ok && isfinite(p->heading_deg))
        ok = prv_add_fixed(o, "heading", p->heading_deg, 1) != NULL;
    if (ok && isfinite(p->cost))
        ok = prv_add_fixed(o, "cost", p->cost, 2) != NULL;
    ok = ok && prv_add_uint(o, "n_tags", p->n_tags) != NULL && prv_add_uint(o, "n_aps", p->n_aps) != NULL;
    if (o == NULL)
        return TRK_E_IO;
    return prv_finish(o, ok, buf, cap, len);
}

trk_status_t trkd_json_version(const char *release, char *buf, size_t cap, size_t *len)
{
    cJSON *o;
    int ok;

    if (release == NULL || buf == NULL || cap == 0)
        return TRK_E_ARG;
    o = cJSON_CreateObject();
    if (o == NULL)
        return TRK_E_IO;
    ok = cJSON_AddStringToObject(o, "class", "VERSION") != NULL &&
         cJSON_AddStringToObject(o, "release", release) != NULL &&
         prv_add_uint(o, "proto_major", TRKD_PROTO_MAJOR) != NULL &&
         prv_add_uint(o, "proto_minor", TRKD_PROTO_MINOR) != NULL;
    return prv_finish(o, ok, buf, cap, len);
}

trk_status_t trkd_json_tag(const trkd_tag_status_t *s, char *buf, size_t cap, size_t *len)
{
    cJSON *o;
    const char *state;
    char tag[24];
    int ok;

    if (s == NULL || buf == NULL || cap == 0)
        return TRK_E_ARG;
    state = prv_tag_state_name(s->state);
    if (state == NULL || memchr(s->entity, '\0', sizeof s->entity) == NULL)
        return TRK_E_ARG;
    if (trka_tag_format(s->tag, s->tag_mode, tag, sizeof tag) != TRK_OK)
        return TRK_E_ARG; /* not a short, extended or BLE address */
    o = cJSON_CreateObject();
    if (o == NULL)
        return TRK_E_IO;
    ok = cJSON_AddStringToObject(o, "class", "TAG") != NULL;
    if (ok && s->entity[0] != '\0')
        ok = cJSON_AddStringToObject(o, "entity", s->entity) != NULL;
    ok = ok && cJSON_AddStringToObject(o, "tag", tag) != NULL &&
         cJSON_AddStringToObject(o, "state", state) != NULL && prv_add_time(o, "t", s->t_us) != NULL;
    if (ok && s->last_seen_us != 0)
        ok = prv_add_time(o, "last_seen", s->last_seen_us) != NULL;
    return prv_finish(o, ok, buf, cap, len);
}
