/* Site JSON loader: the survey section (points inline or a CSV file). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "siteload_int.h"

/* Survey CSV: header x,y,floor,ap,rss_dbm; rows of one (x, y, floor) form one point, several
 * rows for the same point and AP are averaged. */
static trk_status_t prv_survey_csv(ld_t *L, const char *rel)
{
    trkd_site_plan_t *sp = L->sp;
    size_t len = 0, na = L->n_aps, np = 0, cap = 0, i, a;
    char *path = trkd_sl_resolve(L->dir, rel), *buf, *line, *save = NULL;
    unsigned lineno = 0;
    float *sum = NULL;
    uint32_t *cnt = NULL;
    trk_status_t st = TRK_OK;

    if (!path)
        return OOM(&L->cx);
    buf = trkd_read_file(path, &len, L->cx.err, L->cx.errlen);
    if (!buf) {
        free(path);
        return TRK_E_IO;
    }
    {
        char *nb = realloc(buf, len + 1);
        if (!nb) {
            free(buf);
            free(path);
            return OOM(&L->cx);
        }
        buf = nb;
        buf[len] = 0;
    }
    for (line = strtok_r(buf, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        double v[5];
        char *p = line, *end;
        int k;
        lineno++;
        if (line[strlen(line) - 1] == '\r')
            line[strlen(line) - 1] = 0;
        if (lineno == 1) {
            if (strcmp(line, "x,y,floor,ap,rss_dbm") != 0) {
                snprintf(L->cx.err, L->cx.errlen, "%s:1: expected the header 'x,y,floor,ap,rss_dbm'", path);
                st = TRK_E_FORMAT;
                break;
            }
            continue;
        }
        if (!line[0])
            continue;
        for (k = 0; k < 5; k++) {
            v[k] = strtod(p, &end);
            if (end == p || (k < 4 ? *end != ',' : *end != 0)) {
                static const char *const cols[] = {"x", "y", "floor", "ap", "rss_dbm"};
                snprintf(L->cx.err, L->cx.errlen, "%s:%u: column '%s': expected a number", path, lineno,
                         cols[k]);
                st = TRK_E_FORMAT;
                goto done;
            }
            p = end + 1;
        }
        for (a = 0; a < na; a++)
            if (sp->aps[a].id == (uint32_t)v[3] && v[3] >= 0)
                break;
        if (a == na || v[2] < 0 || v[2] >= (double)L->n_floors) {
            snprintf(L->cx.err, L->cx.errlen, "%s:%u: %s %g", path, lineno,
                     a == na ? "unknown AP id" : "floor out of range", a == na ? v[3] : v[2]);
            st = TRK_E_FORMAT;
            goto done;
        }
        for (i = 0; i < np; i++)
            if (sp->survey_pts[i].x == (float)v[0] && sp->survey_pts[i].y == (float)v[1] &&
                sp->survey_floors[i] == (uint8_t)v[2])
                break;
        if (i == np) {
            if (np == cap) {
                size_t nc = cap ? cap * 2 : 64;
                trk_pt_t *np_pts = realloc(sp->survey_pts, nc * sizeof *np_pts);
                uint8_t *np_fl;
                float *ns;
                uint32_t *nn;
                if (np_pts)
                    sp->survey_pts = np_pts;
                np_fl = realloc(sp->survey_floors, nc);
                if (np_fl)
                    sp->survey_floors = np_fl;
                ns = realloc(sum, nc * (na ? na : 1) * sizeof *ns);
                if (ns)
                    sum = ns;
                nn = realloc(cnt, nc * (na ? na : 1) * sizeof *nn);
                if (nn)
                    cnt = nn;
                if (!np_pts || !np_fl || !ns || !nn) {
                    st = OOM(&L->cx);
                    goto done;
                }
                memset(sum + cap * na, 0, (nc - cap) * na * sizeof *sum);
                memset(cnt + cap * na, 0, (nc - cap) * na * sizeof *cnt);
                cap = nc;
            }
            sp->survey_pts[np].x = (float)v[0];
            sp->survey_pts[np].y = (float)v[1];
            sp->survey_floors[np] = (uint8_t)v[2];
            np++;
        }
        sum[i * na + a] += (float)v[4];
        cnt[i * na + a]++;
    }
    if (st == TRK_OK && np == 0) {
        snprintf(L->cx.err, L->cx.errlen, "%s: no survey rows", path);
        st = TRK_E_FORMAT;
    }
    if (st == TRK_OK) {
        sp->survey_rss = malloc(np * (na ? na : 1) * sizeof(float));
        if (!sp->survey_rss) {
            st = OOM(&L->cx);
            goto done;
        }
        for (i = 0; i < np * na; i++)
            sp->survey_rss[i] = cnt[i] ? sum[i] / (float)cnt[i] : NAN;
        sp->survey.n_points = (uint32_t)np;
        sp->survey.pts = sp->survey_pts;
        sp->survey.floors = sp->survey_floors;
        sp->survey.rss = sp->survey_rss;
        sp->plan.survey = &sp->survey;
    }
done:
    free(sum);
    free(cnt);
    free(buf);
    free(path);
    return st;
}

trk_status_t trkd_sl_load_survey(ld_t *L, const trkd_node_t *root)
{
    static const char *const skeys[] = {"points", "csv", NULL};
    static const char *const pkeys[] = {"x", "y", "floor", "rss", NULL};
    const trkd_node_t *s, *pts;
    trkd_site_plan_t *sp = L->sp;
    size_t i, k, na = L->n_aps;
    TRY(trkd_get_node(&L->cx, root, "survey", TRKD_MAP, 0, &s));
    if (!s)
        return TRK_OK;
    TRY(trkd_check_keys(&L->cx, s, skeys));
    if (trkd_map_get(s, "csv")) {
        const char *rel;
        if (trkd_map_get(s, "points"))
            return trkd_fail(&L->cx, s, "give either 'points' or 'csv'");
        TRY(trkd_get_string(&L->cx, s, "csv", 1, NULL, &rel));
        return prv_survey_csv(L, rel);
    }
    TRY(trkd_get_node(&L->cx, s, "points", TRKD_SEQ, 1, &pts));
    if (pts->n == 0)
        return trkd_fail(&L->cx, pts, "no survey points");
    sp->survey_pts = calloc(pts->n, sizeof *sp->survey_pts);
    sp->survey_floors = calloc(pts->n, 1);
    sp->survey_rss = malloc(pts->n * (na ? na : 1) * sizeof(float));
    if (!sp->survey_pts || !sp->survey_floors || !sp->survey_rss)
        return OOM(&L->cx);
    for (i = 0; i < pts->n * na; i++)
        sp->survey_rss[i] = NAN;
    for (i = 0; i < pts->n; i++) {
        const trkd_node_t *p = pts->items[i], *rs;
        double x, y;
        TRY(trkd_expect(&L->cx, p, TRKD_MAP));
        TRY(trkd_check_keys(&L->cx, p, pkeys));
        TRY(trkd_get_double(&L->cx, p, "x", 1, 0, &x));
        TRY(trkd_get_double(&L->cx, p, "y", 1, 0, &y));
        TRY(trkd_sl_get_floor(L, p, &sp->survey_floors[i]));
        TRY(trkd_get_node(&L->cx, p, "rss", TRKD_MAP, 1, &rs));
        sp->survey_pts[i].x = (float)x;
        sp->survey_pts[i].y = (float)y;
        for (k = 0; k < rs->n; k++) {
            char *end;
            unsigned long id = strtoul(rs->keys[k], &end, 10);
            size_t a;
            double v;
            if (end == rs->keys[k] || *end)
                return trkd_fail(&L->cx, rs->items[k], "survey key must be an AP id");
            for (a = 0; a < na; a++)
                if (sp->aps[a].id == id)
                    break;
            if (a == na)
                return trkd_fail(&L->cx, rs->items[k], "unknown AP id %lu", id);
            TRY(trkd_node_double(&L->cx, rs->items[k], &v));
            sp->survey_rss[i * na + a] = (float)v;
        }
    }
    sp->survey.n_points = (uint32_t)pts->n;
    sp->survey.pts = sp->survey_pts;
    sp->survey.floors = sp->survey_floors;
    sp->survey.rss = sp->survey_rss;
    sp->plan.survey = &sp->survey;
    return TRK_OK;
}
