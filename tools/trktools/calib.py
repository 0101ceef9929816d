"""trk-calib: per-tag calibration offset from a capture of a person turning in place.

Seed sec. 3.6.2.2: a tag's offset is the mean difference between its measurements and the
radio map while its wearer makes a full rotation on a known spot. The offset holds the tag's
transmit power, its antenna and the mean body loss over all orientations, so the body
compensation models (zero mean over a rotation, docs/body.md) only add the orientation
dependent part. It goes into the entity's tag settings (trk_body_tag_t::offset_db) and is
subtracted from the tag's RSS before matching.

The capture (docs/capture-format.md) is decoded with the real parsers (libtrka); the
reference is the site's compiled radio map at the cell of the spot (what the tracker
matches against), or the site's radio model at the exact point (--reference model).

Per tag: RSS is averaged per AP over windows of --window seconds (so every orientation
weighs the same however many packets it produced), APs heard in fewer than --min-coverage of
the windows are left out (an AP that only hears the tag when it faces it would bias the
mean upwards), then

    offset = mean over the kept APs of (mean over windows of RSS + AP offset - reference).

Output: CSV on stdout (`tag,offset_db,std_db,n_aps,n_windows,n_packets`), optionally JSON.
Exit status: 0 success, 1 a tag had no usable AP, 2 bad usage or input.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from collections import defaultdict
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import capfile, trka
from .sitelib import Site


@dataclass
class Reading:
    t: float      # gateway time [s]
    tag: int
    ap: int       # AP wire id
    rss: float    # dBm


@dataclass
class TagOffset:
    tag: int
    offset_db: float            # NaN when no AP was usable
    std_db: float               # spread of the per-AP differences
    n_aps: int
    n_windows: int
    n_packets: int
    per_ap: Dict[int, float] = field(default_factory=dict)  # AP id -> mean difference [dB]


def read_capture(path) -> List[Reading]:
    """Every frame of every source of the capture, decoded with libtrka, in file order.
    Frames that name no AP take the source's fixed `ap=`; frames with neither are skipped."""
    header, records = capfile.read(path)
    parsers = {s.name: trka.Parser(s.adapter) for s in header.sources}
    fixed_ap = {s.name: s.ap for s in header.sources}
    out: List[Reading] = []

    def take(name: str, t: float, frames) -> None:
        for f in frames:
            ap = f.ap if f.ap is not None else fixed_ap[name]
            if ap is not None:
                out.append(Reading(t, int(f.tag), int(ap), float(f.rssi_dbm)))

    last_t = 0.0
    for r in records:
        if r.kind != "data":
            continue
        last_t = r.t_us / 1e6
        take(r.source_name, last_t, parsers[r.source_name].feed(r.data))
    for name, p in parsers.items():
        take(name, last_t, p.finish())
    return out


def reference(site: Site, x: float, y: float, floor: int, how: str) -> Dict[int, float]:
    """Reference RSS [dBm] per AP id at the spot: radio map cell ("map") or model ("model")."""
    if how == "map":
        cell = site.cell_at(floor, x, y)
        if cell is None:
            raise ValueError(f"({x}, {y}) on floor {floor} is not on the site's walkable grid")
        row = site.rss_map()[cell]
        return {a["id"]: float(row[i]) for i, a in enumerate(site.aps) if not math.isnan(row[i])}
    return {a["id"]: site.model_rss(i, x, y, site.rx_height_m, floor)
            for i, a in enumerate(site.aps) if a["floor"] == floor}


def tag_offsets(readings: Sequence[Reading], ref: Dict[int, float], ap_offset: Dict[int, float],
                tags: Optional[Sequence[int]] = None, window_s: float = 1.0,
                min_coverage: float = 0.5) -> List[TagOffset]:
    """The offset of every tag (all tags seen when tags is None), see the module docstring."""
    by_tag: Dict[int, List[Reading]] = defaultdict(list)
    for r in readings:
        by_tag[r.tag].append(r)
    out = []
    for tag in (sorted(by_tag) if tags is None else list(tags)):
        rs = by_tag.get(tag, [])
        if not rs:
            out.append(TagOffset(tag, math.nan, math.nan, 0, 0, 0))
            continue
        t0 = min(r.t for r in rs)
        n_win = int(math.floor((max(r.t for r in rs) - t0) / window_s)) + 1
        sums: Dict[Tuple[int, int], List[float]] = defaultdict(lambda: [0.0, 0])
        for r in rs:
            s = sums[(r.ap, int((r.t - t0) / window_s))]
            s[0] += r.rss
            s[1] += 1
        per_ap_win: Dict[int, List[float]] = defaultdict(list)
        for (ap, _), (total, n) in sums.items():
            per_ap_win[ap].append(total / n)
        diffs = {}
        for ap, means in per_ap_win.items():
            if ap not in ref or len(means) < min_coverage * n_win:
                continue
            diffs[ap] = float(np.mean(means)) + ap_offset.get(ap, 0.0) - ref[ap]
        vals = np.array(list(diffs.values()))
        out.append(TagOffset(tag, float(vals.mean()) if len(vals) else math.nan,
                             float(vals.std(ddof=1)) if len(vals) > 1 else 0.0 if len(vals) else math.nan,
                             len(vals), n_win, len(rs), diffs))
    return out


def _point(text: str) -> Tuple[float, float, int]:
    parts = text.split(",")
    if len(parts) not in (2, 3):
        raise argparse.ArgumentTypeError("expected X,Y or X,Y,FLOOR")
    try:
        return float(parts[0]), float(parts[1]), int(parts[2]) if len(parts) == 3 else 0
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None


def _tag(text: str) -> int:
    try:
        return trka.parse_tag(text, loose=True)[0]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"tag id '{text}' is not a tag address (0x11f4, 0x00124b0001020304, "
            "aa:bb:cc:dd:ee:ff, decimal)") from None


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="trk-calib", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--site", required=True, help="compiled site file (track-site compile)")
    p.add_argument("--capture", required=True, help="capture of the person turning in place (.trkcap)")
    p.add_argument("--at", required=True, type=_point, metavar="X,Y[,FLOOR]",
                   help="where the person stood [m, site coordinates]")
    p.add_argument("--tag", action="append", type=_tag, default=None, metavar="ID",
                   help="tag to calibrate (repeat; default: every tag in the capture)")
    p.add_argument("--from", dest="t_from", type=float, default=None, metavar="T",
                   help="ignore frames before this capture time [s since the epoch]")
    p.add_argument("--to", dest="t_to", type=float, default=None, metavar="T",
                   help="ignore frames after this capture time")
    p.add_argument("--reference", choices=("map", "model"), default="map",
                   help="radio map cell (default; what the tracker matches) or model at the point")
    p.add_argument("--window", type=float, default=1.0, help="averaging window [s] (default 1)")
    p.add_argument("--min-coverage", type=float, default=0.5,
                   help="keep APs heard in at least this share of the windows (default 0.5)")
    p.add_argument("--json", metavar="FILE", help="also write the result as JSON")
    return p


def main(argv: Optional[List[str]] = None) -> int:
    args = build_parser().parse_args(argv)
    if args.window <= 0 or not 0 <= args.min_coverage <= 1:
        print("trk-calib: --window must be > 0 and --min-coverage in [0, 1]", file=sys.stderr)
        return 2
    try:
        site = Site.load(args.site)
        readings = read_capture(args.capture)
        x, y, floor = args.at
        ref = reference(site, x, y, floor, args.reference)
    except (OSError, ValueError, capfile.CaptureError, RuntimeError) as e:
        print(f"trk-calib: {e}", file=sys.stderr)
        return 2
    readings = [r for r in readings if (args.t_from is None or r.t >= args.t_from) and
                (args.t_to is None or r.t <= args.t_to)]
    if not readings:
        print(f"trk-calib: {args.capture}: no frames in the chosen time range", file=sys.stderr)
        return 2
    ap_offset = {a["id"]: a["offset_db"] for a in site.aps}
    res = tag_offsets(readings, ref, ap_offset, args.tag, args.window, args.min_coverage)
    span = max(r.t for r in readings) - min(r.t for r in readings)
    print(f"# trk-calib: {args.capture} at ({x}, {y}) floor {floor}, reference {args.reference}, "
          f"{span:.0f} s")
    if span < 30:
        print("# warning: less than 30 s; a full turn at the seed's pace (45 deg / 15 s) takes 2 min")
    print("tag,offset_db,std_db,n_aps,n_windows,n_packets")
    bad = 0
    for r in res:
        print(f"{trka.tag_text(r.tag)},{r.offset_db:.2f},{r.std_db:.2f},{r.n_aps},{r.n_windows},{r.n_packets}")
        if r.n_aps == 0:
            print(f"trk-calib: tag {trka.tag_text(r.tag)}: no AP heard in {args.min_coverage:.0%} of the windows",
                  file=sys.stderr)
            bad += 1
    if args.json:
        doc = {"capture": str(args.capture), "site": str(args.site), "at": [x, y, floor],
               "reference": args.reference,
               "tags": [{"id": r.tag, "offset_db": None if math.isnan(r.offset_db) else round(r.offset_db, 3),
                         "std_db": None if math.isnan(r.std_db) else round(r.std_db, 3),
                         "n_aps": r.n_aps, "n_windows": r.n_windows, "n_packets": r.n_packets,
                         "per_ap": {str(k): round(v, 3) for k, v in sorted(r.per_ap.items())}}
                        for r in res]}
        with open(args.json, "w") as f:
            json.dump(doc, f, indent=1)
            f.write("\n")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
