"""trk-plot-site: plot a site JSON (walls by material, doors, rooms, obstacles, APs, AP sets),
optionally over the walkable cells or one AP's radio map exported by `track-site export`.

    trk-plot-site SITE.json -o office.png
    trk-plot-site SITE.json --cells cells.csv -o cells.png             # cells coloured by room
    trk-plot-site SITE.json --rss rss.csv --ap 12 -o rss12.png         # radio map of AP 12
    trk-plot-site SITE.json --site office.site --ap 12 -o rss12.png    # runs track-site export

The geometry is read from the JSON with the json module (no reimplementation of the
compiler); cells and radio map values come from the compiled site through the CSV export.
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
from typing import Dict, List, Optional

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Polygon, Rectangle  # noqa: E402

# Colours after seed fig. 2.4: concrete light grey, drywall yellow, wood brown, glazing grey/blue.
MATERIAL_STYLE = {
    "concrete": ("#9e9e9e", 3.0), "concrete_thick": ("#757575", 4.0),
    "layered_drywall": ("#e6c619", 1.6), "plasterboard": ("#f0dc6e", 1.2),
    "wood": ("#8d5524", 3.0), "glass": ("#64b5f6", 1.6), "glass_thick": ("#42a5f5", 2.0),
    "glass_blinds": ("#455a64", 2.5), "metallised_glass": ("#263238", 2.5),
    "brick": ("#b0413e", 2.5), "metal": ("#000000", 3.0), "air": ("#cccccc", 0.5),
}
SET_STYLE = [("*", "tab:red", 15), ("D", "tab:orange", 8), ("s", "tab:green", 7)]


def _floor_index(site: dict, value) -> int:
    if value is None:
        return 0
    if isinstance(value, str):
        names = [f.get("name") for f in site.get("floors", [])]
        return names.index(value) if value in names else -1
    return int(value)


def _segments(site: dict, floor: int):
    for w in site.get("walls", []):
        if _floor_index(site, w.get("floor")) != floor:
            continue
        mat = w.get("material", "")
        if "points" in w:
            pts = list(w["points"])
            if w.get("closed"):
                pts.append(pts[0])
            for a, b in zip(pts, pts[1:]):
                yield a, b, mat
        else:
            yield w["from"], w["to"], mat


def read_csv(path: str) -> List[Dict[str, str]]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def export_csv(track_site: str, site_file: str, ap: Optional[str]) -> Dict[str, str]:
    """Run `track-site export` into a temporary directory; returns the CSV paths."""
    tmp = tempfile.mkdtemp(prefix="trk-plot-site-")
    out = {"cells": os.path.join(tmp, "cells.csv")}
    cmd = [track_site, "export", site_file, "--cells", out["cells"]]
    if ap is not None:
        out["rss"] = os.path.join(tmp, "rss.csv")
        cmd += ["--rss", out["rss"], "--ap", str(ap)]
    subprocess.run(cmd, check=True)
    return out


def find_track_site() -> Optional[str]:
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.normpath(os.path.join(here, "..", ".."))
    for cand in (shutil.which("track-site"),
                 os.path.join(root, "build", "daemon", "track-site", "track-site"),
                 os.path.join(root, "build-site", "daemon", "track-site", "track-site")):
        if cand and os.access(cand, os.X_OK):
            return cand
    return None


def plot(site: dict, out: str, floor: int = 0, cells: Optional[List[dict]] = None,
         rss: Optional[List[dict]] = None, ap: Optional[str] = None, sets=None,
         title: Optional[str] = None) -> None:
    xs, ys = [], []
    for a, b, _ in _segments(site, floor):
        xs += [a[0], b[0]]
        ys += [a[1], b[1]]
    for r in site.get("rooms", []):
        xs += [p[0] for p in r["polygon"]]
        ys += [p[1] for p in r["polygon"]]
    w = max(xs) - min(xs) if xs else 10.0
    h = max(ys) - min(ys) if ys else 10.0
    width_in = min(18.0, 2.0 + w / 5.0)
    fig, ax = plt.subplots(figsize=(width_in, 2.2 + (width_in - 1.5) * h / max(w, 1e-6)))
    cell_m = float(site.get("grid", {}).get("cell_m", 1.0))
    if rss:
        rows = [r for r in rss if int(r["floor"]) == floor]
        if rows:
            size = _pitch(rows, cell_m)
            vals = [float(r["rss_dbm"]) for r in rows]
            sc = ax.scatter([float(r["x"]) for r in rows], [float(r["y"]) for r in rows],
                            c=vals, cmap="viridis", marker="s",
                            s=_marker_area(ax, fig, size, w, h), linewidths=0, zorder=1)
            fig.colorbar(sc, ax=ax, label="model RSS of AP %s [dBm]" % ap, shrink=0.8,
                         pad=0.01)
    elif cells:
        rows = [r for r in cells if int(r["floor"]) == floor]
        size = _pitch(rows, cell_m)
        cmap = plt.get_cmap("tab20")
        for r in rows:
            room = int(r["room"])
            ax.add_patch(Rectangle((float(r["x"]) - size / 2, float(r["y"]) - size / 2),
                                   size, size, lw=0, alpha=0.35, zorder=1,
                                   color=cmap(room % 20) if room >= 0 else "#bbbbbb"))
    for r in site.get("rooms", []):
        if _floor_index(site, r.get("floor")) != floor:
            continue
        pts = r["polygon"]
        if not (rss or cells):
            ax.add_patch(Polygon(pts, closed=True, fc="#f7f7f2", ec="none", zorder=0))
        # Name near the top edge, clear of the ceiling nodes in the middle.
        cx = sum(p[0] for p in pts) / len(pts)
        top = max(p[1] for p in pts)
        ax.text(cx, top - 0.35, r["name"], ha="center", va="top", fontsize=6,
                color="#444444", zorder=5)
    for o in site.get("obstacles", []):
        if _floor_index(site, o.get("floor")) == floor:
            ax.add_patch(Polygon(o["polygon"], closed=True, fc="#d0d0d0", ec="#888888",
                                 hatch="///", lw=0.5, zorder=2))
    seen = set()
    for a, b, mat in _segments(site, floor):
        color, lw = MATERIAL_STYLE.get(mat, ("#444444", 1.5))
        ax.plot([a[0], b[0]], [a[1], b[1]], color=color, lw=lw, solid_capstyle="butt",
                zorder=3, label=None if mat in seen else mat)
        seen.add(mat)
    for d in site.get("doors", []):
        if _floor_index(site, d.get("floor")) != floor:
            continue
        mat = d.get("material", "wood")
        color, lw = MATERIAL_STYLE.get(mat, ("#8d5524", 3.0))
        ax.plot([d["from"][0], d["to"][0]], [d["from"][1], d["to"][1]], color=color,
                lw=lw + 1.5, solid_capstyle="butt", zorder=4,
                label=None if ("door " + mat) in seen else "door (%s)" % mat)
        seen.add("door " + mat)
    aps = [a for a in site.get("aps", []) if _floor_index(site, a.get("floor")) == floor]
    ax.scatter([a["x"] for a in aps], [a["y"] for a in aps], s=14, color="tab:blue",
               zorder=6, label="AP (%d)" % len(aps))
    by_id = {a["id"]: a for a in aps}
    for (name, ids), (mk, col, sz) in zip(sets or [], SET_STYLE):
        pts = [by_id[i] for i in ids if i in by_id]
        ax.scatter([p["x"] for p in pts], [p["y"] for p in pts], marker=mk, s=sz * 8,
                   facecolors="none", edgecolors=col, linewidths=1.2, zorder=7,
                   label="%s (%d)" % (name, len(ids)))
    if ap is not None and ap in {str(a["id"]) for a in aps}:
        a = next(a for a in aps if str(a["id"]) == ap)
        ax.scatter([a["x"]], [a["y"]], marker="o", s=90, facecolors="none",
                   edgecolors="red", linewidths=2, zorder=8)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title or site.get("name", "site"))
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.18), ncol=6, fontsize=7,
              frameon=False)
    ax.margins(0.01)
    fig.tight_layout()
    fig.savefig(out, dpi=150)
    plt.close(fig)


def _pitch(rows, default: float) -> float:
    xs = sorted({round(float(r["x"]), 3) for r in rows})
    diffs = [b - a for a, b in zip(xs, xs[1:]) if b - a > 1e-6]
    return min(diffs) if diffs else default


def _marker_area(ax, fig, size: float, w: float, h: float) -> float:
    # Square markers of one cell: points per metre from the axes width in inches.
    width_in = fig.get_size_inches()[0] * 0.8
    pts_per_m = width_in * 72.0 / max(w, 1e-6)
    return (size * pts_per_m) ** 2


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="trk-plot-site", description=__doc__.split("\n\n")[0])
    ap.add_argument("site_json")
    ap.add_argument("-o", "--output", required=True, help="PNG, SVG or PDF")
    ap.add_argument("--floor", type=int, default=0)
    ap.add_argument("--cells", help="cells CSV of `track-site export --cells`")
    ap.add_argument("--rss", help="radio map CSV of `track-site export --rss`")
    ap.add_argument("--ap", help="AP id of the radio map to show")
    ap.add_argument("--site", help="compiled .site file: run `track-site export` on it")
    ap.add_argument("--track-site", help="path of the track-site binary")
    ap.add_argument("--sets", default="ap5,ap10,ap20",
                    help="AP sets to highlight (comma separated, '' for none)")
    ap.add_argument("--title")
    args = ap.parse_args(argv)
    try:
        with open(args.site_json) as f:
            site = json.load(f)
    except (OSError, ValueError) as e:
        print("trk-plot-site: %s: %s" % (args.site_json, e), file=sys.stderr)
        return 1
    cells_path, rss_path = args.cells, args.rss
    if args.site:
        ts = args.track_site or find_track_site()
        if not ts:
            print("trk-plot-site: track-site not found (use --track-site)", file=sys.stderr)
            return 1
        paths = export_csv(ts, args.site, args.ap)
        cells_path = cells_path or paths["cells"]
        rss_path = rss_path or paths.get("rss")
    cells = read_csv(cells_path) if cells_path else None
    rss = read_csv(rss_path) if rss_path else None
    if rss is not None and args.ap is not None:
        rss = [r for r in rss if r["ap"] == str(args.ap)]
    names = [s for s in args.sets.split(",") if s]
    sets = [(n, site.get("ap_sets", {})[n]) for n in names if n in site.get("ap_sets", {})]
    plot(site, args.output, args.floor, cells, rss, args.ap, sets, args.title)
    print("wrote %s" % args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
