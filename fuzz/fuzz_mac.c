/* libFuzzer target for the 802.15.4 MAC decoder and the FCS check. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "trka/mac.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    trka_mac_hdr_t h;
    trka_frame_t f;
    trk_status_t st = trka_mac_decode(data, size, &h);

    if (st == TRK_OK) {
        /* the header never claims more bytes than it was given */
        if (h.hdr_len > size || h.sec_len > h.hdr_len) {
            abort();
        }
        memset(&f, 0, sizeof(f));
        st = trka_mac_to_frame(&h, &f);
        if (st != TRK_OK && st != TRK_E_EMPTY) {
            abort();
        }
        if (st == TRK_OK && f.tag_mode == TRKA_ADDR_SHORT && f.tag > 0xFFFF) {
            abort();
        }
    } else if (st != TRK_E_FORMAT && st != TRK_E_VERSION && st != TRK_E_UNSUPPORTED &&
               !(size == 0 && st == TRK_E_FORMAT)) {
        abort();
    }
    (void)trka_mac_check_fcs(data, size);
    return 0;
}
