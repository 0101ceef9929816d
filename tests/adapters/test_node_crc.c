/* trka_crc16_ccitt() against a plain bit-at-a-time reference, linked alone from node_enc.c:
 * built with slicing by 8 (the default), with one lookup table (TRKA_NODE_CRC_TABLE=1) and
 * without (=0), so every variant a gateway or node firmware may choose is checked. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "trka/node.h"

/* CRC-16/CCITT-FALSE by definition: the message bits MSB first through the 0x1021 register. */
static uint16_t reference(uint16_t crc, const uint8_t *d, size_t n)
{
    size_t i;
    int b;
    for (i = 0; i < n; i++) {
        for (b = 7; b >= 0; b--) {
            unsigned in = (unsigned)(d[i] >> b) & 1u;
            unsigned top = ((unsigned)crc >> 15) & 1u;
            crc = (uint16_t)((unsigned)crc << 1);
            if (top ^ in) {
                crc = (uint16_t)(crc ^ 0x1021u);
            }
        }
    }
    return crc;
}

static void test_check_value(void **state)
{
    const uint8_t check[] = "123456789";
    (void)state;
    assert_int_equal(trka_crc16_ccitt(0xFFFF, check, 9), 0x29B1);
    assert_int_equal(trka_crc16_ccitt(0xFFFF, NULL, 0), 0xFFFF);
    assert_int_equal(trka_crc16_ccitt(trka_crc16_ccitt(0xFFFF, check, 4), check + 4, 5), 0x29B1);
}

static void test_every_byte_from_every_start(void **state)
{
    /* one byte from 0xFFFF and from a few other registers covers every table entry */
    static const uint16_t starts[] = {0xFFFFu, 0x0000u, 0x1D0Fu, 0x8000u, 0x0001u};
    size_t s;
    unsigned v;
    (void)state;
    for (s = 0; s < sizeof(starts) / sizeof(starts[0]); s++) {
        for (v = 0; v < 256; v++) {
            uint8_t b = (uint8_t)v;
            assert_int_equal(trka_crc16_ccitt(starts[s], &b, 1), reference(starts[s], &b, 1));
        }
    }
}

static void test_every_byte_at_every_lane(void **state)
{
    /* Each byte value at each of the 8 positions of a block (and of a block and a tail), from
     * registers whose two bytes take every value against it: every entry of every slicing
     * table, and the fold of the register into the first two lookups. */
    static const uint16_t starts[] = {0xFFFFu, 0x0000u, 0x1D0Fu, 0x8001u, 0x5AA5u};
    uint8_t m[11];
    size_t s, j, n;
    unsigned v;
    (void)state;
    for (s = 0; s < sizeof(starts) / sizeof(starts[0]); s++) {
        for (n = 8; n <= sizeof(m); n += 3) {
            for (j = 0; j < n; j++) {
                for (v = 0; v < 256; v++) {
                    size_t i;
                    for (i = 0; i < n; i++) {
                        m[i] = (uint8_t)(i * 37u + 11u);
                    }
                    m[j] = (uint8_t)v;
                    assert_int_equal(trka_crc16_ccitt(starts[s], m, n), reference(starts[s], m, n));
                }
            }
        }
    }
}

static void test_long_messages(void **state)
{
    uint8_t m[TRKA_NODE_PACKET_SIZE(TRKA_NODE_MAX_REPORTS)];
    uint32_t x = 0x12345678u;
    size_t i, n;
    (void)state;
    for (i = 0; i < sizeof(m); i++) {
        x = x * 1664525u + 1013904223u;
        m[i] = (uint8_t)(x >> 24);
    }
    for (n = 0; n <= sizeof(m); n += 3) {
        assert_int_equal(trka_crc16_ccitt(0xFFFF, m, n), reference(0xFFFF, m, n));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_check_value),
        cmocka_unit_test(test_every_byte_from_every_start),
        cmocka_unit_test(test_every_byte_at_every_lane),
        cmocka_unit_test(test_long_messages),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
