/**
 * @file source.h
 * @brief One input of trackd: a serial port, a CAN interface, stdin, or one source of a
 *        replayed capture, with its adapter's parser and its own clock mapping.
 *
 * The platform back ends (serial.c, can.c) sit behind the open/read/close functions here;
 * the event loop only sees a file descriptor (or none, for captured sources, which the
 * replay driver feeds).
 */
#ifndef TRKD_SOURCE_H
#define TRKD_SOURCE_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <sys/types.h>

#include "agg.h"
#include "config.h"
#include "log.h"
#include "trka/adapter.h"

struct sp_port;
struct trkd_app;

typedef enum trkd_src_state {
    TRKD_ST_CLOSED = 0, /**< not opened yet */
    TRKD_ST_OPEN,
    TRKD_ST_RETRY, /**< lost (unplugged); reopened every TRKD_RETRY_US */
    TRKD_ST_EOF    /**< stdin or a capture ended: never reopened */
} trkd_src_state_t;

/** Interval of reopen attempts of a lost port [us] (as gpsd). */
#define TRKD_RETRY_US 2000000
/** At most one "bad data" log line per source per this period [us]. */
#define TRKD_GARBAGE_LOG_US 10000000

struct trkd_source_ops;

typedef struct trkd_source {
    trkd_source_cfg_t cfg;
    const struct trkd_source_ops *ops; /**< how this type opens, reads and closes (srcops.h) */
    const trka_adapter_t *adapter;
    trka_parser_t parser;
    int fd;             /**< -1 when closed or not fd-based */
    struct sp_port *sp; /**< libserialport handle when that path is used */
    trkd_src_state_t state;
    int64_t retry_at_us;
    const char *how;             /**< which open path is in use, for the log */
    char usb_dev[TRKD_PATH_MAX]; /**< device a usb: source resolved to at its last open */
    trkd_clocksync_t clock;
    trkd_ratelimit_t rl_bad;
    uint64_t bad_logged;     /**< frames_bad at the last bad-data log line */
    uint64_t skipped_logged; /**< bytes_skipped at the last bad-data log line */
    uint64_t frames;         /**< frames handed to the aggregator */
    uint64_t no_ap;          /**< frames dropped: neither the protocol nor the config names the AP */
    uint64_t bytes;          /**< bytes read */
    struct trkd_mqttsrc *mq; /**< type mqtt: its client and gateways (mqttsrc.c) */
    struct trkd_app *app;
} trkd_source_t;

/**
 * @brief Whether an opened "serial" descriptor is something no sniffer can be behind: a
 *        regular file, a directory, a character device that is no terminal (/dev/null).
 *        FIFOs and sockets are accepted (ser2net / socat setups).
 * @return 0 when usable; -1 with a message in @p err naming @p name.
 */
int trkd_serial_not_port(int fd, char *err, size_t errlen, const char *name);

/**
 * @brief Opens a serial port: libserialport first; when it refuses the device (ptys,
 *        socat/ser2net ports have no sysfs entry) plain open() + termios.
 * @return TRK_OK (s->fd set, s->how says which path); TRK_E_IO with a message in err.
 */
trk_status_t trkd_serial_open(trkd_source_t *s, char *err, size_t errlen);

/**
 * @brief Serial ports whose USB VID:PID (and serial number, when @p serial is not "") match,
 *        in libserialport's enumeration order.
 * @param names receives up to @p cap device names
 * @return the number of matches written (0 if none, or enumeration failed).
 */
size_t trkd_serial_find_usb(int vid, int pid, const char *serial, char names[][TRKD_PATH_MAX], size_t cap);

/** @brief Closes a serial port opened by trkd_serial_open(). */
void trkd_serial_close(trkd_source_t *s);

/**
 * @brief Sends the adapter's start sequence (nRF: channel + receive; sensniff: set channel;
 *        TI: start), best effort.
 */
void trkd_serial_start(trkd_source_t *s);

/**
 * @brief Prints the serial ports libserialport sees, with USB VID:PID, /dev/serial/by-id
 *        names, and the adapter of known sniffers.
 * @return number of ports listed, or -1 if enumeration failed.
 */
int trkd_serial_list(FILE *out);

/**
 * @brief Opens a CAN_RAW socket bound to interface s->cfg.device.
 * @return TRK_OK; TRK_E_UNSUPPORTED when the kernel has no AF_CAN (message says so);
 *         TRK_E_IO for other failures (no such interface).
 */
trk_status_t trkd_can_open(trkd_source_t *s, char *err, size_t errlen);

/**
 * @brief Reads one CAN frame and writes it as a candump log line
 *        "(sec.usec) iface ID#DATA\n", the text the `candump` adapter parses (and that the
 *        capture records), stamped with @p now_us.
 * @return bytes written to buf, 0 if nothing was there (EAGAIN), -1 on error (errno).
 */
ssize_t trkd_can_read_line(trkd_source_t *s, int64_t now_us, char *buf, size_t cap);

/** @brief Closes a CAN socket. */
void trkd_can_close(trkd_source_t *s);

/** @brief Formats a CAN frame (SocketCAN bytes) as a candump log line; see trkd_can_read_line(). */
size_t trkd_can_format(const uint8_t raw[16], const char *iface, int64_t t_us, char *buf, size_t cap);

#endif /* TRKD_SOURCE_H */
