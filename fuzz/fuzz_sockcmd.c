/* libFuzzer target: the socket protocol's command parser (sockcmd.h), line by line as the
 * socket publisher splits client input. */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "sockcmd.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *p = (const char *)data, *end = p + size;

    while (p < end) {
        const char *nl = memchr(p, '\n', (size_t)(end - p));
        size_t n = (size_t)((nl ? nl : end) - p);

        if (n <= TRKD_SOCKCMD_LINE_MAX)
            (void)trkd_sockcmd_parse(p, n);
        p += n + 1;
    }
    return 0;
}
