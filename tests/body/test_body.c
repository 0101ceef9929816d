/* Unit tests of trk/body.h: mounts and tags, eq. 3.8 and tables (sign, zero mean, range),
 * eq. 3.7 across the wrap, CSV tables with line-numbered errors, slot binding and tag flags,
 * and the hook's value. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>
#include "trk/body.h"

#define PI_F 3.14159265f
#define DEG (PI_F / 180.0f)

/* ---- mounts and tags ---- */

static void test_mounts(void **state)
{
    trk_body_mount_t m;
    float n, h, a;
    (void)state;
    assert_int_equal(trk_body_mount_parse("back", &m), TRK_OK);
    assert_int_equal(m, TRK_MOUNT_BACK);
    assert_int_equal(trk_body_mount_parse("handheld", &m), TRK_OK);
    assert_int_equal(m, TRK_MOUNT_HAND);
    assert_int_equal(trk_body_mount_parse("knee", &m), TRK_E_NOTFOUND);
    assert_int_equal(trk_body_mount_parse(NULL, &m), TRK_E_ARG);
    assert_string_equal(trk_body_mount_name(TRK_MOUNT_RIGHT_WRIST), "right_wrist");
    assert_string_equal(trk_body_mount_name(99), "?");
    assert_int_equal(trk_body_mount_defaults(TRK_MOUNT_BACK, &n, &h, &a), TRK_OK);
    assert_true(n == 180.0f && a == 12.0f && h > 1.0f);
    assert_int_equal(trk_body_mount_defaults(TRK_MOUNT_RIGHT_WRIST, &n, NULL, &a), TRK_OK);
    assert_true(n == -90.0f && a == 6.0f);
    assert_int_equal(trk_body_mount_defaults(TRK_MOUNT_COUNT, &n, &h, &a), TRK_E_ARG);
}

static void test_tags(void **state)
{
    trk_body_t b;
    trk_tracker_cfg_t cfg;
    uint32_t i, idx = 99;
    (void)state;
    trk_body_init(&b);
    assert_int_equal(b.model, TRK_BODY_MODEL_NONE);
    assert_true(b.comp_db == 6.0f);
    assert_true(isnan(b.heading));
    assert_int_equal(trk_body_add_tag(&b, 5, TRK_MOUNT_CHEST, &idx), TRK_OK);
    assert_int_equal(idx, 0);
    assert_int_equal(trk_body_add_tag(&b, 5, TRK_MOUNT_BACK, NULL), TRK_E_ARG);  /* duplicate */
    assert_int_equal(trk_body_add_tag(&b, 6, TRK_MOUNT_COUNT, NULL), TRK_E_ARG); /* bad mount */
    for (i = 1; i < TRK_MAX_TAGS; i++) {
        assert_int_equal(trk_body_add_tag(&b, 10 + i, TRK_MOUNT_BACK, NULL), TRK_OK);
    }
    assert_int_equal(trk_body_add_tag(&b, 50, TRK_MOUNT_BACK, NULL), TRK_E_RANGE);
    assert_int_equal(trk_body_check(&b), TRK_OK);

    /* Nothing to compensate: no hook, so the tracker runs its uncompensated path. */
    trk_tracker_cfg_default(&cfg);
    cfg.comp_fn = trk_body_comp;
    assert_int_equal(trk_body_active(&b), 0);
    assert_int_equal(trk_body_install(&b, &cfg), TRK_OK);
    assert_null(cfg.comp_fn);
    assert_null(cfg.comp_user);
    b.tags[1].offset_db = -3.0f;
    assert_int_equal(trk_body_install(&b, &cfg), TRK_OK);
    assert_true(cfg.comp_fn == trk_body_comp);
    assert_ptr_equal(cfg.comp_user, &b);

    b.comp_db = -1.0f;
    assert_int_equal(trk_body_check(&b), TRK_E_ARG);
    assert_int_equal(trk_body_install(&b, &cfg), TRK_E_ARG);
    b.comp_db = 6.0f;
    b.tags[2].tag_id = b.tags[0].tag_id;
    assert_int_equal(trk_body_check(&b), TRK_E_ARG);
    b.tags[2].tag_id = 77;
    b.tags[0].height_m = NAN;
    assert_int_equal(trk_body_check(&b), TRK_E_ARG);
    b.tags[0].height_m = 1.3f;
    b.model = 3;
    assert_int_equal(trk_body_check(&b), TRK_E_ARG);
    assert_int_equal(trk_body_install(&b, NULL), TRK_E_ARG);
}

/* ---- models ---- */

static void test_ou_sign_and_zero_mean(void **state)
{
    double sum = 0.0;
    int i;
    (void)state;
    assert_true(trk_body_ou(0.0f, 6.0f) == 3.0f);  /* AP straight in front: overestimate */
    assert_true(trk_body_ou(PI_F, 6.0f) == -3.0f); /* behind the body: underestimate */
    assert_true(trk_body_ou(89.0f * DEG, 6.0f) == 3.0f);
    assert_true(trk_body_ou(91.0f * DEG, 6.0f) == -3.0f);
    assert_true(trk_body_ou(-89.0f * DEG, 6.0f) == 3.0f);
    assert_true(trk_body_ou(-91.0f * DEG, 6.0f) == -3.0f);
    assert_true(trk_body_ou(2.0f * PI_F + 0.1f, 6.0f) == 3.0f); /* wrapped */
    assert_true(trk_body_ou(NAN, 6.0f) == 0.0f);
    for (i = 0; i < 360; i++) {
        sum += trk_body_ou(((float)i + 0.5f) * DEG, 6.0f);
    }
    assert_true(fabs(sum / 360.0) < 1e-6);
}

static void test_table_sign_zero_mean_range(void **state)
{
    static trk_body_table_t t;
    float lo = 1e9f, hi = -1e9f;
    int e, i;
    (void)state;
    assert_int_equal(trk_body_table_parametric(&t, 12.0f, 1.5f, 1.0f, 72, 19), TRK_OK);
    assert_int_equal(trk_body_table_check(&t), TRK_OK);
    /* Raw: no loss towards the normal, A_max straight behind at the horizon. */
    assert_true(fabsf(trk_body_table_eval(&t, 0.0f, 0.0f)) < 1e-4f);
    assert_true(fabsf(trk_body_table_eval(&t, PI_F, 0.0f) + 12.0f) < 1e-3f);
    assert_true(fabsf(trk_body_table_eval(&t, PI_F, 90.0f * DEG)) < 1e-3f);
    assert_int_equal(trk_body_table_normalize(&t, 6.0f), TRK_OK);
    for (e = -80; e <= 80; e += 20) {
        double sum = 0.0;
        for (i = 0; i < 720; i++) {
            float v = trk_body_table_eval(&t, ((float)i * 0.5f - 180.0f) * DEG, (float)e * DEG);
            sum += v;
            lo = fminf(lo, v);
            hi = fmaxf(hi, v);
        }
        assert_true(fabs(sum / 720.0) < 1e-3); /* zero mean over a full rotation at every elevation */
        assert_true(trk_body_table_eval(&t, 0.0f, (float)e * DEG) > 0.0f); /* facing: positive */
        assert_true(trk_body_table_eval(&t, PI_F, (float)e * DEG) < 0.0f); /* shadowed: negative */
    }
    assert_true(hi - lo <= 6.0f + 1e-3f && hi - lo > 5.0f);
    /* Symmetric pattern: left and right alike; the azimuth wraps. */
    assert_true(fabsf(trk_body_table_eval(&t, 1.0f, 0.3f) - trk_body_table_eval(&t, -1.0f, 0.3f)) < 1e-3f);
    assert_true(fabsf(trk_body_table_eval(&t, 1.0f, 0.3f) -
                      trk_body_table_eval(&t, 1.0f + 2.0f * PI_F, 0.3f)) < 1e-3f);
    assert_int_equal(trk_body_table_normalize(&t, -1.0f), TRK_E_ARG);
    assert_int_equal(trk_body_table_parametric(&t, 12.0f, 1.5f, 1.0f, 3, 19), TRK_E_ARG);
    assert_int_equal(trk_body_table_parametric(&t, 12.0f, 1.5f, 1.0f, 72, TRK_BODY_TABLE_MAX_EL + 1),
                     TRK_E_ARG);
    t.el_deg[3] = t.el_deg[2];
    assert_int_equal(trk_body_table_check(&t), TRK_E_FORMAT);
}

static void test_table_interpolation(void **state)
{
    static trk_body_table_t t;
    (void)state;
    memset(&t, 0, sizeof(t));
    t.n_az = 4; /* 0, 90, 180, 270 */
    t.n_el = 2;
    t.el_deg[0] = 0.0f;
    t.el_deg[1] = 40.0f;
    t.gain_db[0] = 4.0f;
    t.gain_db[1] = 0.0f;
    t.gain_db[2] = -4.0f;
    t.gain_db[3] = 0.0f;
    t.gain_db[4] = 2.0f;
    t.gain_db[5] = 0.0f;
    t.gain_db[6] = -2.0f;
    t.gain_db[7] = 0.0f;
    assert_true(fabsf(trk_body_table_eval(&t, 45.0f * DEG, 0.0f) - 2.0f) < 1e-4f);
    assert_true(fabsf(trk_body_table_eval(&t, -45.0f * DEG, 0.0f) - 2.0f) < 1e-4f); /* 315 -> 0 */
    assert_true(fabsf(trk_body_table_eval(&t, 0.0f, 20.0f * DEG) - 3.0f) < 1e-4f);
    assert_true(fabsf(trk_body_table_eval(&t, 0.0f, -30.0f * DEG) - 4.0f) < 1e-4f); /* clamped */
    assert_true(fabsf(trk_body_table_eval(&t, 0.0f, 80.0f * DEG) - 2.0f) < 1e-4f);
    assert_true(trk_body_table_eval(NULL, 0.0f, 0.0f) == 0.0f);
}

static void test_orientation_error(void **state)
{
    (void)state;
    assert_true(trk_body_orientation_error_deg(10.0f, 350.0f) == 20.0f); /* across 0/360 */
    assert_true(trk_body_orientation_error_deg(350.0f, 10.0f) == 20.0f);
    assert_true(trk_body_orientation_error_deg(0.0f, 180.0f) == 180.0f); /* worst case */
    assert_true(trk_body_orientation_error_deg(90.0f, 271.0f) == 179.0f);
    assert_true(trk_body_orientation_error_deg(-170.0f, 170.0f) == 20.0f); /* (-180, 180] headings */
    assert_true(trk_body_orientation_error_deg(725.0f, 0.0f) == 5.0f);
    assert_true(trk_body_orientation_error_deg(45.0f, 45.0f) == 0.0f);
    assert_true(isnan(trk_body_orientation_error_deg(NAN, 0.0f)));
}

/* ---- CSV ---- */

static const char k_csv_ok[] = "# a 4 x 2 table\r\n"
                               "\n"
                               " azimuth_deg , elevation_deg , gain_db\n"
                               "0,0,4\n90,0,0\n180,0,-4\n270,0,0\n"
                               "# the second row, in another order, with a closing 360 column\n"
                               "-90,40,0\n0,40,2.0\n90,40,0\n180,40,-2e0\n360,40,2\n360,0,4.01\n";

static void test_csv_ok(void **state)
{
    static trk_body_table_t t;
    trk_body_csv_err_t err;
    (void)state;
    assert_int_equal(trk_body_table_parse_csv(k_csv_ok, strlen(k_csv_ok), &t, &err), TRK_OK);
    assert_int_equal(t.n_az, 4);
    assert_int_equal(t.n_el, 2);
    assert_true(t.el_deg[0] == 0.0f && t.el_deg[1] == 40.0f);
    assert_true(t.gain_db[0] == 4.0f && t.gain_db[2] == -4.0f && t.gain_db[4] == 2.0f &&
                t.gain_db[6] == -2.0f && t.gain_db[7] == 0.0f);
    /* Not NUL-terminated: only len bytes are read (the last row cut to "360,0,4"). */
    if (trk_body_table_parse_csv(k_csv_ok, strlen(k_csv_ok) - 3, &t, &err) != TRK_OK) {
        fail_msg("line %u: %s", (unsigned)err.line, err.msg);
    }
}

typedef struct {
    const char *text;
    trk_status_t st;
    uint32_t line;
    const char *msg;
} csv_case_t;

static void test_csv_errors(void **state)
{
    static trk_body_table_t t;
    static const csv_case_t cases[] = {
        {"", TRK_E_FORMAT, 0, "no header"},
        {"# only\n", TRK_E_FORMAT, 1, "no header"},
        {"az,el,g\n", TRK_E_FORMAT, 1, "expected the header"},
        {"azimuth_deg,elevation_deg,gain_db\n", TRK_E_FORMAT, 0, "no data rows"},
        {"azimuth_deg,elevation_deg,gain_db\n0,0,1\n90,0\n", TRK_E_FORMAT, 3, "expected 3"},
        {"azimuth_deg,elevation_deg,gain_db\n0,0,1,2\n", TRK_E_FORMAT, 2, "expected 3"},
        {"#\nazimuth_deg,elevation_deg,gain_db\n0,0,x\n", TRK_E_FORMAT, 3, "gain_db is not a number"},
        {"azimuth_deg,elevation_deg,gain_db\n0,,1\n", TRK_E_FORMAT, 2, "elevation_deg is not a number"},
        {"azimuth_deg,elevation_deg,gain_db\n1.2.3,0,1\n", TRK_E_FORMAT, 2, "azimuth_deg is not"},
        {"azimuth_deg,elevation_deg,gain_db\n0,95,1\n", TRK_E_FORMAT, 2, "elevation_deg out of"},
        {"azimuth_deg,elevation_deg,gain_db\n0,0,1\n90,0,1\n180,0,1\n", TRK_E_FORMAT, 0, "fewer than 4"},
        {"azimuth_deg,elevation_deg,gain_db\n0,0,1\n90,0,1\n180,0,1\n200,0,1\n", TRK_E_FORMAT, 0,
         "azimuths must be uniform from 0: expected 270.0, found 200.0"},
        {"azimuth_deg,elevation_deg,gain_db\n0,0,1\n90,0,1\n180,0,1\n270,0,1\n0,10,1\n", TRK_E_FORMAT, 0,
         "missing sample at azimuth_deg 90.0, elevation_deg 10.0"},
        {"azimuth_deg,elevation_deg,gain_db\n0,0,1\n90,0,1\n180,0,1\n270,0,1\n\n90,0,3\n", TRK_E_FORMAT, 7,
         "different gain"},
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
        trk_body_csv_err_t err;
        trk_status_t st = trk_body_table_parse_csv(cases[i].text, strlen(cases[i].text), &t, &err);
        if (st != cases[i].st || err.line != cases[i].line || strstr(err.msg, cases[i].msg) == NULL) {
            fail_msg("case %u: status %d line %u '%s'", (unsigned)i, (int)st, (unsigned)err.line, err.msg);
        }
    }
    assert_int_equal(trk_body_table_parse_csv(NULL, 0, &t, NULL), TRK_E_ARG);
}

static void test_csv_too_many(void **state)
{
    static char buf[65536];
    static trk_body_table_t t;
    trk_body_csv_err_t err;
    size_t n = 0;
    int i;
    (void)state;
    n += (size_t)sprintf(buf + n, "azimuth_deg,elevation_deg,gain_db\n");
    for (i = 0; i <= TRK_BODY_TABLE_MAX_AZ; i++) {
        n += (size_t)sprintf(buf + n, "%.4f,0,0\n", 360.0 * i / (TRK_BODY_TABLE_MAX_AZ + 1));
    }
    assert_int_equal(trk_body_table_parse_csv(buf, n, &t, &err), TRK_E_RANGE);
    assert_int_equal(err.line, TRK_BODY_TABLE_MAX_AZ + 2);
}

/* The shipped default tables are the parametric model, normalised as documented. */
static void test_example_tables(void **state)
{
    static const char *const files[] = {"chest", "back", "right_wrist", "left_wrist", "hand"};
    static const uint32_t mounts[] = {TRK_MOUNT_CHEST, TRK_MOUNT_BACK, TRK_MOUNT_RIGHT_WRIST,
                                      TRK_MOUNT_LEFT_WRIST, TRK_MOUNT_HAND};
    static char buf[131072];
    static trk_body_table_t t, ref;
    size_t i;
    (void)state;
    for (i = 0; i < sizeof(files) / sizeof(files[0]); i++) {
        char path[512];
        FILE *f;
        size_t n;
        uint32_t k;
        float a;
        trk_body_csv_err_t err;
        snprintf(path, sizeof(path), "%s/../examples/body/%s.csv", TRK_TEST_DATA_DIR, files[i]);
        f = fopen(path, "rb");
        if (f == NULL)
            fail_msg("cannot open %s", path);
        n = fread(buf, 1, sizeof(buf), f);
        fclose(f);
        if (trk_body_table_parse_csv(buf, n, &t, &err) != TRK_OK) {
            fail_msg("%s:%u: %s", path, (unsigned)err.line, err.msg);
        }
        assert_int_equal(trk_body_mount_defaults(mounts[i], NULL, NULL, &a), TRK_OK);
        assert_int_equal(trk_body_table_parametric(&ref, a, 1.5f, 1.0f, t.n_az, t.n_el), TRK_OK);
        assert_int_equal(trk_body_table_normalize(&ref, 0.0f), TRK_OK);
        for (k = 0; k < (uint32_t)t.n_az * t.n_el; k++) {
            if (fabsf(t.gain_db[k] - ref.gain_db[k]) > 0.006f) {
                fail_msg("%s: sample %u: %f vs %f", files[i], (unsigned)k, t.gain_db[k], ref.gain_db[k]);
            }
        }
    }
}

/* ---- binding, flags, the hook ---- */

static trk_cell_t g_cells[2] = {{0.5f, 0.5f, 0, 0, 0}, {5.5f, 0.5f, 0, 0, 0}};
static trk_ap_t g_aps[2] = {{100, 10.5f, 0.5f, 1.3f, 0.0f, 0}, {200, 0.5f, 0.5f, 2.5f, 0.0f, 0}};

static void tiny_site(trk_site_t *s)
{
    memset(s, 0, sizeof(*s));
    s->n_cells = 2;
    s->n_aps = 2;
    s->cells = g_cells;
    s->aps = g_aps;
}

static void test_prepare_and_flags(void **state)
{
    trk_body_t b;
    trk_meas_t m;
    uint32_t i;
    (void)state;
    trk_body_init(&b);
    b.never_after = 3;
    assert_int_equal(trk_body_add_tag(&b, 11, TRK_MOUNT_CHEST, NULL), TRK_OK);
    assert_int_equal(trk_body_add_tag(&b, 12, TRK_MOUNT_BACK, NULL), TRK_OK);
    assert_int_equal(trk_body_add_tag(&b, 13, TRK_MOUNT_RIGHT_WRIST, NULL), TRK_OK);
    assert_int_equal(trk_body_tag_flags(&b, 0), 0); /* nothing prepared yet */
    for (i = 0; i < 4; i++) {
        /* Tag 13 never reports; tag 12 reports only in the first two; an unknown tag 99
         * takes a slot; an empty slot names tag 12 later without it counting. */
        trk_meas_clear(&m, 1, (double)i);
        assert_int_equal(trk_meas_add(&m, 0, 99, 100, -60.0f), TRK_OK);
        assert_int_equal(trk_meas_add(&m, 1, 11, 100, -60.0f), TRK_OK);
        if (i < 2) {
            assert_int_equal(trk_meas_add(&m, 2, 12, 100, -61.0f), TRK_OK);
        } else {
            m.n_tags = 3;
            m.tags[2].tag_id = 12;
            m.tags[2].n_aps = 0;
        }
        assert_int_equal(trk_body_prepare(&b, &m), TRK_OK);
        assert_int_equal(b.slot_tag[0], -1);
        assert_int_equal(b.slot_tag[1], 0);
        assert_int_equal(b.slot_tag[2], i < 2 ? 1 : -1);
        assert_int_equal(b.n_unknown_tags, 1);
        assert_int_equal(trk_body_tag_flags(&b, 0), 0);
        assert_int_equal(trk_body_tag_flags(&b, 1), i < 2 ? 0u : TRK_BODY_TAG_MISSING);
        assert_int_equal(trk_body_tag_flags(&b, 2),
                         TRK_BODY_TAG_MISSING | (i + 1 >= 3 ? TRK_BODY_TAG_NEVER : 0u));
    }
    assert_int_equal(b.reports[0], 4);
    assert_int_equal(b.reports[1], 2);
    assert_int_equal(b.reports[2], 0);
    assert_int_equal(trk_body_tag_flags(&b, 7), 0);
    m.n_tags = TRK_MAX_TAGS + 1;
    assert_int_equal(trk_body_prepare(&b, &m), TRK_E_ARG);
}

static void test_hook_value(void **state)
{
    static trk_body_table_t tab;
    trk_site_t site;
    trk_body_t b;
    trk_meas_t m;
    trk_update_out_t out;
    float az, el;
    (void)state;
    tiny_site(&site);
    trk_body_init(&b);
    assert_int_equal(trk_body_add_tag(&b, 11, TRK_MOUNT_CHEST, NULL), TRK_OK);
    assert_int_equal(trk_body_add_tag(&b, 12, TRK_MOUNT_BACK, NULL), TRK_OK);
    b.tags[0].offset_db = -2.0f;
    b.tags[1].offset_db = -5.0f;
    b.model = TRK_BODY_MODEL_OU;
    trk_meas_clear(&m, 1, 0.0);
    assert_int_equal(trk_meas_add(&m, 0, 12, 100, -60.0f), TRK_OK); /* back tag in slot 0 */
    assert_int_equal(trk_meas_add(&m, 1, 11, 100, -60.0f), TRK_OK);
    assert_int_equal(trk_meas_add(&m, 2, 99, 100, -60.0f), TRK_OK); /* unknown */
    assert_int_equal(trk_body_prepare(&b, &m), TRK_OK);

    /* Heading unknown: only the calibration offsets. */
    assert_true(trk_body_comp(&b, &site, 0, 0, 0, 0) == -5.0f);
    assert_true(trk_body_comp(&b, &site, 0, 0, 1, 0) == -2.0f);
    assert_true(trk_body_comp(&b, &site, 0, 0, 2, 0) == 0.0f);
    assert_true(trk_body_comp(&b, &site, 0, 0, TRK_MAX_TAGS, 0) == 0.0f);

    /* Walking east (+x) towards AP 100 at x = 10.5: the chest faces it, the back is shadowed. */
    memset(&out, 0, sizeof(out));
    out.has_rt = 1;
    out.rt.heading = 0.0f;
    trk_body_observe(&b, &out);
    assert_true(b.heading == 0.0f);
    assert_true(trk_body_comp(&b, &site, 0, 0, 1, 0) == -2.0f + 3.0f);
    assert_true(trk_body_comp(&b, &site, 0, 0, 0, 0) == -5.0f - 3.0f);
    /* AP 200 is behind cell 1 (x 0.5 < 5.5). */
    assert_true(trk_body_comp(&b, &site, 1, 0, 1, 1) == -2.0f - 3.0f);
    assert_int_equal(trk_body_angles(&site, 1, 1, 0.0f, 1.3f, &az, &el), TRK_OK);
    assert_true(fabsf(fabsf(az) - PI_F) < 1e-5f);
    assert_true(fabsf(el - atan2f(1.2f, 5.0f)) < 1e-5f);
    assert_int_equal(trk_body_angles(&site, 2, 1, 0.0f, 1.3f, &az, &el), TRK_E_ARG);

    /* The o/u hook (by the AP's side of the tag) agrees with eq. 3.8 on the angle. */
    {
        int h;
        for (h = 0; h < 360; h++) {
            float hd = ((float)h + 0.37f) * DEG;
            uint32_t c, a, slot;
            out.rt.heading = hd;
            trk_body_observe(&b, &out);
            for (c = 0; c < 2; c++) {
                for (a = 0; a < 2; a++) {
                    for (slot = 0; slot < 2; slot++) {
                        const trk_body_tag_t *tg = &b.tags[b.slot_tag[slot]];
                        assert_int_equal(
                            trk_body_angles(&site, c, a, hd + tg->normal_deg * DEG, tg->height_m, &az, &el),
                            TRK_OK);
                        assert_true(trk_body_comp(&b, &site, c, c, slot, a) ==
                                    tg->offset_db + trk_body_ou(az, b.comp_db));
                    }
                }
            }
        }
        out.rt.heading = 0.0f;
        trk_body_observe(&b, &out);
    }

    /* Table model: chest facing the AP gets the table's front value. */
    assert_int_equal(trk_body_table_parametric(&tab, 12.0f, 1.5f, 1.0f, 72, 19), TRK_OK);
    assert_int_equal(trk_body_table_normalize(&tab, 6.0f), TRK_OK);
    b.model = TRK_BODY_MODEL_TABLE;
    b.tags[0].table = &tab; /* the chest tag (id 11, slot 1) */
    assert_true(fabsf(trk_body_comp(&b, &site, 0, 0, 1, 0) -
                      (-2.0f + trk_body_table_eval(&tab, 0.0f, 0.0f))) < 1e-5f);
    assert_true(trk_body_comp(&b, &site, 0, 0, 0, 0) == -5.0f); /* back tag has no table */

    /* No RT position: the heading stays; a restart forgets it. */
    out.has_rt = 0;
    trk_body_observe(&b, &out);
    assert_true(b.heading == 0.0f);
    out.restarted = 1;
    out.has_rt = 1;
    out.rt.heading = NAN;
    trk_body_observe(&b, &out);
    assert_true(isnan(b.heading));
    assert_int_equal(trk_body_set_heading(&b, 1.0f), TRK_E_STATE);
    b.heading_src = TRK_BODY_HEADING_EXTERNAL;
    assert_int_equal(trk_body_set_heading(&b, 1.0f), TRK_OK);
    assert_true(b.heading == 1.0f);
    out.rt.heading = 2.0f;
    trk_body_observe(&b, &out); /* external source: the tracker's heading is not taken */
    assert_true(b.heading == 1.0f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mounts),
        cmocka_unit_test(test_tags),
        cmocka_unit_test(test_ou_sign_and_zero_mean),
        cmocka_unit_test(test_table_sign_zero_mean_range),
        cmocka_unit_test(test_table_interpolation),
        cmocka_unit_test(test_orientation_error),
        cmocka_unit_test(test_csv_ok),
        cmocka_unit_test(test_csv_errors),
        cmocka_unit_test(test_csv_too_many),
        cmocka_unit_test(test_example_tables),
        cmocka_unit_test(test_prepare_and_flags),
        cmocka_unit_test(test_hook_value),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
