"""trk-study: the seed's ch. 2 / ch. 3 studies on the example office, as markdown + PNG.

Everything radio comes from the C code: the sites are compiled by track-site, the RSS is the
simulator's (trktools.sim.simulate(), i.e. trk_site_model_rss() at the walker's position),
the tracker and the basic fix run through the libtrack bindings, the reference filters are
trktools.filters on the same compiled site.

Ch. 2 simulation (seed sec. 2.6): one packet per second, every AP hears every packet,
zero-mean Gaussian noise of the given level added to the model RSS. The model pass is done
once per trajectory (simulate() with all its effects off) and the noise is added per run,
so one C pass serves all noise levels and repetitions.

Parts (--parts, default all): noise (table 2.2, fig. 2.8), grid (table 2.6), mp, semantic
(table 2.8), model (table 2.7), lag (fig. 2.10), nstrongest (APs used per update),
proto (proposed tracker changes on a numpy prototype), realistic, tags (tables 3.1/3.2),
real (the flat_ble recording through trackd: realeval.py, docs/eval/real.md), floors
(floor accuracy on examples/two-floor through trackd: floorstudy.py, docs/eval/floors.md).
"""
from __future__ import annotations

import argparse
import json
import math
import multiprocessing as mp
import os
import shlex
import subprocess
import sys
import time
from itertools import combinations
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import build, filters, floorstudy, libtrack, real, realeval, sim
from . import eval as tev
from . import sitelib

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
    meas = [[tev._strongest(m) for m in w] for w in meas]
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
        out.append(tev._strongest({int(ap_ids[a]): float(v) for a, v in zip(ap_idx, row)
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


def job_noise(a):
    """One trajectory, one AP set: every noise level and repetition, every method."""
    cfg, k, person, apset, sim_path, seeds = a
    site, mv, truth, clean, idx, ids = _trajectory(k, person, apset, sim_path)
    out = []
    for noise in cfg.noise:
        for rep in seeds:
            rng = np.random.default_rng([k, rep, int(noise * 10), len(idx)])
            meas = noisy(clean, idx, ids, noise, rng)
            methods = METHODS + (METHODS_RW if noise == 10.0 else ())
            est = run_all(site, mv, meas, noise, seed=rep, methods=methods,
                          n_particles=cfg.particles, max_paths=cfg.mp, lag=cfg.lag)
            out.append((apset, noise, rep, {m: errors(e, truth) for m, e in est.items()}))
    return out


def job_sens(a):
    """Sensitivity runs of one trajectory at the sensitivity scenario."""
    cfg, k, person, sim_path, variants, seeds = a
    ss = _ssite(sim_path)
    truth, clean = clean_rss(ss, person, seed=77 + k)
    ids = [ap["id"] for ap in ss.aps]
    out = []
    for rep in seeds:
        rng = np.random.default_rng([k, rep, 999])
        noise_rng_state = rng.bit_generator.state
        for v in variants:
            idx = ss.apset(v.get("apset", cfg.sens_apset))
            noise = v.get("noise", cfg.sens_noise)
            rng.bit_generator.state = noise_rng_state    # same noise for every variant
            kind = v["kind"]
            if kind == "semantic":
                site, mv = _semantic_site(v["value"], Path(v["site"]), Path(v["walls"]))
            else:
                site, mv = _tsite(Path(v["site"]))
            meas = noisy(clean, idx, ids, noise, rng, v.get("shift", 0.0))
            settings = dict(max_paths=v.get("mp", cfg.mp), lag=v.get("lag", cfg.lag))
            if v.get("seed_cost"):
                settings.update(libtrack.SEED_SETTINGS)
            if "n_strongest" in v:
                settings["n_strongest"] = v["n_strongest"]
            methods = v.get("methods", ("Basic", "Viterbi-RT", "Viterbi"))
            est = run_all(site, mv, meas, noise, seed=rep, methods=methods,
                          n_particles=cfg.particles, **settings)
            # Grids differ: compare positions, so the same truth applies.
            out.append((kind, v["value"], rep, {m: errors(e, truth) for m, e in est.items()}))
    return out


PROTO = (("C tracker, seed cost", None, False), ("C tracker v2 (defaults)", None, False),
         ("prototype, same cost", None, False),
         ("prototype + CV term (sigma_acc 1 m/s^2)", 1.0, False),
         ("prototype + CV term + soft RT", 1.0, True))


def job_proto(a):
    """The C tracker next to the numpy prototype of the proposed changes, 10 dB."""
    cfg, k, person, apset, sim_path, seeds, walk = a
    site, mv, truth, clean, idx, ids = _trajectory(k, person, apset, sim_path)
    out = []
    for rep in seeds:
        rng = np.random.default_rng([k, rep, 100, len(idx)])   # table 2.2's draws at 10 dB
        meas = noisy(clean, idx, ids, 10.0, rng)
        for label, sa, soft in PROTO:
            if label == "C tracker, seed cost":
                rt, sm = run_viterbi(site, meas, len(meas), max_paths=cfg.mp, lag=cfg.lag,
                                     **libtrack.SEED_SETTINGS)
            elif label.startswith("C tracker v2"):
                rt, sm = run_viterbi(site, meas, len(meas), max_paths=cfg.mp, lag=cfg.lag)
            else:
                rt, sm = filters.viterbi_proto(site, meas, 10.0, mv, max_paths=cfg.mp,
                                               sigma_acc=sa, soft_rt=soft)
            out.append(((walk, apset, label), {"Viterbi-RT": errors(rt, truth),
                                         "Viterbi": errors(sm, truth)}))
    return out


def with_stops(p: sim.Person, n_stops: int = 3, pause_s: float = 6.0) -> sim.Person:
    """The same walk with n_stops standing pauses of pause_s, evenly spread in time."""
    t, x, y = p.t.copy(), p.x.copy(), p.y.copy()
    for i in range(n_stops, 0, -1):      # from the end, so earlier stop times stay valid
        tau = p.duration * i / (n_stops + 1)
        px, py = np.interp(tau, t, x), np.interp(tau, t, y)
        j = int(np.searchsorted(t, tau))
        t = np.concatenate([t[:j], [tau, tau + pause_s], t[j:] + pause_s])
        x = np.concatenate([x[:j], [px, px], x[j:]])
        y = np.concatenate([y[:j], [py, py], y[j:]])
    return sim.Person(p.name, p.tags, p.floor, t, x, y)


def with_reversals(p: sim.Person, n_turns: int = 3, back_s: float = 4.0,
                   pause_s: float = 2.0) -> sim.Person:
    """The same walk where, n_turns times, the person stops for pause_s, turns round, walks
    back the way they came for back_s, stops again and turns back onto the route (each turn
    adds 2 (back_s + pause_s) seconds)."""
    t, x, y = p.t.copy(), p.x.copy(), p.y.copy()
    for i in range(n_turns, 0, -1):      # from the end, so earlier turn times stay valid
        tau = p.duration * i / (n_turns + 1)
        px, py = np.interp(tau, t, x), np.interp(tau, t, y)
        bx, by = np.interp(tau - back_s, t, x), np.interp(tau - back_s, t, y)
        j = int(np.searchsorted(t, tau))
        d = 2.0 * (back_s + pause_s)
        ins_t = tau + np.array([0.0, pause_s, pause_s + back_s, 2 * pause_s + back_s, d])
        t = np.concatenate([t[:j], ins_t, t[j:] + d])
        x = np.concatenate([x[:j], [px, px, bx, bx, px], x[j:]])
        y = np.concatenate([y[:j], [py, py, by, by, py], y[j:]])
    return sim.Person(p.name, p.tags, p.floor, t, x, y)


def part_proto(cfg, people, sim_path, setup):
    walks = (("constant speed", people), ("three 6 s stops", [with_stops(p) for p in people]),
             ("three stops with a 4 s walk back", [with_reversals(p) for p in people]))
    jobs = [(cfg, k, p, aps, sim_path, list(range(cfg.reps)), walk)
            for walk, ps in walks for _, aps in cfg.apsets for k, p in enumerate(ps)]
    res = _pool(_map(cfg, job_proto, jobs), lambda it: (it[0], it[1]))
    md = [_header(cfg, "Proposed tracker changes, measured on a numpy prototype",
                  "Noise 10 dB, the same noise draws as table 2.2. *C tracker*: libtrack "
                  f"(MP {cfg.mp}, L {cfg.lag}). *prototype* (trktools.filters.viterbi_proto): "
                  "the same Viterbi in numpy on the same grid and reach table, full backtrack "
                  "instead of L, the MP best cells as the start instead of the robust start; "
                  "*same cost* checks that it matches the C tracker; *CV term* adds a "
                  "constant-velocity cost |x_t - (2 x_(t-1) - x_(t-2))|^2 / (2 sigma_acc^2) to "
                  "the RSS cost (both as log-likelihoods); *soft RT* outputs the exp(-cost) "
                  "weighted mean of the kept paths' ends instead of the best path's end. "
                  "Second block: the same walks with three standing stops of 6 s each (the CV "
                  "term assumes steady walking; this checks what it costs when people stop). "
                  + setup)]
    for walk, _ in walks:
        md.append(f"\n## Walks: {walk}\n")
        md.append("| density | variant | Viterbi-RT mu / sigma / 50th / 95th [m] | Viterbi mu / sigma / 50th / 95th [m] |")
        md.append("|---|---|---:|---:|")
        for dens, aps in cfg.apsets:
            for label, _, _ in PROTO:
                d = res.get((walk, aps, label))
                if d:
                    md.append(f"| {dens} | {label} | "
                              + " | ".join(" / ".join(_f2(v) for v in stats(d[m]))
                                           for m in ("Viterbi-RT", "Viterbi")) + " |")
    (cfg.out / "table_proposed.md").write_text("\n".join(md) + "\n")


def job_windowed(a):
    """Realistic / multi-tag: full simulation, windows, then each tracking site and tag set."""
    cfg, k, person, sim_path, radio, track, seeds = a
    ss = _ssite(sim_path)
    out = []
    for rep in seeds:
        truth, meas = windowed(ss, person, radio, seed=5000 + 17 * k + rep)
        for label, path, slots, methods, shift in track:
            site, mv = _tsite(Path(path))
            m = [[{ap: v + shift for ap, v in w[s].items()} for s in slots] for w in meas]
            m = [x[0] if len(x) == 1 else x for x in m]
            est = {}
            T = len(m)
            single = all(isinstance(x, dict) for x in m)
            if "Basic" in methods:
                est["Basic"] = run_basic(site, m, T)
            if single and ("KF" in methods):
                est["KF"] = filters.kalman(site, m, radio.noise_db)
            if single and ("PF" in methods or "PFS" in methods):
                pr = filters.particle(site, m, math.hypot(radio.noise_db, radio.room_dev_db),
                                      n_particles=cfg.particles, seed=rep, mapview=mv)
                est["PF"] = pr.est
                est["PFS"] = filters.smooth(pr, mv)
            rt, sm = run_viterbi(site, m, T, max_paths=cfg.mp, lag=cfg.lag)
            est["Viterbi-RT"], est["Viterbi"] = rt, sm
            out.append((label, rep, {mm: errors(e, truth) for mm, e in est.items()}))
    return out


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


# -- markdown -------------------------------------------------------------------------------
def _f2(v):
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.2f}"


def _f1(v):
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.1f}"


def _impr(best, other):
    return tuple(100.0 * (1 - b / o) if o > 0 else math.nan for b, o in zip(best, other))


def _header(cfg: Config, title: str, what: str) -> str:
    via = os.environ.get("TRK_STUDY_VIA")
    via = f", run by `{via}`" if via else ""
    return (f"# {title}\n\nGenerated by `{cfg.command}`{via} "
            f"({time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}).\n\n{what}\n\n")


def _stats_rows(d: Dict[str, np.ndarray], order=METHODS):
    rows = []
    for m in order:
        if m in d:
            rows.append((m, stats(d[m]), len(d[m])))
    return rows


def write_noise(cfg: Config, res, setup: str) -> Dict[str, dict]:
    """Table 2.2 (at 10 dB) and fig. 2.8; returns the 10 dB stats per density."""
    at = 10.0 if 10.0 in cfg.noise else cfg.noise[-1]
    md = [_header(cfg, "Table 2.2 equivalent: noise study, 10 dB",
                  setup + f"\n\nNoise level {at:g} dB. Viterbi = smoothed output at lag "
                  f"L = {cfg.lag}; Viterbi-RT = real-time output; MP = {cfg.mp}. PF / PFS: "
                  "particles with a velocity state (constant-velocity prior); PF-RW / PFS-RW: "
                  "the seed's simpler PF, a fresh bounded velocity every update (no memory). "
                  "Seed column: the seed's Viterbi improvement over that algorithm (table "
                  "2.2; its PF is the PF-RW kind).")]
    summary = {}
    for dens, aps in cfg.apsets:
        d = res.get((aps, at))
        if not d:
            continue
        rows = _stats_rows(d, TABLE_ROWS)
        vit = stats(d["Viterbi"])
        summary[dens] = {m: s for m, s, _ in rows}
        md.append(f"## {dens} ({aps})\n")
        md.append("| algorithm | mu [m] | sigma [m] | 50th [m] | 95th [m] | Viterbi impr. mu / sigma / 50th / 95th [%] | seed impr. [%] |")
        md.append("|---|---:|---:|---:|---:|---:|---:|")
        for m, s, n in rows:
            imp = "/" if m == "Viterbi" else " / ".join(_f1(v) for v in _impr(vit, s))
            seed = SEED_T22.get(dens, {}).get(m.replace("-RW", ""))
            seed_s = "/" if seed is None else " / ".join(f"{v:.1f}" for v in seed)
            md.append(f"| {m} | {_f2(s[0])} | {_f2(s[1])} | {_f2(s[2])} | {_f2(s[3])} | {imp} | {seed_s} |")
        md.append(f"\nSeed Viterbi mean at 10 dB: {SEED_T22_MEAN_VITERBI.get(dens, math.nan):.2f} m "
                  f"(their 90 x 17 m testbed, 0.5 m grid, MP 1000). Errors pooled over "
                  f"{len(d['Viterbi'])} position estimates.\n")
    (cfg.out / "table_2_2.md").write_text("\n".join(md) + "\n")

    # fig. 2.8: mean error vs noise per density.
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(cfg.apsets), figsize=(4.2 * len(cfg.apsets), 3.6),
                             squeeze=False)
    rows = ["| density | algorithm | " + " | ".join(f"{v:g}" for v in cfg.noise) + " |",
            "|---|---|" + "---:|" * len(cfg.noise)]
    for ax, (dens, aps) in zip(axes[0], cfg.apsets):
        for m in METHODS:
            ys = [stats(res[(aps, nz)][m])[0] if (aps, nz) in res else math.nan
                  for nz in cfg.noise]
            ax.plot(cfg.noise, ys, marker="o", ms=3, label=m)
            rows.append(f"| {dens} | {m} | " + " | ".join(_f2(v) for v in ys) + " |")
        ax.set_title(f"{dens} ({aps})")
        ax.set_xlabel("noise [dB]")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("mean error [m]")
    axes[0][-1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(cfg.out / "fig_2_8.png", dpi=110)
    plt.close(fig)
    (cfg.out / "fig_2_8.md").write_text(
        _header(cfg, "Fig. 2.8 equivalent: mean error vs noise", setup)
        + "![fig 2.8](fig_2_8.png)\n\nMean error [m] per noise level [dB]:\n\n"
        + "\n".join(rows) + "\n")
    return summary


def _sens_table(res, kind, values, methods, label):
    md = [f"| {label} | " + " | ".join(f"{m} mu / sigma / 50th / 95th [m]" for m in methods) + " |",
          "|---|" + "---:|" * len(methods)]
    for v in values:
        d = res.get((kind, v))
        if not d:
            continue
        cells = []
        for m in methods:
            s = stats(d[m]) if m in d else (math.nan,) * 4
            cells.append(" / ".join(_f2(x) for x in s))
        md.append(f"| {v} | " + " | ".join(cells) + " |")
    return "\n".join(md) + "\n"


# -- parts ----------------------------------------------------------------------------------
def part_noise(cfg, people, sim_path, setup):
    jobs = [(cfg, k, p, aps, sim_path, list(range(cfg.reps)))
            for _, aps in cfg.apsets for k, p in enumerate(people)]
    res = _pool(_map(cfg, job_noise, jobs), lambda it: ((it[0], it[1]), it[3]))
    return write_noise(cfg, res, setup)


def part_sens(cfg, people, sim_path, setup, sites):
    variants = []
    parts = cfg.parts
    if "grid" in parts:
        for cell, path in sites["grid"].items():
            variants.append(dict(kind="grid", value=cell, site=str(path)))
    if "mp" in parts:
        for m in ((10, 100) if cfg.quick else (10, 30, 100, 300, 1000)):
            variants.append(dict(kind="mp", value=m, site=str(sim_path), mp=m,
                                 methods=("Viterbi-RT", "Viterbi")))
    if "semantic" in parts:
        for s in ("none", "walls", "motion", "both"):
            variants.append(dict(kind="semantic", value=s, site=str(sim_path), seed_cost=True,
                                 walls=str(sites["walls"]), methods=("Basic", "Viterbi-RT", "Viterbi")))
    if "model" in parts:
        for m, (path, shift) in sites["models"].items():
            variants.append(dict(kind="model", value=m, site=str(path), shift=shift))
    if "lag" in parts:
        for L in ((0, 3, 9) if cfg.quick else (0, 1, 2, 3, 4, 5, 6, 7, 9, 12, 15, 20, 30, 60)):
            variants.append(dict(kind="lag", value=L, site=str(sim_path), lag=L,
                                 methods=("Viterbi",)))
    if "nstrongest" in parts:
        for aps in (("ap20",) if cfg.quick else ("ap20", "all")):
            for ns in (10, 20, 32):
                variants.append(dict(kind="nstrongest", value=f"{aps} n={ns}", apset=aps,
                                     noise=10.0, n_strongest=ns, site=str(sim_path)))
    if not variants:
        return
    jobs = [(cfg, k, p, sim_path, variants, list(range(cfg.reps))) for k, p in enumerate(people)]
    res = _pool(_map(cfg, job_sens, jobs), lambda it: ((it[0], it[1]), it[3]))
    scen = (f"Scenario: AP set {cfg.sens_apset}, noise {cfg.sens_noise:g} dB, the same noise "
            f"draws for every variant. " + setup)
    if "grid" in parts:
        (cfg.out / "table_2_6.md").write_text(
            _header(cfg, "Table 2.6 equivalent: grid size", scen
                    + "\n\nThe walker and the RSS are the same (continuous positions, model RSS "
                    "at the exact position); only the tracking site's grid changes. 0.2 m is "
                    "left out: its reach table (~300 entries per cell, 38 k cells) is too big "
                    "for the study's time budget.")
            + _sens_table(res, "grid", list(sites["grid"]), ("Basic", "Viterbi-RT", "Viterbi"),
                          "grid [m]"))
    if "mp" in parts:
        vals = [v["value"] for v in variants if v["kind"] == "mp"]
        (cfg.out / "table_mp.md").write_text(
            _header(cfg, "Sensitivity: MP (paths kept)", scen)
            + _sens_table(res, "mp", vals, ("Viterbi-RT", "Viterbi"), "MP"))
    if "semantic" in parts:
        (cfg.out / "table_2_8.md").write_text(
            _header(cfg, "Table 2.8 equivalent: semantic data", scen + "\n\n" + SEMANTIC_NOTE)
            + _sens_table(res, "semantic", ("none", "walls", "motion", "both"),
                          ("Basic", "Viterbi-RT", "Viterbi"), "semantic data"))
    if "model" in parts:
        note = ("Simulated with the site's own model (dominant_path, the WHIPP-like model); "
                "tracked on a radio map built with each model. As in the seed (sec. 2.5, "
                "2.8.4) each tracking map gets one fixed RSS shift, calibrated like the seed "
                "did: the mean difference between the simulated RSS and that map at four "
                "calibration points, no noise. Shifts [dB]: "
                + ", ".join(f"{m} {s:+.2f}" for m, (_, s) in sites["models"].items()) + ".")
        (cfg.out / "table_2_7.md").write_text(
            _header(cfg, "Table 2.7 equivalent: model used to track vs model used to simulate",
                    scen + "\n\n" + note)
            + _sens_table(res, "model", list(sites["models"]), ("Basic", "Viterbi-RT", "Viterbi"),
                          "tracking model"))
    if "nstrongest" in parts:
        vals = [v["value"] for v in variants if v["kind"] == "nstrongest"]
        (cfg.out / "table_nstrongest.md").write_text(
            _header(cfg, "Sensitivity: APs used per update (n_strongest)",
                    "Scenario: noise 10 dB (table 2.2 level), AP sets ap20 and all, the same "
                    "noise draws for every n. The n strongest *noisy* readings are used by "
                    "Basic and the tracker (default 10, as in the seed). " + setup)
            + _sens_table(res, "nstrongest", vals, ("Basic", "Viterbi-RT", "Viterbi"),
                          "AP set, n_strongest"))
    if "lag" in parts:
        vals = [v["value"] for v in variants if v["kind"] == "lag"]
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        st = np.array([stats(res[("lag", L)]["Viterbi"]) for L in vals])
        fig, ax = plt.subplots(figsize=(5.5, 3.6))
        for i, name in enumerate(("mean", "std", "median", "p95")):
            ax.plot(vals, st[:, i], marker="o", ms=3, label=name)
        ax.set_xlabel("lag L [updates = s]")
        ax.set_ylabel("error [m]")
        ax.grid(alpha=0.3)
        ax.legend()
        fig.tight_layout()
        fig.savefig(cfg.out / "fig_2_10.png", dpi=110)
        plt.close(fig)
        (cfg.out / "fig_2_10.md").write_text(
            _header(cfg, "Fig. 2.10 equivalent: lag L (future data)", scen
                    + " L = 0 is the real-time output.")
            + "![fig 2.10](fig_2_10.png)\n\n"
            + _sens_table(res, "lag", vals, ("Viterbi",), "L"))


SEMANTIC_NOTE = (
    "This table runs the tracker with the seed's cost (libtrack.SEED_SETTINGS: MSE, no motion "
    "term, hard output), so it isolates what the reach table contributes, as the seed's table "
    "2.8 does; the v2 tracker's motion term is a constraint of its own. "
    "The site compiler (track-site, trk/compile.h) has no switch to drop walls or the speed "
    "limit from the reach table, so the four tables are made like this: *both* = the compiled "
    "table (walking distance <= vmax dt = 2 m, doors the only openings); *motion* = every cell "
    "within 2 m straight-line distance, walls ignored (built here, handed to the tracker "
    "through libtrack.Site.from_arrays with the same radio map); *walls* = the compiler's own "
    "table with vmax = 20 m/s (a copy of the JSON with grid.vmax_mps 20: walking distance "
    "<= 20 m through doors; with no limit at all every cell of this connected floor reaches "
    "every other and 'walls' would equal 'none'); *none* = every cell reaches every cell.")


REALISTIC = sim.Radio(noise_db=4.0, room_dev_db=3.0, local_dev_db=2.0, ap_offset_db=2.0,
                      device_offset_db=4.0, body_scale=1.0, quant_db=1.0, rss_max_dbm=0.0,
                      sensitivity_dbm=-95.0, loss=0.05, rate_hz=10.0)


def part_realistic(cfg, sim_path, sites, simsite, setup):
    people = trajectories(simsite, cfg.n_traj, cfg.length_m, cfg.speed, mounts=("chest",))
    mw_path, mw_shift = sites["models"]["multi_wall"]
    track = [("track dominant_path (same model)", str(sim_path), [0], METHODS, 0.0),
             (f"track multi_wall (simpler; calibration shift {mw_shift:+.2f} dB as in table 2.7)",
              str(mw_path), [0], METHODS, mw_shift)]
    jobs = [(cfg, k, p, sim_path, REALISTIC, track, list(range(cfg.reps)))
            for k, p in enumerate(people)]
    res = _pool(_map(cfg, job_windowed, jobs), lambda it: ((it[0],), it[2]))
    r = REALISTIC
    note = (f"Simulated with trk-sim's full radio (dominant_path model of the site, "
            f"10 packets/s averaged per 1 s window like trackd, Gaussian noise {r.noise_db:g} dB "
            f"per packet, room deviation {r.room_dev_db:g} dB and local deviation "
            f"{r.local_dev_db:g} dB (fixed per room / cell and AP), AP offsets {r.ap_offset_db:g} "
            f"dB, device offset {r.device_offset_db:g} dB (not calibrated out), body loss of a "
            f"chest tag (parametric model), 1 dB quantisation, sensitivity "
            f"{r.sensitivity_dbm:g} dBm, {100 * r.loss:g} % packet loss); all 57 APs. "
            "Tracked with the site's model and with the simpler multi-wall model. " + setup)
    md = [_header(cfg, "Realistic mode", note)]
    for (label,), d in res.items():
        md.append(f"## {label}\n")
        md.append("| algorithm | mu [m] | sigma [m] | 50th [m] | 95th [m] |")
        md.append("|---|---:|---:|---:|---:|")
        for m, s, _ in _stats_rows(d):
            md.append(f"| {m} | " + " | ".join(_f2(v) for v in s) + " |")
        md.append("")
    (cfg.out / "realistic.md").write_text("\n".join(md) + "\n")
    return res


# Ch. 3 compensation variants: (label, libtrack.Body model, calibration offset per tag).
TAG_COMPS = (("none", None, False), ("offset only", None, True), ("OU", "ou", True),
             ("table", "table", True))
TAG_MOUNTS = ("chest", "back", "right_wrist")
# Seed tables 3.1 / 3.2 (mean error [m]): 1 -> 3 tags without compensation, 3 tags with it.
SEED_T31 = {"1": 3.76, "3": 2.59}
SEED_T32_COMP = 2.33


def job_tags(a):
    """Ch. 3: one walk wearing all three tags, each tag subset tracked by Basic and by the
    tracker without compensation, with OU and with the direction table (trk/body.h)."""
    cfg, k, person, sim_path, radio, seeds = a
    ss = _ssite(sim_path)
    site, _ = _tsite(Path(sim_path))
    out = []
    for rep in seeds:
        truth, meas = windowed(ss, person, radio, seed=5000 + 17 * k + rep)
        T = len(meas)
        for n in (1, 2, 3):
            for combo in combinations(range(len(person.tags)), n):
                m = [[w[s] for s in combo] for w in meas]
                m = [x[0] if len(x) == 1 else x for x in m]
                est = {"Basic|none": run_basic(site, m, T)}
                for label, model, calib in TAG_COMPS:
                    body = libtrack.Body([(person.tags[s].id, person.tags[s].mount) for s in combo],
                                         model=model, calibrate=calib)
                    rt, sm = run_viterbi(site, m, T, max_paths=cfg.mp, lag=cfg.lag, body=body)
                    est[f"Viterbi-RT|{label}"], est[f"Viterbi|{label}"] = rt, sm
                out.append((str(n), rep, {mm: errors(e, truth) for mm, e in est.items()}))
    return out


def part_tags(cfg, sim_path, simsite, setup):
    mounts = TAG_MOUNTS
    people = trajectories(simsite, cfg.n_traj, cfg.length_m, cfg.speed, mounts=mounts)
    radio = sim.Radio(noise_db=4.0, body_scale=1.0, quant_db=1.0, rss_max_dbm=0.0,
                      sensitivity_dbm=-95.0, rate_hz=10.0)
    jobs = [(cfg, k, p, sim_path, radio, list(range(cfg.reps))) for k, p in enumerate(people)]
    res = _pool(_map(cfg, job_tags, jobs), lambda it: ((it[0],), it[2]))
    what = ("Tags on chest, back and right wrist, body loss from trk-sim's parametric "
            f"model (A_max 12 / 12 / 6 dB, towards the AP's real direction from the walker's "
            f"true heading), noise {radio.noise_db:g} dB per packet, 10 packets/s averaged per "
            "1 s like trackd, all 57 APs, the site's own model. 1 and 2 tags pool every "
            "combination (as the seed averages them). Every variant tracks the same windows. "
            "Compensation through trk/body.h (libtrack.Body, called as trackd does): *none* = "
            "no model, no offset (bit for bit the plain tracker); *offset only* = the calibration "
            "offset below without an orientation term; *OU* = eq. 3.8 with the "
            "library's default range; *table* = trackd's per-mount direction table "
            "(parametric default, zero mean per row). OU and table add each tag's calibration "
            "offset of sec. 3.6.2.2 (the parametric model's mean over a full rotation at "
            "elevation 0: -5.09 dB chest/back, -2.55 dB wrist). The heading is the tracker's "
            "own RT estimate (eq. 3.5/3.6), never the truth. Basic has no compensation: "
            "trk/baseline.h has no hook and no heading. " + setup)
    md = [_header(cfg, "Table 3.1 equivalent: 1 / 2 / 3 tags, no compensation", what)]
    md.append("| tags | Basic mu / sigma / 50th / 95th [m] | Viterbi-RT | Viterbi | "
              "Viterbi vs 1 tag (mu) [%] | seed (mu) [m] |")
    md.append("|---|---:|---:|---:|---:|---:|")
    rows = {}
    for n in ("1", "2", "3"):
        d = res.get((n,))
        if d:
            rows[n] = {key: stats(e) for key, e in d.items()}
    base = rows.get("1", {}).get("Viterbi|none", (math.nan,))[0]
    for n, s in rows.items():
        cols = [s["Basic|none"], s["Viterbi-RT|none"], s["Viterbi|none"]]
        md.append(f"| {n} | " + " | ".join(" / ".join(_f2(v) for v in c) for c in cols)
                  + f" | {_f1(100 * (1 - s['Viterbi|none'][0] / base))} | "
                  + f"{_f2(SEED_T31.get(n))} |")
    (cfg.out / "table_3_1.md").write_text("\n".join(md) + "\n")

    md = [_header(cfg, "Table 3.2 equivalent: 1 / 2 / 3 tags with body-shadowing compensation",
                  what)]
    md.append("| tags | compensation | Viterbi-RT mu / sigma / 50th / 95th [m] | Viterbi [m] | "
              "Viterbi vs none (mu) [%] | Viterbi vs 1 tag none (mu) [%] |")
    md.append("|---|---|---:|---:|---:|---:|")
    for n, s in rows.items():
        for label, _, _ in TAG_COMPS:
            v, rt = s[f"Viterbi|{label}"], s[f"Viterbi-RT|{label}"]
            md.append(f"| {n} | {label} | " + " / ".join(_f2(x) for x in rt) + " | "
                      + " / ".join(_f2(x) for x in v) + " | "
                      + f"{_f1(100 * (1 - v[0] / s['Viterbi|none'][0]))} | "
                      + f"{_f1(100 * (1 - v[0] / base))} |")
    md.append(f"\nSeed (tables 3.1 / 3.2): 1 -> 3 tags {SEED_T31['1']:.2f} -> "
              f"{SEED_T31['3']:.2f} m mean (-31.1 %); 3 tags with compensation "
              f"{SEED_T32_COMP:.2f} m.")
    (cfg.out / "table_3_2.md").write_text("\n".join(md) + "\n")
    return res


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


# -- main -----------------------------------------------------------------------------------
ALL_PARTS = ("noise", "grid", "mp", "semantic", "model", "lag", "nstrongest", "proto",
             "realistic", "tags", "real", "floors")


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="trk-study", description=__doc__.split("\n\n")[0])
    p.add_argument("--site-json", default=str(build.REPO / "examples" / "office" / "office.json"),
                   help="site JSON to study (examples/office/office.json)")
    p.add_argument("--out", help="where the markdown tables and PNG figures go (docs/eval; "
                                 "with --quick <build>/study/quick, so docs keep the full run)")
    p.add_argument("--work", help="work dir for compiled sites (default <build>/study)")
    p.add_argument("--reps", type=int, help="repetitions (seeds) per setting (2; quick 1)")
    p.add_argument("--jobs", type=int, default=2, help="worker processes (2)")
    p.add_argument("--parts", default=",".join(ALL_PARTS),
                   help="comma list of " + ", ".join(ALL_PARTS))
    p.add_argument("--tracker", action="append", default=[], metavar="KEY=VALUE",
                   help="real part: a trackd tracker: setting (docs/config.md), repeatable")
    p.add_argument("--aggregator", action="append", default=[], metavar="KEY=VALUE",
                   help="real part: a trackd aggregator: setting (combine=mean|max_per_packet, "
                        "packet_gap=S; docs/config.md), repeatable")
    p.add_argument("--quick", action="store_true",
                   help="2 short trajectories, 10 APs, noise 0 and 10 dB, 1 repetition")
    return p


def main(argv: Optional[List[str]] = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    args = build_parser().parse_args(argv)
    args.command = "trk-study " + " ".join(shlex.quote(a) for a in argv)
    args.parts = [s.strip() for s in args.parts.split(",") if s.strip()]
    bad = [s for s in args.parts if s not in ALL_PARTS]
    if bad:
        print(f"trk-study: unknown part(s) {', '.join(bad)}", file=sys.stderr)
        return 2
    args.work = args.work or str(build.build_dir() / "study")
    if not args.out:
        args.out = str(Path(args.work) / "quick" if args.quick else build.REPO / "docs" / "eval")
    cfg = Config(args)
    cfg.out.mkdir(parents=True, exist_ok=True)
    cfg.work.mkdir(parents=True, exist_ok=True)
    t0 = time.time()
    try:
        sim_path = compile_site(cfg, "office_dp_c1")
        sites = {"grid": {}, "models": {}}
        if "grid" in cfg.parts:
            for cell in ((1.0, 2.0) if cfg.quick else (0.5, 1.0, 2.0)):
                sites["grid"][cell] = compile_site(cfg, f"office_dp_c{cell:g}", cell=cell)
        simsite = sitelib.Site.load(sim_path)
        if "model" in cfg.parts or "realistic" in cfg.parts:
            for m in MODELS_TRACK:
                path = compile_site(cfg, f"office_{m}_c1", model=m)
                sites["models"][m] = (path, calib_shift(simsite, path) if m != simsite.model else 0.0)
        if "semantic" in cfg.parts:
            sites["walls"] = compile_site(cfg, "office_dp_c1_v20", vmax=20.0)
    except (RuntimeError, build.MissingBuild) as e:
        print(f"trk-study: {e}", file=sys.stderr)
        return 2
    people = trajectories(simsite, cfg.n_traj, cfg.length_m, cfg.speed)
    lens = [float(np.sum(np.hypot(np.diff(p.x), np.diff(p.y)))) for p in people]
    setup = (f"Site {cfg.site_json.name} ({simsite.n_cells} cells of 1 m, {simsite.n_aps} APs, "
             f"model {simsite.model}); {len(people)} trajectories of {np.mean(lens):.1f} m at "
             f"{cfg.speed} m/s (seeded random walks through doors, starting in "
             f"{', '.join(START_ROOMS[:len(people)])}); {cfg.reps} repetition(s) per setting; "
             f"PF/PFS with {cfg.particles} particles (the seed used as many as MP = 1000).")
    traj_md = [_header(cfg, "Trajectories", setup), "| trajectory | length [m] | duration [s] | rooms visited |",
               "|---|---:|---:|---|"]
    for p, L in zip(people, lens):
        traj_md.append(f"| {p.name} | {L:.1f} | {p.duration:.0f} | {' > '.join(rooms_visited(simsite, p))} |")
    if any(p not in ("real", "floors") for p in cfg.parts):  # those two use no office walk
        (cfg.out / "trajectories.md").write_text("\n".join(traj_md) + "\n")
    summary = {}
    if "noise" in cfg.parts:
        summary["noise"] = part_noise(cfg, people, sim_path, setup)
        print(f"trk-study: noise study done ({time.time() - t0:.0f} s)", flush=True)
    if any(p in cfg.parts for p in ("grid", "mp", "semantic", "model", "lag", "nstrongest")):
        part_sens(cfg, people, sim_path, setup, sites)
        print(f"trk-study: sensitivity done ({time.time() - t0:.0f} s)", flush=True)
    if "proto" in cfg.parts:
        part_proto(cfg, people, sim_path, setup)
        print(f"trk-study: prototype done ({time.time() - t0:.0f} s)", flush=True)
    if "realistic" in cfg.parts:
        part_realistic(cfg, sim_path, sites, simsite, setup)
        print(f"trk-study: realistic mode done ({time.time() - t0:.0f} s)", flush=True)
    if "tags" in cfg.parts:
        part_tags(cfg, sim_path, simsite, setup)
        print(f"trk-study: tags study done ({time.time() - t0:.0f} s)", flush=True)
    if "real" in cfg.parts:
        try:
            realeval.write(cfg.out, cfg.work / "real", cfg.quick,
                           real.parse_tracker_opts(args.tracker), cfg.command,
                           aggregator=real.parse_tracker_opts(args.aggregator, "--aggregator"))
        except (ValueError, RuntimeError, build.MissingBuild) as e:
            print(f"trk-study: real part: {e}", file=sys.stderr)
            return 2
        print(f"trk-study: real data done ({time.time() - t0:.0f} s)", flush=True)
    if "floors" in cfg.parts:
        try:
            floorstudy.write(cfg.out, cfg.work / "floors", cfg.quick, cfg.command)
        except (ValueError, RuntimeError, build.MissingBuild) as e:
            print(f"trk-study: floors part: {e}", file=sys.stderr)
            return 2
        print(f"trk-study: floors done ({time.time() - t0:.0f} s)", flush=True)
    if summary:   # table 2.2 numbers (machine-readable); partial runs leave it alone
        (cfg.out / "summary.json").write_text(json.dumps(
            {"command": cfg.command, "seconds": round(time.time() - t0, 1), **summary}, indent=1))
    print(f"trk-study: wrote {cfg.out} in {time.time() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
