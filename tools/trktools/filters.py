"""Reference filters for the evaluation harness (seed sec. 1.9 and 2.5.2), in numpy.

They run on the same compiled site as the tracker (a `libtrack.Site`): the same radio map,
the same n strongest APs per update, the same per-AP offsets, and -- for the particle
filter -- the site's own reachability table as the map constraint, so the comparison is
between algorithms, not between databases or geometries.

* `kalman`: constant-velocity Kalman filter on the basic fix (libtrack's trk_baseline_basic).
* `particle`: SIR particle filter in continuous coordinates. A particle's move is valid when
  the cell it lands on is in the reach set of the cell it left (the compiled table: walking
  distance <= vmax * dt, doors the only openings), so a move through a wall or into an
  obstacle gets weight zero and the particle is replaced at resampling.
* `smooth`: forward filtering - backward smoothing (FFBSm, marginal smoother) over the stored
  particle clouds of `particle`, with the same transition density (Gaussian step, cut at
  vmax * dt, zero where the reach table forbids the move).

The measurement noise the filters assume is a setting (`noise_db`), as in the seed, where
the KF and PF noise "are based on the maximum allowed speed and the level of added noise".
"""
from __future__ import annotations

import dataclasses
import math
from typing import Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from . import ffi as _f
from . import libtrack

Meas = Mapping[int, float]


@dataclasses.dataclass
class MapView:
    """The parts of a compiled site the filters need, as numpy arrays.

    cells (n, 2) centres [m]; rss (n, n_aps) the radio map [dBm] with missing_rss_dbm where
    the map holds no value; ap_offset (n_aps) added to measured RSS (like the tracker);
    lut: grid square -> cell index (-1 off the walkable grid); reach_keys: sorted
    from * n + to of every allowed one-update move."""
    cells: np.ndarray
    rss: np.ndarray
    ap_index: Dict[int, int]
    ap_offset: np.ndarray
    cell_m: float
    step_m: float
    x0: float
    y0: float
    lut: np.ndarray
    reach_keys: np.ndarray
    _dense: Optional[np.ndarray] = None

    @classmethod
    def of(cls, site: libtrack.Site, missing_rss_dbm: float = -100.0) -> "MapView":
        ffi, _ = _f.load()
        p = site.ptr
        n, n_aps = site.n_cells, site.n_aps
        cells = site.cells_xy()
        raw = np.frombuffer(ffi.buffer(p.rss, 2 * n * n_aps), dtype=np.int16).reshape(n, n_aps)
        rss = np.where(raw == _f.RSS_NONE, missing_rss_dbm, raw / _f.RSS_SCALE).astype(np.float64)
        off = np.frombuffer(ffi.buffer(p.reach_off, 4 * (n + 1)), dtype=np.uint32).astype(np.int64)
        idx = np.frombuffer(ffi.buffer(p.reach_idx, 4 * int(off[-1])),
                            dtype=np.uint32).astype(np.int64)
        src = np.repeat(np.arange(n, dtype=np.int64), np.diff(off))
        keys = np.sort(src * n + idx)
        cm = float(p.cell_size_m)
        # Cell centres sit at x0 + (i + 0.5) * cell_m: recover the grid origin from them.
        x0 = float(np.min(cells[:, 0]) - cm / 2)
        y0 = float(np.min(cells[:, 1]) - cm / 2)
        ix = np.floor((cells[:, 0] - x0) / cm).astype(np.int64)
        iy = np.floor((cells[:, 1] - y0) / cm).astype(np.int64)
        lut = np.full((int(iy.max()) + 1, int(ix.max()) + 1), -1, dtype=np.int64)
        lut[iy, ix] = np.arange(n)
        ap_ids = site.ap_ids()
        ap_off = np.array([float(p.aps[a].offset_db) for a in range(n_aps)])
        return cls(cells=cells, rss=rss, ap_index={int(a): i for i, a in enumerate(ap_ids)},
                   ap_offset=ap_off, cell_m=cm, step_m=float(p.step_m), x0=x0, y0=y0, lut=lut,
                   reach_keys=keys)

    @property
    def n_cells(self) -> int:
        return len(self.cells)

    def cell_of(self, xy: np.ndarray) -> np.ndarray:
        """Cell index of every point (-1 off the walkable grid)."""
        ix = np.floor((xy[..., 0] - self.x0) / self.cell_m).astype(np.int64)
        iy = np.floor((xy[..., 1] - self.y0) / self.cell_m).astype(np.int64)
        ny, nx = self.lut.shape
        ok = (ix >= 0) & (ix < nx) & (iy >= 0) & (iy < ny)
        out = np.full(ix.shape, -1, dtype=np.int64)
        out[ok] = self.lut[iy[ok], ix[ok]]
        return out

    def allowed(self, c_from: np.ndarray, c_to: np.ndarray) -> np.ndarray:
        """True where the move c_from -> c_to is in the reach table (both on the grid)."""
        ok = (c_from >= 0) & (c_to >= 0)
        key = np.where(ok, c_from * self.n_cells + c_to, 0)
        pos = np.searchsorted(self.reach_keys, key)
        pos = np.minimum(pos, len(self.reach_keys) - 1)
        return ok & (self.reach_keys[pos] == key)

    def allowed_matrix(self, c_from: np.ndarray, c_to: np.ndarray) -> np.ndarray:
        """allowed() for every (from, to) pair: (len(c_from), len(c_to)) booleans. Uses a
        dense cell x cell table (built once) when the site is small enough."""
        n = self.n_cells
        if n > 8000:
            return self.allowed(c_from[:, None], c_to[None, :])
        if self._dense is None:
            dense = np.zeros(n * n, dtype=bool)
            dense[self.reach_keys] = True
            self._dense = dense.reshape(n, n)
        ok = (c_from >= 0)[:, None] & (c_to >= 0)[None, :]
        return ok & self._dense[np.maximum(c_from, 0)][:, np.maximum(c_to, 0)]

    def pairs(self, meas: Meas, n_strongest: int) -> Tuple[np.ndarray, np.ndarray]:
        """(AP indices, RSS + AP offset) of the n strongest known APs of a measurement."""
        known = [(rss, self.ap_index[ap]) for ap, rss in meas.items() if ap in self.ap_index]
        known.sort(key=lambda v: -v[0])
        known = known[:n_strongest]
        a = np.array([k[1] for k in known], dtype=np.int64)
        r = np.array([k[0] for k in known], dtype=np.float64)
        return a, r + self.ap_offset[a] if len(a) else r

    def sq_err(self, cells: np.ndarray, a: np.ndarray, r: np.ndarray) -> np.ndarray:
        """Sum over the pairs of (measured - map)^2 at each cell (inf off the grid)."""
        c = np.maximum(cells, 0)
        d = self.rss[c][:, a] - r[None, :]
        e = np.sum(d * d, axis=1)
        return np.where(cells >= 0, e, np.inf)


def _lik_sigma(noise_db: float) -> float:
    """Likelihood std [dB]: the added noise plus a floor for the map's own error (the map is
    a grid of cell centres, the person is not), so a noiseless run does not collapse."""
    return math.hypot(noise_db, 2.0)


# -- Kalman filter --------------------------------------------------------------------------
def kalman(site: libtrack.Site, measurements: Sequence[Meas], noise_db: float, dt: float = 1.0,
           vmax: float = 2.0, n_strongest: int = 10, fix_sigma_m: Optional[float] = None
           ) -> np.ndarray:
    """Constant-velocity KF over the basic fixes; returns (T, 2) filtered positions.

    Process noise: white acceleration with std vmax / (2 dt) (a walker changes speed by at
    most about vmax within a couple of updates). Measurement noise: fix_sigma_m, default
    1 m + 0.4 m per dB of noise (the basic fix's spread grows about linearly with the RSS
    noise on the office site)."""
    r = fix_sigma_m if fix_sigma_m is not None else 1.0 + 0.4 * noise_db
    F = np.eye(4)
    F[0, 2] = F[1, 3] = dt
    qa = (vmax / (2 * dt)) ** 2
    q1 = np.array([[dt ** 3 / 3, dt ** 2 / 2], [dt ** 2 / 2, dt]]) * qa
    Q = np.zeros((4, 4))
    Q[np.ix_([0, 2], [0, 2])] = q1
    Q[np.ix_([1, 3], [1, 3])] = q1
    H = np.zeros((2, 4))
    H[0, 0] = H[1, 1] = 1.0
    R = np.eye(2) * r * r
    out = np.full((len(measurements), 2), np.nan)
    x = None
    P = None
    for t, m in enumerate(measurements):
        try:
            fix = libtrack.basic(site, m, n_strongest=n_strongest)
        except libtrack.TrkError:
            fix = None
        if x is None:
            if fix is None:
                continue
            x = np.array([fix.x, fix.y, 0.0, 0.0])
            P = np.diag([r * r, r * r, vmax * vmax, vmax * vmax])
            out[t] = x[:2]
            continue
        x = F @ x
        P = F @ P @ F.T + Q
        if fix is not None:
            z = np.array([fix.x, fix.y])
            S = H @ P @ H.T + R
            K = P @ H.T @ np.linalg.inv(S)
            x = x + K @ (z - H @ x)
            P = (np.eye(4) - K @ H) @ P
        out[t] = x[:2]
    return out


# -- particle filter ------------------------------------------------------------------------
@dataclasses.dataclass
class ParticleRun:
    """What `particle` returns: the filtered estimate and the clouds for the smoother.

    est (T, 2): weighted mean per update (NaN without a measurement); xs[t] (N, 2) and vs[t]
    (N, 2) particle positions and velocities after the prediction of update t, ws[t] their
    normalised weights, cs[t] their cells (before resampling), prev[t] the cells they moved
    from (-1 at a (re)start)."""
    est: np.ndarray
    xs: List[Optional[np.ndarray]]
    vs: List[Optional[np.ndarray]]
    ws: List[Optional[np.ndarray]]
    cs: List[Optional[np.ndarray]]
    prev: List[Optional[np.ndarray]]
    sigma_acc: float
    sigma_pos: float
    vmax: float
    dt: float
    motion: str = "cv"


def _init_particles(mv: MapView, a, r, sig, n, rng):
    e = mv.sq_err(np.arange(mv.n_cells), a, r)
    lw = -0.5 * e / (sig * sig)
    w = np.exp(lw - lw.max())
    w /= w.sum()
    c = rng.choice(mv.n_cells, size=n, p=w)
    return mv.cells[c] + rng.uniform(-0.5, 0.5, (n, 2)) * mv.cell_m * 0.999


def _systematic(w: np.ndarray, rng) -> np.ndarray:
    n = len(w)
    u = (rng.random() + np.arange(n)) / n
    return np.minimum(np.searchsorted(np.cumsum(w), u), n - 1)


def _clip_speed(v: np.ndarray, vmax: float) -> np.ndarray:
    s = np.hypot(v[:, 0], v[:, 1])
    return v * np.minimum(1.0, vmax / np.maximum(s, 1e-12))[:, None]


def particle(site: libtrack.Site, measurements: Sequence[Meas], noise_db: float,
             n_particles: int = 500, dt: float = 1.0, vmax: float = 2.0, n_strongest: int = 10,
             seed: int = 0, mapview: Optional[MapView] = None, inject: float = 0.02,
             motion: str = "cv") -> ParticleRun:
    """SIR particle filter with map constraints (see the module docstring).

    State: position and velocity. Motion: the velocity takes a Gaussian step (std
    vmax / 2 per update and axis) and is cut at vmax (the speed distribution of the seed's
    PF is bounded by vmax); the position moves by v dt plus a small Gaussian jitter (0.25 m).
    A move the reach table forbids (through a wall, off the grid) gets weight zero. Weights:
    Gaussian likelihood of the n strongest RSS against the radio map at the particle's cell.
    Systematic resampling after every update; `inject` of the cloud is then redrawn from the
    current measurement alone (as at the start), so a filter that lost the walker can find
    him again. If no particle survives an update, the whole cloud restarts.

    motion="rw" is the seed's simpler model: a fresh velocity every update (Gaussian, std
    vmax / 2 per axis, cut at vmax), no memory of the previous one."""
    if motion not in ("cv", "rw"):
        raise ValueError(f"motion must be 'cv' or 'rw', not {motion!r}")
    mv = mapview or MapView.of(site)
    rng = np.random.default_rng(seed)
    sig = _lik_sigma(noise_db)
    s_acc = vmax / 2
    s_pos = 0.25
    T = len(measurements)
    est = np.full((T, 2), np.nan)
    xs: List[Optional[np.ndarray]] = []
    vs: List[Optional[np.ndarray]] = []
    ws: List[Optional[np.ndarray]] = []
    cs: List[Optional[np.ndarray]] = []
    prev: List[Optional[np.ndarray]] = []
    x = v = None
    n = n_particles
    for t, m in enumerate(measurements):
        a, r = mv.pairs(m, n_strongest)
        if len(a) == 0:
            for lst in (xs, vs, ws, cs, prev):
                lst.append(None)
            continue
        if x is None:
            x = _init_particles(mv, a, r, sig, n, rng)
            v = _clip_speed(rng.normal(0, s_acc, (n, 2)), vmax)
            c_new = mv.cell_of(x)
            c_old = np.full(n, -1)
            ok = c_new >= 0
        else:
            c_old = mv.cell_of(x)
            v = _clip_speed((v if motion == "cv" else 0.0) + rng.normal(0, s_acc, v.shape), vmax)
            x = x + v * dt + rng.normal(0, s_pos, x.shape)
            c_new = mv.cell_of(x)
            ok = mv.allowed(c_old, c_new)
        e = mv.sq_err(c_new, a, r)
        lw = np.where(ok, -0.5 * e / (sig * sig), -np.inf)
        if not np.isfinite(lw).any():
            x = _init_particles(mv, a, r, sig, n, rng)
            v = _clip_speed(rng.normal(0, s_acc, (n, 2)), vmax)
            c_new = mv.cell_of(x)
            c_old = np.full(n, -1)
            lw = -0.5 * mv.sq_err(c_new, a, r) / (sig * sig)
        w = np.exp(lw - lw.max())
        w /= w.sum()
        est[t] = w @ x
        xs.append(x.copy())
        vs.append(v.copy())
        ws.append(w)
        cs.append(c_new)
        prev.append(c_old)
        keep = _systematic(w, rng)
        x, v = x[keep], v[keep]
        k = int(round(inject * n))
        if k:
            j = rng.choice(n, size=k, replace=False)
            x[j] = _init_particles(mv, a, r, sig, k, rng)
            v[j] = _clip_speed(rng.normal(0, s_acc, (k, 2)), vmax)
    return ParticleRun(est=est, xs=xs, vs=vs, ws=ws, cs=cs, prev=prev, sigma_acc=s_acc, sigma_pos=s_pos,
                       vmax=vmax, dt=dt, motion=motion)


def _sqdist(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(len(a), len(b)) squared distances, through one matrix product."""
    d = a @ (-2.0 * b.T)
    d += (a * a).sum(axis=1)[:, None]
    d += (b * b).sum(axis=1)[None, :]
    return np.maximum(d, 0.0, out=d)


def smooth(run: ParticleRun, mapview: MapView) -> np.ndarray:
    """Forward filtering - backward smoothing (marginal FFBSm) of a particle run:
    w_{t|T}^i = w_t^i sum_j w_{t+1|T}^j f(s_{t+1}^j | s_t^i) / sum_k w_t^k f(s_{t+1}^j | s_t^k)
    with s = (position, velocity) and f the filter's own motion model: N(v'; v, sigma_acc)
    (N(v'; 0, sigma_acc) for motion "rw")
    times N(x'; x + v' dt, sigma_pos), zero where the reach table forbids x -> x'.
    Returns (T, 2) smoothed means. O(N^2) per update."""
    T = len(run.xs)
    out = np.full((T, 2), np.nan)
    idx = [t for t in range(T) if run.xs[t] is not None]
    if not idx:
        return out
    w_next = run.ws[idx[-1]]
    out[idx[-1]] = w_next @ run.xs[idx[-1]]
    for k in range(len(idx) - 2, -1, -1):
        t, tn = idx[k], idx[k + 1]
        gap = tn - t   # updates without a measurement in between widen the density
        xi, vi, wi, ci = run.xs[t], run.vs[t], run.ws[t], run.cs[t]
        xj, vj, cj = run.xs[tn], run.vs[tn], run.cs[tn]
        sa2 = 2 * gap * run.sigma_acc ** 2
        sp2 = 2 * gap * (run.sigma_pos ** 2 + (gap - 1) * (run.vmax * run.dt) ** 2 / 4)
        uj = xj - vj * (run.dt * gap)       # |x_i + v_j dt - x_j|^2 = |x_i - u_j|^2
        # -log f (i, j), scaled by the smallest entry so exp() cannot underflow everywhere.
        f = _sqdist(xi / math.sqrt(sp2), uj / math.sqrt(sp2))
        if run.motion == "cv":     # rw: N(v'; 0, .) does not depend on i and cancels
            f += _sqdist(vi / math.sqrt(sa2), vj / math.sqrt(sa2))
        f -= f.min()
        np.negative(f, out=f)
        np.exp(f, out=f)
        if gap == 1:
            f *= mapview.allowed_matrix(ci, cj)
        den = wi @ f                                                      # (j,)
        ratio = np.divide(w_next, den, out=np.zeros_like(w_next), where=den > 0)
        ws = wi * (f @ ratio)
        tot = ws.sum()
        ws = ws / tot if tot > 0 else wi
        out[t] = ws @ xi
        w_next = ws
    return out


# -- prototype of the proposed tracker changes ---------------------------------------------
def viterbi_proto(site: libtrack.Site, measurements: Sequence[Meas], noise_db: float,
                  mapview: Optional[MapView] = None, max_paths: int = 100,
                  sigma_acc: Optional[float] = None, soft_rt: bool = False,
                  n_strongest: int = 10) -> Tuple[np.ndarray, np.ndarray]:
    """A numpy Viterbi on the site's grid and reach table, to measure two proposed changes
    to libtrack's tracker before anyone writes them in C (docs/evaluation.md). Not the
    product: no robust start (the max_paths best cells of the first update start), no lag
    (the smoothed output is the full backtrack at the end), no gaps.

    Cost per step: sum of squared dB differences / (2 sigma^2) (sigma as the filters use),
    plus, with sigma_acc [m/s^2], a constant-velocity term |x_t - (2 x_{t-1} - x_{t-2})|^2
    / (2 sigma_acc^2) on every path (dt = 1 s) (x_{t-2} is the path's previous cell, which the C
    ring buffer of backpointers already holds). soft_rt: the real-time output is the mean
    of the kept paths' end points weighted by exp(-cost) instead of the best path's end.
    Returns (RT (T, 2), smoothed (T, 2))."""
    mv = mapview or MapView.of(site)
    n = mv.n_cells
    src, dst = mv.reach_keys // n, mv.reach_keys % n
    off = np.concatenate([[0], np.cumsum(np.bincount(src, minlength=n))])
    sig = _lik_sigma(noise_db)
    T = len(measurements)
    rt = np.full((T, 2), np.nan)
    hist: List[Tuple[np.ndarray, np.ndarray]] = []
    cur = prv = cost = None
    for t, m in enumerate(measurements):
        a, r = mv.pairs(m, n_strongest)
        if len(a) == 0:
            raise ValueError("viterbi_proto does not handle updates without a measurement")
        e = mv.sq_err(np.arange(n), a, r) / (2 * sig * sig)
        if cur is None:
            cur = np.argsort(e)[:max_paths]
            prv = np.full(len(cur), -1)
            cost = e[cur]
            hist.append((cur, np.full(len(cur), -1)))
        else:
            cnt = off[cur + 1] - off[cur]
            k = np.repeat(np.arange(len(cur)), cnt)
            first = np.repeat(np.cumsum(cnt) - cnt, cnt)
            c = dst[np.repeat(off[cur], cnt) + np.arange(len(k)) - first]
            cc = cost[k] + e[c]
            if sigma_acc:
                pred = 2 * mv.cells[cur[k]] - mv.cells[np.maximum(prv[k], 0)]
                acc2 = ((mv.cells[c] - pred) ** 2).sum(axis=1)
                cc = cc + np.where(prv[k] >= 0, acc2 / (2 * sigma_acc ** 2), 0.0)
            o = np.lexsort((cc, c))                  # one path per cell: its cheapest
            _, fi = np.unique(c[o], return_index=True)
            best = o[fi]
            best = best[np.argsort(cc[best], kind="stable")[:max_paths]]
            hist.append((c[best], k[best]))
            prv, cur, cost = cur[k[best]], c[best], cc[best]
        if soft_rt:
            w = np.exp(-(cost - cost.min()))
            rt[t] = (w / w.sum()) @ mv.cells[cur]
        else:
            rt[t] = mv.cells[cur[np.argmin(cost)]]
    sm = np.full((T, 2), np.nan)
    j = int(np.argmin(cost))
    for t in range(T - 1, -1, -1):
        cells, parent = hist[t]
        sm[t] = mv.cells[cells[j]]
        j = int(parent[j])
    return rt, sm
