"""A small synthetic site built in numpy for the binding tests (independent of the site
compiler): a 10 x 6 m grid at 1 m, a wall at x = 5 with a 1 m door at y in [0, 1], six APs,
free-space radio map with 6 dB per wall, 8-connected walking-distance reach within 2 m."""
from __future__ import annotations

import heapq
import math

import numpy as np

W, H, PITCH, STEP = 10, 6, 1.0, 2.0
WALL = (5.0, 1.0, 6.0)                     # x, y0, y1
APS = [(0.5, 0.5), (9.5, 0.7), (0.8, 5.5), (9.2, 5.4), (3.1, 3.3), (7.3, 2.6)]
AP_IDS = [1000 + i for i in range(len(APS))]


def crosses(ax, ay, bx, by) -> bool:
    x, y0, y1 = WALL
    if (ax - x) * (bx - x) >= 0:
        return False
    y = ay + (by - ay) * (x - ax) / (bx - ax)
    return y0 - 1e-5 <= y <= y1 + 1e-5


def rss(ax, ay, x, y) -> float:
    d = math.sqrt((x - ax) ** 2 + (y - ay) ** 2 + 1.0)
    return -(40.05 + 20 * math.log10(max(d, 0.1)) + (6.0 if crosses(ax, ay, x, y) else 0.0))


def build():
    nx, ny = int(W / PITCH), int(H / PITCH)
    xy = np.array([((i % nx + 0.5) * PITCH, (i // nx + 0.5) * PITCH) for i in range(nx * ny)])
    rmap = np.array([[round(rss(ax, ay, x, y), 2) for (ax, ay) in APS] for (x, y) in xy])
    rooms = np.where(xy[:, 0] < 5.0, 0, 1)
    off, idx = [0], []
    moves = [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)]
    for c in range(nx * ny):
        dist = {c: 0.0}
        heap = [(0.0, c)]
        while heap:
            d, u = heapq.heappop(heap)
            if d > dist[u]:
                continue
            ux, uy = u % nx, u // nx
            for dx, dy in moves:
                vx, vy = ux + dx, uy + dy
                if not (0 <= vx < nx and 0 <= vy < ny):
                    continue
                if crosses(xy[u][0], xy[u][1], (vx + 0.5) * PITCH, (vy + 0.5) * PITCH):
                    continue
                nd = d + PITCH * (1.0 if dx == 0 or dy == 0 else math.sqrt(2))
                v = vy * nx + vx
                if nd <= STEP + 1e-4 and nd < dist.get(v, math.inf):
                    dist[v] = nd
                    heapq.heappush(heap, (nd, v))
        idx.extend(sorted(dist))
        off.append(len(idx))
    return xy, rmap, np.array(off), np.array(idx), rooms


def cell_at(x, y) -> int:
    return int(y // PITCH) * int(W / PITCH) + int(x // PITCH)


def meas_at_cell(rmap, c):
    return {AP_IDS[a]: float(rmap[c, a]) for a in range(len(APS))}
