#include "out.h"

#include <string.h>

trk_status_t trkd_out_open(trkd_out_t *o, int fd, size_t cap, const trkd_pub_log_t *log)
{
    if (o == NULL)
        return TRK_E_ARG;
    memset(o, 0, sizeof *o);
    return trkd_sink_init(&o->sink, fd, 0, "stdout", cap, log);
}

trk_status_t trkd_out_line(trkd_out_t *o, const char *line, size_t len)
{
    char buf[TRKD_OUT_LINE_MAX];
    trk_status_t st;

    if (o == NULL || line == NULL)
        return TRK_E_ARG;
    if (len >= sizeof buf) {
        o->errors++;
        return TRK_E_ARG;
    }
    /* One record with its newline, so a dropped line is dropped whole. */
    memcpy(buf, line, len);
    buf[len] = '\n';
    st = trkd_sink_write(&o->sink, buf, len + 1);
    if (st == TRK_OK)
        o->lines++;
    else
        o->errors++;
    return st;
}

void trkd_out_close(trkd_out_t *o, int wait_ms)
{
    if (o != NULL)
        (void)trkd_sink_close(&o->sink, wait_ms);
}
