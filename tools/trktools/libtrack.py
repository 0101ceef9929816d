"""Pythonic wrapper of libtrack's tracker and baselines (the C code does all the work).

    site = Site.from_arrays(cells_xy, rss_dbm, reach_off, reach_idx, ap_ids, step_m=2, dt_s=1)
    site = Site.load("office.trksite")               # a compiled site file (trk/sitefile.h)
    trk = Tracker(site, max_paths=100, lag=9)
    res = trk.update({1001: -61.0, 1002: -70.5}, dt=1.0, t=12.0)
    res.rt, res.smoothed                             # Position dataclasses
    tail = trk.flush()
    fix = basic(site, {1001: -61.0}); fix = wls(site, meas)
    body = Body(tags=[(0x100, "chest"), (0x101, "back")], model="table")
    trk = Tracker(site, body=body)                   # trk/body.h compensation, as trackd

A measurement is a mapping {ap_id: rss_dbm} for one tag, or a sequence of such mappings
(one per tag of the entity). Position fields are trackd's (docs/output-format.md): entity, t, x, y, room,
heading, kind ("rt" | "smoothed"), plus cell, cost and floor.
"""
from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Dict, List, Mapping, Optional, Sequence, Union

import numpy as np

from . import ffi as _f

Measurement = Union[Mapping[int, float], Sequence[Mapping[int, float]]]


class TrkError(RuntimeError):
    """A libtrack call failed; `status` is the trk_status_t value."""

    def __init__(self, call: str, status: int):
        _, lib = _f.load()
        msg = _f.load()[0].string(lib.trk_status_str(status)).decode()
        super().__init__(f"{call}: {msg} ({status})")
        self.status = status


def _check(call: str, status: int) -> None:
    if status != 0:
        raise TrkError(call, status)


@dataclasses.dataclass(frozen=True)
class Position:
    entity: int
    t: float
    x: float
    y: float
    room: Optional[int]
    heading: Optional[float]
    kind: str
    cell: int
    cost: float
    floor: int


@dataclasses.dataclass(frozen=True)
class Update:
    rt: Optional[Position]
    smoothed: List[Position]
    n_pairs: int
    n_unknown_aps: int
    steps: int
    n_paths: int
    restarted: bool
    best: Optional[Position] = None  # end of the single cheapest path
    n_implausible: int = 0
    n_clipped: int = 0


@dataclasses.dataclass(frozen=True)
class Fix:
    cell: int
    x: float
    y: float
    room: Optional[int]
    floor: int
    cost: float
    n_pairs: int
    n_unknown_aps: int


def _position(p) -> Position:
    return Position(entity=int(p.entity), t=float(p.t), x=float(p.x), y=float(p.y),
                    room=None if p.room == _f.ROOM_NONE else int(p.room),
                    heading=None if math.isnan(p.heading) else float(p.heading),
                    kind="rt" if p.kind == _f.KIND_RT else "smoothed",
                    cell=int(p.cell), cost=float(p.cost), floor=int(p.floor))


def _meas(meas: Measurement, t: float, entity: int = 0, tag_ids: Sequence[int] = ()):
    """A trk_meas_t from a mapping (one tag) or a sequence of mappings (several tags).
    Slot b gets wire id tag_ids[b] when given, else b."""
    ffi, _ = _f.load()
    tags = [meas] if isinstance(meas, Mapping) else list(meas)
    if len(tags) > _f.MAX_TAGS:
        raise ValueError(f"{len(tags)} tags; at most {_f.MAX_TAGS}")
    m = ffi.new("trk_meas_t *")
    m.entity = entity
    m.t = t
    m.n_tags = len(tags)
    for b, tag in enumerate(tags):
        if len(tag) > _f.MAX_MEAS_APS:
            raise ValueError(f"tag {b}: {len(tag)} APs; at most {_f.MAX_MEAS_APS}")
        m.tags[b].tag_id = int(tag_ids[b]) if b < len(tag_ids) else b
        m.tags[b].n_aps = len(tag)
        for i, (ap, rss) in enumerate(tag.items()):
            m.tags[b].ap[i].ap_id = int(ap)
            m.tags[b].ap[i].rss_dbm = float(rss)
    return m


class Site:
    """A trk_site_t and the memory behind it (kept alive as long as this object)."""

    def __init__(self, ptr, keep: list):
        self._ptr = ptr
        self._keep = keep
        self._scratch = None

    # -- construction -------------------------------------------------------------------
    @classmethod
    def from_arrays(cls, cells_xy, rss_dbm, reach_off, reach_idx, ap_ids, *, step_m: float,
                    dt_s: float, cell_size_m: float = 1.0, rooms=None, room_names=None,
                    ap_xyz=None, ap_offset_db=None, floors=None) -> "Site":
        """A site from numpy arrays: cells_xy (n, 2) [m]; rss_dbm (n, n_aps) [dBm] with NaN
        where an AP is not expected to hear; CSR reach_off (n + 1) / reach_idx; ap_ids (n_aps)
        wire ids; rooms (n) room index per cell (-1: none)."""
        ffi, lib = _f.load()
        cells_xy = np.asarray(cells_xy, dtype=np.float32)
        rss = np.asarray(rss_dbm, dtype=np.float64)
        n, n_aps = rss.shape
        if cells_xy.shape != (n, 2):
            raise ValueError("cells_xy must be (n_cells, 2) and match rss_dbm")
        reach_off = np.ascontiguousarray(reach_off, dtype=np.uint32)
        reach_idx = np.ascontiguousarray(reach_idx, dtype=np.uint32)
        if reach_off.shape != (n + 1,) or reach_off[-1] != reach_idx.size:
            raise ValueError("reach_off must have n_cells + 1 entries ending at len(reach_idx)")
        if reach_idx.size and int(reach_idx.max()) >= n:
            raise ValueError("reach_idx holds a cell index >= n_cells")
        room = np.full(n, -1) if rooms is None else np.asarray(rooms)
        n_rooms = int(room.max()) + 1 if room.size and room.max() >= 0 else 0
        names = list(room_names) if room_names is not None else [f"room{i}" for i in range(n_rooms)]
        n_rooms = max(n_rooms, len(names))

        # trk_cell_t as a numpy record array (layout checked against the library at load)
        cell_dt = np.dtype([("x", "<f4"), ("y", "<f4"), ("room", "<u2"), ("floor", "u1"),
                            ("flags", "u1")])
        assert cell_dt.itemsize == ffi.sizeof("trk_cell_t")
        cells = np.zeros(n, dtype=cell_dt)
        cells["x"] = cells_xy[:, 0]
        cells["y"] = cells_xy[:, 1]
        cells["room"] = np.where(room < 0, _f.ROOM_NONE, room)
        cells["floor"] = 0 if floors is None else np.asarray(floors)
        c_cells = ffi.cast("trk_cell_t *", ffi.from_buffer(cells))
        c_aps = ffi.new("trk_ap_t[]", max(1, n_aps))
        for a in range(n_aps):
            c_aps[a].id = int(ap_ids[a])
            if ap_xyz is not None:
                c_aps[a].x, c_aps[a].y, c_aps[a].z = (float(v) for v in ap_xyz[a])
            c_aps[a].offset_db = 0.0 if ap_offset_db is None else float(ap_offset_db[a])
        c_rooms = ffi.new("trk_room_t[]", max(1, n_rooms))
        for r, name in enumerate(names):
            c_rooms[r].name = name.encode()[: _f.NAME_MAX - 1]
        centi = np.where(np.isnan(rss), _f.RSS_NONE, np.round(rss * _f.RSS_SCALE))
        centi = np.ascontiguousarray(np.clip(centi, -32768, 32767), dtype=np.int16)

        raw = _f.aligned(lib.trk_abi_sizeof(b"trk_site_t"))
        s = ffi.cast("trk_site_t *", raw)
        s.n_cells = n
        s.n_aps = n_aps
        s.n_rooms = n_rooms
        s.n_floors = 1 if floors is None else int(np.max(floors)) + 1
        s.cell_size_m = cell_size_m
        s.step_m = step_m
        s.dt_s = dt_s
        s.cells = c_cells
        s.aps = c_aps
        s.rooms = c_rooms
        s.rss = ffi.cast("int16_t *", ffi.from_buffer(centi))
        s.reach_off = ffi.cast("uint32_t *", ffi.from_buffer(reach_off))
        s.reach_idx = ffi.cast("uint32_t *", ffi.from_buffer(reach_idx))
        return cls(s, [raw, cells, c_aps, c_rooms, centi, reach_off, reach_idx])

    @classmethod
    def load(cls, path: Union[str, Path]) -> "Site":
        """A compiled site file (trk/sitefile.h), mapped by the C loader without copying."""
        ffi, lib = _f.load()
        store_size = lib.trk_abi_sizeof(b"trk_site_store_t")
        if not _f.has("trk_sitefile_load") or store_size == 0:
            raise TrkError("trk_sitefile_load (not in this libtrack build)", -12)
        data = Path(path).read_bytes()
        buf = _f.aligned(len(data))
        ffi.memmove(buf, data, len(data))
        # the library's own size (equal to the declared one: checked at load)
        raw = _f.aligned(store_size)
        store = ffi.cast("trk_site_store_t *", raw)
        _check(f"trk_sitefile_load({path})", lib.trk_sitefile_load(buf, len(data), store))
        return cls(ffi.addressof(store[0], "site"), [buf, raw])

    # -- views --------------------------------------------------------------------------
    @property
    def ptr(self):
        """The trk_site_t * (for other bindings)."""
        return self._ptr

    @property
    def n_cells(self) -> int:
        return int(self._ptr.n_cells)

    @property
    def n_aps(self) -> int:
        return int(self._ptr.n_aps)

    @property
    def step_m(self) -> float:
        return float(self._ptr.step_m)

    @property
    def dt_s(self) -> float:
        return float(self._ptr.dt_s)

    def cells_xy(self) -> np.ndarray:
        """(n_cells, 2) cell centres [m]."""
        raw = self._cells()
        return np.stack([raw["x"], raw["y"]], axis=1).astype(np.float64)

    def _cells(self) -> np.ndarray:
        ffi, _ = _f.load()
        return np.frombuffer(ffi.buffer(self._ptr.cells, self.n_cells * ffi.sizeof("trk_cell_t")),
                             dtype=np.dtype([("x", "<f4"), ("y", "<f4"), ("room", "<u2"),
                                             ("floor", "u1"), ("flags", "u1")]))

    def cell_rooms(self) -> np.ndarray:
        """(n_cells,) room index per cell, -1 for none."""
        r = self._cells()["room"].astype(np.int64)
        return np.where(r == _f.ROOM_NONE, -1, r)

    def rss_dbm(self) -> np.ndarray:
        """(n_cells, n_aps) radio map [dBm], NaN where TRK_RSS_NONE."""
        ffi, _ = _f.load()
        raw = np.frombuffer(ffi.buffer(self._ptr.rss, self.n_cells * self.n_aps * 2),
                            dtype="<i2").reshape(self.n_cells, self.n_aps)
        return np.where(raw == _f.RSS_NONE, np.nan, raw / _f.RSS_SCALE)

    def ap_ids(self) -> np.ndarray:
        return np.array([self._ptr.aps[a].id for a in range(self.n_aps)], dtype=np.int64)

    def room_name(self, room: Optional[int]) -> Optional[str]:
        ffi, _ = _f.load()
        if room is None or room >= self._ptr.n_rooms:
            return None
        return ffi.string(self._ptr.rooms[room].name).decode()

    def scratch(self):
        """The scratch area shared by this site's trackers (tools are single-threaded)."""
        if self._scratch is None:
            ffi, lib = _f.load()
            size = ffi.new("size_t *")
            _check("trk_scratch_size", lib.trk_scratch_size(self._ptr, size))
            buf = _f.aligned(size[0])
            out = ffi.new("trk_scratch_t **")
            _check("trk_scratch_init", lib.trk_scratch_init(buf, size[0], self._ptr, out))
            self._scratch = (buf, out[0])
        return self._scratch[1]

BODY_MODELS = {None: 0, "none": 0, "ou": 1, "table": 2}   # trk_body_model_t


class Body:
    """Settings of trk/body.h for one entity (seed ch. 3): the tags it wears and the
    compensation model. Each Tracker given a Body builds its own trk_body_t from them (the
    per-update state belongs to one tracker), installs it and calls prepare / observe around
    every update exactly as trackd does (daemon/trackd/track.c).

    tags: [(tag_id, mount)] or [(tag_id, mount, offset_db)], in measurement slot order (slot b
    of a measurement is tags[b]); mount is a trk_body_mount_parse() name ("chest", "back",
    "right_wrist", ...). model: None / "none" (no orientation term), "ou" (eq. 3.8) or
    "table" (eq. 3.9). comp_db: eq. 3.8 range (None: the library default). The "table" model
    uses, per mount, trackd's table: the parametric default (A_max of the mount, k 1.5, m 1,
    36 azimuths x 7 elevations), normalised to zero mean per row; normalize=False keeps it
    unnormalised (the simulator's own loss, i.e. the calibration offset folded in).
    calibrate=True gives every tag without an explicit offset the calibration offset of sec.
    3.6.2.2 as the parametric model predicts it: the mean gain of its mount over a full
    rotation at elevation 0 (what a calibration at the tag's height would measure).
    An entity with model None and no offsets installs no hook: tracked bit for bit as
    without a Body."""

    def __init__(self, tags: Sequence[tuple], model: Optional[str] = None,
                 comp_db: Optional[float] = None, normalize: bool = True,
                 calibrate: bool = False):
        if model not in BODY_MODELS:
            raise ValueError(f"unknown body model {model!r} (None, 'ou', 'table')")
        if len(tags) > _f.MAX_TAGS:
            raise ValueError(f"{len(tags)} tags; at most {_f.MAX_TAGS}")
        ffi, lib = _f.load()
        self.model = model
        self.comp_db = comp_db
        self.normalize = normalize
        self.tags = []
        for t in tags:
            tag_id, mount = int(t[0]), str(t[1])
            mt = ffi.new("int *")
            _check(f"trk_body_mount_parse({mount!r})", lib.trk_body_mount_parse(mount.encode(), mt))
            if len(t) > 2:
                off = float(t[2])
            else:
                off = self.rotation_mean_db(int(mt[0])) if calibrate else 0.0
            self.tags.append((tag_id, int(mt[0]), off))
        self._tables: Dict[int, object] = {}

    @staticmethod
    def _parametric(mount: int, normalize: bool):
        ffi, lib = _f.load()
        a_max = ffi.new("float *")
        _check("trk_body_mount_defaults", lib.trk_body_mount_defaults(mount, ffi.NULL,
                                                                       ffi.NULL, a_max))
        tab = ffi.new("trk_body_table_t *")
        _check("trk_body_table_parametric",
               lib.trk_body_table_parametric(tab, a_max[0], 1.5, 1.0, 36, 7))
        if normalize:
            _check("trk_body_table_normalize", lib.trk_body_table_normalize(tab, 0.0))
        return tab

    @staticmethod
    def rotation_mean_db(mount: int) -> float:
        """Mean parametric gain [dB] of `mount` over a full rotation at elevation 0 (<= 0)."""
        tab = Body._parametric(mount, False)
        row = 3   # 7 rows from -90 to 90 deg: row 3 is elevation 0
        return float(np.mean([tab.gain_db[row * tab.n_az + i] for i in range(tab.n_az)]))

    @property
    def tag_ids(self) -> List[int]:
        return [t[0] for t in self.tags]

    def table(self, mount: int):
        """The direction table (trk_body_table_t *) used for `mount` by the "table" model."""
        if mount not in self._tables:
            self._tables[mount] = self._parametric(mount, self.normalize)
        return self._tables[mount]

    def make(self):
        """A fresh, checked trk_body_t * with these settings (kept alive with its tables)."""
        ffi, lib = _f.load()
        if lib.trk_abi_sizeof(b"trk_body_t") == 0:   # a library older than the body sizes
            raise _f.AbiMismatch("libtrack.so does not report sizeof(trk_body_t): rebuild it")
        b = ffi.new("trk_body_t *")
        lib.trk_body_init(b)
        b.model = BODY_MODELS[self.model]
        if self.comp_db is not None:
            b.comp_db = float(self.comp_db)
        idx = ffi.new("uint32_t *")
        for tag_id, mount, off in self.tags:
            _check("trk_body_add_tag", lib.trk_body_add_tag(b, tag_id, mount, idx))
            b.tags[idx[0]].offset_db = off
            if self.model == "table":
                b.tags[idx[0]].table = self.table(mount)
        _check("trk_body_check", lib.trk_body_check(b))
        return b


# The tracker as the seed defines it (ch. 2): cost = sum of the updates' MSE [dB^2] (sigma
# 1/sqrt(2) makes nats equal dB^2), the best path's cells as output, no motion term, no
# clipping, the 10 strongest APs. For comparisons with the seed and for exact-cell checks.
SEED_SETTINGS = dict(n_strongest=10, n_nearest=0, rss_norm=0, rss_sigma_db=0.70710678, rss_sigma_auto=0,
                     rss_clip_sigma=0.0, motion_sigma_m=0.0, rss_min_dbm=-1000.0,
                     rss_max_dbm=1000.0, rss_floor_dbm=-1000.0, soft_rt=0, soft_smoothed=0)


def _cfg(**kw):
    ffi, lib = _f.load()
    cfg = ffi.new("trk_tracker_cfg_t *")
    lib.trk_tracker_cfg_default(cfg)
    for k, v in kw.items():
        if v is None:
            continue
        if not hasattr(cfg, k) or k in ("comp_fn", "comp_user", "comp_cell_fn"):
            raise TypeError(f"unknown tracker setting {k!r}")
        setattr(cfg, k, v)
    return cfg


def tracker_mem_size(**settings) -> int:
    """Bytes of one tracker with these settings (trk_tracker_mem_size)."""
    ffi, lib = _f.load()
    size = ffi.new("size_t *")
    _check("trk_tracker_mem_size", lib.trk_tracker_mem_size(_cfg(**settings), size))
    return int(size[0])


class Tracker:
    """One entity's tracker in memory owned by this object. Settings are the fields of
    trk_tracker_cfg_t: entity, max_paths, lag, n_strongest, n_nearest, start_levels,
    start_spacing_m, restart_gap_s, gate_mse_db2, missing_rss_dbm, rss_sigma_db,
    rss_sigma_auto, rss_clip_sigma, motion_sigma_m, motion_persistence, rss_min_dbm,
    rss_max_dbm, rss_span_db, rss_floor_dbm, rss_norm, soft_rt, soft_smoothed
    (docs/tracker.md; SEED_SETTINGS gives the seed's tracker). body: an optional Body (trk/body.h
    compensation); measurement slot b then carries the wire id of the Body's tag b."""

    def __init__(self, site: Site, body: Optional[Body] = None, **settings):
        ffi, lib = _f.load()
        self.site = site
        self._cfg = _cfg(**settings)
        self.body = body
        self._body = None
        if body is not None:
            self._body = body.make()
            _check("trk_body_install", lib.trk_body_install(self._body, self._cfg))
        size = ffi.new("size_t *")
        _check("trk_tracker_mem_size", lib.trk_tracker_mem_size(self._cfg, size))
        self.mem_size = int(size[0])
        self._buf = _f.aligned(self.mem_size)
        out = ffi.new("trk_tracker_t **")
        _check("trk_tracker_init", lib.trk_tracker_init(self._buf, self.mem_size, self._cfg,
                                                        site.ptr, out))
        self._t = out[0]
        self._cap = self._cfg.lag + 1
        self._sm = ffi.new("trk_position_t[]", self._cap)
        self._out = ffi.new("trk_update_out_t *")
        self._time = 0.0

    @property
    def lag(self) -> int:
        return int(self._cfg.lag)

    @property
    def max_paths(self) -> int:
        return int(self._cfg.max_paths)

    def update(self, meas: Measurement, dt: float = 1.0, t: Optional[float] = None) -> Update:
        """One update; t defaults to the previous t + dt."""
        _, lib = _f.load()
        self._time = self._time + dt if t is None else float(t)
        ids = self.body.tag_ids if self.body is not None else ()
        m = _meas(meas, self._time, int(self._cfg.entity), ids)
        o = self._out
        o.smoothed = self._sm
        o.smoothed_cap = self._cap
        if self._body is not None:
            _check("trk_body_prepare", lib.trk_body_prepare(self._body, m))
        _check("trk_tracker_update", lib.trk_tracker_update(self._t, self.site.scratch(), m,
                                                            float(dt), o))
        if self._body is not None:
            lib.trk_body_observe(self._body, o)
        return Update(rt=_position(o.rt) if o.has_rt else None,
                      smoothed=[_position(self._sm[i]) for i in range(o.n_smoothed)],
                      n_pairs=int(o.n_pairs), n_unknown_aps=int(o.n_unknown_aps),
                      steps=int(o.steps), n_paths=int(o.n_paths), restarted=bool(o.restarted),
                      best=_position(o.best) if o.has_rt else None,
                      n_implausible=int(o.n_implausible), n_clipped=int(o.n_clipped))

    def flush(self) -> List[Position]:
        """End of stream: the remaining smoothed positions; the tracker starts over after."""
        ffi, lib = _f.load()
        n = ffi.new("uint32_t *")
        _check("trk_tracker_flush", lib.trk_tracker_flush(self._t, self._sm, self._cap, n))
        return [_position(self._sm[i]) for i in range(n[0])]

    def reset(self) -> None:
        _, lib = _f.load()
        lib.trk_tracker_reset(self._t)
        if self._body is not None:   # the restarted track has no heading yet
            self._body.heading = math.nan

    @property
    def compensating(self) -> bool:
        """True if a body hook is installed (a model or a calibration offset)."""
        return self._cfg.comp_fn != _f.load()[0].NULL

    @property
    def body_heading(self) -> Optional[float]:
        """The heading [rad] the body compensation uses next, None while unknown or no Body."""
        if self._body is None or math.isnan(self._body.heading):
            return None
        return float(self._body.heading)

    def body_tag_flags(self, index: int) -> int:
        """trk_body_tag_flags() of the Body's tag `index` (0 without a Body)."""
        _, lib = _f.load()
        return int(lib.trk_body_tag_flags(self._body, index)) if self._body is not None else 0

    def run(self, measurements: Sequence[Measurement], dt: float = 1.0,
            t0: float = 0.0) -> Dict[str, np.ndarray]:
        """Feeds a whole track (one measurement per dt) and flushes. Returns numpy arrays:
        rt_t, rt_xy, rt_cell, rt_room (one row per non-empty update) and sm_t, sm_xy,
        sm_cell, sm_room (the smoothed track, same length)."""
        rt: List[Position] = []
        sm: List[Position] = []
        for i, meas in enumerate(measurements):
            res = self.update(meas, dt=dt, t=t0 + i * dt)
            if res.rt is not None:
                rt.append(res.rt)
            sm.extend(res.smoothed)
        sm.extend(self.flush())

        def arr(ps: List[Position], prefix: str) -> Dict[str, np.ndarray]:
            return {f"{prefix}_t": np.array([p.t for p in ps]),
                    f"{prefix}_xy": np.array([(p.x, p.y) for p in ps]).reshape(-1, 2),
                    f"{prefix}_cell": np.array([p.cell for p in ps], dtype=np.int64),
                    f"{prefix}_room": np.array([-1 if p.room is None else p.room for p in ps],
                                               dtype=np.int64)}
        return {**arr(rt, "rt"), **arr(sm, "sm")}


def start_cells(site: Site, meas: Measurement, **settings) -> np.ndarray:
    """The robust start cells for a measurement (seed sec. 2.4.3), the basic fix first."""
    ffi, lib = _f.load()
    cfg = _cfg(**settings)
    cap = 1 + 8 * int(cfg.start_levels)
    cells = ffi.new("uint32_t[]", cap)
    n = ffi.new("uint32_t *")
    _check("trk_tracker_start_cells",
           lib.trk_tracker_start_cells(site.ptr, cfg, _meas(meas, 0.0), cells, cap, n))
    return np.array([cells[i] for i in range(n[0])], dtype=np.int64)


def _baseline(fn_name: str, site: Site, meas: Measurement, n_strongest: Optional[int],
              missing_rss_dbm: Optional[float]) -> Fix:
    ffi, lib = _f.load()
    cfg = ffi.new("trk_baseline_cfg_t *")
    lib.trk_baseline_cfg_default(cfg)
    if n_strongest is not None:
        cfg.n_strongest = n_strongest
    if missing_rss_dbm is not None:
        cfg.missing_rss_dbm = missing_rss_dbm
    out = ffi.new("trk_fix_t *")
    _check(fn_name, getattr(lib, fn_name)(site.ptr, cfg, _meas(meas, 0.0), out))
    return Fix(cell=int(out.cell), x=float(out.x), y=float(out.y),
               room=None if out.room == _f.ROOM_NONE else int(out.room), floor=int(out.floor),
               cost=float(out.cost), n_pairs=int(out.n_pairs),
               n_unknown_aps=int(out.n_unknown_aps))


def basic(site: Site, meas: Measurement, n_strongest: Optional[int] = None,
          missing_rss_dbm: Optional[float] = None) -> Fix:
    """Basic fingerprinting: argmin MSE over all cells (seed eq. 3.1/3.2)."""
    return _baseline("trk_baseline_basic", site, meas, n_strongest, missing_rss_dbm)


def wls(site: Site, meas: Measurement, n_strongest: Optional[int] = None,
        missing_rss_dbm: Optional[float] = None) -> Fix:
    """Weighted least squares (seed eq. 4.17, weights 1/|RSS|)."""
    return _baseline("trk_baseline_wls", site, meas, n_strongest, missing_rss_dbm)
