#include "trk/status.h"

const char *trk_status_str(trk_status_t st)
{
    switch (st) {
    case TRK_OK: return "ok";
    case TRK_E_ARG: return "invalid argument";
    case TRK_E_NOMEM: return "buffer too small";
    case TRK_E_RANGE: return "exceeds compile-time maximum";
    case TRK_E_FORMAT: return "malformed input";
    case TRK_E_VERSION: return "unsupported version";
    case TRK_E_CHECKSUM: return "checksum mismatch";
    case TRK_E_STATE: return "invalid state";
    case TRK_E_NOTFOUND: return "not found";
    case TRK_E_EMPTY: return "no data";
    case TRK_E_IO: return "I/O error";
    case TRK_E_CONFIG: return "invalid configuration";
    case TRK_E_UNSUPPORTED: return "unsupported";
    }
    return "unknown status";
}
