"""Where the flat_ble recording and the simulator's assumptions (sim.py) disagree, measured on
the calibration drives only (examples/flat_ble/data: calib1-4 logs and their survey points).

* per-packet noise: std of the raw readings of one anchor and one receiver module while the
  robot stands still (survey points of >= 3 s, n_samples >= 9);
* averaged noise: std of 1-s window means (both modules pooled, as trackd's aggregator does)
  at the same standstills, against what independent per-packet noise would give
  (per-packet std / sqrt(readings per window));
* module offsets: module 1 - module 2 on the same advertising event (<= 3 ms apart);
* the model-only map: survey RSS minus the site model's RSS (trk_site_model_rss() of the
  compiled model-only site) at the survey points: its mean per anchor is the tag's transmit
  level + anchor offset the model does not know, its spread what a room/local deviation
  would have to explain;
* packet rate: advertising events per second and anchor (sim: --rate 10).
"""
from __future__ import annotations

import csv
import math
from collections import defaultdict
from pathlib import Path
from typing import Dict, List, Tuple

import numpy as np

from . import sitelib
from .real import CALIB, DATA_DIR


def _log(session: str):
    rows = list(csv.DictReader(open(DATA_DIR / "data" / f"{session}.csv", newline="")))
    t = np.array([float(r["t"]) for r in rows])
    ap = np.array([int(r["ap"]) for r in rows])
    rx = np.array([int(r["rx"]) for r in rows])
    rss = np.array([float(r["rssi"]) for r in rows])
    return t, ap, rx, rss


def _standstills() -> List[Tuple[str, float, float, float, float]]:
    """(session, t_start, t_end, x, y) of the survey points of >= 3 s standstill."""
    seen, out = set(), []
    for r in csv.DictReader(open(DATA_DIR / "data" / "survey.csv", newline="")):
        key = (r["session"], r["point"])
        if r["session"] in CALIB and int(r["n_samples"]) >= 9 and key not in seen:
            seen.add(key)
            out.append((r["session"], float(r["t_start"]), float(r["t_end"]), float(r["x"]),
                        float(r["y"])))
    return out


def noise() -> Dict[str, float]:
    logs = {s: _log(s) for s in CALIB}
    pkt_std, win_std, win_pred, n_per_win = [], [], [], []
    for sess, t0, t1, _, _ in _standstills():
        t, ap, rx, rss = logs[sess]
        sel = (t >= t0) & (t <= t1)
        for a in np.unique(ap[sel]):
            mod_std = []
            for m in (1, 2):
                v = rss[sel & (ap == a) & (rx == m)]
                if len(v) >= 5:
                    mod_std.append(float(np.std(v, ddof=1)))
            pkt_std += mod_std
            both = sel & (ap == a)
            wins = np.floor(t[both]).astype(int)
            means = [rss[both][wins == w].mean() for w in np.unique(wins)
                     if np.sum(wins == w) >= 2 and w >= t0 and w + 1 <= t1]
            if len(means) >= 3 and mod_std:
                win_std.append(float(np.std(means, ddof=1)))
                k = len(rss[both]) / max(1, len(np.unique(wins)))
                n_per_win.append(k)
                # Independent noise of the module's own spread (its offset cancels as long
                # as both modules are in every window).
                win_pred.append(float(np.mean(mod_std)) / math.sqrt(k))
    return {"points": len(_standstills()), "pkt_std_median": float(np.median(pkt_std)),
            "pkt_std_p90": float(np.percentile(pkt_std, 90)), "n_pkt": len(pkt_std),
            "win_std_median": float(np.median(win_std)), "win_pred_median": float(np.median(win_pred)),
            "per_window_median": float(np.median(n_per_win)), "n_win": len(win_std)}


def module_offsets() -> Dict[int, Tuple[float, float, int]]:
    """Per anchor: mean and sd of module 1 - module 2 on the same event, pairs."""
    diffs: Dict[int, List[float]] = defaultdict(list)
    for s in CALIB:
        t, ap, rx, rss = _log(s)
        last: Dict[int, int] = {}
        for i in range(len(t)):
            j = last.get(int(ap[i]))
            if j is not None and t[i] - t[j] <= 0.003 and rx[i] != rx[j]:
                d = rss[i] - rss[j]
                diffs[int(ap[i])].append(float(d if rx[i] == 1 else -d))
                last.pop(int(ap[i]))
                continue
            last[int(ap[i])] = i
    return {a: (float(np.mean(v)), float(np.std(v)), len(v)) for a, v in sorted(diffs.items())}


def event_rate() -> float:
    """Advertising events per second and anchor (module pairs counted once), calib1-4."""
    ev, dur = 0, 0.0
    for s in CALIB:
        t, ap, rx, _ = _log(s)
        dur += (t[-1] - t[0]) * len(np.unique(ap))
        for a in np.unique(ap):
            ta = t[ap == a]
            ev += 1 + int(np.sum(np.diff(ta) > 0.003))
    return ev / dur


def survey_vs_model(model_site: Path) -> Dict[int, Tuple[float, float, int]]:
    """Per anchor: mean and sd of survey RSS - model RSS at survey points with n >= 3."""
    s = sitelib.Site.load(model_site)
    index = {a["id"]: i for i, a in enumerate(s.aps)}
    res: Dict[int, List[float]] = defaultdict(list)
    for r in csv.DictReader(open(DATA_DIR / "data" / "survey.csv", newline="")):
        if r["session"] not in CALIB or int(r["n"]) < 3:
            continue
        a = int(r["anchor"])
        m = s.model_rss(index[a], float(r["x"]), float(r["y"]), float(r["z"]), 0)
        res[a].append(float(r["rss_dbm"]) - m)
    return {a: (float(np.mean(v)), float(np.std(v)), len(v)) for a, v in sorted(res.items())}


def markdown(model_site: Path) -> List[str]:
    nz = noise()
    mo = module_offsets()
    sv = survey_vs_model(model_site)
    rate = event_rate()
    ratio = nz["win_std_median"] / nz["win_pred_median"]
    avg_note = ("averaging helps less than independent noise would: readings of one window "
                "are correlated (same spot, same BLE channel, which modules heard it)"
                if ratio > 1.25 else "close to independent per-packet noise")
    allres = [v for v in sv.values()]
    mean_off = float(np.mean([v[0] for v in allres]))
    spread = float(np.sqrt(np.mean([v[1] ** 2 for v in allres])))
    out = [
        "## Real data against the simulator's assumptions",
        "",
        "Measured on the calibration drives only (`trktools.realfind`; the survey's standstill "
        f"points: {nz['points']} points of >= 3 s), against trk-sim's defaults "
        "(docs/tools.md, trk-sim).",
        "",
        "| quantity | real (calib1-4) | trk-sim default | consequence |",
        "|---|---|---|---|",
        f"| per-packet noise, one anchor and module at a standstill | median std "
        f"{nz['pkt_std_median']:.1f} dB (p90 {nz['pkt_std_p90']:.1f}; {nz['n_pkt']} anchor-module "
        "series) | `--noise-db 4`, independent per packet | about the same level |",
        f"| noise of the 1-s window mean (both modules, as trackd averages) | median std "
        f"{nz['win_std_median']:.1f} dB with {nz['per_window_median']:.1f} readings per window; "
        f"independent per-packet noise would give {nz['win_pred_median']:.1f} dB (ratio "
        f"{ratio:.2f}) | 4 dB / sqrt(10) = 1.3 dB | {avg_note} |",
        "| receiver modules | module 1 - module 2 on the same event: "
        + ", ".join(f"anchor {a} {m:+.1f} dB (sd {sd:.1f})" for a, (m, sd, _) in mo.items())
        + " | one receiver per AP; `--ap-offset-db 0` | the window mean depends on which "
        "modules heard the packet: a per-module offset that changes from window to window |",
        f"| packet rate | {rate:.1f} advertising events/s per anchor (x 2 modules) | `--rate 10` "
        "per tag | fewer readings per window |",
        "| tag level + anchor offset vs the model default (tx 0 dBm, PL0 40.05 dB, gamma 2, "
        "drywall faces) | survey - model mean per anchor: "
        + ", ".join(f"{a}: {m:+.1f}" for a, (m, _, _) in sv.items())
        + f" dB (mean {mean_off:+.1f}) | `--device-offset-db 0`, `--ap-offset-db 0` | a "
        "model-only map is off by this much before calibration; the self-calibration's "
        "tag shift (map c) is the same correction |",
        "| spread of survey - model after the anchor's mean | per anchor "
        + ", ".join(f"{a}: {sd:.1f}" for a, (_, sd, _) in sv.items())
        + f" dB (rms {spread:.1f}) | `--room-dev-db 0 --local-dev-db 0` (the realistic study "
        "used 3 / 2) | furniture, the person/robot and wall losses the plan does not know: "
        "larger than the simulator's deviations |",
        "",
    ]
    return out
