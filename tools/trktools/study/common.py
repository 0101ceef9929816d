"""The study's shared machinery: configuration, sites, trajectories, measurements, the
algorithms' runners, error statistics, per-process caches and the worker pool."""
from __future__ import annotations

import json
import math
import multiprocessing as mp
import subprocess
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from .. import build, filters, libtrack, sim
from .. import eval as tev
from .. import sitelib


METHODS = ("Basic", "KF", "PF", "PFS", "Viterbi-RT", "Viterbi")
# The seed's simpler PF (no velocity state), run at the table 2.2 noise level only.
METHODS_RW = ("PF-RW", "PFS-RW")
TABLE_ROWS = ("Basic", "KF", "PF", "PFS", "PF-RW", "PFS-RW", "Viterbi-RT", "Viterbi")
APSETS = (("sparse", "ap5"), ("normal", "ap10"), ("dense", "ap20"), ("very dense", "all"))
MODELS_TRACK = ("dominant_path", "multi_wall", "seed_two_slope", "free_space")

# Seed table 2.2 (10 dB): Viterbi's improvement [%] in (mu, sigma, 50th, 95th) over each method.
SEED_T22 = {
    "sparse": {"Basic": (70.9, 77.6, 67.7, 74.9), "KF": (52.8, 39.1, 58.9, 44.0),
               "PF": (54.1, 51.3, 57.4, 50.9), "PFS": (42.1, 37.2, 45.1, 38.1),
               "Viterbi-RT": (39.2, 38.9, 40.9, 38.1)},
    "normal": {"Basic": (65.9, 70.6, 65.6, 67.1), "KF": (43.0, 22.9, 52.9, 28.5),
               "PF": (45.7, 36.8, 52.4, 39.7), "PFS": (22.4, -1.0, 33.5, 7.4),
               "Viterbi-RT": (31.2, 21.5, 40.1, 22.5)},
    "dense": {"Basic": (64.5, 63.8, 68.9, 60.2), "KF": (50.0, 22.3, 62.7, 25.8),
              "PF": (50.2, 40.2, 59.1, 40.0), "PFS": (32.8, 9.4, 48.0, 11.5),
              "Viterbi-RT": (36.3, 26.4, 44.8, 23.3)},
    "very dense": {"Basic": (55.3, 61.4, 50.2, 56.9), "KF": (49.1, 36.2, 54.6, 34.7),
                   "PF": (53.8, 53.2, 53.8, 51.0), "PFS": (43.9, 32.5, 47.4, 33.8),
                   "Viterbi-RT": (31.7, 35.8, 23.8, 33.2)},
}
SEED_T22_MEAN_VITERBI = {"sparse": 2.72, "normal": 2.39, "dense": 1.50, "very dense": 0.88}


# -- configuration --------------------------------------------------------------------------
class Config:
    def __init__(self, args):
        self.quick = args.quick
        self.site_json = Path(args.site_json)
        self.out = Path(args.out)
        self.work = Path(args.work)
        self.jobs = args.jobs
        self.reps = args.reps if args.reps else (1 if args.quick else 2)
        self.n_traj = 2 if args.quick else 9
        self.length_m = 30.0 if args.quick else 87.0
        self.speed = 1.1
        self.noise = [0.0, 10.0] if args.quick else [float(v) for v in range(0, 21, 2)]
        self.apsets = (APSETS[1],) if args.quick else APSETS
        self.particles = 200 if args.quick else 500
        self.mp = 100
        self.lag = 9
        self.sens_apset = "ap10"
        self.sens_noise = 6.0
        self.parts = args.parts
        self.command = args.command


def _site_tool() -> Path:
    return build.need(build.artefact("daemon", "track-site", "track-site"), "track-site")


def compile_site(cfg: Config, name: str, cell: float = 1.0, model: Optional[str] = None,
                 vmax: Optional[float] = None) -> Path:
    """Compiles the office JSON with track-site (vmax: a copy of the JSON with another
    grid.vmax_mps, since the compiler has no switch for it). Cached in the work dir."""
    out = cfg.work / f"{name}.site"
    src = cfg.site_json
    if vmax is not None:
        plan = json.loads(src.read_text())
        plan.setdefault("grid", {})["vmax_mps"] = vmax
        src = cfg.work / f"{name}.json"
        src.write_text(json.dumps(plan))
    cmd = [str(_site_tool()), "compile", str(src), "-o", str(out), "--cell", f"{cell:g}"]
    if model:
        cmd += ["--model", model]
    if not out.exists() or out.stat().st_mtime < src.stat().st_mtime:
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)}: {p.stderr.strip()}")
    return out


# -- trajectories and measurements ----------------------------------------------------------
START_ROOMS = ("S01", "N02", "S04", "N05", "S07", "N08", "S10", "N11", "corridor")


def trajectories(simsite: sitelib.Site, n: int, length_m: float, speed: float,
                 mounts: Sequence[str] = ("none",)) -> List[sim.Person]:
    """n seeded random walks (trk-sim's random_walk_points: through doors only) of length_m,
    each starting in another room, at constant speed."""
    people = []
    for k in range(n):
        rng = np.random.default_rng(1000 + k)
        room = START_ROOMS[k % len(START_ROOMS)]
        ri = simsite.rooms.index(room) if room in simsite.rooms else 0
        cells = np.nonzero(simsite.cell_room == ri)[0]
        c = int(cells[len(cells) // 2])
        pts = sim.random_walk_points(simsite, 0, length_m / speed, speed, rng,
                                     start=(simsite.cell_x[c], simsite.cell_y[c]))
        pts = np.asarray(pts)
        seg = np.hypot(*np.diff(pts, axis=0).T)
        cum = np.concatenate([[0.0], np.cumsum(seg)])
        j = int(np.searchsorted(cum, length_m))
        if j < len(pts):   # cut the last leg at exactly length_m
            f = (length_m - cum[j - 1]) / seg[j - 1]
            end = pts[j - 1] + f * (pts[j] - pts[j - 1])
            pts = np.vstack([pts[:j], end])
        t, x, y = sim.waypoint_track(pts, speed)
        tags = [sim.Tag(0x100 + i, m) for i, m in enumerate(mounts)]
        people.append(sim.Person(f"traj{k + 1}", tags, 0, t, x, y))
    return people


def rooms_visited(simsite: sitelib.Site, p: sim.Person) -> List[str]:
    out = []
    for xi, yi in zip(p.x, p.y):
        r = simsite.room_at(0, xi, yi)
        if r and (not out or out[-1] != r):
            out.append(r)
    return out


def clean_rss(simsite: sitelib.Site, person: sim.Person, seed: int):
    """One packet per second per AP, no effects: (truth (T, 2), rss (T, n_aps))."""
    radio = sim.Radio(noise_db=0.0, quant_db=0.0, rss_max_dbm=1e9, sensitivity_dbm=-1e9,
                      rate_hz=1.0, body_scale=0.0)
    recs = sim.simulate(simsite, [person], radio, seed)
    times = sorted({r.t for r in recs})
    ti = {t: i for i, t in enumerate(times)}
    rss = np.full((len(times), simsite.n_aps), np.nan)
    for r in recs:
        rss[ti[r.t], r.ap] = r.rss
    x, y, _ = person.at(np.array(times))
    return np.column_stack([x, y]), rss


def _strongest(tag: Dict[int, float]) -> Dict[int, float]:
    """The TRK_MAX_MEAS_APS strongest readings of a tag, strongest first, ties by AP id (the
    order trackd's aggregator hands them to the tracker). The study averages its simulated
    receptions itself (thousands of runs; a trackd replay per run would cost more than the
    run) -- trk-eval, which evaluates captures, takes trackd's own windows."""
    from ..ffi import MAX_MEAS_APS
    return dict(sorted(tag.items(), key=lambda kv: (-kv[1], kv[0]))[:MAX_MEAS_APS])

def windowed(simsite: sitelib.Site, person: sim.Person, radio: sim.Radio, seed: int,
             window_s: float = 1.0):
    """Full simulation (10 Hz, all effects), averaged per window, AP and tag like trackd's
    aggregator: (truth (T, 2) at the window centres, [per window: [per tag {ap_id: rss}]])."""
    recs = sim.simulate(simsite, [person], radio, seed)
    n_win = int(math.floor(person.duration / window_s))
    slots = {tg.id: i for i, tg in enumerate(person.tags)}
    acc: Dict[Tuple[int, int, int], List[float]] = {}
    for r in recs:
        k = int(r.t // window_s)
        if k < n_win:
            acc.setdefault((k, slots[r.tag], r.ap), []).append(r.rss)
    ids = [a["id"] for a in simsite.aps]
    meas = [[{} for _ in person.tags] for _ in range(n_win)]
    for (k, s, a), v in acc.items():
        meas[k][s][ids[a]] = float(np.mean(v))
    meas = [[_strongest(m) for m in w] for w in meas]
    tc = (np.arange(n_win) + 0.5) * window_s
    x, y, _ = person.at(tc)
    return np.column_stack([x, y]), meas


def noisy(clean: np.ndarray, ap_idx: Sequence[int], ap_ids: Sequence[int], noise_db: float,
          rng, shift_db: float = 0.0) -> List[Dict[int, float]]:
    """Per update {ap_id: rss} of the APs in ap_idx with Gaussian noise, 32 strongest."""
    sub = clean[:, ap_idx] + shift_db
    if noise_db > 0:
        sub = sub + rng.normal(0, noise_db, sub.shape)
    out = []
    for row in sub:
        out.append(_strongest({int(ap_ids[a]): float(v) for a, v in zip(ap_idx, row)
                                   if np.isfinite(v)}))
    return out


# -- running the algorithms -----------------------------------------------------------------
def run_viterbi(site: libtrack.Site, meas, T: int, **settings):
    """(RT (T, 2), smoothed (T, 2)) of libtrack's tracker, indexed by update."""
    trk = libtrack.Tracker(site, **settings)
    r = trk.run(meas, dt=1.0, t0=0.0)
    rt = np.full((T, 2), np.nan)
    sm = np.full((T, 2), np.nan)
    rt[np.round(r["rt_t"]).astype(int)] = r["rt_xy"]
    sm[np.round(r["sm_t"]).astype(int)] = r["sm_xy"]
    return rt, sm


def run_basic(site: libtrack.Site, meas, T: int, n_strongest: Optional[int] = None):
    out = np.full((T, 2), np.nan)
    for i, m in enumerate(meas):
        try:
            f = libtrack.basic(site, m, n_strongest=n_strongest)
        except libtrack.TrkError:
            continue
        out[i] = (f.x, f.y)
    return out


def run_all(site, mv, meas, noise_db, seed, methods=METHODS, n_particles=500, **settings):
    T = len(meas)
    est = {}
    if "Basic" in methods:
        est["Basic"] = run_basic(site, meas, T, settings.get("n_strongest"))
    if "KF" in methods:
        est["KF"] = filters.kalman(site, meas, noise_db)
    if "PF" in methods or "PFS" in methods:
        pr = filters.particle(site, meas, noise_db, n_particles=n_particles, seed=seed,
                              mapview=mv)
        est["PF"] = pr.est
        if "PFS" in methods:
            est["PFS"] = filters.smooth(pr, mv)
    if "PF-RW" in methods or "PFS-RW" in methods:
        pr = filters.particle(site, meas, noise_db, n_particles=n_particles, seed=seed,
                              mapview=mv, motion="rw")
        est["PF-RW"] = pr.est
        est["PFS-RW"] = filters.smooth(pr, mv)
    if "Viterbi-RT" in methods or "Viterbi" in methods:
        rt, sm = run_viterbi(site, meas, T, **settings)
        est["Viterbi-RT"], est["Viterbi"] = rt, sm
    return {k: v for k, v in est.items() if k in methods}


def errors(est: np.ndarray, truth: np.ndarray) -> np.ndarray:
    e = np.hypot(est[:, 0] - truth[:, 0], est[:, 1] - truth[:, 1])
    return e[np.isfinite(e)]


def stats(e: np.ndarray) -> Tuple[float, float, float, float]:
    if len(e) == 0:
        return (math.nan,) * 4
    return (float(e.mean()), float(e.std()), float(np.median(e)), float(np.percentile(e, 95)))


# -- worker state (one per process; cffi objects do not cross processes) ---------------------
_W: Dict[str, object] = {}


def _tsite(path: Path):
    key = f"t:{path}"
    if key not in _W:
        s = tev.tracker_site(path)
        _W[key] = (s, filters.MapView.of(s))
    return _W[key]


def _ssite(path: Path) -> sitelib.Site:
    key = f"s:{path}"
    if key not in _W:
        _W[key] = sitelib.Site.load(path)
    return _W[key]


def _from_arrays(base: libtrack.Site, keys: np.ndarray) -> libtrack.Site:
    """The base site with another reach relation (sorted from * n + to keys)."""
    mv = filters.MapView.of(base)
    n = base.n_cells
    src, dst = keys // n, keys % n
    off = np.concatenate([[0], np.cumsum(np.bincount(src, minlength=n))])
    ffi, _ = libtrack._f.load()
    p = base.ptr
    raw = np.frombuffer(ffi.buffer(p.rss, 2 * n * base.n_aps), dtype=np.int16)
    rss = np.where(raw == -32768, np.nan, raw / 100.0).reshape(n, base.n_aps)
    rooms = base.cell_rooms()
    rooms = np.where(rooms == 0xFFFF, -1, rooms)
    names = [base.room_name(r) for r in range(int(p.n_rooms))]
    return libtrack.Site.from_arrays(mv.cells, rss, off, dst, base.ap_ids(), step_m=base.step_m,
                                     dt_s=base.dt_s, cell_size_m=float(p.cell_size_m),
                                     rooms=rooms, room_names=names,
                                     ap_offset_db=mv.ap_offset)


def _semantic_site(kind: str, base_path: Path, walls_path: Path):
    key = f"sem:{kind}"
    if key in _W:
        return _W[key]
    base, mv = _tsite(base_path)
    n = base.n_cells
    xy = mv.cells
    if kind == "both":
        _W[key] = (base, mv)
        return _W[key]
    if kind == "walls":
        s, m2 = _tsite(walls_path)
        _W[key] = (s, m2)
        return _W[key]
    d2 = ((xy[:, None, :] - xy[None, :, :]) ** 2).sum(axis=2)
    ok = d2 <= (base.step_m + 1e-3) ** 2 if kind == "motion" else np.ones((n, n), bool)
    i, j = np.nonzero(ok)
    keys = np.sort(i.astype(np.int64) * n + j)
    s = _from_arrays(base, keys)
    _W[key] = (s, filters.MapView.of(s))
    return _W[key]


# -- jobs -----------------------------------------------------------------------------------
def _trajectory(k: int, person: sim.Person, apset: str, sim_path: Path):
    """Tracking site, its map view, truth, noise-free RSS, AP indices and ids of a job."""
    ss = _ssite(sim_path)
    site, mv = _tsite(sim_path)
    truth, clean = clean_rss(ss, person, seed=77 + k)
    return site, mv, truth, clean, ss.apset(apset), [ap["id"] for ap in ss.aps]


def _map(cfg: Config, fn, jobs):
    if cfg.jobs <= 1 or len(jobs) <= 1:
        return [fn(j) for j in jobs]
    ctx = mp.get_context("fork")
    with ctx.Pool(cfg.jobs) as pool:
        return pool.map(fn, jobs, chunksize=1)


def _pool(results, key_fn):
    acc: Dict[tuple, Dict[str, List[np.ndarray]]] = {}
    for job in results:
        for item in job:
            key, errs = key_fn(item)
            d = acc.setdefault(key, {})
            for m, e in errs.items():
                d.setdefault(m, []).append(e)
    return {k: {m: np.concatenate(v) for m, v in d.items()} for k, d in acc.items()}


def calib_shift(sim_ss: sitelib.Site, track_path: Path) -> float:
    """Seed sec. 2.5 calibration: mean (simulated RSS - map RSS) at four points, no noise."""
    ts = sitelib.Site.load(track_path)
    rm = ts.rss_map()
    diffs = []
    for (x, y) in ((10.5, 8.5), (30.5, 3.5), (55.5, 13.5), (80.5, 8.5)):
        c = ts.cell_at(0, x, y)
        if c is None:
            continue
        for a in range(sim_ss.n_aps):
            v = sim_ss.model_rss(a, x, y, sim_ss.rx_height_m, 0)
            if np.isfinite(rm[c, a]):
                diffs.append(rm[c, a] - v)
    return float(np.mean(diffs)) if diffs else 0.0
