"""The flat_ble survey map combined as trackd combines the receiver modules.

survey.csv (and examples/flat_ble/survey_calib.csv) holds, per survey point and anchor, the
mean of every reading of both modules while the robot was at the point: what trackd's
aggregator gives with `combine: mean` over the point's time span. Under `combine:
max_per_packet` a window's RSS is the mean of each advertising event's strongest reading,
a few dB stronger than that; a survey map meant for those windows must be measured the same
way, as a user's survey through their own gateway would be. This module lets the product do
it: each calibration drive is replayed by the real trackd with 50-ms windows (at most one
advertising event of an anchor per window, at ~3 events/s; a packet split by a window
boundary is merged into the earlier window during the grace), and each survey row's value is
the mean of that anchor's windows within the point's [t_start, t_end]. Rows with no window
keep no value (as rows with n = 0 in survey.csv).
"""
from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import Dict, List, Tuple

from . import real

WINDOW_S = 0.05


def _windows(work: Path, session: str, aggregator: Dict[str, str]) -> List[Tuple[float, Dict[int, float]]]:
    log = real.DATA_DIR / "data" / f"{session}.csv"
    conf = work / f"survey-{session}.yaml"
    agg = dict(aggregator, window=WINDOW_S, grace=2 * WINDOW_S)
    conf.write_text(real.trackd_config(log, {}, 0.0, agg))
    p = real._run([real._tool("daemon", "trackd", "trackd"), "-c", conf, "--replay", log])
    out = []
    for ln in p.stdout.splitlines():
        o = json.loads(ln)
        if o["class"] == "MEASUREMENT" and o["tags"][0]["aps"]:
            out.append((float(o["t"]), {int(a): float(r) for a, r in o["tags"][0]["aps"]}))
    return out


def survey_site(work: Path, aggregator: Dict[str, str]) -> Path:
    """A site JSON like flat_survey.json whose survey CSV (survey_csv(json)) is measured
    through trackd with these aggregator settings (written into work; returns its path)."""
    out = survey_site_path(work, aggregator)
    wins = {s: _windows(work, s, aggregator) for s in real.CALIB}
    rows = []
    for r in csv.DictReader(open(real.DATA_DIR / "data" / "survey.csv", newline="")):
        if r["session"] not in real.CALIB:
            continue
        a, t0, t1 = int(r["anchor"]), float(r["t_start"]), float(r["t_end"])
        v = [m[a] for t, m in wins[r["session"]] if t0 - WINDOW_S / 2 <= t <= t1 + WINDOW_S / 2 and a in m]
        if v:
            rows.append([r["x"], r["y"], 0, a, f"{sum(v) / len(v):.2f}"])
    csv_path = out.parent / f"survey_calib.{out.stem.split('.', 1)[1]}.csv"
    with open(csv_path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["x", "y", "floor", "ap", "rss_dbm"])
        w.writerows(rows)
    site = json.loads((real.DATA_DIR / "flat_survey.json").read_text())
    site["survey"] = {"csv": csv_path.name}
    out.write_text(json.dumps(site, indent=1) + "\n")
    return out


def survey_site_path(work: Path, aggregator: Dict[str, str]) -> Path:
    """Where survey_site() writes the site JSON of these settings."""
    return work / f"flat_survey.{aggregator.get('combine', 'default')}.json"


def survey_csv(site_json: Path) -> Path:
    """The survey CSV a site JSON of survey_site() names."""
    return site_json.parent / json.loads(site_json.read_text())["survey"]["csv"]
