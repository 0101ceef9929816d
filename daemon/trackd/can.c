/* SocketCAN source. Frames are turned into candump log lines so that live CAN, recorded CAN
 * and candump captures all go through the one `candump` adapter. */
#include "source.h"
#include "trka/can.h"

#include <errno.h>
#include <inttypes.h>
#include <net/if.h>
#include <stdio.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#ifdef __linux__
#include <linux/can.h>
#include <linux/can/raw.h>
#endif

size_t trkd_can_format(const uint8_t raw[16], const char *iface, int64_t t_us, char *buf, size_t cap)
{
    uint32_t id;
    uint8_t dlc = raw[4] > 8 ? 8 : raw[4];
    int n;
    size_t len;

    memcpy(&id, raw, 4); /* struct can_frame: can_id in host byte order */
    if (id & TRKA_CAN_EFF_FLAG)
        n = snprintf(buf, cap, "(%" PRId64 ".%06" PRId64 ") %s %08" PRIX32 "#", t_us / 1000000,
                     t_us % 1000000, iface, id & 0x1FFFFFFFu);
    else
        n = snprintf(buf, cap, "(%" PRId64 ".%06" PRId64 ") %s %03" PRIX32 "#", t_us / 1000000,
                     t_us % 1000000, iface, id & 0x7FFu);
    if (n < 0 || (size_t)n + 2u * dlc + 2u > cap)
        return 0;
    len = (size_t)n;
    if (id & TRKA_CAN_RTR_FLAG) {
        buf[len++] = 'R';
    } else {
        for (uint8_t i = 0; i < dlc; i++)
            len += (size_t)snprintf(buf + len, cap - len, "%02X", raw[8 + i]);
    }
    buf[len++] = '\n';
    buf[len] = '\0';
    return len;
}

#ifdef __linux__
trk_status_t trkd_can_open(trkd_source_t *s, char *err, size_t errlen)
{
    struct sockaddr_can addr;
    unsigned idx;
    int fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);

    if (fd < 0) {
        if (errno == EAFNOSUPPORT || errno == EPROTONOSUPPORT) {
            snprintf(err, errlen, "%s: this kernel has no SocketCAN (AF_CAN: %s; try modprobe can-raw)",
                     s->cfg.device, strerror(errno));
            return TRK_E_UNSUPPORTED;
        }
        snprintf(err, errlen, "%s: socket(AF_CAN): %s", s->cfg.device, strerror(errno));
        return TRK_E_IO;
    }
    idx = if_nametoindex(s->cfg.device);
    if (idx == 0) {
        snprintf(err, errlen, "%s: no such CAN interface", s->cfg.device);
        close(fd);
        return TRK_E_IO;
    }
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = (int)idx;
    if (bind(fd, (struct sockaddr *)&addr, sizeof addr) != 0) {
        snprintf(err, errlen, "%s: bind: %s", s->cfg.device, strerror(errno));
        close(fd);
        return TRK_E_IO;
    }
    s->fd = fd;
    s->how = "socketcan";
    return TRK_OK;
}

ssize_t trkd_can_read_line(trkd_source_t *s, int64_t now_us, char *buf, size_t cap)
{
    struct can_frame f;
    uint8_t raw[16];
    ssize_t n = read(s->fd, &f, sizeof f);

    if (n < 0)
        return (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) ? 0 : -1;
    if ((size_t)n < sizeof f) {
        errno = EIO;
        return -1;
    }
    memset(raw, 0, sizeof raw);
    memcpy(raw, &f.can_id, 4);
    raw[4] = f.can_dlc;
    memcpy(raw + 8, f.data, 8);
    return (ssize_t)trkd_can_format(raw, s->cfg.device, now_us, buf, cap);
}
#else
trk_status_t trkd_can_open(trkd_source_t *s, char *err, size_t errlen)
{
    snprintf(err, errlen, "%s: SocketCAN is Linux only", s->cfg.device);
    return TRK_E_UNSUPPORTED;
}

ssize_t trkd_can_read_line(trkd_source_t *s, int64_t now_us, char *buf, size_t cap)
{
    (void)s;
    (void)now_us;
    (void)buf;
    (void)cap;
    errno = ENOSYS;
    return -1;
}
#endif

void trkd_can_close(trkd_source_t *s)
{
    if (s->fd >= 0)
        close(s->fd);
    s->fd = -1;
}
