/* What a host sends a sniffer after opening its port, per adapter (trka_adapter_start()):
 * the bytes only; writing them is the host's job (this library does no I/O). */
#include <stdio.h>
#include <string.h>
#include "prv.h"

static size_t prv_put(uint8_t *buf, size_t cap, const void *src, size_t n)
{
    if (n > cap)
        return 0;
    memcpy(buf, src, n);
    return n;
}

/* nRF Sniffer for 802.15.4 (its shell): quiet the echo, pick the channel, start receiving. */
size_t trka_start_nrf_(int channel, uint8_t *buf, size_t cap)
{
    char txt[TRKA_START_MAX];
    int n;
    if (channel >= 11 && channel <= 26)
        n = snprintf(txt, sizeof txt, "sleep\r\nshell echo off\r\nchannel %d\r\nreceive\r\n", channel);
    else
        n = snprintf(txt, sizeof txt, "sleep\r\nshell echo off\r\nreceive\r\n");
    return n > 0 ? prv_put(buf, cap, txt, (size_t)n) : 0;
}

/* sensniff: the version 2 SET_CHANNEL command, when a channel is configured. */
size_t trka_start_sensniff_(int channel, uint8_t *buf, size_t cap)
{
    uint8_t m[] = {0xC1, 0x1F, 0xFE, 0x72, 0x02, 0x84, 0x00, 0x01, 0};
    if (channel < 11 || channel > 26)
        return 0;
    m[8] = (uint8_t)channel;
    return prv_put(buf, cap, m, sizeof m);
}

/* TI Packet Sniffer 2: the start command. */
size_t trka_start_ti_(int channel, uint8_t *buf, size_t cap)
{
    static const uint8_t start[] = {0x40, 0x53, 0x41, 0x00, 0x00, 0x41, 0x40, 0x45};
    (void)channel;
    return prv_put(buf, cap, start, sizeof start);
}
