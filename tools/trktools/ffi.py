"""cffi declarations (ABI mode) of libtrack.so's tracker, baselines and site view.

The structs are declared here by hand, so the library is asked for its own sizes
(trk_abi_sizeof) at load time and a mismatch -- a library built with other maxima than
TRK_MAX_TAGS / TRK_MAX_MEAS_APS below -- is refused with a clear error instead of corrupting
memory. trk_site_t is declared up to the tracker contract only (libtrack/include/trk/site.h);
the site compiler appends fields, so a site is allocated with the library's own size and the
appended fields stay zero.

Library lookup: $TRK_LIB_DIR/libtrack.so, else <build dir>/libtrack/libtrack.so where the
build directory is $TRK_BUILD_DIR or <repo>/build (trktools.build).
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import Optional

import cffi

from . import build

MAX_TAGS = 4          # TRK_MAX_TAGS (trk/tracker_opt.h default)
MAX_MEAS_APS = 32     # TRK_MAX_MEAS_APS (trk/opt.h default)
NAME_MAX = 32         # TRK_NAME_MAX
RSS_NONE = -32768     # TRK_RSS_NONE
RSS_SCALE = 100       # TRK_RSS_SCALE
ROOM_NONE = 0xFFFF    # TRK_ROOM_NONE
KIND_RT, KIND_SMOOTHED = 0, 1

CDEF = f"""
typedef int trk_status_t;
const char *trk_status_str(trk_status_t st);

typedef struct trk_cell {{ float x; float y; uint16_t room; uint8_t floor; uint8_t flags; }} trk_cell_t;
typedef struct trk_ap {{ uint32_t id; float x, y, z; float offset_db; uint8_t floor; }} trk_ap_t;
typedef struct trk_room {{ char name[{NAME_MAX}]; uint8_t floor; }} trk_room_t;
typedef struct trk_site {{
    uint32_t n_cells; uint16_t n_aps; uint16_t n_rooms; uint8_t n_floors;
    float cell_size_m; float step_m; float dt_s;
    const trk_cell_t *cells; const trk_ap_t *aps; const trk_room_t *rooms; const int16_t *rss;
    const uint32_t *reach_off; const uint32_t *reach_idx;
}} trk_site_t;

typedef struct trk_meas_ap {{ uint32_t ap_id; float rss_dbm; }} trk_meas_ap_t;
typedef struct trk_meas_tag {{ uint32_t tag_id; uint32_t n_aps; trk_meas_ap_t ap[{MAX_MEAS_APS}]; }} trk_meas_tag_t;
typedef struct trk_meas {{ uint32_t entity; uint32_t n_tags; double t; trk_meas_tag_t tags[{MAX_TAGS}]; }} trk_meas_t;

typedef struct trk_position {{
    double t; double cost; uint32_t entity; uint32_t cell; float x; float y; float heading;
    uint16_t room; uint8_t kind; uint8_t floor;
}} trk_position_t;
typedef float (*trk_comp_fn)(void *user, const trk_site_t *site, uint32_t cell,
                             uint32_t prev_cell, uint32_t tag, uint32_t ap);
typedef struct trk_tracker_cfg {{
    uint32_t entity; uint32_t max_paths; uint32_t lag; uint32_t n_strongest; uint32_t start_levels;
    float start_spacing_m; float restart_gap_s; float gate_mse_db2; float missing_rss_dbm;
    trk_comp_fn comp_fn; void *comp_user;
}} trk_tracker_cfg_t;
typedef struct trk_update_out {{
    trk_position_t rt; trk_position_t *smoothed; uint32_t smoothed_cap; uint32_t n_smoothed;
    uint32_t n_pairs; uint32_t n_unknown_aps; uint32_t steps; uint32_t n_paths;
    uint8_t has_rt; uint8_t restarted;
}} trk_update_out_t;
typedef struct trk_tracker trk_tracker_t;
typedef struct trk_scratch trk_scratch_t;

void trk_tracker_cfg_default(trk_tracker_cfg_t *cfg);
trk_status_t trk_tracker_cfg_check(const trk_tracker_cfg_t *cfg);
trk_status_t trk_tracker_mem_size(const trk_tracker_cfg_t *cfg, size_t *size);
trk_status_t trk_tracker_init(void *buf, size_t len, const trk_tracker_cfg_t *cfg,
                              const trk_site_t *site, trk_tracker_t **out);
void trk_tracker_reset(trk_tracker_t *t);
trk_status_t trk_scratch_size(const trk_site_t *site, size_t *size);
trk_status_t trk_scratch_init(void *buf, size_t len, const trk_site_t *site, trk_scratch_t **out);
trk_status_t trk_tracker_update(trk_tracker_t *t, trk_scratch_t *s, const trk_meas_t *m,
                                double dt_s, trk_update_out_t *out);
trk_status_t trk_tracker_flush(trk_tracker_t *t, trk_position_t *pos, uint32_t cap, uint32_t *n);
trk_status_t trk_tracker_start_cells(const trk_site_t *site, const trk_tracker_cfg_t *cfg,
                                     const trk_meas_t *m, uint32_t *cells, uint32_t cap,
                                     uint32_t *n);
size_t trk_abi_sizeof(const char *type_name);

typedef struct trk_baseline_cfg {{ uint32_t n_strongest; float missing_rss_dbm; }} trk_baseline_cfg_t;
typedef struct trk_fix {{
    double cost; uint32_t cell; float x; float y; uint16_t room; uint8_t floor; uint8_t reserved;
    uint32_t n_pairs; uint32_t n_unknown_aps;
}} trk_fix_t;
void trk_baseline_cfg_default(trk_baseline_cfg_t *cfg);
trk_status_t trk_baseline_basic(const trk_site_t *site, const trk_baseline_cfg_t *cfg,
                                const trk_meas_t *m, trk_fix_t *out);
trk_status_t trk_baseline_wls(const trk_site_t *site, const trk_baseline_cfg_t *cfg,
                              const trk_meas_t *m, trk_fix_t *out);
"""

# Loaded only if the library has the site file (trk/sitefile.h); the store is opaque here.
CDEF_SITEFILE = """
trk_status_t trk_sitefile_load(const void *buf, size_t len, void *store);
"""

# Structs whose full layout is declared above and must match the library exactly.
_EXACT = ("trk_cell_t", "trk_ap_t", "trk_room_t", "trk_meas_ap_t", "trk_meas_tag_t", "trk_meas_t",
          "trk_position_t", "trk_tracker_cfg_t", "trk_update_out_t", "trk_baseline_cfg_t",
          "trk_fix_t")

_ffi: Optional[cffi.FFI] = None
_lib = None


class AbiMismatch(RuntimeError):
    """libtrack.so was built with other struct layouts than these declarations."""


def lib_path() -> Path:
    """Where libtrack.so is looked for (see the module docstring)."""
    env = os.environ.get("TRK_LIB_DIR")
    if env:
        return Path(env) / "libtrack.so"
    return build.artefact("libtrack", "libtrack.so")


def load():
    """(ffi, lib), loading and checking libtrack.so on first use."""
    global _ffi, _lib
    if _lib is None:
        ffi = cffi.FFI()
        ffi.cdef(CDEF)
        ffi.cdef(CDEF_SITEFILE)
        path = build.need(lib_path(), "libtrack.so")
        lib = ffi.dlopen(str(path))
        for name in _EXACT:
            want = lib.trk_abi_sizeof(name.encode())
            have = ffi.sizeof(name)
            if want != have:
                raise AbiMismatch(f"{path}: sizeof({name}) is {want} in the library but {have} in "
                                  f"trktools/ffi.py (rebuild, or update the declarations)")
        site_size = lib.trk_abi_sizeof(b"trk_site_t")
        if site_size < ffi.sizeof("trk_site_t"):
            raise AbiMismatch(f"{path}: trk_site_t is {site_size} bytes, shorter than the contract")
        _ffi, _lib = ffi, lib
    return _ffi, _lib


def has(name: str) -> bool:
    """True if the loaded library exports function `name`."""
    _, lib = load()
    try:
        getattr(lib, name)
    except AttributeError:
        return False
    return True


def aligned(nbytes: int):
    """Zeroed memory of at least nbytes, 8-byte aligned (TRK_ALIGN), as a void *."""
    ffi, _ = load()
    words = ffi.new("uint64_t[]", max(1, (nbytes + 7) // 8))
    return words
