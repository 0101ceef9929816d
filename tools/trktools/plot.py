"""trk-plot: figures of sites, tracks, errors, radio maps and benchmarks (matplotlib).

    trk-plot floor    --site S [--floor F]          walls (by material), doors, rooms, APs (a panel per floor)
    trk-plot paths    --site S --truth T --positions P   ground truth vs real-time vs smoothed
    trk-plot cdf      --truth T --positions P ...   error CDF per kind (and per run)
    trk-plot radiomap --site S --ap ID [--model]    one AP's radio map as a heat map
    trk-plot bench    CSV --x COL --y COL [--group COL]   benchmark curves

Every subcommand writes the figure to -o (PNG, SVG or PDF by extension).  The geometry,
the radio map and the model values come from the compiled site through libtrack.
"""
from __future__ import annotations

import argparse
import csv
import sys
from collections import defaultdict
from typing import List, Optional

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import eval as ev  # noqa: E402

KIND_STYLE = {"rt": dict(color="tab:orange", ls="--", label="real time"),
              "smoothed": dict(color="tab:blue", ls="-", label="smoothed"),
              "basic": dict(color="tab:gray", ls=":", label="basic"),
              "wls": dict(color="tab:purple", ls=":", label="WLS")}


def draw_floor(ax, site, floor: int = 0, labels: bool = True, fill: bool = True) -> None:
    """Rooms (light fill + name), obstacles, walls (width by loss), doors, APs."""
    for r in site.room_polys:
        if r["floor"] != floor or not r["pts"]:
            continue
        pts = np.array(r["pts"] + [r["pts"][0]])
        if fill:
            ax.fill(pts[:, 0], pts[:, 1], color="0.95", zorder=0)
        if labels:
            c = pts[:-1].mean(axis=0)
            ax.text(c[0], c[1], r["name"], ha="center", va="center", fontsize=7, color="0.4")
    for o in site.obstacles:
        if o["floor"] == floor and o["pts"]:
            pts = np.array(o["pts"] + [o["pts"][0]])
            ax.fill(pts[:, 0], pts[:, 1], color="0.7", hatch="//", zorder=1)
    for w in site.walls:
        if w["floor"] == floor:
            ax.plot([w["a"][0], w["b"][0]], [w["a"][1], w["b"][1]], color="0.15",
                    lw=0.8 + 0.25 * min(w["loss_db"], 16), solid_capstyle="butt", zorder=2)
    for d in site.doors:
        if d["floor"] == floor:
            ax.plot([d["a"][0], d["b"][0]], [d["a"][1], d["b"][1]], color="saddlebrown", lw=3,
                    solid_capstyle="butt", zorder=3)
    aps = [a for a in site.aps if a["floor"] == floor]
    if aps:
        ax.scatter([a["x"] for a in aps], [a["y"] for a in aps], marker="^", s=40,
                   color="tab:red", zorder=5, label="APs")
        if labels:
            for a in aps:
                ax.annotate(str(a["id"]), (a["x"], a["y"]), textcoords="offset points",
                            xytext=(3, 3), fontsize=6, color="tab:red")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")


def fig_floor(site, floor: Optional[int] = None):
    """The floor plan; without floor, one panel per floor of the site."""
    floors = list(range(site.n_floors)) if floor is None else [floor]
    fig, axes = plt.subplots(len(floors), 1, squeeze=False, figsize=(10, 5 * len(floors)))
    for ax, f in zip(axes[:, 0], floors):
        draw_floor(ax, site, f)
        draw_connectors(ax, site, f)
        ax.set_title(f"{site.floors[f]['name']}: walls, doors, APs")
    return fig


def draw_connectors(ax, site, floor: int) -> None:
    """The ends of the stairs and lifts on this floor, named."""
    for c in site.connectors:
        for end, f in ((c["a"], c["floor_a"]), (c["b"], c["floor_b"])):
            if f == floor:
                ax.scatter([end[0]], [end[1]], marker="s", s=40, facecolors="none",
                           edgecolors="tab:purple", zorder=6)
                ax.annotate(c["name"], end, textcoords="offset points", xytext=(4, -9), fontsize=6,
                            color="tab:purple")


def _on_floor(x, y, fl, floor):
    """x, y with NaN where the floor differs, so a line breaks where the path leaves it."""
    keep = np.asarray(fl) == floor
    return np.where(keep, x, np.nan), np.where(keep, y, np.nan)


def fig_paths(site, truth, positions, entity: Optional[str] = None, floor: Optional[int] = None):
    """One panel per entity (so several people stay readable) and floor it visits (on a
    multi-floor site; or only the given floor): the floor, the ground truth and each kind of
    tracker output on that floor."""
    ents = sorted(truth) if entity is None else [entity]
    xs = [p for w in site.walls for p in (w["a"][0], w["b"][0])] or [0.0, 1.0]
    ys = [p for w in site.walls for p in (w["a"][1], w["b"][1])] or [0.0, 1.0]
    aspect = (max(ys) - min(ys) + 1.0) / (max(xs) - min(xs) + 1.0)
    width = 11.0
    by_ent = {e: defaultdict(list) for e in ents}
    for p in positions:
        e = str(p.get("entity"))
        if e in by_ent and "x" in p:
            by_ent[e][p.get("kind", "rt")].append((p["t"], p["x"], p["y"], int(p.get("floor", 0))))
    panels = []
    for e in ents:
        seen = set(int(f) for f in truth[e].floor) | {q[3] for v in by_ent[e].values() for q in v}
        panels += [(e, f) for f in (sorted(seen) if floor is None else [floor])]
    fig, axes = plt.subplots(len(panels), 1, squeeze=False,
                             figsize=(width, len(panels) * (width * aspect + 0.9) + 0.4))
    multi = site.n_floors > 1
    for ax, (e, f) in zip(axes[:, 0], panels):
        draw_floor(ax, site, f, labels=False)
        if multi:
            draw_connectors(ax, site, f)
        tr = truth[e]
        ax.plot(*_on_floor(tr.x, tr.y, tr.floor, f), color="tab:green", lw=2.5, label="ground truth")
        for kind, pts in sorted(by_ent[e].items()):
            pts = np.array(sorted(pts))
            st = KIND_STYLE.get(kind, dict(label=kind))
            ax.plot(*_on_floor(pts[:, 1], pts[:, 2], pts[:, 3], f), marker=".", ms=3, lw=1, **st)
        title = f"{e}: ground truth vs tracker"
        ax.set_title(title + (f", floor '{site.floors[f]['name']}'" if multi else ""), fontsize=10)
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    return fig


def fig_cdf(runs):
    """runs: [(name, compare() result)] -> one CDF per (run, kind) over all entities."""
    fig, ax = plt.subplots(figsize=(6, 4))
    for name, res in runs:
        by_kind = defaultdict(list)
        for (_, kind), (errs, _) in res.items():
            by_kind[kind].extend(errs)
        for kind in sorted(by_kind, key=lambda k: (ev.KINDS_ORDER.index(k)
                                                   if k in ev.KINDS_ORDER else 99, k)):
            e = np.sort(np.asarray(by_kind[kind]))
            st = KIND_STYLE.get(kind, dict(label=kind))
            label = f"{name}: {st['label']}" if name else st["label"]
            ax.step(e, np.arange(1, len(e) + 1) / len(e), where="post",
                    **{**st, "label": label})
    ax.set_xlabel("error [m]")
    ax.set_ylabel("fraction of positions")
    ax.set_ylim(0, 1)
    ax.set_xlim(left=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("error CDF")
    return fig


def fig_radiomap(site, ap_id: int, model: bool = False, res_m: float = 0.25, floor: int = 0):
    """The AP's compiled radio map per cell, or (model=True) trk_site_model_rss() on a grid
    of res_m at the tag height."""
    if ap_id not in site.ap_index:
        raise ValueError(f"no AP with id {ap_id} (ids: {', '.join(str(a['id']) for a in site.aps)})")
    a = site.ap_index[ap_id]
    f = site.floors[floor]
    fig, ax = plt.subplots(figsize=(10, 5))
    if model:
        x0, y0 = f["x0"], f["y0"]
        x1, y1 = x0 + f["nx"] * site.cell_size_m, y0 + f["ny"] * site.cell_size_m
        xs = np.arange(x0 + res_m / 2, x1, res_m)
        ys = np.arange(y0 + res_m / 2, y1, res_m)
        img = np.array([[site.model_rss(a, x, y, site.rx_height_m, floor) for x in xs] for y in ys])
        extent = (x0, x1, y0, y1)
        title = f"AP {ap_id}: model RSS ({site.model}) at {site.rx_height_m} m"
    else:
        img = np.full((f["ny"], f["nx"]), np.nan)
        rss = site.rss_map()[:, a]
        on = site.cell_floor == floor
        ix = np.floor((site.cell_x[on] - f["x0"]) / site.cell_size_m).astype(int)
        iy = np.floor((site.cell_y[on] - f["y0"]) / site.cell_size_m).astype(int)
        img[iy, ix] = rss[on]
        extent = (f["x0"], f["x0"] + f["nx"] * site.cell_size_m,
                  f["y0"], f["y0"] + f["ny"] * site.cell_size_m)
        title = f"AP {ap_id}: compiled radio map ({site.model}, {site.cell_size_m:g} m cells)"
    im = ax.imshow(img, origin="lower", extent=extent, cmap="viridis", zorder=0)
    draw_floor(ax, site, floor, labels=False, fill=False)
    fig.colorbar(im, ax=ax, label="RSS [dBm]", shrink=0.8)
    ax.set_title(title)
    return fig


def read_bench_csv(path):
    """Rows of a benchmark CSV ('#' comment lines skipped)."""
    with open(path, newline="") as f:
        return list(csv.DictReader(ln for ln in f if not ln.startswith("#")))


def fig_bench(rows, x: str, y: str, group: Optional[str] = None, logx=False, logy=False):
    if not rows:
        raise ValueError("the benchmark file has no rows")
    for col in [x, y] + ([group] if group else []):
        if col not in rows[0]:
            raise ValueError(f"no column '{col}' (columns: {', '.join(rows[0])})")
    fig, ax = plt.subplots(figsize=(6, 4))
    groups = defaultdict(list)
    for r in rows:
        groups[r[group] if group else ""].append((float(r[x]), float(r[y])))
    def num_first(v):
        try:
            return (0, float(v), "")
        except ValueError:
            return (1, 0.0, v)
    for g in sorted(groups, key=num_first):
        pts = np.array(sorted(groups[g]))
        ax.plot(pts[:, 0], pts[:, 1], marker="o", label=f"{group} = {g}" if group else None)
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    if logx:
        ax.set_xscale("log")
    if logy:
        ax.set_yscale("log")
    if group:
        ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="trk-plot", description="Figures of sites, tracks, error "
                                "CDFs, radio maps and benchmark curves (matplotlib).")
    sub = p.add_subparsers(dest="cmd", required=True)

    def common(sp, site=True):
        if site:
            sp.add_argument("--site", required=True, help="compiled site file")
            sp.add_argument("--floor", type=int, help="floor index (floor, paths: every floor, one "
                            "panel each; radiomap: the AP's floor)")
        sp.add_argument("-o", "--output", required=True, help="image file (.png, .svg, .pdf)")
    common(sub.add_parser("floor", help="floor plan: walls, doors, rooms, APs"))
    sp = sub.add_parser("paths", help="ground truth vs real-time vs smoothed paths")
    common(sp)
    sp.add_argument("--truth", required=True, help="ground-truth CSV")
    sp.add_argument("--positions", required=True, help="POSITION JSON lines (trk-eval "
                    "--save-positions, or trackd's stdout)")
    sp.add_argument("--entity", help="only this entity")
    sp = sub.add_parser("cdf", help="error CDFs per kind")
    common(sp, site=False)
    sp.add_argument("--truth", action="append", required=True, help="ground truth (repeatable)")
    sp.add_argument("--positions", action="append", required=True,
                    help="POSITION JSON lines, one per --truth (repeatable)")
    sp.add_argument("--label", action="append", help="name of each run in the legend")
    sp = sub.add_parser("radiomap", help="one AP's radio map as a heat map")
    common(sp)
    sp.add_argument("--ap", type=lambda v: int(v, 0), required=True, help="AP id")
    sp.add_argument("--model", action="store_true", help="evaluate the radio model on a fine "
                    "grid instead of showing the compiled per-cell map")
    sp.add_argument("--res", type=float, default=0.25, help="grid step of --model [m] (0.25)")
    sp = sub.add_parser("bench", help="benchmark curves from a CSV")
    common(sp, site=False)
    sp.add_argument("csv", help="benchmark CSV (e.g. tracker_bench.csv; '#' lines skipped)")
    sp.add_argument("--x", required=True, help="column on the x axis")
    sp.add_argument("--y", required=True, help="column on the y axis")
    sp.add_argument("--group", help="one curve per value of this column")
    sp.add_argument("--logx", action="store_true", help="logarithmic x axis")
    sp.add_argument("--logy", action="store_true", help="logarithmic y axis")
    return p


def main(argv: Optional[List[str]] = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        site = None
        if getattr(args, "site", None):
            from .sitelib import Site
            site = Site.load(args.site)
        if args.cmd == "floor":
            fig = fig_floor(site, args.floor)
        elif args.cmd == "paths":
            fig = fig_paths(site, ev.load_truth(args.truth), ev.load_positions(args.positions),
                            args.entity, args.floor)
        elif args.cmd == "cdf":
            if len(args.truth) != len(args.positions):
                raise ValueError("give one --truth per --positions")
            labels = args.label or ([""] if len(args.truth) == 1 else
                                    [f"run {i + 1}" for i in range(len(args.truth))])
            runs = [(lab, ev.compare(ev.load_truth(t), ev.load_positions(p)))
                    for lab, t, p in zip(labels, args.truth, args.positions)]
            fig = fig_cdf(runs)
        elif args.cmd == "radiomap":
            floor = args.floor
            if floor is None:
                ap = [a for a in site.aps if a["id"] == args.ap]
                floor = ap[0]["floor"] if ap else 0
            fig = fig_radiomap(site, args.ap, args.model, args.res, floor)
        else:
            fig = fig_bench(read_bench_csv(args.csv), args.x, args.y, args.group, args.logx,
                            args.logy)
    except (ValueError, OSError, RuntimeError) as e:
        print(f"trk-plot: {e}", file=sys.stderr)
        return 2
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    plt.close(fig)
    print(f"trk-plot: wrote {args.output}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
