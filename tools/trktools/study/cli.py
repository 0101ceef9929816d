"""trk-study's command line: the registry of parts and main()."""
from __future__ import annotations

import argparse
import json
import shlex
import sys
import time
from pathlib import Path
from typing import List, Optional

import numpy as np

from .. import build, floorstudy, real, realeval
from .. import sitelib
from .common import (
    Config, MODELS_TRACK, START_ROOMS, calib_shift, compile_site, rooms_visited, trajectories)
from .noise import part_noise
from .proto import part_proto
from .realistic import part_realistic
from .report import _header
from .sens import part_sens
from .tags import part_tags


# -- the registry of parts ------------------------------------------------------------------
class Run:
    """What a part gets: the configuration, the office walks, the compiled sites, the
    command-line options, and where its summary numbers go."""

    def __init__(self, cfg: Config, args, people, sim_path, simsite, sites, setup):
        self.cfg, self.args, self.people, self.sim_path = cfg, args, people, sim_path
        self.simsite, self.sites, self.setup = simsite, sites, setup
        self.summary: dict = {}


def _noise(r: Run):
    r.summary["noise"] = part_noise(r.cfg, r.people, r.sim_path, r.setup)


def _sens(r: Run):
    part_sens(r.cfg, r.people, r.sim_path, r.setup, r.sites)


def _proto(r: Run):
    part_proto(r.cfg, r.people, r.sim_path, r.setup)


def _realistic(r: Run):
    part_realistic(r.cfg, r.sim_path, r.sites, r.simsite, r.setup)


def _tags(r: Run):
    part_tags(r.cfg, r.sim_path, r.simsite, r.setup)


def _real(r: Run):
    realeval.write(r.cfg.out, r.cfg.work / "real", r.cfg.quick, real.parse_tracker_opts(r.args.tracker),
                   r.cfg.command, aggregator=real.parse_tracker_opts(r.args.aggregator, "--aggregator"))


def _floors(r: Run):
    floorstudy.write(r.cfg.out, r.cfg.work / "floors", r.cfg.quick, r.cfg.command)


# (parts it serves, what it is called in the progress line, runner, uses the office walks).
# One runner may serve several parts (the sensitivity tables share their runs); the order is
# the order of the runs.
PARTS = (
    (("noise",), "noise study", _noise, True),
    (("grid", "mp", "semantic", "model", "lag", "nstrongest"), "sensitivity", _sens, True),
    (("proto",), "prototype", _proto, True),
    (("realistic",), "realistic mode", _realistic, True),
    (("tags",), "tags study", _tags, True),
    (("real",), "real data", _real, False),
    (("floors",), "floors", _floors, False),
)
ALL_PARTS = tuple(name for names, _, _, _ in PARTS for name in names)


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="trk-study", description="trk-study: the seed's ch. 2 / ch. 3 "
                                "studies on the example office, real-data and floor studies, as markdown + PNG.")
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


def _sites(cfg: Config):
    """The office compiled as the parts asked need it."""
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
    return sim_path, simsite, sites


def _walks(cfg: Config, simsite, write: bool):
    people = trajectories(simsite, cfg.n_traj, cfg.length_m, cfg.speed)
    lens = [float(np.sum(np.hypot(np.diff(p.x), np.diff(p.y)))) for p in people]
    setup = (f"Site {cfg.site_json.name} ({simsite.n_cells} cells of 1 m, {simsite.n_aps} APs, "
             f"model {simsite.model}); {len(people)} trajectories of {np.mean(lens):.1f} m at "
             f"{cfg.speed} m/s (seeded random walks through doors, starting in "
             f"{', '.join(START_ROOMS[:len(people)])}); {cfg.reps} repetition(s) per setting; "
             f"PF/PFS with {cfg.particles} particles (the seed used as many as MP = 1000).")
    if write:
        md = [_header(cfg, "Trajectories", setup), "| trajectory | length [m] | duration [s] | rooms visited |",
              "|---|---:|---:|---|"]
        for p, L in zip(people, lens):
            md.append(f"| {p.name} | {L:.1f} | {p.duration:.0f} | {' > '.join(rooms_visited(simsite, p))} |")
        (cfg.out / "trajectories.md").write_text("\n".join(md) + "\n")
    return people, setup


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
    chosen = [p for p in PARTS if any(n in cfg.parts for n in p[0])]
    try:
        sim_path, simsite, sites = _sites(cfg)
    except (RuntimeError, build.MissingBuild) as e:
        print(f"trk-study: {e}", file=sys.stderr)
        return 2
    people, setup = _walks(cfg, simsite, write=any(p[3] for p in chosen))
    run = Run(cfg, args, people, sim_path, simsite, sites, setup)
    for names, label, runner, _ in chosen:
        try:
            runner(run)
        except (ValueError, RuntimeError, build.MissingBuild) as e:
            print(f"trk-study: {label}: {e}", file=sys.stderr)
            return 2
        print(f"trk-study: {label} done ({time.time() - t0:.0f} s)", flush=True)
    if run.summary:   # table 2.2 numbers (machine-readable); partial runs leave it alone
        (cfg.out / "summary.json").write_text(json.dumps(
            {"command": cfg.command, "seconds": round(time.time() - t0, 1), **run.summary}, indent=1))
    print(f"trk-study: wrote {cfg.out} in {time.time() - t0:.0f} s")
    return 0
