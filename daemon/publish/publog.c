#include "publog.h"

#include <stdarg.h>
#include <stdio.h>

void trkd_pub_logf(const trkd_pub_log_t *log, trkd_log_level_t level, const char *fmt, ...)
{
    char line[512];
    va_list ap;

    if (log == NULL || log->fn == NULL)
        return;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    log->fn(log->user, level, line);
}
