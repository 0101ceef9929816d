/* libFuzzer target: the capture reader (docs/capture-format.md): header, records, cut-off
 * last records, NUL bytes, over-long lines. */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "capture.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static trkd_capture_reader_t r;
    static trkd_capture_rec_t rec;
    char err[600];
    char *copy;
    FILE *f;

    if (size == 0)
        return 0;
    /* fmemopen wants a writable buffer even for reading. */
    copy = malloc(size);
    if (copy == NULL)
        return 0;
    memcpy(copy, data, size);
    f = fmemopen(copy, size, "r");
    if (f == NULL) {
        free(copy);
        return 0;
    }
    if (trkd_capture_open_stream(&r, f, "fuzz.trkcap", err, sizeof err) == TRK_OK)
        while (trkd_capture_next(&r, &rec, err, sizeof err) == TRK_OK) {
        }
    trkd_capture_close(&r);
    fclose(f);
    free(copy);
    return 0;
}
