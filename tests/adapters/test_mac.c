/* IEEE 802.15.4 MAC header decoder: real frames, every addressing combination of every frame
 * version (PAN-ID presence from the standard's tables), security header lengths, reserved
 * values, truncation, multipurpose frames, and both CRCs against their check values. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "trka/mac.h"
#include "trka/node.h"

/* nRF Sniffer README frame (hex without its last 2 bytes). */
static const uint8_t nrf_mpdu[] = {0x49, 0xa8, 0x5d, 0x41, 0xa5, 0xff, 0xff, 0xf4, 0x11, 0x0f, 0x10, 0x27,
                                   0x00, 0x00, 0x36, 0x97, 0x56, 0xe6, 0x56, 0x19, 0xd0, 0x94, 0x28, 0xa0,
                                   0x4b, 0x30, 0x19, 0x51, 0x82, 0x1d, 0xb2, 0x34, 0x46, 0x0a, 0xa5, 0xec,
                                   0x4f, 0xf5, 0x06, 0x63, 0x1e, 0xf8, 0xad, 0xb2, 0x26, 0x74, 0x68};
/* sensniff example MPDU (protocols.md). */
static const uint8_t sn_mpdu[] = {0x41, 0x88, 0x5D, 0x34, 0x12, 0xFF, 0xFF, 0x01, 0x00, 0x68, 0x69};

static void test_real_nrf_frame(void **state)
{
    trka_mac_hdr_t h;
    trka_frame_t f;
    (void)state;
    assert_int_equal(trka_mac_decode(nrf_mpdu, sizeof(nrf_mpdu), &h), TRK_OK);
    assert_int_equal(h.type, TRKA_MAC_DATA);
    assert_int_equal(h.version, 2);
    assert_int_equal(h.security, 1);
    assert_int_equal(h.pan_compress, 1);
    assert_int_equal(h.has_seq, 1);
    assert_int_equal(h.seq, 0x5D);
    assert_int_equal(h.has_dst_pan, 1);
    assert_int_equal(h.dst_pan, 0xA541);
    assert_int_equal(h.dst_mode, TRKA_MAC_AM_SHORT);
    assert_int_equal(h.dst_addr, 0xFFFF);
    assert_int_equal(h.src_mode, TRKA_MAC_AM_SHORT);
    assert_int_equal(h.src_addr, 0x11F4);
    assert_int_equal(h.src_pan_carried, 0);
    assert_int_equal(h.has_src_pan, 1);
    assert_int_equal(h.src_pan, 0xA541);
    /* security control 0x0F: level 7, key-id mode 1 -> 1 + 4 (counter) + 1 (key index) */
    assert_int_equal(h.sec_len, 6);
    assert_int_equal(h.hdr_len, 15);
    memset(&f, 0, sizeof(f));
    assert_int_equal(trka_mac_to_frame(&h, &f), TRK_OK);
    assert_int_equal(f.tag, 0x11F4);
    assert_int_equal(f.tag_mode, TRKA_ADDR_SHORT);
    assert_int_equal(f.seq, 0x5D);
    assert_int_equal(f.pan, 0xA541);
}

static void test_real_sensniff_frame(void **state)
{
    trka_mac_hdr_t h;
    (void)state;
    assert_int_equal(trka_mac_decode(sn_mpdu, sizeof(sn_mpdu), &h), TRK_OK);
    assert_int_equal(h.version, 0);
    assert_int_equal(h.seq, 0x5D);
    assert_int_equal(h.dst_pan, 0x1234);
    assert_int_equal(h.dst_addr, 0xFFFF);
    assert_int_equal(h.src_addr, 0x0001);
    assert_int_equal(h.src_pan, 0x1234);
    assert_int_equal(h.hdr_len, 9);
}

/* Expected PAN-ID presence: {dst mode, src mode, compression, dst PAN, src PAN}. */
typedef struct pan_row {
    uint8_t dm, sm, comp, dpan, span;
} pan_row_t;

/* Versions 0 and 1 (IEEE 802.15.4-2006 7.2.1.1.5): compression only drops the source PAN
 * when both addresses are present; a lone address always carries its PAN. */
static const pan_row_t pan_v01[] = {
    {0, 0, 0, 0, 0}, {0, 0, 1, 0, 0}, {2, 0, 0, 1, 0}, {2, 0, 1, 1, 0}, {3, 0, 0, 1, 0}, {3, 0, 1, 1, 0},
    {0, 2, 0, 0, 1}, {0, 2, 1, 0, 1}, {0, 3, 0, 0, 1}, {0, 3, 1, 0, 1}, {2, 2, 0, 1, 1}, {2, 2, 1, 1, 0},
    {2, 3, 0, 1, 1}, {2, 3, 1, 1, 0}, {3, 2, 0, 1, 1}, {3, 2, 1, 1, 0}, {3, 3, 0, 1, 1}, {3, 3, 1, 1, 0},
};

/* Version 2: IEEE 802.15.4-2015 table 7-2, row by row. */
static const pan_row_t pan_v2[] = {
    {0, 0, 0, 0, 0}, {0, 0, 1, 1, 0}, {2, 0, 0, 1, 0}, {3, 0, 0, 1, 0}, {2, 0, 1, 0, 0}, {3, 0, 1, 0, 0},
    {0, 2, 0, 0, 1}, {0, 3, 0, 0, 1}, {0, 2, 1, 0, 0}, {0, 3, 1, 0, 0}, {3, 3, 0, 1, 0}, {3, 3, 1, 0, 0},
    {2, 2, 0, 1, 1}, {2, 3, 0, 1, 1}, {3, 2, 0, 1, 1}, {2, 3, 1, 1, 0}, {3, 2, 1, 1, 0}, {2, 2, 1, 1, 0},
};

static const uint64_t DST_S = 0x1234, DST_E = 0x0102030405060708u;
static const uint64_t SRC_S = 0xABCD, SRC_E = 0x1112131415161718u;

static size_t put_le(uint8_t *b, uint64_t v, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        b[i] = (uint8_t)(v >> (8 * i));
    }
    return n;
}

/* Build the MPDU the row describes; returns its header length (2 payload bytes follow). */
static size_t build(uint8_t *b, unsigned ver, const pan_row_t *r)
{
    uint16_t fcf =
        (uint16_t)(1u | (unsigned)r->comp << 6 | (unsigned)r->dm << 10 | ver << 12 | (unsigned)r->sm << 14);
    size_t n = 0;
    n += put_le(b + n, fcf, 2);
    b[n++] = 0x42;
    if (r->dpan) {
        n += put_le(b + n, 0xBEEF, 2);
    }
    n += put_le(b + n, r->dm == 3 ? DST_E : DST_S, r->dm == 3 ? 8 : (r->dm == 2 ? 2 : 0));
    if (r->span) {
        n += put_le(b + n, 0xCAFE, 2);
    }
    n += put_le(b + n, r->sm == 3 ? SRC_E : SRC_S, r->sm == 3 ? 8 : (r->sm == 2 ? 2 : 0));
    b[n] = 0xAA;
    b[n + 1] = 0x55;
    return n;
}

static void check_rows(unsigned ver, const pan_row_t *rows, size_t nrows)
{
    size_t i, cut;
    for (i = 0; i < nrows; i++) {
        const pan_row_t *r = &rows[i];
        uint8_t b[40];
        trka_mac_hdr_t h;
        size_t hl = build(b, ver, r);

        assert_int_equal(trka_mac_decode(b, hl + 2, &h), TRK_OK);
        assert_int_equal(h.version, ver);
        assert_int_equal(h.hdr_len, hl);
        assert_int_equal(h.seq, 0x42);
        assert_int_equal(h.has_dst_pan, r->dpan);
        assert_int_equal(h.src_pan_carried, r->span);
        assert_int_equal(h.dst_mode, r->dm);
        assert_int_equal(h.src_mode, r->sm);
        if (r->dpan) {
            assert_int_equal(h.dst_pan, 0xBEEF);
        }
        if (r->span) {
            assert_int_equal(h.src_pan, 0xCAFE);
        } else if (r->dpan && r->sm != 0) {
            assert_int_equal(h.has_src_pan, 1);
            assert_int_equal(h.src_pan, 0xBEEF);
        } else {
            assert_int_equal(h.has_src_pan, 0);
        }
        assert_int_equal(h.dst_addr, r->dm == 3 ? DST_E : (r->dm == 2 ? DST_S : 0));
        assert_int_equal(h.src_addr, r->sm == 3 ? SRC_E : (r->sm == 2 ? SRC_S : 0));
        for (cut = 0; cut < hl; cut++) {
            assert_int_equal(trka_mac_decode(b, cut, &h), TRK_E_FORMAT);
        }
    }
}

static void test_addressing_v0(void **state)
{
    (void)state;
    check_rows(0, pan_v01, sizeof(pan_v01) / sizeof(pan_v01[0]));
}

static void test_addressing_v1(void **state)
{
    (void)state;
    check_rows(1, pan_v01, sizeof(pan_v01) / sizeof(pan_v01[0]));
}

static void test_addressing_v2(void **state)
{
    (void)state;
    check_rows(2, pan_v2, sizeof(pan_v2) / sizeof(pan_v2[0]));
}

static void test_seq_suppression(void **state)
{
    /* v2, seq suppressed, short dst + short src, compression: FCF, PAN, dst, src. */
    const uint8_t v2[] = {0x41, 0xA9, 0x34, 0x12, 0xFF, 0xFF, 0xCD, 0xAB};
    /* v0 with bit 8 set: reserved there, so the sequence number is still present. */
    const uint8_t v0[] = {0x41, 0x89, 0x07, 0x34, 0x12, 0xFF, 0xFF, 0xCD, 0xAB};
    trka_mac_hdr_t h;
    trka_frame_t f;
    (void)state;
    assert_int_equal(trka_mac_decode(v2, sizeof(v2), &h), TRK_OK);
    assert_int_equal(h.has_seq, 0);
    assert_int_equal(h.hdr_len, 8);
    assert_int_equal(h.src_addr, 0xABCD);
    memset(&f, 0, sizeof(f));
    assert_int_equal(trka_mac_to_frame(&h, &f), TRK_OK);
    assert_int_equal(f.has_seq, 0);
    assert_int_equal(trka_mac_decode(v0, sizeof(v0), &h), TRK_OK);
    assert_int_equal(h.has_seq, 1);
    assert_int_equal(h.seq, 7);
    assert_int_equal(h.hdr_len, 9);
}

static void test_security_header(void **state)
{
    /* v1 data frame, short/short, compression, security: FCF 0x9849 ... then the aux header. */
    static const uint8_t kid_len[4] = {0, 1, 5, 9};
    uint8_t b[40];
    trka_mac_hdr_t h;
    unsigned kim, ver;
    (void)state;
    for (ver = 0; ver <= 2; ver++) {
        for (kim = 0; kim < 4; kim++) {
            unsigned supp;
            for (supp = 0; supp <= 1; supp++) {
                size_t n = 0, want;
                uint16_t fcf = (uint16_t)(0x0049u | 2u << 10 | ver << 12 | 2u << 14);
                n += put_le(b + n, fcf, 2);
                b[n++] = 1;
                n += put_le(b + n, 0x1234, 2);
                n += put_le(b + n, 0xFFFF, 2);
                n += put_le(b + n, 0x0001, 2);
                b[n] = (uint8_t)(5u | kim << 3 | supp << 5);
                memset(b + n + 1, 0xEE, 20);
                if (ver == 0) {
                    want = 0; /* 2003: no auxiliary security header in the MHR */
                } else {
                    want = 1u + kid_len[kim] + ((ver == 2 && supp) ? 0u : 4u);
                }
                assert_int_equal(trka_mac_decode(b, n + 21, &h), TRK_OK);
                assert_int_equal(h.sec_len, want);
                assert_int_equal(h.hdr_len, n + want);
                if (want > 0) {
                    assert_int_equal(trka_mac_decode(b, n + want - 1, &h), TRK_E_FORMAT);
                }
            }
        }
    }
}

static void test_reserved_values(void **state)
{
    const uint8_t am1[] = {0x41, 0x84, 0x01, 0x34, 0x12, 0xFF, 0xFF, 0x01, 0x00}; /* dst mode 1 */
    const uint8_t sm1[] = {0x41, 0x48, 0x01, 0x34, 0x12, 0xFF, 0xFF, 0x01, 0x00}; /* src mode 1 */
    const uint8_t v3[] = {0x41, 0xB8, 0x01, 0x34, 0x12, 0xFF, 0xFF, 0x01, 0x00};
    uint8_t t[] = {0x44, 0x88, 0x01, 0x34, 0x12, 0xFF, 0xFF, 0x01, 0x00};
    trka_mac_hdr_t h;
    (void)state;
    assert_int_equal(trka_mac_decode(am1, sizeof(am1), &h), TRK_E_FORMAT);
    assert_int_equal(trka_mac_decode(sm1, sizeof(sm1), &h), TRK_E_FORMAT);
    assert_int_equal(trka_mac_decode(v3, sizeof(v3), &h), TRK_E_VERSION);
    assert_int_equal(trka_mac_decode(t, sizeof(t), &h), TRK_E_UNSUPPORTED);
    t[0] = 0x46;
    assert_int_equal(trka_mac_decode(t, sizeof(t), &h), TRK_E_UNSUPPORTED);
    t[0] = 0x47;
    assert_int_equal(trka_mac_decode(t, sizeof(t), &h), TRK_E_UNSUPPORTED);
    assert_int_equal(trka_mac_decode(NULL, 3, &h), TRK_E_ARG);
    assert_int_equal(trka_mac_decode(t, sizeof(t), NULL), TRK_E_ARG);
    assert_int_equal(trka_mac_decode(t, 0, &h), TRK_E_FORMAT);
}

static void test_frame_types(void **state)
{
    const uint8_t ack[] = {0x02, 0x00, 0x5D};
    const uint8_t beacon[] = {0x00, 0x80, 0x09, 0x34, 0x12, 0x00, 0x00, 0xFF, 0xCF};
    const uint8_t cmd[] = {0x63, 0xC8, 0x0A, 0x34, 0x12, 0xFF, 0xFF, 1, 2, 3, 4, 5, 6, 7, 8, 0x04};
    trka_mac_hdr_t h;
    trka_frame_t f;
    (void)state;
    memset(&f, 0, sizeof(f));
    assert_int_equal(trka_mac_decode(ack, sizeof(ack), &h), TRK_OK);
    assert_int_equal(h.type, TRKA_MAC_ACK);
    assert_int_equal(h.hdr_len, 3);
    assert_int_equal(trka_mac_to_frame(&h, &f), TRK_E_EMPTY);
    assert_int_equal(trka_mac_decode(beacon, sizeof(beacon), &h), TRK_OK);
    assert_int_equal(h.type, TRKA_MAC_BEACON);
    assert_int_equal(h.src_pan, 0x1234);
    assert_int_equal(h.src_addr, 0x0000);
    assert_int_equal(h.hdr_len, 7);
    assert_int_equal(trka_mac_decode(cmd, sizeof(cmd), &h), TRK_OK);
    assert_int_equal(h.type, TRKA_MAC_CMD);
    assert_int_equal(h.src_mode, TRKA_MAC_AM_EXT);
    assert_int_equal(h.src_addr, 0x0807060504030201u);
    assert_int_equal(trka_mac_to_frame(&h, &f), TRK_OK);
    assert_int_equal(f.tag_mode, TRKA_ADDR_EXT);
    assert_int_equal(f.tag, 0x0807060504030201u);
}

static void test_multipurpose(void **state)
{
    /* short FCF: type 5, dst short, src short: seq, dst, src (no PAN ids). */
    const uint8_t s[] = {0xA5, 0x11, 0xFF, 0xFF, 0xF4, 0x11, 0x00};
    /* long FCF: dst none, src ext, PAN present, seq suppressed: PAN, src. */
    const uint8_t l[] = {0xCD, 0x05, 0x34, 0x12, 8, 7, 6, 5, 4, 3, 2, 1};
    trka_mac_hdr_t h;
    (void)state;
    assert_int_equal(trka_mac_decode(s, sizeof(s), &h), TRK_OK);
    assert_int_equal(h.type, TRKA_MAC_MULTIPURPOSE);
    assert_int_equal(h.seq, 0x11);
    assert_int_equal(h.src_addr, 0x11F4);
    assert_int_equal(h.has_dst_pan, 0);
    assert_int_equal(h.hdr_len, 6);
    assert_int_equal(trka_mac_decode(l, sizeof(l), &h), TRK_OK);
    assert_int_equal(h.has_seq, 0);
    assert_int_equal(h.has_dst_pan, 1);
    assert_int_equal(h.dst_pan, 0x1234);
    assert_int_equal(h.src_mode, TRKA_MAC_AM_EXT);
    assert_int_equal(h.src_addr, 0x0102030405060708u);
    assert_int_equal(h.hdr_len, 12);
    assert_int_equal(trka_mac_decode(l, 11, &h), TRK_E_FORMAT);
}

static void test_crcs(void **state)
{
    const uint8_t check[] = "123456789";
    uint8_t m[sizeof(sn_mpdu) + 2];
    (void)state;
    assert_int_equal(trka_crc16_kermit(check, 9), 0x2189);
    assert_int_equal(trka_crc16_kermit(sn_mpdu, sizeof(sn_mpdu)), 0x7FD3);
    assert_int_equal(trka_crc16_ccitt(0xFFFF, check, 9), 0x29B1);
    /* continuing a CRC over two pieces gives the same value */
    assert_int_equal(trka_crc16_ccitt(trka_crc16_ccitt(0xFFFF, check, 4), check + 4, 5), 0x29B1);
    memcpy(m, sn_mpdu, sizeof(sn_mpdu));
    m[sizeof(sn_mpdu)] = 0xD3;
    m[sizeof(sn_mpdu) + 1] = 0x7F;
    assert_int_equal(trka_mac_check_fcs(m, sizeof(m)), TRK_OK);
    m[3] ^= 0x01;
    assert_int_equal(trka_mac_check_fcs(m, sizeof(m)), TRK_E_CHECKSUM);
    assert_int_equal(trka_mac_check_fcs(m, 4), TRK_E_FORMAT);
}

static void test_build_data(void **state)
{
    trka_frame_t f;
    uint8_t b[32];
    size_t n;
    trka_mac_hdr_t h;
    (void)state;
    memset(&f, 0, sizeof(f));
    f.tag = 0x0001;
    f.tag_mode = TRKA_ADDR_SHORT;
    f.seq = 0x5D;
    f.pan = 0x1234;
    f.has_pan = 1;
    assert_int_equal(trka_mac_build_data(&f, b, sizeof(b), &n), TRK_OK);
    assert_int_equal(n, sizeof(sn_mpdu));
    assert_memory_equal(b, sn_mpdu, n);
    f.tag = 0x0011223344556677u;
    f.tag_mode = TRKA_ADDR_EXT;
    assert_int_equal(trka_mac_build_data(&f, b, sizeof(b), &n), TRK_OK);
    assert_int_equal(trka_mac_decode(b, n, &h), TRK_OK);
    assert_int_equal(h.src_addr, 0x0011223344556677u);
    assert_int_equal(trka_mac_build_data(&f, b, n - 1, &n), TRK_E_NOMEM);
    f.tag_mode = 0;
    assert_int_equal(trka_mac_build_data(&f, b, sizeof(b), &n), TRK_E_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_real_nrf_frame),
        cmocka_unit_test(test_real_sensniff_frame),
        cmocka_unit_test(test_addressing_v0),
        cmocka_unit_test(test_addressing_v1),
        cmocka_unit_test(test_addressing_v2),
        cmocka_unit_test(test_seq_suppression),
        cmocka_unit_test(test_security_header),
        cmocka_unit_test(test_reserved_values),
        cmocka_unit_test(test_frame_types),
        cmocka_unit_test(test_multipurpose),
        cmocka_unit_test(test_crcs),
        cmocka_unit_test(test_build_data),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
