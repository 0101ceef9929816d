"""Regression captures for trackd, made by the tools: trk-sim -> trk-replay (real ptys) ->
trk-capture.

    python -m trktools.regress --site-json tests/trackd/site.json --out tests/trackd/captures

For each scenario: the site JSON is compiled with track-site, trk-sim writes a capture and
its ground truth, trk-replay plays the capture into ptys and trk-capture records them (with
--time-scale equal to the replay speed and the simulated start as --time-origin, so the
recorded pace and times are the simulated ones up to scheduling jitter). The recorded
capture therefore went through a real tty; its header gets `command:` (this command), one
`notes:` line per pipeline step with its exact command line, and the simulator's `entity:`
lines. The ground truth is written next to it as <name>.truth.csv.
"""
from __future__ import annotations

import argparse
import json
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import List, Optional

from . import build, capfile

# People of tests/trackd/replay.yaml (alice 0x11f4; bob 0x2201/2/3 chest/back/arm; carol
# 0x3301) on tests/trackd/site.json (two 6 x 6 m rooms, door at x = 6, y = 2..3).
ALICE = {"name": "alice", "tags": [{"id": "0x11f4", "mount": "chest"}],
         "waypoints": [[1.5, 1.5], [5.0, 2.5], [7.0, 2.5], [10.5, 4.5], [10.5, 1.5]]}
BOB = {"name": "bob", "random_walk": 24, "speed_range": [1.0, 1.6], "start": [2.5, 4.5],
       "tags": [{"id": "0x2201", "mount": "chest"}, {"id": "0x2202", "mount": "back"},
                {"id": "0x2203", "mount": "left_wrist"}]}
CAROL = {"name": "carol", "tags": [{"id": "0x3301", "mount": "hand"}], "pause": 3,
         "waypoints": [[10.5, 4.5], [7.5, 2.5], [4.5, 2.5], [1.5, 4.5]]}

SCENARIOS = {
    "tools-sensniff": dict(people=[ALICE], adapter="sensniff", seed=11,
                           args=["--noise-db", "3"]),
    "tools-multi": dict(people=[ALICE, BOB, CAROL], adapter="nrf", seed=12,
                        args=["--noise-db", "4", "--loss", "0.05", "--device-offset-db", "2"]),
}
START = 1700000000.0


def _py(module: str) -> List[str]:
    return [sys.executable, "-m", module]


def make(name: str, site: Path, site_label: str, out_dir: Path, speed: float, argv: List[str],
         tmp: Path) -> Path:
    sc = SCENARIOS[name]
    scen = tmp / f"{name}.json"
    scen.write_text(json.dumps({"people": sc["people"]}, indent=1))
    sim_cap = tmp / f"{name}.sim.trkcap"
    truth = out_dir / f"{name}.truth.csv"
    common = ["--adapter", sc["adapter"], "--seed", str(sc["seed"]), "--start", str(START)] \
        + sc["args"]
    sim_cmd = ["trk-sim", "--site", site_label, "-o", f"{name}.sim.trkcap", "--truth",
               truth.name, "--scenario", f"{name}.json"] + common
    subprocess.run(_py("trktools.sim") + ["--site", str(site), "-o", str(sim_cap), "--truth",
                                          str(truth), "--scenario", str(scen)] + common,
                   check=True, capture_output=True, text=True)
    h_sim, _ = capfile.read(sim_cap)

    ready = tmp / f"{name}.ptys.json"
    rp_args = ["--speed", str(speed), "--start-on-usr1", "--ready-file", str(ready)]
    rp = subprocess.Popen(_py("trktools.replay") + [str(sim_cap)] + rp_args,
                          stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    end = time.monotonic() + 30
    while not ready.exists():
        if rp.poll() is not None or time.monotonic() > end:
            raise RuntimeError(f"trk-replay did not start: {rp.stderr.read()}")
        time.sleep(0.02)
    ptys = json.loads(ready.read_text())
    rec = tmp / f"{name}.rec.trkcap"
    cap_args = ["--time-scale", str(speed), "--time-origin", str(START), "-q"]
    ports = []
    for s in h_sim.sources:
        spec = f"{ptys[s.name]},adapter={s.adapter},name={s.name}"
        if s.ap is not None:
            spec += f",ap={s.ap}"
        ports += ["--port", spec]
    cp = subprocess.Popen(_py("trktools.capture") + ["-o", str(rec)] + ports + cap_args,
                          stderr=subprocess.PIPE, text=True)
    while not rec.exists() or rec.read_text().count(" !open") < len(h_sim.sources):
        if cp.poll() is not None or time.monotonic() > end:
            raise RuntimeError(f"trk-capture did not open the ptys: {cp.stderr.read()}")
        time.sleep(0.02)
    rp.send_signal(signal.SIGUSR1)
    if cp.wait(timeout=600) != 0 or rp.wait(timeout=60) != 0:
        raise RuntimeError(f"pipeline failed: {cp.stderr.read()} {rp.stderr.read()}")

    h, recs = capfile.read(rec)
    if capfile.source_streams(recs, h) != capfile.source_streams(*reversed(capfile.read(sim_cap))):
        raise RuntimeError(f"{name}: the bytes recorded through the ptys differ from the "
                           "simulated ones")
    h.command = shlex.join(["python", "-m", "trktools.regress"] + argv)
    h.site = site_label
    port_words = " ".join(f"--port <pty of {s.name}>,adapter={s.adapter},name={s.name}"
                          + (f",ap={s.ap}" if s.ap is not None else "") for s in h_sim.sources)
    h.notes = [f"made by the tools through real ptys: {h_sim.notes[0] if h_sim.notes else ''}",
               "step 1: " + shlex.join(sim_cmd) + f"  (scenario {name} of trktools/regress.py)",
               f"step 2: trk-replay {name}.sim.trkcap " + shlex.join(rp_args[:3]),
               f"step 3: trk-capture -o {name}.trkcap {port_words} "
               + shlex.join(cap_args[:-1])]
    h.extra = h_sim.extra
    for s in h.sources:
        s.device = ""   # the pty numbers of one run: noise in a diff
    out = out_dir / f"{name}.trkcap"
    with capfile.Writer(str(out), h) as w:
        for r in recs:
            w.record(r)
    return out


def main(argv: Optional[List[str]] = None) -> int:
    raw = sys.argv[1:] if argv is None else list(argv)
    p = argparse.ArgumentParser(prog="python -m trktools.regress",
                                description="Write trackd regression captures made by trk-sim "
                                            "-> trk-replay (ptys) -> trk-capture.")
    p.add_argument("--site-json", required=True, help="site JSON (compiled with track-site)")
    p.add_argument("--out", required=True, help="directory for <scenario>.trkcap and .truth.csv")
    p.add_argument("--speed", type=float, default=4.0, help="replay speed (4)")
    p.add_argument("--scenario", action="append", choices=sorted(SCENARIOS),
                   help="only these scenarios (default: all)")
    args = p.parse_args(raw)
    out_dir = Path(args.out)
    out_dir.mkdir(parents=True, exist_ok=True)
    ts = build.need(build.artefact("daemon", "track-site", "track-site"), "track-site")
    tmp = Path(tempfile.mkdtemp(prefix="trk-regress."))
    try:
        site = tmp / "site.site"
        subprocess.run([str(ts), "compile", args.site_json, "-o", str(site)], check=True,
                       capture_output=True)
        for name in args.scenario or sorted(SCENARIOS):
            for attempt in range(3):
                try:
                    out = make(name, site, args.site_json, out_dir, args.speed, raw, tmp)
                    break
                except RuntimeError as e:
                    # Another process may open a freed /dev/pts number it still retries
                    # (a reconnecting daemon) and read some of the bytes: try again.
                    print(f"regress: {e}; trying again", file=sys.stderr)
            else:
                return 1
            print(f"wrote {out}")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
