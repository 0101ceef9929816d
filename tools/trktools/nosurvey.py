"""trk-learn nosurvey: working without a survey on the simulator (issue 14 item 6).

"Reality" is the site's dominant-path model plus fixed per-(room, AP) and per-(cell, AP)
deviations, fixed per-AP receiver offsets, temporal noise, and a tag that is `--tag-level`
dB (default -16) off the model (a BLE tag on the 0 dBm model). Each walk is a fresh random
walk of D seconds (20, 60, 600 by default) replayed alone by the real trackd from a cold
start (no calibration state), and scored over all its windows with trk-eval's matching:

* true map: the site file whose radio map is the simulator's reality at the cell centres
  (model + the same deviations and AP offsets: the best a survey could give), the tag's
  offset known (configured `offset`);
* model only: the compiled dominant-path map, no calibration;
* model, offset known: the same map, the tag's offset configured (what the calibration
  should reach);
* model + calibration: the same map, `calibration: {mode: joint}` (trk/devcal.h);
* model + calibration + learning (walks of 400 s or more): the same, and trackd's
  re-learning (`learning:` every 200 s, automatic zones for cells outside rooms);
* model + calibration + node-to-node: the same as calibration, and the nodes' beacons heard by the other
  nodes (trk-sim --node-rate) fit each AP's level and slope (trk/n2n.h; trackd
  `calibration.node_reports`, refitted every 10 s), the map corrected with them.
"""
from __future__ import annotations

import json
import subprocess
import zlib
from pathlib import Path
from typing import Dict, List, Sequence

import numpy as np

from . import build

TAG = 0x1001
SEC_RSS = 7


def true_map_site(base: Path, out: Path, seed: int, room_dev: float, local_dev: float,
                  ap_off: float) -> None:
    """Writes `base` with its RSS section replaced by the simulator's reality for `seed`
    (trk-sim draws its fixed deviations first from the first child of the seed, in this
    order: AP offsets, room deviations, cell deviations; tools/trktools/sim.py simulate())."""
    from .sitelib import Site
    site = Site.load(str(base))
    n_aps, n_cells, n_rooms = site.n_aps, site.n_cells, site.n_rooms
    g = np.random.default_rng(np.random.SeedSequence(seed).spawn(4)[0])
    off = g.normal(0, ap_off, n_aps) if ap_off else np.zeros(n_aps)
    rdev = g.normal(0, room_dev, (n_rooms + 1, n_aps)) if room_dev else np.zeros((n_rooms + 1, n_aps))
    ldev = g.normal(0, local_dev, (n_cells, n_aps)) if local_dev else np.zeros((n_cells, n_aps))
    rooms = np.array([r if r is not None and r < n_rooms else n_rooms for r in site.cell_room])
    data = bytearray(base.read_bytes())
    n_sec, tab = int.from_bytes(data[28:32], "little"), int.from_bytes(data[32:36], "little")
    for i in range(n_sec):
        e = tab + 24 * i
        if int.from_bytes(data[e:e + 4], "little") != SEC_RSS:
            continue
        at, count = int.from_bytes(data[e + 8:e + 16], "little"), int.from_bytes(data[e + 16:e + 24], "little")
        rss = np.frombuffer(bytes(data[at:at + 2 * count]), "<i2").reshape(n_cells, n_aps).astype(float)
        none = rss == -32768
        true = rss + 100.0 * (off[None, :] + rdev[rooms, :] + ldev)
        true = np.clip(np.round(true), -32767, 32767)
        true[none] = -32768
        data[at:at + 2 * count] = true.astype("<i2").tobytes()
        total = int.from_bytes(data[16:24], "little")
        data[12:16] = (zlib.crc32(bytes(data[16:total])) & 0xFFFFFFFF).to_bytes(4, "little")
        out.write_bytes(bytes(data))
        return
    raise ValueError(f"{base}: no RSS section")


def trackd_yaml(capture: Path, offset_db: float = 0.0, joint: bool = False,
                nodes: bool = False, learn: str = "", learn_site: str = "") -> str:
    tag = f"{{id: {TAG:#x}}}" if offset_db == 0.0 else f"{{id: {TAG:#x}, offset: {offset_db:.3f}}}"
    lines = ["sources:", "  - name: replay", "    type: replay", f"    path: {json.dumps(str(capture))}",
             "entities:", "  - id: p1", f"    tags: [{tag}]", "output: {stdout: true}",
             "log: {level: info}"]
    if joint or nodes:
        lines.append("calibration: {mode: %s%s}" % ("joint" if joint else "none",
                                                   ", node_reports: true, node_fit_every: 10" if nodes else ""))
    if learn:
        # trackd's re-learning as configured on a gateway, but every 200 s and blocking (a
        # fast replay's virtual clock): the rest of the walk runs on the learned map.
        lines += [f"site: {json.dumps(learn_site)}", "learning:", "  enable: true",
                  f"  output: {json.dumps(learn)}", "  every: 200", "  mode: blocking",
                  "  min_measurements: 150", "  chunk: 30"]
    return "\n".join(lines) + "\n"


def run_trackd(work: Path, name: str, capture: Path, site: Path, log, **kw) -> List[dict]:
    conf = work / f"{name}.yaml"
    conf.write_text(trackd_yaml(capture, **kw))
    exe = build.artefact("daemon", "trackd", "trackd")
    cmd = [str(exe), "-c", str(conf), "--site", str(site), "--replay", str(capture)]
    print("$ " + " ".join(cmd), file=log, flush=True)
    p = subprocess.run(cmd, capture_output=True, text=True)
    log.write(p.stderr)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} exited with {p.returncode}: {p.stderr.strip()}")
    return [json.loads(ln) for ln in p.stdout.splitlines() if '"POSITION"' in ln]


def score(positions: List[dict], truth_csv: Path) -> Dict[str, float]:
    from . import eval as trkeval
    res = trkeval.compare(trkeval.load_truth(truth_csv), positions)
    out = {}
    for (_, kind), (errs, hits) in res.items():
        out[kind] = trkeval.stats(errs, hits)["mean"]
    return out


def simulate(site: Path, out: Path, seconds: float, seed: int, args, log) -> Path:
    argv = ["--site", str(site), "-o", str(out), "--random-walk", f"p1:{seconds:g}",
            "--seed", str(seed), "--speed-range", "1.1", "2.2", "--body-scale", "0",
            "--room-dev-db", str(args.room_dev), "--local-dev-db", str(args.local_dev),
            "--ap-offset-db", str(args.ap_offset), "--noise-db", str(args.noise),
            "--tag-level-db", str(args.tag_level), "--node-rate", str(args.node_rate)]
    if args.apset:
        argv += ["--apset", args.apset]
    print("$ trk-sim " + " ".join(argv), file=log, flush=True)
    from . import sim
    if sim.main(argv) != 0:
        raise RuntimeError("trk-sim failed")
    return out.with_name(out.stem + ".truth.csv")


METHODS = (("true", "true map, offset known"), ("model", "model only"),
           ("known", "model, offset known"), ("joint", "model + calibration (joint)"),
           ("learn", "model + calibration + trackd learning (every 200 s)"),
           ("n2n", "model + calibration + node-to-node"))


def evaluate(args) -> int:
    work = Path(args.workdir)
    work.mkdir(parents=True, exist_ok=True)
    track_site = build.artefact("daemon", "track-site", "track-site")
    base = work / "office.site"
    log = open(work / "log.txt", "w")
    p = subprocess.run([str(track_site), "compile", args.site_json, "-o", str(base)],
                       capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(p.stderr)
    rows: Dict[tuple, List[Dict[str, float]]] = {}
    for d in args.durations:
        for s in range(args.seeds):
            seed = args.seed + s
            cap = work / f"walk{d:g}-s{seed}.trkcap"
            truth = simulate(base, cap, d, seed, args, log)
            tsite = work / f"true-s{seed}.site"
            if not tsite.exists():
                true_map_site(base, tsite, seed, args.room_dev, args.local_dev, args.ap_offset)
            runs = {"true": run_trackd(work, f"true-{d:g}-{seed}", cap, tsite, log,
                                       offset_db=args.tag_level),
                    "model": run_trackd(work, f"model-{d:g}-{seed}", cap, base, log),
                    "known": run_trackd(work, f"known-{d:g}-{seed}", cap, base, log,
                                        offset_db=args.tag_level),
                    "joint": run_trackd(work, f"joint-{d:g}-{seed}", cap, base, log, joint=True)}
            if d >= 400:
                runs["learn"] = run_trackd(work, f"learn-{d:g}-{seed}", cap, base, log, joint=True,
                                           learn=str(work / f"learn-{d:g}-{seed}.learned.site"),
                                           learn_site=str(base.resolve()))
            if args.node_rate > 0:
                runs["n2n"] = run_trackd(work, f"n2n-{d:g}-{seed}", cap, base, log, joint=True,
                                         nodes=True)
            for m, pos in runs.items():
                rows.setdefault((d, m), []).append(score(pos, truth))
    text = format_table(args, rows)
    if args.output:
        Path(args.output).write_text(text)
    print(text, end="")
    return 0


def format_table(args, rows) -> str:
    hdr = (f"Simulated office ({args.apset or 'all'} APs hearing), dominant-path reality + room dev "
           f"{args.room_dev} dB, local dev {args.local_dev} dB, AP offsets {args.ap_offset} dB, "
           f"noise {args.noise} dB, tag level {args.tag_level:+g} dB, node beacons {args.node_rate:g}/s; "
           f"{args.seeds} walks per "
           f"duration (seeds {args.seed}..{args.seed + args.seeds - 1}), each from a cold start.\n\n")
    out = [hdr, "| walk | method | RT mean [m] | smoothed mean [m] | smoothed vs true map |",
           "|---|---|---:|---:|---:|"]
    for d in args.durations:
        ref = np.mean([r.get("smoothed", np.nan) for r in rows[(d, "true")]])
        for m, label in METHODS:
            if (d, m) not in rows:
                continue
            rt = np.mean([r.get("rt", np.nan) for r in rows[(d, m)]])
            sm = np.mean([r.get("smoothed", np.nan) for r in rows[(d, m)]])
            rel = f"{100.0 * (sm - ref) / ref:+.0f} %" if m != "true" else ""
            out.append(f"| {d:g} s | {label} | {rt:.2f} | {sm:.2f} | {rel} |")
    return "\n".join(out) + "\n"


def add_parser(sub) -> None:
    e = sub.add_parser("nosurvey", help="model-only map + calibration vs the true map (issue 14)")
    e.add_argument("--site-json", default=str(build.REPO / "examples" / "office" / "office.json"))
    e.add_argument("--apset", default="ap20", help="AP set that hears the tags (ap20; '' = all 57)")
    e.add_argument("--durations", type=lambda s: [float(v) for v in s.split(",")],
                   default=[20.0, 60.0, 600.0], help="walk lengths [s] (20,60,600)")
    e.add_argument("--seeds", type=int, default=5, help="walks per duration (5)")
    e.add_argument("--seed", type=int, default=1, help="first seed (1)")
    e.add_argument("--room-dev", type=float, default=5.7)
    e.add_argument("--local-dev", type=float, default=3.7)
    e.add_argument("--ap-offset", type=float, default=3.0, help="std of the AP offsets [dB] (3)")
    e.add_argument("--noise", type=float, default=4.0)
    e.add_argument("--tag-level", type=float, default=-16.0, help="the tag against the model [dB] (-16)")
    e.add_argument("--node-rate", type=float, default=1.0, help="node-to-node beacons per second "
                   "per node (trk-sim --node-rate; 1; 0 = no node-to-node row)")
    e.add_argument("--workdir", default="nosurvey-eval")
    e.add_argument("-o", "--output", help="also write the markdown table here")


# -- the real recording (examples/flat_ble): does the joint calibration help on real radios --
REAL_METHODS = (("survey", "survey map (a)"), ("model", "model only (b)"),
                ("shift", "model + track-learn calib shift (calib1-4)"),
                ("joint", "model + joint calibration (cold start)"))


def evaluate_real(args) -> int:
    from . import real
    work = Path(args.workdir)
    work.mkdir(parents=True, exist_ok=True)
    log = open(work / "log.txt", "w")
    zones_site = None
    res: Dict[tuple, dict] = {}
    for cell in args.cells:
        model = real.compile_site(work, "flat.json", cell)
        survey = real.compile_site(work, "flat_survey.json", cell)
        zones_site = zones_site or model
        shift, _, _ = real.learn(work, model, real.calib_captures(work))
        print(f"track-learn calib shift on calib1-4 ({cell:g} m): {shift:+.2f} dB", file=log)
        zone_of = real.zone_lookup(model)
        for run in real.RUNS:
            csvlog = real.DATA_DIR / "data" / f"{run}.csv"
            truth = real.RunTruth(run)
            for m, _ in REAL_METHODS:
                site = survey if m == "survey" else model
                conf = work / f"{run}-{m}-{cell:g}.yaml"
                tag = f"{{id: {real.TAG}}}"
                if m == "shift":   # trackd subtracts a configured offset; the shift is added
                    tag = f"{{id: {real.TAG}, offset: {-shift:.3f}}}"
                lines = ["sources:", "  - name: replay", "    type: replay",
                         f"    path: {json.dumps(str(csvlog))}", "aggregator:", "  window: 1.0",
                         "entities:", "  - id: tag", f"    tags: [{tag}]", "silence_timeout: 30",
                         "output: {stdout: true}", "log: {level: info}"]
                if m == "joint":
                    lines.append("calibration: {mode: joint}")
                conf.write_text("\n".join(lines) + "\n")
                exe = build.artefact("daemon", "trackd", "trackd")
                p = subprocess.run([str(exe), "-c", str(conf), "--site", str(site), "--replay",
                                    str(csvlog)], capture_output=True, text=True)
                log.write(f"$ trackd -c {conf} --site {site} --replay {csvlog}\n{p.stderr}")
                if p.returncode != 0:
                    raise RuntimeError(p.stderr)
                pos = [json.loads(ln) for ln in p.stdout.splitlines() if '"POSITION"' in ln]
                for kind in ("rt", "smoothed"):
                    est = [(float(o["t"]), float(o["x"]), float(o["y"])) for o in pos if o["kind"] == kind]
                    res[(run, cell, m, kind)] = real.score(truth, zone_of, est)
    out = ["Mean error [m] (zone accuracy) on examples/flat_ble, trackd replay, smoothed / RT:", "",
           "| run | grid | " + " | ".join(label for _, label in REAL_METHODS) + " |",
           "|---|---|" + "---:|" * len(REAL_METHODS)]
    for run in real.RUNS:
        for cell in args.cells:
            cells = []
            for m, _ in REAL_METHODS:
                s, r = res[(run, cell, m, "smoothed")], res[(run, cell, m, "rt")]
                cells.append(f"{s['mean']:.2f} / {r['mean']:.2f} ({s['zone']:.0f} %)")
            out.append(f"| {run} | {cell:g} m | " + " | ".join(cells) + " |")
    text = "\n".join(out) + "\n"
    if args.output:
        Path(args.output).write_text(text)
    print(text, end="")
    return 0


def add_real_parser(sub) -> None:
    e = sub.add_parser("nosurvey-real", help="the joint calibration on examples/flat_ble")
    e.add_argument("--cells", type=lambda s: [float(v) for v in s.split(",")], default=[0.5, 1.0])
    e.add_argument("--workdir", default="nosurvey-real")
    e.add_argument("-o", "--output", help="also write the markdown table here")
