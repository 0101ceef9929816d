"""trk-eval: run captures through the tracker and compare with ground truth.

Two ways to get positions, both the product's own code:
  * --via bindings (default): trackd replays the capture only for its windows (its parsers,
    entity registry and aggregator at --window; MEASUREMENT objects, time = window centre),
    and each entity's windows go through libtrack's tracker in the bindings (and, with
    --baseline, its baselines);
  * --via trackd: the real daemon replays the capture (`trackd -c CONFIG --site SITE
    --replay CAPTURE`) and its POSITION JSON lines are read back;
  * or --positions FILE: POSITION JSON lines recorded earlier (docs/output-format.md).

Errors are 2-D Euclidean distances (seed eq. 2.4) between each position and the ground truth
interpolated at the position's time; room accuracy is the share of positions whose room is
the true room.  Statistics per trajectory (truth file x entity) and overall, per kind (rt,
smoothed, basic, wls): n, mean, std, median, p95, room accuracy.
"""
from __future__ import annotations

import argparse
import csv
import io
import json
import math
import os
import subprocess
import sys
from collections import defaultdict
from pathlib import Path
from typing import Dict, Iterable, List, Optional, Sequence, Tuple

import numpy as np

from . import build, capfile

KINDS_ORDER = ("rt", "smoothed", "basic", "wls")


# -- ground truth -------------------------------------------------------------------------
class Truth:
    """One entity's ground truth: rows sorted by time."""

    def __init__(self, t, x, y, floor, room):
        order = np.argsort(t, kind="stable")
        self.t = np.asarray(t, float)[order]
        self.x = np.asarray(x, float)[order]
        self.y = np.asarray(y, float)[order]
        self.floor = np.asarray(floor, int)[order]
        self.room = [room[i] for i in order]

    def at(self, t: float) -> Optional[Tuple[float, float, int, str]]:
        """Interpolated (x, y), floor and room of the nearest row; None outside the time span."""
        if len(self.t) == 0 or t < self.t[0] - 1e-6 or t > self.t[-1] + 1e-6:
            return None
        x = float(np.interp(t, self.t, self.x))
        y = float(np.interp(t, self.t, self.y))
        i = int(np.clip(np.searchsorted(self.t, t), 0, len(self.t) - 1))
        if i > 0 and abs(self.t[i - 1] - t) <= abs(self.t[i] - t):
            i -= 1
        return x, y, int(self.floor[i]), self.room[i]


def load_truth(path) -> Dict[str, Truth]:
    """Ground-truth CSV (docs/tools.md): t,entity,x,y[,floor][,room][,heading]."""
    rows: Dict[str, List[list]] = defaultdict(list)
    with open(path, newline="") as f:
        r = csv.DictReader(f)
        need = {"t", "entity", "x", "y"}
        if not r.fieldnames or not need <= set(r.fieldnames):
            raise ValueError(f"{path}:1: ground truth needs columns t,entity,x,y "
                             f"(got {','.join(r.fieldnames or [])})")
        for n, row in enumerate(r, start=2):
            try:
                rows[row["entity"]].append([float(row["t"]), float(row["x"]), float(row["y"]),
                                            int(row.get("floor") or 0), row.get("room") or ""])
            except (TypeError, ValueError) as e:
                raise ValueError(f"{path}:{n}: {e}") from None
    return {e: Truth(*zip(*v)) for e, v in rows.items()}


# -- positions ----------------------------------------------------------------------------
def load_positions(path_or_lines) -> List[dict]:
    """POSITION objects from JSON lines (other classes are skipped)."""
    lines = (Path(path_or_lines).read_text().splitlines()
             if isinstance(path_or_lines, (str, os.PathLike)) else path_or_lines)
    out = []
    for n, ln in enumerate(lines, start=1):
        ln = ln.strip()
        if not ln:
            continue
        try:
            obj = json.loads(ln)
        except json.JSONDecodeError as e:
            raise ValueError(f"{path_or_lines}:{n}: not JSON: {e}") from None
        if obj.get("class") == "POSITION":
            out.append(obj)
    return out


# -- running the tracker ------------------------------------------------------------------
def entities_from_header(h: capfile.Header) -> Dict[int, Tuple[str, int]]:
    """tag id -> (entity, tag slot) from the `entity:` header lines trk-sim writes."""
    out = {}
    for k, v in h.extra:
        if k != "entity":
            continue
        name, *kv = v.split()
        for item in kv:
            if item.startswith("tags="):
                for slot, t in enumerate(item[5:].split(",")):
                    out[int(t, 0)] = (name, slot)
    return out


def parse_entity_opt(specs: Sequence[str]) -> Dict[int, Tuple[str, int]]:
    """--entity NAME=TAG[,TAG...] -> tag id -> (entity, slot)."""
    out = {}
    for s in specs:
        name, _, tags = s.partition("=")
        if not name or not tags:
            raise ValueError(f"--entity {s}: expected NAME=TAG[,TAG...]")
        for slot, t in enumerate(tags.split(",")):
            out[int(t, 0)] = (name, slot)
    return out


# A fast replay of one capture, as trk-eval gives it to trackd; the tail turns the per-tag
# calibration off (the windows and the tracker see the readings as heard) and ends in the
# `output:` map, so a caller can add output keys after it.
def _replay_head(capture) -> List[str]:
    return ["sources:", "  - name: replay", "    type: replay", f"    path: {json.dumps(str(capture))}"]


_REPLAY_TAIL = ["calibration:", "  mode: none", "log:", "  level: warning", "output:", "  stdout: true"]


def windows_config(capture, tags: Dict[int, Tuple[str, int]], window_s: float) -> str:
    """A trackd config that replays capture and prints each closed window (MEASUREMENT
    objects) of the entities in tags (tag id -> (entity, slot)), aggregated by trackd's own
    registry at window_s; the tracker's positions are not read, the calibration is off so the
    windows are the readings as heard."""
    ents: Dict[str, Dict[int, int]] = defaultdict(dict)
    for tag, (ent, slot) in tags.items():
        ents[ent][slot] = tag
    lines = _replay_head(capture) + ["aggregator:", f"  window: {window_s!r}", "entities:"]
    for ent, slots in ents.items():
        if sorted(slots) != list(range(len(slots))):
            raise ValueError(f"entity {ent}: tag slots {sorted(slots)} are not 0..{len(slots) - 1}")
        lines += [f"  - id: {json.dumps(ent)}",
                  "    tags: [" + ", ".join(f"0x{slots[k]:x}" for k in range(len(slots))) + "]"]
    return "\n".join(lines + _REPLAY_TAIL + ["  measurements: true"]) + "\n"


def _replay(capture, site_path, config_text: Optional[str] = None, config=None,
            trackd=None) -> List[str]:
    """stdout lines of the real trackd replaying capture as fast as possible, with the config
    file given or one written from config_text."""
    import tempfile
    exe = Path(trackd) if trackd else build.artefact("daemon", "trackd", "trackd")
    build.need(exe, "trackd")
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", prefix="trk-eval.") as tmp:
        if config is None:
            tmp.write(config_text or "")
            tmp.flush()
            config = tmp.name
        cmd = [str(exe), "-c", str(config), "--site", str(site_path), "--replay", str(capture)]
        p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} exited with {p.returncode}: {p.stderr.strip()}")
    return p.stdout.splitlines()


def windows_from_capture(path, site_path, tags: Dict[int, Tuple[str, int]], window_s: float,
                         trackd=None):
    """Per entity, the windows in time order: [(t_centre, [{ap: mean rss} per tag slot])],
    made by trackd itself replaying the capture (its parsers, entity registry and aggregator,
    read back from its MEASUREMENT objects, RSS to 0.01 dB), so the tools carry no second
    aggregator that could disagree with the daemon's."""
    lines = _replay(path, site_path, windows_config(Path(path).resolve(), tags, window_s), trackd=trackd)
    out: Dict[str, list] = defaultdict(list)
    for ln in lines:
        o = json.loads(ln)
        if o.get("class") == "MEASUREMENT":
            out[o["entity"]].append((float(o["t"]), [{int(a): float(r) for a, r in t["aps"]}
                                                     for t in o["tags"]]))
    return dict(out)


def tracker_site(site_path):
    """libtrack.Site (the tracker engineer's bindings) over a site file loaded by sitelib:
    the same trk_site_t, handed across the two cffi instances by address."""
    from . import ffi as tffi
    from . import libtrack, sitelib
    s = sitelib.Site.load(site_path)
    sffi, _ = sitelib.load()
    ffi, _ = tffi.load()
    ptr = ffi.cast("trk_site_t *", int(sffi.cast("uintptr_t", s.c)))
    return libtrack.Site(ptr, [s])


def run_bindings(capture, site_path, tags, window_s=1.0, baselines=(), trackd=None,
                 **settings) -> List[dict]:
    """POSITION-like dicts from libtrack's tracker (and baselines) over trackd's windows of a
    capture."""
    from . import libtrack
    site = tracker_site(site_path)
    wins = windows_from_capture(capture, site_path, tags, window_s, trackd)
    out = []

    def pos(ent, kind, p_t, x, y, room):
        out.append({"class": "POSITION", "entity": ent, "t": p_t, "kind": kind, "x": x, "y": y,
                    "room": site.room_name(room) or ""})
    for ent, seq in sorted(wins.items()):
        trk = libtrack.Tracker(site, **settings)
        prev_t = None
        for t, meas in seq:
            meas = [m for m in meas]
            if not any(meas):
                continue
            dt = window_s if prev_t is None else t - prev_t
            prev_t = t
            res = trk.update(meas, dt=dt, t=t)
            if res.rt is not None:
                pos(ent, "rt", res.rt.t, res.rt.x, res.rt.y, res.rt.room)
            for p in res.smoothed:
                pos(ent, "smoothed", p.t, p.x, p.y, p.room)
            for b in baselines:
                try:
                    f = getattr(libtrack, b)(site, meas)
                except libtrack.TrkError:
                    continue
                pos(ent, b, t, f.x, f.y, f.room)
        for p in trk.flush():
            pos(ent, "smoothed", p.t, p.x, p.y, p.room)
    return out


def trackd_config(capture, header: capfile.Header, settings: Dict[str, int]) -> str:
    """A trackd config (docs/config.md) for replaying capture: its entities and tags (with
    their body mounts) from the `entity:` header lines, the tracker settings given. trackd's
    per-tag calibration is off, so trackd and `--via bindings` run the same tracker on the
    same windows (give --config to evaluate trackd's defaults)."""
    lines = _replay_head(capture) + ["entities:"]
    n = 0
    for k, v in header.extra:
        if k != "entity":
            continue
        name, *kv = v.split()
        fields = dict(item.split("=", 1) for item in kv if "=" in item)
        tags = fields.get("tags", "").split(",")
        mounts = fields.get("mounts", "").split(",") if "mounts" in fields else []
        lines += [f"  - id: {json.dumps(name)}", "    tags:"]
        for i, t in enumerate(tags):
            m = mounts[i] if i < len(mounts) else "none"
            lines.append(f"      - {{id: {t}}}" if m == "none" else f"      - {{id: {t}, body: {m}}}")
        n += 1
    if not n:
        raise ValueError(f"{capture}: no `entity:` header lines; give --config")
    keys = {"max_paths": "max_paths", "lag": "lag", "n_strongest": "strongest"}
    if settings:
        lines.append("tracker:")
        lines += [f"  {keys[k]}: {v}" for k, v in settings.items()]
    return "\n".join(lines + _REPLAY_TAIL) + "\n"


def run_trackd(capture, site_path, config=None, trackd=None,
               settings: Optional[Dict[str, int]] = None) -> List[dict]:
    """POSITION objects from the real trackd replaying the capture as fast as possible;
    without config, one is made from the capture's header (trackd_config())."""
    text = None
    if config is None:
        h, _ = capfile.read(capture)
        text = trackd_config(Path(capture).resolve(), h, settings or {})
    return load_positions(_replay(capture, site_path, text, config, trackd))


# -- comparison ---------------------------------------------------------------------------
def compare(truth: Dict[str, Truth], positions: Iterable[dict], time_shift_s: float = 0.0,
            floors: bool = False):
    """{(entity, kind): (errors [m], room hits [bool or None])}; positions of entities
    without truth, or outside the truth's time span, are left out. With floors, a third list
    per key: floor hits (the position's floor is the truth's). The error is the distance in
    the plane, whatever the floors."""
    res: Dict[Tuple[str, str], tuple] = {}
    for p in positions:
        tr = truth.get(str(p.get("entity")))
        if tr is None or "x" not in p or "y" not in p:
            continue
        at = tr.at(float(p["t"]) + time_shift_s)
        if at is None:
            continue
        x, y, fl, room = at
        lists = res.setdefault((str(p["entity"]), p.get("kind", "rt")), ([], [], []) if floors else ([], []))
        lists[0].append(math.hypot(float(p["x"]) - x, float(p["y"]) - y))
        lists[1].append((p.get("room") or "") == room if room else None)
        if floors:
            lists[2].append(int(p.get("floor", 0)) == fl)
    return res


def multi_floor(truth: Dict[str, Truth]) -> bool:
    """Does any entity's ground truth visit more than one floor?"""
    return any(len(set(tr.floor.tolist())) > 1 for tr in truth.values())


def stats(errors: Sequence[float], hits: Sequence[Optional[bool]],
          floor_hits: Optional[Sequence[bool]] = None) -> dict:
    e = np.asarray(errors, float)
    h = [v for v in hits if v is not None]
    out = {"n": int(len(e)), "mean": float(e.mean()) if len(e) else math.nan,
           "std": float(e.std()) if len(e) else math.nan,
           "median": float(np.median(e)) if len(e) else math.nan,
           "p95": float(np.percentile(e, 95)) if len(e) else math.nan,
           "room_acc": (100.0 * sum(h) / len(h)) if h else math.nan}
    if floor_hits is not None:
        out["floor_acc"] = (100.0 * sum(floor_hits) / len(floor_hits)) if floor_hits else math.nan
    return out


def summarize(runs: List[Tuple[str, Dict[Tuple[str, str], tuple]]]) -> List[dict]:
    """Rows per trajectory and kind, then the overall rows per kind."""
    rows, overall = [], defaultdict(lambda: ([], [], []))
    kind_key = lambda k: (KINDS_ORDER.index(k) if k in KINDS_ORDER else 99, k)
    with_floors = any(len(v) > 2 for _, res in runs for v in res.values())
    for run, res in runs:
        for (ent, kind) in sorted(res, key=lambda ek: (ek[0], kind_key(ek[1]))):
            lists = res[(ent, kind)]
            traj = f"{run}:{ent}" if run else ent
            rows.append({"trajectory": traj, "kind": kind, **stats(*lists)})
            for k, v in enumerate(lists):
                overall[kind][k].extend(v)
    for kind in sorted(overall, key=kind_key):
        lists = overall[kind] if with_floors else overall[kind][:2]
        rows.append({"trajectory": "overall", "kind": kind, **stats(*lists)})
    return rows


COLUMNS = [("trajectory", "trajectory"), ("kind", "kind"), ("n", "n"), ("mean", "mean [m]"),
           ("std", "std [m]"), ("median", "median [m]"), ("p95", "p95 [m]"),
           ("room_acc", "room acc [%]")]


def _cell(row, key):
    v = row[key]
    if isinstance(v, float):
        return "-" if math.isnan(v) else (f"{v:.1f}" if key.endswith("_acc") else f"{v:.2f}")
    return str(v)


def _columns(rows: List[dict]):
    """COLUMNS, and the floor accuracy when the rows have it (a multi-floor truth)."""
    if rows and all("floor_acc" in r for r in rows):
        return COLUMNS + [("floor_acc", "floor acc [%]")]
    return COLUMNS


def format_table(rows: List[dict], fmt: str = "text") -> str:
    """The rows as an aligned text table, a markdown table or CSV."""
    cols = _columns(rows)
    if fmt == "csv":
        s = io.StringIO()
        w = csv.writer(s, lineterminator="\n")
        w.writerow([k for k, _ in cols])
        for r in rows:
            w.writerow(["" if isinstance(r[k], float) and math.isnan(r[k]) else
                        (f"{r[k]:.4f}" if isinstance(r[k], float) else r[k]) for k, _ in cols])
        return s.getvalue()
    head = [h for _, h in cols]
    body = [[_cell(r, k) for k, _ in cols] for r in rows]
    if fmt == "markdown":
        out = ["| " + " | ".join(head) + " |",
               "|" + "|".join("---" if i < 2 else "---:" for i in range(len(head))) + "|"]
        out += ["| " + " | ".join(b) + " |" for b in body]
        return "\n".join(out) + "\n"
    widths = [max(len(x) for x in col) for col in zip(head, *body)]
    line = lambda cells: "  ".join(c.ljust(w) if i < 2 else c.rjust(w)
                                   for i, (c, w) in enumerate(zip(cells, widths)))
    return "\n".join([line(head)] + [line(b) for b in body]) + "\n"


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="trk-eval",
        description="Compare tracker positions with ground truth: mean, std, median, p95 error "
                    "and room accuracy, per trajectory and overall. Positions come from "
                    "running captures through libtrack (bindings) or trackd, or from POSITION "
                    "JSON lines.")
    p.add_argument("--capture", action="append", default=[], help="capture to run (repeatable)")
    p.add_argument("--positions", action="append", default=[],
                   help="POSITION JSON lines file instead of a capture (repeatable)")
    p.add_argument("--truth", action="append", default=[],
                   help="ground-truth CSV, one per --capture/--positions in the same order "
                        "(default: <capture stem>.truth.csv)")
    p.add_argument("--site", help="compiled site file (needed to run a capture)")
    p.add_argument("--via", choices=("bindings", "trackd"), default="bindings",
                   help="track trackd's windows with the libtrack bindings (default) or run the "
                        "trackd binary's own tracker")
    p.add_argument("--config", help="trackd config (with --via trackd; default: one made from "
                   "the capture's `entity:` header lines and the tracker options here)")
    p.add_argument("--trackd", help="trackd binary (default: <build>/daemon/trackd/trackd)")
    p.add_argument("--entity", action="append", default=[], metavar="NAME=TAG[,TAG]",
                   help="tags of an entity (default: the capture's `entity:` header lines)")
    p.add_argument("--window", type=float, default=1.0, help="aggregation window [s] (1)")
    p.add_argument("--max-paths", type=int, help="tracker MP (default: the library's, 100)")
    p.add_argument("--lag", type=int, help="smoothing delay L in updates (default 9)")
    p.add_argument("--n-strongest", type=int, help="APs per tag and update (default 10)")
    p.add_argument("--baseline", action="append", default=[], choices=("basic", "wls"),
                   help="also evaluate a baseline (repeatable)")
    p.add_argument("--time-shift", type=float, default=0.0, metavar="S",
                   help="add S seconds to position times before comparing")
    p.add_argument("--format", choices=("text", "markdown", "csv"), default="text",
                   help="table format (default text)")
    p.add_argument("--save-positions", metavar="FILE",
                   help="also write the positions as JSON lines (for trk-plot paths)")
    p.add_argument("-o", "--output", help="write the table here instead of stdout")
    return p


def _default_truth(path: str) -> str:
    base = path[:-7] if path.endswith(".trkcap") else path.rsplit(".", 1)[0]
    return base + ".truth.csv"


def main(argv: Optional[List[str]] = None) -> int:
    args = build_parser().parse_args(argv)
    inputs = [("capture", c) for c in args.capture] + [("positions", p) for p in args.positions]
    if not inputs:
        print("trk-eval: give --capture or --positions", file=sys.stderr)
        return 2
    if args.truth and len(args.truth) != len(inputs):
        print("trk-eval: give one --truth per --capture/--positions, or none", file=sys.stderr)
        return 2
    settings = {k: v for k, v in (("max_paths", args.max_paths), ("lag", args.lag),
                                  ("n_strongest", args.n_strongest)) if v is not None}
    runs, saved = [], []
    try:
        for i, (what, path) in enumerate(inputs):
            truth = load_truth(args.truth[i] if args.truth else _default_truth(path))
            if what == "positions":
                pos = load_positions(path)
            elif args.via == "trackd":
                if not args.site:
                    raise ValueError("--via trackd needs --site")
                pos = run_trackd(path, args.site, args.config, args.trackd, settings)
            else:
                if not args.site:
                    raise ValueError("running a capture needs --site")
                h, _ = capfile.read(path)
                tags = parse_entity_opt(args.entity) if args.entity else entities_from_header(h)
                if not tags:
                    raise ValueError(f"{path}: no `entity:` header lines; give --entity")
                pos = run_bindings(path, args.site, tags, args.window, args.baseline, args.trackd,
                                   **settings)
            saved += pos
            name = Path(path).name
            for suffix in (".trkcap", ".jsonl", ".json"):
                if name.endswith(suffix):
                    name = name[:-len(suffix)]
            runs.append((name if len(inputs) > 1 else "",
                         compare(truth, pos, args.time_shift, floors=multi_floor(truth))))
    except (ValueError, OSError, RuntimeError, capfile.CaptureError) as e:
        print(f"trk-eval: {e}", file=sys.stderr)
        return 2
    text = format_table(summarize(runs), args.format)
    if args.save_positions:
        with open(args.save_positions, "w") as f:
            for p in saved:
                f.write(json.dumps(p) + "\n")
    if args.output:
        Path(args.output).write_text(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
