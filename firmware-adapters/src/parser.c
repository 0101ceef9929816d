/* The generic streaming driver: buffering, resynchronisation bookkeeping, counters, and the
 * adapter table. Adapters only look at the bytes at the start of the buffer (prv.h). */
#include <string.h>

#include "prv.h"
#include "trka/encode.h"
#include "trka/mac.h"

static trk_status_t prv_enc_node(const trka_frame_t *f, uint8_t *o, size_t c, size_t *n)
{
    return trka_encode_node(f, o, c, n);
}

static trk_status_t prv_enc_candump(const trka_frame_t *f, uint8_t *o, size_t c, size_t *n)
{
    return trka_encode_candump(f, o, c, n);
}

static trk_status_t prv_enc_csv(const trka_frame_t *f, uint8_t *o, size_t c, size_t *n)
{
    return trka_encode_csv(f, o, c, n);
}

static const trka_adapter_t prv_adapters[] = {
    {"nrf", "nRF Sniffer for 802.15.4 text lines", trka_scan_nrf_, trka_enc_nrf_, 115200, 0, trka_start_nrf_},
    {"sensniff", "sensniff binary frames (version 2 and legacy \"Snif\")", trka_scan_sensniff_,
     trka_enc_sensniff_, 460800, 0, trka_start_sensniff_},
    {"ti", "TI SmartRF Packet Sniffer 2 serial packets", trka_scan_ti_, trka_enc_ti_, 921600, 0,
     trka_start_ti_},
    {"xbee", "XBee 802.15.4 API frames 0x80-0x83, API mode 1", trka_scan_xbee1_, trka_enc_xbee1_, 9600, 0,
     NULL},
    {"xbee2", "XBee 802.15.4 API frames 0x80-0x83, API mode 2 (escaped)", trka_scan_xbee2_, trka_enc_xbee2_,
     9600, 0, NULL},
    {"node", "ceiling-node report protocol (docs/node-protocol.md)", trka_scan_node_, prv_enc_node, 115200, 1,
     NULL},
    {"candump", "candump log lines of CAN reports (docs/can-reports.md)", trka_scan_candump_, prv_enc_candump,
     115200, 1, NULL},
    {"csv", "measurement log CSV t,ap,tag,rssi[,lqi,seq,channel]", trka_scan_csv_, prv_enc_csv, 115200, 1,
     NULL},
};

#define PRV_N_ADAPTERS (sizeof(prv_adapters) / sizeof(prv_adapters[0]))

const trka_adapter_t *trka_adapter_find(const char *name)
{
    size_t i;
    if (name == NULL) {
        return NULL;
    }
    for (i = 0; i < PRV_N_ADAPTERS; i++) {
        if (strcmp(prv_adapters[i].name, name) == 0) {
            return &prv_adapters[i];
        }
    }
    return NULL;
}

size_t trka_adapter_count(void)
{
    return PRV_N_ADAPTERS;
}

const trka_adapter_t *trka_adapter_at(size_t i)
{
    return i < PRV_N_ADAPTERS ? &prv_adapters[i] : NULL;
}

const char *trka_adapter_name(const trka_adapter_t *a)
{
    return a != NULL ? a->name : "";
}

const char *trka_adapter_description(const trka_adapter_t *a)
{
    return a != NULL ? a->description : "";
}

trk_status_t trka_encode(const trka_adapter_t *a, const trka_frame_t *frame, uint8_t *out, size_t cap,
                         size_t *out_len)
{
    if (a == NULL || frame == NULL || out == NULL || out_len == NULL) {
        return TRK_E_ARG;
    }
    return a->encode(frame, out, cap, out_len);
}

void trka_frame_clear_(trka_frame_t *f)
{
    memset(f, 0, sizeof(*f));
}

trka_scan_t trka_emit_mpdu_(trka_parser_t *p, trka_frame_t *f, const uint8_t *mpdu, size_t len,
                            size_t fcs_len, trk_status_t *why)
{
    trka_mac_hdr_t h;
    trk_status_t st = trka_mac_decode(mpdu, len, &h);
    if (st == TRK_OK) {
        st = trka_mac_to_frame(&h, f);
    }
    /* No source address (an ack), or a frame type this decoder does not know (fragment,
     * extended): the sniffer's framing was fine, the frame just names no tag. */
    if (st == TRK_E_EMPTY || st == TRK_E_UNSUPPORTED) {
        return TRKA_SCAN_IGNORED;
    }
    if (st != TRK_OK) {
        *why = st;
        return TRKA_SCAN_BAD;
    }
    p->priv.mpdu = mpdu;
    p->priv.mpdu_len = (uint8_t)(len + fcs_len);
    p->priv.mpdu_fcs = (uint8_t)(fcs_len == 2);
    trka_emit_(p, f);
    p->priv.mpdu = NULL; /* the bytes are gone once the scanner returns */
    p->priv.mpdu_len = 0;
    return TRKA_SCAN_DONE;
}

trk_status_t trka_parser_mpdu(const trka_parser_t *p, const uint8_t **mpdu, size_t *len, int *has_fcs)
{
    if (p == NULL || mpdu == NULL || len == NULL || has_fcs == NULL) {
        return TRK_E_ARG;
    }
    if (p->priv.mpdu == NULL || p->priv.mpdu_len == 0 || p->priv.pull_out != NULL) {
        return TRK_E_EMPTY;
    }
    *mpdu = p->priv.mpdu;
    *len = p->priv.mpdu_len;
    *has_fcs = p->priv.mpdu_fcs;
    return TRK_OK;
}

size_t trka_parser_size(void)
{
    return sizeof(trka_parser_t);
}

trk_status_t trka_parser_init(trka_parser_t *p, const trka_adapter_t *a, trka_frame_fn on_frame, void *user)
{
    if (p == NULL || a == NULL) {
        return TRK_E_ARG;
    }
    memset(p, 0, sizeof(*p));
    p->adapter = a;
    p->last_error = TRK_OK;
    p->priv.on_frame = on_frame;
    p->priv.user = user;
    return TRK_OK;
}

trk_status_t trka_parser_set_error_fn(trka_parser_t *p, trka_error_fn on_error)
{
    if (p == NULL) {
        return TRK_E_ARG;
    }
    p->priv.on_error = on_error;
    return TRK_OK;
}

trk_status_t trka_parser_set_options(trka_parser_t *p, uint32_t options)
{
    if (p == NULL || (options & ~(uint32_t)(TRKA_OPT_NO_FCS | TRKA_OPT_KEEP_BAD_CRC)) != 0) {
        return TRK_E_ARG;
    }
    p->priv.options = options;
    return TRK_OK;
}

trk_status_t trka_parser_set_ap_names(trka_parser_t *p, const trka_ap_name_t *names, size_t n)
{
    if (p == NULL || (names == NULL && n > 0)) {
        return TRK_E_ARG;
    }
    p->priv.ap_names = names;
    p->priv.n_ap_names = n;
    return TRK_OK;
}

trk_status_t trka_parser_set_channel(trka_parser_t *p, uint8_t channel)
{
    if (p == NULL || channel > 26) {
        return TRK_E_ARG;
    }
    p->priv.channel = channel;
    p->priv.has_channel = (uint8_t)(channel != 0);
    return TRK_OK;
}

trk_status_t trka_parser_counters(const trka_parser_t *p, trka_counters_t *out)
{
    if (p == NULL || out == NULL) {
        return TRK_E_ARG;
    }
    *out = p->counters;
    return TRK_OK;
}

const char *trka_parser_error_detail(const trka_parser_t *p)
{
    return p != NULL ? p->last_error_detail : "";
}

int trka_parser_wrong_adapter(const trka_parser_t *p)
{
    const trka_counters_t *c;
    if (p == NULL || p->offset == 0) {
        return 0;
    }
    c = &p->counters;
    return c->frames_good == 0 && c->frames_bad == 0 && c->frames_ignored == 0 &&
           c->bytes_skipped == p->offset;
}

void trka_emit_(trka_parser_t *p, const trka_frame_t *f)
{
    trka_frame_t g = *f;
    if (!g.has_channel && p->priv.has_channel) {
        g.channel = p->priv.channel;
        g.has_channel = 1;
    }
    p->counters.frames_good++;
    if (p->priv.pull_out != NULL) {
        /* The driver only scans a packet when TRKA_MAX_FRAMES_PER_PACKET slots are free. */
        if (p->priv.pull_n < p->priv.pull_cap) {
            p->priv.pull_out[p->priv.pull_n++] = g;
        }
    } else if (p->priv.on_frame != NULL) {
        p->priv.on_frame(p->priv.user, &g);
    }
}

int64_t trka_device_time_(trka_parser_t *p, uint64_t raw)
{
    uint32_t r;
    if (raw > 0xFFFFFFFFu) {
        return (int64_t)(raw & 0x7FFFFFFFFFFFFFFFu);
    }
    r = (uint32_t)raw;
    /* A drop of more than half the range is a wrap of a 32-bit counter, not reordering. */
    if (p->priv.t_seen && r < p->priv.t_last && (uint32_t)(p->priv.t_last - r) > 0x80000000u) {
        p->priv.t_high += (uint64_t)1 << 32;
    }
    p->priv.t_last = r;
    p->priv.t_seen = 1;
    return (int64_t)(p->priv.t_high + r);
}

/* Scan the buffer until it needs more bytes (or, in pull mode, the output is full), then move
 * the unscanned rest to the front. */
static void prv_run(trka_parser_t *p, int eof)
{
    uint8_t *b = p->priv.buf;
    size_t pos = 0;
    uint64_t base = p->offset - p->priv.len;

    while (pos < p->priv.len) {
        size_t avail = p->priv.len - pos;
        size_t used = 0;
        trk_status_t why = TRK_E_FORMAT;
        trka_scan_t r;

        if (p->priv.pull_out != NULL && p->priv.pull_cap - p->priv.pull_n < TRKA_MAX_FRAMES_PER_PACKET) {
            break;
        }
        p->priv.detail[0] = '\0';
        r = p->adapter->scan(p, b + pos, avail, eof, &used, &why);
        if (r == TRKA_SCAN_NEED) {
            if (eof) {
                /* A packet cut by the end of the stream is broken; a packet that starts
                 * inside the bytes it claimed is still found by the rescan. */
                r = TRKA_SCAN_BAD;
                used = 1;
                why = TRK_E_FORMAT;
            } else if (avail < TRKA_BUF_SIZE) {
                break;
            } else {
                r = TRKA_SCAN_SKIP; /* full buffer: no adapter's unit is that long */
                used = 1;
            }
        }
        if (used == 0 || used > avail) {
            used = 1; /* never loop without progress, whatever the scanner says */
        }
        p->priv.line_scanned = 0; /* the next unit starts elsewhere */
        switch (r) {
        case TRKA_SCAN_SKIP: p->counters.bytes_skipped += used; break;
        case TRKA_SCAN_BAD:
            p->counters.frames_bad++;
            /* The first byte counts as the bad packet; bytes after it are rescanned and
             * counted as skipped when they belong to no packet. */
            p->counters.bytes_skipped += used - 1;
            p->last_error = why;
            p->last_error_offset = base + pos;
            memcpy(p->last_error_detail, p->priv.detail, sizeof p->last_error_detail);
            if (p->priv.on_error != NULL) {
                p->priv.on_error(p->priv.user, base + pos, why);
            }
            break;
        case TRKA_SCAN_IGNORED: p->counters.frames_ignored++; break;
        case TRKA_SCAN_DONE:
        case TRKA_SCAN_NEED: break;
        }
        pos += used;
    }
    if (pos > 0) {
        memmove(b, b + pos, p->priv.len - pos);
        p->priv.len -= pos;
    }
}

/* Copy what fits, scan, repeat. Returns the number of bytes taken. */
static size_t prv_take(trka_parser_t *p, const uint8_t *data, size_t len)
{
    size_t taken = 0;
    while (taken < len) {
        size_t room = TRKA_BUF_SIZE - p->priv.len;
        size_t n = len - taken < room ? len - taken : room;
        if (n == 0) {
            break; /* pull mode with a full output: the caller comes back */
        }
        memcpy(p->priv.buf + p->priv.len, data + taken, n);
        p->priv.len += n;
        p->offset += n;
        taken += n;
        prv_run(p, 0);
        if (p->priv.pull_out != NULL && p->priv.pull_cap - p->priv.pull_n < TRKA_MAX_FRAMES_PER_PACKET) {
            break;
        }
    }
    return taken;
}

trk_status_t trka_parser_feed(trka_parser_t *p, const uint8_t *data, size_t len)
{
    if (p == NULL || (data == NULL && len > 0)) {
        return TRK_E_ARG;
    }
    if (p->priv.on_frame == NULL) {
        return TRK_E_STATE;
    }
    (void)prv_take(p, data, len);
    return TRK_OK;
}

trk_status_t trka_parser_pull(trka_parser_t *p, const uint8_t *data, size_t len, size_t *consumed,
                              trka_frame_t *out, size_t cap, size_t *n_out)
{
    if (p == NULL || (data == NULL && len > 0) || consumed == NULL || out == NULL || n_out == NULL ||
        cap < TRKA_MAX_FRAMES_PER_PACKET) {
        return TRK_E_ARG;
    }
    p->priv.pull_out = out;
    p->priv.pull_cap = cap;
    p->priv.pull_n = 0;
    prv_run(p, 0); /* packets left buffered by the previous call */
    *consumed = prv_take(p, data, len);
    *n_out = p->priv.pull_n;
    p->priv.pull_out = NULL;
    return TRK_OK;
}

trk_status_t trka_parser_finish(trka_parser_t *p)
{
    if (p == NULL) {
        return TRK_E_ARG;
    }
    if (p->priv.on_frame == NULL) {
        return TRK_E_STATE;
    }
    prv_run(p, 1);
    return TRK_OK;
}

trk_status_t trka_parser_pull_finish(trka_parser_t *p, trka_frame_t *out, size_t cap, size_t *n_out)
{
    if (p == NULL || out == NULL || n_out == NULL || cap < TRKA_MAX_FRAMES_PER_PACKET) {
        return TRK_E_ARG;
    }
    p->priv.pull_out = out;
    p->priv.pull_cap = cap;
    p->priv.pull_n = 0;
    prv_run(p, 1);
    *n_out = p->priv.pull_n;
    p->priv.pull_out = NULL;
    return TRK_OK;
}

uint32_t trka_adapter_default_baud(const trka_adapter_t *a)
{
    return a != NULL ? a->default_baud : 115200u;
}

int trka_adapter_names_ap(const trka_adapter_t *a)
{
    return a != NULL && a->names_ap;
}

size_t trka_adapter_start(const trka_adapter_t *a, int channel, uint8_t *buf, size_t cap)
{
    if (a == NULL || a->start == NULL || buf == NULL)
        return 0;
    return a->start(channel, buf, cap);
}
