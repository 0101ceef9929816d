/* Stdio-formatted records through a bounded sink: see recfile.h. */
#include "recfile.h"

#include <errno.h>
#include <string.h>

trk_status_t trkd_recfile_open(trkd_recfile_t *r, const char *path, const char *name, size_t cap,
                               const trkd_pub_log_t *log)
{
    trk_status_t st;

    if (r == NULL || path == NULL || name == NULL)
        return TRK_E_ARG;
    memset(r, 0, sizeof *r);
    st = trkd_sink_create(&r->sink, path, name, cap, log);
    if (st != TRK_OK)
        return st;
    r->mem = fmemopen(r->rec, sizeof r->rec, "w");
    if (r->mem == NULL) {
        int e = errno;
        (void)trkd_sink_close(&r->sink, 0);
        errno = e;
        return TRK_E_NOMEM;
    }
    return TRK_OK;
}

int trkd_recfile_on(const trkd_recfile_t *r)
{
    return r != NULL && r->mem != NULL && trkd_sink_running(&r->sink);
}

FILE *trkd_recfile_begin(trkd_recfile_t *r)
{
    if (!trkd_recfile_on(r))
        return NULL;
    clearerr(r->mem);
    rewind(r->mem);
    return r->mem;
}

trk_status_t trkd_recfile_end(trkd_recfile_t *r)
{
    long n;

    if (r == NULL || r->mem == NULL)
        return TRK_E_ARG;
    n = fflush(r->mem) == 0 && !ferror(r->mem) ? ftell(r->mem) : -1;
    /* A record that filled the memory stream was cut: drop it rather than write half. */
    if (n < 0 || (size_t)n >= sizeof r->rec - 1) {
        r->too_long++;
        r->sink.st.dropped++;
        return TRK_E_RANGE;
    }
    return n > 0 ? trkd_sink_write(&r->sink, r->rec, (size_t)n) : TRK_OK;
}

void trkd_recfile_tick(trkd_recfile_t *r, int64_t now_us)
{
    if (!trkd_recfile_on(r) || now_us - r->flushed_us < 1000000)
        return;
    (void)trkd_sink_flush(&r->sink);
    r->flushed_us = now_us;
}

int trkd_recfile_close(trkd_recfile_t *r, int wait_ms)
{
    int rc;

    if (r == NULL || r->mem == NULL)
        return 0;
    rc = trkd_sink_close(&r->sink, wait_ms);
    fclose(r->mem);
    r->mem = NULL;
    return rc != 0 || r->too_long != 0 ? -1 : 0;
}
