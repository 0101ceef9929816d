/* track-learn n2n (n2n.h): the node-to-node fit of trackd's calibration.node_reports, offline,
 * so its corrected map can be the site trackd learns on (docs/learning.md). */
#include "n2n.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "relearn.h"
#include "trk/compile.h"
#include "trk/learn.h"
#include "trk/n2n.h"

int trkl_is_node(const trk_site_t *site, uint64_t tag)
{
    uint32_t idx;
    return tag <= 0xFFFFFFFFull && trk_site_ap_index(site, (uint32_t)tag, &idx) == TRK_OK;
}

size_t trkl_drop_node_frames(const trk_site_t *site, trkl_frames_t *fr)
{
    size_t k, w = 0;
    for (k = 0; k < fr->n; k++)
        if (!trkl_is_node(site, fr->v[k].tag))
            fr->v[w++] = fr->v[k];
    k = fr->n - w;
    fr->n = w;
    return k;
}

static int prv_write_file(const trk_site_t *site, const int16_t *rss, uint32_t fitted, uint64_t readings,
                          const char *out, const char *base_name, uint32_t base_crc, const char *source)
{
    trk_site_t s = *site;
    trk_learn_prov_t p;
    size_t need = 0, wr = 0;
    void *buf;
    trk_status_t st;
    memset(&p, 0, sizeof p);
    s.rss = rss;
    p.base_crc = base_crc;
    p.n_learned = fitted;
    p.n_readings = readings;
    p.created_unix_s = (int64_t)time(NULL);
    p.calib_a = 1.0f;
    p.mse_before_db2 = NAN;
    p.mse_after_db2 = NAN;
    snprintf(p.tool, sizeof p.tool, "track-learn n2n");
    snprintf(p.base, sizeof p.base, "%s", base_name);
    snprintf(p.source, sizeof p.source, "%s", source);
    st = trk_learn_sitefile_size(&s, 0, &need);
    buf = st == TRK_OK ? malloc(need) : NULL;
    if (buf)
        st = trk_learn_sitefile_write(&s, &p, NULL, buf, need, &wr);
    if (buf && st == TRK_OK)
        st = trkd_write_file_atomic(out, buf, wr);
    free(buf);
    if (!buf || st != TRK_OK) {
        fprintf(stderr, "track-learn: %s: cannot write: %s\n", out,
                buf ? trk_status_str(st) : "out of memory");
        return 1;
    }
    return 0;
}

int trkl_n2n(const trk_site_t *site, const trkl_frames_t *fr, const char *out, const char *base_name,
             uint32_t base_crc, const char *source)
{
    size_t need = 0, k, cells = (size_t)site->n_cells * site->n_aps;
    void *buf = NULL;
    trk_n2n_t *n = NULL;
    trk_n2n_cfg_t cfg;
    trk_n2n_fit_t *fits = calloc(site->n_aps ? site->n_aps : 1, sizeof *fits);
    float *room_off = calloc((size_t)site->n_rooms * site->n_aps + 1, sizeof *room_off);
    int16_t *rss = malloc((cells ? cells : 1) * sizeof *rss);
    uint32_t fitted = 0, rooms = 0, a;
    int rc = 1;
    trk_status_t st = trk_n2n_size(site, &need);
    if (st == TRK_OK && !(buf = malloc(need)))
        st = TRK_E_NOMEM;
    if (st == TRK_OK && (!fits || !room_off || !rss))
        st = TRK_E_NOMEM;
    if (st == TRK_OK)
        st = trk_n2n_init(buf, need, site, &n);
    for (k = 0; st == TRK_OK && k < fr->n; k++)
        if (trkl_is_node(site, fr->v[k].tag))
            (void)trk_n2n_add(n, fr->v[k].ap, (uint32_t)fr->v[k].tag, fr->v[k].rss);
    trk_n2n_cfg_default(&cfg);
    if (st == TRK_OK)
        st = trk_n2n_fit(n, &cfg, fits, &fitted);
    if (st == TRK_OK)
        st = trk_n2n_room_offsets(n, &cfg, room_off, &rooms);
    if (st == TRK_OK)
        st = trk_n2n_apply(site, fits, room_off, rss);
    if (st != TRK_OK) {
        fprintf(stderr, "track-learn: node-to-node fit: %s\n", trk_status_str(st));
        goto done;
    }
    printf("ap,nodes,offset_db,dgamma,slope,rmse_db\n");
    for (a = 0; a < site->n_aps; a++)
        if (fits[a].fitted)
            printf("%u,%u,%.2f,%.3f,%u,%.2f\n", (unsigned)site->aps[a].id, (unsigned)fits[a].n_nodes,
                   (double)fits[a].offset_db, (double)fits[a].dgamma, (unsigned)fits[a].slope,
                   (double)fits[a].rmse_db);
    fprintf(stderr,
            "track-learn: node-to-node: %llu readings, %u of %u APs fitted, %u (room, AP) pairs "
            "seen through the nodes in them\n",
            (unsigned long long)trk_n2n_count(n), (unsigned)fitted, (unsigned)site->n_aps, (unsigned)rooms);
    if (!fitted && !rooms) {
        fprintf(stderr,
                "track-learn: no AP heard %u nodes with %u readings each: the frames need "
                "the nodes' ids as tag addresses (docs/learning.md, node-to-node); nothing written\n",
                (unsigned)cfg.min_nodes, (unsigned)cfg.min_reports);
        rc = 3;
        goto done;
    }
    rc = prv_write_file(site, rss, fitted, trk_n2n_count(n), out, base_name, base_crc, source);
    if (rc == 0)
        printf("written: %s\n", out);
done:
    free(buf);
    free(fits);
    free(room_off);
    free(rss);
    return rc;
}
