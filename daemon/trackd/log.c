/* trackd log: see log.h. The level is process state on purpose: there is one log per
 * process, and passing a logger through every call would buy nothing here. */
#include "log.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static trkd_log_level_t g_level = TRKD_LOG_INFO;
static int g_journal = -1; /* -1 unknown, 0 plain stderr, 1 journald stream */

void trkd_log_set_level(trkd_log_level_t level)
{
    g_level = level;
}

trkd_log_level_t trkd_log_get_level(void)
{
    return g_level;
}

int trkd_log_parse_level(const char *s, trkd_log_level_t *out)
{
    static const struct {
        const char *name;
        trkd_log_level_t level;
    } names[] = {
        {"error", TRKD_LOG_ERROR}, {"warn", TRKD_LOG_WARN},   {"warning", TRKD_LOG_WARN},
        {"info", TRKD_LOG_INFO},   {"debug", TRKD_LOG_DEBUG},
    };
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        if (s && strcasecmp(s, names[i].name) == 0) {
            *out = names[i].level;
            return 0;
        }
    }
    return -1;
}

void trkd_log(trkd_log_level_t level, const char *fmt, ...)
{
    static const char *const tag[] = {"error", "warning", "info", "debug"};
    static const int syslog_prio[] = {3, 4, 6, 7};
    char line[1024];
    va_list ap;

    if (level > g_level)
        return;
    if (g_journal < 0)
        g_journal = getenv("JOURNAL_STREAM") != NULL;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    /* One fprintf per line so lines from one process never interleave mid-line. */
    if (g_journal)
        fprintf(stderr, "<%d>%s\n", syslog_prio[level], line);
    else
        fprintf(stderr, "trackd: %s: %s\n", tag[level], line);
}

void trkd_ratelimit_init(trkd_ratelimit_t *rl, int64_t period_us)
{
    rl->period_us = period_us;
    rl->last_us = INT64_MIN;
    rl->suppressed = 0;
}

uint64_t trkd_ratelimit_hit(trkd_ratelimit_t *rl, int64_t now_us)
{
    if (rl->last_us == INT64_MIN || now_us - rl->last_us >= rl->period_us || now_us < rl->last_us) {
        uint64_t n = rl->suppressed + 1;
        rl->suppressed = 0;
        rl->last_us = now_us;
        return n;
    }
    rl->suppressed++;
    return 0;
}
