#include "out.h"

trk_status_t trkd_out_line(trkd_out_t *o, const char *line, size_t len)
{
    if (o == NULL || o->f == NULL || line == NULL)
        return TRK_E_ARG;
    if (fwrite(line, 1, len, o->f) != len || fputc('\n', o->f) == EOF || fflush(o->f) != 0) {
        clearerr(o->f);
        o->errors++;
        return TRK_E_IO;
    }
    o->lines++;
    return TRK_OK;
}
