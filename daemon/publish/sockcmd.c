#include "sockcmd.h"

#include <string.h>

static int prv_blank(char c)
{
    return c == ' ' || c == '\t' || c == '\r';
}

trkd_sockcmd_t trkd_sockcmd_parse(const char *line, size_t len)
{
    size_t b = 0, e = len;

    if (line == NULL)
        return len == 0 ? TRKD_SOCKCMD_NONE : TRKD_SOCKCMD_UNKNOWN;
    while (b < e && prv_blank(line[b]))
        b++;
    while (e > b && prv_blank(line[e - 1]))
        e--;
    if (b == e)
        return TRKD_SOCKCMD_NONE;
    /* gpsd clients write "?WATCH={...};": accept the same framing around a bare word. */
    if (line[b] == '?') {
        b++;
        if (e > b && line[e - 1] == ';')
            e--;
    }
    if (e - b == 5 && memcmp(line + b, "STATS", 5) == 0)
        return TRKD_SOCKCMD_STATS;
    if (e - b == 7 && memcmp(line + b, "VERSION", 7) == 0)
        return TRKD_SOCKCMD_VERSION;
    return TRKD_SOCKCMD_UNKNOWN;
}
