/* Example ceiling-node firmware for a Cortex-M4: packs what the radio heard into the node
 * report protocol and writes it to a UART. It links only trka's node encoder (node_enc.c) and
 * no C library at all (-nostdlib), which is what the build of this example demonstrates.
 * The UART and radio are stand-ins: a real node reads its radio driver's receive queue. */
#include <stdint.h>

#include "trka/node.h"

/* A UART data register (memory-mapped; this address is the example's, not a real part's). */
#define UART_DR (*(volatile uint32_t *)0x4000C000u)
#define UART_FR (*(volatile uint32_t *)0x4000C018u)
#define UART_FR_TXFF (1u << 5)

#define NODE_ID 7u
#define CHANNEL 15u

int main(void);

static void prv_uart_write(const uint8_t *b, uint32_t n)
{
    uint32_t i;
    for (i = 0; i < n; i++) {
        while (UART_FR & UART_FR_TXFF) {
        }
        UART_DR = b[i];
    }
}

/* Stand-in for the radio driver: one heard packet per call. */
static void prv_radio_next(trka_node_report_t *r, uint32_t k)
{
    r->tag = 0x11F4u + (k & 3u);
    r->seq = (uint8_t)k;
    r->rssi_dbm = (int8_t)(-40 - (int)(k % 40u));
    r->lqi = (uint8_t)(200u - k % 50u);
    r->t_us = k * 100000u;
    r->flags = TRKA_NODE_F_SEQ | TRKA_NODE_F_LQI | TRKA_NODE_F_TIME;
}

int main(void)
{
    static trka_node_report_t reports[4];
    static uint8_t packet[TRKA_NODE_PACKET_SIZE(4)];
    uint32_t k = 0, i;
    size_t n;

    for (;;) {
        for (i = 0; i < 4u; i++) {
            prv_radio_next(&reports[i], k++);
        }
        if (trka_node_encode(NODE_ID, CHANNEL, reports, 4, packet, sizeof(packet), &n) == TRK_OK) {
            prv_uart_write(packet, (uint32_t)n);
        }
    }
}
