"""trk-study, part "floors": how often the floor is right on a two-floor building.

examples/two-floor (the example office with a second floor of the same plan above it, a stair
core and a lift; docs/site-format.md "Connectors"), simulated by trk-sim with people walking
randomly over both floors (30-60 % of the time left on a floor, then through the nearest
stairs or lift; tools/trktools/simfloors.py), every node of an AP set hearing them (10 or 20
per floor: the office's ap10 / ap20 on each floor), replayed by the real trackd (its
defaults) and scored with trk-eval's matching: mean error in the plane and floor accuracy
(the share of positions on the right floor), per output.
"""
from __future__ import annotations

import subprocess
from pathlib import Path
from typing import Dict, List, Tuple

import numpy as np

from . import build
from . import eval as trkeval
from . import sim

TAG = 0x1001
APSETS = (("ap10", 10), ("ap20", 20))


def _compile(work: Path) -> Path:
    site = work / "two_floor.site"
    src = build.REPO / "examples" / "two-floor" / "two_floor.json"
    exe = build.artefact("daemon", "track-site", "track-site")
    p = subprocess.run([str(exe), "compile", str(src), "-o", str(site)], capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"track-site compile {src}: {p.stderr.strip()}")
    return site


def _trackd(work: Path, name: str, capture: Path, site: Path) -> List[dict]:
    """trackd's defaults (its joint calibration included) on the capture: trk-eval's runner
    with a config naming the walker's tag."""
    conf = work / f"{name}.yaml"
    conf.write_text("sources:\n  - {name: log0, type: replay, path: \"%s\"}\n"
                    "entities:\n  - {id: p1, tags: [%#x]}\noutput: {stdout: true}\n"
                    "log: {level: warning}\n" % (capture, TAG))
    return trkeval.run_trackd(capture, site, config=conf)


def run(work: Path, quick: bool) -> Dict[Tuple[str, str], Dict[str, float]]:
    """{(apset, kind): {"mean", "floor_acc", "n", "floor_changes"}} over the walks."""
    work.mkdir(parents=True, exist_ok=True)
    site = _compile(work)
    seeds = (1, 2) if quick else (1, 2, 3, 4, 5)
    seconds = 180 if quick else 600
    acc: Dict[Tuple[str, str], List[list]] = {}
    changes = 0
    for apset, _ in APSETS:
        for seed in seeds:
            cap = work / f"{apset}_s{seed}.trkcap"
            argv = ["--site", str(site), "-o", str(cap), "--adapter", "csv", "--apset", apset,
                    "--random-walk", f"p1:{seconds}", "--walk-floors", "0,1", "--seed", str(seed),
                    "--speed-range", "1.1", "2.2", "--rate", "4", "--first-tag", hex(TAG)]
            if sim.main(argv) != 0:
                raise RuntimeError("trk-sim " + " ".join(argv) + " failed")
            truth = trkeval.load_truth(cap.with_name(cap.stem + ".truth.csv"))
            if apset == APSETS[0][0]:
                changes += int(np.sum(np.diff(truth["p1"].floor) != 0))
            res = trkeval.compare(truth, _trackd(work, cap.stem, cap, site), floors=True)
            for (_, kind), (errs, _, fhits) in res.items():
                a = acc.setdefault((apset, kind), [[], []])
                a[0].extend(errs)
                a[1].extend(fhits)
    out = {}
    for key, (errs, fhits) in acc.items():
        out[key] = {"mean": float(np.mean(errs)), "floor_acc": 100.0 * float(np.mean(fhits)),
                    "n": len(errs), "walks": len(seeds), "seconds": seconds,
                    "floor_changes": changes}
    return out


def write(out_dir: Path, work: Path, quick: bool, command: str) -> Path:
    res = run(work, quick)
    any_row = next(iter(res.values()))
    md = ["# Floors: floor accuracy on a two-floor building (trk-study --parts floors)", "",
          f"Command: `{command}`", "",
          __doc__.split("\n\n", 1)[1].strip().replace("\n", " "), "",
          f"{any_row['walks']} random walks of {any_row['seconds']} s per AP set (seeds 1..{any_row['walks']}, "
          f"1.1-2.2 m/s, 4 packets/s, trk-sim's default radio: 4 dB noise, no room deviations), "
          f"{any_row['floor_changes']} floor changes in the walks of the first AP set.", "",
          "| APs per floor | output | positions | mean error [m] | floor accuracy [%] |",
          "|---:|---|---:|---:|---:|"]
    for apset, per_floor in APSETS:
        for kind in ("rt", "smoothed"):
            r = res.get((apset, kind))
            if r:
                md.append(f"| {per_floor} | {kind} | {r['n']} | {r['mean']:.2f} | {r['floor_acc']:.1f} |")
    path = out_dir / "floors.md"
    path.write_text("\n".join(md) + "\n")
    return path
