/* candump log lines (candump -l / -L): "(1700000000.123456) can0 123#DEADBEEF".
 * 3 hex digits are a standard id, 8 an extended one; "ID#R" is a remote request and "ID##"
 * a CAN FD frame (not a report: ignored). Other lines (comments, blank) are skipped. */
#include "prv.h"
#include "trka/can.h"

static trka_scan_t prv_line(trka_parser_t *p, const uint8_t *s, size_t n, trk_status_t *why)
{
    size_t i = 1, j, nd;
    int64_t t;
    uint32_t id = 0;
    trka_can_msg_t m;
    trka_frame_t f;
    trk_status_t st;

    *why = TRK_E_FORMAT;
    if (trka_parse_micro_(s, n, &i, &t) != 0 || t < 0 || i >= n || s[i] != ')') {
        return TRKA_SCAN_BAD;
    }
    i++;
    j = i;
    trka_skip_sp_(s, n, &i);
    if (i == j) {
        return TRKA_SCAN_BAD;
    }
    j = i;
    while (i < n && s[i] != ' ' && s[i] != '\t') {
        i++;
    }
    if (i == j || i - j > 16) {
        return TRKA_SCAN_BAD; /* interface name */
    }
    trka_skip_sp_(s, n, &i);
    for (j = i; i < n && trka_hexval_(s[i]) >= 0; i++) {
        id = id << 4 | (uint32_t)trka_hexval_(s[i]);
        if (i - j >= 8) {
            return TRKA_SCAN_BAD;
        }
    }
    nd = i - j;
    if ((nd != 3 && nd != 8) || i >= n || s[i] != '#') {
        return TRKA_SCAN_BAD;
    }
    i++;
    m.id = id;
    m.ext = (uint8_t)(nd == 8);
    m.rtr = 0;
    m.dlc = 0;
    if ((m.ext && id > 0x1FFFFFFFu) || (!m.ext && id > 0x7FFu)) {
        return TRKA_SCAN_BAD;
    }
    if (i < n && (s[i] == '#' || s[i] == 'R' || s[i] == 'r')) {
        return TRKA_SCAN_IGNORED; /* CAN FD or remote request */
    }
    while (i + 1 < n && trka_hexval_(s[i]) >= 0 && trka_hexval_(s[i + 1]) >= 0) {
        if (m.dlc == 8) {
            return TRKA_SCAN_BAD;
        }
        m.data[m.dlc++] = (uint8_t)(trka_hexval_(s[i]) << 4 | trka_hexval_(s[i + 1]));
        i += 2;
    }
    trka_skip_sp_(s, n, &i);
    if (i != n) {
        return TRKA_SCAN_BAD;
    }
    st = trka_can_decode(&m, &f);
    if (st == TRK_E_EMPTY) {
        return TRKA_SCAN_IGNORED;
    }
    if (st != TRK_OK) {
        *why = st;
        return TRKA_SCAN_BAD;
    }
    f.t = t;
    f.t_kind = TRKA_T_UNIX;
    trka_emit_(p, &f);
    return TRKA_SCAN_DONE;
}

trka_scan_t trka_scan_candump_(trka_parser_t *p, const uint8_t *b, size_t n, int eof,
                               size_t *used, trk_status_t *why)
{
    size_t len = 0, k = 0;
    int r = trka_line_(p, b, n, eof, &len, used);

    if (r == TRKA_LINE_NEED) {
        return TRKA_SCAN_NEED;
    }
    if (r == TRKA_LINE_LONG) {
        *why = TRK_E_RANGE;
        return b[0] == '(' ? TRKA_SCAN_BAD : TRKA_SCAN_SKIP;
    }
    trka_skip_sp_(b, len, &k);
    if (k >= len || b[k] != '(') {
        return TRKA_SCAN_SKIP;
    }
    if (k > 0) {
        *used = k;
        return TRKA_SCAN_SKIP;
    }
    /* '(' only starts a line: a line cut short ends where the next one begins. */
    for (k = 1; k < len && b[k] != '('; k++) {
    }
    if (k < len) {
        len = k;
        *used = k;
        while (len > 0 && (b[len - 1] == ' ' || b[len - 1] == '\t')) {
            len--;
        }
    }
    return prv_line(p, b, len, why);
}
