/**
 * @file notify.h
 * @brief systemd's notification protocol (sd_notify(3)) without libsystemd: READY=1,
 *        RELOADING=1, STOPPING=1 and watchdog keep-alives as datagrams to $NOTIFY_SOCKET.
 *
 * The unit runs trackd as Type=notify with WatchdogSec=: the event loop sends WATCHDOG=1 at
 * half the interval systemd asks for (WATCHDOG_USEC), so a loop that hangs (a blocking call,
 * a deadlock) is killed and restarted instead of silently publishing nothing. Without
 * $NOTIFY_SOCKET (not under systemd, tests) every call is a no-op.
 */
#ifndef TRKD_NOTIFY_H
#define TRKD_NOTIFY_H

#include <stdint.h>

/**
 * @brief Send one state string ("READY=1", ...) to systemd.
 * @return 1 sent; 0 no notification socket; -1 error (errno set).
 */
int trkd_notify(const char *state);

/** @brief The keep-alive period the loop must keep [us]: half of WATCHDOG_USEC; 0 = none. */
int64_t trkd_notify_watchdog_period_us(void);

/** @brief Send WATCHDOG=1 when a period has passed since the last one (monotonic clock). */
void trkd_notify_watchdog(void);

#endif /* TRKD_NOTIFY_H */
