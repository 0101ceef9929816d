/* Serial ports: libserialport, with a termios fallback for virtual ports (see source.h). */
#include "source.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <libserialport.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

static int prv_framing(const char *f, int *bits, char *parity, int *stop)
{
    if (f[0] == '\0') {
        *bits = 8;
        *parity = 'N';
        *stop = 1;
        return 0;
    }
    if (strlen(f) != 3 || f[0] < '5' || f[0] > '8' || !strchr("NEO", f[1]) || (f[2] != '1' && f[2] != '2'))
        return -1;
    *bits = f[0] - '0';
    *parity = f[1];
    *stop = f[2] - '0';
    return 0;
}

static speed_t prv_speed(uint32_t baud)
{
    static const struct {
        uint32_t b;
        speed_t s;
    } t[] = {
        {9600, B9600},       {19200, B19200},     {38400, B38400},     {57600, B57600},
        {115200, B115200},   {230400, B230400},   {460800, B460800},   {921600, B921600},
        {1000000, B1000000}, {2000000, B2000000}, {3000000, B3000000},
    };
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++)
        if (t[i].b == baud)
            return t[i].s;
    return B0;
}

/* The path to open: the configured one, or what a usb: source resolved to. */
static const char *prv_dev(const trkd_source_t *s)
{
    return s->cfg.usb_vid ? s->usb_dev : s->cfg.device;
}

static trk_status_t prv_open_sp(trkd_source_t *s, uint32_t baud, int bits, char parity, int stop, char *err,
                                size_t errlen)
{
    struct sp_port *p = NULL;
    int fd = -1;

    if (sp_get_port_by_name(prv_dev(s), &p) != SP_OK)
        return TRK_E_NOTFOUND; /* not a port libserialport knows: try termios */
    if (sp_open(p, SP_MODE_READ_WRITE) != SP_OK) {
        char *m = sp_last_error_message();
        snprintf(err, errlen, "%s: %s", s->cfg.device, m ? m : "cannot open");
        sp_free_error_message(m);
        sp_free_port(p);
        return TRK_E_IO;
    }
    if (sp_set_baudrate(p, (int)baud) != SP_OK || sp_set_bits(p, bits) != SP_OK ||
        sp_set_parity(p, parity == 'N'   ? SP_PARITY_NONE
                         : parity == 'E' ? SP_PARITY_EVEN
                                         : SP_PARITY_ODD) != SP_OK ||
        sp_set_stopbits(p, stop) != SP_OK || sp_set_flowcontrol(p, SP_FLOWCONTROL_NONE) != SP_OK) {
        snprintf(err, errlen, "%s: cannot set %u baud %d%c%d", s->cfg.device, (unsigned)baud, bits, parity,
                 stop);
        sp_close(p);
        sp_free_port(p);
        return TRK_E_IO;
    }
    /* The nRF sniffer's CDC-ACM only talks once the host asserts DTR. */
    (void)sp_set_dtr(p, SP_DTR_ON);
    (void)sp_set_rts(p, SP_RTS_ON);
    if (sp_get_port_handle(p, &fd) != SP_OK || fd < 0) {
        snprintf(err, errlen, "%s: no file descriptor", s->cfg.device);
        sp_close(p);
        sp_free_port(p);
        return TRK_E_IO;
    }
    fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
    s->sp = p;
    s->fd = fd;
    s->how = "libserialport";
    return TRK_OK;
}

int trkd_serial_not_port(int fd, char *err, size_t errlen, const char *name)
{
    struct stat sb;

    if (fstat(fd, &sb) != 0 || S_ISFIFO(sb.st_mode) || S_ISSOCK(sb.st_mode) || isatty(fd))
        return 0;
    /* A regular file reads to its end at once and /dev/null reads nothing: both look like
     * a sniffer that was unplugged immediately, every 2 s, which helps nobody. */
    snprintf(err, errlen,
             "%s is not a serial port (%s); give the sniffer's tty, or replay a capture with "
             "type: replay",
             name,
             S_ISREG(sb.st_mode)   ? "a regular file"
             : S_ISDIR(sb.st_mode) ? "a directory"
                                   : "a device that is not a terminal");
    return -1;
}

static trk_status_t prv_open_termios(trkd_source_t *s, uint32_t baud, int bits, char parity, int stop,
                                     char *err, size_t errlen)
{
    struct termios tio;
    speed_t sp = prv_speed(baud);
    int fd = open(prv_dev(s), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);

    if (fd < 0) {
        snprintf(err, errlen, "%s: %s", s->cfg.device, strerror(errno));
        return TRK_E_IO;
    }
    if (tcgetattr(fd, &tio) == 0) {
        cfmakeraw(&tio);
        tio.c_cflag &= (tcflag_t) ~(CSIZE | PARENB | PARODD | CSTOPB | CRTSCTS);
        tio.c_cflag |= CLOCAL | CREAD;
        tio.c_cflag |= bits == 5 ? CS5 : bits == 6 ? CS6 : bits == 7 ? CS7 : CS8;
        if (parity != 'N')
            tio.c_cflag |= PARENB | (parity == 'O' ? PARODD : 0);
        if (stop == 2)
            tio.c_cflag |= CSTOPB;
        tio.c_cc[VMIN] = 1;
        tio.c_cc[VTIME] = 0;
        if (sp != B0) {
            cfsetispeed(&tio, sp);
            cfsetospeed(&tio, sp);
        }
        if (tcsetattr(fd, TCSANOW, &tio) != 0) {
            snprintf(err, errlen, "%s: cannot configure: %s", s->cfg.device, strerror(errno));
            close(fd);
            return TRK_E_IO;
        }
        {
            int dtr = TIOCM_DTR | TIOCM_RTS;
            (void)ioctl(fd, TIOCMBIS, &dtr); /* ptys refuse it; harmless */
        }
    } else if (errno != ENOTTY) {
        snprintf(err, errlen, "%s: %s", s->cfg.device, strerror(errno));
        close(fd);
        return TRK_E_IO;
    } else if (trkd_serial_not_port(fd, err, errlen, s->cfg.device) != 0) {
        close(fd);
        return TRK_E_CONFIG;
    }
    /* A FIFO or a socket also works (ser2net's raw mode behind socat). */
    s->fd = fd;
    s->how = "termios";
    return TRK_OK;
}

size_t trkd_serial_find_usb(int vid, int pid, const char *serial, char names[][TRKD_PATH_MAX], size_t cap)
{
    struct sp_port **ports = NULL;
    size_t n = 0;

    if (sp_list_ports(&ports) != SP_OK)
        return 0;
    for (size_t i = 0; ports[i] && n < cap; i++) {
        int v = 0, p = 0;
        const char *sn;
        if (sp_get_port_transport(ports[i]) != SP_TRANSPORT_USB ||
            sp_get_port_usb_vid_pid(ports[i], &v, &p) != SP_OK || v != vid || p != pid)
            continue;
        sn = sp_get_port_usb_serial(ports[i]);
        if (serial && serial[0] && (!sn || strcmp(sn, serial) != 0))
            continue;
        snprintf(names[n++], TRKD_PATH_MAX, "%s", sp_get_port_name(ports[i]));
    }
    sp_free_port_list(ports);
    return n;
}

trk_status_t trkd_serial_open(trkd_source_t *s, char *err, size_t errlen)
{
    uint32_t baud = s->cfg.baud ? s->cfg.baud : trka_adapter_default_baud(s->adapter);
    int bits, stop;
    char parity;
    trk_status_t st;

    if (prv_framing(s->cfg.framing, &bits, &parity, &stop) != 0) {
        snprintf(err, errlen, "%s: bad framing \"%s\"", s->cfg.device, s->cfg.framing);
        return TRK_E_CONFIG;
    }
    st = prv_open_sp(s, baud, bits, parity, stop, err, errlen);
    if (st == TRK_E_NOTFOUND)
        st = prv_open_termios(s, baud, bits, parity, stop, err, errlen);
    return st;
}

void trkd_serial_close(trkd_source_t *s)
{
    if (s->sp) {
        sp_close(s->sp);
        sp_free_port(s->sp);
        s->sp = NULL;
    } else if (s->fd >= 0) {
        close(s->fd);
    }
    s->fd = -1;
}

static void prv_write_all(int fd, const void *buf, size_t len)
{
    const uint8_t *p = buf;
    while (len > 0) {
        ssize_t n = write(fd, p, len);
        if (n <= 0)
            return; /* best effort: a sniffer that does not listen still streams */
        p += n;
        len -= (size_t)n;
    }
}

void trkd_serial_start(trkd_source_t *s)
{
    uint8_t cmd[TRKA_START_MAX];
    size_t n;

    if (s->fd < 0)
        return;
    /* What to send is the adapter's knowledge (trka_adapter_start()); sending it is ours. */
    n = trka_adapter_start(s->adapter, s->cfg.channel, cmd, sizeof cmd);
    if (n)
        prv_write_all(s->fd, cmd, n);
}

/* USB ids of sniffers we can name (protocols.md). Others are listed without a guess. */
static const struct {
    int vid, pid;
    const char *adapter;
    const char *what;
} known[] = {
    {0x1915, 0x154B, "nrf", "Nordic nRF52840 dongle, 802.15.4 sniffer firmware"},
    {0x0451, 0xBEF3, "ti", "TI XDS110 LaunchPad (Packet Sniffer 2 firmware, or sensniff)"},
    {0x0403, 0x6015, "xbee", "FTDI FT231X, as on Digi XBee USB boards"},
    {0x10C4, 0xEA60, "sensniff", "Silicon Labs CP210x, as on Zolertia boards (sensniff)"},
};

static void prv_by_id(const char *dev, char *out, size_t cap)
{
    DIR *d = opendir("/dev/serial/by-id");
    struct dirent *de;
    out[0] = '\0';
    if (!d)
        return;
    while ((de = readdir(d)) != NULL) {
        char link[PATH_MAX], real[PATH_MAX];
        if (de->d_name[0] == '.')
            continue;
        snprintf(link, sizeof link, "/dev/serial/by-id/%s", de->d_name);
        if (realpath(link, real) && strcmp(real, dev) == 0) {
            snprintf(out, cap, "%s", link);
            break;
        }
    }
    closedir(d);
}

int trkd_serial_list(FILE *out)
{
    struct sp_port **ports = NULL;
    int n = 0;

    if (sp_list_ports(&ports) != SP_OK)
        return -1;
    for (; ports[n]; n++) {
        struct sp_port *p = ports[n];
        const char *name = sp_get_port_name(p);
        const char *desc = sp_get_port_description(p);
        int vid = 0, pid = 0;
        char byid[PATH_MAX];
        const char *adapter = "", *what = "";

        prv_by_id(name, byid, sizeof byid);
        if (sp_get_port_transport(p) == SP_TRANSPORT_USB && sp_get_port_usb_vid_pid(p, &vid, &pid) == SP_OK) {
            for (size_t i = 0; i < sizeof known / sizeof known[0]; i++)
                if (known[i].vid == vid && known[i].pid == pid) {
                    adapter = known[i].adapter;
                    what = known[i].what;
                }
            fprintf(out, "%s\tusb %04x:%04x\t%s", name, (unsigned)vid, (unsigned)pid, desc ? desc : "");
        } else {
            fprintf(out, "%s\t-\t%s", name, desc ? desc : "");
        }
        if (adapter[0])
            fprintf(out, "\tadapter=%s (%s)", adapter, what);
        if (byid[0])
            fprintf(out, "\t%s", byid);
        fputc('\n', out);
    }
    sp_free_port_list(ports);
    return n;
}
