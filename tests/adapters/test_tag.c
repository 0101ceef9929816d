/* trka/tag.h: every accepted form of a tag address, strict (configs) and loose (CSV), and the
 * one canonical text back. Forms: IEEE 802.15.4 short (16-bit) and extended (EUI-64, IEEE
 * "Guidelines for 64-bit Global Identifier") addresses, BLE device addresses (MAC-48, Bluetooth
 * Core Spec. Vol 6 Part B 1.3, written as six ':'-separated octets, most significant first). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "trka/tag.h"

typedef struct tcase {
    const char *in;
    unsigned flags;
    trk_status_t st;
    uint64_t tag;
    uint8_t mode;
    const char *canon; /* trka_tag_format() of the result */
} tcase_t;

static const tcase_t k_cases[] = {
    {"0x11f4", 0, TRK_OK, 0x11F4, 16, "0x11f4"},
    {"0X1", 0, TRK_OK, 0x1, 16, "0x0001"},
    {"0x0011223344556677", 0, TRK_OK, 0x0011223344556677u, 64, "0x0011223344556677"},
    {"0011223344556677", 0, TRK_OK, 0x0011223344556677u, 64, "0x0011223344556677"},
    {"00:11:22:33:44:55:66:77", 0, TRK_OK, 0x0011223344556677u, 64, "0x0011223344556677"},
    {"AA:BB:CC:DD:EE:FF", 0, TRK_OK, 0xAABBCCDDEEFFu, 48, "aa:bb:cc:dd:ee:ff"},
    {"aabbccddeeff", 0, TRK_OK, 0xAABBCCDDEEFFu, 48, "aa:bb:cc:dd:ee:ff"},
    {"112233445566", 0, TRK_OK, 0x112233445566u, 48, "11:22:33:44:55:66"},
    /* strict: ambiguous lengths and decimal are typos in a config */
    {"4596", 0, TRK_E_FORMAT, 0, 0, NULL},
    {"0x12345", 0, TRK_E_FORMAT, 0, 0, NULL},
    /* loose (CSV): decimal, and 0x + 5..15 digits */
    {"4596", TRKA_TAG_LOOSE, TRK_OK, 4596, 16, "0x11f4"},
    {"70000", TRKA_TAG_LOOSE, TRK_OK, 70000, 64, "0x0000000000011170"},
    {"0x12345", TRKA_TAG_LOOSE, TRK_OK, 0x12345, 64, "0x0000000000012345"},
    {"aa:bb:cc:dd:ee:ff", TRKA_TAG_LOOSE, TRK_OK, 0xAABBCCDDEEFFu, 48, "aa:bb:cc:dd:ee:ff"},
    /* never a tag */
    {"", TRKA_TAG_LOOSE, TRK_E_FORMAT, 0, 0, NULL},
    {"0x", TRKA_TAG_LOOSE, TRK_E_FORMAT, 0, 0, NULL},
    {"0xzz", TRKA_TAG_LOOSE, TRK_E_FORMAT, 0, 0, NULL},
    {"0x00112233445566778", TRKA_TAG_LOOSE, TRK_E_FORMAT, 0, 0, NULL},
    {"0:12:4b:00:01:02:03:04", 0, TRK_E_FORMAT, 0, 0, NULL},
    {"aa:bb:cc:dd:ee:f", 0, TRK_E_FORMAT, 0, 0, NULL},
    {"aa-bb-cc-dd-ee-ff", TRKA_TAG_LOOSE, TRK_E_FORMAT, 0, 0, NULL},
    {"aa:bb:cc:dd:ee:fg", 0, TRK_E_FORMAT, 0, 0, NULL},
    {"aabbccddeefg", TRKA_TAG_LOOSE, TRK_E_FORMAT, 0, 0, NULL},
    {"99999999999999999999", TRKA_TAG_LOOSE, TRK_E_FORMAT, 0, 0, NULL},
};

static void test_tag_parse_and_format(void **state)
{
    size_t i;
    (void)state;
    for (i = 0; i < sizeof k_cases / sizeof k_cases[0]; i++) {
        const tcase_t *c = &k_cases[i];
        uint64_t tag = 0x5A5A;
        uint8_t mode = 99;
        char buf[TRKA_TAG_TEXT_MAX];
        trk_status_t st = trka_tag_parse(c->in, strlen(c->in), c->flags, &tag, &mode);
        if (st != c->st) {
            print_error("'%s' flags %u: status %d, want %d\n", c->in, c->flags, st, c->st);
            fail();
        }
        if (st != TRK_OK) {
            assert_int_equal(tag, 0x5A5A); /* untouched on error */
            assert_int_equal(mode, 99);
            continue;
        }
        assert_int_equal(tag, c->tag);
        assert_int_equal(mode, c->mode);
        assert_int_equal(trka_tag_format(tag, mode, buf, sizeof buf), TRK_OK);
        assert_string_equal(buf, c->canon);
        /* the canonical form parses back to the same address, strictly (except decimal
         * inputs' short forms, which are canonical too) */
        assert_int_equal(trka_tag_parse(buf, strlen(buf), 0, &tag, &mode), TRK_OK);
        assert_int_equal(tag, c->tag);
        assert_int_equal(mode, c->mode);
    }
}

static void test_tag_format_limits(void **state)
{
    char buf[TRKA_TAG_TEXT_MAX];
    (void)state;
    assert_int_equal(trka_tag_format(1, 16, buf, 6), TRK_E_NOMEM);
    assert_string_equal(buf, "");
    assert_int_equal(trka_tag_format(1, 16, buf, 7), TRK_OK);
    assert_int_equal(trka_tag_format(1, 64, buf, 18), TRK_E_NOMEM);
    assert_int_equal(trka_tag_format(1, 48, buf, 17), TRK_E_NOMEM);
    assert_int_equal(trka_tag_format(1, 48, buf, 18), TRK_OK);
    assert_int_equal(trka_tag_format(1, 32, buf, sizeof buf), TRK_E_ARG);
    assert_int_equal(trka_tag_format(1, 16, NULL, 8), TRK_E_ARG);
    assert_int_equal(trka_tag_format_id(0xFFFF, buf, sizeof buf), TRK_OK);
    assert_string_equal(buf, "0xffff");
    assert_int_equal(trka_tag_format_id(0x10000, buf, sizeof buf), TRK_OK);
    assert_string_equal(buf, "0x0000000000010000");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tag_parse_and_format),
        cmocka_unit_test(test_tag_format_limits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
