"""trk-study's real-data part: runs trktools.real over the flat_ble recording and writes
docs/eval/real.md (its command at the top). Alone:

    python -m trktools.realeval [--quick] [--out DIR] [--tracker KEY=VALUE]...
                                [--aggregator KEY=VALUE]...

--quick: the 1 m grid only and 200 particles (a few seconds); the full run does 0.5 and 1 m.
"""
from __future__ import annotations

import argparse
import math
import os
import shlex
import sys
import time
from pathlib import Path
from typing import Dict, List, Optional, Sequence

from . import build, real, realsurvey, simcheck

MAPS = (("a", "survey", "flat_survey.json"), ("b", "model", "flat.json"),
        ("c", "model + calib + learn", "flat.json"))
# Ways of combining the two receiver modules: (rows of the log, trackd aggregator.combine,
# combination the survey map was measured with).
MODES = {"mean": ("mean", "mean", "mean"),
         "max_per_packet": ("mean", "max_per_packet", "max_per_packet"),
         "max_per_packet, survey of means": ("mean", "max_per_packet", "mean"),
         "rx1": ("rx1", "mean", "mean"), "rx2": ("rx2", "mean", "mean")}
ROWS = real.METHODS + ("kNN",)


def _cell(s: dict) -> str:
    if not s or s["n"] == 0:
        return "-"
    z = "-" if math.isnan(s["zone"]) else f"{s['zone']:.0f} %"
    return f"{s['mean']:.2f} / {s['median']:.2f} / {s['p95']:.2f} / {z}"


class Harness:
    def __init__(self, work: Path, tracker: Dict[str, str], particles: int,
                 aggregator: Optional[Dict[str, str]] = None):
        self.work, self.tracker, self.particles = work, tracker, particles
        self.aggregator = dict(aggregator or {})
        self.caps: Optional[List[Path]] = None
        self.learned: Dict[float, tuple] = {}
        self.sites: Dict[tuple, Path] = {}
        self.surveys: Dict[str, Path] = {}   # survey site JSONs measured through trackd

    def combine(self, combine: Optional[str] = None) -> str:
        """The aggregator.combine in force: combine, else the harness's, else trackd's default."""
        return combine or self.aggregator.get("combine", real.DEFAULT_COMBINE)

    def agg(self, combine: Optional[str] = None) -> Dict[str, str]:
        return dict(self.aggregator, combine=self.combine(combine))

    def site(self, json_name: str, cell: float, survey_combine: Optional[str] = None) -> Path:
        """The compiled site. The survey map (flat_survey.json) is the shipped mean over every
        reading of a point for `mean`, else measured through trackd with that combination
        (realsurvey), so map and windows agree."""
        sc = self.combine(survey_combine) if json_name == "flat_survey.json" else None
        key = (json_name, cell, sc)
        if key not in self.sites:
            src = json_name
            if sc and sc != "mean":
                if sc not in self.surveys:
                    self.surveys[sc] = realsurvey.survey_site(self.work, self.agg(sc))
                src = str(self.surveys[sc])
            self.sites[key] = real.compile_site(self.work, src, cell)
        return self.sites[key]

    def survey(self, survey_combine: str) -> Optional[Path]:
        """The survey CSV of a combination (None: the shipped one)."""
        if survey_combine == "mean":
            return None
        return realsurvey.survey_csv(self.surveys[survey_combine])

    def learn(self, cell: float, combine: Optional[str] = None) -> tuple:
        agg = self.agg(combine)
        key = (cell, agg["combine"])
        if key not in self.learned:
            if self.caps is None:
                self.caps = real.calib_captures(self.work)
            self.learned[key] = real.learn(self.work, self.site("flat.json", cell), self.caps, agg)
        return self.learned[key]

    def evaluate(self, run: str, variant: str, cell: float, mode: Optional[str] = None,
                 knn: bool = False) -> Dict[str, dict]:
        """Scores per method of one run on one map variant and grid: "a" survey, "b" model
        only, "c" model + calibration + learning, "s" model + calibration only; mode: one of
        MODES (default: every row, the harness's aggregator settings)."""
        rows, combine, sc = MODES[mode] if mode else ("mean", None, None)
        combine, sc = self.combine(combine), self.combine(sc)
        json_name = "flat_survey.json" if variant == "a" else "flat.json"
        base = self.site(json_name, cell, sc)
        site, shift = base, 0.0
        if variant in ("c", "s"):
            shift, learned, _ = self.learn(cell, combine)
            site = learned if variant == "c" else base
        log = real.module_csv(self.work, run, rows)
        meas, pos = real.run_trackd(self.work, log, site, self.tracker, offset_db=-shift,
                                    aggregator=self.agg(combine))
        ts, seq = real.per_second(meas)
        est = real.algorithms(site, ts, real.shifted(seq, shift), pos, seed=1,
                              particles=self.particles)
        if knn:
            est["kNN"] = real.knn(ts, seq, survey=self.survey(sc))
        truth, zone = real.RunTruth(run), real.zone_lookup(base)
        return {k: real.score(truth, zone, v) for k, v in est.items()}


def write(out: Path, work: Path, quick: bool, tracker: Dict[str, str], command: str,
          particles: Optional[int] = None, aggregator: Optional[Dict[str, str]] = None
          ) -> Dict[str, dict]:
    t0 = time.time()
    work.mkdir(parents=True, exist_ok=True)
    cells = (1.0,) if quick else (0.5, 1.0)
    h = Harness(work, tracker, particles or (200 if quick else 500), aggregator)
    res: Dict[tuple, Dict[str, dict]] = {}
    for run in real.RUNS:
        for v, _, _ in MAPS:
            for c in cells:
                res[(run, v, c)] = h.evaluate(run, v, c, knn=(v == "a"))
    modes: Dict[tuple, Dict[str, dict]] = {}
    mode_cell = cells[0]
    for run in real.RUNS:
        for v in ("a", "c"):
            for m in MODES:
                modes[(run, v, m)] = h.evaluate(run, v, mode_cell, mode=m)
    via = os.environ.get("TRK_STUDY_VIA")
    via = f", run by `{via}`" if via else ""
    lines = ["# Real data: the flat_ble recording (examples/flat_ble/)", "",
             f"Generated by `{command}`{via} ({time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}; "
             f"{time.time() - t0:.0f} s on this machine). "
             f"Tracker settings (trackd `tracker:`): {tracker or 'the defaults (docs/config.md)'}. "
             f"Aggregator settings (trackd `aggregator:`, also given to track-learn): "
             f"{h.aggregator or 'the defaults (docs/config.md)'}.", "",
             "Data: BLE RSS recording of a furnished flat, M. Kolakowski, CC BY 4.0 (attribution "
             "and changes: examples/flat_ble/README.md). 6 anchors, 2 receiver modules each, one "
             "tag ~3 advertising events/s. Test runs: `robot` (LiDAR truth, rows in gaps > 0.7 s "
             "not scored) and `walk` (UWB-derived truth on the reference path, gaps > 2 s not "
             "scored). Training data: calib1-4 only (the survey and the learning).", "",
             "Pipeline (the product's own): `examples/flat_ble/make_site.py` writes the site "
             "JSONs (walls, outline, anchors with heights, five zones), `track-site compile "
             "--cell C`, `trackd --replay <run>.csv` (CSV import: the log's own clock, 1-s "
             "windows, the two modules combined by the aggregator as set above) gives the windows and the "
             "Viterbi positions; Basic / WLS are libtrack's baselines (bindings) on the same "
             "windows, KF / PF / PFS the reference filters (noise setting "
             f"{real.FILTER_NOISE_DB:g} dB, from the survey fits, not tuned on the tests; "
             f"{h.particles} particles), kNN (k = {real.KNN_K}, 1/d weights) on the survey "
             "points.", "",
             "Maps: (a) `survey`: track-site's survey model over survey_calib.csv (calib1-4: "
             "per-anchor log-distance fit + IDW residuals); (b) model only: the product's "
             "default multi_wall model (tx 0 dBm, PL0 40.05 dB, gamma 2, every wall face "
             "layered_drywall 2 dB) on the plan; trackd's per-tag joint calibration (on by "
             "default, docs/learning.md) applies to (a) and (b) in the Viterbi rows, not to the "
             "other methods, which see the raw windows; (c) (b) + `track-learn calib` (the tag's "
             "shift, applied as the tag's `offset` in trackd and to the windows of the other "
             "methods) + `track-learn learn` (per-zone, per-anchor offsets) on the calibration "
             "drives' RSS without positions.", "",
             "Cells: mean / median / p95 error [m] / zone accuracy.", ""]
    for run in real.RUNS:
        lines += [f"## {run}", "",
                  "| method | " + " | ".join(f"({v}) {name}, {c:g} m" for v, name, _ in MAPS for c in cells) + " |",
                  "|---|" + "---|" * (len(MAPS) * len(cells))]
        for m in ROWS:
            lines.append(f"| {m} | " + " | ".join(_cell(res[(run, v, c)].get(m, {}))
                                                  for v, _, _ in MAPS for c in cells) + " |")
        lines.append("")
    lines += ["## Learning on the calibration drives (map c)", ""]
    for c in cells:
        shift, _, summary = h.learn(c)
        lines.append(f"* {c:g} m: tag shift {shift:+.2f} dB (calibrated RSS = RSS + shift); {summary}")
    lines += ["", "What each step gives (Viterbi smoothed mean [m], zone accuracy):", "",
              "| run | grid | (b) model only | model + calibration shift | (c) + learning |",
              "|---|---|---:|---:|---:|"]
    for run in real.RUNS:
        for c in cells:
            s = h.evaluate(run, "s", c)["Viterbi"]
            b, cc = res[(run, "b", c)]["Viterbi"], res[(run, "c", c)]["Viterbi"]
            lines.append(f"| {run} | {c:g} m | " + " | ".join(
                f"{x['mean']:.2f} ({x['zone']:.0f} %)" for x in (b, s, cc)) + " |")
    lines += ["", "## Targets (issue #21)", "", "| target | measured | met |", "|---|---|---|"]
    best = cells[0]
    checks = [
        ("robot, survey map, smoothed mean <= 0.9 m", res[("robot", "a", best)]["Viterbi"]["mean"], 0.9),
        ("robot, survey map, RT mean <= 1.2 m", res[("robot", "a", best)]["Viterbi-RT"]["mean"], 1.2),
        ("walk, survey map, smoothed mean <= 1.2 m", res[("walk", "a", best)]["Viterbi"]["mean"], 1.2),
    ]
    for name, val, lim in checks:
        lines.append(f"| {name} ({best:g} m) | {val:.2f} m | {'yes' if val <= lim else 'no'} |")
    for run in real.RUNS:
        a, cc = res[(run, "a", best)]["Viterbi"]["mean"], res[(run, "c", best)]["Viterbi"]["mean"]
        lines.append(f"| {run}: model + calibration within 30 % of the survey map (smoothed, "
                     f"{best:g} m) | {cc:.2f} vs {a:.2f} m ({100 * (cc / a - 1):+.0f} %) | "
                     f"{'yes' if cc <= 1.3 * a else 'no'} |")
    lines += ["", f"## Two receiver modules per anchor ({mode_cell:g} m grid)", "",
              "Every row to trackd with `aggregator.combine: mean` (both modules' readings averaged "
              "per anchor and window) or `max_per_packet` (per anchor, the readings <= "
              "`packet_gap` 5 ms apart are one advertising event and only its strongest counts; "
              "then the events are averaged); `rx1` / `rx2`: one module's rows only. Map (c) is "
              "learned with the same combination (track-learn --combine). Mean error [m] (zone "
              "accuracy):", "",
              "| run | map | method | " + " | ".join(MODES) + " |", "|---|---|---|" + "---:|" * len(MODES)]
    for run in real.RUNS:
        for v in ("a", "c"):
            for m in ("Viterbi-RT", "Viterbi", "Basic", "PFS"):
                lines.append(f"| {run} | ({v}) | {m} | " + " | ".join(
                    f"{modes[(run, v, mo)][m]['mean']:.2f} ({modes[(run, v, mo)][m]['zone']:.0f} %)"
                    for mo in MODES) + " |")
    lines += ["",
              "How the default was chosen: `max_per_packet` windows are stronger than `mean` windows "
              "(the mean of each event's best module instead of the mean of every reading), so a map "
              "must be made with the same setting: the `max_per_packet` column measures its survey "
              "through trackd the same way (`trktools.realsurvey`: the calibration drives replayed "
              "with 50-ms windows, one event each) and learns map (c) with `track-learn --combine "
              "max_per_packet`. Against that matched survey it is worse than `mean` on map (a); "
              "on map (c) it helps the robot and hurts the walk. It only wins against the survey "
              "of means (the column `max_per_packet, survey of means`, the earlier measurement): a "
              "mismatch of map and windows (the matched survey is 3.2 dB stronger than the survey "
              "of means on average), which may act here as a level correction (the walk's tag, "
              "carried by a person, reads weaker than during the robot's survey). A product default must not rely on a "
              "mismatch: `aggregator.combine` stays `mean` (docs/config.md); `max_per_packet` is for "
              "gateways whose map is made from windows of the same setting, or whose receivers differ "
              "a lot and are not always both heard.", ""]
    if quick:
        lines += ["## Simulator against the real data", "", "(the full run only)", ""]
    else:
        lines += simcheck.markdown(work, {f"{k[0]}/{k[1]}/{k[2]:g}": v for k, v in res.items()},
                                   cells[0], tracker)
    out.mkdir(parents=True, exist_ok=True)
    (out / "real.md").write_text("\n".join(lines) + "\n")
    return {f"{k[0]}/{k[1]}/{k[2]:g}": v for k, v in res.items()}


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m trktools.realeval", description=__doc__.split("\n\n")[0])
    p.add_argument("--out", help="where real.md goes (docs/eval; --quick: <build>/study/quick)")
    p.add_argument("--work", help="work dir (default <build>/study/real)")
    p.add_argument("--quick", action="store_true", help="1 m grid only, 200 particles")
    p.add_argument("--particles", type=int, help="PF / PFS particles (500; quick 200)")
    p.add_argument("--tracker", action="append", default=[], metavar="KEY=VALUE",
                   help="trackd tracker: setting (docs/config.md), repeatable")
    p.add_argument("--aggregator", action="append", default=[], metavar="KEY=VALUE",
                   help="trackd aggregator: setting (combine=mean|max_per_packet, packet_gap=S; "
                        "docs/config.md), repeatable; combine and packet_gap also go to track-learn")
    return p


def main(argv: Optional[Sequence[str]] = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    args = build_parser().parse_args(argv)
    work = Path(args.work or build.build_dir() / "study" / "real")
    work.mkdir(parents=True, exist_ok=True)
    out = Path(args.out or (build.build_dir() / "study" / "quick" if args.quick
                            else build.REPO / "docs" / "eval"))
    try:
        tracker = real.parse_tracker_opts(args.tracker)
        write(out, work, args.quick, tracker, "python -m trktools.realeval " + shlex.join(argv),
              args.particles, real.parse_tracker_opts(args.aggregator, "--aggregator"))
    except (ValueError, RuntimeError, build.MissingBuild) as e:
        print(f"realeval: {e}", file=sys.stderr)
        return 2
    print(f"realeval: wrote {out / 'real.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
