"""cffi bindings (ABI mode) of the site side of libtrack.so, for the simulator and the plots.

A Site wraps a loaded compiled site file (trk_sitefile_load()) or a site compiled in memory
(trk_site_compile(), used by the tests to build tiny sites).  Everything radio comes from C:
trk_site_model_rss() gives the model RSS at any point, the radio map is the compiled table,
trk_site_cell_at() maps points to cells and rooms.  The struct declarations mirror
libtrack/include/trk/{geom,plan,site,radio,compile}.h; sizes are checked against the
library's trk_abi_sizeof() (trktools.ffi holds the one declaration of the structs).
"""
from __future__ import annotations

from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import ffi as _f

NAME_MAX = 32            # TRK_NAME_MAX (trk/opt.h default)
ROOM_NONE = 0xFFFF
RSS_NONE = -32768
RSS_SCALE = 100
CELL_NONE = 0xFFFFFFFF
CELL_TRANSIT = 0x01      # TRK_CELL_TRANSIT (trk/site.h)

# The declarations live in trktools.ffi (one cdef for the tracker and the site side, so the
# struct layouts cannot drift between the two bindings); kept under this name for readers.
CDEF = _f.SITE_TYPES + _f.CDEF_SITE

_ffi = None
_lib = None


class SiteError(RuntimeError):
    """A libtrack site call failed; status is the trk_status_t value."""

    def __init__(self, what: str, status: int, detail: str = ""):
        ffi, lib = load()
        msg = f"{what}: {ffi.string(lib.trk_status_str(status)).decode()}"
        super().__init__(msg + (f" ({detail})" if detail else ""))
        self.status = status


def load():
    """(ffi, lib) of libtrack.so: the same instance as trktools.ffi.load(), which checks the
    declared struct sizes against the library's trk_abi_sizeof()."""
    global _ffi, _lib
    if _lib is None:
        _ffi, _lib = _f.load()
    return _ffi, _lib


def _aligned(ffi, n: int):
    """n bytes of zeroed, 8-byte aligned memory (what the compiler and the loader ask for)."""
    return ffi.new("uint64_t[]", max(1, (n + 7) // 8))


def _name(ffi, arr) -> str:
    return ffi.string(arr).decode("utf-8", "replace")


def mount_defaults(name: str) -> Tuple[float, float, float]:
    """(normal angle [deg], height above the floor [m], parametric A_max [dB]) of a body mount
    ("chest", "back", "right_wrist", "left_wrist", "hand", "custom"), as libtrack defines them
    (trk_body_mount_parse() / trk_body_mount_defaults())."""
    ffi, lib = load()
    m = ffi.new("int *")
    st = lib.trk_body_mount_parse(name.encode(), m)
    if st != 0:
        raise KeyError(f"unknown mount '{name}'")
    out = ffi.new("float[3]")
    st = lib.trk_body_mount_defaults(m[0], out, out + 1, out + 2)
    if st != 0:
        raise SiteError("trk_body_mount_defaults", st)
    return float(out[0]), float(out[1]), float(out[2])



def body_param_gains(a_max_db: float, k: float, m: float, az_rad, el_rad) -> np.ndarray:
    """The parametric body-shadow gain [dB] (<= 0) at each (azimuth from the tag's normal,
    elevation) [rad]: libtrack's trk_body_param_gains(), the formula its default direction
    tables are sampled from (docs/body.md)."""
    ffi, lib = load()
    az = np.ascontiguousarray(az_rad, dtype=np.float64)
    el = np.ascontiguousarray(np.broadcast_to(el_rad, az.shape), dtype=np.float64)
    out = np.empty(az.shape, dtype=np.float64)
    st = lib.trk_body_param_gains(a_max_db, k, m, ffi.cast("const double *", ffi.from_buffer(az)),
                                  ffi.cast("const double *", ffi.from_buffer(el)), az.size,
                                  ffi.cast("double *", ffi.from_buffer(out)))
    if st != 0:
        raise SiteError("trk_body_param_gains", st)
    return out

class Site:
    """A loaded site. Keep the object alive as long as anything uses its tables."""

    def __init__(self, store, keep: list, path: str = ""):
        self._store = store
        self._keep = keep     # memory the store points into
        self.path = path
        ffi, lib = load()
        s = store.site
        self.c = ffi.addressof(store, "site")
        self.n_cells, self.n_aps, self.n_rooms = int(s.n_cells), int(s.n_aps), int(s.n_rooms)
        self.n_floors = int(s.n_floors)
        self.cell_size_m, self.step_m, self.dt_s = float(s.cell_size_m), float(s.step_m), float(s.dt_s)
        cells = ffi.unpack(s.cells, self.n_cells)
        self.cell_x = np.array([c.x for c in cells], dtype=float)
        self.cell_y = np.array([c.y for c in cells], dtype=float)
        self.cell_room = np.array([c.room for c in cells], dtype=np.int64)
        self.cell_floor = np.array([c.floor for c in cells], dtype=np.int64)
        # Steps inside a stair or lift (TRK_CELL_TRANSIT): not squares of a floor's grid.
        self.cell_transit = np.array([bool(c.flags & CELL_TRANSIT) for c in cells], dtype=bool)
        self.aps = [dict(id=int(a.id), x=float(a.x), y=float(a.y), z=float(a.z),
                         offset_db=float(a.offset_db), floor=int(a.floor))
                    for a in ffi.unpack(s.aps, self.n_aps)]
        self.rooms = [_name(ffi, r.name) for r in ffi.unpack(s.rooms, self.n_rooms)]
        self.room_floor = [int(r.floor) for r in ffi.unpack(s.rooms, self.n_rooms)]
        self.floors = [dict(name=_name(ffi, f.name), z=float(f.z_m), x0=float(f.x0), y0=float(f.y0),
                            nx=int(f.nx), ny=int(f.ny)) for f in ffi.unpack(s.floors, self.n_floors)]
        p = s.plan
        self.rx_height_m = float(p.radio.rx_height_m)
        # The library's own name (trk_radio_model_name(): "unknown" for a value it lacks).
        self.model = ffi.string(lib.trk_radio_model_name(p.radio.model)).decode()
        mats = [(_name(ffi, m.name), float(m.loss_db)) for m in ffi.unpack(p.materials, p.n_materials)]
        verts = [(v.x, v.y) for v in ffi.unpack(p.verts, p.n_verts)]

        def seg(w):
            name, loss = mats[w.material] if w.material < len(mats) else ("?", 0.0)
            return dict(a=(w.a.x, w.a.y), b=(w.b.x, w.b.y), floor=int(w.floor), material=name,
                        loss_db=loss)
        self.walls = [seg(w) for w in ffi.unpack(p.walls, p.n_walls)]
        self.doors = [seg(d) for d in ffi.unpack(p.doors, p.n_doors)]

        def poly(q):
            return dict(floor=int(q.floor), pts=verts[q.first:q.first + q.count])
        self.room_polys = [dict(name=_name(ffi, r.name), **poly(r.poly))
                           for r in ffi.unpack(p.rooms, p.n_rooms)]
        self.obstacles = [poly(o) for o in ffi.unpack(p.obstacles, p.n_obstacles)]
        self.ap_index = {a["id"]: i for i, a in enumerate(self.aps)}
        kinds = ("stairs", "lift")
        self.connectors = [dict(name=_name(ffi, c.name), kind=kinds[c.kind] if c.kind < 2 else str(c.kind),
                                a=(float(c.a.x), float(c.a.y)), b=(float(c.b.x), float(c.b.y)),
                                floor_a=int(c.floor_a), floor_b=int(c.floor_b), travel_s=float(c.travel_s),
                                cell_a=int(c.cell_a), cell_b=int(c.cell_b), first_cell=int(c.first_cell),
                                n_cells=int(c.n_cells))
                           for c in (ffi.unpack(p.connectors, p.n_connectors) if p.n_connectors else [])]

    # -- construction ----------------------------------------------------------------------
    @classmethod
    def load(cls, path) -> "Site":
        """Loads a compiled site file (track-site compile)."""
        ffi, lib = load()
        data = Path(path).read_bytes()
        buf = _aligned(ffi, len(data))
        ffi.memmove(buf, data, len(data))
        store = ffi.new("trk_site_store_t *")
        st = lib.trk_sitefile_load(buf, len(data), store)
        if st != 0:
            raise SiteError(f"{path}: trk_sitefile_load", st)
        return cls(store[0], [buf, store], str(path))

    @classmethod
    def from_plan(cls, floors: Sequence[dict], rooms: Sequence[dict], aps: Sequence[dict],
                  walls: Sequence[dict] = (), doors: Sequence[dict] = (),
                  obstacles: Sequence[dict] = (), model: str = "multi_wall",
                  radio: Optional[Dict[str, float]] = None,
                  grid: Optional[Dict[str, float]] = None) -> "Site":
        """Compiles a plan given in Python (tests build tiny sites this way; real sites come
        from site JSON through track-site).  Materials are libtrack's built-in table, named.

        floors: [{name, z}]; rooms: [{name, floor, pts: [(x, y), ...]}];
        aps: [{id, x, y, z, floor, offset_db}]; walls/doors: [{a, b, material, floor}];
        radio/grid: fields of trk_radio_params_t / trk_grid_params_t to override."""
        ffi, lib = load()
        keep: list = []
        plan = ffi.new("trk_plan_t *")
        keep.append(plan)

        def arr(ctype, n):
            a = ffi.new(f"{ctype}[]", max(1, n))
            keep.append(a)
            return a
        nmat = ffi.new("uint32_t *")
        mats = lib.trk_material_defaults(nmat)
        mat_index = {_name(ffi, mats[i].name): i for i in range(nmat[0])}
        plan.materials, plan.n_materials = mats, nmat[0]
        verts: List[Tuple[float, float]] = []

        def set_poly(q, pts, floor):
            q.first, q.count, q.floor = len(verts), len(pts), floor
            verts.extend(pts)
        fl = arr("trk_floor_t", len(floors))
        for i, f in enumerate(floors):
            fl[i].name = f["name"].encode()
            fl[i].z_m = f.get("z", 0.0)
        plan.floors, plan.n_floors = fl, len(floors)
        rm = arr("trk_plan_room_t", len(rooms))
        for i, r in enumerate(rooms):
            rm[i].name = r["name"].encode()
            set_poly(rm[i].poly, r["pts"], r.get("floor", 0))
        plan.rooms, plan.n_rooms = rm, len(rooms)
        ob = arr("trk_poly_t", len(obstacles))
        for i, o in enumerate(obstacles):
            set_poly(ob[i], o["pts"], o.get("floor", 0))
        plan.obstacles, plan.n_obstacles = ob, len(obstacles)

        def segs(ctype, items):
            a = arr(ctype, len(items))
            for i, w in enumerate(items):
                a[i].a.x, a[i].a.y = w["a"]
                a[i].b.x, a[i].b.y = w["b"]
                if w["material"] not in mat_index:
                    raise KeyError(f"unknown material '{w['material']}' "
                                   f"(built-in: {', '.join(mat_index)})")
                a[i].material = mat_index[w["material"]]
                a[i].floor = w.get("floor", 0)
            return a
        plan.walls, plan.n_walls = segs("trk_wall_t", walls), len(walls)
        plan.doors, plan.n_doors = segs("trk_door_t", doors), len(doors)
        ap = arr("trk_ap_t", len(aps))
        for i, a in enumerate(aps):
            ap[i].id, ap[i].x, ap[i].y = a["id"], a["x"], a["y"]
            ap[i].z, ap[i].floor = a.get("z", 2.5), a.get("floor", 0)
            ap[i].offset_db = a.get("offset_db", 0.0)
        plan.aps, plan.n_aps = ap, len(aps)
        vt = arr("trk_pt_t", len(verts))
        for i, (x, y) in enumerate(verts):
            vt[i].x, vt[i].y = x, y
        plan.verts, plan.n_verts = vt, len(verts)
        plan.grid = lib.trk_grid_defaults()
        plan.radio = lib.trk_radio_defaults()
        m = ffi.new("uint32_t *")
        st = lib.trk_radio_model_parse(model.encode(), m)
        if st != 0:
            raise SiteError(f"radio model '{model}'", st)
        plan.radio.model = m[0]
        for k, v in (radio or {}).items():
            setattr(plan.radio, k, v)
        for k, v in (grid or {}).items():
            setattr(plan.grid, k, v)
        what = ffi.new("const char **")
        st = lib.trk_plan_check(plan, what)
        if st != 0:
            raise SiteError("trk_plan_check", st,
                            ffi.string(what[0]).decode() if what[0] != ffi.NULL else "")
        size = ffi.new("size_t *")
        st = lib.trk_site_compile_size(plan, size)
        if st != 0:
            raise SiteError("trk_site_compile_size", st)
        ws = _aligned(ffi, size[0])
        keep.append(ws)
        store = ffi.new("trk_site_store_t *")
        keep.append(store)
        st = lib.trk_site_compile(plan, ws, size[0], store, ffi.NULL)
        if st != 0:
            raise SiteError("trk_site_compile", st)
        return cls(store[0], keep)

    def write(self, path) -> None:
        """Writes the compiled site file (trk_sitefile_write())."""
        ffi, lib = load()
        size = ffi.new("size_t *")
        st = lib.trk_sitefile_size(self.c, size)
        if st != 0:
            raise SiteError("trk_sitefile_size", st)
        buf = ffi.new("uint8_t[]", size[0])
        st = lib.trk_sitefile_write(self.c, buf, size[0], ffi.NULL)
        if st != 0:
            raise SiteError("trk_sitefile_write", st)
        Path(path).write_bytes(bytes(ffi.buffer(buf, size[0])))

    # -- queries ---------------------------------------------------------------------------
    def model_rss(self, ap: int, x: float, y: float, z: float, floor: int) -> float:
        """Model RSS [dBm] of AP index ap at (x, y), height z above floor (trk_site_model_rss())."""
        ffi, lib = load()
        out = ffi.new("float *")
        st = lib.trk_site_model_rss(self.c, ap, x, y, z, floor, out)
        if st != 0:
            raise SiteError("trk_site_model_rss", st)
        return float(out[0])

    def cell_at(self, floor: int, x: float, y: float) -> Optional[int]:
        """Cell index containing (x, y) on floor, or None off the walkable grid."""
        _, lib = load()
        c = lib.trk_site_cell_at(self.c, floor, x, y)
        return None if c == CELL_NONE else int(c)

    def room_at(self, floor: int, x: float, y: float) -> str:
        """Name of the room of the cell at (x, y), "" when none."""
        c = self.cell_at(floor, x, y)
        if c is None or self.cell_room[c] == ROOM_NONE:
            return ""
        return self.rooms[int(self.cell_room[c])]

    def reach(self, cell: int) -> np.ndarray:
        """Cells reachable from cell within one update (the site's CSR table)."""
        ffi, _ = load()
        s = self.c
        lo, hi = s.reach_off[cell], s.reach_off[cell + 1]
        return np.frombuffer(ffi.buffer(s.reach_idx + lo, 4 * (hi - lo)), dtype=np.uint32).copy()

    def rss_map(self) -> np.ndarray:
        """The compiled radio map [n_cells, n_aps] in dBm, NaN where TRK_RSS_NONE."""
        ffi, _ = load()
        raw = np.frombuffer(ffi.buffer(self.c.rss, 2 * self.n_cells * self.n_aps),
                            dtype=np.int16).reshape(self.n_cells, self.n_aps)
        out = raw.astype(float) / RSS_SCALE
        out[raw == RSS_NONE] = np.nan
        return out

    def apset(self, name: str) -> List[int]:
        """AP indices of the named AP set (trk_site_apset_mask(); "all" always exists)."""
        ffi, lib = load()
        words = max(1, (self.n_aps + 31) // 32)
        mask = ffi.new("uint32_t[]", words)
        st = lib.trk_site_apset_mask(self.c, name.encode(), mask, words, ffi.NULL)
        if st != 0:
            raise SiteError(f"AP set '{name}'", st)
        return [a for a in range(self.n_aps) if mask[a // 32] >> (a % 32) & 1]

    def segment_loss(self, floor: int, a: Tuple[float, float], b: Tuple[float, float]) -> float:
        """Wall and door loss [dB] crossed by the straight segment a -> b."""
        ffi, lib = load()
        pa, pb = ffi.new("trk_pt_t *", a), ffi.new("trk_pt_t *", b)
        return float(lib.trk_plan_segment_loss(self.c.plan, floor, pa, pb))
