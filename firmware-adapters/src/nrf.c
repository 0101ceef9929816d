/* nRF Sniffer for 802.15.4: one text line per frame,
 *   received: <hex PSDU> power: <dBm> lqi: <0..255> time: <us>
 * The last two PSDU bytes are not an FCS (the radio driver puts LQI there) and are dropped,
 * as the Nordic host tool does. Lines without "received:" are shell noise and are skipped.
 * The host finds the fields with a regular-expression search (RCV_REGEX in
 * nrf802154_sniffer.py), so text after the last field is accepted, and it masks `time:` to
 * 32 bits (older firmware prints the counter as a signed number: "-2147483000"), then extends
 * it across wraps; trka_device_time_() does the extension here. */
#include "prv.h"

#define PRV_KEY "received:"
#define PRV_KEY_LEN 9u

static size_t prv_find_key(const uint8_t *b, size_t n)
{
    size_t i, k;
    for (i = 0; i + PRV_KEY_LEN <= n; i++) {
        for (k = 0; k < PRV_KEY_LEN && b[i + k] == (uint8_t)PRV_KEY[k]; k++) {
        }
        if (k == PRV_KEY_LEN) {
            return i;
        }
    }
    return n;
}

/* A number field ends at a blank or the end of the line ("power: -39x" is not -39). */
static int prv_field_end(const uint8_t *s, size_t n, size_t i)
{
    return i == n || s[i] == ' ' || s[i] == '\t';
}

static trka_scan_t prv_line(trka_parser_t *p, const uint8_t *s, size_t n, trk_status_t *why)
{
    uint8_t psdu[127];
    size_t i = PRV_KEY_LEN, nhex = 0, plen;
    int64_t power;
    uint64_t v;
    trka_frame_t f;

    trka_frame_clear_(&f);
    *why = TRK_E_FORMAT;
    trka_skip_sp_(s, n, &i);
    while (i + 1 < n && trka_hexval_(s[i]) >= 0 && trka_hexval_(s[i + 1]) >= 0) {
        if (nhex == sizeof(psdu)) {
            *why = TRK_E_RANGE;
            return TRKA_SCAN_BAD;
        }
        psdu[nhex++] = (uint8_t)(trka_hexval_(s[i]) << 4 | trka_hexval_(s[i + 1]));
        i += 2;
    }
    if (nhex < 5 || (i < n && s[i] != ' ' && s[i] != '\t')) {
        return TRKA_SCAN_BAD; /* odd digit count, stray character, or too short for a MAC header */
    }
    plen = nhex - 2;
    trka_skip_sp_(s, n, &i);
    if (trka_expect_(s, n, &i, "power:") != 0) {
        return TRKA_SCAN_BAD;
    }
    trka_skip_sp_(s, n, &i);
    if (trka_parse_i64_(s, n, &i, &power) != 0 || power < -128 || power > 127 || !prv_field_end(s, n, i)) {
        return TRKA_SCAN_BAD;
    }
    f.rssi_dbm = (float)power;
    trka_skip_sp_(s, n, &i);
    if (trka_expect_(s, n, &i, "lqi:") == 0) {
        trka_skip_sp_(s, n, &i);
        if (trka_parse_u64_(s, n, &i, &v) != 0 || v > 255 || !prv_field_end(s, n, i)) {
            return TRKA_SCAN_BAD;
        }
        f.lqi = (uint8_t)v;
        f.has_lqi = 1;
        trka_skip_sp_(s, n, &i);
    }
    if (trka_expect_(s, n, &i, "time:") == 0) {
        int64_t t;
        trka_skip_sp_(s, n, &i);
        if (trka_parse_i64_(s, n, &i, &t) != 0 || !prv_field_end(s, n, i)) {
            return TRKA_SCAN_BAD;
        }
        /* A negative value is the 32-bit counter printed signed: masked to 32 bits as the
         * host does. A value above 32 bits (a 64-bit counter) is taken as it is. */
        if (t < -(int64_t)0x80000000) {
            return TRKA_SCAN_BAD;
        }
        v = t < 0 ? (uint64_t)(t + (int64_t)0x100000000) : (uint64_t)t;
        f.t = trka_device_time_(p, v);
        f.t_kind = TRKA_T_DEVICE;
    }
    /* Anything after the last field is ignored, as the host's search ignores it. */
    return trka_emit_mpdu_(p, &f, psdu, plen, 0, why);
}

trka_scan_t trka_scan_nrf_(trka_parser_t *p, const uint8_t *b, size_t n, int eof, size_t *used,
                           trk_status_t *why)
{
    size_t len = 0, k;
    int r = trka_line_(p, b, n, eof, &len, used);

    if (r == TRKA_LINE_NEED) {
        return TRKA_SCAN_NEED;
    }
    if (r == TRKA_LINE_LONG) {
        *why = TRK_E_RANGE;
        return prv_find_key(b, *used) == 0 ? TRKA_SCAN_BAD : TRKA_SCAN_SKIP;
    }
    k = prv_find_key(b, len);
    if (k == len) {
        return TRKA_SCAN_SKIP;
    }
    if (k > 0) {
        *used = k; /* prompt or echo in front of the frame */
        return TRKA_SCAN_SKIP;
    }
    /* A line cut short runs into the next frame's "received:": end it there, so losing bytes on
     * the serial line costs one frame, not two. */
    k = prv_find_key(b + PRV_KEY_LEN, len - PRV_KEY_LEN);
    if (k < len - PRV_KEY_LEN) {
        len = PRV_KEY_LEN + k;
        *used = len;
        while (len > 0 && (b[len - 1] == ' ' || b[len - 1] == '\t')) {
            len--;
        }
    }
    return prv_line(p, b, len, why);
}
