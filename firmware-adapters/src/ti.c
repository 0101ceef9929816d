/* TI SmartRF Packet Sniffer 2 serial protocol: 40 53 | info | len LE | payload | [fcs] | 40 45.
 * The info byte is category (bits 7..6) and type (5..0). Category 3, "data streaming and
 * error" (TI user guide, command interface), has no sum check: data packets (0xC0) carry
 * timestamp (6 LE, us), PHR, MPDU with its FCS, RSSI (int8 dBm), status (bit 7 CRC OK); error
 * packets (0xC1) carry an error code and are counted as ignored, not bad. Command and response
 * packets carry a 1-byte sum check. */
#include "prv.h"
#include "trka/mac.h"

enum {
    PRV_INFO_DATA = 0xC0,
    PRV_CAT_MASK = 0xC0,
    PRV_CAT_STREAM = 0xC0, /* data streaming and error packets: no sum check */
    PRV_INFO_CFG_FREQ = 0x45,
    PRV_MAX_LEN = 255
};

/* Channel of a cfg-frequency command: u16 MHz + u16 fraction (1/65536 MHz). IEEE 802.15.4
 * page 0: 868.3 MHz is channel 0, 906 + 2 (k - 1) MHz channels 1..10, 2405 + 5 (k - 11) MHz
 * channels 11..26. The nearest centre within 0.25 MHz wins, so 2404.99998 and 868.29999 (the
 * fraction truncated by the host) map to their channel. Returns 0xFF when none is near. */
static uint8_t prv_channel_of(unsigned mhz, unsigned frac)
{
    /* In 1/65536 MHz, to stay in integers on the firmware build. */
    uint64_t f = (uint64_t)mhz * 65536u + frac, tol = 65536u / 4u, centre;
    unsigned k;
    centre = 868u * 65536u + 19661u; /* 868.3 MHz */
    if (f + tol >= centre && f <= centre + tol) {
        return 0;
    }
    for (k = 1; k <= 26; k++) {
        centre = (uint64_t)(k <= 10 ? 906u + 2u * (k - 1u) : 2405u + 5u * (k - 11u)) * 65536u;
        if (f + tol >= centre && f <= centre + tol) {
            return (uint8_t)k;
        }
    }
    return 0xFF;
}

static trka_scan_t prv_data(trka_parser_t *p, const uint8_t *d, size_t len, trk_status_t *why)
{
    size_t phr;
    uint8_t status;
    trka_frame_t f;

    if (len < 9) {
        return TRKA_SCAN_BAD;
    }
    phr = d[6];
    if (phr < 5 || phr > 127 || len != 6u + 1u + phr + 2u) {
        return TRKA_SCAN_BAD;
    }
    status = d[7 + phr + 1];
    if ((status & 0x80u) == 0 && (p->priv.options & TRKA_OPT_KEEP_BAD_CRC) == 0) {
        *why = TRK_E_CHECKSUM;
        return TRKA_SCAN_BAD;
    }
    if ((p->priv.options & (TRKA_OPT_NO_FCS | TRKA_OPT_KEEP_BAD_CRC)) == 0 &&
        trka_mac_check_fcs(d + 7, phr) != TRK_OK) {
        *why = TRK_E_CHECKSUM;
        return TRKA_SCAN_BAD;
    }
    trka_frame_clear_(&f);
    f.rssi_dbm = (float)(int8_t)d[7 + phr];
    f.t = trka_device_time_(p, trka_le_(d, 6));
    f.t_kind = TRKA_T_DEVICE;
    return trka_emit_mpdu_(p, &f, d + 7, phr - 2, 2, why);
}

trka_scan_t trka_scan_ti_(trka_parser_t *p, const uint8_t *b, size_t n, int eof, size_t *used,
                          trk_status_t *why)
{
    size_t k, len, total, i;
    int is_stream;
    uint8_t sum;
    trka_scan_t r;

    (void)eof;
    for (k = 0; k < n; k++) {
        if (b[k] == 0x40 && (k + 1 == n || b[k + 1] == 0x53)) {
            break;
        }
    }
    if (k > 0) {
        *used = k;
        return TRKA_SCAN_SKIP;
    }
    *used = 1;
    if (n < 5) {
        return TRKA_SCAN_NEED;
    }
    len = (size_t)b[3] | (size_t)b[4] << 8;
    if (len > PRV_MAX_LEN) {
        return TRKA_SCAN_BAD;
    }
    is_stream = (b[2] & PRV_CAT_MASK) == PRV_CAT_STREAM;
    total = 5 + len + (is_stream ? 0u : 1u) + 2;
    if (n < total) {
        return TRKA_SCAN_NEED;
    }
    if (b[total - 2] != 0x40 || b[total - 1] != 0x45) {
        return TRKA_SCAN_BAD;
    }
    if (b[2] == PRV_INFO_DATA) {
        r = prv_data(p, b + 5, len, why);
        if (r != TRKA_SCAN_BAD) {
            *used = total;
        }
        return r;
    }
    if (is_stream) {
        *used = total; /* an error report (0xC1: RX buffer overflow, ...): no frame in it */
        return TRKA_SCAN_IGNORED;
    }
    sum = (uint8_t)(b[2] + b[3] + b[4]);
    for (i = 0; i < len; i++) {
        sum = (uint8_t)(sum + b[5 + i]);
    }
    if (sum != b[5 + len]) {
        *why = TRK_E_CHECKSUM;
        return TRKA_SCAN_BAD;
    }
    if (b[2] == PRV_INFO_CFG_FREQ && len >= 2) {
        /* Host command seen in a two-way capture. */
        unsigned mhz = (unsigned)b[5] | (unsigned)b[6] << 8;
        unsigned frac = len >= 4 ? ((unsigned)b[7] | (unsigned)b[8] << 8) : 0u;
        uint8_t ch = prv_channel_of(mhz, frac);
        if (ch != 0xFF) {
            p->priv.channel = ch;
            p->priv.has_channel = 1;
        }
    }
    *used = total;
    return TRKA_SCAN_IGNORED;
}
