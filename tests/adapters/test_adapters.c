/* Every adapter on real example packets (protocols.md) and hand-built ones: whole, split at
 * every byte, fed in chunks of 1..17 bytes, with garbage before and between packets, with
 * garbage inside a packet and with a packet cut short (that packet is bad, the next is found). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "common.h"
#include "examples.h"
#include "trka/adapter.h"

/* Build the input: units in order; `gap` garbage before unit `at` (or inside it at its
 * middle when inside), unit `cut` truncated to half its length. */
static size_t build(const acase_t *c, uint8_t *out, size_t at, int inside, size_t cut)
{
    size_t n = 0, i, gl = strlen(c->garbage);
    if (c->garbage == bin_garbage) {
        gl = sizeof(bin_garbage) - 1;
    }
    for (i = 0; i < c->nu; i++) {
        size_t len = c->u[i].n, half = len / 2;
        if (i == at && !inside) {
            memcpy(out + n, c->garbage, gl);
            n += gl;
        }
        if (i == at && inside) {
            memcpy(out + n, c->u[i].b, half);
            n += half;
            memcpy(out + n, c->garbage, gl);
            n += gl;
            memcpy(out + n, c->u[i].b + half, len - half);
            n += len - half;
        } else if (i == cut) {
            memcpy(out + n, c->u[i].b, half);
            n += half;
        } else {
            memcpy(out + n, c->u[i].b, len);
            n += len;
        }
    }
    return n;
}

static size_t glen(const acase_t *c)
{
    return c->garbage == bin_garbage ? sizeof(bin_garbage) - 1 : strlen(c->garbage);
}

static void expect_all(const acase_t *c, const sink_t *s, trka_counters_t k)
{
    size_t i;
    assert_int_equal(s->n, c->nwant);
    for (i = 0; i < c->nwant; i++) {
        assert_frame_eq(&c->want[i], &s->f[i]);
    }
    assert_int_equal(k.frames_good, c->nwant);
    assert_int_equal(k.frames_bad, 0);
}

/* Frames expected when unit `lost` yields nothing. */
static void expect_without(const acase_t *c, const sink_t *s, size_t lost)
{
    size_t i, w = 0, first = 0, got = 0;
    for (i = 0; i < lost; i++) {
        first += c->u[i].frames;
    }
    for (i = 0; i < c->nwant; i++) {
        if (i >= first && i < first + c->u[lost].frames) {
            continue;
        }
        assert_true(got < s->n);
        assert_frame_eq(&c->want[i], &s->f[got]);
        got++;
        w++;
    }
    assert_int_equal(s->n, w);
}

static void test_clean(void **state)
{
    uint8_t in[2048];
    size_t ci;
    (void)state;
    for (ci = 0; ci < N(cases); ci++) {
        const acase_t *c = &cases[ci];
        size_t n = build(c, in, SIZE_MAX, 0, SIZE_MAX), cut, chunk;
        sink_t s;
        trka_counters_t k = run_chunked(c->adapter, in, n, 0, &s);
        print_message("%s: %u bytes\n", c->adapter, (unsigned)n);
        expect_all(c, &s, k);
        assert_int_equal(k.frames_ignored, c->ignored);
        assert_int_equal(k.bytes_skipped, c->skipped);
        for (cut = 0; cut <= n; cut++) {
            k = run_split(c->adapter, in, n, cut, &s);
            expect_all(c, &s, k);
            assert_int_equal(k.bytes_skipped, c->skipped);
        }
        for (chunk = 1; chunk <= 17; chunk++) {
            k = run_chunked(c->adapter, in, n, chunk, &s);
            expect_all(c, &s, k);
        }
    }
}

static void test_garbage_between(void **state)
{
    uint8_t in[2048];
    size_t ci, at;
    (void)state;
    for (ci = 0; ci < N(cases); ci++) {
        const acase_t *c = &cases[ci];
        for (at = 0; at <= c->nu; at++) { /* at == nu: garbage at the end */
            sink_t s;
            size_t n = build(c, in, at, 0, SIZE_MAX), chunk;
            trka_counters_t k;
            if (at == c->nu) {
                memcpy(in + n, c->garbage, glen(c));
                n += glen(c);
            }
            for (chunk = 0; chunk <= 7; chunk += 7) {
                k = run_chunked(c->adapter, in, n, chunk, &s);
                expect_all(c, &s, k);
                assert_int_equal(k.bytes_skipped, c->skipped + glen(c));
                assert_int_equal(k.frames_ignored, c->ignored);
            }
        }
    }
}

static void test_garbage_inside(void **state)
{
    uint8_t in[2048];
    size_t ci, at;
    (void)state;
    for (ci = 0; ci < N(cases); ci++) {
        const acase_t *c = &cases[ci];
        if (!c->has_check) {
            continue; /* sensniff has no checksum: see test_cut_short */
        }
        for (at = 0; at < c->nu; at++) {
            sink_t s;
            size_t n;
            trka_counters_t k;
            if (c->u[at].frames == 0) {
                continue;
            }
            n = build(c, in, at, 1, SIZE_MAX);
            k = run_chunked(c->adapter, in, n, 5, &s);
            expect_without(c, &s, at);
            assert_true(k.frames_bad >= 1);
        }
    }
}

static void test_cut_short(void **state)
{
    uint8_t in[2048];
    size_t ci, cut;
    (void)state;
    for (ci = 0; ci < N(cases); ci++) {
        const acase_t *c = &cases[ci];
        if (strcmp(c->adapter, "csv") == 0 || strcmp(c->adapter, "sensniff") == 0) {
            /* CSV rows have no start marker: a cut row swallows the next one. sensniff
             * frames are read by their length field, as the official host reads them, so a
             * cut frame swallows the start of the next one too (test_host_rules.c). */
            continue;
        }
        for (cut = 0; cut + 1 < c->nu; cut++) {
            sink_t s;
            size_t n;
            trka_counters_t k;
            if (c->u[cut].frames == 0) {
                continue;
            }
            n = build(c, in, SIZE_MAX, 0, cut);
            k = run_chunked(c->adapter, in, n, 3, &s);
            expect_without(c, &s, cut);
            assert_true(k.frames_bad >= 1);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_clean),
        cmocka_unit_test(test_garbage_between),
        cmocka_unit_test(test_garbage_inside),
        cmocka_unit_test(test_cut_short),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
