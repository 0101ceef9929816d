"""Parts grid, mp, semantic, model, lag, nstrongest: the sensitivity tables (2.6-2.8, fig. 2.10)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .. import libtrack
from .common import (
    _map, _pool, _semantic_site, _ssite, _tsite, clean_rss, errors, noisy, run_all, stats)
from .report import _header, _sens_table


def job_sens(a):
    """Sensitivity runs of one trajectory at the sensitivity scenario."""
    cfg, k, person, sim_path, variants, seeds = a
    ss = _ssite(sim_path)
    truth, clean = clean_rss(ss, person, seed=77 + k)
    ids = [ap["id"] for ap in ss.aps]
    out = []
    for rep in seeds:
        rng = np.random.default_rng([k, rep, 999])
        noise_rng_state = rng.bit_generator.state
        for v in variants:
            idx = ss.apset(v.get("apset", cfg.sens_apset))
            noise = v.get("noise", cfg.sens_noise)
            rng.bit_generator.state = noise_rng_state    # same noise for every variant
            kind = v["kind"]
            if kind == "semantic":
                site, mv = _semantic_site(v["value"], Path(v["site"]), Path(v["walls"]))
            else:
                site, mv = _tsite(Path(v["site"]))
            meas = noisy(clean, idx, ids, noise, rng, v.get("shift", 0.0))
            settings = dict(max_paths=v.get("mp", cfg.mp), lag=v.get("lag", cfg.lag))
            if v.get("seed_cost"):
                settings.update(libtrack.SEED_SETTINGS)
            if "n_strongest" in v:
                settings["n_strongest"] = v["n_strongest"]
            methods = v.get("methods", ("Basic", "Viterbi-RT", "Viterbi"))
            est = run_all(site, mv, meas, noise, seed=rep, methods=methods,
                          n_particles=cfg.particles, **settings)
            # Grids differ: compare positions, so the same truth applies.
            out.append((kind, v["value"], rep, {m: errors(e, truth) for m, e in est.items()}))
    return out


def part_sens(cfg, people, sim_path, setup, sites):
    variants = []
    parts = cfg.parts
    if "grid" in parts:
        for cell, path in sites["grid"].items():
            variants.append(dict(kind="grid", value=cell, site=str(path)))
    if "mp" in parts:
        for m in ((10, 100) if cfg.quick else (10, 30, 100, 300, 1000)):
            variants.append(dict(kind="mp", value=m, site=str(sim_path), mp=m,
                                 methods=("Viterbi-RT", "Viterbi")))
    if "semantic" in parts:
        for s in ("none", "walls", "motion", "both"):
            variants.append(dict(kind="semantic", value=s, site=str(sim_path), seed_cost=True,
                                 walls=str(sites["walls"]), methods=("Basic", "Viterbi-RT", "Viterbi")))
    if "model" in parts:
        for m, (path, shift) in sites["models"].items():
            variants.append(dict(kind="model", value=m, site=str(path), shift=shift))
    if "lag" in parts:
        for L in ((0, 3, 9) if cfg.quick else (0, 1, 2, 3, 4, 5, 6, 7, 9, 12, 15, 20, 30, 60)):
            variants.append(dict(kind="lag", value=L, site=str(sim_path), lag=L,
                                 methods=("Viterbi",)))
    if "nstrongest" in parts:
        for aps in (("ap20",) if cfg.quick else ("ap20", "all")):
            for ns in (10, 20, 32):
                variants.append(dict(kind="nstrongest", value=f"{aps} n={ns}", apset=aps,
                                     noise=10.0, n_strongest=ns, site=str(sim_path)))
    if not variants:
        return
    jobs = [(cfg, k, p, sim_path, variants, list(range(cfg.reps))) for k, p in enumerate(people)]
    res = _pool(_map(cfg, job_sens, jobs), lambda it: ((it[0], it[1]), it[3]))
    scen = (f"Scenario: AP set {cfg.sens_apset}, noise {cfg.sens_noise:g} dB, the same noise "
            f"draws for every variant. " + setup)
    if "grid" in parts:
        (cfg.out / "table_2_6.md").write_text(
            _header(cfg, "Table 2.6 equivalent: grid size", scen
                    + "\n\nThe walker and the RSS are the same (continuous positions, model RSS "
                    "at the exact position); only the tracking site's grid changes. 0.2 m is "
                    "left out: its reach table (~300 entries per cell, 38 k cells) is too big "
                    "for the study's time budget.")
            + _sens_table(res, "grid", list(sites["grid"]), ("Basic", "Viterbi-RT", "Viterbi"),
                          "grid [m]"))
    if "mp" in parts:
        vals = [v["value"] for v in variants if v["kind"] == "mp"]
        (cfg.out / "table_mp.md").write_text(
            _header(cfg, "Sensitivity: MP (paths kept)", scen)
            + _sens_table(res, "mp", vals, ("Viterbi-RT", "Viterbi"), "MP"))
    if "semantic" in parts:
        (cfg.out / "table_2_8.md").write_text(
            _header(cfg, "Table 2.8 equivalent: semantic data", scen + "\n\n" + SEMANTIC_NOTE)
            + _sens_table(res, "semantic", ("none", "walls", "motion", "both"),
                          ("Basic", "Viterbi-RT", "Viterbi"), "semantic data"))
    if "model" in parts:
        note = ("Simulated with the site's own model (dominant_path, the WHIPP-like model); "
                "tracked on a radio map built with each model. As in the seed (sec. 2.5, "
                "2.8.4) each tracking map gets one fixed RSS shift, calibrated like the seed "
                "did: the mean difference between the simulated RSS and that map at four "
                "calibration points, no noise. Shifts [dB]: "
                + ", ".join(f"{m} {s:+.2f}" for m, (_, s) in sites["models"].items()) + ".")
        (cfg.out / "table_2_7.md").write_text(
            _header(cfg, "Table 2.7 equivalent: model used to track vs model used to simulate",
                    scen + "\n\n" + note)
            + _sens_table(res, "model", list(sites["models"]), ("Basic", "Viterbi-RT", "Viterbi"),
                          "tracking model"))
    if "nstrongest" in parts:
        vals = [v["value"] for v in variants if v["kind"] == "nstrongest"]
        (cfg.out / "table_nstrongest.md").write_text(
            _header(cfg, "Sensitivity: APs used per update (n_strongest)",
                    "Scenario: noise 10 dB (table 2.2 level), AP sets ap20 and all, the same "
                    "noise draws for every n. The n strongest *noisy* readings are used by "
                    "Basic and the tracker (default 10, as in the seed). " + setup)
            + _sens_table(res, "nstrongest", vals, ("Basic", "Viterbi-RT", "Viterbi"),
                          "AP set, n_strongest"))
    if "lag" in parts:
        vals = [v["value"] for v in variants if v["kind"] == "lag"]
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        st = np.array([stats(res[("lag", L)]["Viterbi"]) for L in vals])
        fig, ax = plt.subplots(figsize=(5.5, 3.6))
        for i, name in enumerate(("mean", "std", "median", "p95")):
            ax.plot(vals, st[:, i], marker="o", ms=3, label=name)
        ax.set_xlabel("lag L [updates = s]")
        ax.set_ylabel("error [m]")
        ax.grid(alpha=0.3)
        ax.legend()
        fig.tight_layout()
        fig.savefig(cfg.out / "fig_2_10.png", dpi=110)
        plt.close(fig)
        (cfg.out / "fig_2_10.md").write_text(
            _header(cfg, "Fig. 2.10 equivalent: lag L (future data)", scen
                    + " L = 0 is the real-time output.")
            + "![fig 2.10](fig_2_10.png)\n\n"
            + _sens_table(res, "lag", vals, ("Viterbi",), "L"))


SEMANTIC_NOTE = (
    "This table runs the tracker with the seed's cost (libtrack.SEED_SETTINGS: MSE, no motion "
    "term, hard output), so it isolates what the reach table contributes, as the seed's table "
    "2.8 does; the v2 tracker's motion term is a constraint of its own. "
    "The site compiler (track-site, trk/compile.h) has no switch to drop walls or the speed "
    "limit from the reach table, so the four tables are made like this: *both* = the compiled "
    "table (walking distance <= vmax dt = 2 m, doors the only openings); *motion* = every cell "
    "within 2 m straight-line distance, walls ignored (built here, handed to the tracker "
    "through libtrack.Site.from_arrays with the same radio map); *walls* = the compiler's own "
    "table with vmax = 20 m/s (a copy of the JSON with grid.vmax_mps 20: walking distance "
    "<= 20 m through doors; with no limit at all every cell of this connected floor reaches "
    "every other and 'walls' would equal 'none'); *none* = every cell reaches every cell.")
