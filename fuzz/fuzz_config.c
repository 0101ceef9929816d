/* libFuzzer target: trackd's configuration reader (YAML through daemon/common/doc.c, then
 * every key of docs/config.md and the cross checks) on arbitrary bytes. */
#include <stddef.h>
#include <stdint.h>

#include "config.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static trkd_config_t c;
    char err[1024];

    /* "/nonexistent/" keeps relative paths of the input from naming real files here. */
    (void)trkd_config_parse(&c, "/nonexistent/fuzz.yaml", (const char *)data, size, err, sizeof err);
    trkd_config_free(&c);
    return 0;
}
