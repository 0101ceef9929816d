/* The source types' operations (see srcops.h). */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "srcops.h"
#include "app.h"
#include "mqttsrc.h"
#include "source.h"

/* A usb: source takes the first matching port that no other open source holds, so two
 * identical dongles configured by VID:PID alone each get one. */
static int prv_resolve_usb(const trkd_app_t *a, trkd_source_t *s)
{
    char names[8][TRKD_PATH_MAX];
    size_t n = trkd_serial_find_usb(s->cfg.usb_vid, s->cfg.usb_pid, s->cfg.usb_serial, names, 8);

    for (size_t i = 0; i < n; i++) {
        int taken = 0;
        for (unsigned j = 0; j < a->n_sources; j++) {
            const trkd_source_t *o = &a->src[j];
            if (o != s && o->state == TRKD_ST_OPEN && o->cfg.type == TRKD_SRC_SERIAL &&
                strcmp(o->cfg.usb_vid ? o->usb_dev : o->cfg.device, names[i]) == 0)
                taken = 1;
        }
        if (!taken) {
            size_t len = strnlen(names[i], sizeof s->usb_dev - 1);
            memcpy(s->usb_dev, names[i], len);
            s->usb_dev[len] = '\0';
            return 0;
        }
    }
    return -1;
}

static trk_status_t prv_serial_open(trkd_app_t *a, trkd_source_t *s, char *err, size_t errlen)
{
    if (s->cfg.usb_vid && prv_resolve_usb(a, s) != 0) {
        snprintf(err, errlen, "%s: no such USB serial device plugged in", s->cfg.device);
        return TRK_E_IO;
    }
    return trkd_serial_open(s, err, errlen);
}

static trk_status_t prv_can_open(trkd_app_t *a, trkd_source_t *s, char *err, size_t errlen)
{
    (void)a;
    return trkd_can_open(s, err, errlen);
}

static trk_status_t prv_stdin_open(trkd_app_t *a, trkd_source_t *s, char *err, size_t errlen)
{
    (void)a;
    (void)err;
    (void)errlen;
    s->fd = STDIN_FILENO;
    s->how = "stdin";
    return TRK_OK;
}

/* A byte stream behind a file descriptor (serial ports, stdin). */
static ssize_t prv_fd_read(trkd_source_t *s, int64_t now_us, uint8_t *buf, size_t cap)
{
    ssize_t n = read(s->fd, buf, cap);
    (void)now_us;
    if (n > 0)
        return n;
    if (n == 0)
        return TRKD_READ_EOF;
    return (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) ? TRKD_READ_NONE : TRKD_READ_ERROR;
}

/* One CAN frame, as the candump log line the candump adapter parses. */
static ssize_t prv_can_read(trkd_source_t *s, int64_t now_us, uint8_t *buf, size_t cap)
{
    ssize_t n = trkd_can_read_line(s, now_us, (char *)buf, cap);
    return n < 0 ? TRKD_READ_ERROR : n;
}

static void prv_fd_forget(trkd_source_t *s)
{
    s->fd = -1; /* stdin is not ours to close */
}

static const trkd_source_ops_t k_serial = {"serial",
                                           TRKD_SRCF_REOPEN | TRKD_SRCF_DEVICE,
                                           1,
                                           prv_serial_open,
                                           trkd_serial_start,
                                           prv_fd_read,
                                           trkd_serial_close,
                                           NULL,
                                           NULL,
                                           NULL,
                                           NULL};
static const trkd_source_ops_t k_can = {"can",
                                        TRKD_SRCF_REOPEN | TRKD_SRCF_DEVICE,
                                        64,
                                        prv_can_open,
                                        NULL,
                                        prv_can_read,
                                        trkd_can_close,
                                        NULL,
                                        NULL,
                                        NULL,
                                        NULL};
static const trkd_source_ops_t k_stdin = {"stdin",     TRKD_SRCF_FINAL_EOF, 1,    prv_stdin_open, NULL,
                                          prv_fd_read, prv_fd_forget,       NULL, NULL,           NULL,
                                          NULL};
static const trkd_source_ops_t k_captured = {"capture",     TRKD_SRCF_FED, 0,    NULL, NULL, NULL,
                                             prv_fd_forget, NULL,          NULL, NULL, NULL};

const trkd_source_ops_t *trkd_source_ops(trkd_src_type_t type)
{
    switch (type) {
    case TRKD_SRC_SERIAL: return &k_serial;
    case TRKD_SRC_CAN: return &k_can;
    case TRKD_SRC_STDIN: return &k_stdin;
    case TRKD_SRC_CAPTURED: return &k_captured;
    case TRKD_SRC_MQTT: return trkd_mqttsrc_ops();
    default: return NULL;
    }
}
