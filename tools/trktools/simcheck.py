"""trk-sim against the flat_ble recording: does a radio preset reproduce the real statistics,
and does the tracker fail in simulation as it fails on the real runs?

The simulation repeats the recording's geometry and timing: the calibration drives visit
their survey points at the survey's times (standing from t_start to t_end, straight between
points), the robot run and the walk follow their truth files; one trk-sim run of all six
(one building: the same fields, offsets and modules) on the model-only site flat.json. The
robot's tag has no body (mount none), the walk's is worn on the chest. Then

* the statistics of realfind.py are measured on the simulated calibration drives exactly as
  on the real ones (the simulated survey: per survey row the mean of its anchor's readings
  within the point's time span, as survey.csv);
* the simulated robot run and walk, written as the recording's CSV (`t,ap,tag,rssi,rx`, no
  sequence numbers), go through the same pipeline as the real ones: trackd on (a) a survey
  map of the simulated survey, (b) the model-only map, (c) the model with track-learn's
  calibration shift and learning on the simulated calibration drives.

    python -m trktools.simcheck [--radio ble-flat] [--seed 1] [--out FILE]
"""
from __future__ import annotations

import argparse
import csv
import json
import sys
from collections import defaultdict
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import build, csvimport, real, realfind, sim, simfield
from .sitelib import Site

RUN_MOUNT = {"robot": "none", "walk": "chest"}
SESSIONS = real.CALIB + real.RUNS


def _drive(session: str, tag: int) -> sim.Person:
    """A calibration drive through its survey points at the survey's times."""
    pts = {}
    for r in csv.DictReader(open(real.DATA_DIR / "data" / "survey.csv", newline="")):
        if r["session"] == session:
            pts[r["point"]] = (float(r["t_start"]), float(r["t_end"]), float(r["x"]), float(r["y"]))
    t, x, y, last = [], [], [], -1.0
    for t0, t1, px, py in sorted(pts.values()):
        t0 = max(t0, last + 1e-3)
        t1 = max(t1, t0)
        t += [t0, t1]
        x += [px, px]
        y += [py, py]
        last = t1
    return sim.Person(session, [sim.Tag(tag, "none")], 0, np.array(t), np.array(x), np.array(y))


def _run_person(run: str, tag: int) -> sim.Person:
    rows = list(csv.DictReader(open(real.DATA_DIR / "data" / f"{run}.truth.csv", newline="")))
    return sim.Person(run, [sim.Tag(tag, RUN_MOUNT[run])], 0, np.array([float(r["t"]) for r in rows]),
                      np.array([float(r["x"]) for r in rows]), np.array([float(r["y"]) for r in rows]))


def simulate(model_site: Path, radio: sim.Radio, seed: int) -> Dict[str, np.ndarray]:
    """Per session the simulated log as arrays (t, ap id, rx, rss), time-ordered."""
    site = Site.load(model_site)
    people = [_drive(s, k + 1) if s in real.CALIB else _run_person(s, k + 1)
              for k, s in enumerate(SESSIONS)]
    recs = sim.simulate(site, people, radio, seed)
    ids = [a["id"] for a in site.aps]
    out = {}
    for k, s in enumerate(SESSIONS):
        mine = [r for r in recs if r.tag == k + 1]
        out[s] = tuple(np.array(v) for v in zip(*[(r.t, ids[r.ap], r.rx, r.rss) for r in mine]))
    return out


def sim_data(logs: Dict[str, tuple]) -> realfind.Data:
    """The simulated calibration drives as realfind.Data: the survey rows of survey.csv with
    the simulated mean of their anchor's readings in the point's time span."""
    rows = []
    for r in csv.DictReader(open(real.DATA_DIR / "data" / "survey.csv", newline="")):
        if r["session"] not in real.CALIB:
            continue
        t, ap, _, rss = logs[r["session"]]
        sel = (t >= float(r["t_start"])) & (t <= float(r["t_end"])) & (ap == int(r["anchor"]))
        rows.append(dict(r, rss_dbm=f"{rss[sel].mean():.2f}" if sel.any() else "nan", n=str(int(sel.sum()))))
    return realfind.Data({s: logs[s] for s in real.CALIB}, rows)


def write_log(path: Path, log: tuple) -> Path:
    """A simulated log in the recording's CSV columns (no sequence numbers)."""
    with open(path, "w", newline="") as f:
        f.write("t,ap,tag,rssi,rx\n")
        for t, a, rx, r in zip(*log):
            f.write(f"{t:.3f},{a},1,{r:.0f},{rx}\n")
    return path


def stats(model_site: Path, data: Optional[realfind.Data] = None) -> Dict[str, object]:
    """The numbers of the comparison table (real data when data is None)."""
    nz = realfind.noise(data)
    sv = realfind.survey_vs_model(model_site, data)
    mo = realfind.module_offsets(data)
    return {"noise": nz, "modules": mo, "hearing": realfind.module_hearing(data),
            "rate": realfind.event_rate(data), "survey": sv,
            "corr": realfind.field_correlation(model_site, data),
            "sessions": realfind.session_correlation(model_site, data)}


def _fmt(st: Dict[str, object]) -> Dict[str, str]:
    nz, sv, mo, he = st["noise"], st["survey"], st["modules"], st["hearing"]
    off = [v[0] for v in sv.values()]
    mdiff = [v[0] for v in mo.values()] if mo else []
    c = st["corr"]
    return {
        "per-packet noise at a standstill, one module: median std [dB]": f"{nz['pkt_std_median']:.1f}",
        "1-s window mean at a standstill (both modules): median std [dB]": f"{nz['win_std_median']:.1f}",
        "... independent noise would give [dB]": f"{nz['win_pred_median']:.1f}",
        "advertising events / s per anchor": f"{st['rate']:.1f}",
        "events heard by both modules [%]": f"{he['both_pct']:.0f}" if mdiff else "- (one module)",
        "module 1 - module 2 per anchor: mean over anchors (min..max) [dB]":
            f"{np.mean(mdiff):+.1f} ({min(mdiff):+.1f}..{max(mdiff):+.1f})" if mdiff else "-",
        "module difference: sd within a standstill / of its mean across standstills [dB]":
            f"{he['diff_within_sd']:.1f} / {he['diff_across_sd']:.1f}" if mdiff else "-",
        "survey - model per anchor: mean over anchors (min..max) [dB]":
            f"{np.mean(off):+.1f} ({min(off):+.1f}..{max(off):+.1f})",
        "survey - model spread after each anchor's mean: rms over anchors [dB]":
            f"{np.sqrt(np.mean([v[1] ** 2 for v in sv.values()])):.1f}",
        "correlation of that deviation at 0-0.25 / 0.5-1 / 1.5-2 m": f"{c[0]:.2f} / {c[2]:.2f} / {c[4]:.2f}",
        "... at < 0.3 m within one drive / between two drives": "{:.2f} / {:.2f}".format(*st["sessions"]),
    }


def stats_table(model_site: Path, columns: Sequence[Tuple[str, Optional[realfind.Data]]]) -> List[str]:
    cols = [(name, _fmt(stats(model_site, d))) for name, d in columns]
    out = ["| quantity | " + " | ".join(n for n, _ in cols) + " |", "|---|" + "---:|" * len(cols)]
    for q in cols[0][1]:
        out.append(f"| {q} | " + " | ".join(c[q] for _, c in cols) + " |")
    return out


def tracker_errors(work: Path, logs: Dict[str, tuple], cell: float, tracker: Dict[str, str]
                   ) -> Dict[Tuple[str, str], dict]:
    """Viterbi-RT and smoothed scores of the simulated runs on maps a, b, c (real pipeline)."""
    work.mkdir(parents=True, exist_ok=True)
    model = real.compile_site(work, "flat.json", cell)
    data = sim_data(logs)
    svy = work / "survey_sim.csv"
    with open(svy, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["x", "y", "floor", "ap", "rss_dbm"])
        w.writerows([r["x"], r["y"], 0, r["anchor"], r["rss_dbm"]] for r in data.survey if int(r["n"]) > 0)
    sj = json.loads((real.DATA_DIR / "flat_survey.json").read_text())
    sj["survey"] = {"csv": svy.name}
    (work / "flat_survey_sim.json").write_text(json.dumps(sj) + "\n")
    survey = real.compile_site(work, str(work / "flat_survey_sim.json"), cell)
    caps = []
    for k, s in enumerate(real.CALIB):
        cap = work / f"{s}.sim.trkcap"
        with open(cap, "w", encoding="utf-8", newline="\n") as f:
            csvimport.convert(str(write_log(work / f"{s}.sim.csv", logs[s])), f, f"simcheck {s}",
                              1e9 + 1e4 * k)
        caps.append(cap)
    shift, learned, _ = real.learn(work, model, caps)
    out = {}
    for run in real.RUNS:
        log = write_log(work / f"{run}.sim.csv", logs[run])
        truth, zone = real.RunTruth(run), real.zone_lookup(model)
        for v, site, off in (("a", survey, 0.0), ("b", model, 0.0), ("c", learned, -shift)):
            _, pos = real.run_trackd(work, log, site, tracker, offset_db=off, tag=f"-sim-{v}")
            out[(run, v)] = {k: real.score(truth, zone, [(p["t"], p["x"], p["y"]) for p in pos
                                                          if p["kind"] == kind])
                             for k, kind in (("Viterbi-RT", "rt"), ("Viterbi", "smoothed"))}
    return out


def markdown(work: Path, real_res: Dict[str, Dict[str, dict]], cell: float, tracker: Dict[str, str],
             seeds: Sequence[int] = (1, 2, 3)) -> List[str]:
    """docs/eval/real.md's section: statistics (first seed), then the tracker's errors, real
    vs simulated (mean over the seeds, and their range)."""
    model = real.compile_site(work, "flat.json", cell)
    preset = sim.Radio(**simfield.PRESETS["ble-flat"])
    logs = [simulate(model, preset, s) for s in seeds]
    lines = ["## Simulator against the real data", "",
             f"`python -m trktools.simcheck --seed {seeds[0]}` prints the first table alone: trk-sim "
             "repeats the recording's geometry and timing on the model-only site (the calibration "
             "drives through their survey points at the survey's times, the robot run and the walk "
             "along their truth; one run, one building; the robot's tag without a body, the walk's "
             "on the chest), and every number is measured on the simulated calibration drives "
             "exactly as on the real ones (`trktools.realfind`). `trk-sim --radio ble-flat` is the "
             "preset fitted to the real column (`trktools/simfield.py` says where each value comes "
             "from); `defaults` is trk-sim without options (one module, 10 packets/s, 4 dB noise, "
             "no deviations or offsets). The per-anchor values are random draws of the preset's "
             "spreads (seed 1 here).", ""]
    lines += stats_table(model, [("real (calib1-4)", None), ("trk-sim --radio ble-flat", sim_data(logs[0])),
                                 ("trk-sim defaults", sim_data(simulate(model, sim.Radio(), seeds[0])))])
    lines += ["", "What was wrong with the defaults: the noise per reading (4 dB) was about right, "
              "but the model of the building was not: a real tag is about 6 dB weaker than the "
              "model default and each anchor differs by about 2 dB; the map deviates from the "
              "model by 5 dB, half of it correlated over about a metre (and of that, two fifths "
              "change from one drive to the next) and half (per module: small-scale fading) "
              "decorrelated within centimetres; there are two receiver modules 5 dB apart that "
              "each miss about 11 % of the events; the tag sends 3.2 events/s, not 10.", "",
              f"Tracker on the simulated runs ({cell:g} m grid; the pipeline of the tables above on "
              "the simulated logs: map (a) from the simulated survey, (c) learned on the simulated "
              f"calibration drives; seeds {', '.join(map(str, seeds))}: mean (min..max)) against "
              "the real runs. Mean error [m]:", "",
              "| run | map | method | real | trk-sim --radio ble-flat |", "|---|---|---|---:|---:|"]
    simres = [tracker_errors(work / f"sim{s}", lg, cell, tracker) for s, lg in zip(seeds, logs)]
    for run in real.RUNS:
        for v in ("a", "b", "c"):
            for m in ("Viterbi-RT", "Viterbi"):
                r = real_res[f"{run}/{v}/{cell:g}"][m]["mean"]
                e = [sr[(run, v)][m]["mean"] for sr in simres]
                lines.append(f"| {run} | ({v}) | {m} | {r:.2f} | {np.mean(e):.2f} ({min(e):.2f}..{max(e):.2f}) |")
    lines += ["", "Where the simulated and the real errors differ, the simulator still lacks "
              "something that matters to the tracker; candidates it does not model (none of them "
              "measured here yet): the tag's orientation on the robot, the walker's body beyond "
              "the parametric shadowing, changes within one run, and for the walk the derived "
              "truth (0.2-0.7 m).", ""]
    return lines
def main(argv: Optional[Sequence[str]] = None) -> int:
    p = argparse.ArgumentParser(prog="python -m trktools.simcheck", description=__doc__.split("\n\n")[0])
    p.add_argument("--radio", default="ble-flat", choices=sorted(simfield.PRESETS))
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--work", help="work dir (default <build>/study/simcheck)")
    args = p.parse_args(argv)
    work = Path(args.work or build.build_dir() / "study" / "simcheck")
    work.mkdir(parents=True, exist_ok=True)
    try:
        model = real.compile_site(work, "flat.json", 0.5)
        logs = simulate(model, sim.Radio(**simfield.PRESETS[args.radio]), args.seed)
        print("\n".join(stats_table(model, [("real (calib1-4)", None),
                                            (f"trk-sim --radio {args.radio}", sim_data(logs))])))
    except (RuntimeError, build.MissingBuild) as e:
        print(f"simcheck: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
