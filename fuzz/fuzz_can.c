/* libFuzzer target for the CAN report decoder on struct can_frame bytes. A decoded report
 * re-encodes to a message that decodes to the same frame. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "trka/can.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    size_t off;
    for (off = 0; off + TRKA_CAN_FRAME_SIZE <= size; off += TRKA_CAN_FRAME_SIZE) {
        trka_frame_t f, g;
        trka_can_msg_t m;
        if (trka_can_decode_raw(data + off, size - off, &f) != TRK_OK) {
            continue;
        }
        if (trka_can_encode(&f, &m) != TRK_OK || trka_can_decode(&m, &g) != TRK_OK) {
            abort();
        }
        if (g.tag != f.tag || g.ap != f.ap || g.seq != f.seq || g.rssi_dbm != f.rssi_dbm ||
            g.tag_mode != f.tag_mode || g.lqi != f.lqi || g.channel != f.channel) {
            abort();
        }
    }
    return 0;
}
