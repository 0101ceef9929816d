/* Per-tag joint offset calibration for trackd: estimate, correct, log, warn, persist. */
#include "tagcal.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "log.h"
#include "relearn.h"
#include "trk/devcal.h"
#include "trk/sitefile.h"
#include "trka/tag.h"
#include "errbuf.h"

/* A restored offset counts like a profile with this spread: firm enough to be used from the
 * first window, loose enough that a few windows move it if the tag changed. */
#define PRV_PRIOR_SPREAD_DB 1.5f
/* An estimate is logged once its spread is below this, and again when it moved this much. */
#define PRV_LOG_SPREAD_DB 1.5f
#define PRV_LOG_MOVE_DB 1.0f
/* Windows of a tag that all refine its estimate (mode joint) before refine_every applies:
 * the start that must converge within 20 windows (docs/learning.md). */
#define PRV_WARM 30u

typedef struct prv_tag {
    uint64_t id;   /* the full address: two tags sharing their low half keep two offsets */
    uint32_t seen; /* windows of this tag, for refine_every */
    uint8_t used;
    uint8_t logged;   /* an estimate was logged (logged_db) */
    uint8_t warned;   /* the mismatch check ran */
    uint8_t restored; /* started from the state file */
    float logged_db;
    trk_devcal_t est;
} prv_tag_t;

struct trkd_tagcal {
    trkd_tagcal_opts_t o;
    char path[1024]; /* state file, "" = none */
    const trk_site_t *site;
    uint32_t map_crc;
    int dirty;
    int64_t last_save_us;
    unsigned n_tags;
    prv_tag_t tags[TRKD_TAGCAL_MAX_TAGS];
};

uint32_t trkd_tagcal_map_crc(const trk_site_t *site)
{
    if (!site || !site->rss)
        return 0;
    return trk_crc32(0, site->rss, (size_t)site->n_cells * site->n_aps * sizeof *site->rss);
}

static prv_tag_t *prv_find(trkd_tagcal_t *c, uint64_t id, int create)
{
    for (unsigned i = 0; i < c->n_tags; i++)
        if (c->tags[i].id == id)
            return &c->tags[i];
    if (!create || c->n_tags >= TRKD_TAGCAL_MAX_TAGS)
        return NULL;
    prv_tag_t *t = &c->tags[c->n_tags++];
    trk_devcal_cfg_t dc;
    memset(t, 0, sizeof *t);
    t->id = id;
    t->used = 1;
    trk_devcal_cfg_default(&dc);
    dc.floor_dbm = c->o.sensitivity_dbm;
    dc.n_strongest = c->o.strongest;
    (void)trk_devcal_init(&t->est, &dc);
    return t;
}

/* One state line per call; the file is short (one line per tag), so it is parsed twice at
 * most (check, then restore) without keeping it. `c` NULL: check only. */
static trk_status_t prv_parse(const char *path, uint32_t map_crc, trkd_tagcal_t *c, char *err, size_t errlen)
{
    FILE *f = fopen(path, "r");
    char line[256];
    unsigned long ln = 0;
    trk_status_t st = TRK_OK;
    if (!f) {
        if (errno == ENOENT)
            return TRK_OK;
        snprintf(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        return TRK_E_IO;
    }
    while (st == TRK_OK && fgets(line, sizeof line, f)) {
        uint64_t id = 0;
        uint8_t mode;
        char idtext[64];
        unsigned ver, n;
        unsigned long crc;
        float off, sp;
        char extra;
        ln++;
        if (!strchr(line, '\n') && !feof(f)) {
            snprintf(err, errlen, "%s:%lu: line too long", path, ln);
            st = TRK_E_FORMAT;
        } else if (ln == 1) {
            if (sscanf(line, "trk-tagcal %u %c", &ver, &extra) != 1) {
                snprintf(err, errlen, "%s:1: not a trackd calibration state (expected 'trk-tagcal 1')", path);
                st = TRK_E_FORMAT;
            } else if (ver != 1) {
                snprintf(err, errlen, "%s:1: state format version %u (this trackd reads 1)", path, ver);
                st = TRK_E_VERSION;
            }
        } else if (ln == 2) {
            if (sscanf(line, "map 0x%lx %c", &crc, &extra) != 1) {
                snprintf(err, errlen, "%s:2: expected 'map 0x<CRC-32 of the radio map>'", path);
                st = TRK_E_FORMAT;
            } else if ((uint32_t)crc != map_crc) {
                snprintf(err, errlen,
                         "%s:2: estimated against another radio map (0x%08lX, this site's is "
                         "0x%08X): the site or its radio settings changed",
                         path, crc, (unsigned)map_crc);
                st = TRK_E_STATE;
            }
        } else if (sscanf(line, "tag %63s %f %f %u %c", idtext, &off, &sp, &n, &extra) != 4 ||
                   trka_tag_parse(idtext, strlen(idtext), 0, &id, &mode) != TRK_OK || !isfinite(off) ||
                   fabsf(off) > 100.0f || !(sp > 0.0f) || !isfinite(sp)) {
            snprintf(err, errlen, "%s:%lu: expected 'tag <id> <offset dB> <spread dB> <windows>'", path, ln);
            st = TRK_E_FORMAT;
        } else if (c) {
            prv_tag_t *t = prv_find(c, id, 1);
            if (t && trk_devcal_prior(&t->est, off, sp > PRV_PRIOR_SPREAD_DB ? sp : PRV_PRIOR_SPREAD_DB) ==
                         TRK_OK) {
                t->restored = 1;
                t->warned = 1;
                t->logged = 1;
                t->logged_db = off;
            }
        }
    }
    if (st == TRK_OK && ferror(f)) {
        snprintf(err, errlen, "%s: read error", path);
        st = TRK_E_IO;
    }
    if (st == TRK_OK && ln < 2) {
        snprintf(err, errlen, "%s:%lu: truncated (the header needs 2 lines)", path, ln + 1);
        st = TRK_E_FORMAT;
    }
    fclose(f);
    return st;
}

trk_status_t trkd_tagcal_check_state(const char *dir, uint32_t map_crc, char *err, size_t errlen)
{
    char path[1024];
    if (!dir || !err)
        return TRK_E_ARG;
    if (access(dir, W_OK | X_OK) != 0) {
        snprintf(err, errlen, "%s: state directory not usable: %s", dir, strerror(errno));
        return TRK_E_IO;
    }
    snprintf(path, sizeof path, "%s/%s", dir, TRKD_TAGCAL_FILE);
    return prv_parse(path, map_crc, NULL, err, errlen);
}

trk_status_t trkd_tagcal_create(const trkd_tagcal_opts_t *o, const trk_site_t *site, trkd_tagcal_t **out)
{
    trkd_tagcal_t *c;
    trk_devcal_cfg_t dc;
    trk_devcal_t probe;
    if (!o || !site || !out || o->warn_windows < 1 || !(o->warn_db > 0) || !(o->save_every_s >= 0))
        return TRK_E_ARG;
    trk_devcal_cfg_default(&dc);
    dc.floor_dbm = o->sensitivity_dbm;
    dc.n_strongest = o->strongest;
    if (trk_devcal_init(&probe, &dc) != TRK_OK)
        return TRK_E_ARG;
    c = calloc(1, sizeof *c);
    if (!c)
        return TRK_E_NOMEM;
    c->o = *o;
    c->site = site;
    c->map_crc = trkd_tagcal_map_crc(site);
    if (o->state_dir && o->state_dir[0]) {
        char err[TRKD_ERR_MAX];
        trk_status_t st;
        snprintf(c->path, sizeof c->path, "%s/%s", o->state_dir, TRKD_TAGCAL_FILE);
        c->o.state_dir = NULL; /* the caller's string is not kept */
        st = prv_parse(c->path, c->map_crc, NULL, err, sizeof err);
        if (st == TRK_OK)
            st = prv_parse(c->path, c->map_crc, c, err, sizeof err);
        if (st != TRK_OK) {
            /* Refused as a whole: half a state would mix two calibrations. */
            c->n_tags = 0;
            trkd_log(TRKD_LOG_ERROR,
                     "calibration: %s; starting uncalibrated (the file is replaced "
                     "at the next save)",
                     err);
        } else if (c->n_tags) {
            trkd_log(TRKD_LOG_INFO, "calibration: %u tag offsets restored from %s", c->n_tags, c->path);
        }
    }
    *out = c;
    return TRK_OK;
}

static void prv_warn(const trkd_tagcal_t *c, const prv_tag_t *t, const trk_devcal_est_t *e)
{
    char id[TRKA_TAG_TEXT_MAX];
    const char *fix = c->o.joint ? "calibration (mode joint) corrects it on line"
                                 : "no correction is applied (calibration.mode: joint corrects it on line)";
    (void)trka_tag_format_id(t->id, id, sizeof id);
    if (e->at_edge) {
        trkd_log(TRKD_LOG_WARN,
                 "calibration: tag %s: the readings fit the radio map at no offset within "
                 "+-40 dB after %u windows: wrong site, AP ids or AP positions? (%s)",
                 id, (unsigned)e->n_windows, fix);
    } else if (e->offset_db > c->o.warn_db) {
        trkd_log(TRKD_LOG_WARN,
                 "calibration: tag %s: readings are %.1f dB weaker than the radio map over "
                 "the first %u windows: the map's reference level is too high for this radio (BLE tags "
                 "transmit at their 'measured power', often -12..-20 dB below the model's 0 dBm: set the "
                 "site's radio.preset or tx_dbm, or the tag's offset); %s",
                 id, e->offset_db, (unsigned)e->n_windows, fix);
    } else if (e->offset_db < -c->o.warn_db) {
        trkd_log(TRKD_LOG_WARN,
                 "calibration: tag %s: readings are %.1f dB stronger than the radio map over "
                 "the first %u windows: the map's reference level is too low (a radio.preset or tx_dbm "
                 "for a weaker radio, receivers with a gain: the APs' offset_db); %s",
                 id, -e->offset_db, (unsigned)e->n_windows, fix);
    }
}

uint32_t trkd_tagcal_apply(trkd_tagcal_t *c, trk_meas_t *m, uint32_t skip_mask)
{
    uint32_t done = 0;
    if (!c || !m)
        return 0;
    for (uint32_t s = 0; s < m->n_tags && s < TRK_MAX_TAGS; s++) {
        prv_tag_t *t;
        trk_devcal_est_t e;
        uint8_t used = 0;
        if ((skip_mask >> s) & 1u || m->tags[s].n_aps == 0)
            continue;
        t = prv_find(c, m->tags[s].tag_id, 1);
        if (!t)
            continue;
        /* Mode none estimates only until the warning is decided: the cost per window is a
         * pass over the map, not worth paying for a correction nobody applies. */
        /* A pass over the map per window is worth it while the offset is being found; after
         * PRV_WARM windows it only drifts (temperature, a battery), so every refine_every-th
         * window refines it: the steady cost per tag is 1/refine_every of a pass. */
        t->seen++;
        if ((c->o.joint &&
             (t->seen <= PRV_WARM || c->o.refine_every <= 1 || t->seen % c->o.refine_every == 0)) ||
            (!c->o.joint && !t->warned))
            (void)trk_devcal_add(&t->est, c->site, m, s, &used);
        if (trk_devcal_get(&t->est, &e) != TRK_OK)
            continue;
        if (used && !t->warned && e.n_windows >= c->o.warn_windows) {
            t->warned = 1;
            prv_warn(c, t, &e);
        }
        if (!c->o.joint)
            continue;
        if (used) {
            c->dirty = 1;
            if (e.spread_db < PRV_LOG_SPREAD_DB &&
                (!t->logged || fabsf(e.offset_db - t->logged_db) > PRV_LOG_MOVE_DB)) {
                char id[TRKA_TAG_TEXT_MAX];
                (void)trka_tag_format_id(t->id, id, sizeof id);
                trkd_log(TRKD_LOG_INFO, "calibration: tag %s: offset %+.1f dB (+-%.1f dB, %u windows%s)", id,
                         e.offset_db, e.spread_db, (unsigned)e.n_windows,
                         t->restored ? ", refined from the saved state" : "");
                t->logged = 1;
                t->logged_db = e.offset_db;
            }
        }
        for (uint32_t i = 0; i < m->tags[s].n_aps; i++) {
            float v = m->tags[s].ap[i].rss_dbm + e.offset_db;
            if (v > TRK_MEAS_MAX_ABS_DBM)
                v = TRK_MEAS_MAX_ABS_DBM;
            if (v < -TRK_MEAS_MAX_ABS_DBM)
                v = -TRK_MEAS_MAX_ABS_DBM;
            m->tags[s].ap[i].rss_dbm = v;
        }
        done++;
    }
    return done;
}

trk_status_t trkd_tagcal_offset(const trkd_tagcal_t *c, uint64_t tag_id, float *offset_db)
{
    trk_devcal_est_t e;
    if (!c || !offset_db)
        return TRK_E_ARG;
    for (unsigned i = 0; i < c->n_tags; i++) {
        if (c->tags[i].id != tag_id)
            continue;
        if (trk_devcal_get(&c->tags[i].est, &e) != TRK_OK)
            return TRK_E_EMPTY;
        *offset_db = e.offset_db;
        return TRK_OK;
    }
    return TRK_E_NOTFOUND;
}

static trk_status_t prv_save(trkd_tagcal_t *c)
{
    size_t cap = 64 + (size_t)c->n_tags * 64, len;
    char *buf = malloc(cap);
    trk_status_t st;
    if (!buf)
        return TRK_E_NOMEM;
    len = (size_t)snprintf(buf, cap, "trk-tagcal 1\nmap 0x%08X\n", (unsigned)c->map_crc);
    for (unsigned i = 0; i < c->n_tags; i++) {
        trk_devcal_est_t e;
        if (trk_devcal_get(&c->tags[i].est, &e) != TRK_OK || !isfinite(e.spread_db))
            continue;
        char id[TRKA_TAG_TEXT_MAX];
        (void)trka_tag_format_id(c->tags[i].id, id, sizeof id);
        len += (size_t)snprintf(buf + len, cap - len, "tag %s %.2f %.2f %u\n", id, e.offset_db, e.spread_db,
                                (unsigned)e.n_windows);
    }
    st = trkd_write_file_atomic(c->path, buf, len);
    free(buf);
    return st;
}

void trkd_tagcal_tick(trkd_tagcal_t *c, int64_t now_us, int force)
{
    if (!c || !c->path[0] || !c->dirty)
        return;
    if (!force && now_us - c->last_save_us < (int64_t)(c->o.save_every_s * 1e6))
        return;
    if (prv_save(c) != TRK_OK) {
        trkd_log(TRKD_LOG_ERROR, "calibration: cannot write %s: %s", c->path, strerror(errno));
        return;
    }
    c->dirty = 0;
    c->last_save_us = now_us;
    trkd_log(TRKD_LOG_DEBUG, "calibration: state written to %s", c->path);
}

void trkd_tagcal_destroy(trkd_tagcal_t *c)
{
    if (!c)
        return;
    trkd_tagcal_tick(c, 0, 1);
    free(c);
}
