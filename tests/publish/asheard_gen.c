/* Raw sniffer input for the "frames as heard" pcapng test (run_asheard.sh): four MPDUs of
 * different frame versions, types and PAN layouts, each encoded by libtrka's encoders as
 * the nrf, sensniff and ti sniffers send them. The MPDUs follow IEEE 802.15.4 (frame control
 * bits as in Wireshark's packet-ieee802154.h; PAN presence: 2003/2006 sec. 7.2.1.1.5, 2015
 * table 7-2); asheard.tshark_expected.txt lists what each one is, field by field.
 *   usage: asheard_gen OUTDIR   (writes OUTDIR/asheard.{nrf.txt,sensniff.bin,ti.bin}) */
#include <stdio.h>
#include <string.h>

#include "trka/encode.h"

typedef struct mpdu {
    const char *what;
    uint8_t b[64];
    size_t n;
} mpdu_t;

static const mpdu_t k_mpdus[] = {
    {"2003 data, no PAN-ID compression: dst PAN 0x1234, src PAN 0x5678, src 0x0042",
     {0x01, 0x88, 0x10, 0x34, 0x12, 0xFF, 0xFF, 0x78, 0x56, 0x42, 0x00, 0x68, 0x69},
     13},
    {"2006 MAC command (data request), ack request, PAN-ID compression, dst PAN 0xabcd, src "
     "00:11:22:33:44:55:66:77",
     {0x63, 0xD8, 0x11, 0xCD, 0xAB, 0x00, 0x00, 0x77, 0x66, 0x55, 0x44, 0x33, 0x22, 0x11, 0x00, 0x04},
     16},
    {"2015 data, PAN-ID compression (table 7-2: dst PAN only) 0xa541, src 0x11f4",
     {0x41, 0xA8, 0x12, 0x41, 0xA5, 0xFF, 0xFF, 0xF4, 0x11, 0x68, 0x69},
     11},
    {"2015 data with security (the nRF sniffer README example), src 0x11f4",
     {0x49, 0xA8, 0x5D, 0x41, 0xA5, 0xFF, 0xFF, 0xF4, 0x11, 0x0F, 0x10, 0x27, 0x00, 0x00, 0x36, 0x97,
      0x56, 0xE6, 0x56, 0x19, 0xD0, 0x94, 0x28, 0xA0, 0x4B, 0x30, 0x19, 0x51, 0x82, 0x1D, 0xB2, 0x34,
      0x46, 0x0A, 0xA5, 0xEC, 0x4F, 0xF5, 0x06, 0x63, 0x1E, 0xF8, 0xAD, 0xB2, 0x26, 0x74, 0x68},
     47},
};

typedef trk_status_t (*enc_fn)(const trka_frame_t *, const uint8_t *, size_t, uint8_t *, size_t, size_t *);

static int write_file(const char *dir, const char *name, enc_fn enc)
{
    char path[512];
    FILE *f;
    size_t i;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    f = fopen(path, "wb");
    if (f == NULL) {
        perror(path);
        return 1;
    }
    for (i = 0; i < sizeof k_mpdus / sizeof k_mpdus[0]; i++) {
        trka_frame_t fr;
        uint8_t out[512];
        size_t n;
        memset(&fr, 0, sizeof fr);
        fr.rssi_dbm = (float)(-40 - (int)i);
        fr.lqi = (uint8_t)(100 + i);
        fr.has_lqi = 1;
        fr.t = 1000000 + 500000 * (int64_t)i; /* sniffer clock: 1 s after boot, then +0.5 s */
        fr.t_kind = TRKA_T_DEVICE;
        if (enc(&fr, k_mpdus[i].b, k_mpdus[i].n, out, sizeof out, &n) != TRK_OK ||
            fwrite(out, 1, n, f) != n) {
            fprintf(stderr, "asheard_gen: %s: cannot encode \"%s\"\n", name, k_mpdus[i].what);
            fclose(f);
            return 1;
        }
    }
    return fclose(f) == 0 ? 0 : 1;
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: asheard_gen OUTDIR\n");
        return 2;
    }
    return write_file(argv[1], "asheard.nrf.txt", trka_encode_nrf) ||
           write_file(argv[1], "asheard.sensniff.bin", trka_encode_sensniff) ||
           write_file(argv[1], "asheard.ti.bin", trka_encode_ti);
}
