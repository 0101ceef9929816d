/* pcapng writer: exact section/interface blocks, TAP header and TLVs, synthesised MPDUs,
 * block framing of a whole file, errors. (tshark reads the same frames in run_tshark.sh.) */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "pcapng.h"
#include "pcapng_frames.h"

static uint32_t le32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static void test_header_blocks(void **state)
{
    static const uint8_t want[] = {/* SHB */
                                   0x0A, 0x0D, 0x0D, 0x0A, 28, 0, 0, 0, 0x4D, 0x3C, 0x2B, 0x1A, 1, 0, 0, 0,
                                   0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 28, 0, 0, 0,
                                   /* IDB: link type 283 = 0x011B, no snap length */
                                   1, 0, 0, 0, 20, 0, 0, 0, 0x1B, 0x01, 0, 0, 0, 0, 0, 0, 20, 0, 0, 0};
    uint8_t got[64];
    trkd_pcapng_t w;
    FILE *f = tmpfile();

    (void)state;
    assert_non_null(f);
    assert_int_equal(trkd_pcapng_open(&w, f), TRK_OK);
    rewind(f);
    assert_int_equal(fread(got, 1, sizeof got, f), sizeof want);
    assert_memory_equal(got, want, sizeof want);
    fclose(f);
    assert_int_equal(trkd_pcapng_open(NULL, stdout), TRK_E_ARG);
}

static void test_tap_short_synthesised(void **state)
{
    static const uint8_t want_hdr[] = {
        0,  0, 48, 0, 0,    0,    1,    0,    1,    0,    0,    0,    /* FCS type 16-bit */
        1,  0, 4,  0, 0x00, 0x00, 0x87, 0xC2,                         /* RSS -67.5 */
        3,  0, 3,  0, 15,   0,    0,    0,                            /* channel 15, page 0 */
        5,  0, 8,  0, 0x00, 0xBA, 0xA4, 0x54, 0xD6, 0xB9, 0x80, 0x18, /* 1765615384123456000 */
        10, 0, 1,  0, 200,  0,    0,    0};                           /* LQI */
    static const uint8_t want_mpdu[] = {0x41, 0x98, 0x5D, 0x34, 0x12, 0xFF, 0xFF, 0x34, 0x12};
    uint8_t pkt[TRKD_PCAPNG_TAP_MAX + TRKD_PCAPNG_MPDU_MAX];
    size_t len = 0;
    trka_frame_t fr = frame_short();

    (void)state;
    assert_int_equal(trkd_pcapng_packet(&fr, NULL, 0, 0, pkt, sizeof pkt, &len), TRK_OK);
    assert_int_equal(len, sizeof want_hdr + sizeof want_mpdu + 2);
    assert_memory_equal(pkt, want_hdr, sizeof want_hdr);
    assert_memory_equal(pkt + sizeof want_hdr, want_mpdu, sizeof want_mpdu);
    /* too small a buffer */
    assert_int_equal(trkd_pcapng_packet(&fr, NULL, 0, 0, pkt, len - 1, &len), TRK_E_NOMEM);
}

static void test_tap_ext_minimal(void **state)
{
    static const uint8_t want[] = {
        0,    0,    32,   0,    0,    0,    1,    0,    1,    0, 0, 0,
        1,    0,    4,    0,    0x00, 0x80, 0xA0, 0xC2,                /* RSS -80.25 */
        5,    0,    8,    0,    0x00, 0xF2, 0x05, 0x2A, 0x01, 0, 0, 0, /* 5 s on the sniffer clock */
        0x41, 0xD8, 0x07, 0xFF, 0xFF, 0xFF, 0xFF,                      /* no PAN known: 0xFFFF */
        0x04, 0x03, 0x02, 0x01, 0x00, 0x4B, 0x12, 0x00};
    uint8_t pkt[TRKD_PCAPNG_TAP_MAX + TRKD_PCAPNG_MPDU_MAX];
    size_t len = 0;
    trka_frame_t fr = frame_ext();

    (void)state;
    assert_int_equal(trkd_pcapng_packet(&fr, NULL, 0, 0, pkt, sizeof pkt, &len), TRK_OK);
    assert_int_equal(len, sizeof want + 2);
    assert_memory_equal(pkt, want, sizeof want);
    /* no timestamp: no TLV 5 */
    fr.t_kind = TRKA_T_NONE;
    assert_int_equal(trkd_pcapng_packet(&fr, NULL, 0, 0, pkt, sizeof pkt, &len), TRK_OK);
    assert_int_equal(pkt[2], 4 + 8 + 8);
    fr.tag_mode = 32;
    assert_int_equal(trkd_pcapng_packet(&fr, NULL, 0, 0, pkt, sizeof pkt, &len), TRK_E_ARG);
}

static void test_tap_given_mpdu(void **state)
{
    uint8_t pkt[TRKD_PCAPNG_TAP_MAX + TRKD_PCAPNG_MPDU_MAX], big[200];
    size_t len = 0;
    trka_frame_t fr = frame_ref();

    (void)state;
    assert_int_equal(trkd_pcapng_packet(&fr, k_ref_mpdu, sizeof k_ref_mpdu, 1, pkt, sizeof pkt, &len),
                     TRK_OK);
    assert_int_equal(pkt[2], 4 + 8 + 8 + 8 + 8);
    assert_int_equal(pkt[8], 1); /* FCS type 16-bit */
    assert_int_equal(len, pkt[2] + sizeof k_ref_mpdu);
    assert_memory_equal(pkt + pkt[2], k_ref_mpdu, sizeof k_ref_mpdu);
    assert_int_equal(trkd_pcapng_packet(&fr, k_ref_mpdu, sizeof k_ref_mpdu - 2, 0, pkt, sizeof pkt, &len),
                     TRK_OK);
    assert_int_equal(pkt[8], 0); /* no FCS */
    memset(big, 0, sizeof big);
    assert_int_equal(trkd_pcapng_packet(&fr, big, 128, 0, pkt, sizeof pkt, &len), TRK_E_ARG);
    assert_int_equal(trkd_pcapng_packet(&fr, big, 1, 1, pkt, sizeof pkt, &len), TRK_E_ARG);
    assert_int_equal(trkd_pcapng_packet(NULL, big, 1, 0, pkt, sizeof pkt, &len), TRK_E_ARG);
}

/* Walk the blocks of a whole file: every length field agrees and fits. */
static void test_file_framing(void **state)
{
    uint8_t buf[1024];
    trkd_pcapng_t w;
    trka_frame_t fr = frame_short();
    size_t n, off = 0, blocks = 0;
    FILE *f = tmpfile();
    int found_comment = 0;

    (void)state;
    assert_int_equal(trkd_pcapng_open(&w, f), TRK_OK);
    assert_int_equal(trkd_pcapng_write(&w, &fr, NULL, 0, 0, fr.t), TRK_OK);
    fr = frame_ext();
    assert_int_equal(trkd_pcapng_write(&w, &fr, NULL, 0, 0, 1), TRK_OK);
    assert_int_equal(w.packets, 2);
    rewind(f);
    n = fread(buf, 1, sizeof buf, f);
    fclose(f);
    while (off + 12 <= n) {
        uint32_t type = le32(buf + off), blen = le32(buf + off + 4);

        assert_true(blen % 4 == 0 && off + blen <= n);
        assert_int_equal(le32(buf + off + blen - 4), blen);
        if (type == 6) {
            uint32_t ts_hi = le32(buf + off + 12), ts_lo = le32(buf + off + 16);
            uint32_t cap = le32(buf + off + 20);

            assert_int_equal(le32(buf + off + 24), cap);
            if (blocks == 2) {
                assert_int_equal(((uint64_t)ts_hi << 32 | ts_lo), UINT64_C(1765615384123456));
                /* options after the padded packet: comment "ap=3", end of options */
                assert_memory_equal(buf + off + 28 + ((cap + 3) & ~3u),
                                    "\x01\x00\x04\x00"
                                    "ap=3"
                                    "\x00\x00\x00\x00",
                                    12);
                found_comment = 1;
            } else {
                assert_int_equal(ts_lo, 1);
                assert_int_equal(blen, 28 + ((cap + 3) & ~3u) + 4); /* no AP: no options */
            }
        }
        off += blen;
        blocks++;
    }
    assert_int_equal(off, n);
    assert_int_equal(blocks, 4);
    assert_true(found_comment);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_header_blocks),   cmocka_unit_test(test_tap_short_synthesised),
        cmocka_unit_test(test_tap_ext_minimal), cmocka_unit_test(test_tap_given_mpdu),
        cmocka_unit_test(test_file_framing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
