"""Walks across floors for trk-sim: tracks with a floor per vertex, whose floor changes go
through the site's connectors (stairs, lifts; docs/site-format.md "connectors").

A traversal of connector c takes its travel_s: the walker moves on the straight line from
c's end on one floor to its end on the other (a lift: no horizontal move) while its height
changes linearly; its floor is the nearer end's, as the tracker's transit cells have it
(libtrack/src/site/connect.c). Walks on a floor are sim.py's (waypoints, random walks).
"""
from __future__ import annotations

import math
from typing import List, Optional, Sequence, Tuple

import numpy as np

from .sitelib import Site

# One piece of track: times from its start [s], x, y, floor per vertex, height of the body
# reference above that vertex's floor (0 on a floor; between floors inside a connector).
Piece = Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]


def on_floor(t: np.ndarray, x: np.ndarray, y: np.ndarray, floor: int) -> Piece:
    """A walk on one floor as a piece."""
    n = len(t)
    return (np.asarray(t, float), np.asarray(x, float), np.asarray(y, float),
            np.full(n, floor, dtype=np.int64), np.zeros(n))


def traversal(site: Site, conn: dict, forward: bool = True, steps_per_update: int = 4) -> Piece:
    """The ride or climb through conn (a sitelib Site.connectors entry), from end a to end b
    (forward) or back, sampled a few times per reach step."""
    (ax, ay), (bx, by) = conn["a"], conn["b"]
    fa, fb = conn["floor_a"], conn["floor_b"]
    if not forward:
        (ax, ay), (bx, by), fa, fb = (bx, by), (ax, ay), fb, fa
    za, zb = site.floors[fa]["z"], site.floors[fb]["z"]
    k = max(2, (conn["n_cells"] + 1) * steps_per_update)
    u = np.linspace(0.0, 1.0, k + 1)
    fl = np.where(u < 0.5, fa, fb).astype(np.int64)
    z_abs = za + u * (zb - za)
    floor_z = np.array([site.floors[int(f)]["z"] for f in fl])
    return (u * conn["travel_s"], ax + u * (bx - ax), ay + u * (by - ay), fl, z_abs - floor_z)


def join(pieces: Sequence[Piece]) -> Piece:
    """Pieces one after another (each starts where the one before ends)."""
    ts, xs, ys, fs, zs = [], [], [], [], []
    t0 = 0.0
    for i, (t, x, y, f, z) in enumerate(pieces):
        s = 1 if i else 0     # the first vertex of a later piece repeats the last one
        ts.append(t[s:] + t0)
        xs.append(x[s:])
        ys.append(y[s:])
        fs.append(f[s:])
        zs.append(z[s:])
        t0 = float(ts[-1][-1]) if len(ts[-1]) else t0
    return (np.concatenate(ts), np.concatenate(xs), np.concatenate(ys), np.concatenate(fs),
            np.concatenate(zs))


def best_connector(site: Site, f_from: int, f_to: int, here: Tuple[float, float],
                   there: Optional[Tuple[float, float]] = None) -> Tuple[dict, bool]:
    """The connector between floors f_from and f_to with the shortest straight walk from here
    to its end and from its other end to there; (connector, forward)."""
    best, best_d = None, math.inf
    for c in site.connectors:
        for fwd, (fa, fb, ea, eb) in ((True, (c["floor_a"], c["floor_b"], c["a"], c["b"])),
                                      (False, (c["floor_b"], c["floor_a"], c["b"], c["a"]))):
            if (fa, fb) != (f_from, f_to):
                continue
            d = math.dist(here, ea) + (math.dist(eb, there) if there is not None else 0.0)
            if d < best_d:
                best, best_d = (c, fwd), d
    if best is None:
        raise ValueError(f"no connector joins floor {f_from} to floor {f_to}")
    return best


def route(site: Site, points: Sequence[Sequence[float]], walk, walk_points) -> Piece:
    """A waypoint route [(x, y, floor), ...]: straight legs between waypoints on a floor (timed
    by walk(points) -> (t, x, y), sim.waypoint_track with the person's speed), and the nearest
    connector wherever two consecutive points are on different floors: the walks to its end
    and from its other end to the next waypoint go over walkable cells
    (walk_points(floor, None, here, goal=...), sim.random_walk_points), not through walls."""
    pieces: List[Piece] = []
    leg = [tuple(points[0][:2])]
    floor = int(points[0][2])
    for p in points[1:]:
        f = int(p[2])
        if f != floor:
            c, fwd = best_connector(site, floor, f, leg[-1], tuple(p[:2]))
            leg += [tuple(q) for q in walk_points(floor, None, leg[-1], goal=c["a"] if fwd else c["b"])[1:]]
            pieces.append(on_floor(*walk(leg), floor))
            pieces.append(traversal(site, c, fwd))
            floor = f
            leg = [tuple(q) for q in walk_points(floor, None, c["b"] if fwd else c["a"], goal=tuple(p[:2]))]
            continue
        leg.append(tuple(p[:2]))
    if len(leg) > 1:
        pieces.append(on_floor(*walk(leg), floor))
    return join(pieces)


def random_walk(site: Site, floor: int, duration_s: float, floors: Sequence[int], walk_points, walk,
                rng: np.random.Generator, start: Optional[Tuple[float, float]] = None) -> Piece:
    """A random walk over several floors: a random walk on the current floor
    (walk_points(floor, duration, start) -> waypoints, sim.random_walk_points) for 30-60 % of
    the time left, then to the nearest end of a connector to another of `floors` (a walk whose
    goal is that end), through it, and on, until duration_s."""
    pieces: List[Piece] = []
    here = start
    t_left = float(duration_s)
    while t_left > 1e-6:
        chunk = t_left if len(floors) < 2 else t_left * float(rng.uniform(0.3, 0.6))
        pts = walk_points(floor, chunk, here)
        t, x, y = walk(pts)
        keep = t <= chunk
        x_end, y_end = np.interp(chunk, t, x), np.interp(chunk, t, y)
        t, x, y = np.append(t[keep], chunk), np.append(x[keep], x_end), np.append(y[keep], y_end)
        pieces.append(on_floor(t, x, y, floor))
        t_left -= chunk
        here = (float(x[-1]), float(y[-1]))
        others = [f for f in floors if f != floor]
        if t_left <= 1e-6 or not others:
            break
        to = int(rng.choice(others))
        c, fwd = best_connector(site, floor, to, here)
        end = c["a"] if fwd else c["b"]
        t, x, y = walk(walk_points(floor, None, here, goal=end))
        pieces.append(on_floor(t, x, y, floor))
        pieces.append(traversal(site, c, fwd))
        t_left -= float(t[-1]) + c["travel_s"]
        floor, here = to, (c["b"] if fwd else c["a"])
    out = join(pieces)
    keep = out[0] <= duration_s + 1e-9
    return tuple(a[keep] for a in out)
