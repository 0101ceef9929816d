/* Writes the export that run_tshark.sh reads with tshark: the frames of pcapng_frames.h.
 * usage: pcapng_gen -o OUT.pcapng */
#include <stdio.h>
#include <string.h>

#include "pcapng.h"
#include "pcapng_frames.h"

int main(int argc, char **argv)
{
    trkd_pcapng_t w;
    trka_frame_t f;
    FILE *out;
    int bad = 0;

    if (argc != 3 || strcmp(argv[1], "-o") != 0) {
        fprintf(stderr, "usage: %s -o out.pcapng\n", argv[0]);
        return 2;
    }
    out = fopen(argv[2], "wb");
    if (out == NULL || trkd_pcapng_open(&w, out) != TRK_OK)
        return 1;
    f = frame_short();
    bad |= trkd_pcapng_write(&w, &f, NULL, 0, 0, f.t) != TRK_OK;
    f = frame_ext();
    bad |= trkd_pcapng_write(&w, &f, NULL, 0, 0, INT64_C(1765615384200000)) != TRK_OK;
    f = frame_ref();
    bad |= trkd_pcapng_write(&w, &f, k_ref_mpdu, sizeof k_ref_mpdu, 1, INT64_C(1765615384300000)) != TRK_OK;
    /* the same MPDU as a sniffer that strips the FCS reports it */
    f.has_ap = 0;
    bad |=
        trkd_pcapng_write(&w, &f, k_ref_mpdu, sizeof k_ref_mpdu - 2, 0, INT64_C(1765615384400000)) != TRK_OK;
    bad |= fclose(out) != 0;
    return bad ? 1 : 0;
}
