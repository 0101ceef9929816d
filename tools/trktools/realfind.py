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
* packet rate: advertising events per second and anchor (sim: --rate 10);
* module hearing: the share of events both modules heard; the module difference's spread
  within one standstill (noise) and across standstills (per-module spatial effects);
* the map deviation's spatial correlation: the correlation of survey - model residuals of
  one anchor at survey point pairs by distance.

Every measurement takes a Data (logs, survey rows): Data.real() is the recording; simcheck.py
builds the same from trk-sim runs of the calibration drives, so both are measured alike.
"""
from __future__ import annotations

import csv
import math
from collections import defaultdict
from pathlib import Path
from dataclasses import dataclass
from typing import Dict, List, Optional, Tuple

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


@dataclass
class Data:
    """Per session the log arrays (t, ap, rx, rss), and the survey rows of the sessions
    (dicts with session, anchor, x, y, z, rss_dbm, n as in survey.csv)."""
    logs: Dict[str, Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]
    survey: List[dict]

    @classmethod
    def real(cls) -> "Data":
        rows = [r for r in csv.DictReader(open(DATA_DIR / "data" / "survey.csv", newline=""))
                if r["session"] in CALIB]
        return cls({s: _log(s) for s in CALIB}, rows)


_REAL: Optional[Data] = None


def _data(d: Optional[Data]) -> Data:
    global _REAL
    if d is not None:
        return d
    if _REAL is None:
        _REAL = Data.real()
    return _REAL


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


def noise(data: Optional[Data] = None) -> Dict[str, float]:
    logs = _data(data).logs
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


def module_offsets(data: Optional[Data] = None) -> Dict[int, Tuple[float, float, int]]:
    """Per anchor: mean and sd of module 1 - module 2 on the same event, pairs."""
    diffs: Dict[int, List[float]] = defaultdict(list)
    for s, (t, ap, rx, rss) in _data(data).logs.items():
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


def event_rate(data: Optional[Data] = None) -> float:
    """Advertising events per second and anchor (module pairs counted once), calib1-4."""
    ev, dur = 0, 0.0
    for s, (t, ap, rx, _) in _data(data).logs.items():
        dur += (t[-1] - t[0]) * len(np.unique(ap))
        for a in np.unique(ap):
            ta = t[ap == a]
            ev += 1 + int(np.sum(np.diff(ta) > 0.003))
    return ev / dur


def _residuals(model_site: Path, data: Optional[Data]) -> Dict[int, np.ndarray]:
    """Per anchor rows (x, y, survey RSS - model RSS, session index) at survey points with
    n >= 3."""
    s = sitelib.Site.load(model_site)
    index = {a["id"]: i for i, a in enumerate(s.aps)}
    res: Dict[int, List[Tuple[float, float, float, int]]] = defaultdict(list)
    for r in _data(data).survey:
        if int(r["n"]) < 3:
            continue
        a = int(r["anchor"])
        m = s.model_rss(index[a], float(r["x"]), float(r["y"]), float(r["z"]), 0)
        res[a].append((float(r["x"]), float(r["y"]), float(r["rss_dbm"]) - m, CALIB.index(r["session"])))
    return {a: np.array(v) for a, v in sorted(res.items())}


def session_correlation(model_site: Path, data: Optional[Data] = None, near_m: float = 0.3
                        ) -> Tuple[float, float]:
    """Correlation of one anchor's residuals (after its mean) at point pairs closer than
    near_m: (same calibration drive, different drives). What the drives do not share
    changed between them (people, doors, the tag's orientation): a survey cannot learn it."""
    acc, cnt = np.zeros(2), np.zeros(2)
    for v in _residuals(model_site, data).values():
        r = v[:, 2] - v[:, 2].mean()
        iu = np.triu_indices(len(r), 1)
        near = np.hypot(v[:, 0][:, None] - v[:, 0][None], v[:, 1][:, None] - v[:, 1][None])[iu] < near_m
        same = (v[:, 3][:, None] == v[:, 3][None])[iu]
        prod = (r[:, None] * r[None] / r.var())[iu]
        for k, sel in enumerate((near & same, near & ~same)):
            acc[k] += prod[sel].sum()
            cnt[k] += sel.sum()
    return float(acc[0] / max(cnt[0], 1)), float(acc[1] / max(cnt[1], 1))


def survey_vs_model(model_site: Path, data: Optional[Data] = None) -> Dict[int, Tuple[float, float, int]]:
    """Per anchor: mean and sd of survey RSS - model RSS at survey points with n >= 3."""
    return {a: (float(np.mean(v[:, 2])), float(np.std(v[:, 2])), len(v))
            for a, v in _residuals(model_site, data).items()}


CORR_BINS = (0.0, 0.25, 0.5, 1.0, 1.5, 2.0, 3.0)


def field_correlation(model_site: Path, data: Optional[Data] = None) -> List[float]:
    """Correlation of one anchor's survey - model residuals (after its mean) at point pairs
    whose distance falls in each bin of CORR_BINS, pooled over the anchors."""
    acc = np.zeros(len(CORR_BINS) - 1)
    cnt = np.zeros(len(CORR_BINS) - 1)
    for v in _residuals(model_site, data).values():
        r = v[:, 2] - v[:, 2].mean()
        iu = np.triu_indices(len(r), 1)
        d = np.hypot(v[:, 0][:, None] - v[:, 0][None], v[:, 1][:, None] - v[:, 1][None])[iu]
        prod = (r[:, None] * r[None] / r.var())[iu]
        b = np.digitize(d, CORR_BINS) - 1
        for k in range(len(acc)):
            acc[k] += prod[b == k].sum()
            cnt[k] += np.sum(b == k)
    return [float(a / max(c, 1)) for a, c in zip(acc, cnt)]


def module_hearing(data: Optional[Data] = None) -> Dict[str, float]:
    """Events (rows of one anchor <= 5 ms from the event's first) heard by both modules [%],
    and the module 1 - module 2 difference's sd within one standstill (median) and the sd
    over the standstills of its mean per standstill (median over the anchors)."""
    d = _data(data)
    both = total = 0
    for t, ap, rx, _ in d.logs.values():
        for a in np.unique(ap):
            ta, ra = t[ap == a], rx[ap == a]
            start = np.concatenate([[True], np.diff(ta) > 0.005])
            ev = np.cumsum(start)
            mods = np.zeros((ev[-1] + 1, 2), bool)
            mods[ev, ra - 1] = True
            both += int(np.sum(mods[1:].all(axis=1)))
            total += int(ev[-1])
    within, means = [], defaultdict(list)
    for sess, t0, t1, _, _ in _standstills():
        t, ap, rx, rss = d.logs[sess]
        sel = (t >= t0) & (t <= t1)
        for a in np.unique(ap[sel]):
            i = np.nonzero(sel & (ap == a))[0]
            pair = (np.diff(t[i]) <= 0.003) & (rx[i][:-1] != rx[i][1:])
            dd = np.where(rx[i][:-1] == 1, rss[i][:-1] - rss[i][1:], rss[i][1:] - rss[i][:-1])[pair]
            if len(dd) >= 5:
                within.append(float(np.std(dd, ddof=1)))
                means[int(a)].append(float(np.mean(dd)))
    return {"both_pct": 100.0 * both / max(total, 1), "diff_within_sd": float(np.median(within)),
            "diff_across_sd": float(np.median([np.std(v, ddof=1) for v in means.values() if len(v) > 2]))}
