/* candump log lines (candump -l / -L): "(1700000000.123456) can0 123#DEADBEEF [R|T]".
 * The frame token is read as can-utils' parse_canframe() (lib.c) reads it: 3 hex digits are
 * a standard id, 8 an extended one (an 8-digit id with CAN_ERR_FLAG is an error frame); the
 * data bytes may be separated by '.' ("11.22.33"); an 8-byte frame may end in "_N", its raw
 * DLC 9..F (other digits are ignored, as lib.c ignores them); "ID#R.." is a remote request
 * and "ID##.." a CAN FD frame (neither is a report: ignored). candump -x appends the
 * direction, " R" (received) or " T" (transmitted), which log2asc reads as the next token.
 * A time before 2000-01-01 is a zero-based log (candump -t z): a relative time, not a date.
 * Other lines (comments, blank) are skipped. */
#include "prv.h"
#include "trka/can.h"

/* 2000-01-01 in microseconds, as in csv.c: smaller times are relative to the log's start. */
#define PRV_UNIX_MIN 946684800000000

#define PRV_CAN_ERR_FLAG 0x20000000u

static int prv_blank(uint8_t c)
{
    return c == ' ' || c == '\t';
}

/* Data bytes of a classic frame from i up to the end of the token; '.' may precede any
 * byte. Returns 0 and advances *i, -1 on an odd digit, a stray character or > 8 bytes. */
static int prv_data(const uint8_t *s, size_t n, size_t *i, trka_can_msg_t *m)
{
    size_t j = *i;
    while (j < n && !prv_blank(s[j])) {
        int hi, lo;
        if (s[j] == '.') {
            j++;
            if (j == n || prv_blank(s[j])) {
                break; /* a trailing separator: the end of the data, as in lib.c */
            }
        }
        if (s[j] == '_' && m->dlc == 8) {
            /* Raw DLC of an 8-byte frame: one hex digit; only 9..F mean anything. */
            if (j + 1 >= n || trka_hexval_(s[j + 1]) < 0) {
                return -1;
            }
            j += 2;
            break;
        }
        hi = trka_hexval_(s[j]);
        lo = j + 1 < n ? trka_hexval_(s[j + 1]) : -1;
        if (hi < 0 || lo < 0 || m->dlc == 8) {
            return -1;
        }
        m->data[m->dlc++] = (uint8_t)(hi << 4 | lo);
        j += 2;
    }
    *i = j;
    return 0;
}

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
    while (i < n && !prv_blank(s[i])) {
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
    if (nd == 8 && (id & PRV_CAN_ERR_FLAG) != 0) {
        return TRKA_SCAN_IGNORED; /* an error frame: bus state, not a report */
    }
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
    if (prv_data(s, n, &i, &m) != 0) {
        return TRKA_SCAN_BAD;
    }
    trka_skip_sp_(s, n, &i);
    if (i < n && (s[i] == 'R' || s[i] == 'T') && (i + 1 == n || prv_blank(s[i + 1]))) {
        i++; /* candump -x direction */
        trka_skip_sp_(s, n, &i);
    }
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
    f.t_kind = t >= PRV_UNIX_MIN ? TRKA_T_UNIX : TRKA_T_DEVICE;
    trka_emit_(p, &f);
    return TRKA_SCAN_DONE;
}

trka_scan_t trka_scan_candump_(trka_parser_t *p, const uint8_t *b, size_t n, int eof, size_t *used,
                               trk_status_t *why)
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
