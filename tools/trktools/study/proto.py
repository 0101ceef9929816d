"""Part proto: the tracker changes measured on walks with stops and reversals."""
from __future__ import annotations


import numpy as np

from .. import filters, libtrack, sim
from .common import _map, _pool, _trajectory, errors, noisy, run_viterbi, stats
from .report import _f2, _header


PROTO = (("C tracker, seed cost", None, False), ("C tracker v2 (defaults)", None, False),
         ("prototype, same cost", None, False),
         ("prototype + CV term (sigma_acc 1 m/s^2)", 1.0, False),
         ("prototype + CV term + soft RT", 1.0, True))


def job_proto(a):
    """The C tracker next to the numpy prototype of the proposed changes, 10 dB."""
    cfg, k, person, apset, sim_path, seeds, walk = a
    site, mv, truth, clean, idx, ids = _trajectory(k, person, apset, sim_path)
    out = []
    for rep in seeds:
        rng = np.random.default_rng([k, rep, 100, len(idx)])   # table 2.2's draws at 10 dB
        meas = noisy(clean, idx, ids, 10.0, rng)
        for label, sa, soft in PROTO:
            if label == "C tracker, seed cost":
                rt, sm = run_viterbi(site, meas, len(meas), max_paths=cfg.mp, lag=cfg.lag,
                                     **libtrack.SEED_SETTINGS)
            elif label.startswith("C tracker v2"):
                rt, sm = run_viterbi(site, meas, len(meas), max_paths=cfg.mp, lag=cfg.lag)
            else:
                rt, sm = filters.viterbi_proto(site, meas, 10.0, mv, max_paths=cfg.mp,
                                               sigma_acc=sa, soft_rt=soft)
            out.append(((walk, apset, label), {"Viterbi-RT": errors(rt, truth),
                                         "Viterbi": errors(sm, truth)}))
    return out


def with_stops(p: sim.Person, n_stops: int = 3, pause_s: float = 6.0) -> sim.Person:
    """The same walk with n_stops standing pauses of pause_s, evenly spread in time."""
    t, x, y = p.t.copy(), p.x.copy(), p.y.copy()
    for i in range(n_stops, 0, -1):      # from the end, so earlier stop times stay valid
        tau = p.duration * i / (n_stops + 1)
        px, py = np.interp(tau, t, x), np.interp(tau, t, y)
        j = int(np.searchsorted(t, tau))
        t = np.concatenate([t[:j], [tau, tau + pause_s], t[j:] + pause_s])
        x = np.concatenate([x[:j], [px, px], x[j:]])
        y = np.concatenate([y[:j], [py, py], y[j:]])
    return sim.Person(p.name, p.tags, p.floor, t, x, y)


def with_reversals(p: sim.Person, n_turns: int = 3, back_s: float = 4.0,
                   pause_s: float = 2.0) -> sim.Person:
    """The same walk where, n_turns times, the person stops for pause_s, turns round, walks
    back the way they came for back_s, stops again and turns back onto the route (each turn
    adds 2 (back_s + pause_s) seconds)."""
    t, x, y = p.t.copy(), p.x.copy(), p.y.copy()
    for i in range(n_turns, 0, -1):      # from the end, so earlier turn times stay valid
        tau = p.duration * i / (n_turns + 1)
        px, py = np.interp(tau, t, x), np.interp(tau, t, y)
        bx, by = np.interp(tau - back_s, t, x), np.interp(tau - back_s, t, y)
        j = int(np.searchsorted(t, tau))
        d = 2.0 * (back_s + pause_s)
        ins_t = tau + np.array([0.0, pause_s, pause_s + back_s, 2 * pause_s + back_s, d])
        t = np.concatenate([t[:j], ins_t, t[j:] + d])
        x = np.concatenate([x[:j], [px, px, bx, bx, px], x[j:]])
        y = np.concatenate([y[:j], [py, py, by, by, py], y[j:]])
    return sim.Person(p.name, p.tags, p.floor, t, x, y)


def part_proto(cfg, people, sim_path, setup):
    walks = (("constant speed", people), ("three 6 s stops", [with_stops(p) for p in people]),
             ("three stops with a 4 s walk back", [with_reversals(p) for p in people]))
    jobs = [(cfg, k, p, aps, sim_path, list(range(cfg.reps)), walk)
            for walk, ps in walks for _, aps in cfg.apsets for k, p in enumerate(ps)]
    res = _pool(_map(cfg, job_proto, jobs), lambda it: (it[0], it[1]))
    md = [_header(cfg, "Proposed tracker changes, measured on a numpy prototype",
                  "Noise 10 dB, the same noise draws as table 2.2. *C tracker*: libtrack "
                  f"(MP {cfg.mp}, L {cfg.lag}). *prototype* (trktools.filters.viterbi_proto): "
                  "the same Viterbi in numpy on the same grid and reach table, full backtrack "
                  "instead of L, the MP best cells as the start instead of the robust start; "
                  "*same cost* checks that it matches the C tracker; *CV term* adds a "
                  "constant-velocity cost |x_t - (2 x_(t-1) - x_(t-2))|^2 / (2 sigma_acc^2) to "
                  "the RSS cost (both as log-likelihoods); *soft RT* outputs the exp(-cost) "
                  "weighted mean of the kept paths' ends instead of the best path's end. "
                  "Second block: the same walks with three standing stops of 6 s each (the CV "
                  "term assumes steady walking; this checks what it costs when people stop). "
                  + setup)]
    for walk, _ in walks:
        md.append(f"\n## Walks: {walk}\n")
        md.append("| density | variant | Viterbi-RT mu / sigma / 50th / 95th [m] | Viterbi mu / sigma / 50th / 95th [m] |")
        md.append("|---|---|---:|---:|")
        for dens, aps in cfg.apsets:
            for label, _, _ in PROTO:
                d = res.get((walk, aps, label))
                if d:
                    md.append(f"| {dens} | {label} | "
                              + " | ".join(" / ".join(_f2(v) for v in stats(d[m]))
                                           for m in ("Viterbi-RT", "Viterbi")) + " |")
    (cfg.out / "table_proposed.md").write_text("\n".join(md) + "\n")
