"""trk-sim's people and their walks: tags on a body, a person's timed polyline (with a floor
per vertex across floors), walks through waypoints and random walks over the reach table
(the simulator's radio is sim.py's; floor changes are simfloors.py's)."""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from .sitelib import Site


@dataclass
class Tag:
    id: int
    mount: str = "chest"


@dataclass
class Person:
    """One walking entity: a polyline with times (t [s from start], x, y); on one floor, or,
    with fl (floor per vertex) and dz (height above that floor per vertex, inside stairs and
    lifts; simfloors.py), across floors."""
    name: str
    tags: List[Tag]
    floor: int = 0
    t: np.ndarray = field(default_factory=lambda: np.zeros(0))
    x: np.ndarray = field(default_factory=lambda: np.zeros(0))
    y: np.ndarray = field(default_factory=lambda: np.zeros(0))
    fl: Optional[np.ndarray] = None
    dz: Optional[np.ndarray] = None

    def floor_at(self, tq: np.ndarray) -> np.ndarray:
        """Floor at times tq: the floor of the vertex at or before each time."""
        tq = np.asarray(tq, float)
        if self.fl is None:
            return np.full(tq.shape, self.floor, dtype=np.int64)
        i = np.clip(np.searchsorted(self.t, tq, side="right") - 1, 0, len(self.t) - 1)
        return self.fl[i]

    def height_at(self, tq: np.ndarray, site: Site) -> np.ndarray:
        """Height of the body reference above floor_at(tq) [m]: 0 on a floor; the climb's
        share inside a connector (absolute height interpolated in time)."""
        tq = np.asarray(tq, float)
        if self.fl is None:
            return np.zeros(tq.shape)
        fz = np.array([site.floors[int(f)]["z"] for f in self.fl])
        z_abs = np.interp(tq, self.t, fz + self.dz)
        return z_abs - np.array([site.floors[int(f)]["z"] for f in self.floor_at(tq)])

    def at(self, tq: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position and heading [rad, CCW from +x] at times tq (held at the ends)."""
        x = np.interp(tq, self.t, self.x)
        y = np.interp(tq, self.t, self.y)
        seg = np.clip(np.searchsorted(self.t, tq, side="right") - 1, 0, len(self.t) - 2)
        dx, dy = self.x[seg + 1] - self.x[seg], self.y[seg + 1] - self.y[seg]
        hd = np.arctan2(dy, dx)
        # Standing still (pauses): keep the heading of the last move.
        still = (dx == 0) & (dy == 0)
        if still.any():
            moving = np.nonzero(np.hypot(np.diff(self.x), np.diff(self.y)) > 0)[0]
            for i in np.nonzero(still)[0]:
                prev = moving[moving < seg[i]]
                j = prev[-1] if len(prev) else (moving[0] if len(moving) else None)
                hd[i] = 0.0 if j is None else math.atan2(self.y[j + 1] - self.y[j],
                                                         self.x[j + 1] - self.x[j])
        return x, y, hd

    @property
    def duration(self) -> float:
        return float(self.t[-1]) if len(self.t) else 0.0


def waypoint_track(points: Sequence[Tuple[float, float]], speed: float,
                   rng: Optional[np.random.Generator] = None,
                   speed_range: Optional[Tuple[float, float]] = None, pause_s: float = 0.0):
    """Times of a walk through points: constant speed, or per-leg speeds drawn uniformly from
    speed_range; pause_s of standing at every inner waypoint."""
    pts = np.asarray(points, dtype=float)
    if len(pts) < 2:
        raise ValueError("a waypoint trajectory needs at least 2 points")
    t, xs, ys = [0.0], [pts[0, 0]], [pts[0, 1]]
    for i in range(1, len(pts)):
        v = speed if speed_range is None else float(rng.uniform(*speed_range))
        d = float(np.hypot(*(pts[i] - pts[i - 1])))
        t.append(t[-1] + d / v)
        xs.append(pts[i, 0])
        ys.append(pts[i, 1])
        if pause_s > 0 and i < len(pts) - 1:
            t.append(t[-1] + pause_s)
            xs.append(pts[i, 0])
            ys.append(pts[i, 1])
    return np.array(t), np.array(xs), np.array(ys)


def random_walk_points(site: Site, floor: int, duration_s: Optional[float], speed_max: float,
                       rng: np.random.Generator, start: Optional[Tuple[float, float]] = None,
                       jitter: float = 0.3, goal: Optional[Tuple[float, float]] = None):
    """Waypoints of a random walk on floor: repeatedly pick a random walkable goal and go
    there over neighbouring cells of the site's reach table, until the walk is long enough
    for duration_s at speed_max. Diagonal steps never pass a wall or door (doors are crossed
    straight). Each waypoint is then moved by up to jitter cell sizes from its cell centre,
    so the walk does not run along the tracker's grid lines (which would flatter it); a
    moved leg that would cross other walls than the centre-to-centre leg (by the C plan's
    segment loss) keeps the centres. With goal (and duration_s None) the walk goes to goal's
    cell only and ends exactly at goal. Stairs and lifts (transit cells) are never entered:
    floor changes are simfloors.py's."""
    on_floor = np.nonzero((site.cell_floor == floor) & ~site.cell_transit)[0]
    if len(on_floor) == 0:
        raise ValueError(f"floor {floor} has no walkable cell")
    cs = site.cell_size_m
    centre = lambda c: (float(site.cell_x[c]), float(site.cell_y[c]))
    blocked: Dict[Tuple[int, int], bool] = {}

    def step_ok(c: int, n: int) -> bool:
        if site.cell_transit[n] or site.cell_floor[n] != floor:
            return False
        d = math.dist(centre(c), centre(n))
        if d > 1.5 * cs + 1e-3:
            return False
        if d < 1.01 * cs:
            return True
        if (c, n) not in blocked:
            blocked[(c, n)] = site.segment_loss(floor, centre(c), centre(n)) > 0
        return not blocked[(c, n)]
    if start is not None:
        cur = site.cell_at(floor, *start)
        if cur is None:
            raise ValueError(f"random walk start {start} is not on a walkable cell")
    else:
        cur = int(rng.choice(on_floor))
    target = None
    if goal is not None:
        target = site.cell_at(floor, *goal)
        if target is None:
            raise ValueError(f"walk goal {goal} is not on a walkable cell of floor {floor}")
    path = [cur]
    length, need = 0.0, (duration_s * speed_max + cs) if duration_s is not None else math.inf
    while length < need:
        goal_c = target if target is not None else int(rng.choice(on_floor))
        if goal_c == cur and target is not None:
            break
        prev = {cur: -1}
        q = deque([cur])
        while q and goal_c not in prev:   # breadth-first over the 8-neighbourhood
            c = q.popleft()
            for n in site.reach(c):
                n = int(n)
                if n not in prev and step_ok(c, n):
                    prev[n] = c
                    q.append(n)
        if goal_c not in prev:
            if target is not None:
                raise ValueError(f"walk goal {goal} cannot be reached on floor {floor}")
            continue
        if goal_c == cur:
            continue
        leg = []
        c = goal_c
        while c != cur:
            leg.append(c)
            c = prev[c]
        for c in reversed(leg):
            length += math.dist(centre(c), centre(path[-1]))
            path.append(c)
        cur = goal_c
        if target is not None:
            break
    pts = [centre(c) for c in path]
    moved = list(pts)
    if start is not None:
        moved[0] = (float(start[0]), float(start[1]))
    offs = rng.uniform(-jitter, jitter, (len(path), 2)) * cs
    for i in range(1, len(pts)):
        cand = (pts[i][0] + offs[i, 0], pts[i][1] + offs[i, 1])
        want = site.segment_loss(floor, pts[i - 1], pts[i])
        if abs(site.segment_loss(floor, moved[i - 1], cand) - want) < 1e-3:
            moved[i] = cand
        elif abs(site.segment_loss(floor, moved[i - 1], pts[i]) - want) >= 1e-3:
            moved[i - 1] = pts[i - 1]   # (only when the previous point moved)
    if target is not None:    # ends exactly at the goal (a connector's end)
        moved.append((float(goal[0]), float(goal[1])))
    return moved
