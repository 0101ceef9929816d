"""Real-data evaluation on the flat_ble recording (examples/flat_ble/): docs/eval/real.md.

Everything goes through the product's own paths, as a user with their own building would:
the site JSONs made by examples/flat_ble/make_site.py are compiled by `track-site`; each
run's CSV log is replayed by the real `trackd --replay run.csv` (the CSV import: the log's
own clock), whose aggregator gives the 1-s MEASUREMENT windows and whose tracker gives the
Viterbi positions; Basic and WLS are libtrack's baselines through the bindings on those same
windows; KF / PF / PFS are the reference filters (filters.py) on them; kNN is the reference
fingerprinting on the survey points. Self-calibration and learning are `track-learn calib` /
`track-learn learn` on the calibration drives' logs (RSS only, no positions), then applied to
the test runs (the tag's offset in trackd's config, the learned site file). Nothing is
trained on a run it is tested on: the survey and the learning use calib1-4 only; the tests
are the robot run and the walk.

Tracker settings go to trackd's `tracker:` section (`--tracker max_paths=300 --tracker
lag=5`), so a new tracker is judged by rerunning `trk-study --parts real`.
"""
from __future__ import annotations

import csv
import json
import math
import re
import subprocess
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import build, filters, libtrack
from . import eval as tev

DATA_DIR = build.REPO / "examples" / "flat_ble"
RUNS = ("robot", "walk")
CALIB = ("calib1", "calib2", "calib3", "calib4")
TAG = "0x0001"               # the dataset's tag id 1 (a short address in the csv adapter)
# Truth rows further apart than this are a gap (robot: rows dropped by the author, up to
# 20 s; walk: UWB fixes missing at the turn-arounds): positions inside are not scored.
MAX_TRUTH_GAP_S = {"robot": 0.7, "walk": 2.0}
# Reference filters' RSS noise [dB]: the residual sd of the log-distance fits of the survey
# (4.5-6.8 dB per anchor, calibration data; dataset README) -- not tuned on the test runs.
FILTER_NOISE_DB = 6.0
KNN_K = 3
# trackd's aggregator.combine default (docs/config.md; test_combine_replay.py checks it): the
# harness builds the survey map for the combination in force.
DEFAULT_COMBINE = "mean"
METHODS = ("Viterbi-RT", "Viterbi", "Basic", "WLS", "KF", "PF", "PFS")


# -- tools --------------------------------------------------------------------------------
def _tool(*parts: str) -> Path:
    return build.need(build.artefact(*parts), parts[-1])


def _run(cmd: Sequence[str], ok=(0,)) -> subprocess.CompletedProcess:
    p = subprocess.run([str(c) for c in cmd], capture_output=True, text=True)
    if p.returncode not in ok:
        raise RuntimeError(f"{' '.join(map(str, cmd))} exited with {p.returncode}: {p.stderr.strip()}")
    return p


def compile_site(work: Path, json_name: str, cell: float) -> Path:
    out = work / f"{Path(json_name).stem}_c{cell:g}.site"
    _run([_tool("daemon", "track-site", "track-site"), "compile", DATA_DIR / json_name, "-o", out,
          "--cell", f"{cell:g}"])
    return out


# -- module combination (two receiver modules per anchor, column rx) -----------------------
def module_csv(work: Path, run: str, mode: str) -> Path:
    """The run's log for one way of combining the two modules: `mean` (every row: trackd's
    aggregator averages both modules per window), `rx1` / `rx2` (one module only), `max`
    (per anchor and advertising event -- rows of one anchor at most 3 ms apart -- only the
    stronger module's row)."""
    src = DATA_DIR / "data" / f"{run}.csv"
    if mode == "mean":
        return src
    out = work / f"{run}.{mode}.csv"
    rows = list(csv.DictReader(open(src, newline="")))
    if mode in ("rx1", "rx2"):
        keep = [r for r in rows if r["rx"] == mode[2]]
    elif mode == "max":
        keep, last = [], {}
        for r in rows:
            i = last.pop(r["ap"], None)
            if i is not None and float(r["t"]) - float(keep[i]["t"]) <= 0.003 and keep[i]["rx"] != r["rx"]:
                if float(r["rssi"]) > float(keep[i]["rssi"]):
                    # the stronger reading at the event's first time: rows stay in time order
                    keep[i] = dict(r, t=keep[i]["t"])
                continue
            last[r["ap"]] = len(keep)
            keep.append(r)
    else:
        raise ValueError(f"unknown module mode {mode!r} (mean, rx1, rx2, max)")
    with open(out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["t", "ap", "tag", "rssi", "rx"], lineterminator="\n")
        w.writeheader()
        w.writerows(keep)
    return out


# -- trackd -------------------------------------------------------------------------------
def trackd_config(log: Path, tracker: Dict[str, str], offset_db: float = 0.0,
                  aggregator: Optional[Dict[str, str]] = None) -> str:
    """A config for replaying one run: one entity wearing the dataset's tag; offset_db is
    the tag's calibration offset (trackd subtracts it; it applies to tags with a body
    position, so the tag is declared `custom` with body_model none: offsets only);
    aggregator: further aggregator: settings (combine, packet_gap)."""
    tag = f"{{id: {TAG}}}" if offset_db == 0.0 else f"{{id: {TAG}, body: custom, offset: {offset_db:.3f}}}"
    lines = ["sources:", "  - name: replay", "    type: replay", f"    path: {json.dumps(str(log))}",
             "aggregator:"] + [f"  {k}: {v}" for k, v in dict({"window": 1.0}, **(aggregator or {})).items()]
    lines += ["entities:", "  - id: tag", f"    tags: [{tag}]", "silence_timeout: 30"]
    if tracker:
        lines.append("tracker:")
        lines += [f"  {k}: {v}" for k, v in tracker.items()]
    lines += ["output:", "  stdout: true", "  measurements: true", "log:", "  level: warning"]
    return "\n".join(lines) + "\n"


def run_trackd(work: Path, log: Path, site: Path, tracker: Dict[str, str], offset_db: float = 0.0,
               tag: str = "", aggregator: Optional[Dict[str, str]] = None
               ) -> Tuple[List[Tuple[float, Dict[int, float]]], List[dict]]:
    """(measurements [(t, {ap: mean RSS})], POSITION objects) of trackd replaying the log."""
    conf = work / f"trackd{tag}.yaml"
    conf.write_text(trackd_config(log, tracker, offset_db, aggregator))
    p = _run([_tool("daemon", "trackd", "trackd"), "-c", conf, "--site", site, "--replay", log])
    meas, pos = [], []
    for ln in p.stdout.splitlines():
        o = json.loads(ln)
        if o["class"] == "MEASUREMENT":
            meas.append((float(o["t"]), {int(a): float(r) for a, r in o["tags"][0]["aps"]}))
        elif o["class"] == "POSITION":
            pos.append(o)
    return meas, pos


# -- self-calibration and learning (track-learn) on the calibration drives ------------------
def calib_captures(work: Path) -> List[Path]:
    """The calibration drives as captures (trk-capture import), each on its own clock.

    The logs' times are relative (each drive starts at 0) and track-learn pools the frames
    of all its inputs per tag on one time line, so four relative logs would be averaged
    into the same windows. Each drive is therefore imported with its own --t0 (a fictitious
    epoch, 10 000 s apart)."""
    from . import csvimport
    out = []
    for k, c in enumerate(CALIB):
        cap = work / f"{c}.trkcap"
        with open(cap, "w", encoding="utf-8", newline="\n") as f:
            csvimport.convert(str(DATA_DIR / "data" / f"{c}.csv"), f,
                              f"trk-capture import {c}.csv --t0 {1e9 + 1e4 * k:.0f}", 1e9 + 1e4 * k)
        out.append(cap)
    return out


def learn(work: Path, base_site: Path, caps: Sequence[Path],
          aggregator: Optional[Dict[str, str]] = None) -> Tuple[float, Path, str]:
    """(tag shift b [dB]: calibrated RSS = RSS + b, learned site, track-learn's summary) from
    the calibration drives' RSS alone (no positions); aggregator's combine / packet_gap go to
    track-learn too, so training windows are combined as the test windows are."""
    tl = _tool("daemon", "track-learn", "track-learn")
    agg = aggregator or {}
    inputs = [f"--{k.replace('_', '-')}={agg[k]}" for k in ("combine", "packet_gap") if k in agg]
    for c in caps:
        inputs += ["--capture", c]
    p = _run([tl, "calib", "--site", base_site] + inputs)
    row = next(csv.DictReader(p.stdout.splitlines()))
    shift = float(row["shift_db"])
    out = work / f"{base_site.stem}.{agg.get('combine', 'default')}.learned.site"
    # --force: every learned map is evaluated (the validation verdict is reported, not used).
    p = _run([tl, "learn", "--site", base_site, "-o", out, "--force"] + inputs)
    summary = "; ".join(ln for ln in p.stdout.splitlines()
                        if ln.startswith(("validation", "learning:", "data:", "combine:")))
    return shift, out, summary


# -- truth and scoring ---------------------------------------------------------------------
class RunTruth:
    """A run's truth rows; at(t) interpolates only inside gaps <= max_gap_s."""

    def __init__(self, run: str):
        rows = list(csv.DictReader(open(DATA_DIR / "data" / f"{run}.truth.csv", newline="")))
        self.t = np.array([float(r["t"]) for r in rows])
        self.x = np.array([float(r["x"]) for r in rows])
        self.y = np.array([float(r["y"]) for r in rows])
        self.max_gap = MAX_TRUTH_GAP_S[run]

    def at(self, t: float) -> Optional[Tuple[float, float]]:
        i = int(np.searchsorted(self.t, t))
        if i == 0 or i == len(self.t):
            return None
        if self.t[i] - self.t[i - 1] > self.max_gap:
            return None
        return float(np.interp(t, self.t, self.x)), float(np.interp(t, self.t, self.y))


def score(truth: RunTruth, zone_of, est: Sequence[Tuple[float, float, float]]) -> dict:
    """Mean / median / p95 [m] and zone accuracy [%] of (t, x, y) estimates."""
    errs, hits = [], []
    for t, x, y in est:
        if not (math.isfinite(x) and math.isfinite(y)):
            continue
        at = truth.at(t)
        if at is None:
            continue
        errs.append(math.hypot(x - at[0], y - at[1]))
        zt = zone_of(*at)
        if zt:
            hits.append(zone_of(x, y) == zt)
    s = tev.stats(errs, hits)
    return {"n": s["n"], "mean": s["mean"], "median": s["median"], "p95": s["p95"],
            "zone": s["room_acc"]}


# -- the algorithms on trackd's windows ------------------------------------------------------
def per_second(meas: List[Tuple[float, Dict[int, float]]]) -> Tuple[np.ndarray, List[Dict[int, float]]]:
    """Windows on a 1-s index from the first to the last (missing windows empty), as the
    reference filters step one update per second."""
    t0 = meas[0][0]
    n = int(round(meas[-1][0] - t0)) + 1
    ts = t0 + np.arange(n, dtype=float)
    seq: List[Dict[int, float]] = [{} for _ in range(n)]
    for t, m in meas:
        seq[int(round(t - t0))] = m
    return ts, seq


def shifted(seq: List[Dict[int, float]], b: float) -> List[Dict[int, float]]:
    return [{a: r + b for a, r in m.items()} for m in seq]


def algorithms(site_path: Path, ts: np.ndarray, seq: List[Dict[int, float]], positions: List[dict],
               seed: int, particles: int) -> Dict[str, List[Tuple[float, float, float]]]:
    """(t, x, y) per method: Viterbi from trackd, the rest on the same windows."""
    site = tev.tracker_site(site_path)
    mv = filters.MapView.of(site)
    out: Dict[str, List[Tuple[float, float, float]]] = {
        "Viterbi-RT": [(p["t"], p["x"], p["y"]) for p in positions if p["kind"] == "rt"],
        "Viterbi": [(p["t"], p["x"], p["y"]) for p in positions if p["kind"] == "smoothed"]}
    for name, fn in (("Basic", libtrack.basic), ("WLS", libtrack.wls)):
        est = []
        for t, m in zip(ts, seq):
            if not m:
                continue
            try:
                f = fn(site, m)
            except libtrack.TrkError:
                continue
            est.append((float(t), f.x, f.y))
        out[name] = est
    kf = filters.kalman(site, seq, FILTER_NOISE_DB)
    pr = filters.particle(site, seq, FILTER_NOISE_DB, n_particles=particles, seed=seed, mapview=mv)
    ps = filters.smooth(pr, mv)
    for name, arr in (("KF", kf), ("PF", pr.est), ("PFS", ps)):
        out[name] = [(float(t), float(a[0]), float(a[1])) for t, a in zip(ts, arr)]
    return out


def survey_points(path: Optional[Path] = None) -> Tuple[np.ndarray, np.ndarray, List[int]]:
    """Survey points of calib1-4 from a survey CSV `x,y,floor,ap,rss_dbm` (default the
    shipped survey_calib.csv): positions (n, 2), RSS (n, n_aps) with NaN where unheard."""
    pts: Dict[Tuple[str, str], Dict[int, float]] = {}
    for r in csv.DictReader(open(path or DATA_DIR / "survey_calib.csv", newline="")):
        pts.setdefault((r["x"], r["y"]), {})[int(r["ap"])] = float(r["rss_dbm"])
    aps = sorted({a for p in pts.values() for a in p})
    xy = np.array([(float(x), float(y)) for x, y in pts])
    rss = np.array([[p.get(a, np.nan) for a in aps] for p in pts.values()])
    return xy, rss, aps


def knn(ts: np.ndarray, seq: List[Dict[int, float]], k: int = KNN_K,
        missing_dbm: float = -100.0, survey: Optional[Path] = None) -> List[Tuple[float, float, float]]:
    """Weighted kNN fingerprinting on the survey points (reference method): Euclidean
    distance in dB over the heard anchors, unheard values taken as missing_dbm; weights
    1 / distance."""
    xy, rss, aps = survey_points(survey)
    ref = np.where(np.isfinite(rss), rss, missing_dbm)
    out = []
    for t, m in zip(ts, seq):
        if not m:
            continue
        cols = [i for i, a in enumerate(aps) if a in m]
        v = np.array([m[aps[i]] for i in cols])
        d = np.sqrt(np.sum((ref[:, cols] - v[None, :]) ** 2, axis=1))
        nn = np.argsort(d)[:k]
        w = 1.0 / np.maximum(d[nn], 1e-3)
        p = (xy[nn] * w[:, None]).sum(axis=0) / w.sum()
        out.append((float(t), float(p[0]), float(p[1])))
    return out


def zone_lookup(site_path: Path):
    """(x, y) -> zone name of the cell there ("" off the grid), from the compiled site."""
    from . import sitelib
    s = sitelib.Site.load(site_path)
    return lambda x, y: s.room_at(0, x, y)


_NUM = re.compile(r"^-?\d+(\.\d+)?$")


def parse_tracker_opts(opts: Sequence[str], flag: str = "--tracker") -> Dict[str, str]:
    """--tracker (or --aggregator) KEY=VALUE pairs for trackd's tracker: (aggregator:)
    section (docs/config.md)."""
    out = {}
    for o in opts:
        if "=" not in o:
            raise ValueError(f"{flag} {o}: expected KEY=VALUE (docs/config.md, {flag[2:]}:)")
        k, v = o.split("=", 1)
        v = v.strip()
        # numbers, booleans and bare words (rss_norm: sum) go in as YAML scalars; anything
        # else quoted
        plain = _NUM.match(v) or v in ("true", "false") or v.replace("_", "").isalnum()
        out[k.strip()] = v if plain else json.dumps(v)
    return out
