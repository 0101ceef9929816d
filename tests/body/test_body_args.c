/* Argument and shape contracts of the body model (trk/body.h): table checks, the parametric
 * table's parameter ranges, normalisation of flat tables, CSV numbers in every accepted
 * form and out of range, body settings one bad field at a time, tag management limits. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "trk/body.h"
#include "../site/compile_util.h"
#include "../site/fixture.h"

static trk_body_table_t g_t;

static void flat_table(trk_body_table_t *t, uint16_t n_az, uint16_t n_el)
{
    uint32_t j;
    memset(t, 0, sizeof(*t));
    t->n_az = n_az;
    t->n_el = n_el;
    for (j = 0; j < n_el && j < TRK_BODY_TABLE_MAX_EL; j++) { /* n_el may be over the max */
        t->el_deg[j] = -80.0f + 10.0f * (float)j;
    }
}

static void test_table_check(void **state)
{
    (void)state;
    assert_int_equal(trk_body_table_check(NULL), TRK_E_ARG);
    flat_table(&g_t, 4, 2);
    assert_int_equal(trk_body_table_check(&g_t), TRK_OK);
    flat_table(&g_t, 3, 2);
    assert_int_equal(trk_body_table_check(&g_t), TRK_E_FORMAT);
    flat_table(&g_t, TRK_BODY_TABLE_MAX_AZ + 1, 2);
    assert_int_equal(trk_body_table_check(&g_t), TRK_E_FORMAT);
    flat_table(&g_t, 4, 0);
    assert_int_equal(trk_body_table_check(&g_t), TRK_E_FORMAT);
    flat_table(&g_t, 4, TRK_BODY_TABLE_MAX_EL + 1);
    assert_int_equal(trk_body_table_check(&g_t), TRK_E_FORMAT);
    flat_table(&g_t, 4, 2);
    g_t.el_deg[1] = g_t.el_deg[0]; /* not strictly ascending */
    assert_int_equal(trk_body_table_check(&g_t), TRK_E_FORMAT);
    flat_table(&g_t, 4, 2);
    g_t.el_deg[0] = -91.0f;
    assert_int_equal(trk_body_table_check(&g_t), TRK_E_FORMAT);
    g_t.el_deg[0] = NAN;
    assert_int_equal(trk_body_table_check(&g_t), TRK_E_FORMAT);
    flat_table(&g_t, 4, 2);
    g_t.el_deg[1] = 90.5f;
    assert_int_equal(trk_body_table_check(&g_t), TRK_E_FORMAT);
    flat_table(&g_t, 4, 2);
    g_t.gain_db[5] = INFINITY;
    assert_int_equal(trk_body_table_check(&g_t), TRK_E_FORMAT);
    /* Evaluation of no table or at no angle is 0, not an error. */
    flat_table(&g_t, 4, 1);
    g_t.gain_db[1] = 3.0f;
    assert_true(trk_body_table_eval(NULL, 0.0f, 0.0f) == 0.0f);
    assert_true(trk_body_table_eval(&g_t, NAN, 0.0f) == 0.0f);
    assert_true(trk_body_table_eval(&g_t, 0.0f, INFINITY) == 0.0f);
    /* One elevation row: the elevation does not matter. */
    assert_true(fabsf(trk_body_table_eval(&g_t, 1.57079633f, 1.0f) - 3.0f) < 1e-5f);
    g_t.n_az = 0;
    assert_true(trk_body_table_eval(&g_t, 0.0f, 0.0f) == 0.0f);
}

static void test_parametric_and_normalize(void **state)
{
    (void)state;
    assert_int_equal(trk_body_table_parametric(NULL, 10, 1.5f, 1, 8, 3), TRK_E_ARG);
    assert_int_equal(trk_body_table_parametric(&g_t, -1, 1.5f, 1, 8, 3), TRK_E_ARG);
    assert_int_equal(trk_body_table_parametric(&g_t, NAN, 1.5f, 1, 8, 3), TRK_E_ARG);
    assert_int_equal(trk_body_table_parametric(&g_t, 10, 0.0f, 1, 8, 3), TRK_E_ARG);
    assert_int_equal(trk_body_table_parametric(&g_t, 10, INFINITY, 1, 8, 3), TRK_E_ARG);
    assert_int_equal(trk_body_table_parametric(&g_t, 10, 1.5f, -1, 8, 3), TRK_E_ARG);
    assert_int_equal(trk_body_table_parametric(&g_t, 10, 1.5f, NAN, 8, 3), TRK_E_ARG);
    assert_int_equal(trk_body_table_parametric(&g_t, 10, 1.5f, 1, 3, 3), TRK_E_ARG);
    assert_int_equal(trk_body_table_parametric(&g_t, 10, 1.5f, 1, TRK_BODY_TABLE_MAX_AZ + 1, 3), TRK_E_ARG);
    assert_int_equal(trk_body_table_parametric(&g_t, 10, 1.5f, 1, 8, 1), TRK_E_ARG);
    assert_int_equal(trk_body_table_parametric(&g_t, 10, 1.5f, 1, 8, TRK_BODY_TABLE_MAX_EL + 1), TRK_E_ARG);
    assert_int_equal(trk_body_table_parametric(&g_t, 10, 1.5f, 1, 8, 3), TRK_OK);
    assert_true(fabsf(g_t.gain_db[8 + 4] - (-10.0f)) < 1e-4f); /* behind, at 0 deg elevation */
    assert_int_equal(trk_body_table_normalize(NULL, 1.0f), TRK_E_ARG);
    assert_int_equal(trk_body_table_normalize(&g_t, -1.0f), TRK_E_ARG);
    assert_int_equal(trk_body_table_normalize(&g_t, INFINITY), TRK_E_ARG);
    /* Normalising without scaling leaves zero-mean rows. */
    assert_int_equal(trk_body_table_normalize(&g_t, 0.0f), TRK_OK);
    {
        double sum = 0.0;
        int i;
        for (i = 0; i < 8; i++) {
            sum += g_t.gain_db[8 + i];
        }
        assert_true(fabs(sum) < 1e-4);
    }
    /* A flat table stays all zeros whatever the range. */
    flat_table(&g_t, 4, 2);
    g_t.gain_db[0] = g_t.gain_db[1] = g_t.gain_db[2] = g_t.gain_db[3] = 2.0f;
    assert_int_equal(trk_body_table_normalize(&g_t, 6.0f), TRK_OK);
    assert_true(g_t.gain_db[0] == 0.0f && g_t.gain_db[3] == 0.0f);
    flat_table(&g_t, 3, 2);
    assert_int_equal(trk_body_table_normalize(&g_t, 6.0f), TRK_E_FORMAT);
}

/* Four azimuths of one row with the given gain text for azimuth 90. */
static trk_status_t parse_gain(const char *gain, trk_body_csv_err_t *err)
{
    char buf[256];
    int n = snprintf(buf, sizeof(buf),
                     "azimuth_deg,elevation_deg,gain_db\n0,0,0\n90,0,%s\n180,0,0\n270,0,0\n", gain);
    return trk_body_table_parse_csv(buf, (size_t)n, &g_t, err);
}

static void test_csv_numbers(void **state)
{
    static const struct {
        const char *text;
        float want;
    } ok[] = {{"+2.5", 2.5f}, {"-1e1", -10.0f}, {"1E+1", 10.0f}, {"25e-1", 2.5f},
              {".5", 0.5f},   {"3.", 3.0f},     {" 4\t", 4.0f},  {"1e0999", 0.0f}};
    static const char *bad[] = {"1e", "1e+", "e5", "-", "1e40", "1x", "", "+"};
    trk_body_csv_err_t err;
    size_t i;
    (void)state;
    for (i = 0; i + 1 < sizeof(ok) / sizeof(ok[0]); i++) {
        if (parse_gain(ok[i].text, &err) != TRK_OK) {
            fail_msg("'%s': line %u %s", ok[i].text, (unsigned)err.line, err.msg);
        }
        assert_true(fabsf(g_t.gain_db[1] - ok[i].want) < 1e-5f);
    }
    /* An exponent with too many digits is out of range, not wrapped to a small one. */
    assert_int_equal(parse_gain("1e0999", &err), TRK_E_FORMAT);
    for (i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
        if (parse_gain(bad[i], &err) != TRK_E_FORMAT || err.line != 3 || strstr(err.msg, "gain_db") == NULL) {
            fail_msg("'%s' accepted or misreported: line %u %s", bad[i], (unsigned)err.line, err.msg);
        }
    }
    /* Negative azimuths are taken modulo 360; beyond +-360 they are refused. */
    {
        static const char neg[] = "azimuth_deg,elevation_deg,gain_db\n0,0,0\n-270,0,1\n"
                                  "-180,0,0\n-90,0,0\n";
        static const char far[] = "azimuth_deg,elevation_deg,gain_db\n0,0,0\n361,0,1\n";
        static const char el[] = "azimuth_deg,elevation_deg,gain_db\n0,-90.5,0\n";
        assert_int_equal(trk_body_table_parse_csv(neg, strlen(neg), &g_t, &err), TRK_OK);
        assert_true(g_t.gain_db[1] == 1.0f);
        assert_int_equal(trk_body_table_parse_csv(far, strlen(far), &g_t, &err), TRK_E_FORMAT);
        assert_int_equal(err.line, 3);
        assert_int_equal(trk_body_table_parse_csv(el, strlen(el), &g_t, &err), TRK_E_FORMAT);
        assert_int_equal(err.line, 2);
        assert_int_equal(trk_body_table_parse_csv(el, strlen(el), NULL, &err), TRK_E_ARG);
        assert_int_equal(trk_body_table_parse_csv(el, strlen(el), &g_t, NULL), TRK_E_FORMAT);
    }
    /* Below -360 is refused too; 360 is azimuth 0 again; a header with other names or
     * fields is not the header. */
    {
        static const char below[] = "azimuth_deg,elevation_deg,gain_db\n-361,0,1\n";
        static const char full[] = "azimuth_deg,elevation_deg,gain_db\n0,0,5\n90,0,0\n"
                                   "180,0,0\n270,0,0\n360,0,5\n";
        static const char hdr2[] = "azimuth_deg,elevation_deg\n0,0\n";
        static const char hdr3[] = "azimuth_deg,elevation_deg,gain_dbx\n0,0,1\n";
        assert_int_equal(trk_body_table_parse_csv(below, strlen(below), &g_t, &err), TRK_E_FORMAT);
        assert_int_equal(err.line, 2);
        assert_int_equal(trk_body_table_parse_csv(full, strlen(full), &g_t, &err), TRK_OK);
        assert_int_equal(g_t.n_az, 4);
        assert_true(g_t.gain_db[0] == 5.0f);
        assert_int_equal(trk_body_table_parse_csv(hdr2, strlen(hdr2), &g_t, &err), TRK_E_FORMAT);
        assert_int_equal(err.line, 1);
        assert_int_equal(trk_body_table_parse_csv(hdr3, strlen(hdr3), &g_t, &err), TRK_E_FORMAT);
        assert_int_equal(err.line, 1);
    }
    /* More elevation rows than TRK_BODY_TABLE_MAX_EL: a range error at the first extra row. */
    {
        char buf[4096];
        size_t n = (size_t)snprintf(buf, sizeof buf, "azimuth_deg,elevation_deg,gain_db\n");
        int j;
        for (j = 0; j <= TRK_BODY_TABLE_MAX_EL; j++) {
            n += (size_t)snprintf(buf + n, sizeof buf - n, "0,%d,0\n", -90 + j);
        }
        assert_int_equal(trk_body_table_parse_csv(buf, n, &g_t, &err), TRK_E_RANGE);
        assert_int_equal(err.line, TRK_BODY_TABLE_MAX_EL + 2);
    }
}

static void test_body_settings(void **state)
{
    trk_body_t b;
    trk_body_mount_t mnt;
    uint32_t idx, i;
    float nd, h, a;
    (void)state;
    trk_body_init(&b);
    assert_int_equal(trk_body_check(&b), TRK_OK);
    assert_int_equal(trk_body_check(NULL), TRK_E_ARG);
    assert_int_equal(trk_body_add_tag(NULL, 1, TRK_MOUNT_CHEST, &idx), TRK_E_ARG);
    assert_int_equal(trk_body_add_tag(&b, 1, TRK_MOUNT_COUNT, &idx), TRK_E_ARG);
    assert_int_equal(trk_body_add_tag(&b, 1, TRK_MOUNT_CHEST, &idx), TRK_OK);
    assert_int_equal(trk_body_add_tag(&b, 1, TRK_MOUNT_BACK, &idx), TRK_E_ARG); /* duplicate */
    for (i = 1; i < TRK_MAX_TAGS; i++) {
        assert_int_equal(trk_body_add_tag(&b, 100 + i, TRK_MOUNT_HAND, NULL), TRK_OK);
    }
    assert_int_equal(trk_body_add_tag(&b, 999, TRK_MOUNT_HAND, NULL), TRK_E_RANGE);
    assert_int_equal(trk_body_check(&b), TRK_OK);
#define BAD(stmt, want)                                                                                      \
    do {                                                                                                     \
        trk_body_t c = b;                                                                                    \
        c.stmt;                                                                                              \
        assert_int_equal(trk_body_check(&c), want);                                                          \
    } while (0)
    BAD(model = TRK_BODY_MODEL_TABLE + 1, TRK_E_ARG);
    BAD(heading_src = TRK_BODY_HEADING_EXTERNAL + 1, TRK_E_ARG);
    BAD(comp_db = NAN, TRK_E_ARG);
    BAD(comp_db = -1.0f, TRK_E_ARG);
    BAD(never_after = 0, TRK_E_ARG);
    BAD(n_tags = TRK_MAX_TAGS + 1, TRK_E_RANGE);
    BAD(tags[0].mount = TRK_MOUNT_COUNT, TRK_E_ARG);
    BAD(tags[0].normal_deg = INFINITY, TRK_E_ARG);
    BAD(tags[0].height_m = NAN, TRK_E_ARG);
    BAD(tags[0].offset_db = NAN, TRK_E_ARG);
    BAD(tags[1].tag_id = 1, TRK_E_ARG);
#undef BAD
    /* A table of a bad shape is a state error only under the table model. */
    flat_table(&g_t, 3, 1);
    b.tags[0].table = &g_t;
    assert_int_equal(trk_body_check(&b), TRK_OK);
    b.model = TRK_BODY_MODEL_TABLE;
    assert_int_equal(trk_body_check(&b), TRK_E_STATE);
    assert_int_equal(trk_body_install(&b, NULL), TRK_E_ARG);
    /* Mounts: every name round-trips; bad values are refused or named "?". */
    for (i = 0; i < TRK_MOUNT_COUNT; i++) {
        assert_int_equal(trk_body_mount_parse(trk_body_mount_name(i), &mnt), TRK_OK);
        assert_int_equal(mnt, i);
        assert_int_equal(trk_body_mount_defaults(i, &nd, &h, &a), TRK_OK);
    }
    assert_int_equal(trk_body_mount_parse("handheld", &mnt), TRK_OK);
    assert_int_equal(mnt, TRK_MOUNT_HAND);
    assert_int_equal(trk_body_mount_parse("knee", &mnt), TRK_E_NOTFOUND);
    assert_int_equal(trk_body_mount_parse(NULL, &mnt), TRK_E_ARG);
    assert_int_equal(trk_body_mount_parse("chest", NULL), TRK_E_ARG);
    assert_string_equal(trk_body_mount_name(TRK_MOUNT_COUNT), "?");
    assert_int_equal(trk_body_mount_defaults(TRK_MOUNT_COUNT, &nd, &h, &a), TRK_E_ARG);
    assert_int_equal(trk_body_mount_defaults(TRK_MOUNT_BACK, NULL, NULL, NULL), TRK_OK);
}

static void test_body_state_calls(void **state)
{
    trk_body_t b;
    trk_meas_t m;
    (void)state;
    trk_body_init(&b);
    assert_int_equal(trk_body_add_tag(&b, 7, TRK_MOUNT_CHEST, NULL), TRK_OK);
    assert_int_equal(trk_body_set_heading(&b, 1.0f), TRK_E_STATE); /* source TRACKER */
    b.heading_src = TRK_BODY_HEADING_EXTERNAL;
    assert_int_equal(trk_body_set_heading(NULL, 1.0f), TRK_E_ARG);
    assert_int_equal(trk_body_set_heading(&b, INFINITY), TRK_E_ARG);
    assert_int_equal(trk_body_set_heading(&b, NAN), TRK_OK);
    assert_true(isnan(b.heading));
    assert_int_equal(trk_body_set_heading(&b, 1.0f), TRK_OK);
    trk_meas_clear(&m, 1, 0.0);
    assert_int_equal(trk_body_prepare(NULL, &m), TRK_E_ARG);
    assert_int_equal(trk_body_prepare(&b, NULL), TRK_E_ARG);
    m.n_tags = TRK_MAX_TAGS + 1;
    assert_int_equal(trk_body_prepare(&b, &m), TRK_E_ARG);
    trk_body_observe(NULL, NULL); /* ignored */
    trk_body_observe(&b, NULL);
    assert_int_equal(trk_body_tag_flags(NULL, 0), 0);
    assert_int_equal(trk_body_tag_flags(&b, 1), 0);
    /* An empty measurement: the configured tag is missing. */
    m.n_tags = 0;
    assert_int_equal(trk_body_prepare(&b, &m), TRK_OK);
    assert_true((trk_body_tag_flags(&b, 0) & TRK_BODY_TAG_MISSING) != 0);
    assert_true(trk_body_orientation_error_deg(NAN, 0.0f) != trk_body_orientation_error_deg(NAN, 0.0f));
    assert_true(fabsf(trk_body_orientation_error_deg(350.0f, 10.0f) - 20.0f) < 1e-4f);
}

static void test_geom_args(void **state)
{
    trk_site_t s;
    size_t bytes;
    float az, el;
    uint64_t buf[8];
    float heights[1] = {1.0f};
    const trk_body_geom_t *g;
    (void)state;
    memset(&s, 0, sizeof(s));
    assert_int_equal(trk_body_geom_size(NULL, 1, &bytes), TRK_E_ARG);
    assert_int_equal(trk_body_geom_size(&s, 1, NULL), TRK_E_ARG);
    assert_int_equal(trk_body_geom_size(&s, 0, &bytes), TRK_E_ARG);
    assert_int_equal(trk_body_geom_size(&s, TRK_BODY_GEOM_MAX_HEIGHTS + 1, &bytes), TRK_E_ARG);
    assert_int_equal(trk_body_geom_size(&s, 1, &bytes), TRK_OK);
    assert_int_equal(trk_body_geom_init(NULL, sizeof(buf), &s, heights, 1, &g), TRK_E_ARG);
    assert_int_equal(trk_body_geom_init(buf, sizeof(buf), &s, NULL, 1, &g), TRK_E_ARG);
    assert_int_equal(trk_body_geom_init(buf, sizeof(buf), &s, heights, 1, NULL), TRK_E_ARG);
    assert_int_equal(trk_body_geom_init((char *)buf + 1, sizeof(buf) - 1, &s, heights, 1, &g), TRK_E_ARG);
    heights[0] = NAN;
    assert_int_equal(trk_body_geom_init(buf, sizeof(buf), &s, heights, 1, &g), TRK_E_ARG);
    assert_int_equal(trk_body_angles(NULL, 0, 0, 0.0f, 1.0f, &az, &el), TRK_E_ARG);
    assert_int_equal(trk_body_angles(&s, 0, 0, 0.0f, 1.0f, &az, &el), TRK_E_ARG); /* no cell */
}

/* Angles and the compensation hook on a compiled site: argument errors, the AP straight
 * above a tag (azimuth 0), slots that name no configured tag, and the OU model's sign by
 * the side of the AP. */
static void test_angles_and_hook(void **state)
{
    static fixture_t f;
    trk_site_store_t st;
    const trk_site_t *s;
    trk_body_t b;
    trk_meas_t m;
    float az, el;
    uint32_t c;
    void *ws;
    (void)state;
    fx_two_rooms(&f);
    f.aps[0].y = 1.5f; /* over a cell centre */
    ws = compile_or_die(&f.plan, &st);
    assert_non_null(ws);
    s = &st.site;
    assert_int_equal(trk_body_angles(s, 0, 0, 0.0f, 1.0f, NULL, &el), TRK_E_ARG);
    assert_int_equal(trk_body_angles(s, 0, 0, 0.0f, 1.0f, &az, NULL), TRK_E_ARG);
    assert_int_equal(trk_body_angles(s, 0, s->n_aps, 0.0f, 1.0f, &az, &el), TRK_E_ARG);
    assert_int_equal(trk_body_angles(s, s->n_cells, 0, 0.0f, 1.0f, &az, &el), TRK_E_ARG);
    assert_int_equal(trk_body_angles(s, 0, 0, NAN, 1.0f, &az, &el), TRK_E_ARG);
    assert_int_equal(trk_body_angles(s, 0, 0, 0.0f, INFINITY, &az, &el), TRK_E_ARG);
    /* The cell under AP 1 (2.5, 1.5): the AP is straight above, azimuth 0, elevation > 0. */
    c = trk_site_cell_at(s, 0, 2.5f, 1.5f);
    assert_int_not_equal(c, TRK_CELL_NONE);
    assert_true(s->cells[c].x == 2.5f && s->cells[c].y == 1.5f);
    assert_int_equal(trk_body_angles(s, c, 0, 0.3f, 1.0f, &az, &el), TRK_OK);
    assert_true(az == 0.0f);
    assert_true(el > 0.0f);
    /* The hook: one chest tag (offset 2 dB), OU model, heading +x (set externally). */
    trk_body_init(&b);
    b.model = TRK_BODY_MODEL_OU;
    b.comp_db = 6.0f;
    b.heading_src = TRK_BODY_HEADING_EXTERNAL;
    assert_int_equal(trk_body_add_tag(&b, 7, TRK_MOUNT_CHEST, NULL), TRK_OK);
    b.tags[0].offset_db = 2.0f;
    trk_meas_clear(&m, 1, 0.0);
    assert_int_equal(trk_meas_add(&m, 0, 7, s->aps[0].id, -50.0f), TRK_OK);
    assert_int_equal(trk_body_prepare(&b, &m), TRK_OK);
    assert_true(trk_body_comp(NULL, s, c, c, 0, 0) == 0.0f);
    assert_true(trk_body_comp(&b, s, c, c, TRK_MAX_TAGS, 0) == 0.0f);
    assert_true(trk_body_comp(&b, s, c, c, 1, 0) == 0.0f); /* slot 1 is not bound */
    /* Heading unknown: the offset alone. */
    assert_true(trk_body_comp(&b, s, c, c, 0, 0) == 2.0f);
    assert_int_equal(trk_body_set_heading(&b, 0.0f), TRK_OK);
    assert_true(trk_body_comp(&b, NULL, c, c, 0, 0) == 2.0f);
    assert_true(trk_body_comp(&b, s, s->n_cells, c, 0, 0) == 2.0f);
    assert_true(trk_body_comp(&b, s, c, c, 0, s->n_aps) == 2.0f);
    /* From the west room's cell at (0.5, 1.5), AP 1 at x 2.5 is in front (heading +x, chest
     * normal 0): +comp/2; from (4.5, 1.5) it is behind: -comp/2. */
    c = trk_site_cell_at(s, 0, 0.5f, 1.5f);
    assert_true(fabsf(trk_body_comp(&b, s, c, c, 0, 0) - 5.0f) < 1e-5f);
    c = trk_site_cell_at(s, 0, 4.5f, 1.5f);
    assert_true(fabsf(trk_body_comp(&b, s, c, c, 0, 0) - (-1.0f)) < 1e-5f);
    free(ws);
}

/* Fine grids (trk_body_fine_size / _init): argument, count, table-shape and size errors on a
 * compiled site's geometry, then a grid that builds. */
static void test_fine_args(void **state)
{
    static fixture_t f;
    static trk_body_table_t good, bad;
    trk_site_store_t st;
    const trk_body_geom_t *g;
    const trk_body_fine_t *fine;
    const trk_body_table_t *tabs[2];
    float heights[1] = {1.3f};
    size_t gsz, fsz;
    unsigned char *graw, *fraw, *gbuf, *fbuf;
    void *ws;
    (void)state;
    fx_two_rooms(&f);
    ws = compile_or_die(&f.plan, &st);
    assert_non_null(ws);
    assert_int_equal(trk_body_geom_size(&st.site, 1, &gsz), TRK_OK);
    graw = malloc(gsz + TRK_ALIGN);
    assert_non_null(graw);
    gbuf = graw + (TRK_ALIGN - (uintptr_t)graw % TRK_ALIGN) % TRK_ALIGN;
    assert_int_equal(trk_body_geom_init(gbuf, gsz, &st.site, heights, 1, &g), TRK_OK);
    assert_int_equal(trk_body_fine_size(NULL, 1, &fsz), TRK_E_ARG);
    assert_int_equal(trk_body_fine_size(g, 1, NULL), TRK_E_ARG);
    assert_int_equal(trk_body_fine_size(g, 0, &fsz), TRK_E_ARG);
    assert_int_equal(trk_body_fine_size(g, TRK_BODY_FINE_MAX_TABLES + 1, &fsz), TRK_E_ARG);
    assert_int_equal(trk_body_fine_size(g, 1, &fsz), TRK_OK);
    fraw = malloc(fsz + 2 * TRK_ALIGN);
    assert_non_null(fraw);
    fbuf = fraw + (TRK_ALIGN - (uintptr_t)fraw % TRK_ALIGN) % TRK_ALIGN;
    assert_int_equal(trk_body_table_parametric(&good, 12.0f, 1.5f, 1.0f, 8, 3), TRK_OK);
    flat_table(&bad, 3, 1);
    tabs[0] = &good;
    tabs[1] = NULL;
    assert_int_equal(trk_body_fine_init(NULL, fsz, g, tabs, 1, &fine), TRK_E_ARG);
    assert_int_equal(trk_body_fine_init(fbuf, fsz, g, NULL, 1, &fine), TRK_E_ARG);
    assert_int_equal(trk_body_fine_init(fbuf, fsz, g, tabs, 1, NULL), TRK_E_ARG);
    assert_int_equal(trk_body_fine_init(fbuf + 1, fsz, g, tabs, 1, &fine), TRK_E_ARG);
    assert_int_equal(trk_body_fine_init(fbuf, fsz, g, tabs, 0, &fine), TRK_E_ARG);
    assert_int_equal(trk_body_fine_init(fbuf, fsz, g, tabs, 2, &fine), TRK_E_ARG); /* NULL table */
    tabs[0] = &bad;
    assert_int_equal(trk_body_fine_init(fbuf, fsz, g, tabs, 1, &fine), TRK_E_FORMAT);
    tabs[0] = &good;
    assert_int_equal(trk_body_fine_init(fbuf, fsz - 1, g, tabs, 1, &fine), TRK_E_NOMEM);
    assert_int_equal(trk_body_fine_init(fbuf, fsz, g, tabs, 1, &fine), TRK_OK);
    assert_non_null(fine);
    free(fraw);
    free(graw);
    free(ws);
}

/* The per-direction formula is the one the parametric tables sample (same doubles, so equal
 * after the table's float rounding), and its array form checks what the scalar one does not. */
static void test_param_gain(void **state)
{
    double az[3] = {0.0, 3.14159265358979, 1.5707963267949}, el[3] = {0.0, 0.0, 1.0}, out[3];
    uint32_t i, j;
    (void)state;
    assert_int_equal(trk_body_table_parametric(&g_t, 12.0f, 1.5f, 1.0f, 8, 5), TRK_OK);
    for (j = 0; j < 5; j++) {
        for (i = 0; i < 8; i++) {
            double a = 2.0 * 3.14159265358979323846 * (double)i / 8.0;
            double e = (-90.0 + 45.0 * (double)j) * 3.14159265358979323846 / 180.0;
            assert_true(g_t.gain_db[j * 8u + i] == (float)trk_body_param_gain(12.0, 1.5, 1.0, a, e));
        }
    }
    assert_int_equal(trk_body_param_gains(12.0, 1.5, 1.0, az, el, 3, out), TRK_OK);
    assert_true(out[0] == 0.0);              /* towards the normal: no loss */
    assert_true(fabs(out[1] + 12.0) < 1e-9); /* straight behind: a_max */
    assert_true(fabs(out[2] + 12.0 * pow(0.5, 1.5) * cos(1.0)) < 1e-12);
    assert_int_equal(trk_body_param_gains(12.0, 1.5, 1.0, NULL, NULL, 0, NULL), TRK_OK);
    assert_int_equal(trk_body_param_gains(12.0, 1.5, 1.0, NULL, el, 3, out), TRK_E_ARG);
    assert_int_equal(trk_body_param_gains(12.0, 1.5, 1.0, az, NULL, 3, out), TRK_E_ARG);
    assert_int_equal(trk_body_param_gains(12.0, 1.5, 1.0, az, el, 3, NULL), TRK_E_ARG);
    assert_int_equal(trk_body_param_gains(-1.0, 1.5, 1.0, az, el, 3, out), TRK_E_ARG);
    assert_int_equal(trk_body_param_gains(NAN, 1.5, 1.0, az, el, 3, out), TRK_E_ARG);
    assert_int_equal(trk_body_param_gains(12.0, 0.0, 1.0, az, el, 3, out), TRK_E_ARG);
    assert_int_equal(trk_body_param_gains(12.0, INFINITY, 1.0, az, el, 3, out), TRK_E_ARG);
    assert_int_equal(trk_body_param_gains(12.0, 1.5, -1.0, az, el, 3, out), TRK_E_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_table_check),      cmocka_unit_test(test_parametric_and_normalize),
        cmocka_unit_test(test_csv_numbers),      cmocka_unit_test(test_body_settings),
        cmocka_unit_test(test_body_state_calls), cmocka_unit_test(test_geom_args),
        cmocka_unit_test(test_angles_and_hook),  cmocka_unit_test(test_fine_args),
        cmocka_unit_test(test_param_gain),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
