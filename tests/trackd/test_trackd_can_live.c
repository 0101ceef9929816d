/* Live SocketCAN test: opens vcan0 through trackd's CAN source, sends one report with a
 * second raw socket and reads it back as a candump line. Exits 77 (ctest: skipped) with the
 * reason when the kernel has no AF_CAN or vcan0 does not exist
 * (`ip link add vcan0 type vcan && ip link set vcan0 up` to run it). */
#include <errno.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>
#ifdef __linux__
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#endif

#include "source.h"

#define SKIP 77

int main(void)
{
#ifndef __linux__
    printf("SKIP: SocketCAN is Linux only\n");
    return SKIP;
#else
    trkd_source_t s;
    char err[256], line[128];
    struct sockaddr_can addr;
    struct can_frame f;
    struct pollfd pfd;
    int tx;
    trk_status_t st;
    ssize_t n;

    memset(&s, 0, sizeof s);
    s.fd = -1;
    snprintf(s.cfg.device, sizeof s.cfg.device, "vcan0");
    st = trkd_can_open(&s, err, sizeof err);
    if (st == TRK_E_UNSUPPORTED) {
        printf("SKIP: %s\n", err);
        return SKIP;
    }
    if (st != TRK_OK) {
        printf("SKIP: %s (create it: ip link add vcan0 type vcan && ip link set vcan0 up)\n", err);
        return SKIP;
    }
    tx = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = (int)if_nametoindex("vcan0");
    if (tx < 0 || bind(tx, (struct sockaddr *)&addr, sizeof addr) != 0) {
        printf("FAIL: second socket: %s\n", strerror(errno));
        return 1;
    }
    memset(&f, 0, sizeof f);
    f.can_id = 0x48D;
    f.can_dlc = 6;
    memcpy(f.data, "\xf4\x11\x09\xc7\xc8\x0f", 6);
    if (write(tx, &f, sizeof f) != (ssize_t)sizeof f) {
        printf("FAIL: write: %s\n", strerror(errno));
        return 1;
    }
    pfd.fd = s.fd;
    pfd.events = POLLIN;
    if (poll(&pfd, 1, 2000) != 1) {
        printf("FAIL: nothing received on vcan0\n");
        return 1;
    }
    n = trkd_can_read_line(&s, 1000000, line, sizeof line);
    if (n <= 0 || strcmp(line, "(1.000000) vcan0 48D#F41109C7C80F\n") != 0) {
        printf("FAIL: got '%s'\n", n > 0 ? line : "(nothing)");
        return 1;
    }
    trkd_can_close(&s);
    close(tx);
    printf("ok: %s", line);
    return 0;
#endif
}
