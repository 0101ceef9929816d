"""trk-learn: evaluation of unsupervised radio map learning on the simulator (seed ch. 4).

`trk-learn eval` produces the shape of the seed's table 4.2: for 9 / 15 / 35 APs and three
initial radio maps (free space, seed two-slope "TGn", dominant path "WHIPP"), the median (and
mean, p95, room accuracy) positioning error before and after learning.

The simulated building is the site JSON (default examples/office/office.json) restricted to
the AP subset; "reality" is its dominant-path model plus fixed per-(room, AP) and per-(cell,
AP) deviations and temporal noise (trk-sim --room-dev-db / --local-dev-db / --noise-db, the
seed's 5.7 / 3.7 dB by default). One capture holds two people: p1 (training, unlabeled, fed
to `track-learn --tag 0x1001`) and p2 (test, only evaluated). The same capture seed keeps the
deviations identical for both. Errors are those of `trk-eval` (bindings: the product's own
parsers and tracker) on p2, for the tracker's smoothed output and for the WLS static
positioning of seed eq. 4.17 (the seed's table uses WLS on static points; here the test points
are p2's walk).
"""
from __future__ import annotations

import argparse
import csv
import json
import subprocess
import sys
from pathlib import Path
from typing import Dict, List, Optional, Sequence

from . import build

MODELS = (("free_space", "Free-space"), ("seed_two_slope", "Two-slope (TGn)"),
          ("dominant_path", "Dominant path (WHIPP)"))
TRAIN_TAG, TEST_TAG = 0x1001, 0x1002


def pick_aps(aps: Sequence[dict], n: int) -> List[dict]:
    """n APs spread evenly over the site's AP list (sorted by id), deterministic."""
    s = sorted(aps, key=lambda a: a["id"])
    if n >= len(s):
        return s
    if n == 1:
        return [s[0]]
    return [s[round(i * (len(s) - 1) / (n - 1))] for i in range(n)]


def variant(site: dict, model: str, aps: List[dict]) -> dict:
    """The site JSON with only these APs and another radio model (AP sets dropped: they may
    name removed APs)."""
    d = json.loads(json.dumps(site))
    d["aps"] = aps
    d.pop("ap_sets", None)
    d.setdefault("radio", {})["model"] = model
    return d


def run(cmd: List[str], log) -> subprocess.CompletedProcess:
    print("$ " + " ".join(cmd), file=log, flush=True)
    p = subprocess.run(cmd, capture_output=True, text=True)
    log.write(p.stdout)
    log.write(p.stderr)
    log.flush()
    return p


def compile_site(track_site: Path, js: dict, path: Path, log) -> None:
    src = path.with_suffix(".json")
    src.write_text(json.dumps(js))
    p = run([str(track_site), "compile", str(src), "-o", str(path)], log)
    if p.returncode != 0:
        raise RuntimeError(f"track-site compile {src} failed:\n{p.stderr}")


def eval_p2(capture: Path, site: Path, log) -> Dict[str, Dict[str, float]]:
    """trk-eval of the test person: {kind: {mean, median, p95, room_acc}}."""
    from . import eval as trkeval
    out = capture.with_name(f"{site.stem}.{capture.stem}.eval.csv")
    argv = ["--capture", str(capture), "--site", str(site), "--baseline", "wls",
            "--entity", f"p2={TEST_TAG:#x}", "--format", "csv", "-o", str(out)]
    print("$ trk-eval " + " ".join(argv), file=log, flush=True)
    if trkeval.main(argv) != 0:
        raise RuntimeError(f"trk-eval failed on {capture} with {site}")
    res = {}
    with open(out, newline="") as f:
        for row in csv.DictReader(f):
            if row["trajectory"] == "overall":
                res[row["kind"]] = {k: float(row[k]) for k in ("mean", "median", "p95", "room_acc")}
    return res


def rel(before: float, after: float) -> str:
    return f"{100.0 * (before - after) / before:+.1f} %" if before > 0 else "n/a"


def evaluate(args) -> int:
    work = Path(args.workdir)
    work.mkdir(parents=True, exist_ok=True)
    track_site = build.need(build.artefact("daemon", "track-site", "track-site"), "track-site")
    track_learn = build.need(build.artefact("daemon", "track-learn", "track-learn"), "track-learn")
    site = json.loads(Path(args.site_json).read_text())
    rows = []
    with open(work / "trk-learn.log", "w") as log:
        for n in args.aps:
            aps = pick_aps(site["aps"], n)
            truth_site = work / f"truth-{n}.site"
            compile_site(track_site, variant(site, "dominant_path", aps), truth_site, log)
            cap = work / f"walks-{n}.trkcap"
            from . import sim
            sim_argv = ["--site", str(truth_site), "-o", str(cap), "--seed", str(args.seed),
                        "--random-walk", f"p1:{args.train_s:g}",
                        "--random-walk", f"p2:{args.test_s:g}",
                        "--room-dev-db", str(args.room_dev), "--local-dev-db", str(args.local_dev),
                        "--noise-db", str(args.noise), "--body-scale", "0",
                        "--speed-range", "1.1", "2.2"]
            print("$ trk-sim " + " ".join(sim_argv), file=log, flush=True)
            if sim.main(sim_argv) != 0:
                raise RuntimeError("trk-sim failed")
            for model, label in MODELS:
                if model not in args.models:
                    continue
                base = work / f"{model}-{n}.site"
                compile_site(track_site, variant(site, model, aps), base, log)
                learned = work / f"{model}-{n}.learned.site"
                p = run([str(track_learn), "learn", "--site", str(base), "--capture", str(cap),
                         "--tag", f"{TRAIN_TAG:#x}", "-o", str(learned), "--calib", args.calib,
                         "--chunk", f"{max(10.0, min(60.0, args.train_s / 10)):g}", "--force"],
                        log)
                if p.returncode != 0:
                    raise RuntimeError(f"track-learn failed:\n{p.stderr}")
                iters = next((ln.split()[1] for ln in p.stdout.splitlines()
                              if ln.startswith("learning:")), "?")
                # "validation: held-back mean squared difference A -> B dB^2"
                val = next((ln.split() for ln in p.stdout.splitlines()
                            if ln.startswith("validation:")), None)
                mse = (float(val[-4]), float(val[-2])) if val else (float("nan"),) * 2
                b = eval_p2(cap, base, log)
                a = eval_p2(cap, learned, log)
                rows.append((n, label, iters, mse, b, a))
                print(f"{n} APs {label}: smoothed median {b['smoothed']['median']:.2f} -> "
                      f"{a['smoothed']['median']:.2f} m, wls median {b['wls']['median']:.2f} -> "
                      f"{a['wls']['median']:.2f} m", file=sys.stderr, flush=True)
    lines = [
        f"Simulated office, dominant-path reality + room dev {args.room_dev} dB, local dev "
        f"{args.local_dev} dB, noise {args.noise} dB; {args.train_s:g} s unlabeled training walk, "
        f"{args.test_s:g} s test walk (seed {args.seed}); calibration {args.calib}.",
        "",
        "| APs | initial map | iterations | held-back MSE [dB^2] (guard) | smoothed median [m] | "
        "smoothed mean [m] | WLS median [m] | WLS mean [m] | WLS p95 [m] | "
        "room acc. smoothed [%] |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for n, label, iters, mse, b, a in rows:
        s0, s1, w0, w1 = b["smoothed"], a["smoothed"], b["wls"], a["wls"]
        guard = "switch" if mse[1] < mse[0] * 0.98 else "keep"
        lines.append(
            f"| {n} | {label} | {iters} | {mse[0]:.1f} -> {mse[1]:.1f} ({guard}) | "
            f"{s0['median']:.2f} -> {s1['median']:.2f} "
            f"({rel(s0['median'], s1['median'])}) | {s0['mean']:.2f} -> {s1['mean']:.2f} | "
            f"{w0['median']:.2f} -> {w1['median']:.2f} ({rel(w0['median'], w1['median'])}) | "
            f"{w0['mean']:.2f} -> {w1['mean']:.2f} | {w0['p95']:.2f} -> {w1['p95']:.2f} | "
            f"{s0['room_acc']:.1f} -> {s1['room_acc']:.1f} |")
    text = "\n".join(lines) + "\n"
    if args.output:
        Path(args.output).write_text(text)
    sys.stdout.write(text)
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="trk-learn", description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    e = sub.add_parser("eval", help="table 4.2 shape on the simulator")
    e.add_argument("--site-json", default=str(build.REPO / "examples" / "office" / "office.json"))
    e.add_argument("--aps", type=lambda s: [int(v) for v in s.split(",")], default=[9, 15, 35],
                   help="AP counts (default 9,15,35)")
    e.add_argument("--models", type=lambda s: s.split(","),
                   default=[m for m, _ in MODELS], help="initial maps (default all three)")
    e.add_argument("--train-s", type=float, default=900.0, help="training walk [s] (900)")
    e.add_argument("--test-s", type=float, default=600.0, help="test walk [s] (600)")
    e.add_argument("--room-dev", type=float, default=5.7, help="room deviation [dB] (5.7)")
    e.add_argument("--local-dev", type=float, default=3.7, help="local deviation [dB] (3.7)")
    e.add_argument("--noise", type=float, default=4.0, help="temporal noise std [dB] (4)")
    e.add_argument("--calib", default="none", choices=("none", "shift", "linear"),
                   help="track-learn --calib (default none: the simulated device has no offset, "
                        "and trk-eval feeds raw readings to both maps)")
    e.add_argument("--seed", type=int, default=1)
    e.add_argument("--workdir", default="learn-eval", help="where sites, captures, logs go")
    e.add_argument("-o", "--output", help="also write the markdown table here")
    from . import nosurvey
    nosurvey.add_parser(sub)
    nosurvey.add_real_parser(sub)
    return p


def main(argv: Optional[List[str]] = None) -> int:
    args = build_parser().parse_args(argv)
    if args.cmd == "eval":
        return evaluate(args)
    if args.cmd == "nosurvey":
        from . import nosurvey
        return nosurvey.evaluate(args)
    if args.cmd == "nosurvey-real":
        from . import nosurvey
        return nosurvey.evaluate_real(args)
    return 2


if __name__ == "__main__":
    sys.exit(main())
