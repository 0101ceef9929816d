"""Part noise: table 2.2 and fig. 2.8 (every method at every noise level and AP density)."""
from __future__ import annotations

import math
from typing import Dict

import numpy as np

from .common import (
    Config, METHODS, METHODS_RW, SEED_T22, SEED_T22_MEAN_VITERBI, TABLE_ROWS, _map, _pool,
    _trajectory, errors, noisy, run_all, stats)
from .report import _f1, _f2, _header, _impr, _stats_rows


def job_noise(a):
    """One trajectory, one AP set: every noise level and repetition, every method."""
    cfg, k, person, apset, sim_path, seeds = a
    site, mv, truth, clean, idx, ids = _trajectory(k, person, apset, sim_path)
    out = []
    for noise in cfg.noise:
        for rep in seeds:
            rng = np.random.default_rng([k, rep, int(noise * 10), len(idx)])
            meas = noisy(clean, idx, ids, noise, rng)
            methods = METHODS + (METHODS_RW if noise == 10.0 else ())
            est = run_all(site, mv, meas, noise, seed=rep, methods=methods,
                          n_particles=cfg.particles, max_paths=cfg.mp, lag=cfg.lag)
            out.append((apset, noise, rep, {m: errors(e, truth) for m, e in est.items()}))
    return out


def write_noise(cfg: Config, res, setup: str) -> Dict[str, dict]:
    """Table 2.2 (at 10 dB) and fig. 2.8; returns the 10 dB stats per density."""
    at = 10.0 if 10.0 in cfg.noise else cfg.noise[-1]
    md = [_header(cfg, "Table 2.2 equivalent: noise study, 10 dB",
                  setup + f"\n\nNoise level {at:g} dB. Viterbi = smoothed output at lag "
                  f"L = {cfg.lag}; Viterbi-RT = real-time output; MP = {cfg.mp}. PF / PFS: "
                  "particles with a velocity state (constant-velocity prior); PF-RW / PFS-RW: "
                  "the seed's simpler PF, a fresh bounded velocity every update (no memory). "
                  "Seed column: the seed's Viterbi improvement over that algorithm (table "
                  "2.2; its PF is the PF-RW kind).")]
    summary = {}
    for dens, aps in cfg.apsets:
        d = res.get((aps, at))
        if not d:
            continue
        rows = _stats_rows(d, TABLE_ROWS)
        vit = stats(d["Viterbi"])
        summary[dens] = {m: s for m, s, _ in rows}
        md.append(f"## {dens} ({aps})\n")
        md.append("| algorithm | mu [m] | sigma [m] | 50th [m] | 95th [m] | Viterbi impr. mu / sigma / 50th / 95th [%] | seed impr. [%] |")
        md.append("|---|---:|---:|---:|---:|---:|---:|")
        for m, s, n in rows:
            imp = "/" if m == "Viterbi" else " / ".join(_f1(v) for v in _impr(vit, s))
            seed = SEED_T22.get(dens, {}).get(m.replace("-RW", ""))
            seed_s = "/" if seed is None else " / ".join(f"{v:.1f}" for v in seed)
            md.append(f"| {m} | {_f2(s[0])} | {_f2(s[1])} | {_f2(s[2])} | {_f2(s[3])} | {imp} | {seed_s} |")
        md.append(f"\nSeed Viterbi mean at 10 dB: {SEED_T22_MEAN_VITERBI.get(dens, math.nan):.2f} m "
                  f"(their 90 x 17 m testbed, 0.5 m grid, MP 1000). Errors pooled over "
                  f"{len(d['Viterbi'])} position estimates.\n")
    (cfg.out / "table_2_2.md").write_text("\n".join(md) + "\n")

    # fig. 2.8: mean error vs noise per density.
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(cfg.apsets), figsize=(4.2 * len(cfg.apsets), 3.6),
                             squeeze=False)
    rows = ["| density | algorithm | " + " | ".join(f"{v:g}" for v in cfg.noise) + " |",
            "|---|---|" + "---:|" * len(cfg.noise)]
    for ax, (dens, aps) in zip(axes[0], cfg.apsets):
        for m in METHODS:
            ys = [stats(res[(aps, nz)][m])[0] if (aps, nz) in res else math.nan
                  for nz in cfg.noise]
            ax.plot(cfg.noise, ys, marker="o", ms=3, label=m)
            rows.append(f"| {dens} | {m} | " + " | ".join(_f2(v) for v in ys) + " |")
        ax.set_title(f"{dens} ({aps})")
        ax.set_xlabel("noise [dB]")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("mean error [m]")
    axes[0][-1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(cfg.out / "fig_2_8.png", dpi=110)
    plt.close(fig)
    (cfg.out / "fig_2_8.md").write_text(
        _header(cfg, "Fig. 2.8 equivalent: mean error vs noise", setup)
        + "![fig 2.8](fig_2_8.png)\n\nMean error [m] per noise level [dB]:\n\n"
        + "\n".join(rows) + "\n")
    return summary


# -- parts ----------------------------------------------------------------------------------
def part_noise(cfg, people, sim_path, setup):
    jobs = [(cfg, k, p, aps, sim_path, list(range(cfg.reps)))
            for _, aps in cfg.apsets for k, p in enumerate(people)]
    res = _pool(_map(cfg, job_noise, jobs), lambda it: ((it[0], it[1]), it[3]))
    return write_noise(cfg, res, setup)
