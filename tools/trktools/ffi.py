"""cffi declarations (ABI mode) of libtrack.so's tracker, baselines and site view.

The structs are declared here by hand, so the library is asked for its own sizes
(trk_abi_sizeof) at load time and a mismatch -- a library built with other maxima than
TRK_MAX_TAGS / TRK_MAX_MEAS_APS below -- is refused with a clear error instead of corrupting
memory. This is the ONE declaration of the site structs (trk_site_t with the fields the site
compiler appends, trk_plan_t, trk_site_store_t, ...): sitelib uses this same FFI instance, so
the two modules cannot drift apart and a sitelib.Site's trk_site_t * is directly a valid
libtrack.Site pointer. Sites built from arrays are allocated with the library's own size and
leave the appended fields zero.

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
MAX_MEAS_APS = 64     # TRK_MAX_MEAS_APS (trk/opt.h default)
NAME_MAX = 32         # TRK_NAME_MAX
BODY_TABLE_MAX_AZ = 72   # TRK_BODY_TABLE_MAX_AZ (trk/body_opt.h default)
BODY_TABLE_MAX_EL = 19   # TRK_BODY_TABLE_MAX_EL
RSS_NONE = -32768     # TRK_RSS_NONE
RSS_SCALE = 100       # TRK_RSS_SCALE
ROOM_NONE = 0xFFFF    # TRK_ROOM_NONE
KIND_RT, KIND_SMOOTHED = 0, 1

SITE_TYPES = f"""
typedef struct trk_pt {{ float x; float y; }} trk_pt_t;
typedef struct trk_poly {{ uint32_t first; uint32_t count; uint8_t floor; uint8_t pad[3]; }} trk_poly_t;
typedef struct trk_material {{ char name[{NAME_MAX}]; float loss_db; }} trk_material_t;
typedef struct trk_wall {{ trk_pt_t a, b; uint16_t material; uint8_t floor; uint8_t flags; }} trk_wall_t;
typedef struct trk_door {{ trk_pt_t a, b; uint16_t material; uint8_t floor; uint8_t flags; }} trk_door_t;
typedef struct trk_plan_room {{ char name[{NAME_MAX}]; trk_poly_t poly; }} trk_plan_room_t;
typedef struct trk_floor {{
    char name[{NAME_MAX}]; float z_m; trk_poly_t outline; float x0, y0; uint32_t nx, ny; uint32_t map_first;
}} trk_floor_t;
typedef struct trk_ap {{ uint32_t id; float x, y, z; float offset_db; uint8_t floor; }} trk_ap_t;
typedef struct trk_apset {{ char name[{NAME_MAX}]; uint32_t first; uint32_t count; }} trk_apset_t;
typedef struct trk_radio_params {{
    uint32_t model; float freq_mhz; float tx_dbm; float pl0_db; float d0_m; float gamma;
    float n1, n2; float d_br_m; float tgn_bp_m; float interaction_db_per_90; float floor_loss_db;
    float rx_height_m; float d_min_m; float none_below_dbm; float survey_idw_power;
    float survey_idw_radius_m;
}} trk_radio_params_t;
typedef struct trk_grid_params {{ float cell_m; float vmax_mps; float dt_s; }} trk_grid_params_t;
typedef struct trk_occmap {{
    uint32_t width, height; float resolution_m; float x0, y0; uint8_t floor; uint8_t pad[3];
    const uint8_t *walkable;
}} trk_occmap_t;
typedef struct trk_survey {{
    uint32_t n_points; const trk_pt_t *pts; const uint8_t *floors; const float *rss;
}} trk_survey_t;
typedef struct trk_connector {{
    char name[{NAME_MAX}]; trk_pt_t a, b; float travel_s; uint32_t cell_a, cell_b; uint32_t first_cell;
    uint32_t n_cells; uint8_t floor_a, floor_b; uint8_t kind; uint8_t pad;
}} trk_connector_t;
typedef struct trk_plan {{
    const trk_floor_t *floors; uint32_t n_floors;
    const trk_pt_t *verts; uint32_t n_verts;
    const trk_material_t *materials; uint32_t n_materials;
    const trk_wall_t *walls; uint32_t n_walls;
    const trk_door_t *doors; uint32_t n_doors;
    const trk_plan_room_t *rooms; uint32_t n_rooms;
    const trk_poly_t *obstacles; uint32_t n_obstacles;
    const trk_ap_t *aps; uint32_t n_aps;
    const trk_apset_t *apsets; uint32_t n_apsets;
    const uint16_t *apset_members; uint32_t n_apset_members;
    const trk_occmap_t *occ;
    const trk_survey_t *survey;
    trk_grid_params_t grid;
    trk_radio_params_t radio;
    const trk_connector_t *connectors; uint32_t n_connectors;
    const float *slab_loss_db;
}} trk_plan_t;
typedef struct trk_ap_fit {{ float pl0_db; float gamma; float rmse_db; uint32_t n_used; }} trk_ap_fit_t;
typedef struct trk_dp_label {{ float len_m; float add_db; float dir_x; float dir_y; }} trk_dp_label_t;
typedef struct trk_radio_aux {{
    const trk_ap_fit_t *fit; const trk_survey_t *survey; const float *resid;
    uint32_t n_dp_nodes; const trk_dp_label_t *dp_labels;
}} trk_radio_aux_t;
typedef struct trk_cell {{ float x; float y; uint16_t room; uint8_t floor; uint8_t flags; }} trk_cell_t;
typedef struct trk_room {{ char name[{NAME_MAX}]; uint8_t floor; }} trk_room_t;
typedef struct trk_site {{
    uint32_t n_cells; uint16_t n_aps; uint16_t n_rooms; uint8_t n_floors;
    float cell_size_m; float step_m; float dt_s;
    const trk_cell_t *cells; const trk_ap_t *aps; const trk_room_t *rooms; const int16_t *rss;
    const uint32_t *reach_off; const uint32_t *reach_idx;
    uint32_t n_reach; const trk_floor_t *floors; const uint32_t *grid_map; uint32_t grid_map_len;
    const trk_plan_t *plan; const trk_radio_aux_t *aux;
}} trk_site_t;
typedef struct trk_site_store {{
    trk_site_t site; trk_plan_t plan; trk_radio_aux_t aux; trk_survey_t survey;
}} trk_site_store_t;
typedef struct trk_compile_stats {{
    uint32_t n_cells; uint32_t n_reach; size_t ws_used; size_t table_bytes; uint32_t bad_connector;
}} trk_compile_stats_t;
"""

CDEF = f"""
typedef int trk_status_t;
const char *trk_status_str(trk_status_t st);

{SITE_TYPES}
typedef struct trk_meas_ap {{ uint32_t ap_id; float rss_dbm; }} trk_meas_ap_t;
typedef struct trk_meas_tag {{ uint64_t tag_id; uint32_t n_aps; trk_meas_ap_t ap[{MAX_MEAS_APS}]; }} trk_meas_tag_t;
typedef struct trk_meas {{ uint32_t entity; uint32_t n_tags; double t; trk_meas_tag_t tags[{MAX_TAGS}]; }} trk_meas_t;

typedef struct trk_position {{
    double t; double cost; uint32_t entity; uint32_t cell; float x; float y; float heading;
    uint16_t room; uint8_t kind; uint8_t floor;
}} trk_position_t;
typedef float (*trk_comp_fn)(void *user, const trk_site_t *site, uint32_t cell,
                             uint32_t prev_cell, uint32_t tag, uint32_t ap);
typedef struct trk_comp_pair {{ float m_c; uint16_t ap; uint16_t tag; }} trk_comp_pair_t;
typedef void (*trk_comp_cell_fn)(void *user, const trk_site_t *site, uint32_t cell,
                                 uint32_t prev_cell, trk_comp_pair_t *pairs, uint32_t n);
typedef struct trk_tracker_cfg {{
    uint32_t entity; uint32_t max_paths; uint32_t lag; uint32_t n_strongest; uint32_t n_nearest; uint32_t start_levels;
    float start_spacing_m; float restart_gap_s; float gate_mse_db2; float missing_rss_dbm;
    float rss_sigma_db; uint32_t rss_sigma_auto; float rss_clip_sigma; float motion_sigma_m; float motion_persistence; float rss_min_dbm; float rss_max_dbm; float rss_span_db; float rss_floor_dbm;
    uint32_t rss_norm; uint32_t soft_rt; uint32_t soft_smoothed;
    trk_comp_fn comp_fn; void *comp_user; trk_comp_cell_fn comp_cell_fn;
}} trk_tracker_cfg_t;
typedef struct trk_update_out {{
    trk_position_t rt; trk_position_t best; trk_position_t *smoothed; uint32_t smoothed_cap;
    uint32_t n_smoothed; uint32_t n_pairs; uint32_t n_unknown_aps; uint32_t n_implausible;
    uint32_t n_clipped; uint32_t steps; uint32_t n_paths;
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

# The site side (trk/{plan,radio,compile,sitefile,site}.h): used by sitelib; functions a
# build lacks fail only when called (ABI mode resolves symbols lazily), see has().
CDEF_SITE = """trk_radio_params_t trk_radio_defaults(void);
trk_grid_params_t trk_grid_defaults(void);
const trk_material_t *trk_material_defaults(uint32_t *n);
trk_status_t trk_radio_model_parse(const char *name, uint32_t *model);
const char *trk_radio_model_name(uint32_t model);
trk_status_t trk_plan_check(const trk_plan_t *plan, const char **what);
trk_status_t trk_site_compile_size(const trk_plan_t *plan, size_t *bytes);
trk_status_t trk_site_compile(const trk_plan_t *plan, void *ws, size_t ws_len,
                              trk_site_store_t *store, trk_compile_stats_t *stats);
trk_status_t trk_sitefile_size(const trk_site_t *site, size_t *bytes);
trk_status_t trk_sitefile_write(const trk_site_t *site, void *buf, size_t len, size_t *written);
trk_status_t trk_sitefile_load(const void *buf, size_t len, trk_site_store_t *store);
uint32_t trk_site_cell_at(const trk_site_t *site, uint32_t floor, float x, float y);
trk_status_t trk_site_model_rss(const trk_site_t *site, uint32_t ap, float x, float y,
                                float z, uint32_t floor, float *rss_dbm);
trk_status_t trk_site_apset_mask(const trk_site_t *site, const char *name, uint32_t *mask,
                                 uint32_t mask_words, uint32_t *n_members);
trk_status_t trk_body_mount_parse(const char *name, int *mount);
trk_status_t trk_body_mount_defaults(uint32_t mount, float *normal_deg, float *height_m,
                                     float *a_max_db);
double trk_body_param_gain(double a_max_db, double k, double m, double az_rad, double el_rad);
trk_status_t trk_body_param_gains(double a_max_db, double k, double m, const double *az_rad,
                                  const double *el_rad, size_t n, double *out_db);
float trk_plan_segment_loss(const trk_plan_t *plan, uint32_t floor, const trk_pt_t *a,
                            const trk_pt_t *b);
"""
CDEF_SITEFILE = CDEF_SITE   # the old name

# trk/body.h (several tags per person, body-shadowing compensation). trk_body_mount_parse and
# trk_body_mount_defaults are declared in CDEF_SITE already.
CDEF_BODY = f"""
typedef struct trk_body_table {{
    uint16_t n_az; uint16_t n_el; float el_deg[{BODY_TABLE_MAX_EL}];
    float gain_db[{BODY_TABLE_MAX_EL * BODY_TABLE_MAX_AZ}];
}} trk_body_table_t;
typedef struct trk_body_tag {{
    uint64_t tag_id; uint8_t mount; float normal_deg; float height_m; float offset_db;
    const trk_body_table_t *table;
}} trk_body_tag_t;
typedef struct trk_body {{
    uint32_t model; float comp_db; uint32_t heading_src; uint32_t never_after; uint32_t n_tags;
    trk_body_tag_t tags[{MAX_TAGS}];
    float heading; uint32_t n_updates; uint32_t n_unknown_tags;
    uint32_t reports[{MAX_TAGS}]; uint32_t last_seen[{MAX_TAGS}]; int16_t slot_tag[{MAX_TAGS}];
    float n_cos[{MAX_TAGS}]; float n_sin[{MAX_TAGS}];
    const void *geom; const void *fine;
    int16_t fine_table[{MAX_TAGS}]; uint8_t fine_h[{MAX_TAGS}]; uint16_t fine_normal[{MAX_TAGS}];
}} trk_body_t;
void trk_body_init(trk_body_t *b);
const char *trk_body_mount_name(uint32_t mount);
trk_status_t trk_body_add_tag(trk_body_t *b, uint64_t tag_id, uint32_t mount, uint32_t *index);
trk_status_t trk_body_check(const trk_body_t *b);
int trk_body_active(const trk_body_t *b);
trk_status_t trk_body_install(trk_body_t *b, trk_tracker_cfg_t *cfg);
trk_status_t trk_body_prepare(trk_body_t *b, const trk_meas_t *m);
void trk_body_observe(trk_body_t *b, const trk_update_out_t *out);
trk_status_t trk_body_set_heading(trk_body_t *b, float heading_rad);
uint32_t trk_body_tag_flags(const trk_body_t *b, uint32_t index);
float trk_body_ou(float az_rad, float comp_db);
float trk_body_orientation_error_deg(float est_deg, float exact_deg);
trk_status_t trk_body_table_check(const trk_body_table_t *t);
float trk_body_table_eval(const trk_body_table_t *t, float az_rad, float el_rad);
trk_status_t trk_body_table_parametric(trk_body_table_t *t, float a_max_db, float k, float m,
                                       uint32_t n_az, uint32_t n_el);
trk_status_t trk_body_table_normalize(trk_body_table_t *t, float range_db);
"""
# Checked only when the library knows the name (trk_abi_sizeof returns 0 for builds that
# predate the body entries): the body structs are needed only by libtrack.Body.
_EXACT_IF_KNOWN = ("trk_body_t", "trk_body_table_t")

# Structs whose full layout is declared above and must match the library exactly.
_EXACT = ("trk_cell_t", "trk_ap_t", "trk_room_t", "trk_meas_ap_t", "trk_meas_tag_t", "trk_meas_t",
          "trk_position_t", "trk_tracker_cfg_t", "trk_update_out_t", "trk_baseline_cfg_t",
          "trk_fix_t", "trk_site_t", "trk_site_store_t", "trk_plan_t", "trk_connector_t",
          "trk_compile_stats_t")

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
        ffi.cdef(CDEF_SITE)
        ffi.cdef(CDEF_BODY)
        path = build.need(lib_path(), "libtrack.so")
        lib = ffi.dlopen(str(path))
        for name in _EXACT + _EXACT_IF_KNOWN:
            want = lib.trk_abi_sizeof(name.encode())
            have = ffi.sizeof(name)
            if want != have and not (want == 0 and name in _EXACT_IF_KNOWN):
                raise AbiMismatch(f"{path}: sizeof({name}) is {want} in the library but {have} in "
                                  f"trktools/ffi.py (rebuild, or update the declarations)")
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
