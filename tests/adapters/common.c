#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "common.h"

void sink_fn(void *user, const trka_frame_t *f)
{
    sink_t *s = user;
    if (s->n < SINK_MAX) {
        s->f[s->n] = *f;
    }
    s->n++;
}

static trka_counters_t prv_run(const char *adapter, const uint8_t *in, size_t len, size_t cut, size_t chunk,
                               sink_t *s)
{
    const trka_adapter_t *a = trka_adapter_find(adapter);
    trka_parser_t p;
    trka_counters_t c;
    size_t i;

    assert_non_null(a);
    memset(s, 0, sizeof(*s));
    assert_int_equal(trka_parser_init(&p, a, sink_fn, s), TRK_OK);
    if (chunk == 0) {
        assert_int_equal(trka_parser_feed(&p, in, cut), TRK_OK);
        assert_int_equal(trka_parser_feed(&p, in + cut, len - cut), TRK_OK);
    } else {
        for (i = 0; i < len; i += chunk) {
            assert_int_equal(trka_parser_feed(&p, in + i, len - i < chunk ? len - i : chunk), TRK_OK);
        }
    }
    assert_int_equal(trka_parser_finish(&p), TRK_OK);
    assert_int_equal(trka_parser_counters(&p, &c), TRK_OK);
    assert_int_equal(p.offset, len);
    return c;
}

trka_counters_t run_chunked(const char *adapter, const uint8_t *in, size_t len, size_t chunk, sink_t *s)
{
    return prv_run(adapter, in, len, len, chunk, s);
}

trka_counters_t run_split(const char *adapter, const uint8_t *in, size_t len, size_t cut, sink_t *s)
{
    return prv_run(adapter, in, len, cut, 0, s);
}

void assert_frame_eq(const trka_frame_t *w, const trka_frame_t *g)
{
    assert_int_equal(w->tag, g->tag);
    assert_int_equal(w->tag_mode, g->tag_mode);
    assert_int_equal(w->has_ap, g->has_ap);
    assert_int_equal(w->ap, g->ap);
    assert_int_equal(w->has_seq, g->has_seq);
    assert_int_equal(w->seq, g->seq);
    assert_true(w->rssi_dbm == g->rssi_dbm);
    assert_int_equal(w->has_lqi, g->has_lqi);
    assert_int_equal(w->lqi, g->lqi);
    assert_int_equal(w->t_kind, g->t_kind);
    assert_int_equal(w->t, g->t);
    assert_int_equal(w->has_channel, g->has_channel);
    assert_int_equal(w->channel, g->channel);
    assert_int_equal(w->has_pan, g->has_pan);
    assert_int_equal(w->pan, g->pan);
}
